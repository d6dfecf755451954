"""Sphinx configuration of the raster_edu documentation site.

Build it with ``sphinx-build -W -b html docs docs/_build/html``. The lesson, gallery, worked
example and scene-file pages are written at build time by the extensions in ``docs/_ext``
(from ``lessons/``, ``scenes/``, ``worked_examples/`` and the scene schema), so they follow the
code; the lessons are executed by myst-nb through a Jupyter kernel.
"""

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

# The lessons read these when the kernel runs them: a small image keeps the build inside CI's
# time, and their figure files go under _build, not into the source tree.
os.environ.setdefault("RASTER_EDU_LESSON_SIZE", "128")
os.environ.setdefault("RASTER_EDU_LESSON_OUT", str(DOCS / "_build" / "lesson_output"))
# The kernel shows a lesson's Figure as a PNG through matplotlib's inline backend, whatever
# backend the shell that runs the build asks for; progress bars would be widgets on the page.
os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
os.environ["TQDM_DISABLE"] = "1"

project = "raster_edu"
author = "the raster_edu authors"
copyright = "the raster_edu authors"

extensions = [
    "sphinx.ext.autodoc",
    "numpydoc",
    "sphinx.ext.intersphinx",
    "sphinx-mathjax-offline",
    "sphinxarg.ext",
    "sphinx_copybutton",
    "myst_nb",
    "lesson_pages",
    "example_pages",
    "gallery",
    "scene_reference",
]

exclude_patterns = ["_build", "_ext", "conf.py", "lessons/_files", "**/.ipynb_checkpoints", "jupyter_execute"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb"}
# The lessons are jupytext percent-format scripts; myst-nb reads them as notebooks.
nb_custom_formats = {".py": ["jupytext.reads", {"fmt": "py:percent"}]}
nb_execution_mode = "cache"
nb_execution_cache_path = str(DOCS / "_build" / "jupyter_cache")
nb_execution_timeout = 600
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_kernel_rgx_aliases = {".*": "python3"}
# No widget scripts from a CDN: the pages hold no live widgets, and the site works offline.
nb_ipywidgets_js = {}
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]

autodoc_typehints = "none"  # numpydoc's Parameters section states types and shapes
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False

intersphinx_mapping = {}

html_theme = "pydata_sphinx_theme"
html_title = "raster_edu"
html_static_path = ["_static"]
html_css_files = ["gallery.css"]
html_favicon = "_static/favicon.svg"
html_context = {"default_mode": "light"}
# Pages outside a section have no section list to show; the gallery's grid needs the width.
html_sidebars = {
    page: []
    for page in (
        "index",
        "getting_started",
        "viewer",
        "conventions",
        "architecture",
        "performance",
        "reference/*",
    )
} | {"gallery/index": []}
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    # Wide tables need the width more than a contents list does.
    "secondary_sidebar_items": {"examples/*": [], "gallery/*": [], "reference/scene_file": []},
}
html_show_sourcelink = False
