"""Worked examples: every number against values worked out by hand (closed forms written out
below, not copied from the code), the renders against the worked numbers at the given points,
and the command line."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from raster_edu import load_scene, render
from raster_edu.cli import main
from raster_edu.shade import reflection
from raster_edu.teaching.explain import explain
from worked_examples import (
    EXAMPLES,
    ambient_diffuse,
    cook_torrance_point,
    gouraud_misses_highlight,
    material_parameters,
    phong_triangle,
    phong_vs_blinn,
    raycast_sphere,
    view_triangle,
)
from worked_examples.evaluate import window_positions

TOL = 1e-6
SQ17, SQ18, SQ21 = math.sqrt(17), math.sqrt(18), math.sqrt(21)


def close(actual, expected, tol=TOL):
    np.testing.assert_allclose(
        np.asarray(actual, dtype=float), np.asarray(expected, dtype=float), atol=tol, rtol=0
    )


# --- rendered pixels against worked values ------------------------------------------------------


def window_xy(scene, point):
    """Window x, y (pixels, y up) of a world point, from the architecture notes' conventions:
    clip = P·V·p, NDC = clip/w, x = (x_ndc + 1)·W/2, y = (y_ndc + 1)·H/2."""
    clip = scene.projection_matrix() @ scene.view_matrix() @ np.append(point, 1.0)
    ndc = clip[:3] / clip[3]
    width, height = scene.size
    return np.array([(ndc[0] + 1) * width / 2, (ndc[1] + 1) * height / 2])


def assert_pixel_matches(scene_dict, point, worked):
    """The rendered colour at the covered pixel whose centre is nearest ``point``'s projection
    equals the worked colour at ``point``, within a first-order bound.

    The pixel centre lies ``d`` pixels from the point, so the two colours differ by about
    ``d · |∇c|``. The slope ``|∇c|`` (per pixel, largest channel) is measured on the render
    itself: a least-squares plane through the covered pixels of the 5 × 5 block around the
    chosen one. A 50 % margin absorbs the curvature over that distance, 2e-6 the float32
    framebuffer.
    """
    scene = load_scene(scene_dict)
    frame = render(scene)
    xy = window_xy(scene, point)
    close(window_positions(scene, [point])[0, :2], xy, tol=1 / 512)  # the helper agrees
    height, width = frame.face_id.shape
    rows, cols = np.nonzero(frame.face_id >= 0)
    distance = np.hypot(cols + 0.5 - xy[0], (height - 1 - rows) + 0.5 - xy[1])
    k = np.argmin(distance)
    row, col, d = rows[k], cols[k], distance[k]
    # A sharp corner may have its nearest covered pixel centre a couple of pixels inside.
    assert d < 2.5, "the point must fall on (or right beside) the drawn surface"
    near = (np.abs(rows - row) <= 2) & (np.abs(cols - col) <= 2)
    design = np.column_stack([np.ones(near.sum()), cols[near], rows[near]])
    plane, *_ = np.linalg.lstsq(design, frame.color[rows[near], cols[near]].astype(float), rcond=None)
    slope = float(np.hypot(plane[1], plane[2]).max())
    rendered = frame.color[row, col].astype(float)
    worked = np.broadcast_to(np.asarray(worked, dtype=float), (3,))
    assert np.abs(rendered - worked).max() <= 1.5 * d * slope + 2e-6, (rendered, worked, d, slope)
    return rendered


# --- 1. phong-triangle ----------------------------------------------------------------------------


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


# By hand: N = (0,0,1); L = normalize(light − P), V = normalize(viewer − P), R = 2(N·L)N − L.
# P1 = (1,1,1): L = (0,0,4)/4, V = (0,1,4)/√17, R = L, R·V = 4/√17, L·V = 4/√17.
# P2 = (0,2,1): L = (1,−1,4)/√18, V = (1,0,4)/√17, R = (−1,1,4)/√18, R·V = 15/√306, L·V = 17/√306.
# P3 = (0,0,1): L = (1,1,4)/√18, V = (1,2,4)/√21, R = (−1,−1,4)/√18, R·V = 13/√378, L·V = 19/√378.
# N·H = (N·L + N·V) / |L + V| = (N·L + N·V) / √(2 + 2 L·V).
HAND_P = [
    {
        "L": [0, 0, 1],
        "V": [0, 1 / SQ17, 4 / SQ17],
        "R": [0, 0, 1],
        "N_dot_L": 1.0,
        "R_dot_V": 4 / SQ17,
        "N_dot_H": (1 + 4 / SQ17) / math.sqrt(2 + 8 / SQ17),
    },
    {
        "L": [1 / SQ18, -1 / SQ18, 4 / SQ18],
        "V": [1 / SQ17, 0, 4 / SQ17],
        "R": [-1 / SQ18, 1 / SQ18, 4 / SQ18],
        "N_dot_L": 4 / SQ18,
        "R_dot_V": 15 / math.sqrt(306),
        "N_dot_H": (4 / SQ18 + 4 / SQ17) / math.sqrt(2 + 34 / math.sqrt(306)),
    },
    {
        "L": [1 / SQ18, 1 / SQ18, 4 / SQ18],
        "V": [1 / SQ21, 2 / SQ21, 4 / SQ21],
        "R": [-1 / SQ18, -1 / SQ18, 4 / SQ18],
        "N_dot_L": 4 / SQ18,
        "R_dot_V": 13 / math.sqrt(378),
        "N_dot_H": (4 / SQ18 + 4 / SQ21) / math.sqrt(2 + 38 / math.sqrt(378)),
    },
]


def hand_intensity(n_dot_l, spec_dot):
    """I = ka·Ia + Il·(kd·N·L + ks·dot^n) = 0.07 + 0.5·(0.9·N·L + 0.6·dot^10)."""
    return 0.7 * 0.1 + 0.5 * (0.9 * n_dot_l + 0.6 * spec_dot**10)


def test_phong_triangle_vertices_match_hand_working():
    solution = phong_triangle.solve()
    assert solution["name"] == "phong-triangle"
    close(solution["normal"], [0, 0, 1])
    assert [v["label"] for v in solution["vertices"]] == ["P1", "P2", "P3"]
    for vertex, hand, point in zip(solution["vertices"], HAND_P, phong_triangle.VERTICES):
        close(vertex["point"], point)
        for key in ("L", "V", "R", "N_dot_L", "R_dot_V", "N_dot_H"):
            close(vertex[key], hand[key])
        close(vertex["H"], unit(np.add(hand["L"], hand["V"])))
        close(vertex["ambient"], 0.07)
        close(vertex["diffuse"], 0.45 * hand["N_dot_L"])
        close(vertex["specular"], 0.3 * hand["R_dot_V"] ** 10)
        close(vertex["intensity"], hand_intensity(hand["N_dot_L"], hand["R_dot_V"]))
        close(vertex["intensity_blinn"], hand_intensity(hand["N_dot_L"], hand["N_dot_H"]))
    # P1 in decimals, the textbook's answer: 0.07 + 0.45 + 0.3·(16/17)^5 = 0.741552.
    close(solution["vertices"][0]["intensity"], 0.741552, tol=5e-7)


def test_phong_triangle_centroid_in_three_modes():
    # Centroid (1/3, 1, 1): L = (2/3, 0, 4)/(√148/3), V = (2/3, 1, 4)/(√157/3),
    # N·L = 12/√148, R = (−2, 0, 12)/√148, R·V = 140/√(148·157).
    centroid = phong_triangle.solve()["centroid"]
    close(centroid["point"], [1 / 3, 1, 1])
    flat = hand_intensity(12 / math.sqrt(148), 140 / math.sqrt(148 * 157))
    close(centroid["flat"], flat)
    # One flat triangle: every vertex normal is the face normal, so Phong = flat at the centroid.
    close(centroid["phong"], flat)
    vertex_values = [hand_intensity(h["N_dot_L"], h["R_dot_V"]) for h in HAND_P]
    close(centroid["gouraud"], sum(vertex_values) / 3)


@pytest.mark.parametrize("shading, key", [("lambert", "flat"), ("gouraud", "gouraud"), ("phong", "phong")])
def test_phong_triangle_render_agrees_at_vertices_and_centroid(shading, key):
    solution = phong_triangle.solve()
    scene = phong_triangle.scene(shading)
    assert_pixel_matches(scene, solution["centroid"]["point"], solution["centroid"][key])
    if shading == "lambert":
        # Flat shading paints the whole face one colour: exact at every covered pixel.
        frame = render(scene)
        close(frame.color[frame.face_id >= 0], solution["centroid"]["flat"], tol=2e-6)
    else:
        for vertex in solution["vertices"]:
            assert_pixel_matches(scene, vertex["point"], vertex["intensity"])


# --- 2. ambient-diffuse -----------------------------------------------------------------------------


def test_ambient_diffuse_reproduces_the_printed_numbers_and_the_correction():
    solution = ambient_diffuse.solve()
    close(solution["ambient"], [0.02, 0.02, 0.02])  # Ka·La = 0.2·0.1
    close(solution["diffuse_as_printed"], [0, 0.07, 0])  # Kd·La·0.7, as document 001 prints it
    close(solution["diffuse_corrected"], [0, 0.35, 0])  # Kd·Ld·0.7 = (0,1,0)·0.5·0.7
    close(solution["color_as_printed"], [0.02, 0.09, 0.02])
    close(solution["color_corrected"], [0.02, 0.37, 0.02])
    close(solution["N_dot_L"], 0.7)
    close(solution["N_dot_L if (0.5,0.5,0.5) were the direction"], 1 / math.sqrt(3))
    # Our lighting equation tints the ambient by C = (0,1,0): (0, 0.02 + 0.35, 0).
    close(solution["color_renderer"], [0, 0.37, 0])
    assert any("La" in note and "Error" in note for note in solution["notes"])


# --- 3. view-triangle -------------------------------------------------------------------------------


def naive_phong(p, n, eye, light, color, ka=0.5, kd=0.7, ks=0.4, shininess=16, ambient=0.2):
    """Independent twin of the lighting equation for view-triangle's stated light and material."""
    n, l, v = unit(n), unit(np.subtract(light, p)), unit(np.subtract(eye, p))
    n_dot_l = n @ l
    r = 2 * n_dot_l * n - l
    spec = max(r @ v, 0.0) ** shininess if n_dot_l > 0 else 0.0
    color = np.asarray(color)
    return np.clip(ka * ambient * color + kd * color * max(n_dot_l, 0) + ks * spec, 0, 1)


