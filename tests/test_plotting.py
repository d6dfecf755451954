"""Figures: what they draw is what the renderer and the reflection models compute."""

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from raster_edu import render
from raster_edu.teaching.energy import directional_albedo
from raster_edu.teaching.matching import match_parameter
from raster_edu.teaching.plotting import (
    albedo_figure,
    brdf_figure,
    brdf_lobe,
    buffers_figure,
    compare,
    component_grid,
    coverage_figure,
    light_grid,
    render_component,
    save_figure,
    sweep_grid,
    tessellation_errors,
    tessellation_sweep,
)

SMALL = {"image": {"width": 40, "height": 40}}
TWO_LIGHTS = {
    "image": {"width": 40, "height": 40},
    "lights": [
        {"type": "ambient", "intensity": 0.5},
        {"type": "point", "position": [2.0, 2.0, 3.0]},
        {"type": "directional", "direction": [1.0, 0.0, -0.5], "color": [0.2, 0.4, 1.0]},
    ],
}


def shown_images(figure):
    return [ax.images[0].get_array() for ax in figure.axes if ax.images]


def test_compare_draws_each_variant_and_its_difference():
    figure = compare(SMALL, vary="shading", differences=True)
    assert isinstance(figure, Figure)
    images = shown_images(figure)
    assert len(images) == 5  # three renders, two difference maps
    for image, shading in zip(images[:3], ["lambert", "gouraud", "phong"]):
        np.testing.assert_array_equal(image, render(SMALL, shading=shading).color)
    luma = np.array([0.2126, 0.7152, 0.0722])
    expected = render(SMALL, shading="phong").color @ luma - render(SMALL, shading="lambert").color @ luma
    np.testing.assert_allclose(images[4], expected)
    titles = [ax.get_title() for ax in figure.axes]
    assert any(f"max {np.abs(expected).max():.3f}" in t for t in titles)


def test_compare_any_scene_key_and_bad_values():
    figure = compare(SMALL, vary="material.shininess", values=[2, 64])
    assert [ax.get_title() for ax in figure.axes if ax.images] == [
        "material.shininess = 2",
        "material.shininess = 64",
    ]
    with pytest.raises(ValueError, match="compare.values"):
        compare(SMALL, vary="material.ks")
    with pytest.raises(ValueError, match="shininess"):
        compare(SMALL, vary="material.shininess", values=[-1])


def test_compare_models_default_and_matched():
    figure = compare(SMALL, vary="model")
    titles = [ax.get_title() for ax in figure.axes if ax.images]
    assert titles == [
        f"model = {m}" for m in ("lambert", "phong", "blinn-phong", "gaussian", "cook-torrance", "oren-nayar")
    ]
    # Matched to the default Blinn-Phong n = 32, each model gets the parameter of equal half-width.
    scene = {**SMALL, "material": {"shininess": 32.0}}
    figure = compare(scene, vary="model", values=["phong", "cook-torrance", "lambert"], match=True)
    phong_n = match_parameter(32.0, "blinn-phong", "phong").value
    roughness = match_parameter(32.0, "blinn-phong", "beckmann").value
    titles = [ax.get_title() for ax in figure.axes if ax.images]
    assert titles == [
        f"phong\nshininess = {phong_n:.3g}",
        f"cook-torrance\nroughness = {roughness:.3g}",
        "lambert\nno highlight lobe",
    ]
    images = shown_images(figure)
    matched_ct = {**SMALL, "material": {"roughness": roughness}, "render": {"model": "cook-torrance"}}
    np.testing.assert_array_equal(images[1], render(matched_ct).color)
    assert "half-width at half maximum" in figure.get_suptitle()
    with pytest.raises(ValueError, match="compare.match"):
        compare(SMALL, vary="shading", match=True)
    with pytest.raises(ValueError, match="no highlight lobe"):
        compare({**SMALL, "render": {"model": "lambert"}}, vary="model", match=True)


def test_ambient_component_is_ka_times_ia_times_c():
    ambient = render_component(SMALL, "ambient")
    covered = render(SMALL).face_id >= 0
    # Default material: ka = 0.1, C = (0.8, 0.3, 0.2); one white ambient light of intensity 1.
    np.testing.assert_allclose(ambient[covered], np.tile([0.08, 0.03, 0.02], (covered.sum(), 1)), rtol=1e-6)
    assert np.all(ambient[~covered] == 0.0)
    with pytest.raises(ValueError, match="component"):
        render_component(SMALL, "glow")


