"""The ray tracer (raster_edu/raytrace/) against the rasterizer it shares its lighting with, and
against closed forms: visibility and depth, a mirror, Snell and Fresnel from explain's ray tree,
shadow rays against shadow maps."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import raster_edu
from raster_edu.raytrace.trace import trace_scene
from raster_edu.raytrace.world import TracedObject
from raster_edu.render import framebuffer
from raster_edu.teaching.explain import explain

HERE = os.path.dirname(os.path.abspath(__file__))
LIGHTS = [{"type": "ambient", "intensity": 0.2}, {"type": "point", "position": [2.0, 2.0, 3.0]}]


def bench_scene(size, subdivisions=7, **camera):
    return {
        "image": {"width": size, "height": size},
        "camera": {"eye": [0.0, 0.0, 3.0], **camera},
        "mesh": {"primitive": "icosphere", "subdivisions": subdivisions},
        "material": {"ks": 0.5, "shininess": 32.0},
        "lights": LIGHTS,
    }


def agreement(traced, rastered):
    """Shares of pixels with the same face, depth within 1e-4, colour within 1e-3."""
    same_face = traced.face_id == rastered.face_id
    depth = np.abs(traced.depth - rastered.depth) <= 1e-4
    color = np.all(np.abs(traced.color - rastered.color) <= 1e-3, axis=-1)
    return same_face.mean(), (same_face & depth).mean(), (same_face & color).mean()


def test_primary_visibility_depth_and_colour_match_the_rasterizer_on_the_benchmark_icosphere():
    scene = raster_edu.load_scene(bench_scene(1024))
    rastered = raster_edu.render(scene)
    traced = raster_edu.render(scene, method="raytrace")
    assert (rastered.face_id >= 0).mean() > 0.2
    faces, depth, color = agreement(traced, rastered)
    assert faces >= 0.999 and depth >= 0.999 and color >= 0.999


def test_visibility_matches_on_a_scene_of_several_objects():
    material = {"color": [0.6, 0.6, 0.3], "ks": 0.4}
    scene = {
        **{k: v for k, v in bench_scene(256).items() if k not in ("mesh", "material")},
        "camera": {"eye": [0.4, 1.2, 4.0]},
        "objects": [
            {"primitive": "teapot", "scale": 0.5, "translate": [-0.6, 0.0, 0.0], "material": material},
            {"primitive": "cube", "size": 0.8, "translate": [0.7, 0.0, -0.3], "material": material},
            {"primitive": "icosphere", "subdivisions": 4, "radius": 0.4, "translate": [0.1, 0.5, 0.8]},
        ],
    }
    scene["objects"][2]["material"] = material
    rastered = raster_edu.render(scene)
    traced = raster_edu.render(scene, method="raytrace")
    assert set(np.unique(traced.object_id)) == {-1, 0, 1, 2}
    assert (traced.object_id == rastered.object_id).mean() >= 0.999
    faces, depth, color = agreement(traced, rastered)
    assert faces >= 0.995 and depth >= 0.995 and color >= 0.995


def test_objects_may_be_analytic_shapes_with_materials_of_their_own():
    scene = {
        **{k: v for k, v in bench_scene(96).items() if k not in ("mesh", "material")},
        "objects": [
            {"shape": "plane", "translate": [0.0, -0.5, 0.0], "material": {"reflectivity": 0.5}},
            {"shape": "sphere", "radius": 0.5, "material": {"color": [0.2, 0.8, 0.2]}},
        ],
        "render": {"method": "raytrace"},
    }
    frame = raster_edu.render(scene)
    assert set(np.unique(frame.object_id)) == {-1, 0, 1}
    assert set(np.unique(frame.face_id)) == {-1, 0}  # one id per analytic shape
    sphere = frame.object_id == 1
    assert frame.color[sphere][:, 1].mean() > 2 * frame.color[sphere][:, 0].mean()  # green


@pytest.mark.parametrize("mesh", [{"primitive": "torus_knot"}, {"primitive": "teapot"}])
def test_visibility_matches_with_an_orthographic_camera_and_other_meshes(mesh):
    scene = {
        **bench_scene(200),
        "camera": {"eye": [0.5, 1.0, 3.0], "projection": "orthographic", "height": 3.0},
        "mesh": mesh,
    }
    rastered = raster_edu.render(scene)
    traced = raster_edu.render(scene, method="raytrace")
    faces, depth, color = agreement(traced, rastered)
    assert faces >= 0.995 and depth >= 0.995 and color >= 0.995  # 200² pixels: edges weigh more


def test_an_analytic_sphere_covers_what_its_tessellation_covers():
    scene = {**bench_scene(256), "mesh": {"shape": "sphere", "radius": 0.8}}
    rastered = raster_edu.render(scene)  # the tessellated sphere
    traced = raster_edu.render(scene, method="raytrace")
    assert set(np.unique(traced.face_id)) == {-1, 0}  # one id for the whole sphere
    mismatch = (traced.face_id >= 0) != (rastered.face_id >= 0)
    assert mismatch.mean() < 0.003  # only along the outline, where the facets cut inside
    assert (traced.face_id >= 0).mean() > 0.2


def mirror_objects(scene, sphere):
    """A perfect mirror (an infinite plane y = 0) under the scene's sphere mesh at y = 0.7."""
    mirror = raster_edu.load_scene({"material": {"reflectivity": 1.0}}).material
    sphere_world = sphere.vertices + [0.0, 0.7, 0.0]
    return [
        TracedObject("plane", (mirror,), centre=np.zeros(3), normal=np.array([0.0, 1.0, 0.0])),
        TracedObject(
            "mesh", (scene.material,), vertices=sphere_world, normals=sphere.normals, faces=sphere.faces
        ),
    ]


