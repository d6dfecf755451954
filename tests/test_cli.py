"""The raster-edu command line: outputs, and one-line errors with exit code 2 and no file."""

import os
import subprocess
import sys

import numba
import numpy as np
import pytest
from PIL import Image

from raster_edu import load_scene, render
from raster_edu.cli import main

SCENE = """
[image]
width = 40
height = 30
[mesh]
primitive = "icosphere"
subdivisions = 2
[camera]
eye = [0.0, 1.0, 3.0]
"""


@pytest.fixture
def scene_file(tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text(SCENE)
    return path


def test_render_writes_png_and_npy_matching_the_api(scene_file, tmp_path, capsys):
    png, npy = tmp_path / "out.png", tmp_path / "out.npy"
    assert main(["render", str(scene_file), "-o", str(png), "--npy", str(npy), "--shading", "gouraud"]) == 0
    expected = render(load_scene(scene_file), shading="gouraud").color
    array = np.load(npy)
    assert array.dtype == np.float32 and array.shape == (30, 40, 3)
    np.testing.assert_array_equal(array, expected)
    pixels = np.asarray(Image.open(png))
    np.testing.assert_array_equal(pixels, np.round(expected * 255).astype(np.uint8))
    assert "wrote" in capsys.readouterr().out


def test_size_override(scene_file, tmp_path):
    png = tmp_path / "small.png"
    assert main(["render", str(scene_file), "-o", str(png), "--size", "24x16"]) == 0
    assert Image.open(png).size == (24, 16)


def test_compare_writes_a_figure(scene_file, tmp_path):
    fig = tmp_path / "fig.png"
    assert main(["compare", str(scene_file), "-o", str(fig), "--differences"]) == 0
    assert Image.open(fig).size[0] > 300


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--size", "big"], "--size"),
        (["--model", "glossy"], "--model: invalid choice: 'glossy' (choose from 'lambert', 'phong'"),
        (["--shading", "toon"], "invalid choice"),
    ],
)
def test_bad_flags_are_one_line_exit_2_and_write_nothing(scene_file, tmp_path, extra, message):
    out = tmp_path / "never.png"
    result = subprocess.run(
        [sys.executable, "-m", "raster_edu.cli", "render", str(scene_file), "-o", str(out), *extra],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in result.stderr
    assert not out.exists()


def test_bad_scene_value_keeps_an_existing_output(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[material]\nshininess = -3.0\n")
    out = tmp_path / "keep.png"
    out.write_bytes(b"precious")
    assert main(["render", str(bad), "-o", str(out)]) == 2
    assert out.read_bytes() == b"precious"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".raster_edu-")] == []


def test_missing_output_folder(scene_file, tmp_path, capsys):
    assert main(["render", str(scene_file), "-o", str(tmp_path / "no" / "such" / "dir.png")]) == 2
    assert "does not exist" in capsys.readouterr().err


@pytest.mark.skipif(numba.config.DISABLE_JIT, reason="nothing is compiled without the JIT")
def test_a_compile_is_announced_once_and_a_cached_run_says_nothing(tmp_path):
    # A fresh, empty kernel cache: the worked example compiles the helpers it calls.
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    command = [sys.executable, "-m", "raster_edu.cli", "example", "phong-triangle"]
    first = subprocess.run(command, env=env, capture_output=True, text=True, check=True)
    assert first.stderr.count("compiling the kernels") == 1
    second = subprocess.run(command, env=env, capture_output=True, text=True, check=True)
    assert second.stderr == "" and second.stdout == first.stdout


