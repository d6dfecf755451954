"""The turntable writes the animation its extension names, frame by frame."""

import sys

import numpy as np
import pytest
from PIL import Image

from raster_edu import SceneError, render
from raster_edu.cli import main
from raster_edu.teaching.animation import turntable

CUBE = {
    "image": {"width": 24, "height": 16},
    "mesh": {"primitive": "cube", "size": 1.0, "rotate_deg": [20, 0, 0]},
}


@pytest.mark.parametrize("name, format_", [("spin.gif", "GIF"), ("spin.png", "PNG"), ("spin.webp", "WEBP")])
def test_pillow_animations_by_extension(tmp_path, name, format_):
    path = tmp_path / name
    turntable(CUBE, path, frames=4, fps=10)
    with Image.open(path) as animation:
        assert animation.format == format_ and animation.n_frames == 4 and animation.size == (24, 16)
        if format_ == "PNG":  # lossless: frame 0 is the scene itself
            first = np.asarray(animation.convert("RGB"))
            np.testing.assert_array_equal(first, np.round(render(CUBE).color * 255).astype(np.uint8))


def test_mp4_is_streamed_to_ffmpeg(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    import imageio_ffmpeg

    path = tmp_path / "spin.mp4"
    assert main(["turntable", "-", "-o", str(path)]) == 2  # a missing scene: nothing written
    scene = tmp_path / "s.toml"
    scene.write_text("[mesh]\nprimitive = 'cube'\n[image]\nwidth = 32\nheight = 24\n")
    assert main(["turntable", str(scene), "-o", str(path), "--frames", "6", "--fps", "12"]) == 0
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    frames = list(reader)
    assert meta["size"] == (32, 24) and len(frames) == 6 and meta["fps"] == pytest.approx(12)
    with pytest.raises(SceneError, match=r"^image: 33x24: an MP4 needs an even width and height"):
        turntable(scene, tmp_path / "odd.mp4", frames=2, width=33)


def test_mp4_without_imageio_ffmpeg_says_what_to_install(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    with pytest.raises(SceneError, match=r"an MP4 needs imageio-ffmpeg \(pip install"):
        turntable(CUBE, tmp_path / "spin.mp4", frames=2)
    assert list(tmp_path.iterdir()) == []
