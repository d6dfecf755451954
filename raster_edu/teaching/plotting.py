"""Figures with matplotlib — the one module of the package that imports it (with the viewer).

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot's global state,
so it works under the Agg backend and in scripts. Jupyter draws a Figure only through pyplot's
inline backend, so when this module is imported inside a notebook kernel it teaches IPython to
show any Figure as a PNG (:func:`register_notebook_display`); a cell ending in a Figure then
shows it, and :func:`show_in_notebook` shows one from the middle of a cell.
The images come from :func:`raster_edu.render`; the curves from the reflection models
themselves (:func:`raster_edu.shade.reflection.reflection_factors`), never from a copy of an equation.
"""

from __future__ import annotations

import io
import os
import sys
import textwrap

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from tqdm.auto import tqdm

from raster_edu.core.errors import SceneError
from raster_edu.core.images import atomic_path
from raster_edu.raster import clipping
from raster_edu.raster.edges import SUBPIXEL, window_coordinates
from raster_edu.raster.rasterize import classify, rasterize
from raster_edu.render import Frame, apply_overrides, render, scene_lighting, transform_mesh
from raster_edu.scene.budget import check_kept_frames
from raster_edu.scene.schema import load_scene
from raster_edu.scene.validation import as_int
from raster_edu.shade.lighting import M_KD, M_KS, M_PARAMS
from raster_edu.shade.reflection import MODELS, reflection_factors
from raster_edu.teaching.energy import directional_albedo
from raster_edu.teaching.matching import LOBES, model_lobe, switch_model

DEFAULT_VALUES = {
    "shading": ["flat", "gouraud", "phong"],
    # One of each family: diffuse only, the empirical lobes, a microfacet model, rough diffuse.
    "model": ["lambert", "phong", "blinn-phong", "gaussian", "cook-torrance", "oren-nayar"],
}
LUMINANCE = np.array([0.2126, 0.7152, 0.0722])
# The terms of the lighting equation, each a render output of its own (raster_edu.shade.views).
COMPONENTS = ("ambient", "diffuse", "specular")


def _key(vary: str) -> str:
    """A bare render key (``"shading"``) is ``render.shading``; dotted keys stay as they are."""
    return vary if "." in vary else f"render.{vary}"


