"""The teaching layer: figures, explain-this-pixel, parameter matching, energy checks, the viewer,
the course runner and animations. Sits above :mod:`raster_edu.render`."""
