"""Rasterization: clipping, window coordinates and edge functions, binning, coverage and depth.

Imports :mod:`raster_edu.core` and :mod:`raster_edu.scene`."""
