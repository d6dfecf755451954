"""An interactive viewer: matplotlib widgets around one rendered image.

:class:`Viewer` holds the scene and one callback method per widget (``set_mesh``,
``set_shading``, ``set_output``, ``set_model``, ``set_color``, ``set_value``); each callback
changes the scene and re-renders. The callbacks are ordinary methods, so tests (and notebooks)
drive them directly under the Agg backend; :func:`open_viewer` puts the same viewer in a window.
At 256 × 256 a re-render takes a few tens of milliseconds once the kernels are compiled.

Every output choice is one of the renderer's own views, ``render(scene, output=...)``
(:mod:`raster_edu.shade.views`). The ``parameter`` slider moves the chosen model's own parameter
(:data:`MODEL_PARAMETER`); switching models drops the parameters the new model does not read
and carries the highlight's width across (:func:`raster_edu.teaching.matching.switch_model`): Phong
n = 32 becomes the Blinn-Phong exponent or the Cook-Torrance roughness whose highlight is as wide.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.widgets import RadioButtons, Slider

from raster_edu.render import render
from raster_edu.scene.schema import Scene, load_scene
from raster_edu.shade.reflection import MODELS
from raster_edu.teaching.matching import switch_model
from raster_edu.teaching.plotting import COMPONENTS

MESHES = {
    "Knot": {"primitive": "torus_knot"},
    "Cube": {"primitive": "cube", "size": 1.2, "rotate_deg": [25.0, 35.0, 0.0]},
    "Plane": {"primitive": "plane", "subdivisions": 8, "rotate_deg": [-60.0, 0.0, 0.0]},
    "Sphere": {"primitive": "icosphere", "subdivisions": 3},
    "Hose": {"primitive": "hose"},
    "Teapot": {"primitive": "teapot", "subdivisions": 6, "scale": 0.45, "translate": [0.0, -0.3, 0.0]},
}
SHADINGS = ("flat", "gouraud", "phong")
# Radio label → render output (raster_edu.shade.views).
OUTPUTS = {"colour": "color", "normals": "normals", **{name: name for name in COMPONENTS}}
COLORS = {
    "clay": [0.8, 0.3, 0.2],
    "jade": [0.2, 0.65, 0.4],
    "gold": [0.85, 0.65, 0.15],
    "slate": [0.35, 0.4, 0.55],
    "chalk": [0.9, 0.9, 0.88],
}
# slider name → (scene key, lowest, highest)
SLIDERS = {
    "ka": ("material.ka", 0.0, 1.0),
    "kd": ("material.kd", 0.0, 1.0),
    "ks": ("material.ks", 0.0, 1.0),
    "parameter": ("the model's parameter", 0.0, 1.0),  # range and key: MODEL_PARAMETER
    "light x": (0, -5.0, 5.0),
    "light y": (1, -5.0, 5.0),
    "light z": (2, -5.0, 5.0),
}

# The material key the "parameter" slider moves for each model, and its range.
MODEL_PARAMETER = {
    "lambert": None,
    "phong": ("shininess", 1.0, 256.0),
    "blinn-phong": ("shininess", 1.0, 1024.0),
    "phong-normalized": ("shininess", 1.0, 256.0),
    "blinn-phong-normalized": ("shininess", 1.0, 1024.0),
    "gaussian": ("m", 0.02, 1.0),
    "cook-torrance": ("roughness", 0.02, 1.0),
    "oren-nayar": ("sigma", 0.0, 1.5),
    "ward": ("alpha_x", 0.02, 1.0),
    "lafortune": None,  # its lobes are a list: no one number to slide
    "torrance-sparrow": ("roughness", 0.02, 1.0),
}


def normals_image(scene: Scene) -> np.ndarray:
    """``(H, W, 3)`` image of the unit normal Phong shading uses at each pixel, mapped from
    [−1, 1] to [0, 1] (x → red, y → green, z → blue); background black. It is the renderer's
    ``normals`` output view (:mod:`raster_edu.shade.views`) in Phong shading."""
    scene = load_scene(scene).with_values({"render.shading": "phong", "image.background": [0.0, 0.0, 0.0]})
    return render(scene, output="normals").color.astype(np.float64)


class Viewer:
    """The viewer's state, its widgets and their callbacks.

    scene : the scene being shown (a TOML path, dict or Scene; default: a lit sphere)
    size : image side in pixels
    figure : a Figure to draw into (default: a new one, not attached to any window)
    """

    def __init__(self, scene=None, size: int = 256, figure: Figure | None = None):
        base = load_scene(scene if scene is not None else {})
        self.scene = base.with_values({"image.width": size, "image.height": size})
        self.scene = self._ensure_light(self.scene)
        self.scene_mesh = dict(self.scene.mesh)
        self.output = "colour"
        self.figure = figure if figure is not None else Figure(figsize=(10, 6.5))
        self.image = self.render()
        self._build()

    @staticmethod
    def _ensure_light(scene: Scene) -> Scene:
        """The light sliders move the first non-ambient light; add a point light if there is none."""
        if any(light["type"] != "ambient" for light in scene.lights):
            return scene
        return scene.with_values({"lights": scene.lights + [{"type": "point", "position": [2.0, 2.0, 3.0]}]})

    @property
    def light_index(self) -> int:
        return next(i for i, light in enumerate(self.scene.lights) if light["type"] != "ambient")

    def light_position(self) -> list:
        """Where the moving light is: a point light's position, or −direction of a directional one."""
        light = self.scene.lights[self.light_index]
        if light["type"] == "directional":
            return [-c for c in light["direction"]]
        return list(light["position"])

    def render(self) -> np.ndarray:
        """The current output as an ``(H, W, 3)`` image: the renderer's own output view."""
        return render(self.scene, output=OUTPUTS[self.output]).color

    # --- callbacks: each changes the scene, then redraws ---------------------------------

    def set_mesh(self, label: str) -> None:
        if label == "scene":
            mesh = self.scene_mesh
        elif label in MESHES:
            mesh = MESHES[label]
        else:
            raise ValueError(f"viewer mesh: {label!r} is not one of scene, {', '.join(MESHES)}")
        self._update({"mesh": dict(mesh)})

    def set_shading(self, label: str) -> None:
        self._update({"render.shading": label})

    def set_model(self, label: str) -> None:
        """Switch the reflection model, keeping the highlight as wide as it was where both the old
        and the new model have one (:func:`raster_edu.teaching.matching.switch_model`), within the
        slider's range."""
        if label not in MODELS:
            raise ValueError(f"viewer model: {label!r} is not one of {', '.join(MODELS)}")
        self.scene, match = switch_model(self.scene, label)
        moved = MODEL_PARAMETER[label]
        if match is not None and not moved[1] <= match.value <= moved[2]:
            self.scene = self.scene.with_values(
                {f"material.{moved[0]}": min(max(match.value, moved[1]), moved[2])}
            )
        self._update({})
        self._show_parameter()

    def set_output(self, label: str) -> None:
        if label not in OUTPUTS:
            raise ValueError(f"viewer output: {label!r} is not one of {', '.join(OUTPUTS)}")
        self.output = label
        self._update({})

    def set_color(self, label: str) -> None:
        if label not in COLORS:
            raise ValueError(f"viewer colour: {label!r} is not one of {', '.join(COLORS)}")
        self._update({"material.color": COLORS[label]})

    def set_value(self, name: str, value: float) -> None:
        """A slider moved: ``name`` is a key of :data:`SLIDERS`."""
        if name not in SLIDERS:
            raise ValueError(f"viewer slider: {name!r} is not one of {', '.join(SLIDERS)}")
        if name == "parameter":
            moved = MODEL_PARAMETER[self.scene.render["model"]]
            if moved is not None:  # Lambert has no parameter: the slider is idle
                self._update({f"material.{moved[0]}": float(value)})
            return
        key = SLIDERS[name][0]
        if isinstance(key, str):
            self._update({key: float(value)})
            return
        position = self.light_position()
        position[key] = float(value)
        light = self.scene.lights[self.light_index]
        if light["type"] == "directional":
            if not any(position):
                return  # a directional light needs a direction; keep the last one
            self._update({f"lights.{self.light_index}.direction": [-c for c in position]})
        else:
            self._update({f"lights.{self.light_index}.position": position})

    def _update(self, changes: dict) -> None:
        if changes:
            self.scene = self.scene.with_values(changes)
        self.image = self.render()
        if hasattr(self, "shown"):
            self.shown.set_data(self.image)
            self.image_axes.set_title(self._title())
            self.figure.canvas.draw_idle()

    def _title(self) -> str:
        r = self.scene.render
        return f"{r['shading']} shading, {r['model']} model, {self.output}"

    # --- layout --------------------------------------------------------------------------

    def _build(self) -> None:
        fig = self.figure
        self.image_axes = fig.add_axes((0.02, 0.08, 0.5, 0.86))
        self.image_axes.set_axis_off()
        self.shown = self.image_axes.imshow(self.image, interpolation="nearest")
        self.image_axes.set_title(self._title())
        self.widgets: dict = {}
        r = self.scene.render
        radios = [
            ("mesh", ["scene", *MESHES], "scene", self.set_mesh, (0.54, 0.62, 0.12, 0.32)),
            ("shading", list(SHADINGS), r["shading"], self.set_shading, (0.54, 0.45, 0.12, 0.13)),
            ("model", list(MODELS), r["model"], self.set_model, (0.67, 0.45, 0.18, 0.49)),
            ("output", list(OUTPUTS), "colour", self.set_output, (0.86, 0.7, 0.13, 0.24)),
            ("colour", list(COLORS), None, self.set_color, (0.86, 0.45, 0.13, 0.21)),
        ]
        for name, labels, active, callback, rect in radios:
            ax = fig.add_axes(rect)
            ax.set_title(name, fontsize="small")
            buttons = RadioButtons(ax, labels, active=labels.index(active) if active in labels else 0)
            for text in buttons.labels:
                text.set_fontsize("small")
            buttons.on_clicked(callback)
            self.widgets[name] = buttons
        values = {name: self._slider_value(name) for name in SLIDERS}
        for k, (name, (_, low, high)) in enumerate(SLIDERS.items()):
            ax = fig.add_axes((0.62, 0.38 - 0.045 * k, 0.3, 0.03))
            slider = Slider(ax, name, low, high, valinit=min(max(values[name], low), high))
            slider.on_changed(lambda value, name=name: self.set_value(name, value))
            self.widgets[name] = slider
        self._show_parameter()

    def _show_parameter(self) -> None:
        """Give the parameter slider the current model's key, range and value (no re-render)."""
        slider = self.widgets.get("parameter")
        if slider is None:
            return
        moved = MODEL_PARAMETER[self.scene.render["model"]]
        key, low, high = moved if moved is not None else ("(no parameter)", 0.0, 1.0)
        slider.label.set_text(key)
        slider.valmin, slider.valmax = low, high
        slider.ax.set_xlim(low, high)
        slider.eventson = False  # the scene already holds this value
        slider.set_val(min(max(self._slider_value("parameter"), low), high))
        slider.eventson = True

    def _slider_value(self, name: str) -> float:
        if name == "parameter":
            moved = MODEL_PARAMETER[self.scene.render["model"]]
            return float(self.scene.material[moved[0]]) if moved is not None else 0.0
        key = SLIDERS[name][0]
        if isinstance(key, str):
            section, _, field = key.partition(".")
            return float(getattr(self.scene, section)[field])
        return float(self.light_position()[key])


def open_viewer(scene=None, size: int = 256) -> Viewer:
    """Open the viewer in a matplotlib window (blocks until the window is closed)."""
    from matplotlib import pyplot

    figure = pyplot.figure(figsize=(11, 7))
    figure.canvas.manager.set_window_title("raster-edu viewer")
    viewer = Viewer(scene, size=size, figure=figure)
    pyplot.show()
    return viewer