def test_a_mirror_shows_what_rasterizing_the_mirrored_object_shows():
    base = {
        "image": {"width": 200, "height": 200, "background": [0.1, 0.2, 0.3]},
        "camera": {"eye": [0.0, 1.0, 3.0], "target": [0.0, 0.0, 0.0]},
        "mesh": {"primitive": "icosphere", "subdivisions": 4, "radius": 0.5},
        "lights": [{"type": "ambient", "intensity": 0.2}, {"type": "point", "position": [1.5, 2.0, 2.0]}],
    }
    scene = raster_edu.load_scene(base)
    objects = mirror_objects(scene, scene.build_mesh())
    color, fragments = trace_scene(scene, objects)
    plane_id = int(fragments.face_id.max())  # the tracer numbers planes after the triangles
    on_mirror = fragments.face_id == plane_id
    mirrored = {
        **base,
        "mesh": {**base["mesh"], "translate": [0.0, -0.7, 0.0], "scale": [1.0, -1.0, 1.0]},
        "lights": [base["lights"][0], {"type": "point", "position": [1.5, -2.0, 2.0]}],
    }
    rastered = raster_edu.render(mirrored)
    sees_sphere = on_mirror & (rastered.face_id >= 0)
    assert sees_sphere.sum() > 1000
    close = np.all(np.abs(color - rastered.color) <= 2e-3, axis=-1)
    assert close[on_mirror].mean() >= 0.995
    assert close[sees_sphere].mean() >= 0.99


def glass(scene: dict, **material) -> dict:
    return {
        **scene,
        "material": {"transparency": 1.0, "ks": 0.0, **material},
        "render": {"method": "raytrace", "max_depth": 4, "shading": "flat", **scene.get("render", {})},
    }


def ray_tree(scene, x, y):
    return json.loads(explain(scene, x, y).to_json())


def test_a_glass_slab_shifts_a_ray_sideways_by_the_closed_form():
    scene = glass(
        {
            "image": {"width": 65, "height": 65},
            "camera": {"eye": [0.0, 2.0, 2.5], "target": [0.0, 0.0, 0.0]},
            "mesh": {"primitive": "cube", "scale": [4.0, 0.25, 4.0]},  # 0.5 thick, top at y = 0.25
        },
        ior=1.5,
    )
    rays = ray_tree(scene, 40, 20)["rays"]
    primary = rays[0]
    inside = next(r for r in rays if r["kind"] == "refracted" and r["depth"] == 1)
    leaving = next(r for r in rays if r["kind"] == "refracted" and r["depth"] == 2)
    d0 = np.array(primary["direction"])
    np.testing.assert_allclose(leaving["direction"], d0, atol=1e-9)  # parallel again
    p0, p1 = np.array(primary["hit"]["point"]), np.array(inside["hit"]["point"])
    assert p0[1] == pytest.approx(0.25) and p1[1] == pytest.approx(-0.25)
    cos_i = abs(d0[1])
    theta_i = np.arccos(cos_i)
    theta_t = np.arcsin(np.sin(theta_i) / 1.5)
    shift = 0.5 * np.sin(theta_i - theta_t) / np.cos(theta_t)
    # (the inside ray starts 4e-5 below the surface, World.offset: a few 1e-5 off at most)
    assert np.linalg.norm(np.cross(p1 - p0, d0)) == pytest.approx(shift, abs=1e-4)
    assert shift > 0.1


