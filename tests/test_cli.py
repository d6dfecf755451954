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
