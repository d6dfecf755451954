"""Form factors to the emitters by rays, area to area (after Wallace, Elmquist & Haines 1989).

A patch's direct light is ``ρ_i Σ_j F_ij E_j`` over the emitting patches j, so the form factors
to the lamps decide most of the image, and they are where the hemicube is weakest:

- it measures ``F_ij`` from the centre of patch i only, while the constant-radiance patch needs
  the mean over its area, ``F_ij = (1/A_i) ∫_{A_i} ∫_{A_j} V cos θ_i cos θ_j / (π r²) dA_j dA_i``
  (V: 1 where the two points see each other). Near a lamp the light changes fast across a
  patch, and the centre's value is not the mean;
- a lamp seen at a grazing angle is a sliver one or two hemicube pixels thick (in the Cornell
  box, from the top of the walls the ceiling lamp is 1-2° tall): whether it covers a pixel centre
  decides its share, and the patch's direct light is off by tens of per cent either way.

So for the emitting patches (``emission > 0``) the hemicube's columns are replaced by the double
integral above, computed by the midpoint rule on both patches: each is cut into ``SPLIT²``
equal sub-triangles (the grid of :func:`raster_edu.gi.patches.subdivide`), and every pair of
sub-triangle centres is joined by a shadow ray through the ray tracer's BVH. A pair adds
``cos θ_i cos θ_j a / (π r² + a)`` (``a`` the emitting sub-triangle's area: the form factor of a
facing disc of that area, which stays finite where the patches touch). The emitters' rows
follow by reciprocity, ``F_ji = A_i F_ij / A_j``. Pairs of neighbours (nearer than :data:`NEAR`
times their sizes) keep the hemicube's values, which are good in the near field.

``[radiosity] emitter_form_factors = "hemicube"`` keeps the hemicube's own values, to compare.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.workers import kernel, run_chunks
from raster_edu.gi.patches import Patches
from raster_edu.raytrace.bvh import traversal_stack
from raster_edu.raytrace.rays import nearest_hit
from raster_edu.raytrace.world import build_world, scene_objects
from raster_edu.scene.schema import Scene

SPLIT = 4  # each patch cut into SPLIT² sub-triangles for the quadrature
# Pairs nearer than NEAR · (√A_i + √A_j) (centre to centre) keep the hemicube's value: there the
# midpoint rule's error, of the order of (sub-triangle size / distance)², grows (two patches
# meeting at an edge), while the hemicube sees the neighbour large and measures it well.
NEAR = 2.0
CHUNK = 16  # receiving patches per unit of parallel work


def sample_points(patches: Patches, ids: np.ndarray, split: int = SPLIT) -> np.ndarray:
    """``(len(ids), split², 3)`` the centres of the ``split²`` equal sub-triangles of each patch.

    With corners ``(a, b, c)`` the grid points are ``a + (i/s)(b − a) + (j/s)(c − a)``; the
    sub-triangles pointing like the patch have their centres at ``(i + 1/3, j + 1/3)/s``, the
    others at ``(i + 2/3, j + 2/3)/s``."""
    steps = []
    for i in range(split):
        for j in range(split - i):
            steps.append(((i + 1 / 3) / split, (j + 1 / 3) / split))
            if i + j < split - 1:
                steps.append(((i + 2 / 3) / split, (j + 2 / 3) / split))
    u, v = np.array(steps).T
    a, b, c = (patches.vertices[patches.faces[ids, k]] for k in range(3))
    return a[:, None] + u[None, :, None] * (b - a)[:, None] + v[None, :, None] * (c - a)[:, None]


@kernel
def _emitter_rows(start, stop, world, receivers, normals, sources, source_normals, source_areas, out, stacks):
    """Rows ``[start, stop)`` of ``out (n, m)``: the form factor from receiving patch i to
    emitting patch j by the midpoint rule over the sub-triangle centres of both, with shadow rays."""
    stack = stacks[start // CHUNK]
    offset = world[15]
    samples = receivers.shape[1]
    for i in range(start, stop):
        n = (normals[i, 0], normals[i, 1], normals[i, 2])
        for j in range(sources.shape[0]):
            m = (source_normals[j, 0], source_normals[j, 1], source_normals[j, 2])
            piece = source_areas[j] / sources.shape[1]
            total = 0.0
            for a in range(samples):
                x = (
                    receivers[i, a, 0] + offset * n[0],
                    receivers[i, a, 1] + offset * n[1],
                    receivers[i, a, 2] + offset * n[2],
                )
                for b in range(sources.shape[1]):
                    d = (sources[j, b, 0] - x[0], sources[j, b, 1] - x[1], sources[j, b, 2] - x[2])
                    r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
                    r = np.sqrt(r2)
                    cos_i = (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / r
                    cos_j = -(d[0] * m[0] + d[1] * m[1] + d[2] * m[2]) / r
                    if cos_i <= 0.0 or cos_j <= 0.0:
                        continue  # behind the receiver, or the emitter's back
                    l = (d[0] / r, d[1] / r, d[2] / r)
                    if nearest_hit(world, x, l, 0.0, r - 2.0 * offset, stack)[0] >= 0:
                        continue
                    total += cos_i * cos_j * piece / (np.pi * r2 + piece)
            out[i, j] = total / samples


def emitter_form_factors(scene: Scene, patches: Patches, split: int = SPLIT) -> tuple[np.ndarray, np.ndarray]:
    """``(emitters (m,) patch ids, F (n, m))``: the area-to-area form factors from every patch to
    each emitting patch, by rays (the module docstring)."""
    emitters = np.flatnonzero(patches.emission.max(axis=1) > 0.0)
    out = np.zeros((len(patches), len(emitters)))
    if len(emitters) == 0:
        return emitters, out
    world = build_world(scene_objects(scene), scene.render["model"])
    receivers = sample_points(patches, np.arange(len(patches)), split)
    sources = sample_points(patches, emitters, split)
    stacks = traversal_stack(world.bvh, -(-len(patches) // CHUNK))
    args = (
        world.kernel_args(),
        receivers,
        patches.normals,
        sources,
        np.ascontiguousarray(patches.normals[emitters]),
        np.ascontiguousarray(patches.areas[emitters]),
        out,
        stacks,
    )
    run_chunks(_emitter_rows, len(patches), CHUNK, *args)
    return emitters, out


def with_emitter_form_factors(form: np.ndarray, scene: Scene, patches: Patches) -> np.ndarray:
    """The form factors with the rays' values from each patch that does not glow to each that
    does (but for near neighbours), and back by reciprocity (``A_j F_ji = A_i F_ij``).

    A receiving patch's row keeps the sum its hemicube measured — the share of its hemisphere
    the scene fills, which the hemicube gets right even where it misplaces a sliver of lamp — by
    scaling its other entries; pairs of emitters keep the hemicube's values (in a scene that
    glows everywhere nothing changes)."""
    emitters, to_emitters = emitter_form_factors(scene, patches)
    form = form.copy()
    sizes = np.sqrt(patches.areas)
    gap = np.linalg.norm(patches.centroids[:, None] - patches.centroids[None, emitters], axis=2)
    keep = gap < NEAR * (sizes[:, None] + sizes[None, emitters])
    keep[emitters] = True  # emitter to emitter
    measured = form[:, emitters]
    cast = np.where(keep, measured, to_emitters)
    row_sum = form.sum(axis=1)
    others = row_sum - measured.sum(axis=1)  # what the hemicube gave everything but the emitters
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(others > 0.0, np.maximum(row_sum - cast.sum(axis=1), 0.0) / others, 1.0)
    form *= scale[:, None]
    form[:, emitters] = cast
    lit = np.setdiff1d(np.arange(len(patches)), emitters)
    form[np.ix_(emitters, lit)] = (patches.areas[lit, None] * cast[lit]).T / patches.areas[emitters, None]
    return form
