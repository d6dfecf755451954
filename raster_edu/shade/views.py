"""What a render shows: the colour, one term or one light of it, or a diagnostic buffer.

``[render] output`` (or ``render(scene, output=...)``, or ``--output`` on the command line):

- ``color``: the lit image (the default);
- ``ambient``, ``diffuse``, ``specular``: one term of the lighting equation, unclamped, so the
  three add up to ``color`` wherever ``color`` does not clamp;
- ``light:N``: the share of scene light N alone (its ambient term if it is an ambient light),
  so the ``light:N`` views of all lights also add up to ``color``;
- ``normals``: the shading normal at each evaluation point as a colour, ``(N + 1) / 2``;
- ``depth``: the z-buffer's window depth (grey; 1 = far plane, also where nothing was drawn);
- ``face_id``: a fixed colour per face, to see the triangles and the clipper's work.

The lighting views pass through tone mapping and gamma like ``color``; ``normals``, ``depth``
and ``face_id`` are data, shown as they are.

Tone mapping (``tone_mapping = "reinhard"``) compresses values above 1 before gamma instead of
clipping them: Reinhard's operator ``c / (1 + c)``, per channel (Reinhard et al., 2002,
"Photographic tone reproduction for digital images"). The lighting is then evaluated without
its clamp at 1, so that there is something above 1 to compress.
"""

from __future__ import annotations

import numpy as np

from raster_edu.raster.rasterize import Fragments
from raster_edu.shade.lighting import (
    OUT_AMBIENT,
    OUT_COLOR,
    OUT_DIFFUSE,
    OUT_NORMALS,
    OUT_RADIANCE,
    OUT_SPECULAR,
)

KERNEL_OUTPUTS = {
    "ambient": OUT_AMBIENT,
    "diffuse": OUT_DIFFUSE,
    "specular": OUT_SPECULAR,
    "normals": OUT_NORMALS,
}
BUFFER_OUTPUTS = ("depth", "face_id")  # read off the rasterizer's record: no lighting needed
DATA_OUTPUTS = ("normals", "depth", "face_id", "ambient_occlusion")  # not light: no tone mapping, no gamma


def kernel_output(render: dict, clamp: bool = True) -> int:
    """The ``OUT_*`` id the shading kernels compute for a validated ``[render]`` table.

    ``clamp=False`` is the ``no_clamp`` mistake: the colour leaves the kernels unclamped, as it
    does for tone mapping, and nothing downstream clamps it either."""
    output = render["output"]
    if output in KERNEL_OUTPUTS:
        return KERNEL_OUTPUTS[output]
    if output == "color" and render["tone_mapping"] == "none" and clamp:
        return OUT_COLOR
    return OUT_RADIANCE  # one light's share, or colour that tone mapping will compress


def face_colors(count: int) -> np.ndarray:
    """``(count, 3)`` a fixed, well-spread colour per face index, channels in [0.25, 1].

    Knuth's multiplicative hash (``f · 2654435761 mod 2³²``) scatters neighbouring indices over
    the 24 colour bits, so adjacent faces rarely look alike; the floor keeps faces off black.
    """
    hashed = (np.arange(count, dtype=np.uint64) * np.uint64(2654435761)) % np.uint64(2**32)
    channels = np.stack([(hashed >> np.uint64(shift)) & np.uint64(255) for shift in (16, 8, 0)], axis=1)
    return 0.25 + 0.75 * channels.astype(np.float64) / 255.0


def buffer_image(output: str, fragments: Fragments) -> np.ndarray:
    """``(H, W, 3)`` the ``depth`` or ``face_id`` view of the rasterizer's record."""
    if output == "depth":
        return np.repeat(fragments.depth[..., None], 3, axis=-1)
    if output != "face_id":
        raise ValueError(f"render.output: {output!r} is not one of {', '.join(BUFFER_OUTPUTS)}")
    face_id = fragments.face_id
    image = np.zeros(face_id.shape + (3,))
    covered = face_id >= 0
    if np.any(covered):
        image[covered] = face_colors(int(face_id.max()) + 1)[face_id[covered]]
    return image


def tone_map(color: np.ndarray, mode: str) -> np.ndarray:
    """``mode = "reinhard"``: ``c / (1 + c)`` per channel (1 is reached only at infinity);
    ``"none"``: unchanged (the caller clips to [0, 1])."""
    if mode == "reinhard":
        return color / (1.0 + color)
    if mode != "none":
        raise ValueError(f"render.tone_mapping: {mode!r} is not none or reinhard")
    return color
