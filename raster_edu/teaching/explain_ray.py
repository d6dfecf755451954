"""Explain one ray-traced pixel: its ray tree, from the tracer's own numbers.

``raster-edu explain scene.toml --method raytrace --pixel X Y`` (or ``explain(scene, x, y,
method="raytrace")``) runs the tracing kernel for that one pixel with a log switched on
(:func:`raster_edu.raytrace.trace.trace_pixel`): every ray it traced — primary, reflected,
refracted — with its origin, direction and weight, what it hit (face, t, point, normal), the
lighting equation's terms there, the mirror and transmission weights, the Fresnel split and
what the ray added to the pixel. The rays' additions, divided by the number of samples, sum to
the traced colour; the frame buffer
(background, clamp, gamma) then gives ``frame.color[y, x]``.
"""

from __future__ import annotations

import numpy as np

from raster_edu.gi import ambient as ao_term
from raster_edu.raytrace import tracer as g
from raster_edu.raytrace.trace import trace_pixel
from raster_edu.render import framebuffer
from raster_edu.scene.schema import Scene
from raster_edu.teaching.explain_format import PixelReport, ambient_occlusion_line

KINDS = {g.PRIMARY: "primary", g.REFLECTED: "reflected", g.REFRACTED: "refracted"}


class RayExplanation(PixelReport):
    """The ray tree behind one pixel. data : plain numbers and lists (``json.dumps``-able);
    ``data["rays"]`` in the order traced, ``data["color"]`` the final pixel value."""

    def __str__(self) -> str:
        return format_ray_tree(self.data)


def _vector(row: np.ndarray, column: int) -> list:
    return [float(x) for x in row[column : column + 3]]


def _ray(index: int, row: np.ndarray) -> dict:
    """One logged ray as a dict (see :data:`raster_edu.raytrace.tracer.LOG_WIDTH`)."""
    ray = {
        "index": index,
        "parent": None if row[g.G_PARENT] < 0 else int(row[g.G_PARENT]),
        "kind": KINDS[int(row[g.G_KIND])],
        "depth": int(row[g.G_DEPTH]),
        "sample": int(row[g.G_SAMPLE]),
        "origin": _vector(row, g.G_ORIGIN),
        "direction": _vector(row, g.G_DIRECTION),
        "weight": _vector(row, g.G_WEIGHT),
        "added": _vector(row, g.G_ADDED),
        "hit": None,
    }
    if row[g.G_FACE] < 0:
        return ray
    terms = row[g.G_TERMS : g.G_TERMS + 9].reshape(3, 3)
    cos_t = float(row[g.G_COS_T])
    ray["hit"] = {
        "face": int(row[g.G_FACE]),
        "t": float(row[g.G_T]),
        "point": _vector(row, g.G_POINT),
        "normal": _vector(row, g.G_NORMAL),
        "ambient": terms[0].tolist(),
        "diffuse": terms[1].tolist(),
        "specular": terms[2].tolist(),
        "local": _vector(row, g.G_LOCAL),
        "reflectivity": float(row[g.G_KR]),
        "transparency": float(row[g.G_KT]),
    }
    if row[g.G_KT] > 0.0:
        reflected = float(row[g.G_FRESNEL])
        ray["hit"]["fresnel"] = {
            "n1": float(row[g.G_N1]),
            "n2": float(row[g.G_N2]),
            "cos_incident": float(row[g.G_COS_I]),
            "cos_refracted": cos_t if cos_t >= 0.0 else None,
            "total_internal_reflection": cos_t < 0.0,
            "R": reflected,
            "T": 1.0 - reflected,
        }
    return ray


def weigh_ambient(scene: Scene, ambient: np.ndarray, col: int, row: int, linear, data: dict) -> np.ndarray:
    """The pixel's value with its ambient term weighed by its AO (:mod:`raster_edu.gi.ambient`),
    the same operation on the same numbers as the render; the factor is recorded in ``data``."""
    ao = ao_term.measure(scene)[0][row : row + 1, col : col + 1]
    weighed = ao_term.weigh(np.asarray(linear, dtype=np.float64).reshape(1, 1, 3), ambient, ao)[0, 0]
    data["ambient_occlusion"] = {
        "kind": scene.render["ambient_occlusion"],
        "ao": float(ao[0, 0]),
        "ambient_term": np.broadcast_to(ambient, (1, 1, 3))[0, 0].copy(),
        "before": np.asarray(linear, dtype=np.float64).reshape(3),
        "after": weighed,
    }
    return weighed