def test_view_triangle_transforms_by_hand():
    solution = view_triangle.solve()
    close(solution["view_matrix"], [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -4], [0, 0, 0, 1]])
    close(solution["vertices_view"], [[0, 2, -6], [-1, -1, -3], [1, -1, -3]])
    # fov 90°: f = 1; near 1, far 10: z_clip = −(11/9)·z_view − 20/9, w_clip = −z_view.
    close(solution["vertices_clip"], [[0, 2, 46 / 9, 6], [-1, -1, 13 / 9, 3], [1, -1, 13 / 9, 3]])
    close(
        solution["vertices_ndc"], [[0, 1 / 3, 23 / 27], [-1 / 3, -1 / 3, 13 / 27], [1 / 3, -1 / 3, 13 / 27]]
    )
    screen = np.asarray(solution["vertices_screen"])
    # x = (x_ndc + 1)·64 on a 128-pixel image, snapped to 1/256 pixel by the rasterizer.
    close(screen[:, :2], [[64, 256 / 3], [128 / 3, 128 / 3], [256 / 3, 128 / 3]], tol=1 / 512)
    close(screen[:, 2], [25 / 27, 20 / 27, 20 / 27])
    close(solution["normal"], [0, 1 / math.sqrt(2), 1 / math.sqrt(2)])  # (0,6,6) normalised
    close(solution["normal_dot_to_eye"], 4 / math.sqrt(2))  # N·((0,0,4) − (0,0,0))
    assert solution["front_facing"] is True
    # Twice the screen area: base 128/3 × height 128/3 (in pixels), within the 1/256 snap.
    close(solution["screen_area2"], (128 / 3) ** 2, tol=0.5)


