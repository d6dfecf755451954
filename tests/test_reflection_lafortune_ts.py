"""Lafortune's cosine lobes and Torrance-Sparrow, each against its paper's formula worked out here
independently (local coordinates by hand, Fresnel from the s and p amplitudes), plus the
normalisation of the Gaussian facets, the energy they conserve and their material keys."""

import numpy as np
import pytest

from raster_edu.scene.materials import DEFAULT_LOBES, MAX_LOBES
from raster_edu.scene.schema import load_scene
from raster_edu.shade import microfacet as mf
from raster_edu.shade import reflection as r
from raster_edu.teaching.energy import directional_albedo

RNG = np.random.default_rng(7)


def params_for(model, **material):
    scene = load_scene({"material": material, "render": {"model": model}})
    return r.material_params(model, scene.material)


def random_unit_pairs(count, upper=True):
    """``count`` (n, l, v) triples of unit vectors with l and v above n's plane."""
    triples = []
    while len(triples) < count:
        n, l, v = (x / np.linalg.norm(x) for x in RNG.normal(size=(3, 3)))
        if not upper or (n @ l > 0.05 and n @ v > 0.05):
            triples.append((n, l, v))
    return triples


def fresnel_from_amplitudes(cos_i, eta):
    """Fresnel's equations for unpolarised light: the mean of the s and p reflectances."""
    sin_t = np.sqrt(max(1.0 - cos_i**2, 0.0)) / eta
    if sin_t >= 1.0:
        return 1.0
    cos_t = np.sqrt(1.0 - sin_t**2)
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return 0.5 * (rs**2 + rp**2)


# --- the exact Fresnel term ----------------------------------------------------------------------


@pytest.mark.parametrize("eta", [1.33, 1.5, 2.4])
def test_fresnel_dielectric_matches_the_s_and_p_amplitudes(eta):
    for cos_i in np.linspace(0.01, 1.0, 37):
        assert mf.fresnel_dielectric(cos_i, eta) == pytest.approx(
            fresnel_from_amplitudes(cos_i, eta), abs=1e-12
        )
    assert mf.fresnel_dielectric(1.0, eta) == pytest.approx(mf.f0_from_ior(eta))
    assert mf.fresnel_dielectric(0.0, eta) == pytest.approx(1.0)  # grazing: a mirror


def test_fresnel_total_internal_reflection_past_the_critical_angle():
    eta = 1.0 / 1.5  # leaving glass
    critical = np.arcsin(eta)
    assert mf.fresnel_dielectric(np.cos(critical + 0.01), eta) == 1.0
    assert mf.fresnel_dielectric(np.cos(critical - 0.05), eta) < 1.0


def test_ior_from_f0_inverts_f0_from_ior():
    for ior in (1.2, 1.5, 3.0):
        assert mf.ior_from_f0(mf.f0_from_ior(ior)) == pytest.approx(ior)


# --- Gaussian facets -----------------------------------------------------------------------------


@pytest.mark.parametrize("m", [0.05, 0.3, 0.8])
def test_gaussian_facets_project_to_unit_area(m):
    """∫ D(α) cos α dω = 1 over the hemisphere, by a midpoint sum independent of the quadrature."""
    norm = mf.gaussian_facets_norm(m)
    alpha = (np.arange(200_000) + 0.5) * (np.pi / 2) / 200_000
    d = np.array([mf.gaussian_facets(np.cos(a), m, norm) for a in alpha[::50]])
    total = 2 * np.pi * np.sum(d * np.cos(alpha[::50]) * np.sin(alpha[::50])) * (np.pi / 2) / len(d)
    assert total == pytest.approx(1.0, rel=2e-3)
    if m <= 0.05:
        assert norm == pytest.approx(np.pi * m * m, rel=0.01)  # the small-width limit


# --- Lafortune -----------------------------------------------------------------------------------


def test_lafortune_default_is_normalised_phong():
    """[−c, −c, c, n] with c^n = (n + 2)/(2π) is the normalised Phong lobe."""
    params = params_for("lafortune")
    phong = params_for("phong-normalized", shininess=DEFAULT_LOBES[0][3])
    for n, l, v in random_unit_pairs(50):
        # the default's c is rounded to 6 digits: c^20 differs from (n + 2)/(2π) by < 1e-5
        assert r.lafortune(n, l, v, params) == pytest.approx(
            r.phong_normalized(n, l, v, phong[r.P_SHININESS]), rel=2e-5
        )


def test_lafortune_against_its_formula_in_local_coordinates():
    lobes = [[-1.3, -0.4, 0.9, 7.0], [0.8, 0.8, 0.8, 3.0], [-0.2, 0.1, 1.1, 15.0]]
    axis = np.array([0.3, 1.0, -0.2])
    params = params_for("lafortune", lobes=lobes, tangent_axis=axis.tolist())
    for n, l, v in random_unit_pairs(60):
        t = np.cross(axis / np.linalg.norm(axis), n)
        t /= np.linalg.norm(t)
        b = np.cross(n, t)
        local_l, local_v = np.array([l @ t, l @ b, l @ n]), np.array([v @ t, v @ b, v @ n])
        f = sum(max(np.dot(c[:3], local_l * local_v), 0.0) ** c[3] for c in np.array(lobes))
        assert r.lafortune(n, l, v, params) == pytest.approx(np.pi * f * (n @ l), rel=1e-10, abs=1e-14)


def test_lafortune_retro_reflective_lobe_peaks_back_at_the_light():
    params = params_for("lafortune", lobes=[[1.0, 1.0, 1.0, 10.0]])
    n, l = np.array([0.0, 0.0, 1.0]), np.array([0.6, 0.0, 0.8])
    back = r.lafortune(n, l, l, params)
    mirror = r.lafortune(n, l, np.array([-0.6, 0.0, 0.8]), params)
    assert back == pytest.approx(np.pi * 0.8)  # (L·L)^n = 1
    assert mirror < 0.01 * back