def explain_ray(scene: Scene, col: int, row: int) -> RayExplanation:
    """The ray tree of image pixel ``(col, row)`` (row 0 = top) of a validated scene."""
    log, traced, fragments = trace_pixel(scene, col, row)
    weighed = None
    if ao_term.weighs_ambient(scene.render):  # the primary hit's ambient term, as the render weighs it
        ambient = ao_term.traced_ambient(scene, fragments.face_id)
        weighed = {}
        color = weigh_ambient(scene, ambient, col, row, traced[0, 0], weighed).reshape(1, 1, 3)
    frame = framebuffer(traced if weighed is None else color, fragments, scene)
    rays = [_ray(i, r) for i, r in enumerate(log)]
    face = int(fragments.face_id[0, 0])
    data = {
        "pixel": {"x": col, "y": row, "window_row": scene.size[1] - 1 - row},
        "method": "raytrace",
        "samples": scene.render["samples"],
        "max_depth": scene.render["max_depth"],
        "fresnel": scene.render["fresnel"],
        "face": face if face >= 0 else None,
        "depth": float(fragments.depth[0, 0]),
        "rays": rays,
        # each sample's rays add to that sample; the pixel is the samples' mean
        "sum_of_added": (np.sum([r["added"] for r in rays], axis=0) / scene.render["samples"]).tolist(),
        "traced": traced[0, 0].tolist(),
        "color": frame.color[0, 0].tolist(),
    }
    if weighed:
        factor = weighed["ambient_occlusion"]
        data["ambient_occlusion"] = {key: np.asarray(value).tolist() for key, value in factor.items()}
    return RayExplanation(data)


def format_ray_tree(data: dict) -> str:
    """The ray tree as indented lines, one block per ray (children under their parent)."""

    def vec(values) -> str:
        return "(" + ", ".join(f"{v:.4f}" for v in values) + ")"

    px = data["pixel"]
    lines = [
        f"pixel x={px['x']}, y={px['y']} (row from the top): {data['samples']} sample(s), "
        f"max_depth {data['max_depth']}, {data['fresnel']} Fresnel"
    ]
    for ray in data["rays"]:
        pad = "  " * (ray["depth"] + 1)
        lines.append(
            f"{pad}#{ray['index']} {ray['kind']} ray (sample {ray['sample']}, weight {vec(ray['weight'])}) "
            f"from {vec(ray['origin'])} along {vec(ray['direction'])}"
        )
        hit = ray["hit"]
        if hit is None:
            lines.append(f"{pad}  misses everything: adds the background x weight = {vec(ray['added'])}")
            continue
        lines.append(f"{pad}  hits face {hit['face']} at t = {hit['t']:.6f}, point {vec(hit['point'])}")
        lines.append(f"{pad}  N = {vec(hit['normal'])}")
        lines.append(
            f"{pad}  ambient {vec(hit['ambient'])} + diffuse {vec(hit['diffuse'])} + specular "
            f"{vec(hit['specular'])} -> local {vec(hit['local'])}"
        )
        keep = 1.0 - hit["reflectivity"] - hit["transparency"]
        lines.append(
            f"{pad}  reflectivity {hit['reflectivity']:.3f}, transparency {hit['transparency']:.3f}: "
            f"adds {keep:.3f} x weight x local = {vec(ray['added'])}"
        )
        if "fresnel" in hit:
            f = hit["fresnel"]
            bend = (
                "total internal reflection"
                if f["total_internal_reflection"]
                else f"cos θt {f['cos_refracted']:.4f}"
            )
            lines.append(
                f"{pad}  n1 {f['n1']:.3f} -> n2 {f['n2']:.3f}, cos θi {f['cos_incident']:.4f}, {bend}: "
                f"R = {f['R']:.4f}, T = {f['T']:.4f}"
            )
    lines.append(f"sum of what the rays added / samples = traced colour {vec(data['sum_of_added'])}")
    if "ambient_occlusion" in data:
        lines.append(ambient_occlusion_line(data["ambient_occlusion"]))
    lines.append(f"color (frame buffer: background, clamp, gamma) {vec(data['color'])}")
    return "\n".join(lines)
