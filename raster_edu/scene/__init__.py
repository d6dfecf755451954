"""What is drawn: the scene file's schema and validation, meshes and the teapot, transforms.

Imports only :mod:`raster_edu.core`."""
