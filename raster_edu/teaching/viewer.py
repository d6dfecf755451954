"""An interactive viewer: one rendered image and the controls that change its scene.

:class:`ViewerState` holds the scene and one method per control (``set_mesh``, ``set_shading``,
``set_output``, ``set_model``, ``set_color``, ``set_value``); each changes the scene and re-renders.
Two front ends drive it: :class:`Viewer` lays matplotlib widgets around the image (a window, from
:func:`open_viewer`), and :func:`notebook` shows ipywidgets in Jupyter. Tests drive the same
methods headless.

Every output choice is one of the renderer's own views, ``render(scene, output=...)``
(:mod:`raster_edu.shade.views`). The ``parameter`` slider moves the chosen model's own parameter
(:data:`MODEL_PARAMETER`), on a logarithmic scale for a shininess exponent (1 to 1024: each
doubling narrows the highlight as much); switching models drops the parameters the new model does
not read and carries the highlight's width across (:func:`raster_edu.teaching.matching.switch_model`).

In a scene of ``[[objects]]`` the ``object`` control picks the object that the mesh, model,
colour and material controls change (``set_object``); the others keep theirs.

The window keeps up with a dragged slider by redrawing only what moved (blitting): the image and
the slider are *animated* artists, left out of a full redraw and drawn onto a saved copy of the
rest of the figure. A full redraw of the twelve widget panels takes well over 100 ms; the blit
costs the render plus a few milliseconds (``benchmarks/bench_viewer.py`` measures both).
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np
from matplotlib.figure import Figure
from matplotlib.transforms import Bbox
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
# Parameters whose slider moves their logarithm: an exponent's effect is multiplicative.
LOG_PARAMETERS = ("shininess",)


def normals_image(scene: Scene) -> np.ndarray:
    """``(H, W, 3)`` image of the unit normal Phong shading uses at each pixel, mapped from
    [−1, 1] to [0, 1] (x → red, y → green, z → blue); background black. It is the renderer's
    ``normals`` output view (:mod:`raster_edu.shade.views`) in Phong shading."""
    scene = load_scene(scene).with_values({"render.shading": "phong", "image.background": [0.0, 0.0, 0.0]})
    return render(scene, output="normals").color.astype(np.float64)


def viewer_size(scene: Scene, size) -> tuple[int, int]:
    """``(width, height)`` to render at: ``size`` as the longer side with the scene's aspect
    ratio kept, or an explicit ``(width, height)``."""
    if isinstance(size, (tuple, list)):
        width, height = (int(side) for side in size)
    else:
        width, height = scene.size
        scale = int(size) / max(width, height)
        width, height = max(1, round(width * scale)), max(1, round(height * scale))
    if width < 1 or height < 1:
        raise ValueError(f"viewer size: {size!r} must be at least one pixel each way")
    return width, height


class ViewerState:
    """The viewer's scene and what each control does to it; no drawing.

    Parameters
    ----------
    scene : str, os.PathLike, dict or Scene, optional
        The scene shown (default: a lit sphere).
    size : int or (int, int), default 256
        The longer side of the image in pixels (the scene's aspect ratio is kept), or an explicit
        ``(width, height)``.

    Attributes
    ----------
    scene : Scene
        The scene as the controls have left it.
    image : (H, W, 3) float32 ndarray
        The current render of ``output``.
    """

    def __init__(self, scene=None, size=256):
        base = load_scene(scene if scene is not None else {})
        width, height = viewer_size(base, size)
        self.scene = self._ensure_light(base.with_values({"image.width": width, "image.height": height}))
        self.selected = 0  # the object the material controls change (see set_object)
        self._original = self.scene  # the "scene" choices of the mesh and colour controls
        self.output = "colour"
        self.image = self.render()

    @property
    def scene_mesh(self) -> dict:
        """The selected object's mesh table as the scene gave it."""
        return dict(self._original.placements()[self.selected][0])

    @property
    def scene_color(self) -> list:
        """The selected object's colour as the scene gave it."""
        return list(self._original.object_materials()[self.selected][0]["color"])

    @property
    def material(self) -> dict:
        """The selected object's material (the ``[material]`` of a one-object scene)."""
        return self.scene.object_materials()[self.selected][0]

    @property
    def model(self) -> str:
        """The selected object's reflection model (``render.model`` in a one-object scene)."""
        return self.scene.object_materials()[self.selected][1]

    def object_choices(self) -> list[str]:
        """The labels of the ``object`` control: one per ``[[objects]]`` table (none otherwise)."""
        return [self.scene.object_label(i) for i in range(len(self.scene.objects))]

    def _material_key(self, key: str) -> str:
        """The dotted scene key of the selected object's material ``key``."""
        return f"objects.{self.selected}.material.{key}" if self.scene.objects else f"material.{key}"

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
        """The current output as an ``(H, W, 3)`` float32 image: the renderer's own output view."""
        return render(self.scene, output=OUTPUTS[self.output]).color

    def color_choices(self) -> tuple[list[str], str]:
        """The colour labels and the one the scene starts at: ``"scene"`` is added first when the
        scene's colour is none of :data:`COLORS`."""
        for label, rgb in COLORS.items():
            if np.allclose(rgb, self.scene_color):
                return list(COLORS), label
        return ["scene", *COLORS], "scene"

    def parameter(self) -> tuple[str, float, float] | None:
        """``(key, lowest, highest)`` the parameter slider moves for the current model, or None."""
        return MODEL_PARAMETER[self.model]

    # --- what the controls do: each changes the scene, then re-renders ------------------

    def set_object(self, label: str) -> None:
        """Pick the object (a label of :meth:`object_choices`) the material controls change."""
        choices = self.object_choices()
        if label not in choices:
            raise ValueError(f"viewer object: {label!r} is not one of {', '.join(choices) or '(no objects)'}")
        self.selected = choices.index(label)

    def set_mesh(self, label: str) -> None:
        """The selected object's mesh: the scene's own, or one of :data:`MESHES`."""
        if label == "scene":
            mesh = self.scene_mesh
        elif label in MESHES:
            mesh = MESHES[label]
        else:
            raise ValueError(f"viewer mesh: {label!r} is not one of scene, {', '.join(MESHES)}")
        if not self.scene.objects:
            self._update({"mesh": dict(mesh)})
            return
        data = self.scene.as_dict()  # another object's table in place of the selected one's
        data["objects"][self.selected] = {**mesh, "material": data["objects"][self.selected]["material"]}
        self.scene = load_scene(data, base_dir=self.scene.base_dir)
        self._update({})

    def set_shading(self, label: str) -> None:
        self._update({"render.shading": label})

    def set_model(self, label: str) -> None:
        """Switch the reflection model, keeping the highlight as wide as it was where both the old
        and the new model have one (:func:`raster_edu.teaching.matching.switch_model`), within the
        slider's range."""
        if label not in MODELS:
            raise ValueError(f"viewer model: {label!r} is not one of {', '.join(MODELS)}")
        self.scene, match = switch_model(
            self.scene, label, index=self.selected if self.scene.objects else None
        )
        moved = MODEL_PARAMETER[label]
        if match is not None and not moved[1] <= match.value <= moved[2]:
            self.scene = self.scene.with_values(
                {self._material_key(moved[0]): min(max(match.value, moved[1]), moved[2])}
            )
        self._update({})

    def set_output(self, label: str) -> None:
        if label not in OUTPUTS:
            raise ValueError(f"viewer output: {label!r} is not one of {', '.join(OUTPUTS)}")
        self.output = label
        self._update({})

    def set_color(self, label) -> None:
        """A label of :data:`COLORS`, ``"scene"`` (the scene's own colour) or an RGB triple."""
        if isinstance(label, str):
            named = {"scene": self.scene_color, **COLORS}
            if label not in named:
                raise ValueError(f"viewer colour: {label!r} is not one of {', '.join(named)}")
            label = named[label]
        self._update({self._material_key("color"): [float(c) for c in label]})

    def set_value(self, name: str, value: float) -> None:
        """A slider moved: ``name`` is a key of :data:`SLIDERS`, ``value`` the scene value (the
        shininess itself, not its logarithm)."""
        if name not in SLIDERS:
            raise ValueError(f"viewer slider: {name!r} is not one of {', '.join(SLIDERS)}")
        if name == "parameter":
            moved = self.parameter()
            if moved is not None:  # Lambert has no parameter: the slider is idle
                self._update({self._material_key(moved[0]): float(value)})
            return
        key = SLIDERS[name][0]
        if isinstance(key, str):  # a material key
            self._update({self._material_key(key.partition(".")[2]): float(value)})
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

    def slider_value(self, name: str) -> float:
        """The scene value a slider stands at (for ``parameter``, the model's parameter or 0)."""
        if name == "parameter":
            moved = self.parameter()
            return float(self.material[moved[0]]) if moved is not None else 0.0
        key = SLIDERS[name][0]
        if isinstance(key, str):  # a material key
            return float(self.material[key.partition(".")[2]])
        return float(self.light_position()[key])

    def _update(self, changes: dict) -> None:
        if changes:
            self.scene = self.scene.with_values(changes)
        self.image = self.render()

    def title(self) -> str:
        r = self.scene.render
        shown = f"{self.object_choices()[self.selected]}: " if self.scene.objects else ""
        return f"{shown}{r['shading']} shading, {self.model} model, {self.output}"


class Viewer(ViewerState):
    """The viewer as matplotlib widgets: the image on the left, the controls on the right.

    Parameters
    ----------
    scene, size
        As for :class:`ViewerState`.
    figure : matplotlib.figure.Figure, optional
        The figure to draw into (default: a new one, attached to no window). On a canvas that
        can blit (every GUI backend, and Agg), a slider move redraws only the image and the slider.

    Attributes
    ----------
    widgets : dict
        Each control by name: :class:`~matplotlib.widgets.RadioButtons` for ``mesh``, ``shading``,
        ``model``, ``output``, ``colour``; a :class:`~matplotlib.widgets.Slider` per :data:`SLIDERS`
        key. The ``parameter`` slider stands at log10 of a shininess.
    """

    def __init__(self, scene=None, size=256, figure: Figure | None = None):
        super().__init__(scene, size)
        self.figure = figure if figure is not None else Figure(figsize=(11, 7))
        self._background = None
        self._build()

    @property
    def blitting(self) -> bool:
        return self.figure.canvas.supports_blit

    # --- matplotlib widget callbacks -----------------------------------------------------

    def set_model(self, label: str) -> None:
        super().set_model(label)
        self._show_parameter()
        self._redraw_all()

    def set_object(self, label: str) -> None:
        """Another object's material on the controls (moving them changes nothing yet)."""
        super().set_object(label)
        model = self.widgets["model"]
        model.eventson = False
        model.set_active(list(MODELS).index(self.model))
        model.eventson = True
        for name in ("ka", "kd", "ks"):
            slider = self.widgets[name]
            slider.eventson = False
            slider.set_val(self.slider_value(name))
            slider.eventson = True
        self._show_parameter()
        self._redraw_all()

    def _radio(self, method):
        """A radio callback: change the scene, then one full redraw (a click, not a drag)."""

        def changed(label: str) -> None:
            method(label)
            self._redraw_all()

        return changed

    def _slider_moved(self, name: str, position: float) -> None:
        slider = self.widgets[name]
        if name == "parameter":
            value = self._from_position(position)
            slider.valtext.set_text(f"{value:.3g}")
        else:
            value = position
        self.set_value(name, value)
        self.shown.set_data(self.image)
        self._blit(slider)

    def _is_log(self) -> bool:
        moved = self.parameter()
        return moved is not None and moved[0] in LOG_PARAMETERS

    def _from_position(self, position: float) -> float:
        return 10.0**position if self._is_log() else position

    def _to_position(self, value: float) -> float:
        return math.log10(value) if self._is_log() else value

    # --- drawing -------------------------------------------------------------------------

    def _animated(self) -> list:
        """The artists a slider move changes: the image, and each slider's bar, handle and value."""
        moving = [self.shown]
        for name in SLIDERS:
            slider = self.widgets[name]
            moving += [slider.poly, slider._handle, slider.valtext]
        return moving

    def _on_draw(self, _event) -> None:
        """After a full redraw: keep a copy of the figure without the animated artists, then draw them."""
        self._background = self.figure.canvas.copy_from_bbox(self.figure.bbox)
        for artist in self._animated():
            self.figure.draw_artist(artist)

    def _blit(self, slider: Slider) -> None:
        """Redraw only the image and ``slider`` on the saved background, and show just those regions."""
        canvas = self.figure.canvas
        if not self.blitting or self._background is None:
            canvas.draw_idle()
            return
        # Only the two regions that change are restored and redrawn: the other sliders keep
        # what the buffer already shows.
        regions = [self.image_axes.bbox, self._slider_region(slider, canvas.get_renderer())]
        height = self.figure.bbox.height
        for region in regions:
            # Agg keeps a saved region in rows from the top; the background is the whole figure,
            # so its corner is (0, 0).
            x0, y0, x1, y1 = region.extents
            canvas.restore_region(self._background, bbox=(x0, height - y1, x1, height - y0), xy=(0, 0))
        for artist in (self.shown, slider.poly, slider._handle, slider.valtext):
            self.figure.draw_artist(artist)
        for region in regions:
            canvas.blit(region)

    @staticmethod
    def _slider_region(slider: Slider, renderer) -> Bbox:
        """The slider's axes, its handle (which overhangs the ends) and its value text."""
        return Bbox.union(
            [
                slider.ax.bbox,
                slider.valtext.get_window_extent(renderer),
                slider._handle.get_window_extent(renderer),
            ]
        ).expanded(1.05, 1.2)

    def _redraw_all(self) -> None:
        self.shown.set_data(self.image)
        self.image_axes.set_title(self.title())
        self.figure.canvas.draw_idle()

    # --- layout --------------------------------------------------------------------------

    def _build(self) -> None:
        fig = self.figure
        # A scene of objects: the object control under a smaller image.
        objects = self.object_choices()
        self.image_axes = fig.add_axes((0.02, 0.22, 0.5, 0.72) if objects else (0.02, 0.04, 0.5, 0.9))
        self.image_axes.set_axis_off()
        # Bilinear: the image is enlarged smoothly to the axes, its aspect ratio kept.
        self.shown = self.image_axes.imshow(self.image, interpolation="bilinear")
        self.image_axes.set_title(self.title())
        self.widgets: dict = {}
        r = self.scene.render
        colours, colour = self.color_choices()
        radios = [
            ("mesh", ["scene", *MESHES], "scene", self.set_mesh, (0.55, 0.62, 0.12, 0.32)),
            ("shading", list(SHADINGS), r["shading"], self.set_shading, (0.55, 0.45, 0.12, 0.13)),
            ("model", list(MODELS), self.model, self.set_model, (0.68, 0.45, 0.18, 0.49)),
            ("output", list(OUTPUTS), "colour", self.set_output, (0.87, 0.70, 0.12, 0.24)),
            ("colour", colours, colour, self.set_color, (0.87, 0.42, 0.12, 0.24)),
        ]
        if objects:
            radios.append(("object", objects, objects[0], self.set_object, (0.02, 0.02, 0.3, 0.16)))
        for name, labels, active, callback, rect in radios:
            ax = fig.add_axes(rect)
            ax.set_title(name, fontsize="small")
            buttons = RadioButtons(ax, labels, active=labels.index(active) if active in labels else 0)
            for text in buttons.labels:
                text.set_fontsize("small")
            buttons.on_clicked(callback if name in ("model", "object") else self._radio(callback))
            self.widgets[name] = buttons
        for k, (name, (_, low, high)) in enumerate(SLIDERS.items()):
            ax = fig.add_axes((0.66, 0.34 - 0.045 * k, 0.25, 0.03))
            value = min(max(self.slider_value(name), low), high)
            slider = Slider(ax, name, low, high, valinit=value, initcolor="none")
            # The handle overhangs the bar's ends by its radius: keep both texts clear of it.
            slider.label.set_position((-0.05, 0.5))
            slider.valtext.set_position((1.05, 0.5))
            slider.drawon = False  # this viewer blits the slider itself
            slider.on_changed(lambda position, name=name: self._slider_moved(name, position))
            self.widgets[name] = slider
        if self.blitting:
            for artist in self._animated():
                artist.set_animated(True)
            fig.canvas.mpl_connect("draw_event", self._on_draw)
        self._show_parameter()

    def _show_parameter(self) -> None:
        """Give the parameter slider the current model's key, range (log10 for a shininess) and value."""
        slider = self.widgets["parameter"]
        moved = self.parameter()
        key, low, high = moved if moved is not None else ("(no parameter)", 0.0, 1.0)
        slider.label.set_text(key)
        slider.valmin, slider.valmax = self._to_position(low), self._to_position(high)
        slider.ax.set_xlim(slider.valmin, slider.valmax)
        slider.eventson = False  # the scene already holds this value
        value = min(max(self.slider_value("parameter"), low), high)
        slider.set_val(self._to_position(value))
        slider.eventson = True
        slider.valtext.set_text(f"{value:.3g}")


def has_display() -> bool:
    """Whether a window can be opened: on Linux and the BSDs an X11 or Wayland display is named."""
    if sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd")):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def open_viewer(scene=None, size=256) -> Viewer:
    """Open the viewer in a matplotlib window and block until it is closed.

    Parameters
    ----------
    scene : str, os.PathLike, dict or Scene, optional
        The scene to show (default: a lit sphere).
    size : int or (int, int), default 256
        The image's longer side in pixels, or ``(width, height)``.

    Returns
    -------
    Viewer
        The viewer, as it was when the window closed.

    Raises
    ------
    ValueError
        If there is no display to open a window on (the command line prints it in one line and
        exits with code 2).
    """
    from matplotlib import pyplot

    if not has_display():
        raise ValueError(
            "view: no display to open a window on (DISPLAY is not set); in Jupyter use "
            "raster_edu.teaching.viewer.notebook(scene)"
        )
    figure = pyplot.figure(figsize=(11, 7))
    if type(figure.canvas).required_interactive_framework is None:
        pyplot.close(figure)
        raise ValueError(f"view: matplotlib's backend {pyplot.get_backend()!r} cannot open a window")
    figure.canvas.manager.set_window_title("raster-edu viewer")
    viewer = Viewer(scene, size=size, figure=figure)
    pyplot.show()
    return viewer


def notebook(scene=None, size=256):
    """The viewer in Jupyter: the image and the same controls as ipywidgets.

    Needs the ``notebook`` extra (``pip install -e ".[notebook]"``).

    Parameters
    ----------
    scene : str, os.PathLike, dict or Scene, optional
        The scene to show (default: a lit sphere).
    size : int or (int, int), default 256
        The image's longer side in pixels, or ``(width, height)``.

    Returns
    -------
    ipywidgets.Widget
        The viewer; a notebook shows it when it ends a cell. Its ``state`` attribute is the
        :class:`ViewerState` the controls drive.
    """
    from raster_edu.teaching.notebook_viewer import notebook_viewer

    return notebook_viewer(ViewerState(scene, size))
