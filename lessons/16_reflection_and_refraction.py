# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 16: reflection and refraction
#
# Whitted's ray tracer: at the point `p` a ray hits, the colour is local illumination plus what
# the reflected and the refracted ray bring back from where they go,
#
# `c = (1 − kr − kt)·local + kr·trace(reflected) + kt·(F·trace(reflected) + (1 − F)·trace(refracted))`
#
# with `kr = reflectivity` and `kt = transparency` (material keys) and `F` the Fresnel reflectance
# of the boundary. The refracted ray bends by **Snell's law**, `n₁ sin θ₁ = n₂ sin θ₂`; leaving a
# dense medium beyond the **critical angle** `θc = asin(n₂/n₁)` there is no refracted ray at all:
# **total internal reflection**. `explain(..., method="raytrace")` lists every ray of a pixel.

# %%
import json

import numpy as np
from matplotlib.figure import Figure

from raster_edu import load_scene
from raster_edu.raytrace.trace import trace_scene
from raster_edu.raytrace.world import TracedObject
from raster_edu.render import framebuffer
from raster_edu.scene.meshes import plane
from raster_edu.shade.microfacet import f0_from_ior, fresnel_dielectric, schlick_fresnel
from raster_edu.teaching.course import setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import image_grid

lesson = setup("16")

# %% [markdown]
# ## Exercise 1: Snell's law in a glass slab
# A ray enters a slab (ior 1.5, 0.5 thick) from above, bends towards the normal, and leaves at the
# bottom bent back: parallel to where it came from, shifted sideways by
# `d = h · sin(θ₁ − θ₂) / cos θ₂`. Read it off the ray tree.

# %%
slab = {
    "image": {"width": 65, "height": 65},
    "camera": {"eye": [0.0, 2.0, 2.5]},
    "mesh": {"primitive": "cube", "scale": [4.0, 0.25, 4.0]},
    "material": {"transparency": 1.0, "ior": 1.5, "ks": 0.0},
    "render": {"method": "raytrace", "shading": "flat"},
}
rays = json.loads(explain(slab, 40, 20).to_json())["rays"]
primary = rays[0]
inside = next(r for r in rays if r["kind"] == "refracted" and r["depth"] == 1)
d1, d2 = np.array(primary["direction"]), np.array(inside["direction"])
theta1, theta2 = np.arccos(abs(d1[1])), np.arccos(abs(d2[1]))
print(f"θ1 = {np.degrees(theta1):.2f}°, θ2 = {np.degrees(theta2):.2f}°")
assert abs(np.sin(theta1) - 1.5 * np.sin(theta2)) < 1e-9  # n₁ = 1 outside, n₂ = 1.5 inside
p0, p1 = np.array(primary["hit"]["point"]), np.array(inside["hit"]["point"])
shift = np.linalg.norm(np.cross(p1 - p0, d1))
assert abs(shift - 0.5 * np.sin(theta1 - theta2) / np.cos(theta2)) < 1e-4
print(f"lateral shift {shift:.4f}")

# %% [markdown]
# ## Fresnel: how much is reflected, by angle
# Fresnel's equations give the reflected share `R` of unpolarised light; the rest, `T = 1 − R`,
# goes through. Glass reflects 4 % head on (`f0 = ((n − 1)/(n + 1))²`) and everything at grazing
# incidence. Schlick's `f0 + (1 − f0)(1 − cos θ)⁵` follows the exact curve closely from outside;
# from inside the glass the exact curve reaches 1 at the critical angle, 41.8°.

# %%
angles = np.linspace(0.0, 89.9, 300)
cosines = np.cos(np.radians(angles))
entering = [fresnel_dielectric(c, 1.5) for c in cosines]
leaving = [fresnel_dielectric(c, 1.0 / 1.5) for c in cosines]
schlick = [schlick_fresnel(c, f0_from_ior(1.5)) for c in cosines]
figure = Figure(figsize=(6.0, 3.6), layout="constrained")
ax = figure.subplots()
ax.plot(angles, entering, label="exact, air → glass")
ax.plot(angles, schlick, "--", label="Schlick, air → glass")
ax.plot(angles, leaving, label="exact, glass → air")
ax.axvline(np.degrees(np.arcsin(1 / 1.5)), color="grey", lw=0.8)
ax.set_xlabel("angle of incidence (degrees)")
ax.set_ylabel("reflected share R")
ax.legend()
lesson.save(figure, "fresnel")
assert abs(entering[0] - 0.04) < 1e-12 and leaving[-1] == 1.0
critical = angles[np.argmax(np.array(leaving) == 1.0)]
assert abs(critical - np.degrees(np.arcsin(1 / 1.5))) < 0.5