def test_view_triangle_colors_in_three_modes():
    solution = view_triangle.solve()
    eye, light, color = [0, 0, 4], [1, 3, 4], [0.9, 0.5, 0.2]
    normal = [0, 1, 1]
    flat = naive_phong([0, 0, 0], normal, eye, light, color)
    vertex = [naive_phong(p, normal, eye, light, color) for p in view_triangle.VERTICES]
    colors = solution["colors"]
    assert [c["label"] for c in colors] == ["P1", "P2", "P3", "centroid"]
    for c, expected in zip(colors[:3], vertex):
        close(c["flat"], flat)
        close(c["gouraud"], expected)
        close(c["phong"], expected)
    close(colors[3]["point"], [0, 0, 0])
    close(colors[3]["flat"], flat)
    close(colors[3]["gouraud"], np.mean(vertex, axis=0))
    close(colors[3]["phong"], flat)  # flat face: the centroid's Phong inputs are the flat ones
    # The flat colour spelled out: N·L = 7/√52, R·V = 3/√26.
    spelled = (
        0.1 * np.array(color) + 0.7 * np.array(color) * 7 / math.sqrt(52) + 0.4 * (3 / math.sqrt(26)) ** 16
    )
    close(flat, spelled)


@pytest.mark.parametrize("shading, key", [("lambert", "flat"), ("gouraud", "gouraud"), ("phong", "phong")])
def test_view_triangle_render_agrees(shading, key):
    for c in view_triangle.solve()["colors"]:
        assert_pixel_matches(view_triangle.scene(shading), c["point"], c[key])


