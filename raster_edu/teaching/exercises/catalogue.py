"""The exercises: what a student writes, what it is graded against, and on which inputs.

Each :class:`Exercise` names the one function a student writes (its exact parameters), the
library function it must agree with (``reference``: the renderer's own code wherever the
renderer has that step as a function of its own), the inputs it is tried on (random ones from a
fixed seed, then the edge cases where a slip shows: ties on an edge, N·L < 0, grazing angles),
a hint for each kind of slip, and the picture the checker draws with the student's function
plugged in (:mod:`raster_edu.teaching.exercises.pictures`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from raster_edu.raster.edges import edge_bias, edge_value
from raster_edu.scene.transforms import perspective
from raster_edu.shade.microfacet import ggx, schlick_fresnel
from raster_edu.shade.reflection import blinn_phong, reflect

SEED = 12  # the cases are the same on every run, so "the first failing input" is reproducible


@dataclass(frozen=True)
class Exercise:
    """One exercise. ``cases()`` gives argument tuples; ``reference(*args)`` the right answer;
    ``kind`` says how answers compare: ``"scalar"`` and ``"vector"`` to 1e-9 (relative to the
    size of the answer), ``"bool"`` exactly."""

    name: str
    lesson: str
    function: str
    parameters: tuple[str, ...]
    task: str
    reference: Callable
    cases: Callable[[], list[tuple]]
    kind: str
    hint: str
    picture: str | None


def _rng() -> np.random.Generator:
    return np.random.default_rng(SEED)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _edge_cases() -> list[tuple]:
    rng = _rng()
    cases = [
        (1, 1, 5, 2, 2, 4),
        (1, 1, 5, 2, 3, 1.5),
        (0, 0, 4, 0, 2, -1),
        (0, 0, 0, 4, 1, 2),
        (2, 2, 2, 2, 5, 1),
    ]
    cases += [tuple(rng.integers(-20, 20, 6).astype(float)) for _ in range(60)]
    cases += [tuple(rng.uniform(-5, 5, 6)) for _ in range(60)]
    # Points exactly on the line through a and b (E = 0): a tie the top-left rule must settle.
    for _ in range(20):
        ax, ay, dx, dy = rng.integers(-8, 8, 4).astype(float)
        t = float(rng.integers(-3, 4))
        cases.append((ax, ay, ax + dx, ay + dy, ax + t * dx, ay + t * dy))
    return cases


def _top_left_cases() -> list[tuple]:
    rng = _rng()
    directions = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1), (3, -0.5), (-3, 0.5)]
    cases = [(0.0, 0.0, float(dx), float(dy)) for dx, dy in directions]
    cases += [tuple(rng.integers(-6, 6, 4).astype(float)) for _ in range(60)]
    return [case for case in cases if case[:2] != case[2:]]


def _top_left(ax, ay, bx, by) -> bool:
    return edge_bias(ax, ay, bx, by) == 0


def _barycentric(ax, ay, bx, by, cx, cy, px, py):
    area = edge_value(ax, ay, bx, by, cx, cy)
    return (
        edge_value(bx, by, cx, cy, px, py) / area,
        edge_value(cx, cy, ax, ay, px, py) / area,
        edge_value(ax, ay, bx, by, px, py) / area,
    )


def _barycentric_cases() -> list[tuple]:
    rng = _rng()
    cases = [(0, 0, 4, 0, 0, 4, 0, 0), (0, 0, 4, 0, 0, 4, 2, 2), (0, 0, 4, 0, 0, 4, 4 / 3, 4 / 3)]
    cases += [(0, 0, 4, 0, 0, 4, 5, 5), (0, 0, 0, 4, 4, 0, 1, 1)]  # outside; clockwise corners
    while len(cases) < 80:
        case = tuple(rng.uniform(-10, 10, 8))
        if abs(edge_value(*case[:6])) > 1.0:
            cases.append(case)
    return cases


def _perspective(b0, b1, b2, w0, w1, w2, f0, f1, f2):
    # The rasterizer interpolates attr/w and 1/w with the screen-space weights, then divides.
    return (b0 * f0 / w0 + b1 * f1 / w1 + b2 * f2 / w2) / (b0 / w0 + b1 / w1 + b2 / w2)


def _perspective_cases() -> list[tuple]:
    rng = _rng()
    cases = [
        (1 / 3, 1 / 3, 1 / 3, 1, 1, 1, 0, 3, 6),
        (0.5, 0.5, 0.0, 1, 9, 1, 0, 1, 5),
        (1, 0, 0, 2, 5, 9, 7, 1, 1),
    ]
    for _ in range(80):
        b = rng.dirichlet([1, 1, 1])
        cases.append((*b, *rng.uniform(0.2, 50, 3), *rng.uniform(-5, 5, 3)))
    return cases


def _window_depth(distance, near, far):
    clip = perspective(60.0, 1.0, near, far) @ np.array([0.0, 0.0, -distance, 1.0])
    return 0.5 * clip[2] / clip[3] + 0.5


def _depth_cases() -> list[tuple]:
    rng = _rng()
    cases = [(0.1, 0.1, 100.0), (100.0, 0.1, 100.0), (2 * 100 * 0.1 / 100.1, 0.1, 100.0), (1.0, 1.0, 10.0)]
    for _ in range(60):
        near = float(rng.uniform(0.01, 2))
        far = near + float(rng.uniform(0.5, 500))
        cases.append((float(rng.uniform(near, far)), near, far))
    return cases


def _near_clip(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    t = (a[2] + a[3]) / ((a[2] + a[3]) - (b[2] + b[3]))
    return a + t * (b - a)


def _near_clip_cases() -> list[tuple]:
    rng = _rng()
    cases = [
        ([0, 0, 1, 2], [0, 0, -3, -1]),
        ([1, 2, -0.5, 1], [1, -2, -4, 2]),
        ([0.5, 0.5, 0.0, 0.1], [-1, 1, -2, 1]),
    ]
    while len(cases) < 60:
        a, b = rng.uniform(-5, 5, 4), rng.uniform(-5, 5, 4)
        if (a[2] + a[3]) * (b[2] + b[3]) < -0.01:  # one inside (z ≥ −w), one outside
            cases.append((a.tolist(), b.tolist()))
    return cases


def _directions(count: int) -> list[tuple]:
    """``(n, l, v)`` triples: random, then the edge cases — light below the horizon (N·L < 0),
    exactly on it (N·L = 0), grazing, the viewer below the horizon, the mirror direction."""
    rng = _rng()
    n = np.array([0.0, 0.0, 1.0])
    s = np.sqrt(0.5)
    special = [
        (n, _unit([0.6, 0, 0.8]), _unit([-0.6, 0, 0.8])),  # mirror: N·H = 1
        (n, _unit([0.3, 0, -0.9]), _unit([0, 0, 1])),  # light behind the surface
        (n, np.array([1.0, 0, 0]), _unit([-0.5, 0, 0.5])),  # light on the horizon: N·L = 0
        (n, _unit([1, 0, 0.02]), _unit([-1, 0, 0.02])),  # grazing light and viewer
        (n, _unit([0, s, s]), _unit([0.2, -0.3, -0.9])),  # the viewer below the horizon
        (n, _unit([0.1, 0.2, 0.9]), _unit([-0.3, 0.9, -0.1])),
    ]
    cases = [tuple(np.array(x) for x in triple) for triple in special]
    while len(cases) < count:
        cases.append(tuple(_unit(rng.normal(size=3)) for _ in range(3)))
    return cases


def _blinn_phong_cases() -> list[tuple]:
    rng = _rng()
    return [(n, l, v, float(rng.choice([1, 8, 32, 100.5]))) for n, l, v in _directions(120)]


def _reflect_cases() -> list[tuple]:
    return [(l, n) for n, l, _ in _directions(60)]


def _schlick_cases() -> list[tuple]:
    rng = _rng()
    cases = [(1.0, 0.04), (0.0, 0.04), (-0.3, 0.04), (0.5, 1.0), (1e-3, 0.9), (1.0, 0.0)]
    return cases + [(float(rng.uniform(0, 1)), float(rng.uniform(0, 1))) for _ in range(60)]


def _ggx_cases() -> list[tuple]:
    rng = _rng()
    cases = [(1.0, 0.5), (0.0, 0.5), (-0.2, 0.3), (1.0, 1.0), (0.7, 1e-2), (1e-3, 0.2)]
    return cases + [(float(rng.uniform(0, 1)), float(rng.uniform(0.02, 1))) for _ in range(60)]


EXERCISES = {
    exercise.name: exercise
    for exercise in (
        Exercise(
            "edge-function",
            "01",
            "edge",
            ("ax", "ay", "bx", "by", "px", "py"),
            "the edge function of the edge a→b at p: positive when p is left of a→b (counter-clockwise), "
            "zero on the line",
            edge_value,
            _edge_cases,
            "scalar",
            "E_ab(p) = (bx − ax)(py − ay) − (by − ay)(px − ax); check the sign with a = (0,0), b = (1,0), "
            "p = (0,1)",
            "coverage",
        ),
        Exercise(
            "top-left",
            "01",
            "is_top_left",
            ("ax", "ay", "bx", "by"),
            "True if the edge a→b of a counter-clockwise triangle is a top or a left edge (window y up)",
            _top_left,
            _top_left_cases,
            "bool",
            "y points up: a left edge runs downwards (dy < 0); a top edge is horizontal and runs towards −x",
            "coverage",
        ),
        Exercise(
            "barycentric",
            "01",
            "barycentric",
            ("ax", "ay", "bx", "by", "cx", "cy", "px", "py"),
            "the barycentric weights (wa, wb, wc) of p in the triangle a, b, c (they sum to 1)",
            _barycentric,
            _barycentric_cases,
            "vector",
            "wa is the edge function of the edge b→c at p over the triangle's own E_ab(c); the sign cancels",
            "barycentric",
        ),
        Exercise(
            "perspective-correct",
            "02",
            "interpolate",
            ("b0", "b1", "b2", "w0", "w1", "w2", "f0", "f1", "f2"),
            "the perspective-correct value of an attribute f at a pixel with screen-space weights b and "
            "clip-space w at the corners",
            _perspective,
            _perspective_cases,
            "scalar",
            "f/w and 1/w vary linearly on the screen, f does not: interpolate both and divide",
            "perspective",
        ),
        Exercise(
            "window-depth",
            "02",
            "window_depth",
            ("distance", "near", "far"),
            "the window depth in [0, 1] that the OpenGL perspective matrix gives a point `distance` in front "
            "of the eye",
            _window_depth,
            _depth_cases,
            "scalar",
            "z_ndc = (f + n)/(f − n) − 2fn / ((f − n)·distance), window depth = (z_ndc + 1)/2",
            "depth",
        ),
        Exercise(
            "near-clip",
            "03",
            "clip_near",
            ("a", "b"),
            "the clip-space point [x, y, z, w] where the edge a→b crosses the near plane z = −w",
            _near_clip,
            _near_clip_cases,
            "vector",
            "z + w is the signed distance to the near plane and is linear along the edge; interpolate all "
            "four coordinates (w too) with the t that makes it zero — not the t of z alone",
            "near-clip",
        ),
        Exercise(
            "reflect",
            "07",
            "reflect",
            ("l", "n"),
            "the mirror direction R of the unit vector l (towards the light) about the unit normal n",
            reflect,
            _reflect_cases,
            "vector",
            "R = 2 (N·L) N − L; L points away from the surface, so R does too",
            "phong",
        ),
        Exercise(
            "blinn-phong",
            "07",
            "specular",
            ("n", "l", "v", "shininess"),
            "the Blinn-Phong specular factor max(N·H, 0)^shininess with H = normalize(L + V), "
            "0 where N·L ≤ 0",
            blinn_phong,
            _blinn_phong_cases,
            "scalar",
            "normalise H, clamp N·H at 0 before the power, and return 0 when N·L ≤ 0 (no highlight from a "
            "light behind the surface)",
            "blinn-phong",
        ),
        Exercise(
            "schlick",
            "09",
            "fresnel",
            ("cos_theta", "f0"),
            "Schlick's Fresnel reflectance f0 + (1 − f0)(1 − cos θ)^5, cos θ clamped to [0, 1]",
            schlick_fresnel,
            _schlick_cases,
            "scalar",
            "at normal incidence (cos θ = 1) the answer is f0; at grazing (cos θ = 0) it is 1; "
            "clamp cos θ first",
            "schlick",
        ),
        Exercise(
            "ggx",
            "09",
            "ggx",
            ("n_dot_h", "alpha"),
            "the GGX (Trowbridge-Reitz) normal distribution D = α² / (π ((N·H)²(α² − 1) + 1)²), "
            "0 for N·H ≤ 0",
            ggx,
            _ggx_cases,
            "scalar",
            "square α once (α² inside), square the bracket, keep the π, and return 0 for N·H ≤ 0",
            "ggx",
        ),
    )
}
