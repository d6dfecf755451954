"""Lights: spot cones, inverse-square falloff, area-light sampling, and their validation."""

import numpy as np
import pytest

from raster_edu.checks import reference
from raster_edu.render import render
from raster_edu.scene.schema import load_scene
from raster_edu.shade.lighting import (
    L_COLOR,
    L_POSITION,
    L_SOURCE,
    area_samples,
    cone_falloff,
    light_sample,
    light_terms,
    pack_lights,
    pack_material,
)
from raster_edu.shade.reflection import LAMBERT, N_PARAMS
from raster_edu.shade.shadows import no_shadow_maps

WHITE = {"color": [1.0, 1.0, 1.0], "specular_color": [1.0, 1.0, 1.0], "ka": 0.0, "kd": 1.0, "ks": 0.0}
MATERIAL = pack_material(WHITE, np.zeros(N_PARAMS))
UP = np.array([0.0, 0.0, 1.0])


def lights(*tables):
    """Validated light dicts, as the renderer receives them."""
    return load_scene({"lights": list(tables)}).lights


def diffuse_at(light_tables, p, n=UP):
    """kd·C·Σ att·spot·I·max(N·L, 0) at one point, through the kernels (white Lambert material)."""
    ambient, rows = pack_lights(lights(*light_tables))
    out = np.empty((3, 3))
    light_terms(
        np.asarray(p, float), n, UP, MATERIAL, LAMBERT, ambient, rows, no_shadow_maps().kernel_args(), out
    )
    return out[1, 0]


def spot_factor_at(angle_deg, inner, outer):
    """The spot factor at a point seen at ``angle_deg`` off the axis of a spot pointing down −z."""
    spot = {
        "type": "spot",
        "position": [0, 0, 0],
        "direction": [0, 0, -1],
        "inner_deg": inner,
        "outer_deg": outer,
    }
    _, rows = pack_lights(lights(spot))
    a = np.radians(angle_deg)
    p = np.array([np.sin(a), 0.0, -np.cos(a)]) * 2.0
    return light_sample(rows[0], p, UP, UP, MATERIAL, LAMBERT)[3]


def test_spot_factor_is_one_inside_the_inner_cone_and_zero_outside_the_outer():
    assert spot_factor_at(0.0, 20, 40) == 1.0
    assert spot_factor_at(19.9, 20, 40) == 1.0
    assert spot_factor_at(40.1, 20, 40) == 0.0
    assert spot_factor_at(89.0, 20, 40) == 0.0


def test_spot_factor_between_the_cones_is_the_smoothstep_of_the_cosine():
    # Choose the angle whose cosine lies a quarter of the way from cos 40° to cos 20°:
    # t = 1/4, smoothstep = t²(3 − 2t) = (1/16)(5/2) = 5/32.
    c_in, c_out = np.cos(np.radians(20)), np.cos(np.radians(40))
    angle = np.degrees(np.arccos(c_out + 0.25 * (c_in - c_out)))
    assert spot_factor_at(angle, 20, 40) == pytest.approx(5 / 32, abs=1e-12)
    # Halfway in cosine: t = 1/2 gives exactly 1/2.
    assert spot_factor_at(np.degrees(np.arccos((c_in + c_out) / 2)), 20, 40) == pytest.approx(0.5, abs=1e-12)


def test_cone_falloff_is_monotone_and_continuous():
    c_in, c_out = np.cos(np.radians(10)), np.cos(np.radians(30))
    cosines = np.linspace(c_out - 0.05, c_in + 0.05, 2001)
    values = np.array([cone_falloff(c, c_in, c_out) for c in cosines])
    assert np.all(np.diff(values) >= 0.0)
    assert np.max(np.abs(np.diff(values))) < 0.01  # no jump at either rim


def test_equal_cones_give_a_hard_edge():
    assert spot_factor_at(24.9, 25, 25) == 1.0
    assert spot_factor_at(25.1, 25, 25) == 0.0


def test_a_spot_lights_nothing_outside_its_outer_cone():
    # A spot straight down onto a plane: the lit disc has radius h·tan(outer) = 2·tan 30°.
    scene = {
        "image": {"width": 64, "height": 64},
        "camera": {"projection": "orthographic", "height": 4.0, "eye": [0, 0, 5]},
        "mesh": {"primitive": "plane", "size": 4.0, "subdivisions": 8},
        "lights": [
            {"type": "spot", "position": [0, 0, 2], "direction": [0, 0, -1], "inner_deg": 15, "outer_deg": 30}
        ],
    }
    frame = render(scene)
    centres = (np.arange(64) + 0.5) / 64 * 4.0 - 2.0
    x, y = np.meshgrid(centres, -centres)
    radius = np.hypot(x, y)
    lit = frame.color[..., 0] > 0
    assert not np.any(lit & (radius > 2 * np.tan(np.radians(30)) + 1e-9))
    assert np.all(lit[radius < 2 * np.tan(np.radians(15))])


def test_inverse_square_at_distance_two_is_a_quarter():
    point = {"type": "point", "position": [0, 0, 2], "attenuation": "inverse-square"}
    _, rows = pack_lights(lights(point))
    att = light_sample(rows[0], np.zeros(3), UP, UP, MATERIAL, LAMBERT)[2]
    assert att == 0.25
    assert diffuse_at([point], [0, 0, 0]) == 0.25  # N·L = 1, kd·C = 1


