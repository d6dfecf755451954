"""Matching parameters across reflection models, so that a side-by-side comparison is fair.

A Phong exponent, a Blinn-Phong exponent, a Gaussian ``m`` and a Beckmann or GGX roughness all
set how wide the highlight is, but on different scales. :func:`match_parameter` converts one into
another and says how. Two methods:

- ``"half-maximum"`` (default): equal *half-width at half maximum* of the highlight lobe,
  measured as the angle δ between N and H where the lobe has fallen to half its peak:

  ==================  ======================================  =========================
  lobe                shape in δ = ∠(N, H)                    δ at half maximum
  ==================  ======================================  =========================
  blinn-phong         cosⁿδ                                   acos(2^(−1/n))
  phong               cosⁿψ, ψ = ∠(R, V) ≈ 2δ                 ½ acos(2^(−1/n))
  gaussian            exp(−(δ/m)²)                            m √(ln 2)
  torrance-sparrow    D(δ)/D(0) = exp(−(δ/m)²)                m √(ln 2)
  beckmann            D(δ) / D(0)                             root of tan²δ/m² + 4 ln cos δ = ln 2
  ggx                 D(δ) / D(0)                             acos √((1 − √2 α²)/(1 − α²))
  ==================  ======================================  =========================

  Phong's ψ counts half because, with the viewer near the mirror direction, H turns half as far
  as V (exact in the plane of incidence). The normalised variants have the same shapes.
- ``"classic"``: the rules of thumb ``n_blinn = 4 · n_phong`` (the same small-angle argument)
  and ``m = α = √(2 / (n_blinn + 2))`` (Walter et al. 2007, §5.2, for Beckmann; GGX takes the same
  value, its peak ``D(0) = 1/(π α²)`` then equals Beckmann's).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

# Which model parameter each lobe's value is (the key in the scene's [material] table).
LOBES = {
    "phong": "shininess",
    "blinn-phong": "shininess",
    "phong-normalized": "shininess",
    "blinn-phong-normalized": "shininess",
    "gaussian": "m",
    "torrance-sparrow": "roughness",
    "beckmann": "roughness",
    "ggx": "roughness",
}
METHODS = ("half-maximum", "classic")
GGX_MAX_ALPHA = 2.0**-0.25  # above it D never falls to half its peak within the hemisphere


@dataclass(frozen=True)
class Match:
    """A matched parameter: ``value`` for the target lobe and ``how`` it was matched (a sentence)."""

    value: float
    how: str


def _shape(lobe: str) -> str:
    """The lobe shape behind a name: the normalised variants share their model's shape, and
    Torrance-Sparrow's facets are the Gaussian lobe (in D; its F and G vary slowly)."""
    return "gaussian" if lobe == "torrance-sparrow" else lobe.removesuffix("-normalized")


def half_width(lobe: str, value: float) -> float:
    """δ (radians) between N and H where ``lobe`` with parameter ``value`` falls to half its peak."""
    shape = _shape(lobe)
    if shape in ("phong", "blinn-phong"):
        if value <= 0:
            raise ValueError(f"{lobe}.shininess: {value!r} must be > 0 (exponent 0 has no half maximum)")
        width = np.arccos(2.0 ** (-1.0 / value))
        return width / 2.0 if shape == "phong" else width
    if not 0.0 < value <= 1.0:
        raise ValueError(f"{lobe}.{LOBES[lobe]}: {value!r} must be in (0, 1]")
    if shape == "gaussian":
        return value * np.sqrt(np.log(2.0))
    if shape == "ggx":
        if value >= GGX_MAX_ALPHA:
            raise ValueError(f"ggx.roughness: {value!r} must be < {GGX_MAX_ALPHA:.4f} to have a half maximum")
        a2 = value * value
        return np.arccos(np.sqrt((1.0 - np.sqrt(2.0) * a2) / (1.0 - a2)))
    return _beckmann_half_width(value)


def _beckmann_half_width(m: float) -> float:
    """δ where Beckmann's ``D(δ)/D(0) = exp(−tan²δ/m²)/cos⁴δ`` is ½.

    In ``t = tan²δ`` (and ``1/cos²δ = 1 + t``) the condition is
    ``f(t) = t/m² − 2 ln(1 + t) − ln 2 = 0``. ``f(0) = −ln 2``, f is convex and grows without
    bound, so it has exactly one root ``t > 0``, and f is increasing wherever it is positive.
    Newton's method started at a point where ``f > 0`` therefore steps down to the root
    monotonically, never overshooting it; it stops when a step no longer makes progress.
    """
    m2 = m * m

    def f(t):
        return t / m2 - 2.0 * np.log1p(t) - np.log(2.0)

    t = 1.0
    while f(t) <= 0.0:
        t *= 2.0
    for _ in range(200):
        step = f(t) / (1.0 / m2 - 2.0 / (1.0 + t))
        if not step > 0.0:  # converged: rounding leaves f(t) at 0 or a hair below it
            break
        t -= step
    return float(np.arctan(np.sqrt(t)))


