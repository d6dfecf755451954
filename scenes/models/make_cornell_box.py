"""Writes ../cornell_box.toml: the Cornell box as measured and published by the Cornell Program of
Computer Graphics (the box of 555 units, the 130 × 105 ceiling light, the two blocks, the camera),
turned half a circle about y and moved so that the box is centred on x = z = 0 with the red wall
at −x, the green at +x, and the camera looking down −z, as OpenGL's conventions have it.

    python scenes/models/make_cornell_box.py
"""

from pathlib import Path

import numpy as np

# The published corner coordinates, each quad as four corners (millimetre-like units).
QUADS = {
    "floor": [[552.8, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 559.2], [549.6, 0.0, 559.2]],
    "ceiling": [[556.0, 548.8, 0.0], [556.0, 548.8, 559.2], [0.0, 548.8, 559.2], [0.0, 548.8, 0.0]],
    "back wall": [[549.6, 0.0, 559.2], [0.0, 0.0, 559.2], [0.0, 548.8, 559.2], [556.0, 548.8, 559.2]],
    "green wall": [[0.0, 0.0, 559.2], [0.0, 0.0, 0.0], [0.0, 548.8, 0.0], [0.0, 548.8, 559.2]],
    "red wall": [[552.8, 0.0, 0.0], [549.6, 0.0, 559.2], [556.0, 548.8, 559.2], [556.0, 548.8, 0.0]],
    # 0.1 below the ceiling, so the two do not share a plane
    "light": [[343.0, 548.7, 227.0], [343.0, 548.7, 332.0], [213.0, 548.7, 332.0], [213.0, 548.7, 227.0]],
}
BLOCKS = {
    "short block": [
        [[130.0, 165.0, 65.0], [82.0, 165.0, 225.0], [240.0, 165.0, 272.0], [290.0, 165.0, 114.0]],
        [[290.0, 0.0, 114.0], [290.0, 165.0, 114.0], [240.0, 165.0, 272.0], [240.0, 0.0, 272.0]],
        [[130.0, 0.0, 65.0], [130.0, 165.0, 65.0], [290.0, 165.0, 114.0], [290.0, 0.0, 114.0]],
        [[82.0, 0.0, 225.0], [82.0, 165.0, 225.0], [130.0, 165.0, 65.0], [130.0, 0.0, 65.0]],
        [[240.0, 0.0, 272.0], [240.0, 165.0, 272.0], [82.0, 165.0, 225.0], [82.0, 0.0, 225.0]],
    ],
    "tall block": [
        [[423.0, 330.0, 247.0], [265.0, 330.0, 296.0], [314.0, 330.0, 456.0], [472.0, 330.0, 406.0]],
        [[423.0, 0.0, 247.0], [423.0, 330.0, 247.0], [472.0, 330.0, 406.0], [472.0, 0.0, 406.0]],
        [[472.0, 0.0, 406.0], [472.0, 330.0, 406.0], [314.0, 330.0, 456.0], [314.0, 0.0, 456.0]],
        [[314.0, 0.0, 456.0], [314.0, 330.0, 456.0], [265.0, 330.0, 296.0], [265.0, 0.0, 296.0]],
        [[265.0, 0.0, 296.0], [265.0, 330.0, 296.0], [423.0, 330.0, 247.0], [423.0, 0.0, 247.0]],
    ],
}
# RGB reflectances as commonly derived from the measured spectra; the lamp's radiance as in
# common renderings of the scene.
WHITE, RED, GREEN = [0.725, 0.71, 0.68], [0.63, 0.065, 0.05], [0.14, 0.45, 0.091]
COLORS = {"red wall": RED, "green wall": GREEN}
LIGHT_RADIANCE = [17.0, 12.0, 4.0]


def to_opengl(points):
    """Half a turn about y, then centred: x → 278 − x, z → 279.6 − z."""
    p = np.asarray(points, dtype=float)
    return np.column_stack([278.0 - p[:, 0], p[:, 1], 279.6 - p[:, 2]])


def oriented(quad, towards):
    """The quad's corners ordered counter-clockwise as seen from the side ``towards`` points to."""
    a, b, c = quad[0], quad[1], quad[2]
    normal = np.cross(b - a, c - a)
    return quad if normal @ towards > 0 else quad[::-1]


def fmt(values):
    return "[" + ", ".join(f"{v:g}" for v in values) + "]"


def object_table(name, quads, outward_from=None):
    """One [[objects]] table of quads (two triangles each); faces point into the box, or away from
    ``outward_from`` (a block's centre)."""
    vertices, faces = [], []
    for quad in quads:
        quad = to_opengl(quad)
        centre = quad.mean(axis=0)
        towards = centre - outward_from if outward_from is not None else np.array([0.0, 274.4, 0.0]) - centre
        quad = oriented(quad, towards)
        k = len(vertices)
        vertices.extend(quad)
        faces.extend([[k, k + 1, k + 2], [k, k + 2, k + 3]])
    color = COLORS.get(name, WHITE)
    lines = [f"\n[[objects]]   # {name}", "vertices = [" + ", ".join(fmt(v) for v in vertices) + "]"]
    lines.append("faces = [" + ", ".join(fmt(f) for f in faces) + "]")
    lines.append("[objects.material]")
    lines.append(f"color = {fmt(color)}\nkd = 1.0\nks = 0.0\nka = 0.0")
    if name == "light":
        lines.append(f"emission = {fmt(LIGHT_RADIANCE)}")
    return "\n".join(lines)


HEADER = """# The Cornell box (Cornell Program of Computer Graphics, published geometry; written by
# scenes/models/make_cornell_box.py). Diffuse surfaces lit only by the ceiling lamp's emission:
# render it with render.method = "radiosity" (or `raster-edu render cornell_box.toml`).
# The red wall is at -x, the green at +x; the camera looks down -z through the open side.
[image]
width = 400
height = 400
background = [0.0, 0.0, 0.0]

[camera]
eye = [0.0, 273.0, 1079.6]
target = [0.0, 273.0, 0.0]
fov_y = 39.3077   # 2 atan(0.0125 / 0.035): the published 35 mm lens on a 25 mm film
near = 10.0
far = 3000.0

[render]
method = "radiosity"
gamma = "srgb"
tone_mapping = "reinhard"

[radiosity]
patches = 2000
hemicube = 64
solver = "gauss-seidel"

[[lights]]   # the lamp lights the scene by its emission; no local light
type = "ambient"
intensity = 0.0
"""

parts = [HEADER]
for name, quad in QUADS.items():
    parts.append(object_table(name, [quad]))
for name, quads in BLOCKS.items():
    centre = to_opengl(np.concatenate(quads)).mean(axis=0)
    parts.append(object_table(name, quads, outward_from=centre))
Path(__file__).resolve().parent.parent.joinpath("cornell_box.toml").write_text("\n".join(parts) + "\n")
