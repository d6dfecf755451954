"""The gallery: every scene in ``scenes/``, and every reflection model × shading mode on one scene.

Each picture is drawn at build time by the package's own :func:`raster_edu.render`, with the
scene changed exactly as the command on its page changes it (``--model`` and ``--shading`` are
``render`` overrides), so the thumbnail, the page and the command always agree. A thumbnail
links to a page with the full image, the command that renders it and the scene file.
"""

from __future__ import annotations

import io
import re

import numpy as np
from generated import DOCS, REPOSITORY, heading, write_if_changed
from PIL import Image

from raster_edu.core.images import to_uint8
from raster_edu.render import render
from raster_edu.scene.choices import MODELS, SHADING_MODES
from raster_edu.scene.schema import load_scene

OUT = DOCS / "gallery"
GRID_SCENE = "teapot.toml"
GRID_SIZE = (384, 288)  # the grid's page images; thumbnails are a third of the side
THUMB_WIDTH = 240
SHADINGS = tuple(dict.fromkeys(SHADING_MODES.values()))  # lambert, gouraud, phong: each mode once
RST_SPECIAL = re.compile(r"([\\*`|_])")


def png(image: np.ndarray, width: int | None = None) -> bytes:
    """An ``(H, W, 3)`` float image as PNG bytes, resized to ``width`` (aspect kept) if given."""
    picture = Image.fromarray(to_uint8(image))
    if width is not None and width < picture.width:
        picture = picture.resize((width, round(picture.height * width / picture.width)), Image.LANCZOS)
    buffer = io.BytesIO()
    picture.save(buffer, format="PNG", optimize=True)
    return buffer.getvalue()


def scene_comment(path) -> str:
    """The scene file's leading comment as reStructuredText: prose, with indented lines as code."""
    lines = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        lines.append(line[1:].removeprefix(" "))
    prose, code = [], []
    for line in lines:
        (code if line.startswith("  ") else prose).append(line.strip())
    # `word` in a comment is code: an inline literal; everything else is escaped.
    pieces = re.split(r"`([^`]*)`", " ".join(prose))
    text = "".join(
        f"``{piece}``" if k % 2 else RST_SPECIAL.sub(r"\\\1", piece) for k, piece in enumerate(pieces)
    )
    if code:
        text += "\n\n.. code-block:: bash\n\n" + "".join(f"   {line}\n" for line in code)
    return text + "\n"


def scene_page(title: str, intro: str, image_name: str, command: str, scene_file: str) -> str:
    return (
        heading(title)
        + f"\n{intro}\n"
        + f".. image:: images/{image_name}\n   :alt: {title}\n   :class: gallery-image\n\n"
        + "Render it (from the repository's folder):\n\n"
        + f".. code-block:: bash\n\n   {command}\n\n"
        + f"The scene file, ``scenes/{scene_file}``:\n\n"
        + f".. literalinclude:: ../../scenes/{scene_file}\n   :language: toml\n"
    )


def thumbnail(page: str, image_name: str, caption: str) -> str:
    """A figure in the gallery grid: the thumbnail, linking to ``page``, captioned with a link."""
    return (
        f"   .. figure:: thumbs/{image_name}\n      :target: {page}.html\n      :alt: {caption}\n\n"
        f"      :doc:`{caption} <{page}>`\n\n"
    )


def write_scene_pages() -> str:
    figures = []
    for path in sorted((REPOSITORY / "scenes").glob("*.toml")):
        frame = render(load_scene(path))
        name = f"{path.stem}.png"
        write_if_changed(OUT / "images" / name, png(frame.color))
        write_if_changed(OUT / "thumbs" / name, png(frame.color, THUMB_WIDTH))
        page = f"scene_{path.stem}"
        command = f"raster-edu render scenes/{path.name} -o {name}"
        write_if_changed(
            OUT / f"{page}.rst", scene_page(path.name, scene_comment(path), name, command, path.name)
        )
        figures.append(thumbnail(page, name, path.name))
    return "".join(figures)


