"""A long, seeded fuzz run of raster_edu: random scenes, most of them malformed on purpose.

    python tools/fuzz.py --scenes 10000 --seed 1

Each case is built from ``(seed, index)`` alone, so any case can be replayed
(``--replay INDEX`` prints it and runs it in this process). Cases run in a worker subprocess that
the driver restarts if it dies or hangs, so a crash of the renderer itself (a segfault from an
unchecked index, an endless loop) is counted rather than ending the run.

A case passes when it renders a valid frame (finite colours in [0, 1], depth in [0, 1] where
covered and 1 elsewhere, face ids of real faces) or raises a ``SceneError`` whose ``.field``
names the field it concerns (any other ``ValueError`` is a bug: it is counted as a crash);
through the command line, when it exits 0 with a readable PNG of the right size, or exits 2 with
one ``raster-edu: error: <field>: ...`` line and leaves the output file as it was. Anything else
is a crash. The last line is the summary::

    scenes: N, ok: N, errors by kind: {...}, crashes: 0
"""

from __future__ import annotations

import argparse
import contextlib
import inspect
import io
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from collections import Counter

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.render import IMAGE_OVERRIDES, RENDER_OVERRIDES
from raster_edu.scene import choices, schema
from raster_edu.scene.lights import LIGHT_KEYS
from raster_edu.scene.materials import MATERIAL_PARAMETERS

FIELD = re.compile(r"^-*[a-z_]+(\[\d+\])?(\.[a-z_0-9]+(\[\d+\])?)*: ")


def schema_keys() -> dict[str, list[str]]:
    """Every key a scene may hold, per section, as the schema defines them (so a new key is
    fuzzed as soon as it exists)."""
    primitive_parameters = {
        name for build in schema.PRIMITIVES.values() for name in inspect.signature(build).parameters
    }
    keys = {section: list(table) for section, table in schema.DEFAULTS.items() if isinstance(table, dict)}
    keys["mesh"] += sorted(primitive_parameters) + ["file", "vertices", "faces", "normals"]
    keys["material"] += list(MATERIAL_PARAMETERS)
    keys["lights"] = sorted(set().union(*LIGHT_KEYS.values()))
    return keys


KEYS = schema_keys()
# The sections a case may malform: every table of the schema (a scene of [[objects]] has another
# shape, which tests/test_scene.py covers).
SECTIONS = tuple(section for section in schema.DEFAULTS if section in KEYS)
OVERRIDES = [*RENDER_OVERRIDES, *IMAGE_OVERRIDES]
MESH_FORMATS = ["obj", "ply", "stl", "off", "glb"]
OUTPUTS = ["color"] * 6 + ["ambient", "diffuse", "specular", "normals", "depth", "face_id", "light:0"]
# Reflection-model parameters over their valid ranges, ends included (ior is the alternative to
# f0, so it is left out).
MODEL_PARAMETERS = {
    "shininess": lambda rng: float(rng.choice([0.0, 0.5, 1.0, 32.0, 1000.0, 1e6])),
    "m": lambda rng: float(rng.choice([1e-3, 0.05, rng.uniform(0, 1), 1.0])),
    "roughness": lambda rng: float(rng.choice([0.01, rng.uniform(0.01, 1), 1.0])),
    "metallic": lambda rng: float(rng.uniform(0, 1)),
    "f0": lambda rng: float(rng.choice([0.0, rng.uniform(0, 1), 1.0])),
    "sigma": lambda rng: float(rng.uniform(0, np.pi / 2)),
    "alpha_x": lambda rng: float(rng.choice([0.01, rng.uniform(0.01, 1), 1.0])),
    "alpha_y": lambda rng: float(rng.choice([0.01, rng.uniform(0.01, 1), 1.0])),
    "tangent_axis": lambda rng: rng.choice([0.0, 1.0, -1.0, 1e-3], size=3).tolist(),
    "distribution": lambda rng: str(rng.choice(sorted(choices.DISTRIBUTIONS))),
    "geometry": lambda rng: str(rng.choice(sorted(choices.GEOMETRIES))),
    "denominator": lambda rng: str(rng.choice(sorted(choices.DENOMINATORS))),
}


# ---------------------------------------------------------------------------------------------
# Building cases


