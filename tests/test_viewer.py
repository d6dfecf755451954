"""The viewer's callbacks, driven headless: each must change the image the way it should."""

import numpy as np
import pytest

from raster_edu import render
from raster_edu.shade.reflection import MODELS
from raster_edu.teaching.matching import match_parameter
from raster_edu.teaching.viewer import MESHES, MODEL_PARAMETER, OUTPUTS, Viewer

LUMA = np.array([0.2126, 0.7152, 0.0722])


@pytest.fixture
def viewer():
    return Viewer(size=64)


def test_raising_ks_brightens_the_highlight(viewer):
    viewer.widgets["ks"].set_val(0.05)  # through the widget, as a mouse drag would
    dull = (viewer.image @ LUMA).max()
    viewer.widgets["ks"].set_val(0.9)
    assert viewer.scene.material["ks"] == pytest.approx(0.9)
    assert (viewer.image @ LUMA).max() > dull + 0.2


def test_lambert_makes_every_face_one_colour(viewer):
    def colours_per_face(image, face_id):
        return [len(np.unique(image[face_id == f], axis=0)) for f in np.unique(face_id[face_id >= 0])]

    face_id = render(viewer.scene).face_id
    assert max(colours_per_face(viewer.image, face_id)) > 1  # phong varies inside a face
    viewer.widgets["shading"].set_active(0)
    assert viewer.scene.render["shading"] == "flat"
    assert max(colours_per_face(viewer.image, face_id)) == 1


def test_components_add_up_to_the_colour(viewer):
    parts = {}
    for output in ("ambient", "diffuse", "specular", "colour"):
        viewer.set_output(output)
        parts[output] = viewer.image.astype(float)
    total = parts["ambient"] + parts["diffuse"] + parts["specular"]
    unclamped = total < 1.0
    np.testing.assert_allclose(parts["colour"][unclamped], total[unclamped], atol=1e-6)
    assert parts["specular"].max() > 0.3 and parts["ambient"].max() < 0.11


def test_normals_view_of_a_sphere(viewer):
    viewer.set_output("normals")
    image = viewer.image
    centre = image[32, 32]
    np.testing.assert_allclose(centre, [0.5, 0.5, 1.0], atol=0.05)  # N = (0, 0, 1) faces the camera
    # Right of centre the normal leans to +x (more red), above it to +y (more green): row 0 is the top.
    assert image[32, 50, 0] > 0.7 > 0.3 > image[32, 13, 0]
    assert image[12, 32, 1] > 0.7 > 0.3 > image[51, 32, 1]


def test_light_slider_moves_the_bright_side(viewer):
    viewer.set_value("ks", 0.0)
    viewer.set_value("light x", -4.0)
    lum = viewer.image @ LUMA
    assert lum[:, :32].sum() > 1.5 * lum[:, 32:].sum()
    viewer.widgets["light x"].set_val(4.0)
    assert viewer.scene.lights[1]["position"][0] == pytest.approx(4.0)
    lum = viewer.image @ LUMA
    assert lum[:, 32:].sum() > 1.5 * lum[:, :32].sum()


def test_mesh_model_and_colour_choices(viewer):
    before = viewer.image.copy()
    viewer.widgets["mesh"].set_active(list(MESHES).index("Cube") + 1)
    assert viewer.scene.mesh["primitive"] == "cube"
    assert not np.array_equal(before, viewer.image)
    viewer.set_model("lambert")
    viewer.set_output("specular")
    assert viewer.image.max() == 0.0  # Lambert has no specular term
    viewer.set_output("colour")
    viewer.set_color("jade")
    covered = render(viewer.scene).face_id >= 0
    mean = viewer.image[covered].mean(axis=0)
    assert mean[1] > mean[0] and mean[1] > mean[2]  # jade is green


def test_directional_light_is_moved_by_its_direction():
    scene = {"lights": [{"type": "ambient"}, {"type": "directional", "direction": [0.0, 0.0, -1.0]}]}
    viewer = Viewer(scene, size=32)
    viewer.set_value("light y", 3.0)
    np.testing.assert_allclose(viewer.scene.lights[1]["direction"], [0.0, -3.0, -1.0])


