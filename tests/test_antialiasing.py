"""Anti-aliasing: the sample patterns, coverage per sample (hand-worked and watertight), the
resolve, MSAA with one sample = no anti-aliasing, and the scene keys."""

import numpy as np
import pytest

from raster_edu import SceneError, load_scene, render
from raster_edu.raster.rasterize import visible_samples
from raster_edu.raster.samples import PATTERNS, sample_offsets, sample_positions
from raster_edu.scene.choices import SAMPLE_COUNTS
from tests.test_rasterize import window_to_clip

W, H = 20, 16


def test_the_4x_pattern_is_direct3ds():
    np.testing.assert_array_equal(
        sample_positions(4), [[0.375, 0.125], [0.875, 0.375], [0.125, 0.625], [0.625, 0.875]]
    )
    # From the centre in fixed point, y up: sample 0 is 1/8 pixel left and 3/8 pixel up.
    np.testing.assert_array_equal(sample_offsets(4)[0], [-32, 96])


@pytest.mark.parametrize("count", SAMPLE_COUNTS)
def test_patterns_are_distinct_points_of_the_sixteenth_grid_inside_the_pixel(count):
    assert set(PATTERNS) == set(SAMPLE_COUNTS)
    positions = sample_positions(count)
    assert positions.shape == (count, 2)
    assert len({tuple(p) for p in positions}) == count
    assert np.all((positions >= 0) & (positions < 1))
    np.testing.assert_array_equal(positions * 16, np.round(positions * 16))
    # Each column and each row of the 16 x 16 grid holds at most one sample (n-rooks): a near
    # vertical or near horizontal edge meets the samples one at a time.
    for axis in (0, 1):
        assert len(set(positions[:, axis])) == count


def rectangle(x0, x1, y0, y1):
    """Two triangles covering window x in [x0, x1], y in [y0, y1] (pixels, y up)."""
    clip = window_to_clip([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], W, H)
    return clip, np.array([[0, 1, 2], [0, 2, 3]])


def test_coverage_per_sample_hand_worked():
    # Right edge at window x = 10.3: pixel column 10's samples lie at x = 10 + (0.375, 0.875,
    # 0.125, 0.625), so only sample 2 (10.125) is left of the edge. Top edge at window y = 12.3:
    # window row 12's samples lie at y = 12 + 1 − (0.125, 0.375, 0.625, 0.875) (y down in the
    # pattern, up in the window), so only sample 3 (12.125) is below it.
    clip, faces = rectangle(2.0, 10.3, 2.0, 12.3)
    covered = visible_samples(clip, faces, W, H, samples=4)[0].face_id >= 0  # (4, H, W)
    row = H - 1 - 12  # window row 12 as an image row
    assert covered[:, row + 1, 10].tolist() == [False, False, True, False]  # right edge only
    assert covered[:, row, 5].tolist() == [False, False, False, True]  # top edge only
    assert covered[:, row, 10].tolist() == [False, False, False, False]  # both: (10.125, 12.375) is above
    assert covered[:, row + 1, 5].all() and not covered[:, row + 1, 11].any()


