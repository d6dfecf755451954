"""The viewer's callbacks, driven headless: each must change the image the way it should."""

import numpy as np
import pytest

from raster_edu import render
from raster_edu.viewer import MESHES, Viewer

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
    assert viewer.scene.render["shading"] == "lambert"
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
