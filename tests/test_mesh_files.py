"""Mesh files that trimesh would read wrongly, or that would hang or exhaust memory, are refused."""

import os
import signal
import zipfile

import numpy as np
import pytest
import trimesh

from raster_edu import SceneError, load_mesh, render
from raster_edu.scene.meshes import make_mesh

TRIANGLE_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"


@pytest.fixture
def alarm():
    """Fail (rather than hang the test run) if a read blocks for 20 s."""

    def hung(*_):
        raise TimeoutError("the read blocked")

    previous = signal.signal(signal.SIGALRM, hung)
    signal.alarm(20)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


def test_obj_face_index_zero_is_refused(tmp_path):
    path = tmp_path / "zero.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
    with pytest.raises(
        SceneError, match=r"^mesh\.file: .*zero\.obj' line 4: face index 0 \(OBJ indices start at 1\)"
    ):
        load_mesh(path)
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/0 3/1\n")
    with pytest.raises(SceneError, match=r"line 5: face index 0"):  # a texture index counts from 1 too
        load_mesh(path)
    path.write_text("v 0 0 0\n" * 8 + "v 1 0 0\nv 0 1 0\nf 10 9 -10\n")
    mesh = load_mesh(path)  # 10 and -10 hold a 0 but are not 0 (-10: the tenth vertex from the end)
    assert mesh.vertices[mesh.faces[0]].tolist() == [[0, 1, 0], [1, 0, 0], [0, 0, 0]]


def test_a_ply_holding_fewer_faces_than_its_header_is_refused(tmp_path):
    header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    body = (
        "element face {}\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
    )
    path = tmp_path / "short.ply"
    path.write_text(header + body.format(5))
    with pytest.raises(
        SceneError, match=r"^mesh\.file: .* declares 3 vertices and 5 faces but holds 3 and 1"
    ):
        load_mesh(path)
    path.write_text(header + body.format(1))
    assert load_mesh(path).faces.tolist() == [[0, 1, 2]]


def test_a_utf16_obj_renders_as_its_utf8_twin(tmp_path):
    (tmp_path / "a.obj").write_text(TRIANGLE_OBJ, encoding="utf-8")
    (tmp_path / "b.obj").write_text(TRIANGLE_OBJ, encoding="utf-16")
    scene = {
        "image": {"width": 16, "height": 16},
        "camera": {"eye": [0.3, 0.3, 3.0], "target": [0.3, 0.3, 0.0]},
    }
    frames = [render({**scene, "mesh": {"file": str(tmp_path / name)}}) for name in ("a.obj", "b.obj")]
    assert np.count_nonzero(frames[0].face_id >= 0) > 10
    np.testing.assert_array_equal(frames[0].color, frames[1].color)


@pytest.mark.parametrize("name", ["bomb.zip", "mesh.tar.gz", "mesh.bz2"])
def test_archives_are_refused_unopened(tmp_path, name):
    path = tmp_path / name
    if name.endswith(".zip"):
        with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
            archive.writestr("huge.obj", TRIANGLE_OBJ + "#" * 10_000_000)  # 10 MB of comment in ~10 kB
    else:
        path.write_bytes(b"not read")
    with pytest.raises(SceneError, match=r"^mesh\.file: .* is an archive .*; unpack it"):
        load_mesh(path)


def test_a_fifo_as_the_mesh_or_named_inside_it_never_blocks(tmp_path, alarm):
    os.mkfifo(tmp_path / "pipe.obj")
    with pytest.raises(SceneError, match=r"^mesh\.file: .*pipe\.obj' is a FIFO \(named pipe\), not a file"):
        load_mesh(tmp_path / "pipe.obj")
    trimesh.creation.box().export(tmp_path / "box.gltf")
    buffer = next(name for name in os.listdir(tmp_path) if name.endswith(".bin"))
    os.replace(tmp_path / buffer, tmp_path / "kept.bin")
    os.mkfifo(tmp_path / buffer)
    with pytest.raises(
        SceneError, match=rf"^mesh\.file: .*box\.gltf' could not be read .*{buffer}' is not a regular file"
    ):
        load_mesh(tmp_path / "box.gltf")
    os.mkfifo(tmp_path / "materials.mtl")
    (tmp_path / "with_mtl.obj").write_text("mtllib materials.mtl\n" + TRIANGLE_OBJ)
    assert load_mesh(tmp_path / "with_mtl.obj").faces.tolist() == [[0, 1, 2]]  # the material is skipped


def test_float16_faces_past_their_exact_range_are_refused():
    vertices = np.zeros((2050, 3))
    vertices[:3] = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    faces = np.array([[0, 1, 2049]], dtype=np.float16)  # float16 holds 2049 as 2048
    with pytest.raises(SceneError, match=r"^mesh\.faces: float16 indices from 2048 up are not exact"):
        make_mesh(vertices, faces, field="mesh")
    assert make_mesh(vertices, np.array([[0, 1, 2]], dtype=np.float16)).faces.tolist() == [[0, 1, 2]]


def test_a_double_sided_sheet_is_lit_the_same_by_every_shading_path():
    from raster_edu.checks.reference import render as render_numpy

    # Two coplanar squares of opposite winding: every vertex normal sums to zero.
    vertices = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
    faces = [[0, 1, 2], [0, 2, 3], [0, 2, 1], [0, 3, 2]]
    scene = {
        "image": {"width": 24, "height": 24},
        "mesh": {"vertices": vertices, "faces": faces},
        "material": {"ks": 0.0},  # diffuse only: flat, Gouraud and Phong agree on a flat face
        "lights": [{"type": "directional", "direction": [0, 0, -1]}],
    }
    means = {}
    for shading in ("flat", "gouraud", "phong"):
        frame = render(scene, shading=shading)
        twin = render_numpy(scene, shading=shading)
        np.testing.assert_allclose(frame.color, twin.color, atol=1e-5)
        means[shading] = frame.color[frame.face_id >= 0].mean()
    # The visible side faces the light: kd·C·(N·L = 1) = 0.7 · mean(0.8, 0.3, 0.2), not black.
    assert means["flat"] == pytest.approx(0.7 * 1.3 / 3, abs=1e-5)
    assert means["gouraud"] == pytest.approx(means["flat"], abs=1e-5)
    assert means["phong"] == pytest.approx(means["flat"], abs=1e-5)


def test_a_vertex_with_no_normal_is_split_per_face():
    mesh = make_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 1]])
    assert len(mesh.vertices) == 9 and not np.any(np.all(mesh.normals[mesh.faces] == 0, axis=-1))
    np.testing.assert_array_equal(mesh.normals[mesh.faces[0]], [[0, 0, 1]] * 3)
    np.testing.assert_array_equal(mesh.normals[mesh.faces[1]], [[0, 0, -1]] * 3)
    sphere = make_mesh([[0, 0, 1], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    assert len(sphere.vertices) == 3  # nothing to split