def test_component_grid_rows_and_columns():
    figure = component_grid(SMALL, shadings=("gouraud", "phong"))
    images = shown_images(figure)
    assert len(images) == 8
    np.testing.assert_array_equal(images[3], render(SMALL, shading="gouraud").color)
    np.testing.assert_array_equal(
        images[6], render_component({**SMALL, "render": {"shading": "phong"}}, "specular")
    )


def test_light_grid_lights_add_up():
    images = shown_images(light_grid(TWO_LIGHTS))
    assert len(images) == 3
    ambient = render_component(TWO_LIGHTS, "ambient")
    total = images[0] + images[1] - ambient  # each panel holds the ambient term once
    unclamped = (images[0] < 1) & (images[1] < 1) & (total < 1)
    np.testing.assert_allclose(images[2][unclamped], total[unclamped], atol=1e-5)


def test_sweep_grid_shape_and_monotone_highlight():
    figure = sweep_grid(SMALL, "material.shininess", [1, 16, 128], row_values=["phong", "blinn-phong"])
    images = shown_images(figure)
    assert len(images) == 6
    # A higher exponent narrows the highlight: fewer bright pixels.
    bright = [(img.max(axis=2) > 0.9).sum() for img in images[:3]]
    assert bright[0] > bright[1] > bright[2]


def test_tessellation_errors_fall_as_triangles_grow():
    errors = tessellation_errors(SMALL, subdivisions=range(0, 4))
    assert errors["triangles"] == [20, 80, 320, 1280]
    for mode in ("flat", "gouraud"):
        assert all(a > b for a, b in zip(errors[mode], errors[mode][1:]))
    assert errors["gouraud"][-1] < errors["flat"][-1]
    figure = tessellation_sweep(SMALL, subdivisions=range(0, 3))
    assert len(figure.axes[0].lines) == 2


def test_brdf_lobes_by_hand():
    angles, lambert = brdf_lobe(SMALL, "lambert", incidence_deg=60.0)
    np.testing.assert_allclose(lambert, 0.7 * 0.5)  # kd · cos 60°, the same in every direction
    for model in ("phong", "blinn-phong"):
        angles, values = brdf_lobe(SMALL, model, incidence_deg=30.0)
        assert np.degrees(angles[np.argmax(values)]) == pytest.approx(30.0)  # the mirror direction
        # At the mirror direction R·V = N·H = 1: kd cos 30° + ks.
        assert values.max() == pytest.approx(0.7 * np.cos(np.radians(30)) + 0.5)
    figure = brdf_figure(SMALL, models=("phong", "blinn-phong"))
    assert sum(ax.name == "polar" for ax in figure.axes) == 2


def test_coverage_and_buffers_figures(tmp_path):
    scene = {
        "image": {"width": 12, "height": 10},
        "camera": {"projection": "orthographic"},
        "mesh": {"vertices": [[-0.8, -0.7, 0], [0.9, -0.3, 0], [0.1, 0.8, 0]]},
    }
    figure = coverage_figure(scene)
    assert len(figure.axes[0].lines) == 1  # the one triangle's outline
    dots = figure.axes[0].collections[0]
    assert len(dots.get_offsets()) == 120
    frame = render(scene)
    figure = buffers_figure(frame)
    path = tmp_path / "buffers.png"
    save_figure(figure, path, dpi=50)
    with Image.open(path) as image:
        assert image.size == (500, 180)


def test_albedo_figure_draws_the_energy_integrals():
    entries = [("lambert", "lambert", {"kd": 0.7}), ("phong n = 0", "phong", {"shininess": 0.0, "kd": 0.0})]
    figure = albedo_figure(entries, angles_deg=[0, 60], n_theta=32, n_phi=64)
    lambert, phong, limit = figure.axes[0].lines
    np.testing.assert_allclose(lambert.get_ydata(), [0.7, 0.7], atol=1e-12)  # albedo = kd
    # ks = 0.5 (default) times 1/cos θi: 0.5 at normal incidence, 1.0 at 60°.
    np.testing.assert_allclose(phong.get_ydata(), [0.5, 1.0], rtol=1e-6)
    assert phong.get_ydata()[1] == directional_albedo("phong", 60, entries[1][2], n_theta=32, n_phi=64).total
    assert list(limit.get_ydata()) == [1.0, 1.0]
