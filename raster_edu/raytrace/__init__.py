"""Ray tracing: a BVH over triangles, analytic spheres and planes, primary, shadow, reflected and
refracted rays, shaded by the same lighting functions as the rasterizer. Imports core, scene,
raster and shade."""