def compare(
    scene, vary: str = "shading", values=None, differences: bool = False, match: bool = False, **overrides
) -> Figure:
    """Render the scene once per value of one key and draw the images side by side.

    ``vary`` is ``"shading"``, ``"model"`` or any dotted scene key (``"material.shininess"``,
    ``"lights.1.position"``); a bare render key such as ``"rasterizer"`` means ``render.<key>``.
    With ``differences=True`` a second row shows each image minus the first (signed, luminance),
    titled with the largest and mean absolute difference. ``match=True`` (for ``vary="model"``)
    gives every model the highlight parameter whose lobe is as wide as the scene's own
    (:func:`raster_edu.teaching.matching.switch_model`); each panel names its value and the figure says how
    they were matched. ``overrides`` are render's (``width=128``).

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    vary : str, default "shading"
        What changes from panel to panel.
    values : sequence, optional
        Its values (default for ``shading``: lambert, gouraud, phong; for ``model``: every model).
    differences : bool, default False
        Add the row of signed luminance differences.
    match : bool, default False
        Match highlight widths across models (``vary="model"`` only).
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    scene = apply_overrides(load_scene(scene), overrides)
    if values is None:
        if vary not in DEFAULT_VALUES:
            raise SceneError(f"compare.values: give the values to compare for {vary!r}")
        values = DEFAULT_VALUES[vary]
    values = [values] if isinstance(values, str) else list(values)  # "phong" is one value
    if not values:
        raise SceneError("compare.values: needs at least one value")
    if match and vary != "model":
        raise SceneError(f"compare.match: matching is for vary='model', not {vary!r}")
    check_kept_frames(scene, len(values) * (2 if differences else 1), "compare.values")
    variants, titles, note = _variants(scene, vary, values, match)
    images = [render(variant).color for variant in variants]
    if not (differences and len(images) > 1):
        return image_grid([images], [titles], suptitle=note)
    figure = image_grid([images, images], [titles, titles], suptitle=note)
    _difference_row(figure, figure.axes[len(images) :], images, values)
    return figure


def _variants(scene, vary: str, values: list, match: bool) -> tuple[list, list, str | None]:
    """The scenes to render, their panel titles, and (when matching) how they were matched."""
    if not match:
        return [scene.with_values({_key(vary): v}) for v in values], [f"{vary} = {v}" for v in values], None
    source = model_lobe(scene.render["model"], scene.material)
    if source is None:
        raise SceneError(
            f"compare.match: the scene's model {scene.render['model']!r} has no highlight lobe to match; "
            f"use one of {', '.join(LOBES)} (or cook-torrance)"
        )
    variants, titles = [], []
    for model in values:
        variant, matched = switch_model(scene, model)
        variants.append(variant)
        lobe = model_lobe(model, variant.material)
        detail = f"{LOBES[lobe]} = {variant.material[LOBES[lobe]]:.3g}" if lobe else "no highlight lobe"
        titles.append(f"{model}\n{detail}" + ("" if matched or not lobe else " (default)"))
    value = scene.material[LOBES[source]]
    note = (
        f"highlights matched to {source} {LOBES[source]} = {value:.3g}:\nequal half-width at half "
        "maximum in the angle between N and H (raster_edu.teaching.matching)"
    )
    return variants, titles, note


def _difference_row(figure: Figure, axes, images, values) -> None:
    luminance = [image @ LUMINANCE for image in images]
    diffs = [lum - luminance[0] for lum in luminance]
    limit = max(float(np.abs(d).max()) for d in diffs) or 1.0
    for ax in axes:
        ax.clear()
        ax.set_axis_off()
    axes[0].text(
        0.5, 0.5, f"differences\nagainst\n{values[0]}", ha="center", va="center", transform=axes[0].transAxes
    )
    for ax, value, diff in zip(axes[1:], values[1:], diffs[1:]):
        shown = ax.imshow(diff, cmap="RdBu_r", vmin=-limit, vmax=limit, interpolation="nearest")
        ax.set_title(f"{value} − {values[0]}\nmax {np.abs(diff).max():.3f}, mean {np.abs(diff).mean():.4f}")
    # One shared scale, so equal colours mean equal differences in every panel.
    figure.colorbar(shown, ax=list(axes), shrink=0.8, label="luminance difference")


def image_grid(images, titles=None, cell: float = 3.0, suptitle: str | None = None) -> Figure:
    """Images in rows and columns: ``images[r][c]`` is an ``(H, W, 3)`` or ``(H, W)`` array
    (or None for an empty cell), ``titles[r][c]`` its title.

    Parameters
    ----------
    images : sequence of sequences of (H, W, 3) or (H, W) ndarray or None
        The rows of images.
    titles : sequence of sequences of str, optional
        A title per image.
    cell : float, default 3.0
        The width of one cell in inches.
    suptitle : str, optional
        A title over the whole grid.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    rows, cols = len(images), max(len(row) for row in images)
    wrapped = [[_wrapped(title, cell) for title in row] for row in titles] if titles else None
    # Room for the tallest title of each row (about 0.2 inch a line) and for the suptitle.
    lines = [max((t.count("\n") + 1 for t in row), default=0) for row in wrapped] if wrapped else [0] * rows
    # Cells as tall as the images' aspect ratio asks, so a wide scene leaves no empty bands.
    shapes = [np.shape(image) for row in images for image in row if image is not None]
    aspect = max((shape[0] / shape[1] for shape in shapes), default=1.0)
    cell_height = cell * min(aspect, 1.5)
    title_room = 0.25 * (suptitle.count("\n") + 1) if suptitle else 0.0
    height = sum(cell_height + 0.2 + 0.2 * n for n in lines) + title_room
    figure = Figure(figsize=(cell * cols, height), layout="constrained")
    axes = figure.subplots(rows, cols, squeeze=False)
    for r, row in enumerate(images):
        for c in range(cols):
            ax = axes[r][c]
            ax.set_axis_off()
            if c < len(row) and row[c] is not None:
                ax.imshow(row[c], interpolation="nearest", cmap="gray" if np.ndim(row[c]) == 2 else None)
                if wrapped:
                    ax.set_title(wrapped[r][c])
    if suptitle:
        figure.suptitle(suptitle)
    return figure


def _wrapped(title: str, cell: float) -> str:
    """A panel title broken into lines that fit a ``cell``-inch panel (about 9 characters an
    inch at the default title size), so neighbouring titles never run into each other."""
    width = max(int(cell * 9), 12)
    return "\n".join(textwrap.fill(line, width, break_on_hyphens=False) for line in str(title).split("\n"))


