"""Shadow mapping: the scene's depth seen from each light, looked up while shading.

A point is lit by a light if nothing lies between them. A *shadow map* answers that for every
point at once: render the mesh from the light with the ordinary rasterizer
(:func:`raster_edu.raster.rasterize.rasterize`, same clipping, fill rule and z-buffer) and keep, per
texel, how far the nearest surface is. While shading, the point ``p`` is projected into that
image; if it lies farther from the light than the stored surface (by more than the *bias*),
something else is nearer the light: ``p`` is in shadow.

- directional light: one orthographic map fitted around the mesh's bounding sphere;
- spot light: one perspective map whose frustum holds the outer cone;
- point light (and each sample of an area light): a *cube map*, six 90° perspective maps whose
  frusta tile every direction around the light.

Each texel stores how far the nearest surface is from the light in world units (the window
depth the rasterizer writes is converted back): the *distance from the light* for the
perspective maps of spot, point and area lights, the *distance along the light's direction* for
a directional light's orthographic map. So the bias is in world units for every light type:

    bias = constant + slope · texel · tan θ,      θ = angle between N and L

``texel`` is the world size of one shadow-map texel at the point's distance. A surface tilted by
θ to the light's rays changes that distance by up to ``texel · tan θ`` across one texel;
without this slope term such a surface shadows itself in stripes (*shadow acne*).
Percentage-closer filtering (PCF) repeats the depth test over a ``pcf × pcf`` block of texels
around the point and averages the verdicts, which softens the staircase edge of a shadow. The
block samples depths up to ``(pcf−1)/2`` texels away, so the slope factor has to grow with it
(about ``(pcf + 1)/2``).
"""

from raster_edu.shade.shadows.cameras import CUBE_FACES, LightView, bounding_sphere, light_views
from raster_edu.shade.shadows.depth_pass import (
    ShadowLookup,
    ShadowMaps,
    is_perspective,
    no_shadow_maps,
    render_light_view,
    stack_shadow_maps,
)
from raster_edu.shade.shadows.lookup import MAX_SLOPE, cube_face, map_visibility, visibility

__all__ = [
    "CUBE_FACES",
    "MAX_SLOPE",
    "LightView",
    "ShadowLookup",
    "ShadowMaps",
    "bounding_sphere",
    "cube_face",
    "is_perspective",
    "light_views",
    "map_visibility",
    "no_shadow_maps",
    "render_light_view",
    "stack_shadow_maps",
    "visibility",
]
