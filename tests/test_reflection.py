"""Reflection models: hand-worked values, invariants, every model in every shading mode, and the
per-model material keys."""

import numpy as np
import pytest

from raster_edu.render import render, scene_lighting
from raster_edu.scene.schema import load_scene
from raster_edu.shade import microfacet as mf
from raster_edu.shade import reflection as r
from raster_edu.shade.lighting import M_KD, M_SPECULAR

Z = np.array([0.0, 0.0, 1.0])


def unit(*xyz):
    v = np.array(xyz, dtype=float)
    return v / np.linalg.norm(v)


def tilted(degrees, azimuth_deg=0.0):
    """Unit vector ``degrees`` away from +z, in the direction ``azimuth_deg`` from +x."""
    t, p = np.radians(degrees), np.radians(azimuth_deg)
    return np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])


def params_for(model, **material):
    scene = load_scene({"material": material, "render": {"model": model}})
    return r.material_params(model, mf.metallic_material(scene.material))


# --- microfacet pieces ---------------------------------------------------------------------------


@pytest.mark.parametrize("m", [0.1, 0.3, 0.7])
def test_beckmann_peak_and_one_slope_out(m):
    assert mf.beckmann(1.0, m) == pytest.approx(1.0 / (np.pi * m * m))
    # where tan α = m the exponent is −1
    alpha = np.arctan(m)
    expected = np.exp(-1.0) / (np.pi * m * m * np.cos(alpha) ** 4)
    assert mf.beckmann(np.cos(alpha), m) == pytest.approx(expected)
    assert mf.beckmann(0.0, m) == 0.0 and mf.beckmann(-0.5, m) == 0.0


def test_ggx_peak_and_alpha_one_is_uniform():
    assert mf.ggx(1.0, 0.25) == pytest.approx(1.0 / (np.pi * 0.0625))
    for c in (0.1, 0.5, 0.9):
        assert mf.ggx(c, 1.0) == pytest.approx(1.0 / np.pi)


@pytest.mark.parametrize("distribution", [mf.beckmann, mf.ggx])
@pytest.mark.parametrize("roughness", [0.2, 0.5, 1.0])
def test_distributions_project_to_unit_area(distribution, roughness):
    # ∫ D(α) cos α dω = 1: the microfacets' projected area is the macro-surface's
    # Gauss–Legendre quadrature in the polar angle a over [0, π/2], dω = 2π sin a da.
    nodes, weights = np.polynomial.legendre.leggauss(400)
    angles = (nodes + 1.0) * np.pi / 4
    integrand = [distribution(np.cos(a), roughness) * np.cos(a) * np.sin(a) * 2 * np.pi for a in angles]
    area = np.pi / 4 * np.dot(weights, integrand)
    assert area == pytest.approx(1.0, rel=1e-6)


def test_schlick_fresnel_ends_and_middle():
    assert mf.schlick_fresnel(1.0, 0.04) == pytest.approx(0.04)
    assert mf.schlick_fresnel(0.0, 0.04) == pytest.approx(1.0)
    assert mf.schlick_fresnel(0.5, 0.04) == pytest.approx(0.04 + 0.96 / 32)


def test_cook_torrance_geometry_cases():
    assert mf.cook_torrance_geometry(1.0, 1.0, 1.0, 1.0) == 1.0
    # grazing view: masking 2·0.9·0.1/0.5 = 0.36 is the smallest term
    assert mf.cook_torrance_geometry(0.8, 0.1, 0.9, 0.5) == pytest.approx(0.36)
    assert mf.cook_torrance_geometry(0.1, 0.8, 0.9, 0.5) == pytest.approx(0.36)
    assert mf.cook_torrance_geometry(0.5, 0.5, 0.9, -0.1) == 0.0


def test_smith_ggx_geometry_cases():
    assert mf.smith_ggx_geometry(1.0, 1.0, 0.5) == pytest.approx(1.0)
    # α = 1 makes G1(x) = 2x / (x + 1)
    assert mf.smith_ggx_geometry(0.5, 0.25, 1.0) == pytest.approx((1 / 1.5) * (0.5 / 1.25))
    assert mf.smith_ggx_geometry(0.0, 0.5, 0.3) == 0.0