# %% [markdown]
# ## A glass sphere over a checkerboard
# Several objects at once: the tracer takes a list of objects, each with its material (the scene
# file's `[mesh]` is one such object). A floor whose faces alternate two materials, a glass
# sphere (ior 1.5) and a mirror sphere. Through the glass the checkerboard appears upside down
# and shrunk: the sphere acts as a lens.

# %%
scene = load_scene(
    {
        "image": {"width": lesson.size, "height": lesson.size, "background": [0.55, 0.7, 0.9]},
        "camera": {"eye": [0.0, 1.6, 3.6], "target": [0.0, 0.4, 0.0]},
        "lights": [
            {"type": "ambient", "intensity": 0.3},
            {"type": "point", "position": [2.0, 4.0, 3.0], "intensity": 0.9},
        ],
        "render": {"method": "raytrace", "shadows": True, "max_depth": 6},
    }
)
squares = 8
board = plane(size=6.0, subdivisions=squares)
to_floor = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # +z up → +y up
quad = np.arange(len(board.faces)) // 2
checker = (quad // squares + quad % squares) % 2
material = dict(scene.material)
dark, light = {**material, "color": [0.1, 0.1, 0.12]}, {**material, "color": [0.9, 0.9, 0.85], "ks": 0.1}
glass = {**material, "color": [1.0, 1.0, 1.0], "transparency": 0.92, "ior": 1.5, "ks": 0.6}
mirror = {**material, "color": [0.9, 0.9, 0.9], "reflectivity": 0.8}
objects = [
    TracedObject(
        "mesh",
        (dark, light),
        vertices=board.vertices @ to_floor.T,
        normals=board.normals @ to_floor.T,
        faces=board.faces,
        face_material=checker,
    ),
    TracedObject("sphere", (glass,), centre=np.array([-0.55, 0.7, 0.3]), radius=0.7),
    TracedObject("sphere", (mirror,), centre=np.array([1.0, 0.5, -0.6]), radius=0.5),
]
color, fragments = trace_scene(scene, objects)
image = framebuffer(color, fragments, scene).color
no_bounce, _ = trace_scene(scene.with_values({"render.max_depth": 0}), objects)
lesson.save(
    image_grid(
        [[framebuffer(no_bounce, fragments, scene).color, image]],
        [["max_depth 0: local light only", "max_depth 6: reflection and refraction"]],
    ),
    "glass_and_mirror",
)
assert np.abs(color - no_bounce).max() > 0.2  # the bounces change what the spheres show

# %% [markdown]
# ## Exercise 2: total internal reflection
# A sphere never reflects totally: a ray that got in meets the far side at the angle it entered
# by, always below the critical angle. A right-angled prism does: a ray entering the front face
# head-on meets the long face from inside at 45°, more than glass's 41.8°, and is reflected
# whole (`R = 1`, no refracted ray) — how binoculars fold their light path. With ior 1.40 the
# critical angle is 45.6° and the ray gets out.

# %%
corners = [(-1.0, 0.5), (1.0, 0.5), (1.0, -1.5)]  # the prism's cross-section in (x, z)
vertices = [[x, y, z] for y in (-1.0, 1.0) for x, z in corners]
faces = [[0, 1, 2], [3, 4, 5]] + [
    f for a, b in ((0, 1), (1, 2), (2, 0)) for f in ([a, b, b + 3], [a, b + 3, a + 3])
]
corner = np.array(vertices)
for f in faces:  # counter-clockwise seen from outside: the normal points away from the middle
    normal = np.cross(corner[f[1]] - corner[f[0]], corner[f[2]] - corner[f[0]])
    if np.dot(normal, corner[f].mean(axis=0) - corner.mean(axis=0)) < 0:
        f[1], f[2] = f[2], f[1]
for ior in (1.5, 1.40):
    prism = {
        "image": {"width": 33, "height": 33},
        "camera": {"eye": [0.0, 0.0, 5.0], "projection": "orthographic", "height": 4.0},
        "mesh": {"vertices": vertices, "faces": faces},
        "material": {"transparency": 1.0, "ior": ior, "ks": 0.0},
        "render": {"method": "raytrace", "shading": "flat"},
    }
    tree = json.loads(explain(prism, 16, 16).to_json())["rays"]
    inside = next(r for r in tree if r["kind"] == "refracted" and r["depth"] == 1)
    fresnel = inside["hit"]["fresnel"]
    critical = np.degrees(np.arcsin(1.0 / ior))
    incidence = np.degrees(np.arccos(fresnel["cos_incident"]))
    print(
        f"ior {ior}: critical angle {critical:.1f}°, hit at {incidence:.1f}°,"
        f" R = {fresnel['R']:.3f}, total internal reflection: {fresnel['total_internal_reflection']}"
    )
    assert fresnel["total_internal_reflection"] == (critical < 45.0)
    assert abs(fresnel["R"] + fresnel["T"] - 1.0) < 1e-12