# --- 4. gouraud-misses-highlight ----------------------------------------------------------------------


def test_gouraud_misses_highlight_numbers():
    solution = gouraud_misses_highlight.solve()
    c = np.array([0.2, 0.4, 0.7])
    # Light and eye at (0,0,6): at (±3,−2,0) L = V = (∓3,2,6)/7, R·V = 23/49; at (0,4,0) 5/13.
    close([v["R_dot_V"] for v in solution["vertices"]], [23 / 49, 23 / 49, 5 / 13])
    for v in solution["vertices"]:
        close(v["specular"], [0, 0, 0], tol=1e-15)  # 0.5·(23/49)^50 ≈ 2e-17
    n_dot_l = [6 / 7, 6 / 7, 6 / math.sqrt(52)]
    for v, nl in zip(solution["vertices"], n_dot_l):
        close(v["color"], 0.04 * c + 0.6 * c * nl)
    centre = solution["centre"]
    close(centre["R_dot_V"], 1.0)
    close(centre["specular"], [0.5, 0.5, 0.5])
    close(centre["phong"], 0.04 * c + 0.6 * c + 0.5)  # (0.628, 0.756, 0.948)
    close(centre["gouraud"], 0.04 * c + 0.6 * c * np.mean(n_dot_l))
    assert np.all(np.asarray(centre["phong_minus_gouraud"]) > 0.5)


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_gouraud_misses_highlight_renders(shading):
    centre = gouraud_misses_highlight.solve()["centre"]
    rendered = assert_pixel_matches(gouraud_misses_highlight.scene(shading), centre["point"], centre[shading])
    # The renders differ at the centre by about the whole specular term (0.5).
    other = "phong" if shading == "gouraud" else "gouraud"
    assert np.abs(rendered - np.asarray(centre[other])).min() > 0.4


# --- 5. phong-vs-blinn --------------------------------------------------------------------------------


def test_phong_vs_blinn_part_a():
    a = phong_vs_blinn.solve()["part_a"]
    c20, c10 = math.cos(math.radians(20)), math.cos(math.radians(10))
    close(a["L"], [0.5, 0, math.sqrt(3) / 2])
    close(a["R"], [-0.5, 0, math.sqrt(3) / 2])
    close(a["H"], [-math.sin(math.radians(10)), 0, c10])  # bisects 30° and −50°
    close(a["angle_R_V_deg"], 20.0)
    close(a["angle_N_H_deg"], 10.0)
    close(a["R_dot_V"], c20)
    close(a["N_dot_H"], c10)
    close(a["phong"], c20**20)
    close(a["blinn_same_n"], c10**20)
    close(a["blinn_4n"], c10**80)
    close(a["matched_exponent"], 20 * math.log(c20) / math.log(c10))
    close(a["blinn_matched"], c20**20)
    assert 80 < a["matched_exponent"] < 82  # ≈ 4n
    for row in a["sweep (angle between R and V)"]:
        angle = math.radians(float(row["label"].rstrip("°")))
        close(row["phong n"], math.cos(angle) ** 20)
        close(row["blinn 4n"], math.cos(angle / 2) ** 80)