def render_component(scene, component: str) -> np.ndarray:
    """``(H, W, 3)`` image of one term of the lighting equation: ``"ambient"``, ``"diffuse"``,
    ``"specular"`` or ``"color"`` (all three).

    The renderer's own ``output`` view (:mod:`raster_edu.shade.views`): the term alone, evaluated
    where the shading mode evaluates the lighting, clamped to [0, 1] only in the framebuffer.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    component : str
        ``"ambient"``, ``"diffuse"``, ``"specular"`` or ``"color"``.

    Returns
    -------
    (H, W, 3) float32 ndarray
        The term's image, row 0 at the top.
    """
    if component != "color" and component not in COMPONENTS:
        raise ValueError(f"component: {component!r} is not one of color, {', '.join(COMPONENTS)}")
    return render(load_scene(scene), output=component).color


def component_grid(scene, shadings=("phong",), **overrides) -> Figure:
    """ambient | diffuse | specular | total, one row per shading mode.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    shadings : sequence of str, default ("phong",)
        One row per shading mode.
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    scene = apply_overrides(load_scene(scene), overrides)
    names = [*COMPONENTS, "color"]
    images, titles = [], []
    for shading in shadings:
        variant = scene.with_values({"render.shading": shading})
        images.append([render_component(variant, name) for name in names])
        titles.append([f"{shading}: {'total' if name == 'color' else name}" for name in names])
    return image_grid(images, titles)


def light_grid(scene, **overrides) -> Figure:
    """Each light alone (with the ambient light) and all together: lights add up.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    scene = apply_overrides(load_scene(scene), overrides)
    ambient = [light for light in scene.lights if light["type"] == "ambient"]
    others = [light for light in scene.lights if light["type"] != "ambient"]
    images, titles = [], []
    for index, light in enumerate(others):
        images.append(render(scene.with_values({"lights": ambient + [light]})).color)
        titles.append(f"light {index + 1}: {light['type']}")
    images.append(render(scene).color)
    titles.append("all lights")
    return image_grid([images], [titles])


def sweep_grid(scene, key: str, values, rows: str = "model", row_values=None, **overrides) -> Figure:
    """One row per value of ``rows`` (default: the reflection model), one column per value of
    ``key`` — e.g. shininess or roughness sweeps for Phong and Blinn-Phong.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    key : str
        The scene key swept across the columns (``"material.shininess"``).
    values : sequence
        Its values.
    rows : str, default "model"
        The key that changes from row to row.
    row_values : sequence, optional
        Its values (default: Phong and Blinn-Phong for ``model``).
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    scene = apply_overrides(load_scene(scene), overrides)
    row_values = list(row_values or [scene.render["model"]])
    images, titles = [], []
    for row_value in tqdm(row_values, desc=f"sweep {key}", leave=False):
        variant = scene.with_values({_key(rows): row_value})
        images.append([render(variant.with_values({_key(key): value})).color for value in values])
        titles.append([f"{row_value}, {key.split('.')[-1]} = {value}" for value in values])
    return image_grid(images, titles, cell=2.6)


def tessellation_errors(scene, subdivisions=range(0, 6)) -> dict:
    """Mean absolute error of flat and Gouraud shading against Phong on icospheres of growing
    triangle count. Returns ``{"triangles": [...], "flat": [...], "gouraud": [...]}``.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    subdivisions : iterable of int, default range(0, 6)
        Icosphere subdivision levels.
    """
    scene = load_scene(scene)
    result: dict = {"triangles": [], "flat": [], "gouraud": []}
    for level in tqdm(list(subdivisions), desc="tessellation", leave=False):
        variant = scene.with_values({"mesh": {"primitive": "icosphere", "subdivisions": level}})
        phong = render(variant, shading="phong")
        covered = phong.face_id >= 0
        result["triangles"].append(len(variant.build_mesh().faces))
        for mode in ("flat", "gouraud"):
            error = np.abs(render(variant, shading=mode).color - phong.color)[covered]
            result[mode].append(float(error.mean()))
    return result


def tessellation_sweep(scene, subdivisions=range(0, 6), **overrides) -> Figure:
    """The error of flat and Gouraud against Phong as the triangle count grows (log-log).

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    subdivisions : iterable of int, default range(0, 6)
        Icosphere subdivision levels.
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    errors = tessellation_errors(apply_overrides(load_scene(scene), overrides), subdivisions)
    figure = Figure(figsize=(5.5, 4), layout="constrained")
    ax = figure.subplots()
    for mode, marker in (("flat", "o"), ("gouraud", "s")):
        ax.loglog(errors["triangles"], errors[mode], marker=marker, label=f"{mode} vs phong")
    ax.set_xlabel("triangles in the sphere")
    ax.set_ylabel("mean |difference| per covered pixel")
    ax.set_title("Tessellation: both approximations converge to Phong")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return figure


