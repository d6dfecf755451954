"""Shading: reflection models and microfacet terms, lights and the lighting equation, shadow maps,
the flat / Gouraud / Phong modes and the output views. Imports core, scene and raster."""
