"""Scenes of several objects in the rasterizer: each object lit with its own material and
reflection model, the same pixels as one merged mesh where the materials agree, the numpy twin,
the component views, shadows cast and received by every object, explain, and errors that name
the object's field."""

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.checks import reference
from raster_edu.core.errors import SceneError
from raster_edu.teaching.explain import explain

RED_BLINN = {"color": [0.8, 0.25, 0.2], "ks": 0.6, "shininess": 40.0, "model": "blinn-phong"}
BLUE_PHONG = {"color": [0.2, 0.35, 0.8], "ka": 0.2, "ks": 0.9, "shininess": 12.0, "model": "phong"}
GREY_LAMBERT = {"color": [0.6, 0.6, 0.55], "kd": 0.9, "model": "lambert"}


OBJECTS = [  # a teapot and a sphere side by side on a floor plane
    {"primitive": "teapot", "subdivisions": 4, "scale": 0.5, "translate": [-0.8, -0.45, 0.0]},
    {"primitive": "icosphere", "subdivisions": 2, "radius": 0.5, "translate": [0.8, -0.3, 0.0]},
    {
        "primitive": "plane",
        "size": 4.0,
        "subdivisions": 4,
        "rotate_deg": [-90, 0, 0],
        "translate": [0, -0.8, 0],
    },
]


def objects_scene(materials=(RED_BLINN, BLUE_PHONG, GREY_LAMBERT), **render_keys) -> dict:
    """The three OBJECTS, one material each."""
    return {
        "image": {"width": 80, "height": 56, "background": [0.1, 0.1, 0.15]},
        "camera": {"eye": [0.0, 1.6, 4.2], "target": [0.0, -0.2, 0.0], "fov_y": 45.0},
        "objects": [{**table, "material": dict(material)} for table, material in zip(OBJECTS, materials)],
        "lights": [
            {"type": "ambient", "intensity": 0.4},
            {"type": "point", "position": [1.5, 3.0, 2.5], "attenuation": [1.0, 0.05, 0.02]},
            {"type": "directional", "direction": [-0.5, -1.0, -0.4], "color": [0.4, 0.4, 0.6]},
        ],
        "render": {"shading": "phong", **render_keys},
    }


def merged_mesh_scene(scene: dict, material: dict) -> dict:
    """The same objects as one inline mesh (already in world space) with one material."""
    mesh = load_scene(scene).build_mesh()
    model = material["model"]
    single = {k: v for k, v in scene.items() if k != "objects"}
    single["mesh"] = {
        "vertices": mesh.vertices.tolist(),
        "faces": mesh.faces.tolist(),
        "normals": mesh.normals.tolist(),
    }
    single["material"] = {k: v for k, v in material.items() if k != "model"}
    single["render"] = {**scene["render"], "model": model}
    return single


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_each_object_is_lit_as_the_merged_mesh_in_its_material(shading):
    scene = objects_scene(shading=shading)
    frame = render(scene)
    counts = load_scene(scene).object_face_counts()
    assert set(np.unique(frame.object_id)) == {-1, 0, 1, 2}  # every object shows
    first_face = np.concatenate([[0], np.cumsum(counts)[:-1]])
    for k, material in enumerate((RED_BLINN, BLUE_PHONG, GREY_LAMBERT)):
        merged = render(merged_mesh_scene(scene, material))
        if k == 0:  # the same visibility: face ids map to the merged mesh's by the objects' offsets
            drawn = frame.object_id >= 0
            merged_ids = np.where(drawn, frame.face_id + first_face[np.maximum(frame.object_id, 0)], -1)
            np.testing.assert_array_equal(merged_ids, merged.face_id)
            np.testing.assert_array_equal(frame.depth, merged.depth)
        mine = frame.object_id == k
        np.testing.assert_array_equal(frame.color[mine], merged.color[mine])  # bit for bit