def test_lafortune_is_zero_below_the_horizon():
    params = params_for("lafortune")
    n = np.array([0.0, 0.0, 1.0])
    assert r.lafortune(n, np.array([0.0, 0.6, -0.8]), np.array([0.0, -0.6, 0.8]), params) == 0.0


# --- Torrance-Sparrow ----------------------------------------------------------------------------


@pytest.mark.parametrize(("roughness", "ior"), [(0.1, 1.5), (0.35, 1.33), (0.7, 2.4)])
def test_torrance_sparrow_against_its_formula(roughness, ior):
    params = params_for("torrance-sparrow", roughness=roughness, ior=ior)
    norm = mf.gaussian_facets_norm(roughness)
    for n, l, v in random_unit_pairs(60):
        h = (l + v) / np.linalg.norm(l + v)
        alpha = np.arccos(min(n @ h, 1.0))
        d = np.exp(-((alpha / roughness) ** 2)) / norm
        g = min(1.0, 2 * (n @ h) * (n @ v) / (v @ h), 2 * (n @ h) * (n @ l) / (v @ h))
        f = fresnel_from_amplitudes(v @ h, ior) * d * g / (4 * (n @ l) * (n @ v))
        value = r.torrance_sparrow(n, l, v, params[r.P_ROUGHNESS], params[r.P_IOR], params[r.P_FACET_NORM])
        assert value == pytest.approx(np.pi * f * (n @ l), rel=1e-9)


def test_torrance_sparrow_f0_is_the_same_as_its_ior():
    by_f0 = params_for("torrance-sparrow", f0=mf.f0_from_ior(1.7))
    by_ior = params_for("torrance-sparrow", ior=1.7)
    assert by_f0[r.P_IOR] == pytest.approx(by_ior[r.P_IOR])


def test_torrance_sparrow_leans_off_specular_at_grazing_light():
    """The paper's point: at grazing incidence the lobe's peak lies beyond the mirror direction."""
    params = params_for("torrance-sparrow", roughness=0.4, ior=1.5)
    n, theta_i = np.array([0.0, 0.0, 1.0]), np.radians(75.0)
    l = np.array([-np.sin(theta_i), 0.0, np.cos(theta_i)])
    angles = np.radians(np.linspace(0.0, 89.5, 400))
    values = [
        r.torrance_sparrow(
            n, l, np.array([np.sin(a), 0.0, np.cos(a)]), *params[[r.P_ROUGHNESS, r.P_IOR, r.P_FACET_NORM]]
        )
        for a in angles
    ]
    assert np.degrees(angles[int(np.argmax(values))]) > 75.0 + 2.0


@pytest.mark.parametrize("angle", [0.0, 30.0, 60.0, 80.0])
@pytest.mark.parametrize("roughness", [0.1, 0.4])
def test_torrance_sparrow_reflects_less_than_it_receives(angle, roughness):
    albedo = directional_albedo(
        "torrance-sparrow", angle, {"roughness": roughness, "ior": 1.5, "ks": 1.0, "kd": 0.0}
    )
    assert 0.0 < albedo.specular < 1.0


def test_lafortune_default_albedo_is_normalised_phong():
    lafortune = directional_albedo("lafortune", 20.0, {"ks": 1.0, "kd": 0.0}, n_theta=96, n_phi=192)
    phong = directional_albedo(
        "phong-normalized", 20.0, {"shininess": 20.0, "ks": 1.0, "kd": 0.0}, n_theta=96, n_phi=192
    )
    assert lafortune.specular == pytest.approx(phong.specular, rel=1e-4)


# --- material keys -------------------------------------------------------------------------------


def test_lobes_are_checked():
    with pytest.raises(ValueError, match=r"material\.lobes: 0 lobes; give 1 to 4"):
        load_scene({"render": {"model": "lafortune"}, "material": {"lobes": []}})
    with pytest.raises(ValueError, match=rf"give 1 to {MAX_LOBES}"):
        load_scene(
            {"render": {"model": "lafortune"}, "material": {"lobes": [[1, 1, 1, 2]] * (MAX_LOBES + 1)}}
        )
    with pytest.raises(ValueError, match=r"material\.lobes\[1\]: .* list of 4 numbers"):
        load_scene({"render": {"model": "lafortune"}, "material": {"lobes": [[1, 1, 1, 2], [1, 1, 1]]}})
    with pytest.raises(ValueError, match=r"material\.lobes\[0\]\[3\] \(the exponent n\)"):
        load_scene({"render": {"model": "lafortune"}, "material": {"lobes": [[1, 1, 1, -2]]}})
    with pytest.raises(ValueError, match=r"material\.lobes: a str is not a list"):
        load_scene({"render": {"model": "lafortune"}, "material": {"lobes": "phong"}})


def test_keys_belong_to_their_model():
    with pytest.raises(ValueError, match=r"material\.lobes: not used by render\.model 'phong'"):
        load_scene({"render": {"model": "phong"}, "material": {"lobes": [[1, 1, 1, 2]]}})
    with pytest.raises(ValueError, match=r"material\.metallic: not used by render\.model 'torrance-sparrow'"):
        load_scene({"render": {"model": "torrance-sparrow"}, "material": {"metallic": 1.0}})
    with pytest.raises(ValueError, match=r"material\.ior: give f0 or ior, not both"):
        load_scene({"render": {"model": "torrance-sparrow"}, "material": {"f0": 0.04, "ior": 1.5}})
