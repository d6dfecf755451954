"""Model, view and projection matrices (OpenGL conventions).

Every matrix is a ``(4, 4) float64`` array that multiplies column vectors:
``vertex_clip = projection @ view @ model @ vertex_object``. The world is right-handed,
the camera looks down its own −z axis, and NDC spans [−1, 1] on every axis.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.core.workers import kernel, run_chunks
from raster_edu.scene.validation import as_direction, as_number, as_vector

MIN_SCALE = 1e-6
POINT_CHUNK = 65536  # points per unit of parallel work


def _unit(v: np.ndarray, field: str) -> np.ndarray:
    length = float(np.linalg.norm(v))
    if length == 0.0:
        raise SceneError(f"{field}: a zero-length vector has no direction")
    return v / length


def look_at(eye, target, up) -> np.ndarray:
    """World → view matrix of a camera at ``eye`` looking at ``target``.

    The camera's basis is ``f = normalize(target − eye)``, ``s = normalize(f × up)``,
    ``u = s × f``; the rows of the rotation are ``s, u, −f`` so that ``f`` maps to −z.
    """
    eye = as_vector(eye, 3, "camera.eye")
    target = as_vector(target, 3, "camera.target")
    up = as_direction(up, "camera.up")
    # A difference at the level of rounding (eye = 3, target = 3 + 4e-16) has no meaningful
    # direction: the camera would look wherever the rounding points.
    if np.linalg.norm(target - eye) <= 1e-9 * max(1.0, float(np.linalg.norm(eye))):
        raise SceneError(
            f"camera.target: {target.tolist()} must differ from camera.eye {eye.tolist()} "
            "by more than rounding (the camera looks from eye towards target)"
        )
    forward = _unit(target - eye, "camera.target")
    side = np.cross(forward, up)
    if np.linalg.norm(side) < 1e-12 * max(1.0, float(np.linalg.norm(up))):
        raise SceneError("camera.up: must not be parallel to the viewing direction")
    return view_from_axes(eye, forward, _unit(side, "camera.up"))


def view_from_axes(eye: np.ndarray, forward: np.ndarray, side: np.ndarray) -> np.ndarray:
    """World → view matrix of a camera at ``eye`` with unit, perpendicular ``forward`` and
    ``side`` (its x axis): the rotation's rows are ``side, side × forward, −forward``.
    :func:`look_at` checks its arguments and finds ``side`` first; callers that hold an
    orthonormal frame already (the hemicube's five faces) come here directly."""
    true_up = np.cross(side, forward)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = side, true_up, -forward
    view[:3, 3] = -view[:3, :3] @ eye
    return view


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """View → clip matrix of a symmetric perspective frustum (``gluPerspective``).

    ``f = 1 / tan(fov_y / 2)``; a view-space point at ``z = −near`` lands on ``z_ndc = −1``
    and one at ``z = −far`` on ``z_ndc = +1``. ``w_clip = −z_view``: the distance in front
    of the eye, which is what the perspective divide divides by.
    """
    if not 0.0 < fov_y_deg < 180.0:
        raise SceneError(f"camera.fov_y: {fov_y_deg} is not an angle in (0, 180) degrees")
    _check_depth_range(near, far, require_positive_near=True)
    f = 1.0 / np.tan(np.radians(fov_y_deg) / 2.0)
    proj = np.zeros((4, 4))
    proj[0, 0] = f / aspect
    proj[1, 1] = f
    proj[2, 2] = (far + near) / (near - far)
    proj[2, 3] = 2.0 * far * near / (near - far)
    proj[3, 2] = -1.0
    return proj


def orthographic(view_height: float, aspect: float, near: float, far: float) -> np.ndarray:
    """View → clip matrix of an orthographic box ``view_height`` world units tall (``glOrtho``)."""
    if not view_height > 0.0:
        raise SceneError(f"camera.height: {view_height} must be > 0 (view height in world units)")
    _check_depth_range(near, far, require_positive_near=False)
    half_h = view_height / 2.0
    half_w = half_h * aspect
    proj = np.eye(4)
    proj[0, 0] = 1.0 / half_w
    proj[1, 1] = 1.0 / half_h
    proj[2, 2] = -2.0 / (far - near)
    proj[2, 3] = -(far + near) / (far - near)
    return proj


def _check_depth_range(near: float, far: float, require_positive_near: bool) -> None:
    if require_positive_near and not near > 0.0:
        raise SceneError(f"camera.near: {near} must be > 0 for a perspective camera")
    if not far > near:
        raise SceneError(f"camera.far: {far} must be greater than camera.near ({near})")


def rotation(rotate_deg) -> np.ndarray:
    """Rotation about x, then y, then z, by the given angles in degrees: ``Rz @ Ry @ Rx``."""
    ax, ay, az = np.radians(as_vector(rotate_deg, 3, "mesh.rotate_deg"))
    cx, sx, cy, sy, cz, sz = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay), np.cos(az), np.sin(az)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def model_matrix(translate=(0.0, 0.0, 0.0), rotate_deg=(0.0, 0.0, 0.0), scale=1.0) -> np.ndarray:
    """Object → world matrix ``T @ R @ S``: scale first, then rotate, then translate.

    ``scale`` is one number or three (per axis); every factor's size must be in
    ``[1e-6, 1e6]`` (a negative factor mirrors), which keeps the normal matrix well conditioned.
    """
    if isinstance(scale, np.ndarray) and scale.ndim == 0:
        scale = scale.item()
    if isinstance(scale, (list, tuple, np.ndarray)):
        scale_xyz = as_vector(scale, 3, "mesh.scale")
    else:
        scale_xyz = np.full(3, as_number(scale, "mesh.scale"))
    if np.any(np.abs(scale_xyz) < MIN_SCALE) or np.any(np.abs(scale_xyz) > 1.0 / MIN_SCALE):
        raise SceneError(f"mesh.scale: {scale!r} must have every factor's size within [1e-06, 1e+06]")
    model = np.eye(4)
    model[:3, :3] = rotation(rotate_deg) @ np.diag(scale_xyz)
    model[:3, 3] = as_vector(translate, 3, "mesh.translate")
    return model