def test_materials_and_models_differ_side_by_side():
    frame = render(objects_scene(output="specular"))
    specular = {k: frame.color[frame.object_id == k].max() for k in range(3)}
    assert specular[2] == 0.0  # the lambert floor has no specular term
    assert specular[0] > 0.1 and specular[1] > 0.1
    # the blue phong sphere is blue where it is diffuse, the teapot red
    color = render(objects_scene(output="diffuse")).color
    sphere, teapot = color[frame.object_id == 1].mean(axis=0), color[frame.object_id == 0].mean(axis=0)
    assert sphere[2] > 2 * sphere[0] and teapot[0] > 2 * teapot[2]


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_objects_match_the_numpy_reference(shading):
    scene = objects_scene(shading=shading)
    ours, theirs = render(scene), reference.render(scene)
    np.testing.assert_array_equal(ours.object_id, theirs.object_id)
    np.testing.assert_array_equal(ours.face_id, theirs.face_id)
    np.testing.assert_allclose(ours.color, theirs.color, atol=1e-6)
    np.testing.assert_allclose(ours.depth, theirs.depth, atol=1e-7)


def test_component_views_add_up_to_the_colour_with_every_objects_material():
    scene = objects_scene()
    frame = render(scene)
    terms = [render(scene, output=o).color.astype(np.float64) for o in ("ambient", "diffuse", "specular")]
    lights = [render(scene, output=f"light:{i}").color.astype(np.float64) for i in range(3)]
    color = frame.color.astype(np.float64)
    unclamped = (frame.object_id >= 0) & (color < 1.0).all(axis=2)
    assert unclamped.sum() > 0.9 * np.count_nonzero(frame.object_id >= 0)
    np.testing.assert_allclose(sum(terms)[unclamped], color[unclamped], atol=2e-6)
    np.testing.assert_allclose(sum(lights)[unclamped], color[unclamped], atol=2e-6)
    # light 0 is the ambient light: ka·I_a·C with each object's own ka and C
    for k, material in enumerate((RED_BLINN, BLUE_PHONG, GREY_LAMBERT)):
        ambient = material.get("ka", 0.1) * 0.4 * np.array(material["color"])
        mine = frame.object_id == k
        np.testing.assert_allclose(terms[0][mine], np.broadcast_to(ambient, terms[0][mine].shape), atol=1e-6)
        np.testing.assert_allclose(lights[0][mine], terms[0][mine], atol=1e-6)


def test_every_object_casts_and_receives_shadows():
    scene = objects_scene(shadows=True, shadow_map_size=512)
    lit, shadowed = render(scene, shadows=False), render(scene)
    floor = lit.object_id == 2
    darker = floor & (shadowed.color.sum(axis=2) < lit.color.sum(axis=2) - 0.05)
    assert darker.sum() > 40  # the teapot and the sphere both shade the floor
    columns = np.flatnonzero(darker.any(axis=0))
    assert columns.min() < 40 <= columns.max()  # shadows on both halves of the image
    # the shadows agree with the ray tracer's shadow rays (same model everywhere: it needs one)
    same_model = objects_scene([{**m, "model": "blinn-phong"} for m in (RED_BLINN, BLUE_PHONG, GREY_LAMBERT)])
    same_model = {**same_model, "render": {**same_model["render"], "shadows": True, "shadow_map_size": 512}}
    for m in same_model["objects"]:
        m["material"].setdefault("shininess", 32.0)
    mapped = render(same_model)
    traced = render(same_model, method="raytrace")
    both = (mapped.object_id == 2) & (traced.object_id == 2)
    mapped_dark = render(same_model, shadows=False).color.sum(axis=2) - mapped.color.sum(axis=2) > 0.05
    traced_dark = (
        render(same_model, method="raytrace", shadows=False).color.sum(axis=2) - traced.color.sum(axis=2)
        > 0.05
    )
    agree = (mapped_dark == traced_dark)[both]
    assert agree.mean() > 0.97, f"shadow maps and shadow rays disagree at {np.sum(~agree)} floor pixels"


