"""The worked examples as pages: the statement, the step-by-step tables and the figure.

Each page is written at build time from the example's own module (``worked_examples/``): its
``STATEMENT``, the solution ``solve()`` returns as HTML tables (laid out as
:func:`worked_examples.report.to_text` prints it: sub-steps as sections, lists of records as
columns, numbers to 6 decimals by :func:`worked_examples.report.fmt`), and for an example with
geometry the annotated render that ``--figure`` draws.
"""

from __future__ import annotations

from gallery import RST_SPECIAL
from generated import DOCS, heading, write_if_changed

from worked_examples import EXAMPLES, report
from worked_examples.run import figure

OUT = DOCS / "examples"


def text(value) -> str:
    return RST_SPECIAL.sub(r"\\\1", " ".join(str(value).split()))


def list_table(rows: list[list[str]], header: bool) -> str:
    """A reStructuredText list-table of already formatted cells."""
    lines = [".. list-table::" + ("\n   :header-rows: 1" if header else "") + "\n"]
    for row in rows:
        lines.append("   * - " + "\n     - ".join(cell or " " for cell in row))
    return "\n".join(lines) + "\n\n"


def solution_rst(data: dict, path: str = "") -> str:
    """The solution's steps: plain values in a two-column table, then each sub-step or table."""
    pairs, parts = [], []
    for key, value in data.items():
        title = f"{path}{key}"
        if isinstance(value, dict):
            parts.append(f".. rubric:: {text(title)}\n\n" + solution_rst(value, f"{title} / "))
        elif report._is_table(value):
            keys = [k for k in value[0] if k != "label"]
            heads = [str(item.get("label", f"#{i + 1}")) for i, item in enumerate(value)]
            rows = [["", *map(text, heads)]] + [
                [text(k), *(report.fmt(item[k]) for item in value)] for k in keys
            ]
            parts.append(f".. rubric:: {text(title)}\n\n" + list_table(rows, header=True))
        elif isinstance(value, list) and value and all(isinstance(v, str) for v in value):
            parts.append(f".. rubric:: {text(title)}\n\n" + "".join(f"- {text(v)}\n" for v in value) + "\n")
        else:
            pairs.append([text(key), text(report.fmt(value))])
    return (list_table(pairs, header=False) if pairs else "") + "".join(parts)


def example_page(name: str, module) -> str:
    statement = "\n\n".join(
        RST_SPECIAL.sub(r"\\\1", " ".join(paragraph.split()))
        for paragraph in module.STATEMENT.strip().split("\n\n")
    )
    page = heading(module.TITLE) + f"\n{statement}\n\n"
    page += "Print this solution (or ``--json`` for the same numbers as JSON):\n\n.. code-block:: bash\n\n"
    page += f"   python -m worked_examples {name}\n\n"
    if hasattr(module, "views"):
        page += f".. image:: images/{name}.png\n   :alt: {module.TITLE}\n   :class: gallery-image\n\n"
        page += f"The figure: ``raster-edu example {name} --figure {name}.png``.\n\n"
    page += heading("The working, step by step", "-") + "\n" + solution_rst(module.solve())
    return page


def write_example_pages(app) -> None:
    for name, module in EXAMPLES.items():
        if hasattr(module, "views"):
            image = OUT / "images" / f"{name}.png"
            image.parent.mkdir(parents=True, exist_ok=True)
            figure(name, image)
        write_if_changed(OUT / f"{name}.rst", example_page(name, module))
    index = (
        heading("Worked examples")
        + "\nThe course documents' exercises, solved by the renderer's own functions: every vector,\n"
        "dot product and term of the working, with the figure where the exercise has geometry.\n\n"
        ".. toctree::\n   :maxdepth: 1\n\n" + "".join(f"   {name}\n" for name in EXAMPLES)
    )
    write_if_changed(OUT / "index.rst", index)


def setup(app):
    app.connect("builder-inited", write_example_pages)
    return {"parallel_read_safe": True}