def test_bad_input_with_a_cold_cache_is_still_one_line(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    command = [
        sys.executable,
        "-m",
        "raster_edu.cli",
        "render",
        "missing.toml",
        "-o",
        str(tmp_path / "x.png"),
    ]
    result = subprocess.run(command, env=env, capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("raster-edu: error:")


# --------------------------------------------------------------------------------------------
# Outputs: never over an input, all of them or none, errors about the user's paths


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("raster-edu: error: ") and "Traceback" not in err, err
    return err


def test_an_output_that_is_an_input_or_the_other_output_is_refused(tmp_path, capsys):
    mesh = tmp_path / "m.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    scene = tmp_path / "s.toml"
    scene.write_text('[mesh]\nfile = "m.obj"\n[image]\nwidth = 8\nheight = 8\n')
    before = {path: path.read_bytes() for path in (mesh, scene)}
    assert main(["render", str(scene), "-o", str(scene)]) == 2
    assert "s.toml' is the input" in one_error_line(capsys)
    assert main(["render", str(scene), "-o", str(tmp_path / "sub" / ".." / "m.obj")]) == 2
    assert "is the input" in one_error_line(capsys)
    assert main(["render", str(scene), "-o", str(tmp_path / "x.png"), "--npy", str(tmp_path / "x.png")]) == 2
    assert "--npy: " in one_error_line(capsys)
    assert {path: path.read_bytes() for path in (mesh, scene)} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.obj", "s.toml"]


def test_a_failing_second_output_leaves_the_first_untouched(scene_file, tmp_path, capsys, monkeypatch):
    png = tmp_path / "out.png"
    assert main(["render", str(scene_file), "-o", str(png), "--npy", "/proc/x.npy"]) == 1
    assert "'/proc/x.npy'" in capsys.readouterr().err and not png.exists()
    (tmp_path / "folder.npy").mkdir()
    assert main(["render", str(scene_file), "-o", str(png), "--npy", str(tmp_path / "folder.npy")]) == 2
    assert "is a folder" in one_error_line(capsys) and not png.exists()

    png.write_bytes(b"an older, good file")

    def full_disk(array):
        def write(temporary):
            with open(temporary, "wb") as handle:
                handle.write(b"\x93NUMPY")
            raise OSError(28, "No space left on device")

        return write

    monkeypatch.setattr("raster_edu.cli.npy_writer", full_disk)
    npy = tmp_path / "out.npy"
    assert main(["render", str(scene_file), "-o", str(png), "--npy", str(npy)]) == 1
    err = capsys.readouterr().err
    assert f"{str(npy)!r}: No space left on device" in err and err.count("\n") == 1
    assert png.read_bytes() == b"an older, good file" and not npy.exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".raster_edu-")] == []


def test_errors_name_the_users_path_not_a_temporary(scene_file, tmp_path, capsys):
    assert main(["render", str(scene_file), "-o", "/proc/x.png"]) == 1
    err = capsys.readouterr().err
    assert "'/proc/x.png'" in err and ".raster_edu-" not in err
    assert main(["render", str(scene_file), "-o", str(tmp_path)]) == 2
    assert f"-o: {str(tmp_path)!r} is a folder" in one_error_line(capsys)


@pytest.mark.parametrize("name, format_", [("out.jpg", "JPEG"), ("out.webp", "WEBP"), ("out.tiff", "TIFF")])
def test_the_output_format_follows_the_extension(scene_file, tmp_path, name, format_):
    assert main(["render", str(scene_file), "-o", str(tmp_path / name)]) == 0
    with Image.open(tmp_path / name) as image:
        assert image.format == format_ and image.size == (40, 30)


def test_an_extension_that_is_not_an_image_is_refused(scene_file, tmp_path, capsys):
    assert main(["render", str(scene_file), "-o", str(tmp_path / "out.txt")]) == 2
    assert "-o: " in one_error_line(capsys) and list(tmp_path.iterdir()) == [scene_file]


# --------------------------------------------------------------------------------------------
# One line, naming the right thing


@pytest.mark.parametrize(
    "argv, message",
    [
        (["render", "{scene}", "-o", "{out}", "--size", "²x²"], "--size: '²x²' must look like WIDTHxHEIGHT"),
        (["lesson", "run", "²"], "lesson: '²' is not a lesson number"),
        (["lesson", "run", "12", "--size", "16x16"], "--size: 16x16: the lessons need at least 24x24"),
        (["lesson", "run", "all", "--size", "16x16"], "the lessons need at least"),
        (["lesson", "run", "05", "--size", "64x48"], "the lessons render square images"),
        (["compare", "{scene}", "-o", "{out}", "--vary", ""], "--vary: give what to vary"),
        (["compare", "{scene}", "-o", "{out}", "--values", "[" * 3000 + "]" * 3000], "--values: "),
        (["render", "{scene}", "-o", "{out}", "--model", "glossy"], "invalid choice: 'glossy'"),
        (["view", "--size", "big"], "--size: 'big' must look like WIDTHxHEIGHT"),
    ],
)
def test_usage_mistakes_are_one_line_naming_the_flag(scene_file, tmp_path, capsys, argv, message):
    argv = [a.format(scene=scene_file, out=tmp_path / "out.png") for a in argv]
    assert main(argv) == 2
    assert message in one_error_line(capsys)
    assert not (tmp_path / "out.png").exists()


def test_a_bad_lesson_size_variable_is_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("RASTER_EDU_LESSON_SIZE", "abc")
    assert main(["lesson", "run", "01", "--out", str(tmp_path)]) == 2
    assert "RASTER_EDU_LESSON_SIZE: 'abc' is not a whole number" in one_error_line(capsys)