def junk(rng: np.random.Generator):
    """A value of a random kind: the sort of thing a typo or a wrong tool puts in a scene."""
    choices = [
        lambda: float("nan"),
        lambda: float(rng.choice([np.inf, -np.inf])),
        lambda: float(rng.choice([1e300, -1e300, 1e13, 5e-324, -0.0])),
        lambda: int(rng.integers(-(2**62), 2**62)),
        lambda: int(rng.integers(-3, 5)),
        lambda: bool(rng.integers(2)),
        lambda: str(rng.choice(["", "abc", "1.5", "phong", "nan", "[1, 2, 3]", "ü"])),
        lambda: None,
        lambda: [],
        lambda: [float(v) for v in rng.normal(size=int(rng.integers(1, 5)))],
        lambda: [[1, 2, 3], [4, 5]],
        lambda: {"x": 1},
        lambda: [True, False, True],
        lambda: ["1", "2", "3"],
    ]
    return choices[int(rng.integers(len(choices)))]()


def _shadow_method(draw: float):
    """``render.shadows`` from one uniform draw: maps below 0.1, volumes below 0.2, else off."""
    return "map" if draw < 0.1 else "volume" if draw < 0.2 else False


def random_scene(rng: np.random.Generator) -> dict:
    """A valid scene with random geometry, camera, lights and options (tiny image)."""
    kind = rng.integers(4)
    if kind == 0:
        n = int(rng.integers(3, 30))
        mesh = {
            "vertices": (rng.normal(size=(n, 3)) * rng.choice([0.5, 2.0, 50.0])).tolist(),
            "faces": rng.integers(0, n, size=(int(rng.integers(0, 40)), 3)).tolist(),
        }
    elif kind == 1:
        mesh = {
            "primitive": "icosphere",
            "subdivisions": int(rng.integers(0, 3)),
            "radius": float(rng.uniform(0.1, 3)),
        }
    elif kind == 2:
        mesh = {"primitive": str(rng.choice(["cube", "plane"])), "size": float(rng.uniform(0.1, 30))}
    else:
        mesh = {"primitive": "torus_knot", "segments": 24, "sides": 5}
    mesh.update(
        translate=rng.normal(size=3).tolist(),
        rotate_deg=rng.uniform(-360, 360, size=3).tolist(),
        scale=float(rng.choice([1.0, 0.1, 10.0])),
    )
    lights = []
    for _ in range(int(rng.integers(0, 4))):
        light_type = str(rng.choice(["ambient", "directional", "point", "spot", "area"]))
        light = {
            "type": light_type,
            "color": rng.uniform(0, 2, 3).tolist(),
            "intensity": float(rng.uniform(0, 3)),
        }
        if light_type == "directional":
            light["direction"] = rng.normal(size=3).tolist()
        elif light_type != "ambient":
            light["position"] = (rng.normal(size=3) * 2).tolist()
            attenuations = [
                [1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                [0.0, 1.0, 0.0],
                [1.0, 0.1, 0.01],
                "inverse-square",
            ]
            light["attenuation"] = attenuations[int(rng.integers(len(attenuations)))]
        if light_type == "spot":
            light["direction"] = rng.normal(size=3).tolist()
            inner = float(rng.uniform(0, 80))
            light.update(inner_deg=inner, outer_deg=float(rng.uniform(inner, 89)))
        elif light_type == "area":
            light.update(
                normal=rng.normal(size=3).tolist(),
                up=rng.normal(size=3).tolist(),
                size=rng.uniform(0.01, 2, 2).tolist(),
                samples=int(rng.choice([1, 4, 9])),
            )
        lights.append(light)
    model = str(rng.choice(sorted(choices.MODELS)))
    material = {
        "color": rng.uniform(0, 1, 3).tolist(),
        "ka": float(rng.uniform(0, 1)),
        "kd": float(rng.uniform(0, 1)),
        "ks": float(rng.uniform(0, 1)),
    }
    for key in choices.MODEL_KEYS[model]:
        if key in MODEL_PARAMETERS and rng.random() < 0.6:
            material[key] = MODEL_PARAMETERS[key](rng)
    return {
        "image": {"width": int(rng.integers(1, 33)), "height": int(rng.integers(1, 33))},
        "camera": {
            "eye": (rng.normal(size=3) * 3).tolist(),
            "target": rng.normal(size=3).tolist(),
            "projection": str(rng.choice(["perspective", "orthographic"])),
            "fov_y": float(rng.uniform(5, 150)),
            "near": float(rng.choice([0.01, 0.1, 1.0])),
            "far": float(rng.choice([10.0, 100.0, 1e5])),
            "height": float(rng.uniform(0.5, 6)),
        },
        "mesh": mesh,
        "material": material,
        "lights": lights,
        "render": {
            "shading": str(rng.choice(["lambert", "flat", "gouraud", "phong"])),
            "model": model,
            "rasterizer": str(rng.choice(["barycentric", "scanline"])),
            "interpolation": str(rng.choice(["perspective", "affine"])),
            "cull_backfaces": bool(rng.integers(2)),
            "gamma": [1.0, 2.2, "srgb"][int(rng.integers(3))],
            # One draw as before (cases keep their numbers): a tenth maps, a tenth volumes.
            "shadows": _shadow_method(rng.random()),
            "shadow_map_size": int(rng.choice([16, 32, 64])),
            "shadow_bias": rng.uniform(0, 0.01, 2).tolist(),
            "pcf": int(rng.choice([1, 3, 5])),
            "output": str(rng.choice(OUTPUTS)),
            "tone_mapping": str(rng.choice(["none", "reinhard"])),
        },
    }


def mutate(rng: np.random.Generator, scene: dict) -> dict:
    """One malformation: a junk value, an unknown (misspelt) key, a section of the wrong type,
    or a missing light key."""
    action = rng.integers(4)
    section = str(rng.choice(SECTIONS))
    if action == 0 or section == "lights" and not scene["lights"]:
        if section == "lights":
            scene["lights"] = [{"type": "point", "position": [1, 1, 1]}]
            scene["lights"][0][str(rng.choice(KEYS["lights"]))] = junk(rng)
        else:
            scene.setdefault(section, {})[str(rng.choice(KEYS[section]))] = junk(rng)
    elif action == 1:
        key = str(rng.choice(KEYS[section]))
        typo = key[:-1] if len(key) > 2 and rng.integers(2) else key + "s"
        target = scene["lights"][0] if section == "lights" else scene.setdefault(section, {})
        target[typo] = 1.0
    elif action == 2:
        scene[section] = junk(rng)
    else:
        light = scene["lights"][0] if scene["lights"] else {"type": "directional"}
        light.pop(str(rng.choice(["type", "position", "direction"])), None)
        scene["lights"] = [light]
    return scene


def make_case(seed: int, index: int) -> dict:
    """The case ``index`` of run ``seed``: how it is fed in (api, override, toml, mesh_file, cli)
    and what it holds."""
    rng = np.random.default_rng([seed, index])
    scene = random_scene(rng)
    route = str(rng.choice(["api", "api", "override", "toml", "mesh_file", "cli"]))
    if rng.random() < 0.45:
        scene = mutate(rng, scene)
    case = {"index": index, "route": route, "scene": scene}
    if route == "override":
        case["overrides"] = {str(rng.choice(OVERRIDES)): junk(rng) if rng.random() < 0.7 else "phong"}
    elif route == "mesh_file":
        case["mesh_format"] = str(rng.choice(MESH_FORMATS))
        case["file_extension"] = (
            case["mesh_format"] if rng.random() < 0.8 else str(rng.choice(MESH_FORMATS + ["txt", ""]))
        )
        case["corruption"] = str(rng.choice(["none", "none", "truncate", "bytes", "empty", "text"]))
        case["corruption_at"] = float(rng.random())
    elif route in ("toml", "cli"):
        case["corruption"] = str(rng.choice(["none", "none", "none", "truncate", "bytes", "empty"]))
        case["corruption_at"] = float(rng.random())
        case["size_flag"] = str(rng.choice(["", "", "0x0", "8x6", "16x", "9000x9000", "-2x2", "3x4"]))
        case["command"] = "explain" if rng.random() < 0.3 else "render"
        case["pixel"] = [int(v) for v in rng.integers(-2, 34, size=2)]
    return case


# ---------------------------------------------------------------------------------------------
# Running one case (in the worker process)


def corrupt(data: bytes, how: str, where: float, rng: np.random.Generator) -> bytes:
    if how == "truncate":
        return data[: int(len(data) * where)]
    if how == "bytes":
        at = int(len(data) * where)
        return data[:at] + rng.bytes(16) + data[at + 16 :]
    if how == "empty":
        return b""
    if how == "text":
        return b"this is not a mesh\n"
    return data


def to_toml(scene: dict) -> str:
    """Scene dict → TOML text. Values TOML cannot hold (None, NaN in JSON form) become strings."""

    def literal(value):
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, float):
            return (
                "nan"
                if value != value
                else ("inf" if value == float("inf") else "-inf" if value == -float("inf") else repr(value))
            )
        if isinstance(value, int):
            return str(value)
        if isinstance(value, list):
            return "[" + ", ".join(literal(v) for v in value) + "]"
        if isinstance(value, dict):
            return "{" + ", ".join(f"{json.dumps(str(k))} = {literal(v)}" for k, v in value.items()) + "}"
        return json.dumps(str(value))

    lines = []
    for section, table in scene.items():
        if section == "lights" and isinstance(table, list) and all(isinstance(t, dict) for t in table):
            for light in table:
                lines.append("[[lights]]")
                lines += [f"{json.dumps(str(k))} = {literal(v)}" for k, v in light.items()]
        elif isinstance(table, dict):
            lines.append(f"[{section}]")
            lines += [f"{json.dumps(str(k))} = {literal(v)}" for k, v in table.items()]
        else:
            lines.insert(0, f"{section} = {literal(table)}")
    return "\n".join(lines) + "\n"


