"""raster_edu: an educational software rasterizer that teaches shading models by rendering them.

    import raster_edu
    frame = raster_edu.render(raster_edu.load_scene("scene.toml"), shading="gouraud")
    frame.color  # (H, W, 3) float32, row 0 = top
"""

from raster_edu.meshes import Mesh, load_mesh, make_mesh
from raster_edu.render import Frame, render
from raster_edu.scene import Scene, load_scene

__all__ = ["Frame", "Mesh", "Scene", "load_mesh", "load_scene", "make_mesh", "render"]
__version__ = "0.1.0"
