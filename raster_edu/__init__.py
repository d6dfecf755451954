"""raster_edu: an educational software rasterizer that teaches shading models by rendering them.

import raster_edu
frame = raster_edu.render(raster_edu.load_scene("scene.toml"), shading="gouraud")
frame.color  # (H, W, 3) float32, row 0 = top
"""

from importlib.metadata import version

from raster_edu.core import jit_cache

jit_cache.configure()

from raster_edu.core.errors import SceneError  # noqa: E402
from raster_edu.render import Frame, render  # noqa: E402
from raster_edu.scene.mesh_files import load_mesh  # noqa: E402 (after the cache is set up)
from raster_edu.scene.meshes import Mesh, make_mesh  # noqa: E402
from raster_edu.scene.schema import Scene, load_scene  # noqa: E402

__all__ = ["Frame", "Mesh", "Scene", "SceneError", "load_mesh", "load_scene", "make_mesh", "render"]
__version__ = version("raster_edu")  # one source: pyproject.toml, through the installed metadata
