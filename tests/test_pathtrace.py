"""The path-traced reference: a furnace with its closed form, the Cornell box against radiosity,
the closed-form radiance above a glowing square, its error bars, determinism, and the Frame."""

from pathlib import Path

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.gi import radiosity as rad
from raster_edu.gi.pathtrace import cosine_direction, path_trace, random_unit
from raster_edu.raytrace.world import face_tables as traced_face_tables
from raster_edu.render import Frame, face_tables, split_objects

SCENES = Path(__file__).resolve().parent.parent / "scenes"
PATCHES = 2000  # the radiosity patches of the Cornell box check (the performance scale)


def furnace(emission, albedo, samples=64, size=16):
    """Inside a closed sphere (an icosphere turned inside out by a negative scale) whose walls
    emit ``emission`` and reflect ``albedo``: every ray sees ``E / (1 − ρ)``."""
    return load_scene(
        {
            "mesh": {"primitive": "icosphere", "subdivisions": 3, "scale": -2.0},
            "material": {"emission": emission, "color": [1.0, 1.0, 1.0], "kd": albedo, "ks": 0.0},
            "camera": {"eye": [0.0, 0.0, 0.5], "target": [0.0, 0.0, -1.0], "near": 0.01},
            "lights": [],
            "image": {"width": size, "height": size},
            "render": {"samples": samples, "shading": "flat"},
        }
    )


def test_cosine_directions_have_the_cosine_density():
    rng = np.random.default_rng(0)
    n = np.array([0.0, 0.6, 0.8])
    cosines = np.array([np.dot(cosine_direction(n, *rng.random(2)), n) for _ in range(20000)])
    assert cosines.min() >= 0.0
    # with density cos θ / π, E[cos θ] = 2/3 and E[cos² θ] = 1/2
    assert cosines.mean() == pytest.approx(2 / 3, abs=0.01)
    assert (cosines**2).mean() == pytest.approx(0.5, abs=0.01)


def test_two_dimensions_of_the_random_numbers_fill_the_unit_square():
    """The pairs a path draws a direction or a lamp point from, (u(c), u(c + 1)), must cover the
    square evenly: counts in an 8 × 8 grid within 4 standard deviations of the mean, and the
    offsets u(c + 1) − u(c) spread out, not a few fixed values."""
    seeds = np.arange(6400)
    pairs = np.array([[random_unit(int(s), 5, c) for c in (4, 5)] for s in seeds])
    counts, _, _ = np.histogram2d(pairs[:, 0], pairs[:, 1], bins=8, range=[[0, 1], [0, 1]])
    assert np.all(np.abs(counts - 100.0) < 4 * 10.0)
    assert len(np.unique(np.round((pairs[:, 1] - pairs[:, 0]) % 1.0, 3))) > 900
    assert abs(np.corrcoef(pairs.T)[0, 1]) < 0.05


@pytest.mark.parametrize("albedo", [0.0, 0.3, 0.6])
def test_the_furnace_has_its_closed_form_within_the_reported_error(albedo):
    emission = np.array([0.5, 1.0, 0.25])
    mean, error, _ = path_trace(furnace(emission.tolist(), albedo, samples=256), progress=False)
    exact = emission / (1.0 - albedo)
    pixels = mean.shape[0] * mean.shape[1]
    image_error = np.sqrt((error**2).sum(axis=(0, 1))) / pixels  # the error of the image's mean
    assert np.all(np.abs(mean.mean(axis=(0, 1)) - exact) <= 4 * image_error + 1e-12)
    if albedo == 0.0:
        np.testing.assert_array_equal(mean, np.broadcast_to(emission, mean.shape))  # no bounce, no noise


def test_the_error_bar_shrinks_as_one_over_the_root_of_the_samples():
    few = path_trace(furnace([1.0, 1.0, 1.0], 0.6, samples=16, size=8), progress=False)[1].mean()
    many = path_trace(furnace([1.0, 1.0, 1.0], 0.6, samples=256, size=8), progress=False)[1].mean()
    # 16 times the samples: about a quarter of the error (a 16-sample estimate of the spread is
    # itself rough, and misses the rare long paths more often)
    assert 2.5 < few / many < 5.0


def square(z, up):
    faces = [[0, 1, 2], [0, 2, 3]] if up else [[0, 2, 1], [0, 3, 2]]
    return {"vertices": [[-0.5, -0.5, z], [0.5, -0.5, z], [0.5, 0.5, z], [-0.5, 0.5, z]], "faces": faces}


