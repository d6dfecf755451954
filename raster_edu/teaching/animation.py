"""A turntable: the object spun once about the vertical axis, saved as an animated GIF."""

from __future__ import annotations

import os

import numpy as np
from PIL import Image
from tqdm.auto import tqdm

from raster_edu.core.images import atomic_path, to_uint8
from raster_edu.render import apply_overrides, render
from raster_edu.scene.schema import load_scene
from raster_edu.scene.validation import as_int, as_number


def turntable_frames(scene, frames: int = 36, **overrides) -> list[np.ndarray]:
    """``frames`` renders, the mesh turned by ``360°/frames`` more about y each time."""
    frames = as_int(frames, "turntable.frames", 1, 3600)
    scene = apply_overrides(load_scene(scene), overrides)
    start = scene.mesh["rotate_deg"]
    images = []
    for k in tqdm(range(frames), desc="turntable", leave=False):
        turned = [start[0], start[1] + 360.0 * k / frames, start[2]]
        images.append(render(scene.with_values({"mesh.rotate_deg": turned})).color)
    return images


def turntable(scene, path: str | os.PathLike, frames: int = 36, fps: float = 12.0, **overrides) -> None:
    """Write the turntable as a looping GIF at ``fps`` frames per second (atomically)."""
    # A GIF stores each frame's duration in hundredths of a second, as a 16-bit number.
    fps = as_number(fps, "turntable.fps", minimum=0.1, maximum=100.0)
    if os.path.splitext(os.fspath(path))[1].lower() != ".gif":
        raise ValueError(f"turntable output: {os.fspath(path)!r} must end in .gif")
    pictures = [Image.fromarray(to_uint8(image)) for image in turntable_frames(scene, frames, **overrides)]
    with atomic_path(path) as temporary:
        pictures[0].save(
            temporary,
            format="GIF",
            save_all=True,
            append_images=pictures[1:],
            duration=round(1000.0 / fps),
            loop=0,
        )
