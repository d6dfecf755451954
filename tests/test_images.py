"""Writing a command's files: all of them or none, in the format their extension names, and errors
about the caller's path (never the temporary)."""

import errno
import os

import numpy as np
import pytest
from PIL import Image

from raster_edu.core import images
from raster_edu.core.errors import SceneError

GREY = np.full((4, 6, 3), 0.5, dtype=np.float32)


def leftovers(folder):
    return [name for name in os.listdir(folder) if name.startswith(".raster_edu-")]


@pytest.mark.parametrize(
    "name, format_", [("a.png", "PNG"), ("a.jpg", "JPEG"), ("a.JPEG", "JPEG"), ("a.tif", "TIFF")]
)
def test_the_extension_chooses_the_format(tmp_path, name, format_):
    path = tmp_path / name
    images.save_image(path, GREY)
    with Image.open(path) as written:
        assert written.format == format_ and written.size == (6, 4)
        # JPEG is lossy; every format keeps a flat grey within a step or two.
        assert np.abs(np.asarray(written.convert("RGB"), dtype=int) - 128).max() <= 2


@pytest.mark.parametrize("name", ["out.txt", "out", "out.npy", "out.xbm"])
def test_an_extension_pillow_cannot_write_is_refused_before_any_file(tmp_path, name):
    with pytest.raises(SceneError, match=r"^-o: .*cannot write an image as") as caught:
        images.check_image_path(tmp_path / name, "-o")
    assert caught.value.field == "-o"
    with pytest.raises(SceneError, match=r"cannot write an image as"):
        images.save_image(tmp_path / name, GREY)
    assert os.listdir(tmp_path) == []


def test_one_failing_writer_changes_none_of_the_files(tmp_path):
    first, second = tmp_path / "a.png", tmp_path / "b.npy"
    first.write_bytes(b"old a")

    def disk_full(temporary):
        with open(temporary, "wb") as handle:
            handle.write(b"half")
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OSError, match="No space left on device") as caught:
        images.write_all({first: images.image_writer(first, GREY), second: disk_full})
    assert caught.value.filename == str(second)  # the caller's path, not the temporary
    assert first.read_bytes() == b"old a" and not second.exists() and leftovers(tmp_path) == []


def test_an_unwritable_folder_is_reported_with_the_callers_path(tmp_path):
    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        if os.access(folder, os.W_OK):
            pytest.skip("running as a user who can write anywhere")
        with pytest.raises(OSError) as caught:
            images.save_image(folder / "x.png", GREY)
        assert caught.value.filename == str(folder / "x.png") and ".raster_edu-" not in str(caught.value)
    finally:
        folder.chmod(0o700)


def test_a_proc_path_names_the_callers_file():
    with pytest.raises(OSError) as caught:
        images.save_image("/proc/x.png", GREY)
    assert caught.value.filename == "/proc/x.png" and ".raster_edu-" not in str(caught.value)


def test_outputs_must_not_be_inputs_or_each_other(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("")
    link = tmp_path / "link.png"
    link.symlink_to(scene)
    with pytest.raises(SceneError, match=r"^-o: .*s\.toml' is the input .*s\.toml'"):
        images.check_distinct({"-o": scene}, [scene])
    with pytest.raises(SceneError, match=r"^-o: .*link\.png' is the input"):
        images.check_distinct({"-o": link}, [scene])
    with pytest.raises(SceneError, match=r"^--npy: .*x\.png' is also the -o output"):
        images.check_distinct({"-o": tmp_path / "x.png", "--npy": tmp_path / "sub" / ".." / "x.png"}, [])
    images.check_distinct({"-o": tmp_path / "x.png", "--npy": tmp_path / "x.npy"}, [scene])


def test_a_folder_is_not_an_output_file(tmp_path):
    with pytest.raises(SceneError, match=r"^-o: .* is a folder; give a file name"):
        images.check_output_path(tmp_path, "-o")
