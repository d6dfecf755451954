"""Parameter matching across models: the matched lobes really do reach half their peak at the
same angle, measured with the renderer's own reflection functions."""

import numpy as np
import pytest

from raster_edu.shade import microfacet as mf
from raster_edu.shade import reflection as r
from raster_edu.teaching.matching import GGX_MAX_ALPHA, half_width, match_parameter

Z = np.array([0.0, 0.0, 1.0])


def tilted(radians):
    return np.array([np.sin(radians), 0.0, np.cos(radians)])


def lobe_ratio(lobe, value, delta):
    """The lobe at δ = ∠(N, H) over its peak, from raster_edu.shade.reflection (V = N, L at 2δ, so
    H is δ from N; for Phong, L = N and V at ψ = 2δ)."""
    if lobe == "phong":
        return r.phong(Z, Z, tilted(2 * delta), value)
    if lobe == "blinn-phong":
        return r.blinn_phong(Z, tilted(2 * delta), Z, value)
    if lobe == "gaussian":
        return r.gaussian(Z, tilted(2 * delta), Z, value)
    if lobe == "torrance-sparrow":
        norm = mf.gaussian_facets_norm(value)
        return mf.gaussian_facets(np.cos(delta), value, norm) / mf.gaussian_facets(1.0, value, norm)
    distribution = mf.ggx if lobe == "ggx" else mf.beckmann
    return distribution(np.cos(delta), value) / distribution(1.0, value)


CASES = [
    (32.0, "phong", "blinn-phong"),
    (128.0, "blinn-phong", "phong"),
    (64.0, "blinn-phong", "beckmann"),
    (64.0, "blinn-phong", "ggx"),
    (0.3, "beckmann", "ggx"),
    (0.3, "ggx", "beckmann"),
    (0.25, "gaussian", "ggx"),
    (0.5, "beckmann", "blinn-phong"),
    (10.0, "phong", "gaussian"),
    (0.3, "torrance-sparrow", "beckmann"),
    (64.0, "blinn-phong", "torrance-sparrow"),
]


@pytest.mark.parametrize("value, source, target", CASES)
def test_half_maximum_match_puts_both_half_maxima_at_one_angle(value, source, target):
    matched = match_parameter(value, source, target)
    delta = half_width(source, value)
    assert lobe_ratio(source, value, delta) == pytest.approx(0.5, rel=1e-9)
    assert lobe_ratio(target, matched.value, delta) == pytest.approx(0.5, rel=1e-9)
    assert f"{np.degrees(delta):.3g}°" in matched.how
    assert source in matched.how and target in matched.how


@pytest.mark.parametrize("value, source, target", CASES)
def test_round_trip(value, source, target):
    there = match_parameter(value, source, target).value
    assert match_parameter(there, target, source).value == pytest.approx(value, rel=1e-9)


def test_classic_rules():
    assert match_parameter(32, "phong", "blinn-phong", method="classic").value == 128.0
    assert match_parameter(128, "blinn-phong", "phong-normalized", method="classic").value == 32.0
    beckmann = match_parameter(98, "blinn-phong", "beckmann", method="classic")
    assert beckmann.value == pytest.approx(np.sqrt(2 / 100))
    assert "√(2/(n_blinn + 2))" in beckmann.how
    assert match_parameter(0.3, "ggx", "beckmann", method="classic").value == 0.3
    phong = match_parameter(np.sqrt(2 / 130), "beckmann", "phong", method="classic")
    assert phong.value == pytest.approx(32.0)
    assert "n_blinn = 4 n_phong" in phong.how


def test_half_maximum_tends_to_the_classic_factor_four_for_sharp_lobes():
    # small angles: acos(2^(−1/n)) ≈ √(2 ln 2 / n), and Phong's ψ is twice Blinn's δ
    ratio = match_parameter(1000.0, "phong", "blinn-phong").value / 1000.0
    assert ratio == pytest.approx(4.0, rel=1e-3)
    assert match_parameter(1.0, "phong", "blinn-phong").value > 4.5  # but not for wide lobes


def test_bad_input():
    with pytest.raises(ValueError, match=r"phong\.shininess: 0\.0 must be > 0"):
        match_parameter(0, "phong", "ggx")
    with pytest.raises(ValueError, match=r"ggx\.roughness: 0\.9 must be < 0\.8409"):
        match_parameter(0.9, "ggx", "beckmann")
    assert 0.84 < GGX_MAX_ALPHA < 0.841
    with pytest.raises(ValueError, match=r"phong: no shininess gives a lobe 58\.\d° wide"):
        match_parameter(0.9, "beckmann", "phong")
    with pytest.raises(ValueError, match=r"target: 'torrance' is not one of"):
        match_parameter(0.3, "beckmann", "torrance")
    with pytest.raises(ValueError, match=r"method: 'fwhm' is not one of half-maximum, classic"):
        match_parameter(0.3, "beckmann", "ggx", method="fwhm")
    with pytest.raises(ValueError, match="no rule for gaussian"):
        match_parameter(0.3, "gaussian", "ggx", method="classic")
