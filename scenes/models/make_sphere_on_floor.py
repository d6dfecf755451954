"""Writes sphere_on_floor.obj (used by ../area_light_shadows.toml): a unit-diameter sphere
resting on a 6 × 6 floor at y = 0, with exact per-vertex normals.

    python scenes/models/make_sphere_on_floor.py
"""

from pathlib import Path

import numpy as np
import trimesh

from raster_edu.scene.meshes import icosphere, plane

sphere = icosphere(subdivisions=3, radius=0.5)
floor = plane(size=6.0, subdivisions=12)
# The floor faces +z; turning it by −90° about x, (x, y, z) → (x, z, −y), makes it face +y.
turn = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
vertices = np.concatenate([floor.vertices @ turn.T, sphere.vertices + [0.0, 0.5, 0.0]])
normals = np.concatenate([floor.normals @ turn.T, sphere.normals])
faces = np.concatenate([floor.faces, sphere.faces + len(floor.vertices)])
mesh = trimesh.Trimesh(vertices, faces, vertex_normals=normals, process=False)
mesh.export(Path(__file__).with_name("sphere_on_floor.obj"), include_normals=True)