def exact_fresnel(cos_i, n1, n2):
    """Fresnel's equations for s and p polarisation, averaged (written out independently)."""
    sin_t = n1 / n2 * np.sqrt(1 - cos_i**2)
    cos_t = np.sqrt(1 - sin_t**2)
    rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t)
    rp = (n1 * cos_t - n2 * cos_i) / (n1 * cos_t + n2 * cos_i)
    return 0.5 * (rs**2 + rp**2)


def test_fresnel_splits_the_weight_and_r_plus_t_is_one():
    scene = glass(
        {
            "image": {"width": 65, "height": 65},
            "camera": {"eye": [0.0, 2.0, 2.5], "target": [0.0, 0.0, 0.0]},
            "mesh": {"primitive": "cube", "scale": [4.0, 0.25, 4.0]},
        },
        ior=1.5,
    )
    rays = ray_tree(scene, 40, 20)["rays"]
    fresnel = rays[0]["hit"]["fresnel"]
    assert fresnel["R"] + fresnel["T"] == pytest.approx(1.0)
    assert fresnel["R"] == pytest.approx(exact_fresnel(fresnel["cos_incident"], 1.0, 1.5), rel=1e-9)
    children = [r for r in rays if r["parent"] == 0]
    carried = sum(r["weight"][0] for r in children)
    assert carried == pytest.approx(1.0)  # all of the primary's weight goes on (transparency 1)
    reflected = next(r for r in children if r["kind"] == "reflected")
    assert reflected["weight"][0] == pytest.approx(fresnel["R"])
    assert sum(r["added"][0] for r in rays) == pytest.approx(ray_tree(scene, 40, 20)["traced"][0])


def prism(ior):
    """A right-angled glass prism, the hypotenuse at 45° to a ray entering its front face head-on."""
    corners = [(-1.0, 0.5), (1.0, 0.5), (1.0, -1.5)]  # (x, z) of the cross-section
    vertices = [[x, y, z] for y in (-1.0, 1.0) for x, z in corners]
    quads = [(0, 1), (1, 2), (2, 0)]
    faces = [[0, 2, 1], [3, 4, 5]] + [f for a, b in quads for f in ([a, b, b + 3], [a, b + 3, a + 3])]
    centre = np.mean(vertices, axis=0)
    v = np.array(vertices)
    for f in faces:  # turn every face to face outwards
        n = np.cross(v[f[1]] - v[f[0]], v[f[2]] - v[f[0]])
        if np.dot(n, v[f].mean(axis=0) - centre) < 0:
            f[1], f[2] = f[2], f[1]
    return glass(
        {
            "image": {"width": 33, "height": 33},
            "camera": {"eye": [0.0, 0.0, 5.0], "projection": "orthographic", "height": 4.0},
            "mesh": {"vertices": vertices, "faces": faces},
        },
        ior=ior,
    )


@pytest.mark.parametrize("ior", [1.40, 1.43])
def test_total_internal_reflection_starts_at_the_critical_angle(ior):
    rays = ray_tree(prism(ior), 16, 16)["rays"]
    entering = rays[0]["hit"]["fresnel"]
    assert entering["cos_incident"] == pytest.approx(1.0)  # head-on through the front face
    inside = next(r for r in rays if r["kind"] == "refracted" and r["depth"] == 1)
    at_hypotenuse = inside["hit"]["fresnel"]
    assert at_hypotenuse["cos_incident"] == pytest.approx(np.cos(np.radians(45.0)))
    critical = np.degrees(np.arcsin(1.0 / ior))  # 45.6° for 1.40, 44.4° for 1.43
    assert at_hypotenuse["total_internal_reflection"] == (45.0 > critical)
    if critical > 45.0:
        sin_t = ior * np.sin(np.radians(45.0))
        assert at_hypotenuse["cos_refracted"] == pytest.approx(np.sqrt(1 - sin_t**2))
    else:
        assert at_hypotenuse["R"] == 1.0
        assert not any(r["kind"] == "refracted" and r["parent"] == inside["index"] for r in rays)


def test_schlick_is_close_to_the_exact_fresnel_weight_and_equal_head_on():
    exact = ray_tree(prism(1.5), 16, 16)["rays"][0]["hit"]["fresnel"]
    schlick_scene = prism(1.5)
    schlick_scene["render"]["fresnel"] = "schlick"
    schlick = ray_tree(schlick_scene, 16, 16)["rays"][0]["hit"]["fresnel"]
    assert exact["R"] == pytest.approx(0.04) and schlick["R"] == pytest.approx(0.04)


