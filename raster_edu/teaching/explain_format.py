"""Explain one pixel, in words: the readable report behind ``str(explain(...))``.

:func:`raster_edu.teaching.explain.explain` collects the renderer's numbers at one pixel as a nested dict
of plain values; :func:`format_explanation` turns that dict into lines a student can follow from
coverage (edge functions, barycentrics) through the lighting equation to the framebuffer value.
Only formatting lives here; every number comes from the explanation's data.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PixelReport:
    """One pixel's record, as data: ``data`` holds plain numbers and lists (``json.dumps``-able),
    ``data["color"]`` the final pixel value. Subclasses say how ``str()`` words it."""

    data: dict

    @property
    def color(self) -> np.ndarray:
        """(3,) float32, the rendered pixel value."""
        return np.asarray(self.data["color"], dtype=np.float32)

    def to_json(self) -> str:
        return json.dumps(self.data, indent=2)


def _vec(values) -> str:
    return "(" + ", ".join(f"{v:.4f}" for v in values) + ")"


def format_explanation(data: dict) -> str:
    """A readable report of :func:`explain`'s data."""
    px = data["pixel"]
    lines = [f"pixel x={px['x']} (column), y={px['y']} (row from the top); window row {px['window_row']}"]
    if data["face"] is None:
        lines.append("no triangle covers this pixel: background " + _vec(data["background"]))
        lines.append("color " + _vec(data["color"]))
        return "\n".join(lines)
    obj = data["object"]
    merged = f", face {obj['mesh_face']} of the objects merged" if obj["mesh_face"] != data["face"] else ""
    lines.append(
        f"covered by face {data['face']} of {obj['name']}{merged} (vertices {data['corners']}), "
        f"window depth {data['depth']:.6f}"
    )
    cov = data["coverage"]
    if cov["clipped"]:
        lines.append("  " + cov["note"])
    else:
        lines.append(
            f"  twice the area (1/256-pixel units): {cov['area2_fixed_point']}"
            + (" (back face)" if cov["back_face"] else "")
        )
        for edge in cov["edges"]:
            kind = "top/left" if edge["top_or_left"] else "other"
            verdict = (
                "inside"
                if edge["value"] > 0
                else (
                    "on the edge: " + ("drawn" if edge["passes"] else "not drawn")
                    if edge["value"] == 0
                    else "outside"
                )
            )
            lines.append(
                f"  edge opposite corner {edge['opposite_corner']}: E = {edge['value']} "
                f"({kind} edge) -> {verdict}"
            )
        lines.append("  barycentrics, screen-space (affine):  " + _vec(cov["barycentric_affine"]))
        lines.append("  barycentrics, perspective-correct:    " + _vec(cov["barycentric_perspective"]))
    lines.append("  barycentrics the shader used:         " + _vec(data["barycentric_used"]))
    lines.append(f"shading {data['shading']}: lit {data['where_shaded']}; reflection model {data['model']}")
    shaded = data["kernel_returns"]
    for point in data["points"]:
        lines.append(
            f"  at {point['at']}: P = {_vec(point['position'])}, N = {_vec(point['normal'])}, "
            f"V = {_vec(point['V'])}"
        )
        lines.extend(_light_lines(light) for light in point["lights"])
        lines.append(
            f"    ambient {_vec(point['ambient_term'])} + diffuse {_vec(point['diffuse_sum'])} "
            f"+ specular {_vec(point['specular_sum'])}"
        )
        lines.append(f"    = {_vec(point['sum'])}; the kernel returns {_vec(point['shaded'])} ({shaded})")
    if "interpolated_color" in data:
        lines.append("  blended vertex colours: " + _vec(data["interpolated_color"]))
    if "ambient_occlusion" in data:
        lines.append(ambient_occlusion_line(data["ambient_occlusion"]))
    lines.append(f"color (output {data['output']}; {data['framebuffer']}) " + _vec(data["color"]))
    return "\n".join(lines)


def _light_lines(light: dict) -> str:
    """One light's share at one point; an area-light sample gets one compact line."""
    if "sample" in light:
        return (
            f"    {light['light']} sample {light['sample'] + 1}/{light['samples']}: "
            f"N.L = {light['N.L']:.4f}, emission cos {light['emission_cos']:.4f}, "
            f"attenuation {light['attenuation']:.4f}, shadow {light['shadow']:.3f} -> "
            f"diffuse {_vec(light['diffuse_term'])}, specular {_vec(light['specular_term'])}"
        )
    spot = f"spot {light['spot']:.4f}"
    if "angle_from_axis_deg" in light:
        spot += (
            f" ({light['angle_from_axis_deg']:.2f} deg off the axis; "
            f"inner {light['inner_deg']:g}, outer {light['outer_deg']:g})"
        )
    return "\n".join(
        [
            f"    {light['light']}: L = {_vec(light['L'])}, R = {_vec(light['R'])}, H = {_vec(light['H'])}",
            f"      N.L = {light['N.L']:.4f}, R.V = {light['R.V']:.4f}, N.H = {light['N.H']:.4f}; "
            f"attenuation {light['attenuation']:.4f}, {spot}",
            f"      shadow {light['shadow']:.3f}: {light['shadow_test']}",
            f"      diffuse factor {light['diffuse_factor']:.4f} -> term {_vec(light['diffuse_term'])}; "
            f"specular factor {light['specular_factor']:.4f} -> term {_vec(light['specular_term'])}",
        ]
    )


def ambient_occlusion_line(ao: dict) -> str:
    """The AO factor on the ambient term, in words (raster and ray-traced explanations)."""
    return (
        f"ambient occlusion ({ao['kind']}) {ao['ao']:.4f}: {_vec(ao['before'])} - (1 - {ao['ao']:.4f}) x "
        f"ambient {_vec(ao['ambient_term'])} = {_vec(ao['after'])}"
    )
