"""What the tracer sees: a list of objects — triangle meshes, spheres, planes, each with its
material — packed into flat arrays once per render.

A scene file today has one object (its ``[mesh]`` table, :func:`scene_objects`); the list is
built so that scenes of several objects plug in by returning more :class:`TracedObject`.

Face ids: the triangles of all meshes are numbered first (in object order), then each sphere,
then each plane, one id each; :attr:`World.face_count` ids in all. A frame's ``face_id`` holds them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from raster_edu.raytrace.bvh import Bvh, build_bvh
from raster_edu.scene.meshes import UVSource, uvs_of
from raster_edu.scene.schema import Scene
from raster_edu.scene.shapes import plane_axes
from raster_edu.scene.transforms import normal_matrix, transform_normals, transform_points
from raster_edu.shade.lighting import pack_materials
from raster_edu.shade.microfacet import f0_from_ior, ior_from_f0

# Columns of a row of World.optics.
O_REFLECTIVITY, O_TRANSPARENCY, O_IOR, O_F0, O_ABSORPTION = 0, 1, 2, 3, 4  # absorption: 3 values
O_WIDTH = 7
GLASS_IOR = 1.5


@dataclass(frozen=True)
class TracedObject:
    """One object in world space.

    kind : "mesh", "sphere" or "plane"
    materials : validated material dicts (:func:`raster_edu.scene.materials.validate_material`);
        one, or one per ``face_material`` value for a mesh whose faces differ (a checkerboard)
    mesh: vertices (n, 3), normals (n, 3) unit, faces (m, 3) int — world space; uv_source the
        mesh's (:class:`raster_edu.scene.meshes.Mesh`), whose (m, 3, 2) corner texture coordinates
        :attr:`uvs` computes when first read (None: none, for an object without texture maps)
    sphere: centre (3,), radius; plane: point (3,), normal (3,), size (inf: infinite)
    model : the reflection model of its materials (None: :func:`build_world`'s default)
    """

    kind: str
    materials: tuple
    vertices: np.ndarray | None = None
    normals: np.ndarray | None = None
    faces: np.ndarray | None = None
    face_material: np.ndarray | None = None
    uv_source: UVSource = None
    centre: np.ndarray | None = None
    radius: float = 0.0
    normal: np.ndarray | None = None
    size: float = np.inf
    model: str | None = None

    @property
    def uvs(self) -> np.ndarray | None:
        return uvs_of(self.uv_source)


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
    material_model : (M,) int64 the reflection model of each material row (an id of MODELS)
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
    material_model: np.ndarray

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
            self.material_model,
        )


def scene_objects(scene: Scene) -> list[TracedObject]:
    """The scene's objects (its ``[mesh]``, or each of its ``[[objects]]``) as traced objects: a
    ``shape`` analytically, anything else as its triangles, placed by its model matrix, lit with
    its own reflection model."""
    return [
        replace(_traced(scene, spec, material, matrix), model=model)
        for (spec, material, matrix), (_, model) in zip(scene.placements(), scene.object_materials())
    ]


def material_sections(scene: Scene, count: int) -> list[str]:
    """How errors name the material of each of the scene's ``count`` objects: ``objects[i].material``,
    or ``material`` for the one-object shorthand."""
    return [f"objects[{i}].material" if scene.objects else "material" for i in range(count)]


def _traced(scene: Scene, spec: dict, material: dict, model: np.ndarray) -> TracedObject:
    materials = (material,)
    if spec.get("shape") == "sphere":
        scale = abs(float(np.linalg.det(model[:3, :3]))) ** (1.0 / 3.0)  # one factor (validated)
        return TracedObject("sphere", materials, centre=model[:3, 3].copy(), radius=spec["radius"] * scale)
    if spec.get("shape") == "plane":
        scale = abs(float(np.linalg.det(model[:3, :3]))) ** (1.0 / 3.0)
        normal = transform_normals(normal_matrix(model), np.asarray([spec["normal"]], dtype=float))[0]
        size = spec.get("size", np.inf) * scale
        return TracedObject("plane", materials, centre=model[:3, 3].copy(), normal=normal, size=size)
    mesh = scene.mesh_of(spec)
    vertices = transform_points(model, mesh.vertices)[:, :3]  # an affine model: w stays 1
    normals = transform_normals(normal_matrix(model), mesh.normals)
    return TracedObject(
        "mesh", materials, vertices=vertices, normals=normals, faces=mesh.faces, uv_source=mesh.uv_source
    )


def face_tables(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """``(object_of_face, local_face)``, each ``(World.face_count,) int32``: which object a traced
    face id belongs to and its index within that object (the ids number every mesh's triangles
    first, in object order, then the spheres, then the planes). Read off the scene's object
    tables and cached meshes: nothing is transformed again."""
    specs = [spec for spec, _, _ in scene.placements()]
    kinds = [spec.get("shape", "mesh") for spec in specs]
    counts = [len(scene.mesh_of(spec).faces) if kind == "mesh" else 1 for kind, spec in zip(kinds, specs)]
    owner, local = [], []
    for kind in ("mesh", "sphere", "plane"):
        for index, (own, count) in enumerate(zip(kinds, counts)):
            if own == kind:
                owner.append(np.full(count, index, dtype=np.int32))
                local.append(np.arange(count, dtype=np.int32))
    if not owner:
        return np.zeros(0, dtype=np.int32), np.zeros(0, dtype=np.int32)
    return np.concatenate(owner), np.concatenate(local)


def optics_row(material: dict) -> np.ndarray:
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
    return row


def build_world(objects: list[TracedObject], model: str) -> World:
    """Pack ``objects`` (their materials for their own reflection model, or ``model``) for the
    kernels; the BVH over all mesh triangles is built once per geometry
    (:func:`raster_edu.raytrace.bvh.build_bvh`)."""
    materials, optics = [], []  # (material, model name) pairs, packed at the end
    meshes, spheres, planes, sphere_material, plane_material = [], [], [], [], []
    for obj in objects:
        first = len(materials)
        for material in obj.materials:
            materials.append((material, obj.model or model))
            optics.append(optics_row(material))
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
    table = pack_materials(materials)
    return World(
        build_bvh(vertices, faces),
        vertices,
        normals,
        faces,
        face_material,
        np.array(spheres, dtype=float).reshape(-1, 4),
        np.array(planes, dtype=float).reshape(-1, 13),
        np.array(sphere_material + plane_material, dtype=np.int32),
        table.packed,
        optics,
        optics[face_material, O_TRANSPARENCY] if len(faces) else np.zeros(0),
        # float32 triangles are off by ~1e-7 of the coordinates' size: start well clear of that
        1e-5 * extent,
        table.model,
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