def shadow_scene(**render):
    scene = raster_edu.load_scene(os.path.join(HERE, "..", "scenes", "area_light_shadows.toml"))
    return scene.with_values({"image.width": 240, "image.height": 180, **render})


def test_shadow_rays_agree_with_shadow_maps_except_along_the_shadow_edge():
    hard = {"lights.1.samples": 1, "render.shadow_map_size": 2048}
    mapped = raster_edu.render(shadow_scene(**hard))
    traced = raster_edu.render(shadow_scene(**hard, **{"render.method": "raytrace"}))
    unshadowed = raster_edu.render(shadow_scene(**hard, **{"render.shadows": False}))
    in_shadow = np.abs(unshadowed.color - mapped.color).max(axis=-1) > 0.05
    assert in_shadow.mean() > 0.02
    differ = np.abs(traced.color - mapped.color).max(axis=-1) > 0.02
    assert differ.mean() < 0.01
    # Every disagreement lies within two pixels of the shadow's edge, or where the light grazes
    # the sphere (N·L near 0: a shadow ray there may clip the sphere's own flat facets, which
    # the shadow map's slope bias hides — the "shadow terminator" of tessellated meshes).
    edge = in_shadow ^ np.roll(in_shadow, 1, 0) | in_shadow ^ np.roll(in_shadow, 1, 1)
    near_edge = edge.copy()
    for shift in (-2, -1, 1, 2):
        near_edge |= np.roll(edge, shift, 0) | np.roll(edge, shift, 1)
    ambient = raster_edu.render(shadow_scene(**hard, **{"render.output": "ambient"}))
    grazing = (unshadowed.color - ambient.color).max(axis=-1) < 0.06
    assert np.all((near_edge | grazing)[differ])


def test_an_area_light_gives_a_penumbra_between_lit_and_dark():
    soft = raster_edu.render(shadow_scene(**{"render.method": "raytrace"}))
    hard = raster_edu.render(shadow_scene(**{"render.method": "raytrace", "lights.1.samples": 1}))
    lit = raster_edu.render(shadow_scene(**{"render.method": "raytrace", "render.shadows": False}))
    dark_hard = np.abs(lit.color - hard.color).max(axis=-1) > 0.05
    partial = (soft.color.max(axis=-1) < lit.color.max(axis=-1) - 0.02) & ~dark_hard
    assert partial.mean() > 0.005  # soft shadow reaches beyond the hard one's outline


def test_supersampling_is_deterministic_and_smooths_the_outline():
    scene = {**bench_scene(64, subdivisions=4), "render": {"method": "raytrace", "samples": 4}}
    first, second = raster_edu.render(scene), raster_edu.render(scene)
    np.testing.assert_array_equal(first.color, second.color)
    one = raster_edu.render(scene, samples=1)
    np.testing.assert_array_equal(first.face_id, one.face_id)  # the buffers come from the centre
    grey = first.color.max(axis=-1)
    levels = np.unique(np.round(grey[first.face_id < 0], 6))
    assert len(levels) == 1  # background pixels stay background
    edge = (first.face_id >= 0) & (np.abs(first.color - one.color).max(axis=-1) > 0.01)
    assert edge.sum() > 20


def test_the_image_does_not_depend_on_the_thread_count(frame_bytes_per_thread_count):
    code = (
        "import raster_edu\n"
        "f = raster_edu.render({'image': {'width': 48, 'height': 40}, 'material': {'reflectivity': 0.3},"
        " 'render': {'method': 'raytrace', 'shadows': True, 'samples': 4}})\n"
    )
    outputs = frame_bytes_per_thread_count(code)
    assert outputs[0] == outputs[1] and len(outputs[0]) > 0


