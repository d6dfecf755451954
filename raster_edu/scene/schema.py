"""Scenes: a TOML file (or a dict of the same shape), validated into a :class:`Scene`.

Every key has a default, so ``load_scene({})`` is a lit icosphere. Unknown keys and bad values
are a ``SceneError`` (a ``ValueError``) naming the key (``material.shininess: -1.0 must be >= 0``).

The ``[material]`` table holds the lighting equation's coefficients (``color``,
``specular_color``, ``ka``, ``kd``, ``ks``, read by every model) and the parameters of the chosen
reflection model (:data:`raster_edu.shade.reflection.MODEL_KEYS`); a parameter the model does not read
is an error, and defaults (:data:`raster_edu.scene.materials.MATERIAL_PARAMETERS`) fill in only
the ones it reads. Lights are checked in :mod:`raster_edu.scene.lights`.
"""

from __future__ import annotations

import copy
import inspect
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from functools import lru_cache
from pathlib import Path

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.scene import meshes, shapes, snapshot, teapot, transforms
from raster_edu.scene.bundled import bundled_scene, bundled_scenes
from raster_edu.scene.choices import (
    AMBIENT_OCCLUSION,
    ANTIALIASING,
    FRESNEL,
    INTERPOLATIONS,
    METHODS,
    MODEL_KEYS,
    MODELS,
    RADIOSITY_DISPLAYS,
    RADIOSITY_EMITTER_FORM_FACTORS,
    RADIOSITY_SOLVERS,
    RASTERIZERS,
    SAMPLE_COUNTS,
    SHADING_MODES,
    SHADOW_METHODS,
    TONE_MAPPINGS,
)
from raster_edu.scene.lights import validate_lights
from raster_edu.scene.materials import MATERIAL_PARAMETERS, validate_material
from raster_edu.scene.mesh_files import load_mesh
from raster_edu.scene.validation import (
    as_bool,
    as_choice,
    as_color,
    as_direction,
    as_int,
    as_number,
    as_vector,
    check_image_size,
    check_keys,
    check_regular_file,
)

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

PRIMITIVES = {
    "icosphere": meshes.icosphere,
    "uv_sphere": meshes.uv_sphere,
    "cube": meshes.cube,
    "plane": meshes.plane,
    "torus_knot": meshes.torus_knot,
    "teapot": teapot.teapot,
    "hose": meshes.hose,
}
MESH_PLACEMENT = ("translate", "rotate_deg", "scale")

DEFAULTS: dict = {
    "image": {"width": 512, "height": 512, "background": [0.0, 0.0, 0.0]},
    "camera": {
        "eye": [0.0, 0.0, 3.0],
        "target": [0.0, 0.0, 0.0],
        "up": [0.0, 1.0, 0.0],
        "projection": "perspective",
        "fov_y": 45.0,
        "near": 0.1,
        "far": 100.0,
        "height": 2.0,
    },
    "mesh": {
        "primitive": "icosphere",
        "translate": [0.0, 0.0, 0.0],
        "rotate_deg": [0.0, 0.0, 0.0],
        "scale": 1.0,
    },
    "material": {
        "color": [0.8, 0.3, 0.2],
        "specular_color": [1.0, 1.0, 1.0],
        "ka": 0.1,
        "kd": 0.7,
        "ks": 0.5,
        "emission": [0.0, 0.0, 0.0],
    },
    "lights": [
        {"type": "ambient", "color": [1.0, 1.0, 1.0], "intensity": 1.0},
        {
            "type": "point",
            "position": [2.0, 2.0, 3.0],
            "color": [1.0, 1.0, 1.0],
            "intensity": 1.0,
            "attenuation": [1.0, 0.0, 0.0],
        },
    ],
    "render": {
        "shading": "phong",
        "model": "blinn-phong",
        "rasterizer": "barycentric",
        "interpolation": "perspective",
        "cull_backfaces": False,
        "gamma": 1.0,
        "shadows": False,
        "shadow_map_size": 512,
        "shadow_bias": [0.002, 2.0],
        "pcf": 3,
        "output": "color",
        "tone_mapping": "none",
        # anti-aliasing of the rasterizer (raster_edu.raster.samples): "ssaa" or "msaa" at
        # `samples` samples per pixel, the standard patterns of 1, 2, 4, 8 or 16
        "antialiasing": "none",
        # the ray tracer's (raster_edu.raytrace): samples per pixel (k x k), bounces, Fresnel
        "method": "raster",
        # ambient occlusion (raster_edu.gi.occlusion): as a factor on the ambient term (none,
        # ray-traced, screen-space), rays per point, and the longest one that counts as hidden
        # (world units)
        "ambient_occlusion": "none",
        "ao_samples": 64,
        "ao_distance": 1.0,
        # samples per pixel: the ray tracer's k x k grid, the path tracer's paths, or the
        # anti-aliasing samples (4 when antialiasing is on and samples is not given)
        "samples": 1,
        "max_depth": 5,
        "fresnel": "exact",
    },
    # Radiosity (render.method = "radiosity"): patches is roughly how many the surfaces are cut
    # into, hemicube the side of each hemicube face in pixels, tolerance the largest change of a
    # patch's radiance (relative to the brightest) at which the solver stops.
    "radiosity": {
        "patches": 2000,
        "hemicube": 64,
        "solver": "gauss-seidel",
        "tolerance": 1e-6,
        "max_iterations": 1000,
        "display": "gouraud",
        # the form factors to emitting patches: by rays, area to area, or the hemicube's own
        "emitter_form_factors": "ray-cast",
    },
    # [[objects]]: each a [mesh]-like table with its own material sub-table (see _objects).
    "objects": [],
}
DEFAULT_AA_SAMPLES = 4  # render.samples when render.antialiasing is on and samples is not given
MAX_PIXEL_SAMPLES = 4096  # 64 x 64 rays per pixel (a path-traced reference takes hundreds)
MAX_DEPTH = 16  # bounces of reflected and refracted rays
OUTPUTS = (
    "color",
    "ambient",
    "diffuse",
    "specular",
    "normals",
    "depth",
    "face_id",
    "ambient_occlusion",
    "light:N",
)


