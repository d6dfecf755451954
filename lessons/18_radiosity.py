# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 18: radiosity
#
# Every lesson so far lit a point by the lights alone and stood in for all the light that
# bounces between surfaces with one constant, the ambient term — "an approximation for global
# illumination", as the course documents call it. Radiosity computes that bounced light for
# scenes of diffuse (Lambertian) surfaces. Cut the surfaces into small **patches**, each with one
# outgoing radiance `L_i`, the same in every direction. Then, per colour channel,
#
# `L_i = E_i + ρ_i Σ_j F_ij L_j`
#
# where `E_i` is the radiance patch i emits (a lamp), `ρ_i = kd · C` the share of arriving light it
# reflects, and the **form factor** `F_ij` the share of the light leaving i that lands on j. The
# form factors hold all the geometry: distances, angles and what hides what. Once they are known,
# the lighting of the whole scene is one linear system. (The classic "radiosity" `B = πL` is
# power per area; raster_edu keeps radiance, which is what its images hold.)
#
# This lesson measures form factors with the rasterizer itself, solves the system two ways, and
# looks at what the ambient term could never show: **colour bleeding**.

# %%
import dataclasses

import numpy as np

from raster_edu import load_scene, render
from raster_edu.gi import radiosity as rad
from raster_edu.gi.emitters import emitter_form_factors
from raster_edu.gi.hemicube import delta_form_factors, form_factors
from raster_edu.gi.patches import make_patches
from raster_edu.teaching.course import scene_path, setup
from raster_edu.teaching.plotting import image_grid
from raster_edu.teaching.plotting_gi import convergence_figure, form_factor_figure, hemicube_figure

lesson = setup("18")
# Fewer patches when the lesson runs small (as the tests run it); the full lesson uses ~1500.
patches_wanted = 1500 if lesson.size >= 200 else 250
cornell = load_scene(scene_path("cornell_box.toml")).with_values(
    {"image.width": lesson.size, "image.height": lesson.size, "radiosity.patches": patches_wanted}
)
names = [
    line.split("#")[1].strip()
    for line in scene_path("cornell_box.toml").read_text().splitlines()
    if line.startswith("[[objects]]")
]

# %% [markdown]
# ## The hemicube: the rasterizer as a measuring instrument
# Stand at the centre of patch i and look at the hemisphere above it. Patch j covers some of
# it, and `F_ij` is that coverage weighted by `cos θ / π` per steradian (cos θ from i's
# normal). Cohen and Greenberg's trick (1985): put a cube around the centre, render the scene on
# its top face and the upper halves of its four sides with 90° cameras, and keep in each pixel not
# a colour but *which patch* is visible — an **item buffer**, exactly the rasterizer's `face_id`.
# The z-buffer does the hiding. Each pixel carries a fixed *delta form factor*: on the top face
# at `(x, y, 1)` it is `ΔA / (π (x² + y² + 1)²)`, on a side at `(1, y, z)` it is
# `z ΔA / (π (y² + z² + 1)²)`. Adding up the pixels that show patch j gives `F_ij`.

# %%
solution = rad.radiosity(cornell, progress=False)
floor_patches = np.nonzero(solution.patches.object_id == names.index("floor"))[0]
# a floor patch near the red wall (x is most negative there), in front of the tall block
patch = floor_patches[
    np.argmin(np.abs(solution.patches.centroids[floor_patches] - [-200.0, 0.0, 150.0]).sum(axis=1))
]
lesson.save(hemicube_figure(solution, int(patch), resolution=64), "hemicube")

# %% [markdown]
# The red wall fills a large part of this floor patch's hemicube, which is why its light will be
# tinted red. In the middle panel the lamp is the bright rectangle; the side faces show little of
# anything, because their delta form factors shrink towards the horizon (right panel, log scale).

# %% [markdown]
# ## Exercise 1: predict, then check — the delta form factors add up to 1
# A patch that is closed in on every side sends all its light *somewhere*, so the hemicube's
# pixels must share out exactly 1. Before you run the cell: how much of the total do you expect
# the top face to hold — more or less than half? (The four side halves cover as much solid angle
# as the top, but near the horizon the cosine weighs them down.)

