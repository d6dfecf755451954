"""The worked examples as pages: the statement, the step-by-step tables and the figure.

Each page is written at build time from the example's own module (``worked_examples/``): its
``STATEMENT``, the tables :func:`worked_examples.report.to_text` prints for ``solve()``, and for an
example with geometry the annotated render that ``--figure`` draws.
"""

from __future__ import annotations

import textwrap

from gallery import RST_SPECIAL
from generated import DOCS, heading, write_if_changed

from worked_examples import EXAMPLES, report
from worked_examples.run import figure

OUT = DOCS / "examples"


def example_page(name: str, module) -> str:
    statement = "\n\n".join(
        RST_SPECIAL.sub(r"\\\1", " ".join(paragraph.split()))
        for paragraph in module.STATEMENT.strip().split("\n\n")
    )
    tables = report.to_text("", "", module.solve()).lstrip("\n")
    page = heading(module.TITLE) + f"\n{statement}\n\n"
    page += "Print this solution (or ``--json`` for the same numbers as JSON):\n\n.. code-block:: bash\n\n"
    page += f"   python -m worked_examples {name}\n\n"
    if hasattr(module, "views"):
        page += f".. image:: images/{name}.png\n   :alt: {module.TITLE}\n   :class: gallery-image\n\n"
        page += f"The figure: ``raster-edu example {name} --figure {name}.png``.\n\n"
    page += "The working, step by step:\n\n.. code-block:: text\n\n" + textwrap.indent(tables, "   ") + "\n"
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