LOBE_PARTS = {"specular": "ks·specular", "diffuse": "kd·diffuse", "both": "kd·diffuse + ks·specular"}


def brdf_lobe(
    scene, model: str, incidence_deg: float = 45.0, samples: int = 361, part: str = "both"
) -> tuple:
    """Reflected amount in the plane of incidence: ``kd·diffuse + ks·specular`` (``part="both"``),
    or one of the two terms (``"specular"``, ``"diffuse"``).

    Returns ``(angles, values)``: outgoing angles from the normal in radians, in ``[−π/2, π/2]``
    (positive on the mirror side), for light arriving ``incidence_deg`` from the normal.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    model : str
        A reflection model's name.
    incidence_deg : float, default 45.0
        The light's angle from the normal.
    samples : int, default 361
        Outgoing angles sampled.
    part : str, default "both"
        ``"both"``, ``"diffuse"`` or ``"specular"``: which term to trace.
    """
    if part not in LOBE_PARTS:
        raise ValueError(f"brdf_lobe.part: {part!r} is not one of {', '.join(LOBE_PARTS)}")
    scene = load_scene(scene).with_values({"render.model": model})
    material = scene_lighting(scene).materials.packed[0]  # the first object's
    theta_i = np.radians(incidence_deg)
    n = np.array([0.0, 0.0, 1.0])
    l = np.array([-np.sin(theta_i), 0.0, np.cos(theta_i)])
    angles = np.linspace(-np.pi / 2, np.pi / 2, samples)
    values = np.empty(samples)
    kd = material[M_KD] if part != "specular" else 0.0
    ks = material[M_KS] if part != "diffuse" else 0.0
    for k, theta_o in enumerate(angles):
        v = np.array([np.sin(theta_o), 0.0, np.cos(theta_o)])
        diffuse, specular = reflection_factors(MODELS[model], n, l, v, material[M_PARAMS:])
        values[k] = kd * diffuse + ks * specular
    return angles, values


def brdf_figure(
    scene, models=("phong", "blinn-phong"), incidence_deg: float = 45.0, part: str = "specular", **overrides
) -> Figure:
    """For each model: its lobe (polar, plane of incidence; ``part`` as in :func:`brdf_lobe`)
    above its render of the scene. All lobes share one radial scale, so their sizes compare; the
    angle ticks read degrees from the normal on either side (the light's side to the left).

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    models : sequence of str, default ("phong", "blinn-phong")
        One column per reflection model.
    incidence_deg : float, default 45.0
        The light's angle from the normal for the lobes.
    part : str, default "specular"
        Which term the lobes show (as for :func:`brdf_lobe`).
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    scene = apply_overrides(load_scene(scene), overrides)
    lobes = [brdf_lobe(scene, model, incidence_deg, part=part) for model in models]
    top = max(float(values.max()) for _, values in lobes) * 1.05 or 1.0
    figure = Figure(figsize=(3.6 * len(models), 7.4), layout="constrained")
    for k, (model, (angles, values)) in enumerate(zip(models, lobes)):
        polar = figure.add_subplot(2, len(models), k + 1, projection="polar")
        polar.plot(angles, values, color="tab:red", label=LOBE_PARTS[part])
        polar.plot([-np.radians(incidence_deg)] * 2, [0, top], color="gold", lw=2, label="to the light")
        polar.set_theta_zero_location("N")
        polar.set_thetamin(-90)
        polar.set_thetamax(90)
        # Positive angles (the mirror side) to the right, ticks in degrees from N on both sides.
        polar.set_theta_direction(-1)
        ticks = range(-90, 91, 45)
        polar.set_thetagrids(ticks, labels=[f"{abs(t)}°" for t in ticks])
        polar.set_ylim(0, top)
        polar.yaxis.set_major_locator(MaxNLocator(3))  # few radial labels: they share one line
        polar.tick_params(axis="y", labelsize="x-small")
        polar.set_title(f"{model}\nlight {incidence_deg:g}° from N (left)", fontsize="medium")
        polar.legend(loc="lower center", bbox_to_anchor=(0.5, -0.25), fontsize="small", ncol=2)
        ax = figure.add_subplot(2, len(models), len(models) + k + 1)
        ax.imshow(render(scene.with_values({"render.model": model})).color, interpolation="nearest")
        ax.set_axis_off()
    figure.suptitle(f"reflected {LOBE_PARTS[part]} against the viewing angle, one radial scale for all")
    return figure


def albedo_figure(entries, angles_deg=range(0, 90, 5), **albedo_options) -> Figure:
    """Directional albedo against the light's angle from the normal, one curve per entry.

    ``entries`` is a sequence of ``(label, model, material)``; each curve is
    :func:`raster_edu.teaching.energy.directional_albedo`'s ``total`` (``albedo_options`` go to it, e.g.
    ``n_theta=64``). The dashed line at 1 is energy conservation: a curve above it reflects more
    than arrives.

    Parameters
    ----------
    entries : sequence of (str, str, dict)
        ``(label, model, material)`` per curve.
    angles_deg : iterable of float, default range(0, 90, 5)
        The light's angles from the normal.
    **albedo_options
        Passed to :func:`raster_edu.teaching.energy.directional_albedo`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    angles = [float(a) for a in angles_deg]
    figure = Figure(figsize=(6.4, 5.2), layout="constrained")
    ax = figure.subplots()
    for label, model, material in tqdm(list(entries), desc="albedo", leave=False):
        values = [directional_albedo(model, angle, material, **albedo_options).total for angle in angles]
        ax.plot(angles, values, marker=".", label=label)
    ax.axhline(1.0, color="black", linestyle="--", linewidth=1, label="energy in = energy out")
    ax.set_xlabel("light's angle from the normal (degrees)")
    ax.set_ylabel("directional albedo")
    ax.set_title("How much of the arriving light is reflected")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
    return figure