@pytest.mark.parametrize("roughness", [0.1, 0.3, 0.8])
def test_cook_torrance_at_normal_incidence_is_its_closed_form(roughness):
    # N = L = V: H = N, D = 1/(π m²) for both distributions, G = 1, F = f0
    f0 = 0.04
    for dist in (mf.D_BECKMANN, mf.D_GGX):
        for geom in (mf.G_COOK_TORRANCE, mf.G_SMITH_GGX):
            four = r.cook_torrance_brdf(Z, Z, Z, roughness, f0, dist, geom, mf.DENOM_FOUR)
            pi = r.cook_torrance_brdf(Z, Z, Z, roughness, f0, dist, geom, mf.DENOM_PI)
            assert four == pytest.approx(f0 / (4 * np.pi * roughness**2))
            assert pi == pytest.approx(f0 / (np.pi**2 * roughness**2))
    # and the renderer's factor is π ρs (N·L)
    p = params_for("cook-torrance", roughness=roughness, f0=f0, distribution="ggx")
    _, specular = r.reflection_factors(r.COOK_TORRANCE, Z, Z, Z, p)
    assert specular == pytest.approx(f0 / (4 * roughness**2))


def test_cook_torrance_zero_below_the_horizon():
    below = tilted(100)
    assert r.cook_torrance_brdf(Z, below, Z, 0.3, 0.04, 1, 1, 1) == 0.0
    assert r.cook_torrance_brdf(Z, Z, below, 0.3, 0.04, 1, 1, 1) == 0.0


def test_ior_and_metallic():
    assert mf.f0_from_ior(1.5) == pytest.approx(0.04)
    assert mf.f0_from_ior(1.0) == 0.0
    by_ior = params_for("cook-torrance", ior=1.5)
    by_f0 = params_for("cook-torrance", f0=0.04)
    assert by_ior[r.P_F0] == pytest.approx(by_f0[r.P_F0])
    metal = load_scene(
        {"material": {"metallic": 1.0, "color": [0.9, 0.6, 0.2]}, "render": {"model": "cook-torrance"}}
    )
    lit = scene_lighting(metal).materials.packed[0]  # the one object's packed material
    assert lit[M_KD] == 0.0  # a metal has no diffuse term
    np.testing.assert_allclose(lit[M_SPECULAR : M_SPECULAR + 3], [0.9, 0.6, 0.2])  # S = C
    assert r.material_params("cook-torrance", metal.material)[r.P_F0] == 1.0
    half = params_for("cook-torrance", f0=0.2, metallic=0.5)
    assert half[r.P_F0] == pytest.approx(0.6)


# --- the empirical and normalised lobes ----------------------------------------------------------


def test_gaussian_is_one_at_n_equals_h_and_e_inverse_one_width_out():
    p = params_for("gaussian", m=0.4)
    assert r.reflection_factors(r.GAUSSIAN, Z, Z, Z, p)[1] == 1.0
    # V = N, L tilted by 2·0.4 rad: H is 0.4 rad from N
    l = tilted(np.degrees(0.8))
    assert r.gaussian(Z, l, Z, 0.4) == pytest.approx(np.exp(-1.0))
    assert r.gaussian(Z, tilted(95), Z, 0.4) == 0.0


def test_normalized_lobes_at_normal_incidence():
    assert r.phong_normalized(Z, Z, Z, 10.0) == pytest.approx(6.0)
    assert r.blinn_phong_normalized(Z, Z, Z, 8.0) == pytest.approx(2.0)
    # 60° from the normal both carry the cosine N·L = 1/2 as well as their lobe
    l, v = tilted(60), tilted(60, 180)  # mirror pair: R = V and H = N
    assert r.phong_normalized(Z, l, v, 10.0) == pytest.approx(6.0 * 0.5)
    assert r.blinn_phong_normalized(Z, l, v, 8.0) == pytest.approx(2.0 * 0.5)


