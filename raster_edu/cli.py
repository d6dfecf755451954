"""The ``raster-edu`` command line.

Each sub-command is one function ``cmd_<name>(args)``; :func:`build_parser` wires them up.
Bad input of any kind (a scene key, a flag, a missing file) prints one line and exits 2,
and writes no file.
"""

from __future__ import annotations

import argparse
import os
import sys

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

from raster_edu.images import save_npy, save_png
from raster_edu.render import render
from raster_edu.scene import load_scene
from raster_edu.shading import SHADING_MODES


class UsageError(ValueError):
    """A command-line mistake; reported like a bad scene value."""


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one line on stderr and exit code 2 (no usage dump)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n")


def parse_value(text: str):
    """A command-line value as the scene would hold it: a TOML literal (``64``, ``[1, 2, 3]``,
    ``true``) where it is one, else the text itself (``gouraud``)."""
    try:
        return tomllib.loads(f"value = {text}")["value"]
    except tomllib.TOMLDecodeError:
        return text


def parse_size(text: str) -> tuple[int, int]:
    """``"640x480"`` → ``(640, 480)``."""
    width, sep, height = text.lower().partition("x")
    if not sep or not width.isdigit() or not height.isdigit():
        raise UsageError(f"--size: {text!r} must look like WIDTHxHEIGHT, e.g. 512x512")
    return int(width), int(height)


def render_overrides(args) -> dict:
    """Keyword overrides for :func:`raster_edu.render` from the common flags."""
    overrides = {}
    for key in ("shading", "model"):
        if getattr(args, key, None) is not None:
            overrides[key] = getattr(args, key)
    if getattr(args, "size", None):
        overrides["width"], overrides["height"] = parse_size(args.size)
    return overrides


def check_output(path: str | None, flag: str) -> None:
    """Fail before any work if an output could not be written (so no partial set of files)."""
    if path is not None and not os.path.isdir(os.path.dirname(os.path.abspath(path))):
        raise UsageError(f"{flag}: folder of {path!r} does not exist")


def cmd_render(args) -> None:
    check_output(args.output, "--output")
    check_output(args.npy, "--npy")
    frame = render(load_scene(args.scene), **render_overrides(args))
    save_png(args.output, frame.color)
    if args.npy:
        save_npy(args.npy, frame.color)
    print(f"wrote {args.output}" + (f" and {args.npy}" if args.npy else ""))


def cmd_compare(args) -> None:
    from raster_edu.plotting import compare, save_figure

    check_output(args.output, "--output")
    scene = load_scene(args.scene)
    overrides = render_overrides(args)
    if overrides:
        scene = scene.with_values(
            {(f"image.{k}" if k in ("width", "height") else f"render.{k}"): v for k, v in overrides.items()}
        )
    values = [parse_value(v.strip()) for v in args.values.split(";")] if args.values else None
    figure = compare(scene, vary=args.vary, values=values, differences=args.differences)
    save_figure(figure, args.output)
    print(f"wrote {args.output}")


def cmd_example(args) -> None:
    # Imported here: the worked examples are built on the package, not part of its core.
    from worked_examples.run import run

    print(run(args.name, as_json=args.json, figure_path=args.figure))


def add_render_flags(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--shading", choices=sorted(SHADING_MODES), help="override [render] shading")
    parser.add_argument("--model", help="override [render] model (reflection model)")
    parser.add_argument("--size", metavar="WxH", help="override the image size, e.g. 512x512")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="raster-edu", description="An educational software rasterizer.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = commands.add_parser("render", help="render a scene to a PNG")
    p.add_argument("scene", help="scene TOML file")
    p.add_argument("-o", "--output", required=True, help="PNG file to write")
    p.add_argument("--npy", help="also save the float32 colour array (H, W, 3), row 0 = top")
    add_render_flags(p)
    p.set_defaults(run=cmd_render)

    p = commands.add_parser("compare", help="render variants side by side (matplotlib figure)")
    p.add_argument("scene", help="scene TOML file")
    p.add_argument("-o", "--output", required=True, help="figure file to write (PNG, PDF, SVG)")
    p.add_argument("--vary", default="shading", help="what to vary: shading, model or a dotted scene key")
    p.add_argument("--values", help="values separated by ; (default for shading: lambert;gouraud;phong)")
    p.add_argument("--differences", action="store_true", help="add difference heatmaps")
    add_render_flags(p)
    p.set_defaults(run=cmd_compare)

    p = commands.add_parser("example", help="list the worked examples, or solve one step by step")
    p.add_argument("name", nargs="?", help="the example to solve (omit to list them)")
    p.add_argument("--json", action="store_true", help="print the solution as JSON")
    p.add_argument("--figure", metavar="PNG", help="also render the example's scene to this figure")
    p.set_defaults(run=cmd_example)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # argparse already printed its one-line usage error
        return int(exit_.code or 0)
    try:
        args.run(args)
    except BrokenPipeError:  # output piped into `head` and closed early: not an error
        sys.stderr.close()
        return 0
    except (ValueError, OSError) as error:
        print(f"raster-edu: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
