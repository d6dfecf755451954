"""The ``raster-edu`` command line.

Each sub-command is one function ``cmd_<name>(args)``; :func:`build_parser` wires them up.

Exit codes, as documented in the README:

- 0: done (a bare ``raster-edu`` prints the list of commands);
- 1: a failure while running: an output that could not be written (a full disk, a folder
  without write permission), some other I/O error;
- 2: a usage or input mistake (a flag, a scene value, a missing or unreadable input file), told in
  one line ``raster-edu: error: <field>: ...`` before any work;
- 130 after Ctrl-C, 143 after SIGTERM, in one line.

A command writes all of its files or none (:func:`raster_edu.core.images.write_all`): nothing is
changed by a command that fails, and no temporary file is left behind.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import sys
import threading
from importlib.metadata import version

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

from raster_edu.core.errors import SceneError
from raster_edu.core.images import (
    check_distinct,
    check_image_path,
    check_output_path,
    image_writer,
    npy_writer,
    write_all,
)
from raster_edu.render import render
from raster_edu.scene.choices import AMBIENT_OCCLUSION, ANTIALIASING, METHODS, MODELS, SHADING_MODES
from raster_edu.scene.schema import OUTPUTS, Scene, load_scene

SIZE = re.compile(r"([0-9]{1,5})[xX]([0-9]{1,5})")


class UsageError(SceneError):
    """A command-line mistake; reported like a bad scene value."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that every ``finally`` (temporary files) still runs."""


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one line on stderr and exit code 2 (no usage dump)."""

    def error(self, message: str):
        # Sub-command parsers share the program's prefix, so every error line looks the same.
        self.exit(2, f"raster-edu: error: {message}\n")


def parse_value(text: str, field: str = "--values"):
    """A command-line value as the scene would hold it: a TOML literal (``64``, ``[1, 2, 3]``,
    ``true``) where it is one, else the text itself (``gouraud``)."""
    try:
        return tomllib.loads(f"value = {text}")["value"]
    except tomllib.TOMLDecodeError:
        return text
    except RecursionError:
        raise UsageError(f"{field}: {text[:40]!r}... nests arrays or tables too deeply") from None


def parse_size(text: str, field: str = "--size") -> tuple[int, int]:
    """``"640x480"`` → ``(640, 480)``: ASCII digits only (``int`` would take ``²`` or ``٣``)."""
    found = SIZE.fullmatch(text.strip())
    if found is None or 0 in (width := int(found[1]), height := int(found[2])):
        raise UsageError(f"{field}: {text[:40]!r} must look like WIDTHxHEIGHT, e.g. 512x512")
    return width, height


def square_side(text: str, field: str = "--size") -> int:
    """The side of a ``WxH`` size whose width and height agree (lessons render square images)."""
    width, height = parse_size(text, field)
    if width != height:
        raise UsageError(f"{field}: {text!r}: the lessons render square images; give WxW, e.g. 128x128")
    return width


def render_overrides(args) -> dict:
    """Keyword overrides for :func:`raster_edu.render` from the common flags."""
    flags = ("shading", "model", "output", "method", "antialiasing", "samples", "ambient_occlusion")
    overrides = {key: getattr(args, key) for key in flags if getattr(args, key, None) is not None}
    if getattr(args, "size", None):
        overrides["width"], overrides["height"] = parse_size(args.size)
    return overrides


def input_files(scene_path: str, scene: Scene) -> list[str]:
    """The files a command reads: the scene file and the mesh file it names (never outputs)."""
    files = [scene_path]
    if "file" in scene.mesh:
        files.append(os.path.join(scene.base_dir, scene.mesh["file"]))
    return files


def cmd_render(args) -> None:
    outputs = {"-o": check_output_path(args.out, "-o")}
    if args.npy:
        outputs["--npy"] = check_output_path(args.npy, "--npy")
    scene = load_scene(args.scene)
    check_distinct(outputs, input_files(args.scene, scene))
    check_image_path(args.out, "-o")
    frame = render(scene, **render_overrides(args))
    writers = {args.out: image_writer(args.out, frame.color)}
    if args.npy:
        writers[args.npy] = npy_writer(frame.color)
    write_all(writers)
    print(f"wrote {args.out}" + (f" and {args.npy}" if args.npy else ""))


def cmd_compare(args) -> None:
    from raster_edu.teaching.plotting import compare, save_figure

    check_output_path(args.out, "-o")
    if not args.vary.strip():
        raise UsageError("--vary: give what to vary, e.g. shading, model or material.shininess")
    scene = load_scene(args.scene)
    check_distinct({"-o": args.out}, input_files(args.scene, scene))
    values = [parse_value(v.strip()) for v in args.values.split(";")] if args.values else None
    figure = compare(
        scene, args.vary, values, differences=args.differences, match=args.match, **render_overrides(args)
    )
    save_figure(figure, args.out, dpi=args.dpi)
    print(f"wrote {args.out}")


def cmd_explain(args) -> None:
    from raster_edu.teaching.explain import explain

    explanation = explain(load_scene(args.scene), *args.pixel, **render_overrides(args))
    print(explanation.to_json() if args.json else explanation)


def cmd_view(args) -> None:
    side = max(parse_size(args.size)) if args.size else 256
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        raise UsageError("view: no display to open a window on (DISPLAY is not set); try raster-edu render")
    from raster_edu.teaching.viewer import open_viewer

    open_viewer(args.scene, size=side)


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
    if not re.fullmatch(r"[0-9]{1,2}|all", args.number):
        raise UsageError(f"lesson: {args.number[:40]!r} is not a lesson number (e.g. 05) or all")
    size = square_side(args.size) if args.size else None
    if size is not None and size < course.MIN_SIZE:
        raise UsageError(
            f"--size: {args.size}: the lessons need at least {course.MIN_SIZE}x{course.MIN_SIZE}"
        )
    if args.number == "all" and not args.export_ipynb:
        for paths in course.run_all(args.out, size=size).values():
            for path in paths:
                print(f"wrote {path}")
        return
    lesson = course.find(args.number)
    if args.export_ipynb:
        print(f"wrote {course.export_ipynb(lesson, args.out)}")
        return
    for path in course.run(lesson, args.out, size=size):
        print(f"wrote {path}")


def cmd_turntable(args) -> None:
    from raster_edu.teaching.animation import check_animation_path, turntable

    check_animation_path(check_output_path(args.out, "-o"), "-o")
    scene = load_scene(args.scene)
    check_distinct({"-o": args.out}, input_files(args.scene, scene))
    turntable(scene, args.out, frames=args.frames, fps=args.fps, **render_overrides(args))
    print(f"wrote {args.out}")


def cmd_example(args) -> None:
    # Imported here: the worked examples are built on the package, not part of its core.
    from worked_examples.run import run

    print(run(args.name, as_json=args.json, figure_path=args.figure))


def add_render_flags(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--shading", choices=sorted(SHADING_MODES), help="override [render] shading")
    parser.add_argument("--model", choices=list(MODELS), help="override [render] model (reflection model)")
    parser.add_argument("--method", choices=METHODS, help=f"override [render] method: {', '.join(METHODS)}")
    parser.add_argument(
        "--antialiasing",
        choices=ANTIALIASING,
        help=f"override [render] antialiasing: {', '.join(ANTIALIASING)}",
    )
    parser.add_argument(
        "--samples", type=int, help="override [render] samples per pixel (anti-aliasing: 1, 2, 4, 8, 16)"
    )
    parser.add_argument(
        "--ambient-occlusion",
        choices=AMBIENT_OCCLUSION,
        help="override [render] ambient_occlusion: weigh the ambient term by AO (raster, raytrace)",
    )
    add_size_flag(parser, "override the image size")
    parser.add_argument("--output", metavar="VIEW", help=f"override [render] output: {', '.join(OUTPUTS)}")


def add_size_flag(parser: argparse.ArgumentParser, what: str) -> None:
    """``--size WxH``: the same flag, the same meaning, in every sub-command."""
    parser.add_argument("--size", metavar="WxH", help=f"{what}, WIDTHxHEIGHT in pixels, e.g. 512x512")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="raster-edu", description="An educational software rasterizer.")
    parser.add_argument("--version", action="version", version=f"raster-edu {version('raster_edu')}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = commands.add_parser("render", help="render a scene to an image (PNG, JPEG, WebP, TIFF, ...)")
    p.add_argument("scene", help="scene TOML file")
    p.add_argument("-o", "--out", required=True, help="image file to write; its extension picks the format")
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
    add_size_flag(p, "the rendered image's size (default 256x256)")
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
    add_size_flag(p, "the lessons' square image size (smaller is faster; at least 24x24)")
    p.add_argument("--export-ipynb", action="store_true", help="write the lesson as a .ipynb into --out")
    p.set_defaults(run=cmd_lesson)

    p = commands.add_parser(
        "turntable", help="an animation of the object spinning about y (GIF, APNG, WebP, MP4)"
    )
    p.add_argument("scene", help="scene TOML file")
    p.add_argument("-o", "--out", required=True, help="animation to write: .gif, .png (APNG), .webp or .mp4")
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


def _terminate(_signum, _frame) -> None:
    raise Terminated


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # argparse already printed its one-line usage error (or --version)
        return int(exit_.code or 0)
    if args.command is None:
        parser.print_help()
        return 0
    on_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminate) if on_main_thread else None
    try:
        code = args.run(args)  # None is success; a command may return 1 (exercise check: wrong)
    except BrokenPipeError:  # output piped into `head` and closed early: not an error
        sys.stderr.close()
        return 0
    except SceneError as error:
        print(f"raster-edu: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        where = f"{error.filename!r}: " if error.filename else ""
        print(f"raster-edu: error: {where}{error.strerror or error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt as stop:
        terminated = isinstance(stop, Terminated)
        print(f"raster-edu: {'terminated' if terminated else 'interrupted'}", file=sys.stderr)
        return 143 if terminated else 130
    finally:
        if on_main_thread:
            signal.signal(signal.SIGTERM, previous)
    return code or 0


if __name__ == "__main__":
    sys.exit(main())
