"""Meshes: primitives, the teapot, normals, and files read through trimesh."""

import numpy as np
import pytest
import trimesh

from raster_edu.scene import meshes, teapot
from raster_edu.scene.mesh_files import load_mesh


def outward_fraction(mesh):
    """Fraction of faces whose counter-clockwise normal agrees with the vertex normals."""
    a, b, c = (mesh.vertices[mesh.faces[:, i]] for i in range(3))
    geometric = np.cross(b - a, c - a)
    shading = mesh.normals[mesh.faces].sum(axis=1)
    area = np.linalg.norm(geometric, axis=1) > 1e-12
    return np.mean(np.einsum("ij,ij->i", geometric, shading)[area] > 0)


@pytest.mark.parametrize(
    "mesh",
    [
        meshes.icosphere(2),
        meshes.uv_sphere(8, 16),
        meshes.cube(),
        meshes.plane(2.0, 3),
        meshes.torus_knot(segments=64, sides=8),
        meshes.hose(segments=48, sides=8),
        teapot.teapot(4),
    ],
    ids=["icosphere", "uv_sphere", "cube", "plane", "torus_knot", "hose", "teapot"],
)
def test_primitives_are_counter_clockwise_with_unit_normals(mesh):
    assert mesh.faces.dtype == np.int32 and mesh.vertices.shape[1] == 3
    lengths = np.linalg.norm(mesh.normals, axis=1)
    np.testing.assert_allclose(lengths, 1.0, atol=1e-9)
    assert outward_fraction(mesh) == 1.0


def test_icosphere_triangle_counts():
    assert len(meshes.icosphere(0).faces) == 20
    assert len(meshes.icosphere(3).faces) == 20 * 4**3


@pytest.mark.parametrize("subdivisions", [0, 1, 3])
def test_icosphere_is_closed_welded_and_on_the_sphere(subdivisions):
    sphere = meshes.icosphere(subdivisions, radius=2.0)
    edges = np.sort(sphere.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, uses = np.unique(edges, axis=0, return_counts=True)
    assert np.all(uses == 2)  # every edge between exactly two faces: no cracks, no duplicates
    # Euler: V − E + F = 2 for a closed surface of genus 0.
    assert len(sphere.vertices) - len(uses) + len(sphere.faces) == 2
    np.testing.assert_allclose(np.linalg.norm(sphere.vertices, axis=1), 2.0, rtol=1e-12)
    np.testing.assert_allclose(sphere.normals, sphere.vertices / 2.0, atol=1e-12)


def test_icosphere_has_the_same_vertices_as_trimesh():
    ours = np.unique(np.round(meshes.icosphere(3).vertices, 9), axis=0)
    theirs = np.unique(np.round(trimesh.creation.icosphere(3).vertices, 9), axis=0)
    np.testing.assert_allclose(ours, theirs, atol=1e-9)


def test_teapot_from_bezier_patches():
    patches = teapot.bezier_patches()
    assert patches.shape == (32, 4, 4, 3)
    pot = teapot.teapot(6)
    assert len(pot.faces) == 32 * 6 * 6 * 2
    extent = pot.vertices.max(axis=0) - pot.vertices.min(axis=0)
    assert extent.max() == pytest.approx(2.0)
    assert extent[1] < extent[0]  # y is up after the turn: the pot is wider than tall
    # The lid's top is a degenerate patch corner: its normal still points up.
    top = np.argmax(pot.vertices[:, 1])
    assert pot.normals[top, 1] > 0.99


def test_area_weighted_normals_of_a_tent():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    faces = np.array([[0, 1, 2], [0, 3, 1]])  # normals +z (area 0.5) and +y (area 0.5)
    normals = meshes.area_weighted_normals(vertices, faces)
    np.testing.assert_allclose(normals[0], [0, np.sqrt(0.5), np.sqrt(0.5)])
    np.testing.assert_allclose(normals[2], [0, 0, 1])


@pytest.mark.parametrize("ext", ["obj", "ply", "stl", "off", "glb"])
def test_load_mesh_formats(tmp_path, ext):
    source = trimesh.creation.icosphere(1)
    path = tmp_path / f"sphere.{ext}"
    source.export(path)
    mesh = load_mesh(path)
    assert len(mesh.faces) == len(source.faces)
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-9)


def test_normals_stored_in_an_obj_file_are_used(tmp_path):
    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0.6 0.8\nvn 0 0.6 0.8\nvn 0 0.6 0.8\nf 1//1 2//2 3//3\n")
    mesh = load_mesh(path)
    np.testing.assert_allclose(mesh.normals, [[0, 0.6, 0.8]] * 3)


def test_an_obj_file_that_is_not_utf8_loads(tmp_path):
    # Exporters on Windows often write comments and names in Latin-1 ("é" is the byte 0xE9).
    path = tmp_path / "latin1.obj"
    path.write_bytes(
        "# modelé par un étudiant\no pièce\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".encode("latin-1")
    )
    mesh = load_mesh(path)
    assert len(mesh.faces) == 1
    np.testing.assert_allclose(mesh.vertices[1], [1.0, 0.0, 0.0])


@pytest.mark.parametrize(
    "content, ext, message",
    [
        ("", "obj", "no triangles"),
        ("this is not a mesh\n", "ply", "could not be read"),
        ("v 0 0 0\n", "obj", "no triangles"),
        ("hello", "docx", "extension"),
    ],
)
def test_bad_mesh_files_are_value_errors(tmp_path, content, ext, message):
    path = tmp_path / f"bad.{ext}"
    path.write_text(content)
    with pytest.raises(ValueError, match=message):
        load_mesh(path)


def test_inline_mesh_validation():
    with pytest.raises(ValueError, match=r"mesh\.faces: index out of range"):
        meshes.make_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]])
    with pytest.raises(ValueError, match=r"mesh\.vertices: contains NaN"):
        meshes.make_mesh([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    with pytest.raises(ValueError, match=r"mesh\.vertices: shape"):
        meshes.make_mesh([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]])
