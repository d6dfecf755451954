"""Model, view and projection matrices, checked by hand-worked points."""

import numpy as np
import pytest

from raster_edu.scene import transforms


def apply(matrix, point):
    return transforms.transform_points(matrix, np.array([point], dtype=float))[0]


def test_look_at_puts_the_eye_at_the_origin_looking_down_minus_z():
    view = transforms.look_at([0, 0, 4], [0, 0, 0], [0, 1, 0])
    np.testing.assert_allclose(apply(view, [0, 0, 4]), [0, 0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(apply(view, [0, 0, 0]), [0, 0, -4, 1], atol=1e-12)
    np.testing.assert_allclose(apply(view, [0, 2, -2]), [0, 2, -6, 1], atol=1e-12)


def test_look_at_from_the_side_keeps_up_up():
    view = transforms.look_at([5, 0, 0], [0, 0, 0], [0, 1, 0])
    np.testing.assert_allclose(apply(view, [0, 0, 0]), [0, 0, -5, 1], atol=1e-12)
    np.testing.assert_allclose(apply(view, [5, 1, 0]), [0, 1, 0, 1], atol=1e-12)
    np.testing.assert_allclose(apply(view, [5, 0, -1]), [1, 0, 0, 1], atol=1e-12)  # camera's right


def test_perspective_maps_near_and_far_to_the_ends_of_ndc():
    proj = transforms.perspective(90.0, 2.0, 1.0, 10.0)
    near = apply(proj, [0, 0, -1])
    far = apply(proj, [0, 0, -10])
    assert near[2] / near[3] == pytest.approx(-1)
    assert far[2] / far[3] == pytest.approx(1)
    # fov 90: a point at 45° up lands on the top edge; aspect 2 halves x.
    edge = apply(proj, [2, 3, -3])
    assert edge[1] / edge[3] == pytest.approx(1)
    assert edge[0] / edge[3] == pytest.approx(2 / 3 / 2)
    assert edge[3] == pytest.approx(3)  # w = distance in front of the eye


def test_orthographic_maps_the_box_to_ndc():
    proj = transforms.orthographic(4.0, 1.5, 0.5, 10.0)
    np.testing.assert_allclose(apply(proj, [3, 2, -0.5]), [1, 1, -1, 1], atol=1e-12)
    np.testing.assert_allclose(apply(proj, [-3, -2, -10]), [-1, -1, 1, 1], atol=1e-12)


def test_model_matrix_scales_then_rotates_then_translates():
    model = transforms.model_matrix(translate=[1, 2, 3], rotate_deg=[0, 0, 90], scale=2.0)
    np.testing.assert_allclose(apply(model, [1, 0, 0]), [1, 4, 3, 1], atol=1e-12)


def test_normal_matrix_keeps_normals_perpendicular_under_non_uniform_scale():
    model = transforms.model_matrix(scale=[1.0, 3.0, 1.0], rotate_deg=[10, 20, 30])
    tangent = np.array([1.0, -1.0, 0.0])
    normal = np.array([1.0, 1.0, 0.0])  # perpendicular to the tangent before the transform
    tangent_world = model[:3, :3] @ tangent
    normal_world = transforms.normal_matrix(model) @ normal
    assert tangent_world @ normal_world == pytest.approx(0.0, abs=1e-12)
    assert not np.isclose(tangent_world @ (model[:3, :3] @ normal), 0.0)  # the naive way fails


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: transforms.look_at([0, 0, 1], [0, 0, 1], [0, 1, 0]), "camera.target"),
        (lambda: transforms.look_at([0, 0, 1], [0, 0, 0], [0, 0, 1]), "camera.up"),
        (lambda: transforms.perspective(180, 1, 0.1, 10), "camera.fov_y"),
        (lambda: transforms.perspective(45, 1, 0.0, 10), "camera.near"),
        (lambda: transforms.perspective(45, 1, 1.0, 1.0), "camera.far"),
        (lambda: transforms.model_matrix(scale=0.0), "mesh.scale"),
        (lambda: transforms.model_matrix(translate=[0, 0]), "mesh.translate"),
    ],
)
def test_bad_camera_and_model_values_name_the_field(call, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        call()


def test_point_and_normal_kernels_match_the_matrix_products():
    rng = np.random.default_rng(3)
    points, normals = rng.normal(size=(1000, 3)), rng.normal(size=(1000, 3))
    model = transforms.model_matrix([0.5, -1.0, 2.0], [10.0, 20.0, 30.0], [1.0, 2.0, 0.5])
    clip_from_world = transforms.perspective(50.0, 1.5, 0.1, 10.0) @ transforms.look_at(
        [1.0, 2.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]
    )
    homogeneous = np.concatenate([points, np.ones((1000, 1))], axis=1)
    np.testing.assert_allclose(transforms.transform_points(model, points), homogeneous @ model.T, rtol=1e-12)
    world, clip = transforms.world_and_clip(model, clip_from_world, points)
    np.testing.assert_allclose(world, (homogeneous @ model.T)[:, :3], rtol=1e-12)
    # Clip coordinates are float32 values, within float32 rounding of the float64 product.
    assert np.array_equal(clip, clip.astype(np.float32).astype(np.float64))
    expected = np.concatenate([world, np.ones((1000, 1))], axis=1) @ clip_from_world.T
    np.testing.assert_allclose(clip, expected, rtol=1e-6, atol=1e-6)
    unit = transforms.transform_normals(transforms.normal_matrix(model), normals)
    reference = normals @ transforms.normal_matrix(model).T
    np.testing.assert_allclose(unit, reference / np.linalg.norm(reference, axis=1, keepdims=True), rtol=1e-12)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: transforms.transform_points(np.eye(3), np.ones((2, 3))), r"matrix: .*\(3, 3\).*\(4, 4\)"),
        (lambda: transforms.transform_points(np.eye(4), np.ones((2, 4))), r"points: .*\(2, 4\).*\(n, 3\)"),
        (lambda: transforms.transform_normals(np.eye(4), np.ones((2, 3))), r"normal_mat: shape"),
    ],
)
def test_kernel_wrappers_reject_wrong_shapes(call, message):
    with pytest.raises(ValueError, match=message):
        call()