def check_frame(frame, scene) -> str | None:
    """What is wrong with a rendered frame, or None."""
    h, w = scene.image["height"], scene.image["width"]
    if frame.color.shape != (h, w, 3):
        return f"shape {frame.color.shape}"
    if not np.all(np.isfinite(frame.color)) or frame.color.min() < 0 or frame.color.max() > 1:
        return "colour not finite or outside [0, 1]"
    covered = frame.face_id >= 0
    if (
        np.any(frame.depth[covered] < 0)
        or np.any(frame.depth[covered] > 1)
        or np.any(frame.depth[~covered] != 1)
    ):
        return "depth outside [0, 1]"
    if frame.face_id.min() < -1 or frame.face_id.max() >= len(scene.build_mesh().faces):
        return "face id out of range"
    return None


def run_case(case: dict, folder: str) -> tuple[str, str]:
    """``("ok", "")``, ``("error", field section)`` or ``("crash", what went wrong)``."""
    import raster_edu
    from raster_edu.render import apply_overrides

    rng = np.random.default_rng([case["index"], 99])
    scene = case["scene"]
    try:
        if case["route"] == "mesh_file":
            import trimesh

            mesh = (
                trimesh.creation.icosphere(subdivisions=1) if rng.random() < 0.5 else trimesh.creation.box()
            )
            data = mesh.export(file_type=case["mesh_format"])
            data = data.encode() if isinstance(data, str) else data
            name = "mesh." + case["file_extension"] if case["file_extension"] else "mesh"
            with open(os.path.join(folder, name), "wb") as handle:
                handle.write(corrupt(data, case["corruption"], case["corruption_at"], rng))
            if isinstance(scene.get("mesh"), dict):
                scene["mesh"] = {
                    "file": name,
                    **{k: v for k, v in scene["mesh"].items() if k in ("translate", "scale")},
                }
        if case["route"] in ("toml", "cli", "mesh_file"):
            text = corrupt(
                to_toml(scene).encode(), case.get("corruption", "none"), case.get("corruption_at", 0), rng
            )
            path = os.path.join(folder, "scene.toml")
            with open(path, "wb") as handle:
                handle.write(text)
            scene = path
        if case["route"] == "cli":
            return run_cli(case, scene, folder)
        loaded = raster_edu.load_scene(scene)
        frame = raster_edu.render(loaded, **case.get("overrides", {}))
        loaded = apply_overrides(loaded, case.get("overrides", {}))
        problem = check_frame(frame, loaded)
        return ("crash", problem) if problem else ("ok", "")
    except SceneError as error:
        if not error.field or not FIELD.match(str(error)):
            return "crash", f"SceneError without a field: {error}"
        return "error", error_kind(error.field)
    except ValueError as error:  # bad input is a SceneError; any other ValueError is a bug
        return "crash", f"ValueError that is not a SceneError: {error}"
    except Exception as error:  # anything else is a bug to report
        return "crash", f"{type(error).__name__}: {error}"