@pytest.mark.parametrize("count", [4, 8, 16])
@pytest.mark.parametrize("seed", [0, 1])
def test_a_closed_fan_is_watertight_at_every_sample(count, seed):
    # A fan around a centre, corners on the 1/16-pixel grid, where the samples lie: many samples
    # fall exactly on an edge or a corner, and the top-left rule must give each to one triangle.
    rng = np.random.default_rng(seed)
    n = 9
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    radius = rng.uniform(3, 7, n)
    centre = np.round(rng.uniform(7, 9, 2) * 16) / 16
    rim = centre + np.round(np.column_stack([np.cos(angles), np.sin(angles)]) * radius[:, None] * 16) / 16
    clip = window_to_clip(np.vstack([centre, rim]), W, H)
    faces = np.array([[0, 1 + k, 1 + (k + 1) % n] for k in range(n)])
    counts = np.zeros((count, H, W), dtype=int)
    for face in faces:  # each triangle alone, so no depth test hides a double cover
        counts += visible_samples(clip, face[None], W, H, samples=count)[0].face_id >= 0
    assert counts.max() == 1
    # Samples strictly inside the star-shaped fan are all covered (the centre sees every rim
    # point, so inside means: inside the triangle of the sector the sample's angle falls in).
    offsets = sample_positions(count)
    cols, rows = np.meshgrid(np.arange(W), np.arange(H))
    inside = np.zeros_like(counts, dtype=bool)
    for s, (ox, oy) in enumerate(offsets):
        x, y = cols + ox, (H - rows) - oy  # window position of sample s of each pixel
        for k in range(n):
            a, b = rim[k], rim[(k + 1) % n]
            edges = [(centre, a), (a, b), (b, centre)]
            e = [(q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0]) for p, q in edges]
            inside[s] |= (e[0] > 1e-9) & (e[1] > 1e-9) & (e[2] > 1e-9)
    assert np.all(counts[inside] == 1)
    assert counts.sum() > inside.sum() * 0.9


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sample_coverage_matches_its_numpy_twin(seed):
    from raster_edu.checks.reference import naive_sample_coverage
    from raster_edu.raster.binning import bin_triangles
    from raster_edu.raster.clipping import clip_mesh
    from raster_edu.raster.coverage import sample_coverage
    from raster_edu.raster.edges import window_coordinates
    from raster_edu.raster.samples import sample_reach
    from raster_edu.raster.setup import setup_triangles

    rng = np.random.default_rng(seed)
    clip = np.column_stack([rng.uniform(-1.1, 1.1, (30, 2)), rng.uniform(-0.9, 0.9, 30), np.ones(30)])
    faces = rng.integers(0, 30, (40, 3))
    offsets = sample_offsets(8)
    clipped = clip_mesh(clip, faces)
    window = window_coordinates(clipped.vertices_clip, W, H)
    triangles = setup_triangles(clipped, window, W, H, False, sample_reach(offsets))
    ours = sample_coverage(triangles, bin_triangles(triangles, H), window, W, H, offsets)
    twin = naive_sample_coverage(window, triangles.corners, triangles.area2, offsets, W, H)
    np.testing.assert_array_equal(ours.clipped_tri_id, twin)
    assert 0.2 < (twin >= 0).mean() < 0.95


def flat_scene(**render_keys):
    """A constant-coloured triangle on a grey background: ambient light only, ka = 1."""
    return load_scene(
        {
            "image": {"width": W, "height": H, "background": [0.2, 0.2, 0.2]},
            "camera": {"projection": "orthographic", "eye": [0, 0, 3], "height": 2.0},
            "mesh": {"vertices": [[-0.9, -0.8, 0], [0.7, -0.5, 0], [-0.2, 0.9, 0]]},
            "material": {"color": [1.0, 0.5, 0.0], "ka": 1.0, "kd": 0.0, "ks": 0.0},
            "lights": [{"type": "ambient", "color": [1, 1, 1], "intensity": 1.0}],
            "render": {"shading": "flat", **render_keys},
        }
    )


@pytest.mark.parametrize("method", ["msaa", "ssaa"])
def test_resolve_is_the_mean_over_samples(method):
    # Every sample shows the triangle's colour (1, 0.5, 0) or the background 0.2: the pixel is
    # the covered fraction f of the way from the background to the colour.
    scene = flat_scene(antialiasing=method, samples=8)
    frame = render(scene)
    from raster_edu.render import transform_mesh

    geometry = transform_mesh(scene)
    fraction = (visible_samples(geometry.vertices_clip, geometry.faces, W, H, 8)[0].face_id >= 0).mean(axis=0)
    for channel, value in enumerate([1.0, 0.5, 0.0]):
        expected = 0.2 + fraction * (value - 0.2)
        np.testing.assert_allclose(frame.color[..., channel], expected, atol=1e-6)
    assert 0 < np.count_nonzero((fraction > 0) & (fraction < 1)) < fraction.size