def test_area_light_with_one_sample_is_a_point_light_at_its_centre_times_the_emission_cosine():
    area = {
        "type": "area",
        "position": [0, 0, 2],
        "normal": [0, 0, -1],
        "size": [1.0, 0.5],
        "samples": 1,
        "intensity": 3.0,
        "attenuation": [1.0, 0.0, 0.25],
    }
    point = {"type": "point", "position": [0, 0, 2], "intensity": 3.0, "attenuation": [1.0, 0.0, 0.25]}
    # On the panel's axis the emission cosine is 1: exactly the point light.
    assert diffuse_at([area], [0, 0, 0]) == diffuse_at([point], [0, 0, 0])
    # Off the axis at 45°: the point light times cos 45°.
    p = [2.0, 0.0, 0.0]
    assert diffuse_at([area], p) == pytest.approx(diffuse_at([point], p) / np.sqrt(2), rel=1e-12)
    # Behind the panel nothing arrives.
    assert diffuse_at([area], [0, 0, 3], n=-UP) == 0.0


def test_area_samples_are_cell_centres_of_a_square_grid():
    area = lights(
        {
            "type": "area",
            "position": [1, 2, 3],
            "normal": [0, 0, 1],
            "up": [0, 1, 0],
            "size": [2.0, 1.0],
            "samples": 4,
        }
    )[0]
    samples = area_samples(area)
    # Panel facing +z with up +y: right = up × normal = +x; cells of 1 × 0.5, centres at ±0.5, ±0.25.
    expected = [[0.5, 1.75, 3], [1.5, 1.75, 3], [0.5, 2.25, 3], [1.5, 2.25, 3]]
    np.testing.assert_allclose(samples, expected, atol=1e-15)


def test_area_light_splits_its_intensity_over_its_samples():
    area = {
        "type": "area",
        "position": [0, 0, 5],
        "normal": [0, 0, -1],
        "samples": 9,
        "intensity": 2.0,
        "color": [1.0, 0.5, 0.25],
    }
    _, rows = pack_lights(lights({"type": "ambient"}, area))
    assert rows.shape[0] == 9
    np.testing.assert_allclose(rows[:, L_COLOR : L_COLOR + 3].sum(axis=0), [2.0, 1.0, 0.5])
    assert np.all(rows[:, L_SOURCE] == 1)  # every sample remembers its scene light
    np.testing.assert_allclose(rows[:, L_POSITION : L_POSITION + 3].mean(axis=0), [0, 0, 5], atol=1e-15)


def test_more_area_samples_converge_to_the_same_light():
    # Far from a small panel, its samples are nearly one point: 1 and 16 samples agree closely.
    base = {"type": "area", "position": [0, 0, 20], "normal": [0, 0, -1], "size": [0.5, 0.5]}
    one = diffuse_at([{**base, "samples": 1}], [0.3, 0.0, 0.0])
    many = diffuse_at([{**base, "samples": 16}], [0.3, 0.0, 0.0])
    assert many == pytest.approx(one, rel=1e-3)


@pytest.mark.parametrize(
    ("light", "message"),
    [
        (
            {
                "type": "spot",
                "position": [0, 0, 1],
                "direction": [0, 0, -1],
                "inner_deg": 30,
                "outer_deg": 20,
            },
            "lights[0].outer_deg",
        ),
        (
            {"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -1], "outer_deg": 95},
            "lights[0].outer_deg",
        ),
        ({"type": "spot", "position": [0, 0, 1]}, "lights[0].direction"),
        ({"type": "area", "position": [0, 0, 1], "normal": [0, 0, -1], "samples": 5}, "lights[0].samples"),
        ({"type": "area", "position": [0, 0, 1], "normal": [0, 1, 0]}, "lights[0].up"),
        ({"type": "area", "position": [0, 0, 1]}, "lights[0].normal"),
        ({"type": "area", "position": [0, 0, 1], "normal": [0, 0, 1], "size": [1, 0]}, "lights[0].size"),
        ({"type": "point", "position": [0, 0, 1], "attenuation": "inverse-cube"}, "lights[0].attenuation"),
        (
            {"type": "directional", "direction": [0, 0, -1], "attenuation": "inverse-square"},
            "lights[0].attenuation",
        ),
    ],
)
def test_bad_light_keys_name_the_field(light, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        load_scene({"lights": [light]})


def test_inverse_square_agrees_with_the_numpy_reference_which_rejects_what_it_lacks():
    scene = {
        "image": {"width": 32, "height": 32},
        "lights": [
            {"type": "point", "position": [1, 1, 2], "attenuation": "inverse-square", "intensity": 4.0}
        ],
    }
    np.testing.assert_allclose(render(scene).color, reference.render(scene).color, atol=2e-6)
    spot = {"type": "spot", "position": [0, 0, 3], "direction": [0, 0, -1]}
    with pytest.raises(ValueError, match=r"lights\[0\].type"):
        reference.render({"lights": [spot]})
