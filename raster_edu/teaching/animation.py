"""A turntable: the object spun once about the vertical axis, saved as an animation.

The format follows the extension: ``.gif``, ``.png`` (animated PNG) or ``.webp``, written by
Pillow, or ``.mp4`` (H.264) with the ``video`` extra (imageio-ffmpeg). Pillow writes an animation
from all of its frames, so each frame is turned into its 8-bit image as soon as it is rendered
and a turntable holds one float frame and the finished 8-bit ones; that total is checked against
the memory budget (:mod:`raster_edu.scene.budget`) before the first frame is drawn. An MP4 is
streamed to ffmpeg frame by frame and holds none.
"""

from __future__ import annotations

import os
from collections.abc import Iterator

import numpy as np
from PIL import Image
from tqdm.auto import tqdm

from raster_edu.core.errors import SceneError
from raster_edu.core.images import atomic_path, to_uint8
from raster_edu.render import apply_overrides, render
from raster_edu.scene.budget import check_kept_frames
from raster_edu.scene.schema import load_scene
from raster_edu.scene.validation import as_int, as_number

# Extension -> Pillow format of an animation; a GIF keeps one palette byte per pixel, the others
# three (RGB).
ANIMATION_FORMATS = {
    ".gif": ("GIF", 1),
    ".png": ("PNG", 3),
    ".apng": ("PNG", 3),
    ".webp": ("WEBP", 3),
    ".mp4": ("MP4", 0),
}


def check_animation_path(path: str | os.PathLike, field: str = "turntable output") -> tuple[str, int]:
    """``(Pillow format, bytes kept per pixel)`` for an animation written to ``path``."""
    extension = os.path.splitext(os.fspath(path))[1].lower()
    if extension not in ANIMATION_FORMATS:
        raise SceneError(
            f"{field}: {os.fspath(path)!r} must end in {', '.join(ANIMATION_FORMATS)} (an animation format)"
        )
    return ANIMATION_FORMATS[extension]


def turntable_frames(scene, frames: int = 36, **overrides) -> list[np.ndarray]:
    """``frames`` renders, the mesh turned by ``360°/frames`` more about y each time."""
    return list(
        _frames(apply_overrides(load_scene(scene), overrides), as_int(frames, "turntable.frames", 1, 3600))
    )


def _frames(scene, frames: int) -> Iterator[np.ndarray]:
    start = scene.mesh["rotate_deg"]
    for k in tqdm(range(frames), desc="turntable", leave=False):
        turned = [start[0], start[1] + 360.0 * k / frames, start[2]]
        yield render(scene.with_values({"mesh.rotate_deg": turned})).color


def turntable(scene, path: str | os.PathLike, frames: int = 36, fps: float = 12.0, **overrides) -> None:
    """Write the turntable as a looping animation at ``fps`` frames per second (atomically)."""
    # A GIF stores each frame's duration in hundredths of a second, as a 16-bit number.
    fps = as_number(fps, "turntable.fps", minimum=0.1, maximum=100.0)
    kind, kept_bytes = check_animation_path(path)
    frames = as_int(frames, "turntable.frames", 1, 3600)
    scene = apply_overrides(load_scene(scene), overrides)
    check_kept_frames(scene, frames, "turntable.frames", bytes_per_pixel=kept_bytes)
    if kind == "MP4":
        _write_mp4(scene, path, frames, fps)
        return
    pictures = [_picture(image, kind) for image in _frames(scene, frames)]
    with atomic_path(path) as temporary:
        pictures[0].save(
            temporary,
            format=kind,
            save_all=True,
            append_images=pictures[1:],
            duration=round(1000.0 / fps),
            loop=0,
        )


def _picture(image: np.ndarray, kind: str) -> Image.Image:
    """One frame as Pillow will store it (a GIF's frames as 256-colour palette images)."""
    picture = Image.fromarray(to_uint8(image))
    return picture.quantize(256) if kind == "GIF" else picture


def _write_mp4(scene, path: str | os.PathLike, frames: int, fps: float) -> None:
    """Stream the frames to ffmpeg (H.264 in yuv420p, which needs an even width and height)."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise SceneError(
            f"turntable output: {os.fspath(path)!r}: an MP4 needs imageio-ffmpeg "
            '(pip install -e ".[video]"); .gif, .png and .webp need nothing more'
        ) from None
    width, height = scene.size
    if width % 2 or height % 2:
        raise SceneError(f"image: {width}x{height}: an MP4 needs an even width and height")
    with atomic_path(path) as temporary:
        writer = imageio_ffmpeg.write_frames(temporary, (width, height), fps=fps, macro_block_size=1)
        writer.send(None)  # starts ffmpeg
        try:
            for image in _frames(scene, frames):
                writer.send(np.ascontiguousarray(to_uint8(image)))
        finally:
            writer.close()