def write_grid_pages() -> str:
    """Every model × shading mode on the grid scene: a table, models down, shading modes across."""
    base = load_scene(REPOSITORY / "scenes" / GRID_SCENE)
    width, height = GRID_SIZE
    rows = ["   * - model\n" + "".join(f"     - {shading}\n" for shading in SHADINGS)]
    for model in MODELS:
        cells = [f"   * - ``{model}``\n"]
        for shading in SHADINGS:
            frame = render(base, model=model, shading=shading, width=width, height=height)
            name = f"grid_{model}_{shading}.png"
            write_if_changed(OUT / "images" / name, png(frame.color))
            write_if_changed(OUT / "thumbs" / name, png(frame.color, width // 3))
            page = f"grid_{model}_{shading}"
            title = f"{GRID_SCENE}: {model} model, {shading} shading"
            intro = (
                f'The scene ``scenes/{GRID_SCENE}`` with ``render.model = "{model}"`` and '
                f'``render.shading = "{shading}"``; the model\'s parameters take their defaults '
                "(see :doc:`../reference/scene_file`).\n"
            )
            command = (
                f"raster-edu render scenes/{GRID_SCENE} -o {model}_{shading}.png "
                f"--model {model} --shading {shading} --size {width}x{height}"
            )
            # Reached from the grid only: orphans keep 33 pages out of the section's navigation.
            page_text = ":orphan:\n\n" + scene_page(title, intro, name, command, GRID_SCENE)
            write_if_changed(OUT / f"{page}.rst", page_text)
            cells.append(
                f"     - .. image:: thumbs/{name}\n          :target: {page}.html\n"
                f"          :alt: {model}, {shading}\n"
            )
        rows.append("".join(cells))
    return "".join(rows)


def write_viewer_picture() -> None:
    """The viewer's window as it opens on the teapot, drawn off screen (Agg) for docs/viewer.md."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from raster_edu.teaching.viewer import Viewer

    figure = Figure(figsize=(11, 7))
    canvas = FigureCanvasAgg(figure)
    Viewer(REPOSITORY / "scenes" / GRID_SCENE, figure=figure)
    canvas.draw()  # the viewer draws its image and sliders onto the buffer after the figure
    buffer = io.BytesIO()
    Image.fromarray(np.asarray(canvas.buffer_rgba())).convert("RGB").save(buffer, format="PNG")
    write_if_changed(OUT / "images" / "viewer.png", buffer.getvalue())


def write_gallery(app) -> None:
    write_viewer_picture()
    scenes = write_scene_pages()
    grid = write_grid_pages()
    index = (
        ":html_theme.sidebar_secondary.remove: true\n\n"
        + heading("Gallery")
        + "\nEvery picture here was rendered by ``raster_edu.render`` when this site was built.\n"
        "Click one for its scene file and the command that draws it.\n\n"
        + heading("Example scenes", "-")
        + "\nThe scene files in ``scenes/``, each with a comment on what to try.\n\n"
        + ".. container:: gallery-grid\n\n"
        + scenes
        + heading("Reflection models × shading modes", "-")
        + f"\nEvery reflection model in every shading mode, on ``scenes/{GRID_SCENE}``. Flat (``lambert``)\n"
        "shading lights each face once, Gouraud lights the vertices and blends the colours, Phong\n"
        "lights every pixel.\n\n"
        + ".. list-table::\n   :header-rows: 1\n   :class: model-grid\n\n"
        + grid
        + "\n.. toctree::\n   :hidden:\n   :glob:\n\n   scene_*\n"
    )
    write_if_changed(OUT / "index.rst", index)
    # A scene or model that is gone must not linger as a page.
    written = set(re.findall(r":target: (\w[\w.-]*)\.html", index))
    for page in [*OUT.glob("scene_*.rst"), *OUT.glob("grid_*.rst")]:
        if page.stem not in written:
            page.unlink()


def setup(app):
    app.connect("builder-inited", write_gallery)
    return {"parallel_read_safe": True}
