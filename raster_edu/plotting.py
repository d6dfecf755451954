"""Figures with matplotlib — the one module of the package that imports it.

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot's global state,
so it works under the Agg backend, in scripts and in Jupyter (where a Figure displays itself).
"""

from __future__ import annotations

import os

import numpy as np
from matplotlib.figure import Figure

from raster_edu.images import atomic_path
from raster_edu.render import render
from raster_edu.scene import load_scene

DEFAULT_VALUES = {"shading": ["lambert", "gouraud", "phong"], "model": ["lambert", "phong", "blinn-phong"]}


def compare(scene, vary: str = "shading", values=None, differences: bool = False) -> Figure:
    """Render the scene once per value of one key and draw the images side by side.

    ``vary`` is ``"shading"``, ``"model"`` or any dotted scene key (``"material.shininess"``,
    ``"lights.1.position"``); a bare render key such as ``"rasterizer"`` means ``render.<key>``.
    With ``differences=True`` a second row shows each image minus the first (signed, luminance),
    titled with the largest and mean absolute difference.
    """
    scene = load_scene(scene)
    if values is None:
        if vary not in DEFAULT_VALUES:
            raise ValueError(f"compare.values: give the values to compare for {vary!r}")
        values = DEFAULT_VALUES[vary]
    values = list(values)
    if not values:
        raise ValueError("compare.values: needs at least one value")
    key = vary if "." in vary else f"render.{vary}"
    images = [render(scene.with_values({key: value})).color for value in values]
    rows = 2 if differences and len(images) > 1 else 1
    figure = Figure(figsize=(3.2 * len(images), 3.4 * rows), layout="constrained")
    axes = figure.subplots(rows, len(images), squeeze=False)
    for ax, value, image in zip(axes[0], values, images):
        ax.imshow(image, interpolation="nearest")
        ax.set_title(f"{vary} = {value}")
        ax.set_axis_off()
    if rows == 2:
        _difference_row(figure, axes[1], images, values)
    return figure


def _difference_row(figure: Figure, axes, images, values) -> None:
    luminance = [image @ np.array([0.2126, 0.7152, 0.0722]) for image in images]
    diffs = [lum - luminance[0] for lum in luminance]
    limit = max(float(np.abs(d).max()) for d in diffs) or 1.0
    axes[0].set_axis_off()
    axes[0].text(
        0.5, 0.5, f"differences\nagainst\n{values[0]}", ha="center", va="center", transform=axes[0].transAxes
    )
    for ax, value, diff in zip(axes[1:], values[1:], diffs[1:]):
        shown = ax.imshow(diff, cmap="RdBu_r", vmin=-limit, vmax=limit, interpolation="nearest")
        ax.set_title(f"{value} − {values[0]}\nmax {np.abs(diff).max():.3f}, mean {np.abs(diff).mean():.4f}")
        ax.set_axis_off()
        figure.colorbar(shown, ax=ax, shrink=0.8)


def save_figure(figure: Figure, path: str | os.PathLike, dpi: int = 100) -> None:
    """Write a figure atomically (no partial file if saving fails)."""
    fmt = os.path.splitext(os.fspath(path))[1].lstrip(".").lower() or "png"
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
