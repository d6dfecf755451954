"""Form factors by the hemicube (Cohen & Greenberg 1985), drawn by raster_edu's own rasterizer.

The form factor ``F_ij`` is the share of the light leaving patch i (a Lambertian emitter) that
lands on patch j. Seen from i's centre, every patch j covers some of the hemisphere above i, and
``F_ij`` is that coverage weighted by ``cos θ_i / π`` per steradian. Projecting the hemisphere onto
the five faces of a cube around the centre (the top, and the upper halves of four sides) turns
"which patch covers this direction" into an image: rasterize every patch from the centre with a
90° perspective camera per face, and read the item buffer (``face_id``: the nearest patch at each
pixel — the z-buffer does the visibility). Each pixel carries a fixed *delta form factor*:

- top face, pixel at ``(x, y, 1)``: ``ΔF = ΔA / (π (x² + y² + 1)²)``
- side face, pixel at ``(1, y, z)`` with z up along N: ``ΔF = z ΔA / (π (y² + z² + 1)²)``

with ``ΔA = (2/R)²`` for R pixels across a face of the unit cube. The delta form factors of the
whole hemicube sum to 1, so the row ``F_i·`` sums to 1 wherever patches close around i.
A hemicube samples directions, so small or far patches alias: a finer hemicube (``[radiosity]
hemicube``) trades time for accuracy; reciprocity ``A_i F_ij = A_j F_ji`` holds only approximately.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.progress import progress_bar
from raster_edu.gi.patches import Patches
from raster_edu.raster.rasterize import visible_surfaces
from raster_edu.scene.transforms import perspective, view_from_axes


def delta_form_factors(resolution: int) -> tuple[np.ndarray, np.ndarray]:
    """``(top, side)``: the ``(R, R)`` delta form factors of a top face and of a side face (image
    rows, row 0 = top; a side face's lower half, below the horizon, is 0)."""
    centres = (np.arange(resolution) + 0.5) * (2.0 / resolution) - 1.0
    d_area = (2.0 / resolution) ** 2
    across = centres[None, :]
    up = centres[::-1, None]  # image row 0 is the top of the face: y (or z) = +1
    top = d_area / (np.pi * (across**2 + up**2 + 1.0) ** 2)
    side = np.where(up > 0.0, up * d_area / (np.pi * (across**2 + up**2 + 1.0) ** 2), 0.0)
    return top, side


def _frame(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents ``(t, b)`` with ``t × b = normal`` (the sides of the hemicube)."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t = np.cross(helper, normal)
    t /= np.linalg.norm(t)
    return t, np.cross(normal, t)


HEMICUBE_FACES = ("top", "+t", "-t", "+b", "-b")


def hemicube_views(patches: Patches, i: int, resolution: int, near: float, far: float) -> list[np.ndarray]:
    """The five item buffers of patch ``i``'s hemicube, ``(R, R) int32`` patch ids (−1: nothing),
    in :data:`HEMICUBE_FACES` order: the top face looks along N, each side out along a tangent
    with N as its up, so a side image's upper half is the part above the horizon."""
    centre, normal = patches.centroids[i], patches.normals[i]
    t, b = _frame(normal)
    projection = perspective(90.0, 1.0, near, far)
    points = np.hstack([patches.vertices, np.ones((len(patches.vertices), 1))])
    views = []
    # Each face's (forward, side): look_at(centre, centre + forward, up) for the ups of the
    # docstring, whose side is forward × up; the frame is orthonormal already, so look_at's
    # checks (a millisecond per face, more than drawing it) are skipped.
    for forward, side in ((normal, -t), (t, -b), (-t, b), (b, t), (-b, -t)):
        clip = points @ (projection @ view_from_axes(centre, forward, side)).T
        views.append(visible_surfaces(clip, patches.faces, resolution, resolution).buffer.face_id)
    return views


def hemicube_row(patches: Patches, i: int, resolution: int, near: float, far: float, dff=None) -> np.ndarray:
    """``(n,)``: the form factors from patch ``i`` to every patch, by one hemicube at i's centre."""
    top, side = dff if dff is not None else delta_form_factors(resolution)
    # Only patches whose front faces the centre exchange light with it; the others still hide
    # what lies behind them, so they are drawn and then ignored.
    facing = np.einsum("ij,ij->i", patches.centroids[i] - patches.centroids, patches.normals) > 0.0
    row = np.zeros(len(patches))
    for k, seen in enumerate(hemicube_views(patches, i, resolution, near, far)):
        weights = top if k == 0 else side
        hit = (seen >= 0) & (weights > 0.0)
        ids = seen[hit]
        useful = facing[ids]
        row += np.bincount(ids[useful], weights=weights[hit][useful], minlength=len(patches))
    row[i] = 0.0  # a flat patch cannot see itself (only rounding would put it in its own view)
    return row


def view_range(patches: Patches) -> tuple[float, float]:
    """``(near, far)`` for hemicubes in this scene: nearer than any other patch, beyond all."""
    extent = float(np.ptp(patches.vertices, axis=0).max())
    return 1e-4 * extent, 4.0 * extent


def form_factors(patches: Patches, resolution: int = 64, progress: bool = True) -> np.ndarray:
    """``(n, n)`` form factors ``F[i, j]`` from every patch to every other, one hemicube each."""
    near, far = view_range(patches)
    dff = delta_form_factors(resolution)
    matrix = np.zeros((len(patches), len(patches)))
    for i in progress_bar(
        range(len(patches)), desc="hemicubes", unit="patch", disable=not progress, leave=False
    ):
        matrix[i] = hemicube_row(patches, i, resolution, near, far, dff)
    return matrix