def test_buffer_views_and_the_frame_buffer_take_traced_fragments():
    scene = raster_edu.load_scene({**bench_scene(48, subdivisions=3), "image": {"width": 48, "height": 48}})
    color, fragments = trace_scene(scene)
    frame = framebuffer(color, fragments, scene)
    np.testing.assert_array_equal(frame.color[fragments.face_id < 0], 0.0)
    depth_view = raster_edu.render(scene, method="raytrace", output="depth")
    np.testing.assert_allclose(depth_view.color[..., 0], fragments.depth, atol=1e-7)
    np.testing.assert_allclose(fragments.bary.sum(axis=-1)[fragments.face_id >= 0], 1.0)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"render.method": "rays"}, "render.method"),
        ({"render.samples": 3}, "render.samples: 3 must be a square"),
        ({"render.max_depth": 99}, "render.max_depth"),
        ({"render.fresnel": "fast"}, "render.fresnel"),
        ({"material.reflectivity": 0.7, "material.transparency": 0.5}, "must not exceed 1"),
        ({"material.absorption": [-1, 0, 0]}, "material.absorption"),
        ({"material.ior": 0.5}, "material.ior"),
        ({"mesh": {"shape": "sphere", "scale": [1, 2, 1]}}, "mesh.scale"),
        ({"mesh": {"shape": "cone"}}, "mesh.shape"),
        ({"mesh": {"shape": "plane", "radius": 1}}, "mesh"),
    ],
)
def test_bad_ray_tracing_keys_name_the_field(change, message):
    with pytest.raises(ValueError, match=message):
        raster_edu.load_scene({}).with_values(change)


def test_gouraud_has_no_ray_traced_meaning():
    with pytest.raises(ValueError, match="render.shading: 'gouraud'"):
        raster_edu.render({"render": {"shading": "gouraud", "method": "raytrace"}})


def test_the_command_line_renders_and_explains_by_rays(tmp_path):
    scene = tmp_path / "glass.toml"
    scene.write_text(
        '[image]\nwidth = 32\nheight = 32\n[mesh]\nshape = "sphere"\n[material]\ntransparency = 0.5\n'
    )
    run = [sys.executable, "-m", "raster_edu.cli"]
    done = subprocess.run(
        [*run, "render", str(scene), "-o", str(tmp_path / "a.png"), "--method", "raytrace"],
        capture_output=True,
    )
    assert done.returncode == 0 and (tmp_path / "a.png").exists()
    done = subprocess.run(
        [*run, "explain", str(scene), "--method", "raytrace", "--pixel", "16", "16", "--json"],
        capture_output=True,
        text=True,
    )
    tree = json.loads(done.stdout)
    assert tree["rays"][0]["kind"] == "primary" and {r["kind"] for r in tree["rays"]} >= {
        "reflected",
        "refracted",
    }
    text = subprocess.run(
        [*run, "explain", str(scene), "--method", "raytrace", "--pixel", "16", "16"],
        capture_output=True,
        text=True,
    ).stdout
    assert "refracted ray" in text and "R = " in text


def test_an_area_lights_penumbra_is_as_wide_as_the_geometry_says():
    # A 1 × 1 light at height H = 3 over an opaque 2 × 2 square at h = 1 over the floor: the
    # square's edge at x = 1 throws a penumbra of width s·h/(H − h) = 0.5 on the floor, from
    # x = 1.25 (the whole light hidden) to 1.75 (none of it). With k × k samples at cell centres
    # the first and last samples are hidden a half cell inside: 0 < lit < 1 on [1.28125, 1.71875).
    k = 8
    scene = {
        "image": {"width": 200, "height": 200},
        "camera": {"eye": [1.5, 10.0, 0.0], "target": [1.5, 0.0, 0.0], "up": [0.0, 0.0, -1.0]},
        "objects": [
            {"shape": "plane", "material": {"ks": 0.0}},
            {"shape": "plane", "size": 2.0, "translate": [0.0, 1.0, 0.0], "material": {"ks": 0.0}},
        ],
        "lights": [
            {
                "type": "area",
                "position": [0.0, 3.0, 0.0],
                "normal": [0.0, -1.0, 0.0],
                "up": [0.0, 0.0, 1.0],
                "size": [1.0, 1.0],
                "samples": k * k,
                "attenuation": [1.0, 0.0, 0.0],
            }
        ],
        "render": {"method": "raytrace", "shadows": True, "output": "diffuse"},
    }
    scene["camera"].update(projection="orthographic", height=2.0)  # 100 pixels per unit of x
    shadowed = raster_edu.render(scene).color[100, :, 0]
    lit = raster_edu.render(scene, shadows=False).color[100, :, 0]
    x = 0.5 + (np.arange(200) + 0.5) / 100.0  # the floor's x at each column of the middle row
    floor = x > 1.0  # beyond the square's edge the camera sees the floor
    partial = floor & (shadowed > 1e-9 * lit) & (shadowed < (1 - 1e-9) * lit)
    assert x[partial].min() == pytest.approx(1.28125, abs=0.011)
    assert x[partial].max() == pytest.approx(1.71875, abs=0.011)
    assert np.all(shadowed[floor & (x < 1.27)] == 0.0) and np.allclose(shadowed[x > 1.73], lit[x > 1.73])
