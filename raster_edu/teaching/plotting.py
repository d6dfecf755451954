"""Figures with matplotlib — the one module of the package that imports it (with the viewer).

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot's global state,
so it works under the Agg backend, in scripts and in Jupyter (where a Figure displays itself).
The images come from :func:`raster_edu.render`; the curves from the reflection models
themselves (:func:`raster_edu.shade.reflection.reflection_factors`), never from a copy of an equation.
"""

from __future__ import annotations

import os
import textwrap

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from tqdm.auto import tqdm

from raster_edu.core.errors import SceneError
from raster_edu.core.images import atomic_path
from raster_edu.raster.edges import SUBPIXEL, window_coordinates
from raster_edu.raster.rasterize import rasterize
from raster_edu.render import apply_overrides, render, scene_lighting, transform_mesh
from raster_edu.scene.budget import check_kept_frames
from raster_edu.scene.schema import load_scene
from raster_edu.scene.validation import as_int
from raster_edu.shade.lighting import M_KD, M_KS, M_PARAMS
from raster_edu.shade.reflection import MODELS, reflection_factors
from raster_edu.teaching.energy import directional_albedo
from raster_edu.teaching.matching import LOBES, model_lobe, switch_model

DEFAULT_VALUES = {
    "shading": ["lambert", "gouraud", "phong"],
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
    (or None for an empty cell), ``titles[r][c]`` its title."""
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
    """
    if component != "color" and component not in COMPONENTS:
        raise ValueError(f"component: {component!r} is not one of color, {', '.join(COMPONENTS)}")
    return render(load_scene(scene), output=component).color


def component_grid(scene, shadings=("phong",), **overrides) -> Figure:
    """ambient | diffuse | specular | total, one row per shading mode."""
    scene = apply_overrides(load_scene(scene), overrides)
    names = [*COMPONENTS, "color"]
    images, titles = [], []
    for shading in shadings:
        variant = scene.with_values({"render.shading": shading})
        images.append([render_component(variant, name) for name in names])
        titles.append([f"{shading}: {'total' if name == 'color' else name}" for name in names])
    return image_grid(images, titles)


def light_grid(scene, **overrides) -> Figure:
    """Each light alone (with the ambient light) and all together: lights add up."""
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
    ``key`` — e.g. shininess or roughness sweeps for Phong and Blinn-Phong."""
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
    triangle count. Returns ``{"triangles": [...], "lambert": [...], "gouraud": [...]}``."""
    scene = load_scene(scene)
    result: dict = {"triangles": [], "lambert": [], "gouraud": []}
    for level in tqdm(list(subdivisions), desc="tessellation", leave=False):
        variant = scene.with_values({"mesh": {"primitive": "icosphere", "subdivisions": level}})
        phong = render(variant, shading="phong")
        covered = phong.face_id >= 0
        result["triangles"].append(len(variant.build_mesh().faces))
        for mode in ("lambert", "gouraud"):
            error = np.abs(render(variant, shading=mode).color - phong.color)[covered]
            result[mode].append(float(error.mean()))
    return result


def tessellation_sweep(scene, subdivisions=range(0, 6), **overrides) -> Figure:
    """The error of flat and Gouraud against Phong as the triangle count grows (log-log)."""
    errors = tessellation_errors(apply_overrides(load_scene(scene), overrides), subdivisions)
    figure = Figure(figsize=(5.5, 4), layout="constrained")
    ax = figure.subplots()
    for mode, marker in (("lambert", "o"), ("gouraud", "s")):
        ax.loglog(errors["triangles"], errors[mode], marker=marker, label=f"{mode} vs phong")
    ax.set_xlabel("triangles in the sphere")
    ax.set_ylabel("mean |difference| per covered pixel")
    ax.set_title("Tessellation: both approximations converge to Phong")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return figure


def brdf_lobe(scene, model: str, incidence_deg: float = 45.0, samples: int = 361) -> tuple:
    """Reflected amount ``kd·diffuse + ks·specular`` in the plane of incidence.

    Returns ``(angles, values)``: outgoing angles from the normal in radians, in ``[−π/2, π/2]``
    (positive on the mirror side), for light arriving ``incidence_deg`` from the normal.
    """
    scene = load_scene(scene).with_values({"render.model": model})
    material = scene_lighting(scene).material
    theta_i = np.radians(incidence_deg)
    n = np.array([0.0, 0.0, 1.0])
    l = np.array([-np.sin(theta_i), 0.0, np.cos(theta_i)])
    angles = np.linspace(-np.pi / 2, np.pi / 2, samples)
    values = np.empty(samples)
    for k, theta_o in enumerate(angles):
        v = np.array([np.sin(theta_o), 0.0, np.cos(theta_o)])
        diffuse, specular = reflection_factors(MODELS[model], n, l, v, material[M_PARAMS:])
        values[k] = material[M_KD] * diffuse + material[M_KS] * specular
    return angles, values


def brdf_figure(scene, models=("phong", "blinn-phong"), incidence_deg: float = 45.0, **overrides) -> Figure:
    """For each model: its lobe (polar, plane of incidence) above its render of the scene."""
    scene = apply_overrides(load_scene(scene), overrides)
    figure = Figure(figsize=(3.6 * len(models), 7.0), layout="constrained")
    for k, model in enumerate(models):
        polar = figure.add_subplot(2, len(models), k + 1, projection="polar")
        angles, values = brdf_lobe(scene, model, incidence_deg)
        polar.plot(angles, values, color="tab:red")
        polar.plot([-np.radians(incidence_deg)] * 2, [0, values.max()], color="gold", label="to light")
        polar.set_theta_zero_location("N")
        polar.set_thetamin(-90)
        polar.set_thetamax(90)
        polar.set_title(f"{model}, light at {incidence_deg:g}°")
        polar.yaxis.set_major_locator(MaxNLocator(3))  # few radial labels: they share one line
        polar.tick_params(axis="y", labelsize="x-small")
        polar.legend(loc="lower left", fontsize="small")
        ax = figure.add_subplot(2, len(models), len(models) + k + 1)
        ax.imshow(render(scene.with_values({"render.model": model})).color, interpolation="nearest")
        ax.set_axis_off()
    return figure


def albedo_figure(entries, angles_deg=range(0, 90, 5), **albedo_options) -> Figure:
    """Directional albedo against the light's angle from the normal, one curve per entry.

    ``entries`` is a sequence of ``(label, model, material)``; each curve is
    :func:`raster_edu.teaching.energy.directional_albedo`'s ``total`` (``albedo_options`` go to it, e.g.
    ``n_theta=64``). The dashed line at 1 is energy conservation: a curve above it reflects more
    than arrives.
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


def coverage_figure(scene, **overrides) -> Figure:
    """The pixel grid with the window-space triangles drawn over it and every pixel centre
    coloured by the face the rasterizer gave it — for small images (a few dozen pixels)."""
    scene = apply_overrides(load_scene(scene), overrides)
    width, height = scene.size
    geometry = transform_mesh(scene)
    fragments = rasterize(geometry.vertices_clip, geometry.faces, width, height)
    x, y, _, _ = window_coordinates(geometry.vertices_clip, width, height)
    figure = Figure(figsize=(6, 6 * height / width), layout="constrained")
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
    centres = np.arange(width) + 0.5, np.arange(height) + 0.5
    cx, cy = np.meshgrid(*centres)
    ax.scatter(cx, cy[::-1], s=6, c=np.where(ids.ravel() >= 0, "black", "white"), edgecolors="gray", lw=0.3)
    ax.set_xticks(range(width + 1), minor=True)
    ax.set_yticks(range(height + 1), minor=True)
    ax.grid(True, which="minor", color="gray", lw=0.3)
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_title("pixel centres inside a triangle (black dots) take its colour")
    return figure


def buffers_figure(frame, title: str = "") -> Figure:
    """A frame's colour, depth buffer and face-id buffer side by side."""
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


def save_figure(figure: Figure, path: str | os.PathLike, dpi: int = 100) -> None:
    """Write a figure atomically (no partial file if saving fails).

    ``dpi`` is at most 1200: beyond that a figure of a few inches needs gigabytes of pixels.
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