# %%
your_guess_top_share = None  # write your prediction here, e.g. 0.6
top, side = delta_form_factors(256)
top_share = top.sum()
sides_share = 4 * side.sum()
print(f"top face {top_share:.4f}, four half sides {sides_share:.4f}, together {top_share + sides_share:.4f}")
assert abs(top_share + 4 * side.sum() - 1.0) < 1e-3
if your_guess_top_share is not None:
    print(f"you guessed {your_guess_top_share}: off by {abs(your_guess_top_share - top_share):.3f}")

# %% [markdown]
# ## Exercise 2: two squares facing each other
# Two unit squares, one above the other, one unit apart: the closed-form form factor between
# them is 0.1998 (it is in every radiative-transfer table). The hemicube sees it from each patch
# of the lower square; the average over the square is the area-to-area form factor.

# %%
squares = load_scene(
    {
        "objects": [
            {
                "vertices": [[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]],
                "faces": [[0, 1, 2], [0, 2, 3]],
                "material": {},
            },
            {
                "vertices": [[-0.5, -0.5, 1], [0.5, -0.5, 1], [0.5, 0.5, 1], [-0.5, 0.5, 1]],
                "faces": [[0, 2, 1], [0, 3, 2]],
                "material": {},
            },
        ],
        "radiosity": {"patches": 128},
    }
)
pair = make_patches(squares)
matrix = form_factors(pair, 64, progress=False)
lower, upper = pair.object_id == 0, pair.object_id == 1
measured = pair.areas[lower] @ matrix[np.ix_(lower, upper)].sum(axis=1) / pair.areas[lower].sum()
print(f"hemicube: F = {measured:.4f}; closed form: 0.1998")
assert abs(measured - 0.1998) < 0.01 * 0.1998

# %% [markdown]
# The hemicube samples directions from one point, the patch's centre. A lamp seen at a grazing
# angle — the Cornell box's ceiling lamp from the top of a wall — is a sliver a pixel or two
# thick in it, and whether it covers pixel centres decides the patch's direct light. So by
# default (`[radiosity] emitter_form_factors = "ray-cast"`) the form factors *to emitting
# patches* are integrated over both patches' areas with shadow rays instead
# (`raster_edu.gi.emitters`); the rest stay the hemicube's. Here the upper square glows:

# %%
glowing = squares.as_dict()
glowing["objects"][1]["material"]["emission"] = [1.0, 1.0, 1.0]
glowing = load_scene(glowing)
glow_patches = make_patches(glowing)
_, to_lamp = emitter_form_factors(glowing, glow_patches)
low = glow_patches.object_id == 0
by_rays = glow_patches.areas[low] @ to_lamp[low].sum(axis=1) / glow_patches.areas[low].sum()
print(f"rays, area to area: F = {by_rays:.4f}; closed form: 0.1998")

# %% [markdown]
# ## The form factors of the Cornell box
# Each row of the matrix is one hemicube. Rows sum to 1 where a patch sees only the box, and to
# less where part of its hemisphere looks out of the open front. The hemicube samples
# directions, so `A_i F_ij = A_j F_ji` (reciprocity: the exchange between two patches is one
# number) holds only approximately; the solver uses a copy made exactly reciprocal with each
# row's sum kept, so that energy is conserved.

# %%
lesson.save(form_factor_figure(solution, names), "form_factors")

# %% [markdown]
# ## Two solvers
# **Gauss-Seidel gathering** sweeps over the patches; each gathers `E_i + ρ_i Σ F_ij L_j` from the
# newest values of the others. **Progressive refinement** (Cohen, Chen, Wallace, Greenberg 1988)
# turns it around: the patch with the most *unshot* power shoots it to everyone, which lights the
# scene usefully after a handful of shots. Both converge to the same solution.