def from_half_width(lobe: str, delta: float) -> float:
    """The parameter of ``lobe`` whose half maximum lies ``delta`` radians from N (the inverse
    of :func:`half_width`); a ValueError when no parameter of that lobe is that wide."""
    shape = _shape(lobe)
    degrees = np.degrees(delta)
    limits = {"phong": np.pi / 4, "gaussian": np.sqrt(np.log(2.0)), "beckmann": np.pi / 2, "ggx": np.pi / 2}
    if shape in limits and delta >= limits[shape]:
        raise ValueError(
            f"{lobe}: no {LOBES[lobe]} gives a lobe {degrees:.3g}° wide at half maximum "
            f"(at most {np.degrees(limits[shape]):.3g}°)"
        )
    if shape in ("phong", "blinn-phong"):
        width = 2.0 * delta if shape == "phong" else delta
        return float(-np.log(2.0) / np.log(np.cos(width)))
    if shape == "gaussian":
        return float(delta / np.sqrt(np.log(2.0)))
    c = np.cos(delta) ** 2
    if shape == "ggx":
        return float(np.sqrt((1.0 - c) / (np.sqrt(2.0) - c)))
    return float(np.tan(delta) / np.sqrt(np.log(2.0) - 4.0 * np.log(np.cos(delta))))


def _classic(value: float, source: str, target: str) -> tuple[float, str]:
    """The rules of thumb, through the Blinn exponent; returns the value and the rules used."""
    shapes = (_shape(source), _shape(target))
    if "gaussian" in shapes:
        raise ValueError("method: 'classic' has no rule for gaussian; use 'half-maximum'")
    if value <= 0:
        raise ValueError(f"{source}.{LOBES[source]}: {value!r} must be > 0")
    microfacet = ("beckmann", "ggx")
    rules = []
    if "phong" in shapes:
        rules.append("n_blinn = 4 n_phong")
    if any(shape in microfacet for shape in shapes):
        both = all(shape in microfacet for shape in shapes)
        rules.append("GGX α = Beckmann m" if both else "m = α = √(2/(n_blinn + 2))")
    blinn = {"phong": 4.0 * value, "blinn-phong": value}.get(shapes[0], 2.0 / value**2 - 2.0)
    if shapes[1] == "phong":
        return blinn / 4.0, " and ".join(rules)
    if shapes[1] == "blinn-phong":
        return blinn, " and ".join(rules)
    if blinn <= 0:
        raise ValueError(f"{source}.{LOBES[source]}: {value!r} is too rough for the classic rule")
    return float(np.sqrt(2.0 / (blinn + 2.0))), " and ".join(rules)


def match_parameter(value: float, source: str, target: str, method: str = "half-maximum") -> Match:
    """The ``target`` lobe's parameter that matches ``source``'s ``value``.

    ``source`` and ``target`` are names in :data:`LOBES` (``"phong"``, ``"blinn-phong"``, their
    ``-normalized`` variants, ``"gaussian"``, ``"beckmann"``, ``"ggx"``); ``method`` is
    ``"half-maximum"`` or ``"classic"`` (see the module docstring).

    >>> match_parameter(32, "phong", "blinn-phong", method="classic").value
    128.0
    """
    for field, lobe in (("source", source), ("target", target)):
        if lobe not in LOBES:
            raise ValueError(f"{field}: {lobe!r} is not one of {', '.join(LOBES)}")
    if method not in METHODS:
        raise ValueError(f"method: {method!r} is not one of {', '.join(METHODS)}")
    value = float(value)
    if not np.isfinite(value):
        raise ValueError(f"{source}.{LOBES[source]}: {value!r} must be finite")
    named_in = f"{source} {LOBES[source]} = {value:.4g}"
    if method == "classic":
        matched, rule = _classic(value, source, target)
        how = f"{target} {LOBES[target]} = {matched:.4g} matches {named_in} by the rule of thumb {rule}."
        return Match(float(matched), how)
    delta = half_width(source, value)
    matched = from_half_width(target, delta)
    how = (
        f"{target} {LOBES[target]} = {matched:.4g} matches {named_in}: both highlights fall to half "
        f"their peak {np.degrees(delta):.3g}° from the peak, measured as the angle between N and H."
    )
    return Match(matched, how)


def model_lobe(model: str, material: Mapping) -> str | None:
    """The highlight lobe of reflection ``model`` as :data:`LOBES` names it (Cook-Torrance's is its
    ``distribution``), or None for a model without one (Lambert, Oren-Nayar, Ward, Lafortune)."""
    if model == "cook-torrance":
        return material["distribution"]
    return model if model in LOBES else None


def switch_model(scene, model: str, method: str = "half-maximum", index: int | None = None) -> tuple:
    """``(scene', match)``: ``scene`` (a :class:`raster_edu.scene.schema.Scene`) with ``render.model``
    set to ``model`` and the new model's highlight parameter matched to the current one's; with
    ``index``, object ``index`` of a scene of ``[[objects]]`` gets ``model`` as its own instead.

    The old model's other parameters are dropped (:meth:`~raster_edu.scene.schema.Scene.with_values`).
    ``match`` is the :class:`Match`, or None where either model has no highlight lobe (Lambert,
    Oren-Nayar, Ward, Lafortune, whose lobes are a list) or no
    parameter of the new one is as wide (the new model then keeps its default).
    """
    prefix = "material." if index is None else f"objects.{index}.material."
    switched = scene.with_values({"render.model" if index is None else f"{prefix}model": model})
    material, old = (
        (scene.material, scene.render["model"]) if index is None else scene.object_materials()[index]
    )
    new_material = switched.material if index is None else switched.objects[index]["material"]
    source = model_lobe(old, material)
    target = model_lobe(model, new_material)
    if source is None or target is None:
        return switched, None
    try:
        match = match_parameter(material[LOBES[source]], source, target, method)
        return switched.with_values({f"{prefix}{LOBES[target]}": match.value}), match
    except ValueError:  # too wide or too narrow for the new model's parameter range
        return switched, None
