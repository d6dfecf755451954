"""Global illumination: light that arrives after bouncing off other surfaces.

:mod:`raster_edu.gi.patches` cuts the scene's surfaces into patches, :mod:`raster_edu.gi.hemicube`
measures the form factors between them with the rasterizer, and :mod:`raster_edu.gi.radiosity`
solves the radiosity equation and draws the solution.
"""