def coverage_figure(scene, title: str | None = None, **overrides) -> Figure:
    """The pixel grid with the window-space triangles drawn over it and every pixel centre
    coloured by the face the rasterizer gave it — for small images (a few dozen pixels).

    Centres that lie exactly on an edge (an edge function of 0: the ties of the top-left rule)
    are ringed in red; each still belongs to exactly one triangle.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    title : str, optional
        The figure's title.
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    scene = apply_overrides(load_scene(scene), overrides)
    width, height = scene.size
    geometry = transform_mesh(scene)
    fragments = rasterize(geometry.vertices_clip, geometry.faces, width, height)
    x, y, _, _ = window_coordinates(geometry.vertices_clip, width, height)
    figure = Figure(figsize=(6, 6 * height / width + 0.5), layout="constrained")
    ax = figure.subplots()
    palette = np.array(
        [[0.85, 0.85, 0.85], *[np.roll([0.9, 0.45, 0.1], k) for k in range(3)], [0.3, 0.6, 0.3]]
    )
    ids = fragments.face_id
    shown = np.where(ids[..., None] >= 0, palette[1 + ids % (len(palette) - 1)], palette[0])
    # Image row 0 is the top; with extent the axes show window coordinates (y up).
    ax.imshow(shown, extent=(0, width, 0, height), interpolation="nearest", alpha=0.6)
    for face in geometry.faces:
        corners = np.append(face, face[0])
        ax.plot(x[corners] / SUBPIXEL, y[corners] / SUBPIXEL, color="black", lw=1.2)
    cx, cy = np.meshgrid(np.arange(width) + 0.5, np.arange(height)[::-1] + 0.5)
    ax.scatter(cx, cy, s=6, c=np.where(ids.ravel() >= 0, "black", "white"), edgecolors="gray", lw=0.3)
    ties = _centres_on_an_edge(x, y, geometry.faces, cx * SUBPIXEL, cy * SUBPIXEL)
    if ties.any():
        ax.scatter(
            cx[ties], cy[ties], s=60, facecolors="none", edgecolors="red", lw=1.2, label="centre on an edge"
        )
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    ax.set_xticks(range(width + 1), minor=True)
    ax.set_yticks(range(height + 1), minor=True)
    ax.grid(True, which="minor", color="gray", lw=0.3)
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_xlabel("window x (pixels)")
    ax.set_ylabel("window y (pixels, up)")
    ax.set_title(title or "pixel centres inside a triangle (black dots) take its colour")
    return figure


def _centres_on_an_edge(x, y, faces, px, py) -> np.ndarray:
    """Which centres (fixed-point ``px``, ``py``) make some edge function exactly 0 within the
    edge's extent — the ties the top-left rule decides. Integers: the test is exact."""
    ties = np.zeros(px.shape, dtype=bool)
    px, py = px.astype(np.int64), py.astype(np.int64)
    for face in faces:
        for a, b in ((face[0], face[1]), (face[1], face[2]), (face[2], face[0])):
            value = (x[b] - x[a]) * (py - y[a]) - (y[b] - y[a]) * (px - x[a])
            inside = (np.minimum(x[a], x[b]) <= px) & (px <= np.maximum(x[a], x[b]))
            inside &= (np.minimum(y[a], y[b]) <= py) & (py <= np.maximum(y[a], y[b]))
            ties |= (value == 0) & inside
    return ties


