"""The viewer's slider: from a mouse drag to the new image on screen, blitting against a full redraw.

    xvfb-run -a python benchmarks/bench_viewer.py             # Xvfb (Debian's xvfb) when headless
    xvfb-run -a python benchmarks/bench_viewer.py --moves 60 --scene scenes/teapot.toml

Opens the viewer in a real Tk window (matplotlib's TkAgg backend) at its default size and drags
the ``light x`` slider: a press on the handle, then motion events to new positions, sent through
the canvas as the mouse would send them (``MouseEvent._process``). One move is timed from the
motion event to the end of ``canvas.flush_events()``, the Tk update that paints the window: the
slider's callback, the render, the redraw and the paint. Two ways to redraw alternate move by
move, in the same run and window:

- blit: what the viewer does: the image and the slider onto the saved background;
- full: what it did before: a full ``canvas.draw()`` of the figure and its twelve widget panels.

Each figure is the median over ``--moves`` moves after a warm-up; ``render`` is the
``raster_edu.render`` call alone. Ratio = full ms / blit ms.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("TkAgg")

import numpy as np  # noqa: E402
from matplotlib import pyplot  # noqa: E402
from matplotlib.backend_bases import MouseEvent  # noqa: E402
from PIL import Image  # noqa: E402

from raster_edu.teaching.viewer import Viewer, has_display  # noqa: E402

REPOSITORY = Path(__file__).resolve().parent.parent


def drag_point(slider, value: float) -> tuple[float, float]:
    """The slider's point for ``value``, in display pixels (from the bottom left)."""
    return tuple(slider.ax.transData.transform((value, 0.5)))


def send(canvas, name: str, xy: tuple[float, float]) -> None:
    MouseEvent(name, canvas, *xy, button=1)._process()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default=str(REPOSITORY / "scenes" / "teapot.toml"))
    parser.add_argument("--moves", type=int, default=40, help="timed moves per way (default 40)")
    parser.add_argument("--screenshot", metavar="PNG", help="also save the window as it is shown at the end")
    args = parser.parse_args()
    if not has_display():
        print("bench_viewer: no display; run it under xvfb-run -a", file=sys.stderr)
        return 2
    figure = pyplot.figure(figsize=(11, 7))
    viewer = Viewer(args.scene, figure=figure)  # the default size
    canvas = figure.canvas
    pyplot.show(block=False)
    pyplot.pause(0.5)
    slider = viewer.widgets["light x"]
    blit = viewer._blit
    times = {"blit": [], "full": [], "render": []}

    def full_redraw(_slider) -> None:
        canvas.draw()

    send(canvas, "button_press_event", drag_point(slider, slider.val))
    positions = [(-4.0 + 8.0 * ((k * 7) % 20) / 19.0) for k in range(2 * args.moves + 8)]
    for k, value in enumerate(positions):
        way = "blit" if k % 2 == 0 else "full"
        viewer._blit = blit if way == "blit" else full_redraw
        start = time.perf_counter()
        send(canvas, "motion_notify_event", drag_point(slider, value))
        canvas.flush_events()
        elapsed = time.perf_counter() - start
        if k >= 8:  # warm-up: the first renders, Tk's first paints
            times[way].append(elapsed)
            start = time.perf_counter()
            viewer.render()
            times["render"].append(time.perf_counter() - start)
    send(canvas, "button_release_event", drag_point(slider, positions[-1]))
    if args.screenshot:
        viewer._blit = blit
        canvas.draw()
        Image.fromarray(np.asarray(canvas.buffer_rgba())).save(args.screenshot)
    pyplot.close(figure)
    ms = {way: 1e3 * statistics.median(values) for way, values in times.items()}
    height, width = viewer.image.shape[:2]
    print(f"viewer slider move to new image, {width}x{height} image, median of {args.moves} moves:")
    print(f"  render only        {ms['render']:7.1f} ms")
    print(f"  blit (the viewer)  {ms['blit']:7.1f} ms")
    print(f"  full redraw        {ms['full']:7.1f} ms")
    print(f"  ratio full / blit  {ms['full'] / ms['blit']:7.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