def test_phong_vs_blinn_part_b_clamped_edge():
    b = phong_vs_blinn.solve()["part_b"]
    s80, c80 = math.sin(math.radians(80)), math.cos(math.radians(80))
    # R = (−sin 80°, 0, cos 80°); R·((0,0,3) − (x,0,0)) = x·sin 80° + 3 cos 80° = 0.
    close(b["edge_x"], -3 * c80 / s80)
    rows = {row["label"]: row for row in b["points"]}
    edge = rows["edge"]
    close(edge["R_dot_V"], 0.0)
    close(edge["phong n"], 0.0)
    close(edge["N_dot_H"], 1 / math.sqrt(2))  # R ⟂ V in the plane of incidence: N, H 45° apart
    close(edge["blinn 4n"], 0.5)  # (1/√2)^2
    far = rows["x = −1.5"]  # V = (1.5, 0, 3)/√11.25
    close(far["R_dot_V"], (-1.5 * s80 + 3 * c80) / math.sqrt(11.25))
    close(far["phong n"], 0.0)
    h = unit(np.array([s80, 0, c80]) + np.array([1.5, 0, 3]) / math.sqrt(11.25))
    close(far["N_dot_H"], h[2])
    close(far["blinn 4n"], h[2] ** 2)
    near = rows["x = 1"]  # V = (−1, 0, 3)/√10
    r_dot_v = (-s80 * -1 + 3 * c80) / math.sqrt(10)
    close(near["R_dot_V"], r_dot_v)
    close(near["phong n"], math.sqrt(r_dot_v))


def test_phong_vs_blinn_renders():
    a = phong_vs_blinn.solve()["part_a"]
    # Material (0.4,0.4,0.6), ka 0.2, I_a 0.2, kd 0.4, ks 0.7, N·L = cos 30° at the origin.
    base = (0.04 + 0.4 * math.sqrt(3) / 2) * np.array([0.4, 0.4, 0.6])
    scene_a = phong_vs_blinn.scene("A", "phong", 20.0)
    assert_pixel_matches(scene_a, np.zeros(3), base + 0.7 * a["phong"])
    scene_a_blinn = phong_vs_blinn.scene("A", "blinn-phong", 80.0)
    assert_pixel_matches(scene_a_blinn, np.zeros(3), base + 0.7 * a["blinn_4n"])
    # Beyond the edge the Phong render is only ambient + diffuse, constant for a directional light.
    far = {row["label"]: row for row in phong_vs_blinn.solve()["part_b"]["points"]}["x = −1.5"]
    base_b = (0.04 + 0.4 * math.cos(math.radians(80))) * np.array([0.4, 0.4, 0.6])
    assert_pixel_matches(phong_vs_blinn.scene("B", "phong", 0.5), far["point"], base_b)
    blinn = assert_pixel_matches(
        phong_vs_blinn.scene("B", "blinn-phong", 2.0), far["point"], base_b + 0.7 * far["blinn 4n"]
    )
    assert np.all(blinn - base_b > 0.2)


# --- 6. material-parameters ---------------------------------------------------------------------------


def test_material_parameters_coefficients():
    solution = material_parameters.solve()
    c, d, s = np.array([0.9, 0.3, 0.1]), 0.5, 0.4
    for kind, kd, ks in (("plastic", d * c, s * np.ones(3)), ("metal", 0 * c, s * c)):
        m = solution[kind]
        close(m["factors_at_pole"], [1.0, 1.0])
        close(m["kd"], kd)
        close(m["ks"], ks)
        # Pole: ka·I_a·C + 1·(kd·C·1 + ks·1), ka·I_a = 0.2·0.2.
        close(m["color_at_pole"], 0.04 * c + kd + ks)
    close(solution["plastic"]["color_at_pole"], [0.886, 0.562, 0.454])
    close(solution["metal"]["color_at_pole"], [0.396, 0.132, 0.044])
    # A metal has no diffuse term (as metallic_material says): darker than plastic everywhere.
    assert np.all(solution["metal"]["color_at_side"] < solution["plastic"]["color_at_side"])


@pytest.mark.parametrize("kind", ["plastic", "metal"])
def test_material_parameters_renders(kind):
    m = material_parameters.solve()[kind]
    assert_pixel_matches(material_parameters.scene(kind), material_parameters.POLE, m["color_at_pole"])
    assert_pixel_matches(material_parameters.scene(kind), material_parameters.SIDE, m["color_at_side"])


# --- 7. cook-torrance-point --------------------------------------------------------------------------


def cosd(degrees):
    return math.cos(math.radians(degrees))


