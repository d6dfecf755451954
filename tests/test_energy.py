"""Energy check: directional albedo per model, against closed forms where they exist, and which
models conserve energy (document 000 on Phong: "does not even conserve energy")."""

import numpy as np
import pytest

from raster_edu.teaching.energy import directional_albedo

ANGLES = (0.0, 30.0, 60.0, 85.0)
# A coarser grid than the default where the lobes are wide: the closed forms below check it.
FAST = {"n_theta": 96, "n_phi": 192}


@pytest.mark.parametrize("angle", ANGLES)
def test_lambert_albedo_is_kd(angle):
    albedo = directional_albedo("lambert", angle, {"kd": 0.7}, **FAST)
    assert albedo.diffuse == pytest.approx(1.0, abs=1e-12)
    assert albedo.total == pytest.approx(0.7, abs=1e-12)
    assert albedo.specular == 0.0


@pytest.mark.parametrize("angle", [0.0, 45.0, 70.0])
def test_plain_phong_does_not_conserve_energy(angle):
    # n = 0: the specular factor is 1 wherever N·L > 0, so a = ∫ (N·V) dω / (π N·L) = 1 / cos θi
    albedo = directional_albedo("phong", angle, {"shininess": 0.0, "ks": 1.0, "kd": 0.0}, **FAST)
    assert albedo.total == pytest.approx(1.0 / np.cos(np.radians(angle)), rel=1e-9)
    # n = 1 at grazing light reflects almost three times what arrives
    assert directional_albedo("phong", 85.0, {"shininess": 1.0, "ks": 1.0, "kd": 0.0}).total > 2.5


@pytest.mark.parametrize("n", [4.0, 32.0])
def test_plain_phong_at_normal_incidence(n):
    # L = N: R = N, a = ∫ cosⁿθ cos θ dω / π = 2 / (n + 2)
    assert directional_albedo("phong", 0.0, {"shininess": n}).specular == pytest.approx(2 / (n + 2), rel=1e-4)


@pytest.mark.parametrize("n", [1.0, 4.0, 32.0, 100.0])
def test_normalized_phong_is_one_at_normal_incidence_and_less_elsewhere(n):
    values = [directional_albedo("phong-normalized", a, {"shininess": n}).specular for a in ANGLES]
    assert values[0] == pytest.approx(1.0, rel=1e-4)
    assert all(value < 1.0 for value in values[1:])


def blinn_normal_incidence(n):
    """(n+8)/(8π) ∫ cos^n(θ/2) cos θ dω by hand: with u = cos(θ/2), cos θ = 2u² − 1 and
    sin θ dθ = −4u du, the integral is (n+8)/4 · 4 ∫_{1/√2}^1 (2u^(n+3) − u^(n+1)) du."""
    return (n + 8) * (2 * (1 - 2 ** (-(n + 4) / 2)) / (n + 4) - (1 - 2 ** (-(n + 2) / 2)) / (n + 2))


@pytest.mark.parametrize("n", [1.0, 4.0, 9.0, 32.0, 100.0])
def test_normalized_blinn_phong(n):
    values = [directional_albedo("blinn-phong-normalized", a, {"shininess": n}).specular for a in ANGLES]
    # at normal incidence (n + 8)/8π overshoots 1 a little (at most 7.5 %, near n = 9) ...
    assert values[0] == pytest.approx(blinn_normal_incidence(n), rel=1e-4)
    assert 1.0 < values[0] < 1.076
    # ... and stays below 1 once the light is 30° or more from the normal
    assert all(value <= 1.0 for value in values[1:])


@pytest.mark.parametrize("distribution", ["beckmann", "ggx"])
@pytest.mark.parametrize("geometry", ["cook-torrance", "smith-ggx"])
@pytest.mark.parametrize("roughness", [0.2, 0.5, 1.0])
def test_cook_torrance_four_conserves_and_pi_form_is_four_over_pi_larger(distribution, geometry, roughness):
    material = {"roughness": roughness, "f0": 1.0, "distribution": distribution, "geometry": geometry}
    for angle in ANGLES:
        four = directional_albedo("cook-torrance", angle, {**material, "denominator": "four"}, **FAST)
        pi = directional_albedo("cook-torrance", angle, {**material, "denominator": "pi"}, **FAST)
        assert four.specular <= 1.0 + 1e-3  # a perfect mirror's microfacets lose, never gain, energy
        assert pi.specular == pytest.approx(four.specular * 4 / np.pi, rel=1e-12)


def test_cook_torrance_pi_form_reflects_more_than_arrives():
    # the form printed in document 000, read with this renderer's factor convention
    smooth = {"roughness": 0.2, "f0": 1.0, "denominator": "pi"}
    assert directional_albedo("cook-torrance", 0.0, smooth, **FAST).specular > 1.2


def test_cook_torrance_quadrature_has_converged():
    material = {"roughness": 0.2, "distribution": "ggx", "geometry": "smith-ggx"}
    coarse = directional_albedo("cook-torrance", 60.0, material, n_theta=128, n_phi=256).specular
    fine = directional_albedo("cook-torrance", 60.0, material, n_theta=512, n_phi=1024).specular
    assert coarse == pytest.approx(fine, rel=1e-3)


@pytest.mark.parametrize("sigma", [0.0, 0.5, 1.0])
def test_oren_nayar_albedo(sigma):
    a = 1 - 0.5 * sigma**2 / (sigma**2 + 0.33)
    # at normal incidence β = 0 and the factor is A everywhere
    assert directional_albedo("oren-nayar", 0.0, {"sigma": sigma}, **FAST).diffuse == pytest.approx(
        a, rel=1e-9
    )
    for angle in ANGLES[1:]:
        value = directional_albedo("oren-nayar", angle, {"sigma": sigma}, **FAST).diffuse
        assert value <= 1.0 + 1e-12
        if sigma == 0.0:
            assert value == pytest.approx(1.0, rel=1e-12)


def test_ward_conserves_on_the_grid():
    for alpha_x in (0.1, 0.3):
        for angle in ANGLES:
            albedo = directional_albedo("ward", angle, {"alpha_x": alpha_x, "alpha_y": 0.3})
            assert 0.0 < albedo.specular <= 1.0


def test_gaussian_does_not_conserve_energy_when_wide():
    # like plain Phong it has no cosine, so a wide lobe under grazing light reflects too much
    assert directional_albedo("gaussian", 85.0, {"m": 1.0}, **FAST).specular > 4.0
    assert directional_albedo("gaussian", 0.0, {"m": 0.1}).specular < 0.1


def test_bad_input():
    with pytest.raises(ValueError, match="incidence_deg: 90 must be < 90"):
        directional_albedo("lambert", 90.0)
    with pytest.raises(ValueError, match="incidence_deg: -1.0 must be >= 0"):
        directional_albedo("lambert", -1.0)
    with pytest.raises(ValueError, match="model: 'cook' is not one of"):
        directional_albedo("cook", 0.0)
    with pytest.raises(ValueError, match=r"material\.sigma: not used by render\.model 'ward'"):
        directional_albedo("ward", 0.0, {"sigma": 0.3})
