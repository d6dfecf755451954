"""Cross-checks: the OpenGL reference renderer (moderngl on llvmpipe) and the numpy twins of the
kernels. Sits above :mod:`raster_edu.render`; nothing in the pipeline imports it."""