def test_cook_torrance_point_by_hand():
    s = cook_torrance_point.solve()
    # L at 40°, V at −20°: H at 10°, V·H = L·H = cos 30°.
    close(s["L"], [math.sin(math.radians(40)), 0, cosd(40)])
    close(s["H"], [math.sin(math.radians(10)), 0, cosd(10)])
    close([s["N_dot_L"], s["N_dot_V"], s["N_dot_H"], s["V_dot_H"]], [cosd(40), cosd(20), cosd(10), cosd(30)])
    tan2 = math.tan(math.radians(10)) ** 2
    d = math.exp(-tan2 / 0.09) / (math.pi * 0.09 * cosd(10) ** 4)
    f = 0.04 + 0.96 * (1 - cosd(30)) ** 5
    close(s["D_beckmann"], d)
    close(s["F_schlick"], f)
    # G = min(1, 2 cos10 cos20 / cos30 ≈ 2.14, 2 cos10 cos40 / cos30 ≈ 1.74) = 1.
    close(s["G_cook_torrance"], 1.0)
    close(s["rho_s_pi"], f * d / (math.pi * cosd(20) * cosd(40)))
    close(s["rho_s_four"], f * d / (4 * cosd(20) * cosd(40)))
    close(s["ratio_pi_to_four"], 4 / math.pi)


def test_cook_torrance_terms_at_their_limits():
    # The peak of a normalised lobe is 1/(π r²) for both distributions.
    close(reflection.beckmann(1.0, 0.3), 1 / (math.pi * 0.09))
    close(reflection.ggx(1.0, 0.3), 1 / (math.pi * 0.09))
    assert reflection.beckmann(-0.2, 0.3) == 0.0 and reflection.ggx(0.0, 0.3) == 0.0
    close(reflection.schlick_fresnel(1.0, 0.04), 0.04)  # normal incidence: f0
    close(reflection.schlick_fresnel(0.0, 0.04), 1.0)  # grazing: a mirror
    # Grazing view: 2(N·H)(N·V)/(V·H) = 2·0.9·0.1/0.5 = 0.36 masks most of the facet.
    close(reflection.cook_torrance_geometry(0.8, 0.1, 0.9, 0.5), 0.36)
    # GGX with Smith's G at the example's point: G1(x) = 2x / (x + √(α² + (1 − α²)x²)).
    n, l, v = np.array([0.0, 0, 1]), cook_torrance_point.solve()["L"], cook_torrance_point.solve()["V"]
    a2 = 0.09

    def g1(x):
        return 2 * x / (x + math.sqrt(a2 + (1 - a2) * x * x))

    d = a2 / (math.pi * (cosd(10) ** 2 * (a2 - 1) + 1) ** 2)
    f = 0.04 + 0.96 * (1 - cosd(30)) ** 5
    expected = f * d * g1(cosd(40)) * g1(cosd(20)) / (4 * cosd(20) * cosd(40))
    rho = reflection.cook_torrance_brdf(n, np.asarray(l), np.asarray(v), 0.3, 0.04, 1, 1, 1)
    close(rho, expected)
    # Light below the surface: nothing reflected.
    assert reflection.cook_torrance_brdf(n, np.array([0.0, 0, -1]), np.asarray(v), 0.3, 0.04, 0, 0, 0) == 0.0


# --- the command line ------------------------------------------------------------------------------


REQUIRED_KEYS = {
    "phong-triangle": {"name", "normal", "vertices", "centroid"},
    "ambient-diffuse": {
        "ambient",
        "diffuse_as_printed",
        "diffuse_corrected",
        "color_as_printed",
        "color_corrected",
    },
    "view-triangle": {"view_matrix", "vertices_view", "normal", "front_facing", "vertices_screen"},
    "cook-torrance-point": {"D_beckmann", "F_schlick", "G_cook_torrance", "rho_s_pi", "rho_s_four"},
}
VERTEX_KEYS = {"point", "L", "V", "R", "H", "N_dot_L", "R_dot_V", "N_dot_H", "ambient", "diffuse"}
VERTEX_KEYS |= {"specular", "intensity", "intensity_blinn"}


def test_module_lists_every_example():
    result = subprocess.run(
        [sys.executable, "-m", "worked_examples"], capture_output=True, text=True, check=True
    )
    listed = [line.split()[0] for line in result.stdout.splitlines()]
    assert listed == list(EXAMPLES)
    assert len(listed) >= 7


