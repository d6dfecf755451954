"""What ``python -m worked_examples`` and ``raster-edu example`` do."""

from __future__ import annotations

import json
import os

from raster_edu.core.errors import SceneError
from raster_edu.render import render
from raster_edu.scene.schema import load_scene
from worked_examples import EXAMPLES, get, report
from worked_examples.evaluate import image_xy, window_positions


def listing(as_json: bool) -> str:
    if as_json:
        return json.dumps([{"name": name, "title": m.TITLE} for name, m in EXAMPLES.items()], indent=2)
    width = max(len(name) for name in EXAMPLES)
    return "\n".join(f"{name.ljust(width)}  {m.TITLE}" for name, m in EXAMPLES.items())


def figure(name: str, path: str | os.PathLike) -> None:
    """Render the example's views and save them side by side with the points annotated."""
    from raster_edu.teaching.plotting import annotated_render, save_figure  # matplotlib only when drawing

    module = get(name)
    if not hasattr(module, "views"):
        raise SceneError(f"--figure: example {name!r} has no geometry to render")
    panels = []
    for view in module.views():
        scene = load_scene(view.scene)
        frame = render(scene)
        xy = image_xy(window_positions(scene, view.points_world), scene.size[1])
        panels.append((frame.color, xy, view.labels, view.title))
    save_figure(annotated_render(panels, title=module.TITLE), path)


def run(name: str | None, as_json: bool = False, figure_path: str | None = None) -> str:
    """The text to print: the listing, or one example as tables or JSON (after writing the
    figure, if asked)."""
    if name is None:
        if figure_path:
            raise SceneError("--figure: name an example to render")
        return listing(as_json)
    module = get(name)
    if figure_path:
        figure(name, figure_path)
    solution = module.solve()
    text = report.to_json(solution) if as_json else report.to_text(module.TITLE, module.STATEMENT, solution)
    if figure_path and not as_json:
        text += f"\n\nwrote {figure_path}"
    return text