@pytest.mark.parametrize("method", ["msaa", "ssaa"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
@pytest.mark.parametrize("rasterizer", ["barycentric", "scanline"])
def test_one_sample_is_no_antialiasing_bit_for_bit(method, shading, rasterizer):
    scene = {
        "image": {"width": 48, "height": 40},
        "mesh": {"primitive": "teapot"},
        "camera": {"eye": [1, 2, 4]},
    }
    keys = {"shading": shading, "rasterizer": rasterizer, "gamma": "srgb", "shadows": True}
    plain = render(scene, **keys)
    one = render(scene, **keys, antialiasing=method, samples=1)
    for name in ("color", "depth", "face_id", "object_id"):
        np.testing.assert_array_equal(getattr(one, name), getattr(plain, name), err_msg=name)


def test_msaa_shades_a_pixel_inside_one_triangle_once_at_its_centre():
    # Where all the samples and the centre see one triangle, MSAA's colour is the plain frame's
    # exactly (one shading, at the centre); SSAA shades the samples and differs a little.
    scene = {"image": {"width": 64, "height": 64}, "mesh": {"primitive": "icosphere", "subdivisions": 1}}
    plain = render(scene)
    msaa, ssaa = render(scene, antialiasing="msaa"), render(scene, antialiasing="ssaa")
    from raster_edu.render import transform_mesh

    geometry = transform_mesh(load_scene(scene))
    ids = visible_samples(geometry.vertices_clip, geometry.faces, 64, 64, 4)[0].face_id
    interior = np.all(ids == plain.face_id, axis=0) & (plain.face_id >= 0)
    assert interior.sum() > 1000
    np.testing.assert_array_equal(msaa.color[interior], plain.color[interior])
    assert np.abs(ssaa.color[interior] - plain.color[interior]).max() > 1e-4
    # At the silhouette the samples are mixed with the background: MSAA and SSAA agree there
    # to within the shading's variation over a pixel.
    edge = np.any(ids >= 0, axis=0) & np.any(ids < 0, axis=0)
    assert edge.sum() > 50
    assert np.abs(msaa.color[edge] - ssaa.color[edge]).max() < 0.1


def test_pixel_record_is_the_fragment_of_most_samples():
    clip, faces = rectangle(2.0, 10.3, 2.0, 12.3)
    samples, fragments = visible_samples(clip, faces, W, H, samples=4)
    row = H - 1 - 12
    assert fragments.pixel.face_id[row + 1, 10] == -1  # one sample of four: background wins
    assert fragments.uncovered[row + 1, 10] == 3
    assert fragments.pixel.face_id[row + 1, 9] >= 0
    assert fragments.layers == 2  # the two triangles meet on the diagonal
    # Every sample is counted once: by the pixel's main fragment, one of its others, or the
    # background; the others are listed only where a pixel has two triangles.
    counted = fragments.count + fragments.uncovered
    cols, window_rows = fragments.extra.pixel.T
    np.add.at(counted, (H - 1 - window_rows, cols), fragments.extra.count)
    assert np.all(counted == 4)
    ids = samples.clipped_tri_id
    distinct = sum((ids == t).any(axis=0) for t in range(len(faces)))
    np.testing.assert_array_equal(fragments.per_pixel(), distinct)
    main = fragments.pixel.clipped_tri_id
    assert 0 < len(fragments.extra.count) == distinct.sum() - np.count_nonzero(main >= 0)
    assert np.all(fragments.extra.clipped_tri_id != main[H - 1 - window_rows, cols])


def test_scene_keys_and_their_errors():
    assert load_scene({"render": {"antialiasing": "msaa"}}).render["samples"] == 4
    assert load_scene({"render": {"antialiasing": "msaa", "samples": 16}}).render["samples"] == 16
    assert load_scene({}).render["antialiasing"] == "none"
    # Switched on by an override with samples at its plain default: the anti-aliasing default.
    assert load_scene({}).with_values({"render.antialiasing": "ssaa"}).render["samples"] == 4
    with pytest.raises(SceneError, match=r"render\.antialiasing: 'fxaa'"):
        load_scene({"render": {"antialiasing": "fxaa"}})
    with pytest.raises(SceneError, match=r"render\.samples: 9 is not a sample count"):
        load_scene({"render": {"antialiasing": "msaa", "samples": 9}})
    with pytest.raises(SceneError, match=r"render\.samples: 8 must be a square"):
        load_scene({"render": {"antialiasing": "msaa", "samples": 8, "method": "raytrace"}})
    with pytest.raises(SceneError, match=r"render\.samples"):
        render({}, antialiasing="msaa", samples=0)
    # The samples count in the memory budget: 16 per pixel of 4096² is about 10 GiB.
    with pytest.raises(SceneError, match=r"render\.samples: 16 samples per pixel of a 4096x4096 frame"):
        render({"image": {"width": 4096, "height": 4096}}, antialiasing="msaa", samples=16)


def test_command_line_flags(tmp_path, capsys):
    from raster_edu.cli import main

    scene = tmp_path / "scene.toml"
    scene.write_text('[image]\nwidth = 24\nheight = 20\n[mesh]\nprimitive = "icosphere"\n')
    npy = tmp_path / "msaa.npy"
    args = ["render", str(scene), "-o", str(tmp_path / "msaa.png"), "--npy", str(npy)]
    assert main([*args, "--antialiasing", "msaa", "--samples", "8"]) == 0
    np.testing.assert_array_equal(np.load(npy), render(scene, antialiasing="msaa", samples=8).color)
    capsys.readouterr()
    assert main([*args, "--antialiasing", "msaa", "--samples", "3"]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "render.samples: 3 is not a sample count" in error[0]


def msaa_fragments_of_textured_teapot(width=48, height=40):
    """The pieces MSAA hands the shading stage for an 8x textured teapot: ``(geometry, lighting,
    triangles, window, fragments)``."""
    from raster_edu.raster.binning import bin_triangles
    from raster_edu.raster.clipping import clip_mesh
    from raster_edu.raster.edges import window_coordinates
    from raster_edu.raster.samples import sample_fragments, sample_reach
    from raster_edu.raster.setup import setup_triangles
    from raster_edu.render import scene_lighting, transform_mesh

    scene = load_scene(
        {
            "image": {"width": width, "height": height},
            "mesh": {"primitive": "teapot"},
            "camera": {"eye": [1, 2, 4]},
            "material": {"color_map": {"pattern": "uv-test"}},
        }
    )
    geometry = transform_mesh(scene)
    lighting = scene_lighting(scene, geometry)
    offsets = sample_offsets(8)
    clipped = clip_mesh(geometry.vertices_clip, geometry.faces)
    window = window_coordinates(clipped.vertices_clip, width, height)
    triangles = setup_triangles(clipped, window, width, height, False, sample_reach(offsets))
    bins = bin_triangles(triangles, height)
    _, fragments = sample_fragments(triangles, bins, window, width, height, offsets, keep_samples=False)
    return geometry, lighting, triangles, window, fragments


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_listed_fragments_shade_as_they_would_in_an_image(shading):
    # MSAA shades the edge pixels' other fragments as a compact list, each entry at the pixel it
    # names; put each of them in an image-sized layer at its own pixel instead, and the shading
    # stage must give it the same colour, bit for bit (textured, so the quad derivatives of the
    # texture lookup are taken at the named pixel too).
    from raster_edu.raster.coverage import VisibilityBuffer
    from raster_edu.raster.rasterize import Visibility
    from raster_edu.shade.antialiasing import fragment_list_visibility
    from raster_edu.shade.shading import shade_fragments

    width, height = 48, 40
    geometry, lighting, triangles, window, fragments = msaa_fragments_of_textured_teapot(width, height)
    extra = fragments.extra
    assert len(extra.count) > 100
    listed = fragment_list_visibility(extra, triangles, window, True, width)
    ours = shade_fragments(shading, listed, *geometry.shading_args(), lighting).reshape(-1, 3)
    # Entry i goes into layer k, k the number of entries of its pixel before it.
    image_rows = height - 1 - extra.pixel[:, 1]
    cols = extra.pixel[:, 0]
    layer_of = np.zeros(len(cols), dtype=int)
    seen = {}
    for i, key in enumerate(zip(image_rows.tolist(), cols.tolist())):
        layer_of[i] = seen.get(key, 0)
        seen[key] = layer_of[i] + 1
    assert layer_of.max() >= 1  # some pixel has two others: the layers are not the list
    for k in range(layer_of.max() + 1):
        mine = layer_of == k
        ids = np.full((height, width), -1, dtype=np.int32)
        ids[image_rows[mine], cols[mine]] = extra.clipped_tri_id[mine]
        faces = np.where(ids >= 0, triangles.source[ids], -1).astype(np.int32)
        layer = Visibility(VisibilityBuffer(np.ones((height, width)), ids, faces), triangles, window, True)
        theirs = shade_fragments(shading, layer, *geometry.shading_args(), lighting)
        np.testing.assert_array_equal(ours[: len(cols)][mine], theirs[image_rows[mine], cols[mine]])
    # The padding after the last entry shows nothing.
    assert np.all(ours[len(cols) :] == 0)


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_main_and_listed_fragments_shaded_together_as_apart(shading):
    # MSAA shades its two sets of fragments in one call, so that flat and Gouraud light each
    # face or vertex once: the colours must be those of shading each set on its own, bit for bit.
    from raster_edu.raster.rasterize import Visibility
    from raster_edu.shade.antialiasing import fragment_list_visibility
    from raster_edu.shade.shading import shade_fragment_sets, shade_fragments

    geometry, lighting, triangles, window, fragments = msaa_fragments_of_textured_teapot()
    main = Visibility(fragments.pixel, triangles, window, True)
    listed = fragment_list_visibility(fragments.extra, triangles, window, True)
    together = shade_fragment_sets(shading, (main, listed), *geometry.shading_args(), lighting)
    for visibility, color in zip((main, listed), together):
        alone = shade_fragments(shading, visibility, *geometry.shading_args(), lighting)
        np.testing.assert_array_equal(color, alone)
    assert np.count_nonzero(together[1]) > 100  # the list was shaded, not left black
    with pytest.raises(ValueError, match="^render.shading: 'toon' is not one of"):
        shade_fragment_sets("toon", (main,), *geometry.shading_args(), lighting)