def test_a_huge_value_is_not_echoed_back_whole(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text("[material]\ncolor = [" + ", ".join(["1.0"] * 200_000) + "]\n")
    assert main(["render", str(scene), "-o", str(tmp_path / "x.png")]) == 2
    err = one_error_line(capsys)
    assert err.startswith("raster-edu: error: material.color: ") and len(err) < 500


def test_a_bug_inside_the_package_is_not_reported_as_bad_input(scene_file, tmp_path, monkeypatch):
    def broken(*args, **kwargs):
        raise ValueError("an internal mistake")

    monkeypatch.setattr("raster_edu.cli.render", broken)
    with pytest.raises(ValueError, match="an internal mistake"):
        main(["render", str(scene_file), "-o", str(tmp_path / "x.png")])


def test_view_without_a_display_says_so(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view"]) == 2
    assert "view: no display" in one_error_line(capsys)


# --------------------------------------------------------------------------------------------
# Conventions: --version, bare usage, choices in --help


def test_version_bare_usage_and_choices_in_help(capsys):
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"raster-edu {version('raster_edu')}"
    import raster_edu

    assert raster_edu.__version__ == version("raster_edu")
    assert main([]) == 0
    listing = capsys.readouterr().out
    assert listing.startswith("usage: raster-edu") and "render" in listing and "turntable" in listing
    assert main(["render", "--help"]) == 0
    help_text = " ".join(capsys.readouterr().out.split())
    assert "cook-torrance" in help_text and "gouraud" in help_text and "light:N" in help_text
    assert "WIDTHxHEIGHT" in help_text


def test_size_is_width_x_height_in_every_subcommand():
    from raster_edu.cli import build_parser

    parser = build_parser()
    for command in ("render", "compare", "explain", "view", "lesson", "turntable"):
        sub = parser._subparsers._group_actions[0].choices[command]
        size = next(action for action in sub._actions if "--size" in action.option_strings)
        assert size.metavar == "WxH" and size.type is None, command


# --------------------------------------------------------------------------------------------
# Ctrl-C and SIGTERM: one line, exit 130 / 143, no temporary file

# Over ten seconds of shading on two cores, in chunks of 16 rows of 512 pixels lit by 64 samples
# (under a tenth of a second each): long enough to interrupt, short chunks to stop between.
SLOW_SCENE = """
[image]
width = 512
height = 8192
[mesh]
primitive = "plane"
[camera]
eye = [0.0, 0.0, 2.0]
[[lights]]
type = "area"
position = [0.0, 0.0, 1.0]
normal = [0.0, 0.0, -1.0]
samples = 256  # long enough that the render is still running when the signal comes
"""


def test_ctrl_c_stops_a_long_render_within_a_second(tmp_path):
    import signal
    import time

    scene = tmp_path / "slow.toml"
    scene.write_text(SLOW_SCENE)
    process = subprocess.Popen(
        [sys.executable, "-m", "raster_edu.cli", "render", str(scene), "-o", str(tmp_path / "x.png")],
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(6.0)  # imports, loading the kernels, and well into the shading
    assert process.poll() is None, "the render should still be running"
    sent = time.monotonic()
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    stopped = time.monotonic() - sent
    lines = [line for line in err.splitlines() if "compiling the kernels" not in line]
    assert process.returncode == 130 and lines == ["raster-edu: interrupted"], err
    # About half a second on two idle cores; the bound leaves room for a machine at load 8. The
    # render itself would run for a minute or more.
    assert stopped < 3.0, f"took {stopped:.2f} s to stop"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["slow.toml"]


@pytest.mark.parametrize(
    "signal_name, code, word", [("SIGTERM", 143, "terminated"), ("SIGINT", 130, "interrupted")]
)
def test_a_signal_during_the_save_leaves_no_temporary(
    scene_file, tmp_path, monkeypatch, capsys, signal_name, code, word
):
    import signal
    import time

    from raster_edu.core import images

    def interrupted_writer(path, image):
        write = images.image_writer(path, image)

        def half_then_signal(temporary):
            write(temporary)
            os.kill(os.getpid(), getattr(signal, signal_name))
            time.sleep(5)  # the handler raises before this ends

        return half_then_signal

    monkeypatch.setattr("raster_edu.cli.image_writer", interrupted_writer)
    out = tmp_path / "out.png"
    out.write_bytes(b"an older, good file")
    assert main(["render", str(scene_file), "-o", str(out), "--npy", str(tmp_path / "x.npy")]) == code
    assert capsys.readouterr().err == f"raster-edu: {word}\n"
    assert out.read_bytes() == b"an older, good file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.png", "scene.toml"]
