"""Figures of global illumination: the hemicube the rasterizer draws, the form factors, the
solvers' convergence (matplotlib, like :mod:`raster_edu.teaching.plotting`)."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from raster_edu.gi.hemicube import HEMICUBE_FACES, delta_form_factors, hemicube_views, view_range
from raster_edu.gi.radiosity import Solution

# Where each face of the hemicube goes when it is unfolded into a cross (row, column of a 3 × 3
# grid of faces), and how many quarter turns (counter-clockwise) bring its top edge — the one
# along N, which it shares with the top face — against the top face. The top face looks along N
# with b up, so +b lies above it and, since its right is N × b = −t, +t to its left.
_UNFOLD = {"top": (1, 1), "+b": (0, 1), "-b": (2, 1), "+t": (1, 0), "-t": (1, 2)}
_TURNS = {"top": 0, "+b": 2, "-b": 0, "+t": -1, "-t": 1}


def _unfold(faces: dict, resolution: int, fill) -> np.ndarray:
    """The five ``(R, R, ...)`` face images laid out as a cross; the side faces keep only their
    upper half (above the horizon), as the hemicube does."""
    shape = (3 * resolution, 3 * resolution, *np.shape(faces["top"])[2:])
    cross = np.full(shape, fill, dtype=np.asarray(faces["top"]).dtype)
    half = resolution // 2
    for name, image in faces.items():
        r, c = _UNFOLD[name]
        image = np.asarray(image).copy()
        if name != "top":
            image[half:] = fill  # below the horizon: not part of the hemicube
        cross[r * resolution : (r + 1) * resolution, c * resolution : (c + 1) * resolution] = np.rot90(
            image, _TURNS[name]
        )
    return cross


def hemicube_figure(solution: Solution, patch: int, resolution: int = 64) -> Figure:
    """Patch ``patch``'s hemicube unfolded: what the rasterizer drew (each patch in its own
    colour), the same coloured by the radiance each patch sends, and the delta form factors."""
    patches = solution.patches
    near, far = view_range(patches)
    views = dict(zip(HEMICUBE_FACES, hemicube_views(patches, patch, resolution, near, far)))
    rng = np.random.default_rng(0)
    ids = rng.uniform(0.25, 1.0, (len(patches), 3)) * patches.reflectance.max(axis=1, keepdims=True).clip(0.3)
    radiance = (solution.radiance / (1.0 + solution.radiance)) ** (1 / 2.2)  # Reinhard, then gamma
    item = {k: np.where((v >= 0)[..., None], ids[np.maximum(v, 0)], 0.0) for k, v in views.items()}
    light = {k: np.where((v >= 0)[..., None], radiance[np.maximum(v, 0)], 0.0) for k, v in views.items()}
    top, side = delta_form_factors(resolution)
    weights = {name: top if name == "top" else side for name in HEMICUBE_FACES}
    figure = Figure(figsize=(12.0, 4.4), layout="constrained")
    axes = figure.subplots(1, 3)
    axes[0].imshow(_unfold(item, resolution, 1.0), interpolation="nearest")
    axes[0].set_title("item buffer: which patch")
    axes[1].imshow(_unfold(light, resolution, 1.0), interpolation="nearest")
    axes[1].set_title("the radiance it sends")
    cross = _unfold(weights, resolution, np.nan)
    shown = axes[2].imshow(
        cross, interpolation="nearest", norm=LogNorm(np.nanmin(cross[cross > 0]), np.nanmax(cross))
    )
    axes[2].set_title("delta form factors")
    figure.colorbar(shown, ax=axes[2], shrink=0.8, label="ΔF (sums to 1)")
    for ax in axes:
        ax.set_axis_off()
    figure.suptitle(
        f"the hemicube of patch {patch}: {resolution}² pixels a face, the top face in the middle, "
        "the four half sides folded out"
    )
    return figure


def convergence_figure(solutions: dict[str, Solution]) -> Figure:
    """The residual ``max |E + ρ F L − L|`` after each iteration, one line per solver (log scale)."""
    figure = Figure(figsize=(6.0, 4.0), layout="constrained")
    ax = figure.subplots()
    for label, solution in solutions.items():
        ax.semilogy(
            np.arange(1, len(solution.residuals) + 1), solution.residuals, marker="o", ms=3, label=label
        )
    ax.set_xlabel("iteration (a sweep, or n shots)")
    ax.set_ylabel("residual, max |E + ρFL − L| (radiance)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title("both solvers converge to the same radiosities")
    return figure


def form_factor_figure(solution: Solution, names: list[str] | None = None) -> Figure:
    """The form factor matrix (log scale), patches ordered by object, with each object's block
    marked; row sums beside it (1 where a patch is enclosed, less where light escapes)."""
    p = solution.patches
    order = np.argsort(p.object_id, kind="stable")
    matrix = solution.form_factors[np.ix_(order, order)]
    figure = Figure(figsize=(10.0, 4.6), layout="constrained")
    left, right = figure.subplots(1, 2, width_ratios=[1.2, 1])
    positive = matrix[matrix > 0]
    shown = left.imshow(
        np.where(matrix > 0, matrix, np.nan),
        norm=LogNorm(positive.min(), positive.max()),
        interpolation="nearest",
    )
    figure.colorbar(shown, ax=left, shrink=0.8, label="F[i, j]")
    edges = np.searchsorted(p.object_id[order], np.arange(p.object_id.max() + 2))
    for edge in edges[1:-1]:
        left.axhline(edge - 0.5, color="white", lw=0.5)
        left.axvline(edge - 0.5, color="white", lw=0.5)
    left.set_xlabel("patch j (sorted by object)")
    left.set_ylabel("patch i")
    left.set_title("form factors F[i, j]: the share of i's light that reaches j")
    sums = solution.form_factors.sum(axis=1)
    for k in range(p.object_id.max() + 1):
        label = names[k] if names else f"object {k}"
        right.hist(sums[p.object_id == k], bins=40, range=(0.0, 1.05), histtype="step", label=label)
    right.set_xlabel("row sum Σ_j F[i, j]")
    right.set_ylabel("patches")
    right.legend(fontsize="small")
    right.set_title("what each patch's hemicube saw in all")
    return figure


def methods_figure(images: dict[str, np.ndarray], reference: str) -> Figure:
    """The same scene by several methods (top row, display-encoded ``(H, W, 3)`` images) and,
    below each, its luminance minus the ``reference``'s on one shared, symmetric colour scale."""
    luminance = np.array([0.2126, 0.7152, 0.0722])
    names = list(images)
    base = images[reference] @ luminance
    differences = {name: images[name] @ luminance - base for name in names}
    # one scale for all, set by the 99th percentile so that a lamp drawn by one method and not
    # by another does not wash out every other difference
    limit = max(float(np.percentile(np.abs(d), 99)) for d in differences.values()) or 1.0
    figure = Figure(figsize=(3.0 * len(names), 6.4), layout="constrained")
    axes = figure.subplots(2, len(names), squeeze=False)
    for k, name in enumerate(names):
        axes[0][k].imshow(np.clip(images[name], 0.0, 1.0), interpolation="nearest")
        axes[0][k].set_title(name)
        shown = axes[1][k].imshow(
            differences[name], cmap="RdBu_r", vmin=-limit, vmax=limit, interpolation="nearest"
        )
        mean = float(np.abs(differences[name]).mean())
        axes[1][k].set_title("(the reference)" if name == reference else f"mean |Δ| = {mean:.3f}")
        for row in (0, 1):
            axes[row][k].set_axis_off()
    figure.colorbar(shown, ax=axes[1, :], shrink=0.8, label=f"luminance minus the {reference} image")
    return figure