def error_kind(field: str) -> str:
    """The section a field names (``mesh.file`` kept apart from inline meshes)."""
    if field.startswith("mesh.file"):
        return "mesh.file"
    return re.split(r"[.\[:]", field, maxsplit=1)[0]


def run_cli(case: dict, scene_path: str, folder: str) -> tuple[str, str]:
    from PIL import Image

    from raster_edu.cli import main

    output = os.path.join(folder, "out.png")
    with open(output, "wb") as handle:
        handle.write(b"an older, good file")
    if case["command"] == "explain":
        argv = ["explain", scene_path, "--pixel", *map(str, case["pixel"])]
    else:
        argv = ["render", scene_path, "-o", output]
    if case["size_flag"]:
        argv += ["--size=" + case["size_flag"]]
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(argv)
    lines = err.getvalue().splitlines()
    leftovers = [name for name in os.listdir(folder) if name.startswith(".raster_edu-")]
    if leftovers:
        return "crash", f"temporary files left: {leftovers}"
    if code == 0 and case["command"] == "explain":
        return ("ok", "") if out.getvalue().strip() else ("crash", "explain printed nothing")
    if code == 0:
        with Image.open(output) as image:
            image.load()
        return "ok", ""
    with open(output, "rb") as handle:
        if handle.read() != b"an older, good file":
            return "crash", "a failed render replaced the output file"
    if code != 2 or len(lines) != 1 or not lines[0].startswith("raster-edu: error: "):
        return "crash", f"exit {code}, stderr {lines!r}"
    message = lines[0].removeprefix("raster-edu: error: ")
    if not FIELD.match(message):
        return "crash", f"CLI error without a field: {message}"
    return "error", "cli:" + error_kind(message.partition(": ")[0])


