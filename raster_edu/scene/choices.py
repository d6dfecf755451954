"""Every word a scene file may choose from, in one place that imports no kernel module.

The scene schema checks a value against these lists; the kernel modules read the ids they map to
(a reflection model's id is a number inside the kernels). A new model, mode or option is added
here first, then to the module that implements it.
"""

from __future__ import annotations

# Shading modes: the accepted spelling -> the mode. "flat" is the mode's name; "lambert" (its name
# in the first releases, easily confused with the Lambert reflection model) stays accepted.
SHADING_MODES = {"flat": "flat", "lambert": "flat", "gouraud": "gouraud", "phong": "phong"}

RASTERIZERS = ("barycentric", "scanline")
INTERPOLATIONS = ("perspective", "affine")
TONE_MAPPINGS = ("none", "reinhard")
# Cast shadows (render.shadows): none, shadow maps (raster_edu.shade.shadows), or shadow volumes
# counted in a stencil buffer (raster_edu.shade.shadows.volumes); true and false mean map and none.
SHADOW_METHODS = ("none", "map", "volume")
# How a frame is made: the rasterizer's local lighting, rays (raster_edu.raytrace), or global
# illumination by radiosity or path tracing (raster_edu.gi).
METHODS = ("raster", "raytrace", "radiosity", "pathtrace")
# Anti-aliasing of the rasterizer (raster_edu.raster.samples) and its sample counts: the standard
# patterns of Direct3D / Vulkan.
ANTIALIASING = ("none", "ssaa", "msaa")
SAMPLE_COUNTS = (1, 2, 4, 8, 16)
RADIOSITY_SOLVERS = ("gauss-seidel", "progressive")
RADIOSITY_DISPLAYS = ("gouraud", "flat")
RADIOSITY_EMITTER_FORM_FACTORS = ("ray-cast", "hemicube")  # how the form factors to lamps are found
# Ambient occlusion as a factor on the ambient term (raster_edu.gi.ambient): off, by rays, or from
# the depth buffer. Radiosity and path tracing find the indirect light themselves and refuse it.
AMBIENT_OCCLUSION = ("none", "ray-traced", "screen-space")

# Reflection models: name -> the id the kernels switch on (raster_edu.shade.reflection).
MODELS = {
    "lambert": 0,
    "phong": 1,
    "blinn-phong": 2,
    "gaussian": 3,
    "phong-normalized": 4,
    "blinn-phong-normalized": 5,
    "cook-torrance": 6,
    "oren-nayar": 7,
    "ward": 8,
    "lafortune": 9,
    "torrance-sparrow": 10,
}

# The material keys each model reads (besides color, specular_color, ka, kd, ks, which belong to
# the lighting equation and every model accepts). The scene schema rejects any other key.
MODEL_KEYS = {
    "lambert": (),
    "phong": ("shininess",),
    "blinn-phong": ("shininess",),
    "gaussian": ("m",),
    "phong-normalized": ("shininess",),
    "blinn-phong-normalized": ("shininess",),
    "cook-torrance": ("roughness", "metallic", "f0", "ior", "distribution", "geometry", "denominator"),
    "oren-nayar": ("sigma",),
    "ward": ("alpha_x", "alpha_y", "tangent_axis"),
    "lafortune": ("lobes", "tangent_axis"),
    "torrance-sparrow": ("roughness", "f0", "ior"),
}

# What a material's roughness_map scales in each model that has a roughness (the map is refused
# with the others): the grey value multiplies these keys' values (raster_edu.shade.reflection.roughen).
ROUGHNESS_KEYS = {
    "gaussian": ("m",),
    "cook-torrance": ("roughness",),
    "oren-nayar": ("sigma",),
    "ward": ("alpha_x", "alpha_y"),
    "torrance-sparrow": ("roughness",),
}

# Selectors of the Cook-Torrance terms (raster_edu.shade.microfacet): name -> id.
DISTRIBUTIONS = {"beckmann": 0, "ggx": 1}
GEOMETRIES = {"cook-torrance": 0, "smith-ggx": 1}
DENOMINATORS = {"pi": 0, "four": 1}

# The ray tracer's Fresnel weight of a transparent surface (raster_edu.shade.microfacet).
FRESNEL = ("exact", "schlick")
# Analytic shapes a [mesh] table may be (raster_edu.scene.shapes).
SHAPES = ("sphere", "plane")

# Texture maps (raster_edu.scene.texture_images, raster_edu.shade.textures): procedural patterns,
# and the filter and wrap words of a material -> the id the sampling kernels switch on.
TEXTURE_PATTERNS = ("checker", "grid", "uv-test")
TEXTURE_FILTERS = {"nearest": 0, "bilinear": 1, "trilinear": 2}
TEXTURE_WRAPS = {"repeat": 0, "clamp": 1}
