"""raster_edu: an educational software rasterizer that teaches shading models by rendering them.

import raster_edu
frame = raster_edu.render(raster_edu.load_scene("scene.toml"), shading="gouraud")
frame.color  # (H, W, 3) float32, row 0 = top
raster_edu.show("teapot")  # a Figure of the render (in Jupyter: drawn in the cell)
"""

from importlib.metadata import version

from raster_edu.core import compile_notice, jit_cache, typing_memo

jit_cache.configure()
compile_notice.install()
typing_memo.install()

from raster_edu.core.errors import SceneError  # noqa: E402
from raster_edu.render import Frame, render  # noqa: E402
from raster_edu.scene.mesh_files import load_mesh  # noqa: E402 (after the cache is set up)
from raster_edu.scene.meshes import Mesh, make_mesh  # noqa: E402
from raster_edu.scene.schema import Scene, load_scene  # noqa: E402


def show(what, title: str | None = None, **overrides):
    """A Figure of a render: :func:`raster_edu.teaching.plotting.show` (matplotlib is imported
    only when it is called, so the command line starts fast)."""
    from raster_edu.teaching.plotting import show as show_figure

    return show_figure(what, title, **overrides)


__all__ = ["Frame", "Mesh", "Scene", "SceneError", "load_mesh", "load_scene", "make_mesh", "render", "show"]
__version__ = version("raster_edu")  # one source: pyproject.toml, through the installed metadata