def clipping_top_view(scene, **overrides) -> Figure:
    """The scene's triangles seen from above in view space (the camera at the origin looking
    along −z, drawn upwards): faces drawn whole, faces rejected, and the pieces the clipper keeps
    of the faces it cuts, with the view volume's sides, the guard band and the near plane. Two
    panels: the whole mesh, and a close-up of the eye (where the near plane cuts).

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    scene = apply_overrides(load_scene(scene), overrides)
    geometry = transform_mesh(scene)
    projection = scene.projection_matrix()
    to_view = np.linalg.inv(projection)
    verdict = classify(geometry.vertices_clip, geometry.faces)
    cut = np.flatnonzero(verdict == clipping.CLIP).astype(np.int32)
    pieces_clip, _, _ = clipping.clip_faces(
        geometry.vertices_clip, geometry.faces, cut, clipping.NEAR_AND_GUARD
    )
    vertices_view = geometry.vertices_clip @ to_view.T
    pieces_view = pieces_clip @ to_view.T
    figure = Figure(figsize=(11, 5.4), layout="constrained")
    extent = float(np.abs(vertices_view[:, [0, 2]]).max()) * 1.05
    near = scene.camera["near"]
    for ax, half in zip(figure.subplots(1, 2), (extent, 12 * near)):
        styles = {clipping.DRAW: ("tab:green", 0.35), clipping.REJECT: ("lightgray", 0.0)}
        for face, kind in zip(geometry.faces, verdict):
            corners = vertices_view[np.append(face, face[0])]
            colour, alpha = styles.get(kind, ("tab:orange", 0.0))
            ax.plot(
                corners[:, 0],
                corners[:, 2],
                color=colour,
                lw=0.8,
                linestyle="--" if kind == clipping.CLIP else "-",
            )
            if alpha:
                ax.fill(corners[:, 0], corners[:, 2], color=colour, alpha=alpha, lw=0)
        for k in range(0, len(pieces_view), 3):
            ax.fill(
                pieces_view[k : k + 3, 0], pieces_view[k : k + 3, 2], color="tab:orange", alpha=0.5, lw=0.5
            )
        depth = np.array([0.0, -2 * half])
        for sign in (-1, 1):
            ax.plot(sign * -depth / projection[0, 0], depth, color="black", lw=1)
            ax.plot(
                sign * clipping.GUARD * -depth / projection[0, 0], depth, color="black", lw=0.8, linestyle=":"
            )
        near_half = near / projection[0, 0]
        ax.plot([-near_half, near_half], [-near, -near], color="red", lw=2)
        ax.plot(0, 0, marker="o", color="black")
        ax.set_xlim(-half, half)
        ax.set_ylim(-half, half)
        ax.set_aspect("equal")
        ax.set_xlabel("view x")
        ax.set_ylabel("view z (the camera looks up the page, along −z)")
    figure.axes[0].set_title(
        "from above: drawn (green), rejected (grey),\ncut (dashed orange) and the kept pieces (orange)"
    )
    figure.axes[1].set_title(
        "close to the eye: the near plane (red);\nsolid: the view volume's sides, dotted: the guard band in x"
    )
    return figure


def normals_figure(scene, **overrides) -> Figure:
    """The unit normals Phong shading uses at each pixel as colours, ``(N + 1)/2`` (x → red,
    y → green, z → blue), beside a key: the colour of every direction of the hemisphere that
    faces the camera (+z), seen from the camera.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    **overrides
        Render overrides for every panel (``width=128``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    scene = apply_overrides(load_scene(scene), overrides)
    image = render(
        scene.with_values({"render.shading": "phong", "image.background": [0.0, 0.0, 0.0]}), output="normals"
    ).color
    figure = Figure(figsize=(9.0, 4.6), layout="constrained")
    left, right = figure.subplots(1, 2, width_ratios=[1.4, 1])
    left.imshow(image, interpolation="nearest")
    left.set_title("interpolated unit normals N as colours (N + 1)/2")
    left.set_axis_off()
    side = np.linspace(-1.0, 1.0, 201)
    x, y = np.meshgrid(side, side[::-1])
    inside = x * x + y * y <= 1.0
    z = np.sqrt(np.clip(1.0 - x * x - y * y, 0.0, 1.0))
    key = np.where(inside[..., None], (np.stack([x, y, z], axis=-1) + 1.0) / 2.0, 1.0)
    right.imshow(key, extent=(-1, 1, -1, 1), interpolation="nearest")
    right.set_xlabel("N.x  (red: 0 at −1, 1 at +1)")
    right.set_ylabel("N.y  (green)")
    right.set_title("key: the normals facing the camera\n(blue = N.z, largest at the centre)")
    return figure


def buffers_figure(frame, title: str = "") -> Figure:
    """A frame's colour, depth buffer and face-id buffer side by side.

    Parameters
    ----------
    frame : Frame
        A rendered frame (:func:`raster_edu.render`).
    title : str, optional
        The colour panel's title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    depth = np.where(frame.face_id >= 0, frame.depth, np.nan)
    figure = Figure(figsize=(10, 3.6), layout="constrained")
    axes = figure.subplots(1, 3)
    axes[0].imshow(frame.color, interpolation="nearest")
    axes[0].set_title(title or "colour")
    shown = axes[1].imshow(depth, cmap="viridis", interpolation="nearest")
    axes[1].set_title("window depth (nearer = darker)")
    figure.colorbar(shown, ax=axes[1], shrink=0.8)
    axes[2].imshow(
        np.where(frame.face_id >= 0, frame.face_id % 17, np.nan), cmap="tab20", interpolation="nearest"
    )
    axes[2].set_title("face id")
    for ax in axes:
        ax.set_axis_off()
    return figure


def _notebook_shell():
    """The running IPython kernel's shell, or None in a script or a terminal IPython (where a
    PNG cannot be shown). IPython is looked up, never imported: scripts do not pay for it."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    return shell if getattr(shell, "kernel", None) is not None else None