def test_above_a_glowing_square_the_radiance_has_its_closed_form():
    """A white square (ρ = 0.5) one unit above a glowing unit square: at its centre the view
    factor to the glowing square is 0.2394 (four corner rectangles of ½ × ½), so L = ρ · 0.2394."""
    scene = load_scene(
        {
            "objects": [
                {**square(0.0, True), "material": {"emission": [1.0, 1.0, 1.0], "kd": 0.0, "ks": 0.0}},
                {**square(1.0, False), "material": {"color": [1.0, 1.0, 1.0], "kd": 0.5, "ks": 0.0}},
            ],
            # the camera, between the squares, looks steeply up at the centre of the upper one
            "camera": {"eye": [0.0, -0.2, 0.5], "target": [0.0, 0.0, 1.0], "fov_y": 2.0, "near": 0.01},
            "image": {"width": 4, "height": 4},
            "lights": [],
            "render": {"samples": 1024, "shading": "flat", "model": "lambert"},
        }
    )
    mean, error, fragments = path_trace(scene, progress=False)
    frame = split_objects(Frame(mean, fragments.depth, fragments.face_id), *traced_face_tables(scene))
    assert np.all(frame.object_id == 1)
    a, b = 0.5, 1.0
    corner = (a / np.sqrt(1 + a * a)) * np.arctan(a / np.sqrt(1 + a * a)) / np.pi  # F of one ½ × ½ corner
    expected = 0.5 * 4 * corner / b
    assert mean.mean() == pytest.approx(expected, abs=4 * error.mean() / 4 + 2e-3)


def test_same_image_for_one_and_two_threads(monkeypatch):
    from raster_edu.core import workers

    scene = furnace([1.0, 0.5, 0.25], 0.5, samples=16, size=12)
    two = path_trace(scene, progress=False)[0]
    monkeypatch.setattr(workers, "thread_count", lambda: 1)
    one = path_trace(scene, progress=False)[0]
    np.testing.assert_array_equal(one, two)
    np.testing.assert_array_equal(path_trace(scene, progress=False)[0], two)  # and run to run


def test_the_cornell_box_agrees_with_radiosity_on_each_wall():
    """The radiosity solution (each patch's radiance, seen at the pixels: ``display = "flat"``),
    its Gouraud display too, and the path-traced image agree on each wall's mean radiance
    within 3 %."""
    scene = load_scene(SCENES / "cornell_box.toml").with_values(
        {
            "image.width": 40,
            "image.height": 40,
            "render.samples": 144,
            "radiosity.patches": PATCHES,
            "radiosity.display": "flat",
        }
    )
    mean, error, fragments = path_trace(scene, progress=False)
    traced = split_objects(Frame(mean, fragments.depth, fragments.face_id), *traced_face_tables(scene))
    solution = rad.radiosity(scene, progress=False)
    color, rad_fragments = rad.radiosity_image(scene, solution, progress=False)
    gouraud = rad.radiosity_image(scene.with_values({"radiosity.display": "gouraud"}), solution)[0]
    solved = split_objects(Frame(color, rad_fragments.depth, rad_fragments.face_id), *face_tables(scene))
    # Compare away from each wall's outline, where the path tracer's jittered samples also see
    # the neighbouring surface (anti-aliasing) and the radiosity image does not.
    ids = traced.object_id
    inner = np.zeros(ids.shape, dtype=bool)
    inner[1:-1, 1:-1] = True
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            inner &= np.roll(np.roll(ids, dr, 0), dc, 1) == ids
    inner &= solved.object_id == ids  # (the two see the same surfaces, but at a pixel centre on an edge)
    names = [
        line.split("#")[1].strip()
        for line in (SCENES / "cornell_box.toml").read_text().splitlines()
        if line.startswith("[[objects]]")
    ]
    luminance = np.array([0.2126, 0.7152, 0.0722])
    for wall in ("floor", "ceiling", "back wall", "red wall", "green wall"):
        pixels = (ids == names.index(wall)) & inner
        assert pixels.sum() > 30
        reference = mean[pixels].mean(axis=0) @ luminance
        # the reference's own error bar on this mean is well inside the tolerance
        assert np.sqrt((error[pixels] ** 2).sum(axis=0)) @ luminance / pixels.sum() < 0.012 * reference
        ratio = (color[pixels].mean(axis=0) @ luminance) / reference
        # measured (40 x 40, 144 paths, 2,118 patches): floor 0.990, ceiling 1.014, back wall 1.010,
        # red wall 1.000, green wall 0.999; the Gouraud display, whose corners average the
        # patches around them, 0.992, 1.002, 0.982, 0.992, 0.985
        assert ratio == pytest.approx(1.0, abs=0.03), wall
        shown = (gouraud[pixels].mean(axis=0) @ luminance) / reference
        assert shown == pytest.approx(1.0, abs=0.03), wall


def test_render_method_pathtrace_gives_a_frame():
    frame = render(furnace([0.2, 0.2, 0.2], 0.5, samples=4, size=8), method="pathtrace", gamma=1.0)
    assert frame.color.shape == (8, 8, 3) and frame.color.dtype == np.float32
    assert np.all(frame.object_id == 0) and np.all(frame.face_id >= 0)
    assert np.all((frame.color > 0.25) & (frame.color < 0.6))  # 0.2 / (1 − 0.5) = 0.4, noisy