def test_explain_names_the_object_and_its_face():
    scene = objects_scene(shading="gouraud")
    frame = render(scene)
    rows, cols = np.nonzero(frame.object_id == 1)
    row, col = int(rows[len(rows) // 2]), int(cols[len(cols) // 2])
    explanation = explain(scene, col, row)
    data = explanation.data
    assert data["object"]["index"] == 1 and data["face"] == frame.face_id[row, col]
    assert data["object"]["name"] == "objects[1] (icosphere)"
    assert data["model"] == "phong"
    assert data["object"]["mesh_face"] == data["face"] + load_scene(scene).object_face_counts()[0]
    np.testing.assert_array_equal(explanation.color, frame.color[row, col])
    assert f"face {data['face']} of objects[1] (icosphere)" in str(explanation)


def test_render_model_is_the_default_of_objects_that_name_none():
    plain = [{k: v for k, v in m.items() if k != "model"} for m in (RED_BLINN, BLUE_PHONG, GREY_LAMBERT)]
    plain[2]["model"] = "lambert"  # the floor keeps its own
    scene = load_scene(objects_scene(plain, model="phong"))
    assert [model for _, model in scene.object_materials()] == ["phong", "phong", "lambert"]
    switched = scene.with_values({"render.model": "oren-nayar"})  # shininess is dropped, sigma added
    assert [model for _, model in switched.object_materials()] == ["oren-nayar", "oren-nayar", "lambert"]
    assert "shininess" not in switched.objects[0]["material"] and "sigma" in switched.objects[1]["material"]


def test_bad_object_material_names_its_field():
    materials = [RED_BLINN, BLUE_PHONG, {**BLUE_PHONG, "shininess": -1.0}]
    with pytest.raises(SceneError, match=r"^objects\[2\]\.material\.shininess: "):
        load_scene(objects_scene(materials))
    with pytest.raises(SceneError, match=r"^objects\[1\]\.material\.model: "):
        load_scene(objects_scene([RED_BLINN, {**BLUE_PHONG, "model": "phongg"}, GREY_LAMBERT]))


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_objects_of_different_models_match_opengl(gl, shading):
    metal = {"color": [0.9, 0.7, 0.3], "model": "cook-torrance", "roughness": 0.3, "metallic": 0.8}
    rough = {"color": [0.5, 0.6, 0.4], "model": "oren-nayar", "sigma": 0.6}
    scene = objects_scene([metal, BLUE_PHONG, rough], shading=shading)
    ours = render(scene)
    theirs, covered = gl(scene)  # one draw call per object, its material in uniforms
    np.testing.assert_array_equal(ours.object_id >= 0, covered)
    off = np.abs(ours.color.astype(np.float64) - theirs).max(axis=2) > 2 / 255
    assert off.mean() < 0.001, f"{off.sum()} pixels off by more than 2/255"
    # a second material would show: the sphere is blue, the teapot gold, in both images
    for image in (ours.color, theirs):
        sphere, teapot = image[ours.object_id == 1].mean(axis=0), image[ours.object_id == 0].mean(axis=0)
        assert sphere[2] > 1.5 * sphere[0] and teapot[0] > 1.5 * teapot[2]


def test_the_ray_tracer_lights_each_object_with_its_own_model_as_the_rasterizer_does():
    metal = {"color": [0.9, 0.7, 0.3], "model": "cook-torrance", "roughness": 0.3, "metallic": 0.8}
    scene = objects_scene([metal, BLUE_PHONG, {**GREY_LAMBERT, "model": "oren-nayar", "sigma": 0.5}])
    rastered, traced = render(scene), render(scene, method="raytrace")
    same = (traced.object_id == rastered.object_id) & (traced.face_id == rastered.face_id)
    assert same[rastered.object_id >= 0].mean() > 0.99
    close = np.all(np.abs(traced.color - rastered.color) <= 2 / 255, axis=-1)
    # the same scene with every object in Blinn-Phong: what a tracer ignoring the objects' models draws
    plain = load_scene(scene)
    for k in range(3):
        plain = plain.with_values({f"objects.{k}.material.model": "blinn-phong"})
    wrong = np.all(np.abs(render(plain).color - rastered.color) <= 2 / 255, axis=-1)
    for k in range(3):
        mine = same & (rastered.object_id == k)
        assert close[mine].mean() > 0.9, f"object {k}: {np.sum(~close[mine])} pixels differ"
        if k != 1:  # the sphere is Phong's own: Blinn-Phong differs only in the highlight
            assert wrong[mine].mean() < 0.5