def figure_png(figure: Figure, dpi: int = 100) -> bytes:
    """The figure rendered to PNG bytes, as :func:`save_figure` would write it."""
    buffer = io.BytesIO()
    figure.savefig(buffer, dpi=dpi, format="png")
    return buffer.getvalue()


def register_notebook_display() -> bool:
    """In a notebook kernel, show every :class:`Figure` as a PNG (True if there is a kernel)."""
    shell = _notebook_shell()
    if shell is not None:
        shell.display_formatter.formatters["image/png"].for_type(Figure, figure_png)
    return shell is not None


def show_in_notebook(figure: Figure) -> None:
    """Display ``figure`` in the current cell's output when running in a notebook; a no-op in a
    script."""
    if register_notebook_display():
        from IPython.display import display

        display(figure)


def show(what, title: str | None = None, **overrides) -> Figure:
    """A one-line look at a render: ``raster_edu.show("teapot", shading="gouraud")``.

    ``what`` is a :class:`raster_edu.Frame` or anything :func:`raster_edu.render` accepts (a
    scene, a dict, a TOML path or an example scene's name; ``overrides`` go to render). Returns
    the image in a Figure with its pixel axes (column from the left, row from the top, as
    ``frame.color[row, col]``), so a notebook cell ending in ``show(...)`` draws it.
    """
    frame = what if isinstance(what, Frame) else render(what, **overrides)
    height, width = frame.face_id.shape
    figure = Figure(figsize=(5.0, 5.0 * min(height / width, 1.5) + 0.4), layout="constrained")
    ax = figure.subplots()
    ax.imshow(frame.color, interpolation="nearest")
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    ax.set_title(title or repr(frame), fontsize="small")
    return figure


def save_figure(figure: Figure, path: str | os.PathLike, dpi: int = 100) -> None:
    """Write a figure atomically (no partial file if saving fails).

    ``dpi`` is at most 1200: beyond that a figure of a few inches needs gigabytes of pixels.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure to write.
    path : str or os.PathLike
        The file; its extension picks the format (PNG, PDF, SVG, ...).
    dpi : int, default 100
        Resolution in dots per inch.
    """
    fmt = os.path.splitext(os.fspath(path))[1].lstrip(".").lower() or "png"
    formats = figure.canvas.get_supported_filetypes()
    if fmt not in formats:
        raise SceneError(f"output: {os.fspath(path)!r} is not a figure format ({', '.join(sorted(formats))})")
    dpi = as_int(dpi, "figure.dpi", 10, 1200)
    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=dpi, format=fmt)


