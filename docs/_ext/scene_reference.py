"""The scene-file reference, generated from the schema so that it cannot drift from the code.

Keys and defaults come from :data:`raster_edu.scene.schema.DEFAULTS`, the primitives' signatures,
:data:`raster_edu.scene.materials.MATERIAL_PARAMETERS` and :mod:`raster_edu.scene.lights`; the
accepted values are found by asking :func:`raster_edu.scene.schema.load_scene` itself: each key is
given a word and numbers far out of range, and its error messages are what the page reports
("must be >= 0", "is not one of ..."). A new check in the schema shows up here by itself.
"""

from __future__ import annotations

import inspect
import re

from generated import DOCS, heading, write_if_changed

from raster_edu.scene.choices import MODEL_KEYS, TEXTURE_FILTERS, TEXTURE_PATTERNS, TEXTURE_WRAPS
from raster_edu.scene.lights import LIGHT_DEFAULTS, LIGHT_KEYS
from raster_edu.scene.materials import MATERIAL_PARAMETERS, TEXTURE_PARAMETERS
from raster_edu.scene.schema import DEFAULTS, PRIMITIVES, load_scene
from raster_edu.scene.validation import MAX_MAGNITUDE

OUT = DOCS / "reference" / "scene_file.rst"
WORD = "not-a-word"
# The few keys whose meaning their name and default do not tell (types and ranges are generated).
NOTES = {
    "camera.projection": "``fov_y`` is read by perspective, ``height`` by orthographic",
    "camera.fov_y": "vertical field of view, degrees",
    "camera.height": "view height in world units (orthographic)",
    "mesh.rotate_deg": "about x, then y, then z",
    "mesh.scale": "one number or three",
    "render.shading": "``flat`` is the same mode as ``lambert``",
    "render.gamma": 'or ``"srgb"``; 1.0 is linear',
    "render.shadow_bias": "[constant, slope]: world units; slope × texel × tan θ",
    "render.pcf": "odd: a pcf × pcf block of shadow-map texels",
    "render.output": "``light:N``: light N's own contribution",
    "render.antialiasing": "``msaa`` shades once per pixel and triangle, ``ssaa`` every sample",
    "render.samples": "per pixel: the ray tracer's k², or 1, 2, 4, 8, 16 anti-aliasing samples (default 4)",
    "attenuation": '[constant, linear, quadratic] of 1/(c + l·d + q·d²), or ``"inverse-square"``',
    "direction": "where the light travels",
    "samples": "a square number k²: a k × k grid of cell centres",
    "ior": "instead of f0: f0 = ((ior − 1)/(ior + 1))²",
}


def rejection(scene: dict, set_value, value) -> str | None:
    """What ``load_scene`` (and the mesh build) says about ``value``, without the field's name."""
    try:
        load_scene(set_value(scene, value)).build_mesh()
    except ValueError as error:
        return str(error).split(": ", 1)[-1]
    return None


def type_name(default) -> str:
    if isinstance(default, bool):
        return "boolean"
    if isinstance(default, int):
        return "integer"
    if isinstance(default, float):
        return "number"
    if isinstance(default, str):
        return "string"
    if isinstance(default, list) and default and isinstance(default[0], list):
        return f"list of lists of {len(default[0])} numbers"
    if isinstance(default, list):
        return f"list of {len(default)} numbers"
    return "—"


def accepted(scene: dict, set_value, default) -> str:
    """The values ``load_scene`` accepts for one key, from the messages it gives for bad ones."""
    if isinstance(default, bool):
        return "``true`` or ``false``"
    if isinstance(default, str) or default is None:
        message = rejection(scene, set_value, WORD) or ""
        found = re.search(r"is not one of (.*?)(?: \(did you mean.*)?$", message)
        return (
            "one of " + ", ".join(f"``{word}``" for word in found.group(1).split(", "))
            if found
            else "a string"
        )
    if isinstance(default, list):
        probes = ([-1.0] * len(default), [1e300] * len(default))
        bounds = [_bound_text(rejection(scene, set_value, probe)) for probe in probes]
        return "; ".join(dict.fromkeys(bound for bound in bounds if bound)) or "any"
    huge = 10**9 if isinstance(default, int) else 1e300
    low = _bound_text(rejection(scene, set_value, -huge))
    high = _bound_text(rejection(scene, set_value, huge))
    if low and low == high:  # "between a and b" from both ends
        return low
    return ", ".join(bound for bound in (low, high) if bound) or "any"


def _bound_text(message: str | None) -> str | None:
    """``"-1e+300 must be >= 0"`` → ``"≥ 0"``; the blanket ±MAX_MAGNITUDE bound is left out."""
    if message is None:
        return None
    found = re.search(r"must (?:be |have )(.*)$", message)
    text = found.group(1) if found else message
    if f"{MAX_MAGNITUDE:g}" in text:
        return None
    return text.replace(">=", "≥").replace("<=", "≤")


def table(rows: list[tuple[str, str, str, str, str]]) -> str:
    lines = [".. list-table::\n   :header-rows: 1\n   :widths: 18 14 18 28 22\n"]
    for row in [("key", "type", "default", "accepted", "note"), *rows]:
        lines.append("   * - " + "\n     - ".join(cell or " " for cell in row))
    return "\n".join(lines) + "\n\n"


def literal(value) -> str:
    if value is None:
        return "(none)"
    if isinstance(value, bool):
        return f"``{str(value).lower()}``"
    if isinstance(value, str):
        return f'``"{value}"``'
    return f"``{value}``"


def setter(*path):
    """A function that sets ``scene[path...] = value`` in a copy of ``scene``."""

    def set_value(scene: dict, value) -> dict:
        import copy

        scene = copy.deepcopy(scene)
        target = scene
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
        return scene

    return set_value


