"""What the tracer sees: a list of objects — triangle meshes, spheres, planes, each with its
material — packed into flat arrays once per render.

A scene's ``[mesh]`` table, or each of its ``[[objects]]``, is one :class:`TracedObject`
(:func:`scene_objects`); lessons may pass their own lists.

Face ids: inside the kernels the triangles of all meshes are numbered first, then each sphere,
then each plane. :attr:`World.frame_ids` maps them to the ids a frame shows: each object's
faces after those of the objects before it, in object order, an analytic shape taking the first
id of its range (its tessellation's face count, so that ``[[objects]]`` frames split by
object as the rasterizer's do).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raster_edu.raytrace.bvh import Bvh, build_bvh
from raster_edu.scene import transforms
from raster_edu.scene.choices import MODELS
from raster_edu.scene.schema import Scene
from raster_edu.scene.shapes import plane_axes
from raster_edu.scene.transforms import normal_matrix, transform_normals, transform_points
from raster_edu.shade.lighting import pack_material
from raster_edu.shade.microfacet import f0_from_ior, ior_from_f0, metallic_material
from raster_edu.shade.reflection import material_params

# Columns of a row of World.optics.
O_REFLECTIVITY, O_TRANSPARENCY, O_IOR, O_F0, O_ABSORPTION = 0, 1, 2, 3, 4  # absorption: 3 values
O_MODEL = 7  # the reflection model's id (raster_edu.scene.choices.MODELS): objects may differ
O_WIDTH = 8
GLASS_IOR = 1.5


@dataclass(frozen=True)
class TracedObject:
    """One object in world space.

    kind : "mesh", "sphere" or "plane"
    materials : validated material dicts (:func:`raster_edu.scene.materials.validate_material`);
        one, or one per ``face_material`` value for a mesh whose faces differ (a checkerboard)
    model : its reflection model (None: the scene's ``render.model``)
    id_count : how many frame face ids it takes (None: its faces, or 1 for a shape)
    mesh: vertices (n, 3), normals (n, 3) unit, faces (m, 3) int — world space
    sphere: centre (3,), radius; plane: point (3,), normal (3,), size (inf: infinite)
    """

    kind: str
    materials: tuple
    vertices: np.ndarray | None = None
    normals: np.ndarray | None = None
    faces: np.ndarray | None = None
    face_material: np.ndarray | None = None
    centre: np.ndarray | None = None
    radius: float = 0.0
    normal: np.ndarray | None = None
    size: float = np.inf
    model: str | None = None
    id_count: int | None = None


@dataclass(frozen=True)
class World:
    """Everything the tracing kernel reads about the geometry (world space).

    bvh : the triangles' hierarchy; vertices, normals : (n, 3) float64; faces : (F, 3) int32
    face_material : (F,) int32 material row of each triangle
    spheres : (S, 4) centre, radius; planes : (P, 13) point, normal, u, v, half side (inf)
    shape_material : (S + P,) int32 material rows of the spheres, then the planes
    materials : (M, ·) packed lighting vectors (:func:`raster_edu.shade.lighting.pack_material`)
    optics : (M, O_WIDTH) reflectivity, transparency, ior, f0, absorption (RGB)
    clearance : (F,) float64 the transparency of each triangle's material (for shadow rays)
    offset : how far a secondary ray starts off its surface (against self-intersection)
    frame_ids : (F + S + P,) int32 the frame's face id of each kernel face id
    """

    bvh: Bvh
    vertices: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    face_material: np.ndarray
    spheres: np.ndarray
    planes: np.ndarray
    shape_material: np.ndarray
    materials: np.ndarray
    optics: np.ndarray
    clearance: np.ndarray
    offset: float
    frame_ids: np.ndarray

    @property
    def face_count(self) -> int:
        return len(self.faces) + len(self.spheres) + len(self.planes)

    def kernel_args(self) -> tuple:
        return (
            *self.bvh.kernel_args(),
            self.vertices,
            self.normals,
            self.faces,
            self.face_material,
            self.spheres,
            self.planes,
            self.shape_material,
            self.materials,
            self.optics,
            self.clearance,
            self.offset,
        )


def scene_objects(scene: Scene) -> list[TracedObject]:
    """The scene's ``[mesh]``, or its ``[[objects]]``, as traced objects."""
    if not scene.objects:
        return [_traced(scene, scene.mesh, scene.material, None, scene.object_face_counts()[0])]
    counts = scene.object_face_counts()
    return [
        _traced(scene, obj["mesh"], obj["material"], obj["model"], int(count))
        for obj, count in zip(scene.objects, counts)
    ]


def _traced(scene: Scene, spec: dict, material: dict, reflection: str | None, ids: int) -> TracedObject:
    """One object: a ``shape`` analytically, anything else as its triangles, placed by its own
    model matrix."""
    model = transforms.model_matrix(spec["translate"], spec["rotate_deg"], spec["scale"])
    materials = (material,)
    if spec.get("shape") == "sphere":
        scale = abs(float(np.linalg.det(model[:3, :3]))) ** (1.0 / 3.0)  # one factor (validated)
        centre = model[:3, 3].copy()
        return TracedObject(
            "sphere", materials, centre=centre, radius=spec["radius"] * scale, model=reflection, id_count=ids
        )
    if spec.get("shape") == "plane":
        scale = abs(float(np.linalg.det(model[:3, :3]))) ** (1.0 / 3.0)
        normal = transform_normals(normal_matrix(model), np.asarray([spec["normal"]], dtype=float))[0]
        size = spec.get("size", np.inf) * scale
        centre = model[:3, 3].copy()
        return TracedObject(
            "plane", materials, centre=centre, normal=normal, size=size, model=reflection, id_count=ids
        )
    mesh = scene._mesh_of(spec)
    vertices = transform_points(model, mesh.vertices)[:, :3]  # an affine model: w stays 1
    normals = transform_normals(normal_matrix(model), mesh.normals)
    return TracedObject(
        "mesh", materials, vertices=vertices, normals=normals, faces=mesh.faces, model=reflection
    )


def optics_row(material: dict, model: str) -> np.ndarray:
    """A material's :data:`World.optics` row; ``ior`` defaults to the models' own ``f0`` when they
    read one (so both sides of the surface agree), else to glass."""
    if "ior" in material:
        ior = material["ior"]
    elif "f0" in material and material["f0"] > 0.0:
        ior = ior_from_f0(material["f0"])
    else:
        ior = GLASS_IOR
    row = np.zeros(O_WIDTH)
    row[O_REFLECTIVITY] = material.get("reflectivity", 0.0)
    row[O_TRANSPARENCY] = material.get("transparency", 0.0)
    row[O_IOR], row[O_F0] = ior, f0_from_ior(ior)
    row[O_ABSORPTION : O_ABSORPTION + 3] = material.get("absorption", (0.0, 0.0, 0.0))
    row[O_MODEL] = MODELS[model]
    return row


def build_world(objects: list[TracedObject], model: str) -> World:
    """Pack ``objects`` (their materials for reflection model ``model``) for the kernels; the BVH
    over all mesh triangles is built once per geometry (:func:`raster_edu.raytrace.bvh.build_bvh`)."""
    materials, optics = [], []
    meshes, spheres, planes, sphere_material, plane_material = [], [], [], [], []
    mesh_ids, sphere_ids, plane_ids, next_id = [], [], [], 0
    for obj in objects:
        first = len(materials)
        reflection = obj.model or model
        for material in obj.materials:
            lit = metallic_material(material)
            materials.append(pack_material(lit, material_params(reflection, lit)))
            optics.append(optics_row(material, reflection))
        ids = {"mesh": mesh_ids, "sphere": sphere_ids, "plane": plane_ids}[obj.kind]
        count = len(obj.faces) if obj.kind == "mesh" else 1
        ids.append(next_id + np.arange(count))
        next_id += count if obj.id_count is None else obj.id_count
        if obj.kind == "mesh":
            own = np.zeros(len(obj.faces), dtype=np.int32) if obj.face_material is None else obj.face_material
            meshes.append((obj.vertices, obj.normals, obj.faces, first + np.asarray(own, dtype=np.int32)))
        elif obj.kind == "sphere":
            spheres.append([*obj.centre, obj.radius])
            sphere_material.append(first)
        else:
            n, u, v = plane_axes(obj.normal)
            planes.append([*obj.centre, *n, *u, *v, obj.size / 2.0])
            plane_material.append(first)
    vertices, normals, faces, face_material = _concatenate(meshes)
    optics = np.array(optics).reshape(-1, O_WIDTH)
    sizes = (
        [np.abs(vertices).ravel()] + [np.abs(s[:3]) + s[3] for s in spheres] + [np.abs(p[:3]) for p in planes]
    )
    extent = max(1.0, float(np.max(np.concatenate(sizes))))
    return World(
        build_bvh(vertices, faces),
        vertices,
        normals,
        faces,
        face_material,
        np.array(spheres, dtype=float).reshape(-1, 4),
        np.array(planes, dtype=float).reshape(-1, 13),
        np.array(sphere_material + plane_material, dtype=np.int32),
        np.array(materials),
        optics,
        optics[face_material, O_TRANSPARENCY] if len(faces) else np.zeros(0),
        # float32 triangles are off by ~1e-7 of the coordinates' size: start well clear of that
        1e-5 * extent,
        np.concatenate([np.zeros(0, dtype=np.int64), *mesh_ids, *sphere_ids, *plane_ids]).astype(np.int32),
    )


def _concatenate(meshes: list) -> tuple:
    """One vertex, normal, face and face-material array for all meshes (face indices shifted)."""
    if not meshes:
        return (
            np.zeros((0, 3)),
            np.zeros((0, 3)),
            np.zeros((0, 3), dtype=np.int32),
            np.zeros(0, dtype=np.int32),
        )
    shifts = np.cumsum([0] + [len(m[0]) for m in meshes[:-1]])
    return (
        np.ascontiguousarray(np.vstack([m[0] for m in meshes]), dtype=np.float64),
        np.ascontiguousarray(np.vstack([m[1] for m in meshes]), dtype=np.float64),
        np.ascontiguousarray(np.vstack([m[2] + s for m, s in zip(meshes, shifts)]), dtype=np.int32),
        np.concatenate([m[3] for m in meshes]).astype(np.int32),
    )
