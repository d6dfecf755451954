"""Meshes: primitives, the teapot, normals, and files read through trimesh."""

import numpy as np
import pytest
import trimesh

from raster_edu import render
from raster_edu.scene import meshes, schema, teapot, uvs
from raster_edu.scene.mesh_files import load_mesh
from raster_edu.scene.schema import load_scene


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


def counting(monkeypatch, name):
    """``raster_edu.scene.uvs.<name>`` replaced by a twin that counts its calls (a list of 1s)."""
    original, calls = getattr(uvs, name), []

    def counted(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(uvs, name, counted)
    return calls


@pytest.mark.parametrize("radius", [1.0, 2.5])
def test_sphere_uvs_are_computed_when_first_read_then_kept(monkeypatch, radius):
    calls = counting(monkeypatch, "spherical_uvs")
    sphere = meshes.icosphere(2, radius)
    assert calls == []  # built, not yet read
    first = sphere.uvs
    assert len(calls) == 1 and sphere.uvs is first and len(calls) == 1
    assert not first.flags.writeable  # shared by every reader
    unit = meshes.icosphere(2)  # the same faces; its vertices are the unit sphere's
    np.testing.assert_array_equal(first, uvs.spherical_uvs(unit.vertices, unit.faces))


def test_lazy_uvs_equal_the_uv_functions_on_the_mesh():
    plane = meshes.plane(3.0, 4)
    np.testing.assert_array_equal(plane.uvs, uvs.corner_uvs(plane.vertices[:, :2] / 3.0 + 0.5, plane.faces))
    cube = meshes.cube(1.5)
    np.testing.assert_array_equal(cube.uvs, uvs.box_uvs(cube.vertices, cube.faces, 1.5))
    ball = meshes.uv_sphere(6, 12)
    trimesh_ball = trimesh.creation.uv_sphere(radius=1.0, count=[6, 12])
    np.testing.assert_array_equal(
        ball.uvs, uvs.spherical_uvs(trimesh_ball.vertices, trimesh_ball.faces, up=2)
    )
    tent = meshes.triangle([[0, 0, 0], [2, 0, 0], [0, 1, 3], [1, 1, 1]], [[0, 1, 2], [1, 3, 2]])
    np.testing.assert_array_equal(tent.uvs, uvs.planar_uvs(tent.vertices, tent.faces))
    for mesh in (plane, cube, ball, tent, meshes.torus_knot(segments=32, sides=6), teapot.teapot(2)):
        assert mesh.uvs.shape == (len(mesh.faces), 3, 2) and np.all(np.isfinite(mesh.uvs))


def test_planar_uvs_of_a_split_mesh_are_those_before_the_split():
    # Two faces of a double-sided sheet: every vertex normal cancels, so each corner is split.
    vertices = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    sheet = meshes.make_mesh(vertices, [[0, 1, 2], [0, 2, 1]])
    assert len(sheet.vertices) > 3
    np.testing.assert_array_equal(
        sheet.uvs, uvs.planar_uvs(np.array(vertices), np.array([[0, 1, 2], [0, 2, 1]]))
    )


def test_given_uvs_are_checked_when_the_mesh_is_built():
    square = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    with pytest.raises(ValueError, match=r"mesh\.uvs: contains NaN"):
        meshes.make_mesh(square, [[0, 1, 2]], uvs=[[[0, 0], [np.nan, 0], [0, 1]]])
    with pytest.raises(ValueError, match=r"mesh\.uvs: shape \(1, 2, 2\) must be \(1, 3, 2\)"):
        meshes.make_mesh(square, [[0, 1, 2]], uvs=[[[0, 0], [1, 0]]])


def test_texture_coordinates_of_an_obj_file_are_checked_at_load(tmp_path):
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt nan 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    with pytest.raises(ValueError, match=r"mesh\.file\.uvs: contains NaN"):
        load_mesh(path)
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 0.5 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    np.testing.assert_allclose(load_mesh(path).uvs, [[[0, 0], [0.5, 0], [0, 1]]])


@pytest.fixture
def fresh_primitives():
    """The scenes' cache of built primitives emptied before and after the test."""
    schema._cached_primitive.cache_clear()
    yield
    schema._cached_primitive.cache_clear()


def test_only_a_textured_render_computes_the_uvs_and_only_once(monkeypatch, fresh_primitives):
    calls = counting(monkeypatch, "spherical_uvs")
    scene = {"image": {"width": 24, "height": 24}, "mesh": {"primitive": "icosphere", "subdivisions": 2}}
    for method in ("raster", "raytrace"):
        render(scene, method=method)
    assert calls == []
    textured = {**scene, "material": {"color_map": {"pattern": "checker"}}}
    for method in ("raster", "raytrace"):
        render(textured, method=method)
    assert len(calls) == 1  # kept by the cached mesh that both renders read


def test_the_objects_uvs_are_each_meshs_in_object_order(monkeypatch, fresh_primitives):
    calls = counting(monkeypatch, "spherical_uvs")
    scene = load_scene(
        {
            "objects": [
                {"primitive": "icosphere", "subdivisions": 1, "translate": [1.0, 0.0, 0.0]},
                {"primitive": "plane", "subdivisions": 2, "scale": 2.0, "rotate_deg": [30.0, 0.0, 0.0]},
                {"primitive": "icosphere", "subdivisions": 2, "radius": 0.5},
            ]
        }
    )
    merged = scene.build_mesh()
    assert calls == []  # merged, not yet read
    small, plane, large = meshes.icosphere(1), meshes.plane(2.0, 2), meshes.icosphere(2)
    expected = np.concatenate(
        [
            uvs.spherical_uvs(small.vertices, small.faces),
            uvs.corner_uvs(plane.vertices[:, :2] / 2.0 + 0.5, plane.faces),
            uvs.spherical_uvs(large.vertices, large.faces),
        ]
    )
    np.testing.assert_array_equal(merged.uvs, expected)
    assert merged.uvs.shape == (len(merged.faces), 3, 2)
