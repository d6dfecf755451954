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

from raster_edu.core.images import save_npy, save_png
from raster_edu.render import render
from raster_edu.scene.choices import METHODS, SHADING_MODES
from raster_edu.scene.schema import load_scene


class UsageError(ValueError):
    """A command-line mistake; reported like a bad scene value."""


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one line on stderr and exit code 2 (no usage dump)."""

    def error(self, message: str):
        # Sub-command parsers share the program's prefix, so every error line looks the same.
        self.exit(2, f"raster-edu: error: {message}\n")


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
    for key in ("shading", "model", "output", "method"):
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
    check_output(args.out, "-o")
    check_output(args.npy, "--npy")
    frame = render(load_scene(args.scene), **render_overrides(args))
    save_png(args.out, frame.color)
    if args.npy:
        save_npy(args.npy, frame.color)
    print(f"wrote {args.out}" + (f" and {args.npy}" if args.npy else ""))


def cmd_compare(args) -> None:
    from raster_edu.teaching.plotting import compare, save_figure

    check_output(args.out, "-o")
    scene = load_scene(args.scene)
    overrides = render_overrides(args)
    if overrides:
        scene = scene.with_values(
            {(f"image.{k}" if k in ("width", "height") else f"render.{k}"): v for k, v in overrides.items()}
        )
    values = [parse_value(v.strip()) for v in args.values.split(";")] if args.values else None
    figure = compare(scene, vary=args.vary, values=values, differences=args.differences, match=args.match)
    save_figure(figure, args.out, dpi=args.dpi)
    print(f"wrote {args.out}")


def cmd_explain(args) -> None:
    from raster_edu.teaching.explain import explain

    explanation = explain(load_scene(args.scene), *args.pixel, **render_overrides(args))
    print(explanation.to_json() if args.json else explanation)


def cmd_view(args) -> None:
    from raster_edu.teaching.viewer import open_viewer

    open_viewer(args.scene, size=args.size)


def cmd_lesson(args) -> None:
    from raster_edu.teaching import course

    if args.action == "copy":
        course.cmd_lesson_copy(args)
        return
    if args.action == "list":
        for lesson in course.lessons():
            print(f"{lesson.number}  {lesson.title}")
        return
    if args.number is None:
        raise UsageError("lesson run: give the lesson number, e.g. raster-edu lesson run 05 (or all)")
    if args.number == "all" and not args.export_ipynb:
        for paths in course.run_all(args.out, size=args.size).values():
            for path in paths:
                print(f"wrote {path}")
        return
    lesson = course.find(args.number)
    if args.export_ipynb:
        print(f"wrote {course.export_ipynb(lesson, args.out)}")
        return
    for path in course.run(lesson, args.out, size=args.size):
        print(f"wrote {path}")


def cmd_turntable(args) -> None:
    from raster_edu.teaching.animation import turntable

    overrides = render_overrides(args)
    turntable(load_scene(args.scene), args.out, frames=args.frames, fps=args.fps, **overrides)
    print(f"wrote {args.out}")


def cmd_example(args) -> None:
    # Imported here: the worked examples are built on the package, not part of its core.
    from worked_examples.run import run

    print(run(args.name, as_json=args.json, figure_path=args.figure))


def add_render_flags(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--shading", choices=sorted(SHADING_MODES), help="override [render] shading")
    parser.add_argument("--model", help="override [render] model (reflection model)")
    parser.add_argument("--method", choices=METHODS, help=f"override [render] method: {', '.join(METHODS)}")
    parser.add_argument("--size", metavar="WxH", help="override the image size, e.g. 512x512")
    parser.add_argument(
        "--output",
        metavar="VIEW",
        help="override [render] output: color, ambient, diffuse, specular, normals, depth, face_id, light:N",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="raster-edu", description="An educational software rasterizer.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = commands.add_parser("render", help="render a scene to a PNG")
    p.add_argument("scene", help="scene TOML file")
    p.add_argument("-o", "--out", required=True, help="PNG file to write")
    p.add_argument("--npy", help="also save the float32 colour array (H, W, 3), row 0 = top")
    add_render_flags(p)
    p.set_defaults(run=cmd_render)

    p = commands.add_parser("compare", help="render variants side by side (matplotlib figure)")
    p.add_argument("scene", help="scene TOML file")
    p.add_argument("-o", "--out", required=True, help="figure file to write (PNG, PDF, SVG)")
    p.add_argument("--vary", default="shading", help="what to vary: shading, model or a dotted scene key")
    p.add_argument("--values", help="values separated by ; (default for shading: flat;gouraud;phong)")
    p.add_argument("--differences", action="store_true", help="add difference heatmaps")
    p.add_argument(
        "--match", action="store_true", help="with --vary model: match the highlight widths across models"
    )
    add_render_flags(p)
    p.add_argument("--dpi", type=int, default=100, help="figure resolution (dots per inch)")
    p.set_defaults(run=cmd_compare)

    p = commands.add_parser("explain", help="every number behind one pixel's colour")
    p.add_argument("scene", help="scene TOML file")
    p.add_argument(
        "--pixel",
        nargs=2,
        type=int,
        required=True,
        metavar=("X", "Y"),
        help="column X from the left, row Y from the TOP (as in the image and frame.color[Y, X])",
    )
    p.add_argument("--json", action="store_true", help="print JSON (the final value is the key color)")
    add_render_flags(p)
    p.set_defaults(run=cmd_explain)

    p = commands.add_parser("view", help="interactive viewer (matplotlib window with widgets)")
    p.add_argument("scene", nargs="?", help="scene TOML file (default: a lit sphere)")
    p.add_argument("--size", type=int, default=256, help="image side in pixels (default 256)")
    p.set_defaults(run=cmd_view)

    p = commands.add_parser(
        "lesson",
        help="list the course lessons, run one, export it as a notebook, or copy them all to a folder",
    )
    p.add_argument("action", choices=["list", "run", "copy"])
    p.add_argument(
        "number", nargs="?", help="run: lesson number, e.g. 05, or all; copy: the folder to copy into"
    )
    p.add_argument("--ipynb", action="store_true", help="copy: also write each lesson as a notebook")
    p.add_argument("--out", default="lesson_output", help="folder for the figures (default lesson_output)")
    p.add_argument("--size", type=int, help="image side for the lesson's renders (smaller is faster)")
    p.add_argument("--export-ipynb", action="store_true", help="write the lesson as a .ipynb into --out")
    p.set_defaults(run=cmd_lesson)

    p = commands.add_parser("turntable", help="an animated GIF of the object spinning about y")
    p.add_argument("scene", help="scene TOML file")
    p.add_argument("-o", "--out", required=True, help="GIF file to write")
    p.add_argument("--frames", type=int, default=36, help="frames per turn (default 36)")
    p.add_argument("--fps", type=float, default=12.0, help="frames per second (default 12)")
    add_render_flags(p)
    p.set_defaults(run=cmd_turntable)

    p = commands.add_parser("example", help="list the worked examples, or solve one step by step")
    p.add_argument("name", nargs="?", help="the example to solve (omit to list them)")
    p.add_argument("--json", action="store_true", help="print the solution as JSON")
    p.add_argument("--figure", metavar="PNG", help="also render the example's scene to this figure")
    p.set_defaults(run=cmd_example)

    from raster_edu.teaching.exercises.checker import add_parser as add_exercise_parser

    add_exercise_parser(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # argparse already printed its one-line usage error
        return int(exit_.code or 0)
    try:
        code = args.run(args)  # None is success; a command may return 1 (exercise check: wrong)
    except BrokenPipeError:  # output piped into `head` and closed early: not an error
        sys.stderr.close()
        return 0
    except (ValueError, OSError) as error:
        print(f"raster-edu: error: {error}", file=sys.stderr)
        return 2
    return code or 0


if __name__ == "__main__":
    sys.exit(main())