# %%
shooting = rad.radiosity(cornell, solver="progressive", progress=False)
lesson.save(convergence_figure({"Gauss-Seidel": solution, "progressive": shooting}), "convergence")
gap = np.abs(solution.radiance - shooting.radiance).max() / solution.radiance.max()
print(f"largest difference between the solutions: {gap:.2e} of the brightest patch")
assert gap < 1e-4

# %% [markdown]
# ## Exercise 3: energy in, energy out
# Light is emitted by the lamp; every bounce absorbs a share `1 − ρ`, and what leaves through
# the open front escapes. At convergence, emitted = absorbed + escaped, channel by channel.

# %%
energy = solution.energy()
for key in ("emitted", "absorbed", "escaped"):
    print(f"{key:>9}: {np.round(energy[key], 0)}")
assert np.allclose(energy["absorbed"] + energy["escaped"], energy["emitted"], rtol=1e-5)

# %% [markdown]
# ## Colour bleeding
# The solved radiances, drawn by the rasterizer from the camera: flat (one value per patch) and
# Gouraud (corners averaged over the patches that share them, as in lesson 05). Look at the floor
# and the blocks next to the red and the green wall: light that bounced off a wall carries its
# colour. No ambient constant can do that; it is the same everywhere.
#
# The flat image also shows radiosity's classic meshing artefact: a few black patches by the
# lamp and at the feet of the blocks. Their centres lie behind the lamp or under a block, so their
# hemicubes see nothing, although part of each patch is in view. Patches that do not follow the
# lines where surfaces meet go wrong there; *discontinuity meshing* cuts the patches along those
# lines. Gouraud averaging hides the specks, as it hides the patch edges.


# %%
def shown(solution, scene=cornell):
    """The solution drawn from the camera, Reinhard-tone-mapped and gamma-encoded for display."""
    color, _ = rad.radiosity_image(scene, solution, progress=False)
    return (color / (1.0 + color)) ** (1 / 2.2)


frame = render(cornell)  # the one-line way: render.method = "radiosity" gives a Frame
flat = shown(solution, cornell.with_values({"radiosity.display": "flat"}))
lesson.save(
    image_grid([[flat, frame.color]], [["flat: one radiance per patch", "Gouraud: corners interpolated"]]),
    "cornell_box",
)

# %% [markdown]
# ## Exercise 4: the red wall's colour on the floor
# Predict first: is the floor next to the red wall redder than the floor next to the green wall?
# Then measure the ratio red / green of the floor's radiance on either side.

# %%
floor = solution.patches.object_id == names.index("floor")
x = solution.patches.centroids[:, 0]
near_red = floor & (x < -150)
near_green = floor & (x > 150)
red_side = solution.radiance[near_red].mean(axis=0)
green_side = solution.radiance[near_green].mean(axis=0)
print(f"floor by the red wall: R/G = {red_side[0] / red_side[1]:.3f}")
print(f"floor by the green wall: R/G = {green_side[0] / green_side[1]:.3f}")
assert red_side[0] / red_side[1] > green_side[0] / green_side[1]

# %% [markdown]
# ## Progressive refinement, and the ambient term it really stands for
# After a few dozen shots much light is still unshot. Shown as it is, the image is too
# dark; Cohen et al. added the unshot light back as an *ambient* term for display — the average
# unshot radiance times `1/(1 − ρ̄)` for the bounces it would still make. Here the ambient term is
# not a hack: it is an estimate of the light the solver has not yet passed on, and it shrinks to
# nothing as the solution converges.

# %%
few = 40
radiance, residuals, unshot = rad.progressive(
    solution.reciprocal, solution.patches, 1e-9, 1, progress=False, shots=few
)
early = dataclasses.replace(shooting, radiance=radiance, residuals=residuals, unshot=unshot)
without_ambient = dataclasses.replace(early, unshot=np.zeros_like(unshot))
lesson.save(
    image_grid(
        [[shown(without_ambient), shown(early), shown(shooting)]],
        [[f"after {few} shots, as they are", f"after {few} shots + ambient estimate", "converged"]],
    ),
    "progressive",
)