@pytest.mark.parametrize("name", list(EXAMPLES))
def test_json_has_the_required_keys(name, capsys):
    assert main(["example", name, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["name"] == name
    assert REQUIRED_KEYS.get(name, set()) <= data.keys()
    if name == "phong-triangle":
        assert len(data["vertices"]) == 3
        assert all(VERTEX_KEYS <= v.keys() for v in data["vertices"])
        assert {"point", "flat", "gouraud", "phong"} <= data["centroid"].keys()


def test_text_table_shows_vectors_to_six_decimals(capsys):
    assert main(["example", "phong-triangle"]) == 0
    out = capsys.readouterr().out
    assert "(0.000000, 0.242536, 0.970143)" in out  # V at P1 = (0,1,4)/√17
    assert "0.741552" in out


def test_unknown_example_exits_2_with_one_line(capsys):
    assert main(["example", "no-such-example"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith("raster-edu: error: example: 'no-such-example' is not one of phong-triangle")


def test_module_unknown_example_exits_2():
    result = subprocess.run([sys.executable, "-m", "worked_examples", "nope"], capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "raster-edu: error:" in result.stderr


def test_figure_writes_a_png(tmp_path, capsys):
    out = tmp_path / "triangle.png"
    assert main(["example", "gouraud-misses-highlight", "--figure", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {out}" in capsys.readouterr().out


@pytest.mark.parametrize(
    "name", sorted(name for name, module in EXAMPLES.items() if hasattr(module, "views"))
)
def test_every_example_with_views_draws_its_figure_with_the_marked_points(name, tmp_path, capsys):
    out = tmp_path / f"{name}.png"
    assert main(["example", name, "--figure", str(out)]) == 0, capsys.readouterr().err
    with Image.open(out) as image:
        assert np.asarray(image.convert("L")).std() > 5


def test_the_half_vector_can_be_more_than_90_degrees_from_the_normal():
    case = phong_vs_blinn.solve()["half_vector_below_the_horizon"]
    assert case["N_dot_L"] < 0 and case["angle_N_H_deg"] == pytest.approx(160.0)
    assert any("160°" in note for note in phong_vs_blinn.solve()["notes"])
    assert main(["example", "phong-vs-blinn", "--json"]) == 0


def test_figure_for_an_example_without_geometry_is_an_error(tmp_path, capsys):
    without = sorted(name for name, module in EXAMPLES.items() if not hasattr(module, "views"))
    if not without:
        pytest.skip("every example has views")
    out = tmp_path / "none.png"
    assert main(["example", without[0], "--figure", str(out)]) == 2
    assert "has no geometry" in capsys.readouterr().err
    assert not out.exists()


def test_raycast_sphere_solves_the_quadratic_and_lights_the_hit_like_the_tracer():
    solution = raycast_sphere.solve()
    distance = np.sqrt(30.0)  # |E − centre| for E = (1, 2, 5)
    assert solution["t_near"] == pytest.approx(distance - 1.0)
    assert solution["t_far"] == pytest.approx(distance + 1.0)
    assert solution["discriminant"] == pytest.approx(1.0)  # r² for a ray through the centre
    assert solution["t_tracer"] == pytest.approx(solution["t_near"], rel=1e-12)
    np.testing.assert_allclose(solution["normal"], -solution["d"], atol=1e-12)
    np.testing.assert_allclose(solution["hit"], np.array([1.0, 2.0, 5.0]) / distance, atol=1e-12)
    terms = solution["renderer_terms"]
    np.testing.assert_allclose(terms[0], solution["ambient"], atol=1e-12)
    np.testing.assert_allclose(terms[1], solution["diffuse"], atol=1e-12)
    np.testing.assert_allclose(terms[2], solution["specular"], atol=1e-12)
    assert 0 < solution["N_dot_L"] < 1 and solution["specular"][0] > 0
    # The ray tracer at the image's centre pixel traces this very ray.
    tree = json.loads(explain(raycast_sphere.scene(), 16, 16).to_json())
    primary = tree["rays"][0]
    assert primary["hit"]["t"] == pytest.approx(solution["t_near"] - primary_offset(primary), abs=1e-9)
    np.testing.assert_allclose(primary["hit"]["point"], solution["hit"], atol=1e-9)
    np.testing.assert_allclose(primary["hit"]["local"], solution["color"], atol=1e-9)
    np.testing.assert_allclose(tree["color"], solution["color_renderer"], atol=1e-6)


def primary_offset(primary) -> float:
    """How far from the eye a primary ray starts: on the near plane (0.1 along the view axis)."""
    return float(np.linalg.norm(np.array(primary["origin"]) - np.array([1.0, 2.0, 5.0])))