def worker(seed: int) -> None:
    """Read case indices from stdin, answer one JSON line per case."""
    for line in sys.stdin:
        index = int(line)
        with tempfile.TemporaryDirectory() as folder:
            status, detail = run_case(make_case(seed, index), folder)
        print(json.dumps({"index": index, "status": status, "detail": detail}), flush=True)


# ---------------------------------------------------------------------------------------------
# The driver


class Worker:
    def __init__(self, seed: int):
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        self.process = subprocess.Popen(
            [sys.executable, os.path.abspath(__file__), "--worker", "--seed", str(seed)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,  # library warnings; a crash is recorded from the exit
            text=True,
            env=env,
        )

    def run(self, index: int, timeout: float) -> dict | None:
        """The worker's answer, or None if it died or took longer than ``timeout`` seconds."""
        import selectors

        try:
            self.process.stdin.write(f"{index}\n")
            self.process.stdin.flush()
        except BrokenPipeError:
            return None
        selector = selectors.DefaultSelector()
        selector.register(self.process.stdout, selectors.EVENT_READ)
        if not selector.select(timeout):
            return None
        line = self.process.stdout.readline()
        return json.loads(line) if line else None

    def stop(self) -> None:
        self.process.kill()
        self.process.wait()


def drive(seed: int, scenes: int, timeout: float, first_timeout: float) -> int:
    counts, errors, crashes = Counter(), Counter(), []
    worker_ = Worker(seed)
    started = time.time()
    for index in range(scenes):
        answer = worker_.run(index, first_timeout if index == 0 else timeout)
        if answer is None:
            worker_.stop()
            crashes.append((index, "worker died or hung"))
            counts["crash"] += 1
            worker_ = Worker(seed)
            continue
        counts[answer["status"]] += 1
        if answer["status"] == "error":
            errors[answer["detail"]] += 1
        elif answer["status"] == "crash":
            crashes.append((index, answer["detail"]))
    worker_.stop()
    for index, detail in crashes[:20]:
        print(
            f"crash in case {index}: {detail}  (replay: python tools/fuzz.py --seed {seed} --replay {index})"
        )
    print(f"time: {time.time() - started:.0f} s, seed: {seed}")
    kinds = dict(sorted(errors.items()))
    print(f"scenes: {scenes}, ok: {counts['ok']}, errors by kind: {kinds}, crashes: {len(crashes)}")
    return 1 if crashes else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds one case may take")
    parser.add_argument("--replay", type=int, help="print case INDEX and run it here")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.worker:
        worker(args.seed)
        return 0
    if args.replay is not None:
        case = make_case(args.seed, args.replay)
        print(json.dumps(case, indent=1, default=str))
        with tempfile.TemporaryDirectory() as folder:
            print(run_case(case, folder))
        return 0
    # The first case also compiles the kernels (or loads them from the cache).
    return drive(args.seed, args.scenes, args.timeout, first_timeout=max(args.timeout, 600.0))


if __name__ == "__main__":
    sys.exit(main())