def test_plain_phong_and_blinn_unchanged():
    l, v = tilted(45), tilted(0)
    # R = 2(N·L)N − L is 45° the other way, so R·V = cos 45°
    assert r.phong(Z, l, v, 2.0) == pytest.approx(0.5)
    assert r.blinn_phong(Z, l, v, 2.0) == pytest.approx(np.cos(np.radians(22.5)) ** 2)


# --- Oren-Nayar ------------------------------------------------------------------------------------


def test_oren_nayar_sigma_zero_is_lambert_exactly():
    rng = np.random.default_rng(4)
    p = params_for("oren-nayar", sigma=0.0)
    for _ in range(200):
        n, l, v = (unit(*rng.normal(size=3)) for _ in range(3))
        assert r.reflection_factors(r.OREN_NAYAR, n, l, v, p) == r.reflection_factors(r.LAMBERT, n, l, v, p)


def test_oren_nayar_hand_worked():
    sigma = 0.5
    a = 1 - 0.5 * 0.25 / (0.25 + 0.33)
    b = 0.45 * 0.25 / (0.25 + 0.09)
    # light at the normal: β = 0 leaves A
    assert r.oren_nayar(Z, Z, tilted(50, 30), sigma) == pytest.approx(a)
    # both at 60°, same azimuth: α = β = 60°, cos Δφ = 1
    expected = 0.5 * (a + b * np.sin(np.radians(60)) * np.tan(np.radians(60)))
    assert r.oren_nayar(Z, tilted(60), tilted(60), sigma) == pytest.approx(expected)
    # opposite azimuths: the B term vanishes
    assert r.oren_nayar(Z, tilted(60), tilted(60, 180), sigma) == pytest.approx(0.5 * a)


# --- Ward ---------------------------------------------------------------------------------------------