def annotated_render(panels, title: str | None = None) -> Figure:
    """Rendered images side by side, with labelled markers on chosen pixels.

    ``panels`` is a sequence of ``(image, points_xy, labels, panel_title)``: ``image`` is
    ``(H, W, 3)`` (row 0 = top), ``points_xy`` is ``(k, 2)`` image coordinates (column, row, as
    :meth:`matplotlib.axes.Axes.imshow` places pixel centres on integers) and ``labels`` the ``k``
    texts written beside the markers (for example a vertex name and its worked value).

    Parameters
    ----------
    panels : sequence of ((H, W, 3) ndarray, (k, 2) ndarray, sequence of str, str)
        ``(image, points_xy, labels, panel_title)`` per panel.
    title : str, optional
        A title over the panels.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (attached to no window; save it with :func:`save_figure`).
    """
    panels = list(panels)
    if not panels:
        raise ValueError("annotated_render.panels: needs at least one (image, points, labels, title)")
    figure = Figure(figsize=(4.2 * len(panels), 4.6), layout="constrained")
    axes = figure.subplots(1, len(panels), squeeze=False)[0]
    for ax, (image, points_xy, labels, panel_title) in zip(axes, panels):
        points_xy = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        if len(labels) != len(points_xy):
            raise ValueError(f"annotated_render.labels: {len(labels)} labels for {len(points_xy)} points")
        ax.imshow(np.clip(image, 0.0, 1.0), interpolation="nearest")
        ax.scatter(points_xy[:, 0], points_xy[:, 1], s=28, c="magenta", edgecolors="white", linewidths=0.8)
        for k, ((x, y), label) in enumerate(zip(points_xy, labels)):
            ax.annotate(
                label,
                (x, y),
                xytext=(6, 6 if k % 2 == 0 else -14),  # alternate above and below: neighbours stay legible
                textcoords="offset points",
                fontsize=8,
                color="white",
                bbox={"boxstyle": "round,pad=0.2", "facecolor": "black", "alpha": 0.6, "linewidth": 0},
            )
        ax.set_title(panel_title, fontsize=9)
        ax.set_axis_off()
    if title:
        figure.suptitle(title)
    return figure


register_notebook_display()


def exercise_figure(
    student: np.ndarray, reference: np.ndarray, exact: bool, title: str, axes_labels=("sample", "value")
) -> Figure:
    """A student's picture beside the reference and their difference (``raster-edu exercise
    check --figure``). ``exact`` pictures are face ids (coverage: every differing pixel counts);
    the others are values, ``(n,)`` curves (``axes_labels`` names their x and y) or ``(H, W)`` /
    ``(H, W, 3)`` images."""
    if student.ndim == 1:
        figure = Figure(figsize=(9, 3.6), layout="constrained")
        left, right = figure.subplots(1, 2)
        left.plot(reference, color="black", lw=3, alpha=0.4, label="reference")
        left.plot(student, color="tab:red", label="yours")
        left.set_xlabel(axes_labels[0])
        left.set_ylabel(axes_labels[1])
        left.legend()
        right.plot(student - reference, color="tab:red")
        right.set_title(f"yours − reference (max |difference| {np.abs(student - reference).max():.3g})")
        right.set_xlabel(axes_labels[0])
        figure.suptitle(title)
        return figure
    figure = Figure(figsize=(11, 3.9), layout="constrained")
    axes = figure.subplots(1, 3)
    if exact:
        differ = student != reference
        shown = [np.where(ids >= 0, ids % 10, np.nan) for ids in (student, reference)]
        for ax, image, name in zip(axes, shown, ("yours", "the rasterizer's")):
            ax.imshow(image, cmap="tab10", vmin=0, vmax=9, interpolation="nearest")
            ax.set_title(f"{name}: face per pixel")
        axes[2].imshow(differ, cmap="Reds", vmin=0, vmax=1, interpolation="nearest")
        axes[2].set_title(f"{int(differ.sum())} differing pixels")
    else:
        difference = np.abs(student - reference)
        if difference.ndim == 3:
            difference = difference.max(axis=2)
        limit = max(float(np.abs(reference).max()), float(np.abs(student).max()), 1e-12)
        for ax, image, name in zip(axes, (student, reference), ("yours", "reference")):
            ax.imshow(
                np.clip(image / limit, 0, 1),
                cmap="gray" if image.ndim == 2 else None,
                interpolation="nearest",
            )
            ax.set_title(name)
        heat = axes[2].imshow(difference, cmap="magma", interpolation="nearest")
        axes[2].set_title(f"|difference|, max {difference.max():.3g}")
        figure.colorbar(heat, ax=axes[2], shrink=0.8)
    for ax in axes:
        ax.set_axis_off()
    figure.suptitle(title)
    return figure
