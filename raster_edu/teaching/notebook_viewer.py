"""The viewer in Jupyter: :class:`~raster_edu.teaching.viewer.ViewerState` behind ipywidgets.

The same controls as the window (:class:`~raster_edu.teaching.viewer.Viewer`): mesh, shading,
model, output, colour (a colour picker that starts at the scene's colour), sliders for ka, kd,
ks, the model's parameter (a logarithmic slider for a shininess) and the light's position. The
image is a PNG in an ``ipywidgets.Image``, shown twice its size; the browser enlarges it smoothly.
Use it through :func:`raster_edu.teaching.viewer.notebook`.
"""

from __future__ import annotations

import io

import ipywidgets as widgets
import numpy as np
from PIL import Image

from raster_edu.core.images import to_uint8
from raster_edu.shade.reflection import MODELS
from raster_edu.teaching.viewer import LOG_PARAMETERS, MESHES, OUTPUTS, SHADINGS, SLIDERS, ViewerState

DISPLAY_SCALE = 2


def png_bytes(image) -> bytes:
    """An ``(H, W, 3)`` float image in [0, 1] as PNG bytes."""
    buffer = io.BytesIO()
    Image.fromarray(to_uint8(image)).save(buffer, format="PNG")
    return buffer.getvalue()


def hex_color(rgb) -> str:
    """``[0.8, 0.3, 0.2]`` → ``"#cc4d33"`` (channels above 1 clipped)."""
    return "#" + "".join(f"{round(min(max(c, 0.0), 1.0) * 255):02x}" for c in rgb)


def rgb_color(text: str) -> list[float]:
    """``"#cc4d33"`` → ``[0.8, 0.302, 0.2]``."""
    return [int(text[i : i + 2], 16) / 255.0 for i in (1, 3, 5)]


def parameter_slider(state: ViewerState) -> widgets.Widget:
    """The slider for the current model's parameter: logarithmic for a shininess."""
    moved = state.parameter()
    if moved is None:
        return widgets.FloatSlider(
            description="(no parameter)", disabled=True, style={"description_width": "initial"}
        )
    key, low, high = moved
    value = min(max(state.slider_value("parameter"), low), high)
    if key in LOG_PARAMETERS:
        return widgets.FloatLogSlider(
            value=value, base=10, min=np.log10(low), max=np.log10(high), step=0.01, description=key
        )
    return widgets.FloatSlider(value=value, min=low, max=high, step=(high - low) / 200, description=key)


def notebook_viewer(state: ViewerState) -> widgets.Widget:
    """The widgets around ``state``; each control calls the state's method, then shows the new image."""
    height, width = state.image.shape[:2]
    image = widgets.Image(value=png_bytes(state.image), format="png", width=width * DISPLAY_SCALE)
    title = widgets.Label(state.title())

    def show() -> None:
        image.value = png_bytes(state.image)
        title.value = state.title()

    def control(widget: widgets.Widget, method) -> widgets.Widget:
        def changed(change) -> None:
            method(change["new"])
            show()

        widget.observe(changed, names="value")
        return widget

    r = state.scene.render
    picker = widgets.ColorPicker(value=hex_color(state.scene_color), description="colour", concise=False)
    choices = [
        control(
            widgets.Dropdown(options=["scene", *MESHES], value="scene", description="mesh"), state.set_mesh
        ),
        control(
            widgets.ToggleButtons(options=list(SHADINGS), value=r["shading"], description="shading"),
            state.set_shading,
        ),
        control(
            widgets.Dropdown(options=list(OUTPUTS), value="colour", description="output"), state.set_output
        ),
        control(picker, lambda text: state.set_color(rgb_color(text))),
    ]
    sliders = {}
    for name, (_, low, high) in SLIDERS.items():
        if name == "parameter":
            continue
        value = min(max(state.slider_value(name), low), high)
        slider = widgets.FloatSlider(
            value=value, min=low, max=high, step=(high - low) / 200, description=name
        )
        sliders[name] = control(slider, lambda value, name=name: state.set_value(name, value))
    parameter_box = widgets.VBox()

    def attach_parameter() -> None:
        slider = parameter_slider(state)
        if state.parameter() is not None:
            control(slider, lambda value: state.set_value("parameter", value))
        parameter_box.children = [slider]

    def model_changed(model: str) -> None:
        state.set_model(model)
        attach_parameter()

    model = control(
        widgets.Dropdown(options=list(MODELS), value=state.model, description="model"), model_changed
    )
    attach_parameter()
    objects = []  # a scene of objects: which one the material controls change

    def object_changed(label: str) -> None:
        state.set_object(label)
        model.value = state.model  # the same model again sets nothing new
        picker.value = hex_color(state.material["color"])
        for name in ("ka", "kd", "ks"):
            sliders[name].value = state.slider_value(name)
        attach_parameter()

    if state.object_choices():
        labels = state.object_choices()
        objects.append(
            control(widgets.Dropdown(options=labels, value=labels[0], description="object"), object_changed)
        )
    controls = widgets.VBox(
        [
            *objects,
            *choices[:2],
            model,
            *choices[2:],
            *list(sliders.values())[:3],
            parameter_box,
            *list(sliders.values())[3:],
        ]
    )
    box = widgets.HBox([widgets.VBox([title, image]), controls])
    box.state = state
    box.controls = {
        "mesh": choices[0],
        "shading": choices[1],
        "model": model,
        "output": choices[2],
        "colour": picker,
        **sliders,
        "parameter": parameter_box,
        **({"object": objects[0]} if objects else {}),
    }
    return box
