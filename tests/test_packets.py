"""raster_edu/raytrace/packets.py: a tile of rays traced together gives every ray exactly the hit
it gets alone (raster_edu/raytrace/traversal.py), bit for bit."""

import numpy as np
import pytest

from raster_edu.raytrace.bvh import build_bvh, traversal_stack
from raster_edu.raytrace.packets import P_FACE, P_T, P_U, P_V, packet_scratch, set_ray, trace_packet
from raster_edu.raytrace.traversal import traverse
from raster_edu.scene.meshes import icosphere, torus_knot


def alone(bvh, stack, o, d, t_max):
    return traverse(*bvh.kernel_args(), o, d, 0.0, t_max, False, np.zeros(0), stack)[:4]


def packet_of(bvh, stack, origins, directions, t_max):
    rays = packet_scratch(1)[0]
    for i, (o, d) in enumerate(zip(origins, directions)):
        set_ray(rays, i, o, d, t_max)
    trace_packet(*bvh.kernel_args(), rays, len(origins), stack)
    return [(int(rays[P_FACE, i]), rays[P_T, i], rays[P_U, i], rays[P_V, i]) for i in range(len(origins))]


def camera_tile(eye, centre, spread, n=8):
    """Rays from ``eye`` through an n×n grid around ``centre`` (a tile of a camera's pixels)."""
    x, y = np.meshgrid(np.linspace(-spread, spread, n), np.linspace(-spread, spread, n))
    targets = np.stack([centre[0] + x.ravel(), centre[1] + y.ravel(), np.full(n * n, centre[2])], axis=1)
    directions = targets - eye
    return np.repeat([eye], n * n, axis=0), directions / np.linalg.norm(directions, axis=1, keepdims=True)


@pytest.mark.parametrize("spread", [0.002, 0.05, 0.6])  # a few triangles wide, many, the whole knot
def test_a_packet_gives_every_ray_the_hit_it_gets_alone(spread):
    mesh = torus_knot(segments=96, sides=12)
    bvh = build_bvh(mesh.vertices, mesh.faces)
    stack = traversal_stack(bvh)[0]
    rng = np.random.default_rng(11)
    hits = 0
    for _ in range(6):
        eye = rng.uniform(-3.0, 3.0, 3)
        origins, directions = camera_tile(eye, rng.uniform(-0.5, 0.5, 3), spread)
        got = packet_of(bvh, stack, origins, directions, 50.0)
        for (o, d), together in zip(zip(origins, directions), got):
            assert together == alone(bvh, stack, o, d, 50.0)  # face, t, u, v: the same bits
            hits += together[0] >= 0
    assert hits > 0


def test_a_part_tile_parallel_rays_and_a_near_end():
    sphere = icosphere(4)
    bvh = build_bvh(sphere.vertices, sphere.faces)
    stack = traversal_stack(bvh)[0]
    grid = np.linspace(-1.2, 1.2, 37)  # 37 rays: a tile at the image's edge
    origins = np.stack([grid, 0.3 * grid, np.full(37, 3.0)], axis=1)
    directions = np.repeat([[0.0, 0.0, -1.0]], 37, axis=0)  # an orthographic camera's rays
    for t_max in (50.0, 1.5):  # the sphere begins at t = 2: 1.5 ends every ray before it
        got = packet_of(bvh, stack, origins, directions, t_max)
        want = [alone(bvh, stack, o, d, t_max) for o, d in zip(origins, directions)]
        assert got == want
        assert any(face >= 0 for face, *_ in got) == (t_max > 2.0)