_DERIVED_KEPT = 16  # scenes made by with_values that a scene remembers (render overrides)


@dataclass(frozen=True, repr=False)
class Scene:
    """A validated scene: plain dicts per section, every key present, plus the scene's folder
    (mesh files are found relative to it).

    Attributes
    ----------
    image, camera, mesh, material, render : dict
        The scene file's tables, completed with their defaults (see the scene-file reference).
    lights : list of dict
        One dict per ``[[lights]]`` table, in the file's order.
    base_dir : str
        The folder mesh files are found relative to.
    """

    image: dict
    camera: dict
    mesh: dict
    material: dict
    lights: list
    render: dict
    base_dir: str = "."
    radiosity: dict = field(default_factory=lambda: copy.deepcopy(DEFAULTS["radiosity"]))
    # () for a one-object scene ([mesh] + [material]); else one {"mesh", "material", "model",
    # "own_model"} dict per [[objects]] table (own_model: its material names the model, else it
    # follows render.model), and mesh/material above describe the merged whole.
    objects: tuple = ()

    def __repr__(self) -> str:
        # One line a student can read in a notebook, not the six dicts in full.
        mesh = self.mesh.get("primitive") if "file" not in self.mesh else self.mesh["file"]
        if "vertices" in self.mesh:
            mesh = f"{len(self.mesh['vertices'])} vertices"
        if self.objects:
            mesh = f"of {len(self.objects)} objects"
        lights = ", ".join(light["type"] for light in self.lights) or "no lights"
        r = self.render
        return (
            f"Scene({self.image['width']}×{self.image['height']}, mesh {mesh}, {r['shading']} shading, "
            f"{r['model']} model, lights: {lights})"
        )

    def as_dict(self) -> dict:
        """The scene as a plain dict that :func:`load_scene` accepts."""
        data = {
            "image": self.image,
            "camera": self.camera,
            "mesh": self.mesh,
            "material": self.material,
            "lights": self.lights,
            "render": self.render,
            "radiosity": self.radiosity,
        }
        if self.objects:
            del data["mesh"], data["material"]
            data["objects"] = [
                {
                    **obj["mesh"],
                    "material": {**obj["material"], **({"model": obj["model"]} if obj["own_model"] else {})},
                }
                for obj in self.objects
            ]
        return copy.deepcopy(data)

    def with_values(self, changes: Mapping[str, object]) -> Scene:
        """A new scene with dotted keys replaced, e.g. ``{"render.shading": "gouraud"}``.

        Every value is checked again, unless the scene still holds exactly the values it was
        validated with (:meth:`unchanged`): then no changes give the scene itself, and changes
        made before give the scene they made then (:mod:`raster_edu.scene.snapshot`).
        """
        key = snapshot.changes_key(changes)
        if self.unchanged():
            if not changes:
                return self
            made = self._derived.get(key) if key is not None else None
            if made is not None and made.unchanged():
                return made
        made = self._with_values(changes)
        if key is not None and self.unchanged():
            if len(self._derived) >= _DERIVED_KEPT:
                self._derived.pop(next(iter(self._derived)))
            self._derived[key] = made
        return made

    def unchanged(self) -> bool:
        """True while the scene's dicts hold exactly the values :func:`load_scene` checked."""
        checked = getattr(self, "_checked", None)
        return checked is not None and snapshot.same(self._values(), checked)

    def _values(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def _with_values(self, changes: Mapping[str, object]) -> Scene:
        data = self.as_dict()
        for dotted, value in changes.items():
            section, dot, key = dotted.partition(".") if isinstance(dotted, str) else ("", "", "")
            if not section or (dot and not key):
                shown = str(dotted)[:80] or "key"
                raise SceneError(f"{shown}: not a scene key (write section.key, e.g. render.shading)")
            if section not in data:
                check_keys({section: None}, data, "scene")
            if not key:
                data[section] = value
            elif section == "lights":
                index, _, light_key = key.partition(".")
                if not index.isdigit() or int(index) >= len(data["lights"]) or not light_key:
                    raise SceneError(f"{dotted}: name a light as lights.N.key with N < {len(data['lights'])}")
                data["lights"][int(index)][light_key] = value
            elif section == "objects":
                _set_object_key(data["objects"], dotted, key, value)
            else:
                data[section][key] = value
        if any(str(dotted).endswith("model") for dotted in changes):
            _keep_material_of_model(data, changes)
        if "render.antialiasing" in changes and "render.samples" not in changes:
            _default_samples(data)
        return load_scene(data, base_dir=self.base_dir)

    @property
    def size(self) -> tuple[int, int]:
        return self.image["width"], self.image["height"]

    def view_matrix(self) -> np.ndarray:
        cam = self.camera
        return _matrix(transforms.look_at, cam["eye"], cam["target"], cam["up"])

    def projection_matrix(self) -> np.ndarray:
        cam = self.camera
        aspect = self.image["width"] / self.image["height"]
        if cam["projection"] == "orthographic":
            return _matrix(transforms.orthographic, cam["height"], aspect, cam["near"], cam["far"])
        return _matrix(transforms.perspective, cam["fov_y"], aspect, cam["near"], cam["far"])

    def model_matrix(self) -> np.ndarray:
        mesh = self.mesh
        return _matrix(transforms.model_matrix, mesh["translate"], mesh["rotate_deg"], mesh["scale"])

    def build_mesh(self) -> meshes.Mesh:
        """The object-space mesh (primitives and files are built once and cached). A scene of
        ``[[objects]]`` gives all of them merged, each placed in the world (its model matrix
        applied, so :meth:`model_matrix` is the identity), faces in object order."""
        if self.objects:
            return merge_meshes([self.object_mesh(i) for i in range(len(self.objects))])
        return self.mesh_of(self.mesh)

    def placements(self) -> list[tuple[dict, dict, np.ndarray]]:
        """``(mesh table, material, model matrix)`` of every object (the one ``[mesh]`` of a
        one-object scene, or each ``[[objects]]`` table), in order."""
        if not self.objects:
            return [(self.mesh, self.material, self.model_matrix())]
        return [
            (
                o["mesh"],
                o["material"],
                _matrix(transforms.model_matrix, *(o["mesh"][k] for k in MESH_PLACEMENT)),
            )
            for o in self.objects
        ]

    def object_materials(self) -> list[tuple[dict, str]]:
        """``(material, reflection model name)`` of every object, in order: ``[material]`` with
        ``render.model`` in a one-object scene, else each object's own."""
        if not self.objects:
            return [(self.material, self.render["model"])]
        return [(o["material"], o["model"]) for o in self.objects]

    def object_label(self, index: int) -> str:
        """``objects[1] (icosphere)``, or ``mesh (teapot)`` in a one-object scene: the table and
        what it is made of (a primitive, a shape, a file or inline vertices)."""
        spec = self.placements()[index][0]
        made_of = spec.get("primitive") or spec.get("shape") or spec.get("file") or "inline vertices"
        return f"{'objects[' + str(index) + ']' if self.objects else 'mesh'} ({made_of})"

    def face_objects(self) -> np.ndarray:
        """``(F,) int32``: the object of each face of :meth:`build_mesh` (objects' faces are
        merged in object order)."""
        counts = self.object_face_counts()
        return np.repeat(np.arange(len(counts), dtype=np.int32), counts)

    def object_mesh(self, index: int) -> meshes.Mesh:
        """Object ``index`` of a ``[[objects]]`` scene, in world space."""
        spec, _, model = self.placements()[index]
        mesh = self.mesh_of(spec)
        return meshes.Mesh(
            transforms.transform_points(model, mesh.vertices)[:, :3],
            mesh.faces,
            transforms.transform_normals(transforms.normal_matrix(model), mesh.normals),
            mesh.uv_source,  # placing the mesh moves no texture coordinate: computed when read
        )

    def object_face_counts(self) -> np.ndarray:
        """``(k,) int64``: how many faces each object has (one entry for a one-object scene)."""
        if not self.objects:
            return np.array([len(self.build_mesh().faces)])
        return np.array([len(self.mesh_of(obj["mesh"]).faces) for obj in self.objects])

    def mesh_of(self, table: dict) -> meshes.Mesh:
        """The object-space mesh a validated mesh table describes (built once and cached)."""
        spec = {k: v for k, v in table.items() if k not in MESH_PLACEMENT}
        if "file" in spec:
            path = os.path.abspath(os.path.join(self.base_dir, spec["file"]))
            return _cached_file(path, _file_version(path))
        if "shape" in spec:
            return _cached_shape(tuple(sorted((k, type(v).__name__, _freeze(v)) for k, v in spec.items())))
        if "vertices" in spec:
            return meshes.triangle(spec["vertices"], spec.get("faces"), spec.get("normals"))
        # The type is part of the key: lru_cache finds True == 1, so a cached subdivisions = 1
        # would otherwise answer for subdivisions = true (which the primitive rejects).
        params = tuple(sorted((k, type(v).__name__, _freeze(v)) for k, v in spec.items() if k != "primitive"))
        return _cached_primitive(spec["primitive"], params)


def _set_object_key(objects: list, dotted: str, key: str, value) -> None:
    """``objects.N.key`` (a mesh key of object N) or ``objects.N.material.key`` (its material)."""
    index, _, object_key = key.partition(".")
    if not index.isdigit() or int(index) >= len(objects) or not object_key:
        raise SceneError(
            f"{dotted}: name an object's key as objects.N.key or objects.N.material.key "
            f"with N < {len(objects)}"
        )
    table = objects[int(index)]
    part, _, material_key = object_key.partition(".")
    if part == "material" and material_key:
        table.setdefault("material", {})[material_key] = value
    else:
        table[object_key] = value


def _keep_material_of_model(data: dict, changes: Mapping[str, object]) -> None:
    """After a change of ``render.model`` or of an object's ``objects.N.material.model``, drop the
    old model's parameters that the new model does not read (a comparison across models keeps
    the colours and the shared parameters); parameters set in the same ``changes`` stay, and are
    validated against the new model."""
    render_model = data["render"].get("model") if isinstance(data.get("render"), dict) else None
    # (material, its model, the prefix of its keys in changes): [material], and every object's
    # (which follows render.model where its material names none)
    materials = [(data.get("material"), render_model, "material.")]
    for i, obj in enumerate(data.get("objects", [])):
        material = obj.get("material") if isinstance(obj, dict) else None
        if isinstance(material, dict):
            materials.append((material, material.get("model", render_model), f"objects.{i}.material."))
    for material, model, prefix in materials:
        if not isinstance(material, dict) or not isinstance(model, str):
            continue  # a bad model (say, a list) is reported by load_scene, naming its field
        if f"{prefix}model" not in changes and ("model" in material or "render.model" not in changes):
            continue  # its model did not change
        reads = set(MODEL_KEYS.get(model, ()))
        for key in list(material):
            if key in MATERIAL_PARAMETERS and key not in reads and f"{prefix}{key}" not in changes:
                del material[key]


def _default_samples(data: dict) -> None:
    """Anti-aliasing switched on by a change, with ``samples`` at its plain default of 1 (one
    sample: no anti-aliasing at all), takes the anti-aliasing default instead; a change that
    names both keeps both."""
    render = data.get("render")
    if isinstance(render, dict) and render.get("samples") == 1:
        del render["samples"]


def _freeze(value):
    return tuple(value) if isinstance(value, list) else value


def _matrix(make, *args) -> np.ndarray:
    """``make(*args)``, a scene's 4×4 matrix, remembered for the same arguments: the matrix
    functions check their arguments again (as :func:`load_scene` did), which cost a render of a
    small image more Python time than its kernels. A copy, so that no caller changes the cache."""
    key = tuple((type(a).__name__, _freeze(a)) for a in args)
    try:
        hash(key)
    except TypeError:  # an array where the scene file holds lists: not remembered
        return make(*args)
    return _cached_matrix(make, key).copy()


@lru_cache(maxsize=64)
def _cached_matrix(make, typed_args: tuple) -> np.ndarray:
    return make(*(list(value) if isinstance(value, tuple) else value for _, value in typed_args))


def _file_version(path: str) -> tuple:
    """What changes whenever the file at ``path`` does: a file replaced by another (a new inode)
    or rewritten in place (size, and the change time, which no program can set back — unlike
    the modification time, which an editor or ``touch -d`` may restore)."""
    try:
        info = os.stat(path)
    except OSError:
        return ()  # load_mesh reports what is wrong with the path
    return info.st_dev, info.st_ino, info.st_size, info.st_mtime_ns, info.st_ctime_ns


@lru_cache(maxsize=16)
def _cached_primitive(name: str, params: tuple) -> meshes.Mesh:
    return meshes.read_only(PRIMITIVES[name](**{key: value for key, _, value in params}))


@lru_cache(maxsize=8)
def _cached_shape(spec: tuple) -> meshes.Mesh:
    return meshes.read_only(shapes.tessellate({key: value for key, _, value in spec}))


@lru_cache(maxsize=8)
def _cached_file(path: str, version: tuple) -> meshes.Mesh:
    return meshes.read_only(load_mesh(path))


def load_scene(source, base_dir: str | os.PathLike | None = None) -> Scene:
    """A validated :class:`Scene` from a TOML file path, the name of an example scene that ships
    with the package (``"teapot"``; :func:`raster_edu.scene.bundled.bundled_scenes`), a dict, or
    a Scene (returned as is). A file of that name in the current folder comes first.

    Parameters
    ----------
    source : str, os.PathLike, Mapping or Scene
        A ``.toml`` scene file, a bundled scene's name, a dict of the same shape (``{}`` is the
        default scene), or a Scene.
    base_dir : str or os.PathLike, optional
        The folder mesh files are found in (default: the scene file's folder, or ``"."``).

    Returns
    -------
    Scene
        Every key present, every value checked.

    Raises
    ------
    ValueError
        For an unknown key or a bad value, naming the key (``material.shininess: -1.0 must be >= 0``).
    """
    if isinstance(source, Scene):
        return source
    if isinstance(source, str) and not os.path.exists(source) and bundled_scene(source) is not None:
        return load_scene(bundled_scene(source), base_dir=base_dir)
    if isinstance(source, (str, os.PathLike)):
        return load_scene(
            _read_toml(Path(source)), base_dir=Path(source).parent if base_dir is None else base_dir
        )
    if not isinstance(source, Mapping):
        raise SceneError(f"scene: expected a TOML path or a dict, got {type(source).__name__}")
    check_keys(source, DEFAULTS, "scene")
    render = _render(source.get("render", {}))  # first: the model decides the material keys
    objects = _objects(source, render["model"])
    scene = Scene(
        image=_image(source.get("image", {})),
        camera=_camera(source.get("camera", {})),
        mesh=_mesh(source.get("mesh", {})) if not objects else _placed_at_origin(),
        material=(
            validate_material(source.get("material", {}), render["model"], DEFAULTS["material"])
            if not objects
            else copy.deepcopy(objects[0]["material"])
        ),
        lights=validate_lights(source.get("lights", DEFAULTS["lights"])),
        render=render,
        base_dir=os.fspath(base_dir) if base_dir is not None else ".",
        radiosity=_radiosity(source.get("radiosity", {})),
        objects=objects,
    )
    index = light_output_index(scene.render["output"])
    if index is not None and index >= len(scene.lights):
        raise SceneError(
            f"render.output: {scene.render['output']!r} names no light; the scene has "
            f"{len(scene.lights)} (light:0 .. light:{len(scene.lights) - 1})"
        )
    scene.view_matrix()  # camera errors surface now, not at render time
    scene.projection_matrix()
    object.__setattr__(scene, "_checked", snapshot.snapshot(scene._values()))
    object.__setattr__(scene, "_derived", {})
    return scene


def _read_toml(path: Path) -> dict:
    """The tables of a scene file; a missing, mis-named, unreadable or empty file is a SceneError."""
    if not os.path.lexists(path):
        raise SceneError(
            f"scene: file {str(path)!r} does not exist (example scenes: {', '.join(bundled_scenes())})"
        )
    check_regular_file(path, "scene")
    if path.suffix.lower() != ".toml":
        raise SceneError(f"scene: {str(path)!r} is not a scene file (expected a .toml file)")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        where = f"{error.reason} at byte {error.start}"
        raise SceneError(f"scene: {str(path)!r} is not valid TOML: not UTF-8 text ({where})") from None
    except OSError as error:
        raise SceneError(f"scene: cannot read {str(path)!r}: {error.strerror or error}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SceneError(f"scene: {str(path)!r} is not valid TOML: {error}") from None
    except RecursionError:  # tomllib parses nested arrays and inline tables recursively
        raise SceneError(f"scene: {str(path)!r} nests arrays or tables too deeply to read") from None
    if not data:
        # load_scene({}) is the default scene, but an empty *file* is almost always a mistake
        # (a truncated save, the wrong file), so it is not silently rendered as a sphere.
        raise SceneError(f"scene: {str(path)!r} is empty (expected tables such as [mesh] or [camera])")
    return data


def _section(table, name: str) -> dict:
    check_keys(table, DEFAULTS[name], name)
    return {**copy.deepcopy(DEFAULTS[name]), **table}


def _image(table) -> dict:
    t = _section(table, "image")
    width, height = check_image_size(t["width"], t["height"])
    return {
        "width": width,
        "height": height,
        "background": as_color(t["background"], "image.background").tolist(),
    }


def _camera(table) -> dict:
    t = _section(table, "camera")
    cam = {key: as_vector(t[key], 3, f"camera.{key}").tolist() for key in ("eye", "target")}
    cam["up"] = as_direction(t["up"], "camera.up").tolist()
    cam["projection"] = as_choice(t["projection"], ("perspective", "orthographic"), "camera.projection")
    # A field of view under a thousandth of a degree or a view narrower than 1e-6 would scale
    # clip coordinates past float32's range.
    cam["fov_y"] = as_number(t["fov_y"], "camera.fov_y", minimum=1e-3, maximum=180.0)
    cam["near"] = as_number(t["near"], "camera.near")
    cam["far"] = as_number(t["far"], "camera.far")
    cam["height"] = as_number(t["height"], "camera.height", minimum=1e-6)
    return cam


def _mesh(table, field: str = "mesh") -> dict:
    if not isinstance(table, Mapping):
        raise SceneError(f"{field}: expected a table of keys")
    sources = [key for key in ("primitive", "file", "vertices", "shape") if key in table]
    if len(sources) > 1:
        raise SceneError(
            f"{field}: give only one of primitive, file, vertices or shape (got {', '.join(sources)})"
        )
    t = {**copy.deepcopy(DEFAULTS["mesh"]), **table}
    if sources and sources[0] != "primitive":
        del t["primitive"]
    if "file" in t:
        allowed = {"file", *MESH_PLACEMENT}
        if not isinstance(t["file"], str):
            raise SceneError(f"{field}.file: {t['file']!r} must be a path string")
    elif "vertices" in t:
        allowed = {"vertices", "faces", "normals", *MESH_PLACEMENT}
    elif "shape" in t:
        shape = shapes.validate_shape(t)
        check_keys(t, ["shape", *shapes.SHAPE_KEYS[shape["shape"]], *MESH_PLACEMENT], field)
        t = {**t, **shape}
        allowed = set(t)
    else:
        name = as_choice(t["primitive"], PRIMITIVES, f"{field}.primitive")
        parameters = inspect.signature(PRIMITIVES[name]).parameters
        allowed = {"primitive", *MESH_PLACEMENT, *parameters}
        for key in parameters:
            # Every primitive parameter is one number; the primitive itself checks its range.
            if key in t and isinstance(t[key], (list, tuple, Mapping)):
                raise SceneError(f"{field}.{key}: {t[key]!r} must be a single number")
    check_keys(t, sorted(allowed), field)
    t["translate"] = as_vector(t["translate"], 3, f"{field}.translate").tolist()
    t["rotate_deg"] = as_vector(t["rotate_deg"], 3, f"{field}.rotate_deg").tolist()
    transforms.model_matrix(t["translate"], t["rotate_deg"], t["scale"])  # validates scale
    return t


def _objects(source: Mapping, default_model: str) -> tuple:
    """The ``[[objects]]`` tables, each checked like ``[mesh]`` (its ``material`` sub-table like
    ``[material]``, for the model it names or ``render.model``); () when there are none."""
    tables = source.get("objects", [])
    if isinstance(tables, Mapping) or not isinstance(tables, (list, tuple)):
        raise SceneError("objects: expected a list of tables ([[objects]] in a scene file)")
    if not tables:
        return ()
    if "mesh" in source or "material" in source:
        raise SceneError("objects: give [[objects]] or [mesh] + [material], not both")
    objects = []
    for i, table in enumerate(tables):
        field = f"objects[{i}]"
        if not isinstance(table, Mapping) or not isinstance(table.get("material", {}), Mapping):
            raise SceneError(f"{field}: expected a table of keys with a material sub-table")
        material = dict(table.get("material", {}))
        own_model = "model" in material
        model = as_choice(material.pop("model", default_model), MODELS, f"{field}.material.model")
        mesh = _mesh({k: v for k, v in table.items() if k != "material"}, field)
        material = validate_material(material, model, DEFAULTS["material"], section=f"{field}.material")
        objects.append({"mesh": mesh, "material": material, "model": model, "own_model": own_model})
    return tuple(objects)


def _placed_at_origin() -> dict:
    """The ``mesh`` entry of a scene of objects: their merged mesh is already in world space."""
    return {"objects": True, "translate": [0.0, 0.0, 0.0], "rotate_deg": [0.0, 0.0, 0.0], "scale": 1.0}


def merge_meshes(parts: list) -> meshes.Mesh:
    """One mesh of several: vertices stacked, each part's faces offset by the vertices before it,
    the parts' UVs concatenated when they are first read."""
    offsets = np.cumsum([0] + [len(part.vertices) for part in parts[:-1]])
    sources = [part.uv_source for part in parts]  # not the parts: their vertices can go
    return meshes.Mesh(
        np.concatenate([part.vertices for part in parts]),
        np.concatenate([part.faces + offset for part, offset in zip(parts, offsets)]).astype(np.int32),
        np.concatenate([part.normals for part in parts]),
        meshes.lazy_uvs(lambda: np.concatenate([meshes.uvs_of(source) for source in sources])),
    )


def _radiosity(table) -> dict:
    t = _section(table, "radiosity")
    return {
        "patches": as_int(t["patches"], "radiosity.patches", 1, 200_000),
        "hemicube": as_int(t["hemicube"], "radiosity.hemicube", 8, 1024),
        "solver": as_choice(t["solver"], RADIOSITY_SOLVERS, "radiosity.solver"),
        "tolerance": as_number(t["tolerance"], "radiosity.tolerance", minimum=1e-12, maximum=1.0),
        "max_iterations": as_int(t["max_iterations"], "radiosity.max_iterations", 1, 1_000_000),
        "display": as_choice(t["display"], RADIOSITY_DISPLAYS, "radiosity.display"),
        "emitter_form_factors": as_choice(
            t["emitter_form_factors"], RADIOSITY_EMITTER_FORM_FACTORS, "radiosity.emitter_form_factors"
        ),
    }


def _render(table) -> dict:
    t = _section(table, "render")
    gamma = t["gamma"]
    if gamma != "srgb":
        gamma = as_number(gamma, "render.gamma", minimum=0.0, exclusive_minimum=True)
    render = {
        "shading": SHADING_MODES[as_choice(t["shading"], SHADING_MODES, "render.shading")],
        "model": as_choice(t["model"], MODELS, "render.model"),
        "rasterizer": as_choice(t["rasterizer"], RASTERIZERS, "render.rasterizer"),
        "interpolation": as_choice(t["interpolation"], INTERPOLATIONS, "render.interpolation"),
        "cull_backfaces": as_bool(t["cull_backfaces"], "render.cull_backfaces"),
        "gamma": gamma,
        "shadows": _shadows(t["shadows"]),
        "shadow_map_size": as_int(t["shadow_map_size"], "render.shadow_map_size", 16, 4096),
        "shadow_bias": _shadow_bias(t["shadow_bias"]),
        "pcf": _pcf(t["pcf"]),
        "output": _output(t["output"]),
        "tone_mapping": as_choice(t["tone_mapping"], TONE_MAPPINGS, "render.tone_mapping"),
        **_ray_options(t, given_samples="samples" in table),
    }
    antialiased = render["antialiasing"] != "none" and render["method"] == "raster"
    if render["shadows"] == "volume" and antialiased:
        raise SceneError(
            f"render.antialiasing: {render['antialiasing']!r} does not combine with render.shadows = "
            "'volume' yet (the stencil counts one sample per pixel); use render.shadows = 'map' or "
            "render.antialiasing = 'none'"
        )
    if render["ambient_occlusion"] != "none" and antialiased:
        raise SceneError(
            f"render.ambient_occlusion: {render['ambient_occlusion']!r} does not combine with "
            "render.antialiasing yet (AO is measured once per pixel); use render.antialiasing = 'none'"
        )
    return render


def _ray_options(t: dict, given_samples: bool = True) -> dict:
    """``method``, ``antialiasing``, ``ambient_occlusion`` (not with radiosity or path tracing),
    ``ao_samples``, ``ao_distance``, ``samples`` (per pixel: a square, a k x k grid, for the ray
    tracer; a standard pattern's count for the rasterizer's anti-aliasing, 4 if not given),
    ``max_depth``, ``fresnel``."""
    method = as_choice(t["method"], METHODS, "render.method")
    antialiasing = as_choice(t["antialiasing"], ANTIALIASING, "render.antialiasing")
    if antialiasing != "none" and not given_samples:
        t = {**t, "samples": DEFAULT_AA_SAMPLES}
    samples = as_int(t["samples"], "render.samples", 1, MAX_PIXEL_SAMPLES)
    if antialiasing != "none" and method == "raster":
        if samples not in SAMPLE_COUNTS:
            raise SceneError(
                f"render.samples: {samples} is not a sample count of render.antialiasing "
                f"{antialiasing!r}; the standard patterns have {', '.join(map(str, SAMPLE_COUNTS))}"
            )
    elif round(np.sqrt(samples)) ** 2 != samples:
        raise SceneError(
            f"render.samples: {samples} must be a square number (1, 4, 9, ...): a k x k grid in each pixel"
        )
    occlusion = as_choice(t["ambient_occlusion"], AMBIENT_OCCLUSION, "render.ambient_occlusion")
    if occlusion != "none" and method in ("radiosity", "pathtrace"):
        raise SceneError(
            f"render.ambient_occlusion: {occlusion!r} weighs the ambient term, and render.method "
            f"{method!r} has none (it finds the light bouncing between surfaces itself); use "
            "ambient_occlusion = 'none', or output = 'ambient_occlusion' to see the AO"
        )
    return {
        "method": method,
        "antialiasing": antialiasing,
        "ambient_occlusion": occlusion,
        "ao_samples": as_int(t["ao_samples"], "render.ao_samples", 1, 4096),
        "ao_distance": as_number(t["ao_distance"], "render.ao_distance", minimum=0.0, exclusive_minimum=True),
        "samples": samples,
        "max_depth": as_int(t["max_depth"], "render.max_depth", 0, MAX_DEPTH),
        "fresnel": as_choice(t["fresnel"], FRESNEL, "render.fresnel"),
    }


def _shadows(value) -> bool | str:
    """``False`` (no cast shadows: ``false`` or ``"none"``), ``"map"`` (also ``true``) or
    ``"volume"``. Off stays ``False``, so ``if render["shadows"]`` still reads "any shadows"."""
    if isinstance(value, str):
        method = as_choice(value, SHADOW_METHODS, "render.shadows")
        return False if method == "none" else method
    if not isinstance(value, (bool, np.bool_)):
        raise SceneError(
            f"render.shadows: {value!r} must be true or false, or one of {', '.join(SHADOW_METHODS)}"
        )
    return "map" if value else False


def _shadow_bias(value) -> list:
    """``[constant, slope]`` (world units; slope in texels · tan θ), or one number for the constant."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = [value, 0.0]
    bias = as_vector(value, 2, "render.shadow_bias")
    if np.any(bias < 0):
        raise SceneError(f"render.shadow_bias: {bias.tolist()} must be >= 0 ([constant, slope])")
    return bias.tolist()


def _pcf(value) -> int:
    pcf = as_int(value, "render.pcf", 1, 15)
    if pcf % 2 == 0:
        raise SceneError(f"render.pcf: {pcf} must be odd (a block of pcf x pcf texels centred on the point)")
    return pcf


def _output(value) -> str:
    """One of :data:`OUTPUTS`; ``light:N`` names the scene light N (checked against the lights later)."""
    if isinstance(value, str) and value.startswith("light:") and value[6:].isdigit():
        return f"light:{int(value[6:])}"
    if value in OUTPUTS[:-1]:
        return value
    raise SceneError(f"render.output: {value!r} is not one of {', '.join(OUTPUTS)} (N: a light's number)")


def light_output_index(output: str) -> int | None:
    """N of a ``light:N`` output, else None."""
    return int(output[6:]) if output.startswith("light:") else None
