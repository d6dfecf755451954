"""Each compiled stage of the pipeline against its naive numpy twin (raster_edu.checks.reference)."""

import numpy as np
import pytest

from raster_edu.checks import reference
from raster_edu.raster.binning import BAND, bin_triangles
from raster_edu.raster.clipping import NEAR_AND_GUARD, clip_faces, clip_mesh
from raster_edu.raster.edges import window_coordinates
from raster_edu.raster.rasterize import resolve, visible_surfaces
from raster_edu.raster.setup import setup_triangles
from raster_edu.render import shadow_pass, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.shade.lighting import pack_lights
from raster_edu.shade.shadows import map_visibility


def random_clip(rng, count, spread=1.3, z=0.9):
    """``count`` clip-space points with w = 1 scattered over (and a little beyond) the view."""
    xy = rng.uniform(-spread, spread, (count, 2))
    return np.column_stack([xy, rng.uniform(-z, z, count), np.ones(count)])


@pytest.mark.parametrize("seed", range(4))
def test_clip_faces_matches_its_twin(seed):
    rng = np.random.default_rng(seed)
    # Vertices behind the eye (w < 0), near the near plane and far outside the guard band.
    clip = rng.normal(scale=[6.0, 6.0, 2.0, 1.0], size=(60, 4))
    clip[:, 3] += 0.3
    faces = rng.integers(0, 60, (80, 3)).astype(np.int32)
    ids = np.arange(80, dtype=np.int32)
    vertices, weights, source = clip_faces(clip, faces, ids, NEAR_AND_GUARD)
    twin = reference.naive_clip_faces(clip, faces, ids)
    assert len(source) > 20  # faces were kept, and some cut into several pieces
    np.testing.assert_array_equal(source, twin[2])
    np.testing.assert_allclose(vertices, twin[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(weights, twin[1], rtol=1e-12, atol=1e-12)
    # A made corner is the weighted mix of its source face's corners.
    np.testing.assert_allclose(
        np.einsum("kc,kcd->kd", weights, clip[faces[np.repeat(source, 3)]]), vertices, atol=1e-9
    )


@pytest.mark.parametrize("cull", [False, True])
def test_triangle_setup_and_binning_match_their_twins(cull):
    rng = np.random.default_rng(3)
    width, height = 70, 53
    clip = random_clip(rng, 300)
    faces = rng.integers(0, 300, (500, 3)).astype(np.int32)
    clipped = clip_mesh(clip, faces)
    window = window_coordinates(clipped.vertices_clip, width, height)
    triangles = setup_triangles(clipped, window, width, height, cull)
    corners, area2, box = reference.naive_triangle_setup(
        window.x_fixed, window.y_fixed, clipped.tri_corners, width, height, cull
    )
    drawn = area2 > 0
    assert 50 < drawn.sum() < len(area2)  # some draw, some do not
    np.testing.assert_array_equal(triangles.area2, area2)
    np.testing.assert_array_equal(triangles.corners[drawn], corners[drawn])
    np.testing.assert_array_equal(triangles.box[drawn], box[drawn])
    bins = bin_triangles(triangles, height)
    twin = reference.naive_bins(area2, box, height, BAND)
    assert [bins.members[bins.offsets[b] : bins.offsets[b + 1]].tolist() for b in range(len(twin))] == twin


@pytest.mark.parametrize("interpolation", ["perspective", "affine"])
def test_resolve_matches_its_twin(interpolation):
    rng = np.random.default_rng(5)
    clip = random_clip(rng, 120, spread=0.9)
    clip *= rng.uniform(0.5, 3.0, (120, 1))  # w from 0.5 to 3: perspective weights differ
    faces = rng.integers(0, 120, (150, 3)).astype(np.int32)
    visibility = visible_surfaces(clip, faces, 48, 40, interpolation=interpolation)
    assert visibility.triangles.first_clipped == len(clip)  # nothing was cut: the twin's case
    fragments = resolve(visibility)
    tri = visibility.triangles
    bary = reference.naive_resolve(
        visibility.buffer.clipped_tri_id,
        tri.corners,
        tri.swapped,
        visibility.window.x_fixed,
        visibility.window.y_fixed,
        visibility.window.inv_w,
        interpolation == "perspective",
    )
    assert (fragments.face_id >= 0).sum() > 500
    np.testing.assert_allclose(fragments.bary, bary, atol=1e-12)
    ids = visibility.buffer.clipped_tri_id
    np.testing.assert_array_equal(fragments.face_id, np.where(ids >= 0, tri.source[ids], -1))


def test_shadow_map_visibility_matches_its_twin():
    scene = load_scene(
        {
            "mesh": {"primitive": "icosphere", "subdivisions": 2, "scale": 0.5},
            "lights": [{"type": "directional", "direction": [0.3, -1.0, -0.2]}],
            "render": {"shadows": True, "shadow_map_size": 64, "pcf": 3},
        }
    )
    _, lights = pack_lights(scene.lights)
    shadows = shadow_pass(scene, transform_mesh(scene), lights).kernel_args()
    rng = np.random.default_rng(0)
    points, slopes = rng.uniform(-0.8, 0.8, (300, 3)), rng.uniform(0.0, 3.0, 300)
    values = [map_visibility(shadows, 0, p, tan) for p, tan in zip(points, slopes)]
    twins = [reference.naive_map_visibility(shadows, 0, p, tan) for p, tan in zip(points, slopes)]
    assert len(set(values)) > 2  # lit, shadowed and in between (PCF)
    assert values == twins


def test_outcode_comparisons_are_the_plane_tests():
    from raster_edu.raster.clipping import NEAR_AND_GUARD, VIEW_VOLUME, near_and_guard_bits, view_volume_bits

    rng = np.random.default_rng(1)
    points = rng.normal(scale=[10.0, 10.0, 2.0, 1.0], size=(4000, 4))
    points[:1000, 2] = -points[:1000, 3]  # exactly on the near plane
    points[1000:1500, 0] = 8.0 * points[1000:1500, 3]  # exactly on a guard plane
    for bits, planes in ((view_volume_bits, VIEW_VOLUME), (near_and_guard_bits, NEAR_AND_GUARD)):
        outside = points @ planes.T < 0.0
        expected = (outside * (1 << np.arange(len(planes)))).sum(axis=1)
        assert [bits(*p) for p in points] == expected.tolist()
        assert 0 < np.count_nonzero(expected) < len(points)
