"""The viewer's callbacks, driven headless: each must change the image the way it should; the
window redraws only the image and the slider on a drag; the notebook viewer has the same controls."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from raster_edu import render
from raster_edu.shade.reflection import MODELS
from raster_edu.teaching.matching import match_parameter
from raster_edu.teaching.viewer import COLORS, MESHES, MODEL_PARAMETER, OUTPUTS, SLIDERS, Viewer, ViewerState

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
            # A shininess slider stands at log10 of the exponent; the others at the value itself.
            scale = np.log10 if moved[0] == "shininess" else float
            assert (slider.valmin, slider.valmax) == pytest.approx((scale(moved[1]), scale(moved[2])))
            assert slider.val == pytest.approx(scale(viewer.scene.material[moved[0]]))
            assert float(slider.valtext.get_text()) == pytest.approx(
                viewer.scene.material[moved[0]], rel=1e-2
            )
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


TEAPOT = Path(__file__).resolve().parent.parent / "scenes" / "teapot.toml"


def test_the_image_keeps_the_scenes_aspect_ratio():
    viewer = Viewer(TEAPOT, size=96)  # a 512 x 384 scene
    assert viewer.image.shape == (72, 96, 3)
    assert viewer.scene.size == (96, 72)
    # imshow keeps the pixels square: the shown image is 4:3 on screen, enlarged smoothly.
    x0, x1, y0, y1 = viewer.shown.get_extent()
    assert abs(x1 - x0) / abs(y1 - y0) == pytest.approx(4 / 3)
    assert viewer.image_axes.get_aspect() == 1.0
    assert viewer.shown.get_interpolation() == "bilinear"
    assert ViewerState(TEAPOT, size=(50, 40)).image.shape == (40, 50, 3)


def test_the_shininess_slider_is_logarithmic(viewer):
    viewer.set_model("phong")
    slider = viewer.widgets["parameter"]
    slider.set_val(2.0)  # halfway along a 1..256 log slider is 16; 2.0 is 10^2
    assert viewer.scene.material["shininess"] == pytest.approx(100.0)
    assert slider.valtext.get_text() == "100"
    slider.set_val(np.log10(256.0))
    assert viewer.scene.material["shininess"] == pytest.approx(256.0)
    viewer.set_model("cook-torrance")  # roughness is linear
    viewer.widgets["parameter"].set_val(0.5)
    assert viewer.scene.material["roughness"] == pytest.approx(0.5)


def test_the_colour_choice_starts_at_the_scenes_colour():
    own = Viewer({"material": {"color": [0.1, 0.2, 0.9]}}, size=32)
    assert own.widgets["colour"].value_selected == "scene"
    own.set_color("gold")
    own.set_color("scene")
    assert own.scene.material["color"] == pytest.approx([0.1, 0.2, 0.9])
    named = Viewer({"material": {"color": COLORS["jade"]}}, size=32)
    assert named.widgets["colour"].value_selected == "jade"
    assert "scene" not in [text.get_text() for text in named.widgets["colour"].labels]


def test_no_value_label_overlaps_a_handle():
    figure = Figure(figsize=(11, 7))
    viewer = Viewer(size=32, figure=figure)
    renderer = FigureCanvasAgg(figure).get_renderer()
    for name in SLIDERS:
        slider = viewer.widgets[name]
        for position in (slider.valmin, slider.valmax):
            slider.eventson = False
            slider.set_val(position)
            handle = slider._handle.get_window_extent(renderer)
            for text in (slider.label, slider.valtext):
                assert not handle.overlaps(text.get_window_extent(renderer)), (
                    name,
                    position,
                    text.get_text(),
                )


def test_a_slider_drag_redraws_only_the_image_and_the_slider():
    figure = Figure(figsize=(11, 7))
    canvas = FigureCanvasAgg(figure)
    viewer = Viewer(size=64, figure=figure)
    assert viewer.blitting
    full_draws = []
    canvas.mpl_connect("draw_event", full_draws.append)
    canvas.draw()
    before = np.asarray(canvas.buffer_rgba()).copy()
    image_box = viewer.image_axes.bbox
    blits = []
    canvas.blit = blits.append  # Agg has no screen: record what would be shown
    viewer.widgets["light x"].set_val(-4.0)
    after = np.asarray(canvas.buffer_rgba())
    assert len(full_draws) == 1  # the drag drew no full figure
    assert any(np.allclose(region.bounds, image_box.bounds) for region in blits)
    changed_rows, changed_cols = np.nonzero(np.any(before != after, axis=2))
    height = after.shape[0]
    # Every changed pixel lies in the image or in the moved slider's region.
    slider_box = viewer._slider_region(viewer.widgets["light x"], canvas.get_renderer())
    inside = [
        box.x0 - 1 <= col <= box.x1 + 1 and box.y0 - 1 <= height - row <= box.y1 + 1
        for row, col in zip(changed_rows, changed_cols)
        for box in [image_box if image_box.x0 <= col <= image_box.x1 else slider_box]
    ]
    assert len(changed_rows) > 100 and all(inside)


def test_without_a_display_view_says_so_and_exits_2(tmp_path):
    environment = {
        key: value for key, value in os.environ.items() if key not in ("DISPLAY", "WAYLAND_DISPLAY")
    }
    environment.pop("MPLBACKEND", None)
    result = subprocess.run(
        [sys.executable, "-m", "raster_edu.cli", "view", str(TEAPOT)],
        capture_output=True,
        text=True,
        env=environment,
        timeout=300,
    )
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if "compiling" not in line]
    assert len(lines) == 1 and "no display" in lines[0], result.stderr


def test_the_notebook_viewer_has_the_same_controls():
    pytest.importorskip("ipywidgets")
    from raster_edu.teaching.notebook_viewer import png_bytes
    from raster_edu.teaching.viewer import notebook

    box = notebook({"material": {"color": [0.1, 0.2, 0.9]}}, size=48)
    state, controls = box.state, box.controls
    assert set(controls) == {"mesh", "shading", "model", "output", "colour", *SLIDERS}
    assert controls["colour"].value == "#1a33e6"  # starts at the scene's colour
    shown = box.children[0].children[1]
    first = shown.value
    controls["ks"].value = 0.05
    assert state.scene.material["ks"] == pytest.approx(0.05)
    assert shown.value != first and shown.value == png_bytes(state.image)
    controls["model"].value = "phong"
    (shininess,) = controls["parameter"].children
    assert type(shininess).__name__ == "FloatLogSlider"
    shininess.value = 100.0
    assert state.scene.material["shininess"] == pytest.approx(100.0)
    controls["colour"].value = "#ffffff"
    assert state.scene.material["color"] == pytest.approx([1.0, 1.0, 1.0])


def test_blitted_moves_show_what_a_full_redraw_shows():
    def window(blit: bool) -> np.ndarray:
        figure = Figure(figsize=(11, 7))
        canvas = FigureCanvasAgg(figure)
        viewer = Viewer(TEAPOT, size=96, figure=figure)
        if blit:
            canvas.draw()  # the background is saved; every move below is a blit
        for name, position in (("light x", -4.0), ("light x", 2.5), ("ks", 0.9), ("parameter", 2.0)):
            viewer.widgets[name].set_val(position)
        if not blit:
            canvas.draw()
        return np.asarray(canvas.buffer_rgba()).copy()

    np.testing.assert_array_equal(window(blit=True), window(blit=False))


OBJECTS_SCENE = Path(__file__).parents[1] / "scenes" / "several_objects.toml"


def test_the_object_control_picks_whose_material_the_controls_change():
    figure = Figure(figsize=(11, 7))
    FigureCanvasAgg(figure)
    viewer = Viewer(OBJECTS_SCENE, size=96, figure=figure)
    labels = [text.get_text() for text in viewer.widgets["object"].labels]
    assert labels == [
        "objects[0] (teapot)",
        "objects[1] (icosphere)",
        "objects[2] (cube)",
        "objects[3] (plane)",
    ]
    sphere = render(viewer.scene).object_id == 1
    teapot_before = viewer.scene.objects[0]["material"]
    viewer.widgets["object"].set_active(1)
    # the controls now show the sphere's material: its model and its own ks
    assert viewer.model == "cook-torrance" and viewer.widgets["model"].value_selected == "cook-torrance"
    assert viewer.widgets["ks"].val == pytest.approx(0.9)
    before = viewer.image.copy()
    viewer.widgets["colour"].set_active(list(viewer.color_choices()[0]).index("jade"))
    assert viewer.scene.objects[1]["material"]["color"] == pytest.approx(COLORS["jade"])
    assert viewer.scene.objects[0]["material"] == teapot_before  # the others keep theirs
    changed = np.abs(viewer.image - before).max(axis=2) > 1e-6
    assert (
        changed[sphere].mean() > 0.9 and not changed[~sphere].any()
    )  # only the sphere, and nothing it shadows
    viewer.set_model("blinn-phong")  # the sphere's own model; the teapot still follows render.model
    assert [model for _, model in viewer.scene.object_materials()][:2] == ["blinn-phong", "blinn-phong"]
    assert viewer.scene.objects[1]["own_model"] and "roughness" not in viewer.scene.objects[1]["material"]
    viewer.set_mesh("Cube")  # the chosen object's mesh, its material kept
    assert viewer.scene.objects[1]["mesh"]["primitive"] == "cube"
    assert viewer.scene.objects[1]["material"]["color"] == pytest.approx(COLORS["jade"])
    assert viewer.title().startswith("objects[1] (cube): phong shading, blinn-phong model")


def test_the_notebook_viewer_has_the_object_control_too():
    pytest.importorskip("ipywidgets")
    from raster_edu.teaching.viewer import notebook

    box = notebook(OBJECTS_SCENE, size=48)
    controls = box.controls
    controls["object"].value = "objects[2] (cube)"
    assert controls["model"].value == "oren-nayar" and controls["kd"].value == pytest.approx(0.9)
    controls["kd"].value = 0.3
    assert box.state.scene.objects[2]["material"]["kd"] == pytest.approx(0.3)
    assert box.state.scene.objects[3]["material"]["kd"] == pytest.approx(0.8)