def test_bad_choices_name_the_widget(viewer):
    with pytest.raises(ValueError, match="viewer output"):
        viewer.set_output("depth of field")
    with pytest.raises(ValueError, match="viewer mesh"):
        viewer.set_mesh("Dodecahedron")
    with pytest.raises(ValueError, match="viewer model"):
        viewer.set_model("blin-phong")


def test_every_output_is_the_renderers_own_view(viewer):
    viewer.set_shading("gouraud")
    for label, output in OUTPUTS.items():
        viewer.widgets["output"].set_active(list(OUTPUTS).index(label))
        assert viewer.output == label
        np.testing.assert_array_equal(viewer.image, render(viewer.scene, output=output).color)


def test_normals_in_flat_shading_are_one_per_face(viewer):
    viewer.set_shading("lambert")
    viewer.set_output("normals")
    face_id = render(viewer.scene).face_id
    for f in np.unique(face_id[face_id >= 0]):
        assert len(np.unique(viewer.image[face_id == f], axis=0)) == 1


def test_every_model_switches_and_its_parameter_slider_follows(viewer):
    seen = []
    for index, model in enumerate(MODELS):
        viewer.widgets["model"].set_active(index)  # as a click would
        assert viewer.scene.render["model"] == model
        slider = viewer.widgets["parameter"]
        moved = MODEL_PARAMETER[model]
        assert slider.label.get_text() == (moved[0] if moved else "(no parameter)")
        if moved:
            assert (slider.valmin, slider.valmax) == moved[1:]
            assert slider.val == pytest.approx(viewer.scene.material[moved[0]])
        seen.append(viewer.image.copy())
    # Each model draws its own picture (Lambert and Oren-Nayar differ too: σ = 0.3 is not 0).
    for a in range(len(seen)):
        for b in range(a):
            assert not np.array_equal(seen[a], seen[b]), (list(MODELS)[a], list(MODELS)[b])


def test_switching_models_keeps_the_highlight_width(viewer):
    viewer.set_model("phong")
    viewer.set_value("parameter", 32.0)
    viewer.set_model("blinn-phong")
    blinn = match_parameter(32.0, "phong", "blinn-phong").value
    assert viewer.scene.material["shininess"] == pytest.approx(blinn)
    viewer.set_model("cook-torrance")  # Beckmann by default
    assert viewer.scene.material["roughness"] == pytest.approx(
        match_parameter(blinn, "blinn-phong", "beckmann").value
    )
    assert "shininess" not in viewer.scene.material  # dropped: Cook-Torrance does not read it
    viewer.set_model("lambert")
    assert not any(key in viewer.scene.material for key in ("roughness", "f0", "shininess"))
    viewer.set_value("parameter", 0.7)  # Lambert has no parameter: nothing to move, no error
    viewer.set_model("oren-nayar")
    assert viewer.scene.material["sigma"] == pytest.approx(0.3)  # no lobe to match: the default


def test_rougher_cook_torrance_spreads_the_highlight(viewer):
    viewer.set_model("cook-torrance")
    viewer.set_output("specular")
    widths = []
    for roughness in (0.1, 0.3, 0.6):
        viewer.widgets["parameter"].set_val(roughness)
        assert viewer.scene.material["roughness"] == pytest.approx(roughness)
        widths.append((viewer.image.max(axis=2) > 0.1 * viewer.image.max()).sum())
    assert widths[0] < widths[1] < widths[2]


def test_oren_nayar_sigma_flattens_the_sphere(viewer):
    viewer.set_model("oren-nayar")
    viewer.set_output("specular")
    assert viewer.image.max() == 0.0  # a diffuse model
    viewer.set_output("diffuse")
    ratios = []
    for sigma in (0.0, 1.2):
        viewer.set_value("parameter", sigma)
        lum = viewer.image @ LUMA
        lit = lum[lum > 0]
        ratios.append(np.percentile(lit, 25) / lit.max())
    assert ratios[1] > ratios[0]  # rough surfaces look flatter: dim parts closer to the brightest


def test_viewer_opens_on_a_scene_whose_model_has_no_shininess():
    viewer = Viewer({"render": {"model": "ward"}, "material": {"alpha_x": 0.2}}, size=32)
    assert viewer.widgets["parameter"].label.get_text() == "alpha_x"
    assert viewer.widgets["parameter"].val == pytest.approx(0.2)
    viewer.set_value("ks", 0.9)
    assert viewer.scene.material["ks"] == pytest.approx(0.9)