def test_ward_tangent_rule():
    t, b = r.ward_tangent(Z, np.array([0.0, 1.0, 0.0]))
    np.testing.assert_allclose(t, [1, 0, 0], atol=1e-15)  # y × z = x
    np.testing.assert_allclose(b, [0, 1, 0], atol=1e-15)
    # the normal along the axis: the least aligned coordinate axis (x) stands in
    t, b = r.ward_tangent(np.array([0.0, 1.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    np.testing.assert_allclose(t, [0, 0, 1], atol=1e-15)  # x × y = z
    rng = np.random.default_rng(1)
    for _ in range(50):
        n = unit(*rng.normal(size=3))
        t, b = r.ward_tangent(n, np.array([0.0, 1.0, 0.0]))
        frame = np.array([t, b, n])
        np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-12)


def test_ward_hand_worked_and_anisotropic():
    ax, ay = 0.1, 0.3
    axis = np.array([0.0, 1.0, 0.0])  # T = x, B = y at N = z
    assert r.ward(Z, Z, Z, ax, ay, axis) == pytest.approx(1 / (4 * ax * ay))
    delta = np.radians(5.0)
    along_t = r.ward(Z, tilted(10), Z, ax, ay, axis)  # H tilted by δ towards T
    along_b = r.ward(Z, tilted(10, 90), Z, ax, ay, axis)  # ... towards B
    root = np.sqrt(np.cos(2 * delta))
    assert along_t == pytest.approx(np.exp(-(np.tan(delta) ** 2) / ax**2) * root / (4 * ax * ay))
    assert along_b == pytest.approx(np.exp(-(np.tan(delta) ** 2) / ay**2) * root / (4 * ax * ay))
    assert along_b > along_t  # the highlight stretches along the rougher direction


# --- scenes: per-model keys, and every model in every shading mode -----------------------------------


def test_material_keys_per_model():
    with pytest.raises(ValueError, match=r"material\.shininess: not used by render\.model 'lambert'"):
        load_scene({"material": {"shininess": 8}, "render": {"model": "lambert"}})
    with pytest.raises(ValueError, match=r"material\.roughness: not used by render\.model 'blinn-phong'"):
        load_scene({"material": {"roughness": 0.3}})
    with pytest.raises(ValueError, match=r"material\.ior: give f0 or ior"):
        load_scene({"material": {"f0": 0.04, "ior": 1.5}, "render": {"model": "cook-torrance"}})
    with pytest.raises(ValueError, match=r"material\.roughness: 0\.0 must be >= 0\.01"):
        load_scene({"material": {"roughness": 0.0}, "render": {"model": "cook-torrance"}})
    with pytest.raises(ValueError, match=r"material\.distribution: 'phong' is not one of beckmann, ggx"):
        load_scene({"material": {"distribution": "phong"}, "render": {"model": "cook-torrance"}})
    with pytest.raises(ValueError, match=r"material\.m: 1\.5 must be <= 1"):
        load_scene({"material": {"m": 1.5}, "render": {"model": "gaussian"}})
    with pytest.raises(ValueError, match=r"material\.tangent_axis: must not be the zero vector"):
        load_scene({"material": {"tangent_axis": [0, 0, 0]}, "render": {"model": "ward"}})
    with pytest.raises(ValueError, match=r"material\.sigmaa: unknown key \(did you mean 'sigma'\?\)"):
        load_scene({"material": {"sigmaa": 0.3}, "render": {"model": "oren-nayar"}})


def test_defaults_fill_only_what_the_model_reads():
    coefficients = {"color", "specular_color", "ka", "kd", "ks", "emission"}
    assert set(load_scene({}).material) == coefficients | {"shininess"}
    assert load_scene({}).material["shininess"] == 32.0
    assert set(load_scene({"render": {"model": "lambert"}}).material) == coefficients
    ct = load_scene({"render": {"model": "cook-torrance"}}).material
    assert set(ct) == coefficients | {
        "roughness",
        "metallic",
        "f0",
        "distribution",
        "geometry",
        "denominator",
    }
    with_ior = load_scene({"material": {"ior": 1.33}, "render": {"model": "cook-torrance"}}).material
    assert "f0" not in with_ior and with_ior["ior"] == 1.33


def test_changing_the_model_keeps_what_the_new_model_reads():
    scene = load_scene({"material": {"shininess": 8.0, "kd": 0.4}, "render": {"model": "phong"}})
    assert scene.with_values({"render.model": "blinn-phong"}).material["shininess"] == 8.0
    ct = scene.with_values({"render.model": "cook-torrance"}).material
    assert "shininess" not in ct and ct["kd"] == 0.4
    with pytest.raises(ValueError, match=r"material\.shininess: not used"):
        scene.with_values({"render.model": "lambert", "material.shininess": 3.0})


SMALL = {"image": {"width": 48, "height": 48}}
MATERIALS = {"ward": {"alpha_x": 0.1, "alpha_y": 0.4}, "oren-nayar": {"sigma": 0.6}}


@pytest.mark.parametrize("model", list(r.MODELS))
@pytest.mark.parametrize("shading", ["lambert", "gouraud", "phong"])
def test_every_model_renders_in_every_shading_mode(model, shading):
    scene = {**SMALL, "material": MATERIALS.get(model, {}), "render": {"model": model, "shading": shading}}
    frame = render(scene)
    lambert = render({**SMALL, "render": {"model": "lambert", "shading": shading}})
    covered = frame.face_id >= 0
    np.testing.assert_array_equal(covered, lambert.face_id >= 0)
    assert np.all(np.isfinite(frame.color)) and frame.color.min() >= 0 and frame.color.max() <= 1
    difference = np.abs(frame.color - lambert.color)[covered]
    if model == "lambert":
        assert difference.max() == 0.0
    else:  # every other model changes the picture, and only where the sphere is
        assert difference.max() > 0.02
        assert np.all(frame.color[~covered] == lambert.color[~covered])


def test_oren_nayar_sigma_zero_renders_lambert_bit_for_bit():
    lambert = render({**SMALL, "render": {"model": "lambert"}})
    on = render({**SMALL, "material": {"sigma": 0.0}, "render": {"model": "oren-nayar"}})
    np.testing.assert_array_equal(on.color, lambert.color)
