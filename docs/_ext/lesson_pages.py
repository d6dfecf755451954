"""The lessons as pages: every ``lessons/NN_*.py`` becomes ``docs/lessons/NN_*.py``, read by myst-nb.

The page is the lesson itself (jupytext percent format) with one Markdown cell added after its
title, linking the unchanged script and the same lesson as a notebook (converted by jupytext),
and one hidden cell that turns on matplotlib's inline display.
myst-nb executes the page at build time, so its figures are the ones the code draws today; the
lessons render at ``RASTER_EDU_LESSON_SIZE`` pixels (conf.py sets a small side).
"""

from __future__ import annotations

import re

import jupytext
from generated import DOCS, heading, write_if_changed

from raster_edu.teaching.course import lessons

OUT = DOCS / "lessons"
CELL = re.compile(r"^# %%", flags=re.MULTILINE)


def with_download_cell(text: str, stem: str) -> str:
    """The lesson's text with a Markdown cell of download links before its second cell."""
    cells = [match.start() for match in CELL.finditer(text)]
    if len(cells) < 2:
        raise ValueError(f"lessons/{stem}.py: expected a title cell and at least one more cell")
    links = (
        "# %% [markdown]\n"
        f"# Download this lesson: {{download}}`{stem}.py <_files/{stem}.py>` (the script) or "
        f"{{download}}`{stem}.ipynb <_files/{stem}.ipynb>` (a notebook). Run it with "
        f"`raster-edu lesson run {stem[:2]}`.\n\n"
        # A lesson's cell shows the Figure it returns once the inline backend has registered
        # IPython's PNG formatter, which happens only when pyplot or this magic loads it.
        '# %% tags=["remove-cell"]\n'
        'get_ipython().run_line_magic("matplotlib", "inline")\n\n'
    )
    return text[: cells[1]] + links + text[cells[1] :]


def write_lesson_pages(app) -> None:
    found = lessons()
    for lesson in found:
        text = lesson.path.read_text(encoding="utf-8")
        stem = lesson.path.stem
        write_if_changed(OUT / "_files" / f"{stem}.py", text)
        notebook = jupytext.writes(jupytext.reads(text, fmt="py:percent"), fmt="ipynb")
        write_if_changed(OUT / "_files" / f"{stem}.ipynb", notebook)
        write_if_changed(OUT / f"{stem}.py", with_download_cell(text, stem))
    entries = "\n".join(f"   {lesson.path.stem}" for lesson in found)
    index = (
        heading("Lessons")
        + "\nThe course, one lesson a page, executed when this site was built (at a small image size;\n"
        "run a lesson yourself for full-size figures). Each page links its script and notebook.\n\n"
        ".. toctree::\n   :maxdepth: 1\n\n" + entries + "\n"
    )
    write_if_changed(OUT / "index.rst", index)
    # A lesson removed from lessons/ must not linger as a page.
    keep = {f"{lesson.path.stem}.py" for lesson in found}
    for page in OUT.glob("*.py"):
        if page.name not in keep:
            page.unlink()


def setup(app):
    app.connect("builder-inited", write_lesson_pages)
    return {"parallel_read_safe": True}