def normal_matrix(model: np.ndarray) -> np.ndarray:
    """The ``(3, 3)`` matrix that carries normals: the inverse transpose of the model's linear part.

    A non-uniform scale stretches a surface but must squash its normal; the inverse transpose
    keeps normals perpendicular to transformed tangents. Renormalise after applying it.
    """
    return np.linalg.inv(model[:3, :3]).T


def _checked(array, shape: tuple, field: str) -> np.ndarray:
    """``array`` as contiguous float64, after checking its shape (``-1``: any length): the
    kernels below do not check bounds."""
    array = np.ascontiguousarray(array, dtype=np.float64)
    if array.ndim != len(shape) or any(want not in (-1, got) for want, got in zip(shape, array.shape)):
        expected = "(" + ", ".join("n" if want == -1 else str(want) for want in shape) + ")"
        raise SceneError(f"{field}: shape {array.shape} must be {expected}")
    return array


def transform_points(matrix: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply a ``(4, 4)`` matrix to ``(n, 3)`` points; returns ``(n, 4)`` homogeneous coordinates."""
    matrix = _checked(matrix, (4, 4), "matrix")
    points = _checked(points, (-1, 3), "points")
    out = np.empty((len(points), 4))
    run_chunks(_transform_points, len(points), POINT_CHUNK, matrix, points, out)
    return out


def transform_normals(normal_mat: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Apply a ``(3, 3)`` normal matrix to ``(n, 3)`` normals and renormalise (zero stays zero)."""
    normal_mat = _checked(normal_mat, (3, 3), "normal_mat")
    normals = _checked(normals, (-1, 3), "normals")
    out = np.empty((len(normals), 3))
    run_chunks(_transform_normals, len(normals), POINT_CHUNK, normal_mat, normals, out)
    return out


def world_and_clip(model: np.ndarray, clip_from_world: np.ndarray, points: np.ndarray):
    """``(vertices_world (n, 3), vertices_clip (n, 4))`` of ``(n, 3)`` object-space points, in one
    pass: ``M · p`` and ``(P · V) · (M · p)``, the clip coordinates rounded to float32 (a GPU
    vertex stage's precision). ``model`` must be affine (last row 0, 0, 0, 1), as
    :func:`model_matrix` makes it."""
    model = _checked(model, (4, 4), "model")
    clip_from_world = _checked(clip_from_world, (4, 4), "clip_from_world")
    points = _checked(points, (-1, 3), "points")
    world, clip = np.empty((len(points), 3)), np.empty((len(points), 4))
    run_chunks(_world_and_clip, len(points), POINT_CHUNK, model, clip_from_world, points, world, clip)
    return world, clip


def check_depth_range(vertices_clip: np.ndarray) -> None:
    """For a frame in which nothing was drawn: refuse it when that is the depth buffer's doing.

    Window depth is stored as float32. With a perspective camera a point at distance ``d`` has
    ``1 − depth ≈ near / d``, so past ``d ≈ 10⁷ · near`` its depth rounds to exactly 1, the
    cleared depth, and the ``LESS`` test drops every pixel: the mesh is in view yet the frame is
    empty. That is a SceneError naming the cause rather than a black image.
    """
    w = vertices_clip[:, 3]
    inside = (w > 0) & np.all(np.abs(vertices_clip[:, :3]) <= w[:, None], axis=1)
    if not np.any(inside):
        return  # nothing in the view volume: an empty frame is the right answer
    depth = np.float32((vertices_clip[inside, 2] / w[inside] + 1.0) / 2.0)
    if np.all(depth >= 1.0):
        raise SceneError(
            "camera.near: the mesh is in view but its float32 depth rounds to the far plane, so "
            "nothing is drawn; raise camera.near (keep distance / near below about 1e7), move "
            "camera.far well beyond the mesh, or bring the camera closer"
        )


# Written out as loops rather than ``points @ matrix.T``: for a tall (n, 3) array numpy hands the
# product to BLAS, which is many times slower than this on a few cores.


@kernel
def _transform_points(start, stop, matrix, points, out):
    for i in range(start, stop):
        for r in range(4):
            out[i, r] = (
                matrix[r, 0] * points[i, 0] + matrix[r, 1] * points[i, 1] + matrix[r, 2] * points[i, 2]
            ) + matrix[r, 3]


@kernel
def _transform_normals(start, stop, normal_mat, normals, out):
    for i in range(start, stop):
        x = (
            normal_mat[0, 0] * normals[i, 0]
            + normal_mat[0, 1] * normals[i, 1]
            + normal_mat[0, 2] * normals[i, 2]
        )
        y = (
            normal_mat[1, 0] * normals[i, 0]
            + normal_mat[1, 1] * normals[i, 1]
            + normal_mat[1, 2] * normals[i, 2]
        )
        z = (
            normal_mat[2, 0] * normals[i, 0]
            + normal_mat[2, 1] * normals[i, 1]
            + normal_mat[2, 2] * normals[i, 2]
        )
        length = np.sqrt(x * x + y * y + z * z)
        scale = 1.0 / length if length > 0.0 else 0.0
        out[i, 0], out[i, 1], out[i, 2] = x * scale, y * scale, z * scale


@kernel
def _world_and_clip(start, stop, model, clip_from_world, points, out_world, out_clip):
    for i in range(start, stop):
        for r in range(3):
            out_world[i, r] = (
                model[r, 0] * points[i, 0] + model[r, 1] * points[i, 1] + model[r, 2] * points[i, 2]
            ) + model[r, 3]
        for r in range(4):
            value = (
                clip_from_world[r, 0] * out_world[i, 0]
                + clip_from_world[r, 1] * out_world[i, 1]
                + clip_from_world[r, 2] * out_world[i, 2]
            ) + clip_from_world[r, 3]
            out_clip[i, r] = np.float64(np.float32(value))
