"""Radiosity: the light that diffuse surfaces pass to each other, solved as one linear system.

For Lambertian patches the radiance leaving patch i is the same in every direction, and

    L_i = E_i + ρ_i Σ_j F_ij L_j        (per RGB channel)

(E emitted radiance, ρ = kd · color the reflectance, F the form factors of
:mod:`raster_edu.gi.hemicube`). Radiosity in the classic sense, ``B = π L``, is power per area;
this module keeps radiance, the quantity the rasterizer's images hold.

Two ways to solve it, which converge to the same L:

- **Gauss-Seidel gathering**: sweep over the patches, each gathering ``E_i + ρ_i Σ_j F_ij L_j``
  from the newest values of the others, until no patch changes by more than the tolerance.
- **Progressive refinement** (Cohen, Chen, Wallace & Greenberg 1988): keep each patch's *unshot*
  radiance; repeatedly let the patch with the most unshot power ``A_i ΔL_i`` shoot it to all
  others (``ΔL_j += ρ_j F_ji ΔL_i``). Early steps already light the scene; the unshot remainder,
  spread as an *ambient* term, gives a display estimate while it converges.

Energy: power leaves patch i as ``π A_i L_i``; ``F_ij`` of it reaches j, which absorbs a share
``1 − ρ_j`` and reflects the rest; ``1 − Σ_j F_ij`` escapes the scene. The hemicube's F is not
exactly reciprocal, so before solving it is made so, keeping each row's sum
(:func:`make_reciprocal`). Then *emitted = absorbed + escaped* holds to the solver's tolerance
(:meth:`Solution.energy`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.core.progress import progress_bar
from raster_edu.core.scalars import larger
from raster_edu.core.workers import helper
from raster_edu.gi.emitters import with_emitter_form_factors
from raster_edu.gi.hemicube import form_factors
from raster_edu.gi.patches import Patches, make_patches
from raster_edu.raster.rasterize import Fragments, rasterize
from raster_edu.raytrace.world import material_sections
from raster_edu.scene.schema import Scene, load_scene
from raster_edu.scene.texture_images import MAP_KEYS


@dataclass(frozen=True)
class Solution:
    """A solved radiosity system, every piece inspectable.

    patches : the :class:`~raster_edu.gi.patches.Patches`
    form_factors : (n, n) ``F[i, j]`` as measured: by the hemicube, the columns and rows of
        emitting patches by rays (:mod:`raster_edu.gi.emitters`) unless
        ``[radiosity] emitter_form_factors = "hemicube"``
    reciprocal : (n, n) the form factors used (made reciprocal, see the module docstring)
    radiance : (n, 3) each patch's outgoing radiance L
    residuals : (k,) after each iteration, the largest ``|E + ρ F L − L|`` over patches and channels
    solver : ``"gauss-seidel"`` or ``"progressive"``
    unshot : (n, 3) the radiance progressive refinement has not shot yet (0 for Gauss-Seidel)
    """

    patches: Patches
    form_factors: np.ndarray
    reciprocal: np.ndarray
    radiance: np.ndarray
    residuals: np.ndarray
    solver: str
    unshot: np.ndarray

    def display_radiance(self, ambient: bool = True) -> np.ndarray:
        """``(n, 3)``: the radiance to show; with ``ambient``, an unfinished progressive solution
        gets ``ρ ·`` :func:`ambient_estimate` added, the light it has not yet passed on."""
        if not ambient:
            return self.radiance
        return self.radiance + self.patches.reflectance * ambient_estimate(self.patches, self.unshot)

    def energy(self) -> dict:
        """Power (W, per channel, ``π A L`` units) ``emitted``, ``absorbed`` and ``escaped``."""
        p, f = self.patches, self.reciprocal
        leaving = np.pi * p.areas[:, None] * self.radiance
        received = f.T @ leaving  # what reaches each patch, counted from the senders
        return {
            "emitted": np.pi * (p.areas[:, None] * p.emission).sum(axis=0),
            "absorbed": ((1.0 - p.reflectance) * received).sum(axis=0),
            "escaped": (leaving * (1.0 - f.sum(axis=1))[:, None]).sum(axis=0),
        }


def make_reciprocal(form: np.ndarray, areas: np.ndarray, iterations: int = 500) -> np.ndarray:
    """Form factors with ``A_i F_ij = A_j F_ji`` exactly and each row's sum as measured.

    The transfers ``T = A F`` are averaged with their transpose (the exchange between two patches
    is one number, counted from either end), then scaled symmetrically, ``T ← D T D``, until every
    row again sums to what its hemicube saw in all (symmetric Sinkhorn balancing: each step sets
    ``dᵢ ← √(dᵢ · targetᵢ / (T d)ᵢ)``). Averaging alone would move light between rows: a uniformly
    glowing closed box would no longer come out uniform.
    """
    transfer = areas[:, None] * form
    transfer = 0.5 * (transfer + transfer.T)
    target = areas * form.sum(axis=1)
    scale = np.ones(len(areas))
    for _ in range(iterations):
        sums = transfer @ scale
        if np.max(np.abs(scale * sums - target)) <= 1e-10 * max(target.max(), 1e-300):
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.where(sums > 0.0, np.sqrt(scale * target / sums), 0.0)
    return (scale[:, None] * transfer * scale[None, :]) / areas[:, None]


def residual(form: np.ndarray, patches: Patches, radiance: np.ndarray) -> float:
    """The largest ``|E + ρ F L − L|`` over patches and channels."""
    return float(np.abs(patches.emission + patches.reflectance * (form @ radiance) - radiance).max())


@helper
def _gauss_seidel_sweep(form, emission, reflectance, radiance):
    """One in-place sweep ``L_i ← E_i + ρ_i Σ_j F_ij L_j`` in patch order; the largest change."""
    change = 0.0
    for i in range(form.shape[0]):
        red = green = blue = 0.0
        for j in range(form.shape[1]):
            f = form[i, j]
            red += f * radiance[j, 0]
            green += f * radiance[j, 1]
            blue += f * radiance[j, 2]
        for c, gathered in ((0, red), (1, green), (2, blue)):
            value = emission[i, c] + reflectance[i, c] * gathered
            change = larger(change, abs(value - radiance[i, c]))
            radiance[i, c] = value
    return change


def gauss_seidel(form, patches: Patches, tolerance: float, max_iterations: int, progress=True):
    """``(radiance (n, 3), residuals, unshot)`` by Gauss-Seidel sweeps from ``L = E`` (nothing is
    left unshot: every sweep gathers all of it)."""
    radiance = patches.emission.copy()
    scale = max(float(radiance.max()), 1e-300)
    residuals = []
    bar = progress_bar(
        total=max_iterations, desc="gauss-seidel", unit="sweep", disable=not progress, leave=False
    )
    for _ in range(max_iterations):
        change = _gauss_seidel_sweep(form, patches.emission, patches.reflectance, radiance)
        residuals.append(residual(form, patches, radiance))
        bar.update()
        if change <= tolerance * scale:
            break
    bar.close()
    return radiance, np.array(residuals), np.zeros_like(radiance)


@helper
def _shoot(form, areas, reflectance, radiance, unshot, steps, tolerance):
    """Up to ``steps`` shots, each from the patch with the most unshot power; returns how many
    were taken (fewer when every patch's unshot radiance is below ``tolerance``)."""
    n = form.shape[0]
    for step in range(steps):
        best, power = -1, 0.0
        for i in range(n):
            p = areas[i] * (unshot[i, 0] + unshot[i, 1] + unshot[i, 2])
            if p > power:
                best, power = i, p
        if best < 0 or larger(larger(unshot[best, 0], unshot[best, 1]), unshot[best, 2]) <= tolerance:
            return step
        for j in range(n):
            # F_ji from reciprocity: the share of j's hemisphere that `best` fills.
            f_ji = form[best, j] * areas[best] / areas[j]
            for c in range(3):
                delta = reflectance[j, c] * f_ji * unshot[best, c]
                radiance[j, c] += delta
                unshot[j, c] += delta
        for c in range(3):
            unshot[best, c] = 0.0
    return steps


def progressive(form, patches: Patches, tolerance: float, max_iterations: int, progress=True, shots=None):
    """``(radiance (n, 3), residuals, unshot)`` by progressive refinement; one iteration is
    ``shots`` shots, by default n (so the two solvers' iterations cost about the same)."""
    radiance = patches.emission.copy()
    unshot = patches.emission.copy()
    scale = max(float(radiance.max()), 1e-300)
    residuals = []
    bar = progress_bar(
        total=max_iterations, desc="progressive", unit="n shots", disable=not progress, leave=False
    )
    for _ in range(max_iterations):
        steps = shots or len(patches)
        taken = _shoot(form, patches.areas, patches.reflectance, radiance, unshot, steps, tolerance * scale)
        residuals.append(residual(form, patches, radiance))
        bar.update()
        if taken < steps:
            break
    bar.close()
    return radiance, np.array(residuals), unshot


def ambient_estimate(patches: Patches, unshot: np.ndarray) -> np.ndarray:
    """The ambient term progressive refinement adds for display (Cohen et al. 1988): the
    area-weighted unshot radiance, multiplied up by the interreflection factor ``1/(1 − ρ̄)``."""
    weights = patches.areas / patches.areas.sum()
    mean_rho = weights @ patches.reflectance
    return (weights @ unshot) / (1.0 - mean_rho)


def _refuse_maps(scene: Scene) -> None:
    """Radiosity gives each patch one reflectance, kd·C: a texture map would be silently lost."""
    materials = [material for material, _ in scene.object_materials()]
    for material, section in zip(materials, material_sections(scene, len(materials))):
        for key in MAP_KEYS:
            if key in material:
                raise SceneError(
                    f"{section}.{key}: radiosity gives each patch one reflectance (kd·color) and "
                    "does not sample texture maps; use render.method = 'pathtrace' or 'raytrace'"
                )


def radiosity(scene, solver: str | None = None, progress: bool = True) -> Solution:
    """Solve the scene's radiosity (``[radiosity]`` settings; ``solver`` overrides its solver)."""
    scene = load_scene(scene)
    _refuse_maps(scene)
    settings = scene.radiosity
    if solver is not None:
        settings = scene.with_values({"radiosity.solver": solver}).radiosity
    patches = make_patches(scene)
    measured = form_factors(patches, settings["hemicube"], progress=progress)
    if settings["emitter_form_factors"] == "ray-cast":
        measured = with_emitter_form_factors(measured, scene, patches)
    form = make_reciprocal(measured, patches.areas)
    solve = gauss_seidel if settings["solver"] == "gauss-seidel" else progressive
    radiance, residuals, unshot = solve(
        form, patches, settings["tolerance"], settings["max_iterations"], progress
    )
    return Solution(patches, measured, form, radiance, residuals, settings["solver"], unshot)


def vertex_radiance(patches: Patches, radiance: np.ndarray, crease_cos: float = 0.99) -> np.ndarray:
    """``(n, 3, 3)``: each patch corner's radiance for Gouraud display, the area-weighted mean of
    ``radiance`` over the patches of the same object that share the corner and (within
    ``crease_cos``) its normal, so a block's edges stay sharp."""
    p = patches
    corners = p.faces.reshape(-1)
    owner = np.repeat(np.arange(len(p)), 3)
    # Patches of one object share corner vertices; group by vertex id and normal direction.
    key_normal = np.round(p.normals[owner] / (1.0 - crease_cos) * 0.5).astype(np.int64)
    keys = np.column_stack([corners, p.object_id[owner], key_normal])
    _, group = np.unique(keys, axis=0, return_inverse=True)
    group = group.reshape(-1)
    weights = p.areas[owner]
    total = np.bincount(group, weights=weights)
    values = np.stack(
        [np.bincount(group, weights=weights * radiance[owner, c]) / total for c in range(3)], axis=1
    )
    return values[group].reshape(len(p), 3, 3)


def radiosity_image(scene: Scene, solution: Solution | None = None, progress: bool = True) -> tuple:
    """``(color (H, W, 3) linear radiance, fragments)``: the solution seen by the scene's camera,
    Gouraud-interpolated from the corners (or flat per patch). The fragments' ``face_id`` names
    the scene face each visible patch was cut from, as the rasterizer's own frames do.
    ``solution`` (from :func:`radiosity` on this scene) saves solving again."""
    solution = solution if solution is not None else radiosity(scene, progress=progress)
    radiance = solution.display_radiance()
    p = solution.patches
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    clip = np.hstack([p.vertices, np.ones((len(p.vertices), 1))]) @ clip_from_world.T
    fragments = rasterize(
        clip.astype(np.float32).astype(np.float64),
        p.faces,
        *scene.size,
        rasterizer=scene.render["rasterizer"],
        interpolation=scene.render["interpolation"],
        cull_backfaces=scene.render["cull_backfaces"],
    )
    face = fragments.face_id
    drawn = face >= 0
    color = np.zeros((*face.shape, 3))
    if scene.radiosity["display"] == "flat":
        color[drawn] = radiance[face[drawn]]
    else:
        corners = vertex_radiance(p, radiance)
        color[drawn] = np.einsum("pk,pkc->pc", fragments.bary[drawn], corners[face[drawn]])
    scene_face = np.where(drawn, p.source_face[np.maximum(face, 0)], -1).astype(np.int32)
    return color, Fragments(scene_face, fragments.depth, fragments.bary)