def section_rows(name: str) -> list:
    rows = []
    for key, default in DEFAULTS[name].items():
        base = {name: {}}
        rows.append(
            (
                f"``{key}``",
                type_name(default),
                literal(default),
                accepted(base, setter(name, key), default),
                NOTES.get(f"{name}.{key}", ""),
            )
        )
    return rows


def mesh_text() -> str:
    text = heading("[mesh]", "-")
    text += (
        "\nOne of ``primitive`` (below), ``file`` (a mesh file trimesh reads — OBJ, PLY, STL, OFF, GLB —"
        " relative to the scene file) or inline ``vertices`` and ``faces``; then its placement.\n\n"
    )
    text += table(section_rows("mesh"))
    for primitive, build in PRIMITIVES.items():
        rows = []
        for key, parameter in inspect.signature(build).parameters.items():
            base = {"mesh": {"primitive": primitive}}
            default = parameter.default
            rows.append(
                (
                    f"``{key}``",
                    type_name(default),
                    literal(default),
                    accepted(base, setter("mesh", key), default),
                    "",
                )
            )
        text += f'``primitive = "{primitive}"``\n\n' + (table(rows) if rows else "No parameters.\n\n")
    return text


def material_text() -> str:
    text = heading("[material]", "-")
    text += "\nThe lighting equation's coefficients, read by every model:\n\n" + table(
        section_rows("material")
    )
    readers = {
        key: [model for model, keys in MODEL_KEYS.items() if key in keys] for key in MATERIAL_PARAMETERS
    }
    rows = []
    for key, (default, _) in MATERIAL_PARAMETERS.items():
        model = readers[key][0]
        base = {"render": {"model": model}, "material": {}}
        probe_default = default if default is not None else 1.5
        rows.append(
            (
                f"``{key}``",
                type_name(probe_default),
                literal(default),
                accepted(base, setter("material", key), probe_default),
                "read by " + ", ".join(readers[key]) + (f"; {NOTES[key]}" if key in NOTES else ""),
            )
        )
    text += (
        "The reflection models' parameters. A scene may give only those its ``render.model`` reads;"
        " any other is an error.\n\n" + table(rows)
    )
    text += (
        "Texture maps, accepted with every model: "
        + ", ".join(f"``{key}``" for key in TEXTURE_PARAMETERS)
        + ". A map is a path to an image (relative to the scene file) or a pattern table with"
        " ``pattern`` = "
        + " / ".join(f"``{name}``" for name in TEXTURE_PATTERNS)
        + " and ``size = [w, h]`` texels; ``texture_filter`` = "
        + " / ".join(f"``{name}``" for name in TEXTURE_FILTERS)
        + " (default ``trilinear``), ``texture_wrap`` = "
        + " / ".join(f"``{name}``" for name in TEXTURE_WRAPS)
        + " (default ``repeat``). See ``raster_edu/scene/texture_images.py`` and"
        " ``raster_edu/shade/textures.py``.\n\n"
    )
    return text


def lights_text() -> str:
    text = heading("[[lights]]", "-") + "\nA list of lights, each with a ``type``:\n\n"
    required = {"position": [0.0, 0.0, 2.0], "direction": [0.0, 0.0, -1.0], "normal": [0.0, 0.0, -1.0]}
    for kind, keys in LIGHT_KEYS.items():
        light = {"type": kind, **{k: v for k, v in required.items() if k in keys}}
        rows = []
        for key in sorted(keys - {"type"}):
            default = LIGHT_DEFAULTS.get(key)
            probe_default = default if default is not None else required[key]
            base = {"lights": [dict(light)]}
            rows.append(
                (
                    f"``{key}``",
                    type_name(probe_default),
                    literal(default) if default is not None else "required",
                    accepted(base, setter("lights", 0, key), probe_default),
                    NOTES.get(key, ""),
                )
            )
        text += f'``type = "{kind}"``\n\n' + table(rows)
    return text


def objects_text() -> str:
    return (
        heading("[[objects]]", "-")
        + "\nInstead of ``[mesh]`` and ``[material]``, a list of objects: each table takes the keys of"
        " ``[mesh]`` and a ``material`` sub-table with the keys of ``[material]`` and its own ``model``"
        " (default: ``render.model``, also when ``render.model`` is overridden). Each object is lit"
        " with its own material and model by every method, so one image can show models side by"
        " side (``scenes/several_objects.toml``). ``Frame.object_id`` holds each pixel's object"
        " (−1: background) and ``Frame.face_id`` the face within that object. In"
        " ``Scene.with_values`` an object's keys are ``objects.N.key`` and"
        " ``objects.N.material.key``.\n\n"
    )


def write_scene_reference(app) -> None:
    page = (
        heading("Scene files")
        + "\nA scene is a TOML file (or a dict of the same shape given to ``load_scene``). Every key has"
        " a default, so an empty table is a lit sphere; an unknown key or a bad value is a"
        " ``ValueError`` naming the key. This page is generated from the schema when the site is"
        " built: the accepted values are what ``load_scene`` itself accepts. Every number is also"
        f" bounded by ±{MAX_MAGNITUDE:g}.\n\n"
    )
    special = {"mesh": mesh_text, "material": material_text, "lights": lights_text, "objects": objects_text}
    for name in DEFAULTS:
        if name in special:
            page += special[name]()
        else:
            page += heading(f"[{name}]", "-") + "\n" + table(section_rows(name))
    page += "An example that sets every section, ``scenes/teapot.toml``:\n\n"
    page += ".. literalinclude:: ../../scenes/teapot.toml\n   :language: toml\n"
    write_if_changed(OUT, page)


def setup(app):
    app.connect("builder-inited", write_scene_reference)
    return {"parallel_read_safe": True}
