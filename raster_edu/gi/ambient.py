"""Ambient occlusion as a factor on the ambient term: ``[render] ambient_occlusion``.

The local lighting equation lights every point with the same ambient term. With
``ambient_occlusion = "ray-traced"`` or ``"screen-space"`` that term, and only it, is weighed by
the point's ambient occlusion (:mod:`raster_edu.gi.occlusion`):

    c = AO(x) · ka·I_a·C + Σ_l att_l · spot_l · shadow_l · I_l · (kd·C·diffuse_l + ks·S·specular_l)

The kernels are not changed for it: the frame is lit as usual and then
``c − (1 − AO) · ka·I_a·C`` is taken at each pixel, which is the equation above as long as the
sum is not clamped before the subtraction. So:

- **raster, flat and Phong shading**: the kernels return the sum unclamped (as they do for tone
  mapping), the subtraction follows and the frame buffer clamps: exactly the equation above at
  each pixel (flat shading's diffuse and specular sums are the face's, its AO the pixel's).
- **raster, Gouraud shading**: Gouraud clamps the colour at each vertex and interpolates the
  clamped colours; the pixel's AO then takes its share of the ambient term off the interpolated
  colour. Where a vertex's light saturated (above 1), the pixel loses ambient light that the
  clamp had already cut away — the approximation Gouraud makes of every term.
- **ray tracing**: the factor weighs the ambient term at the *primary* hit (the surface the
  camera sees), in the share ``1 − reflectivity − transparency`` that the hit keeps of its own
  light; surfaces seen in mirrors and through glass keep their plain ambient term (measuring AO
  there would take AO rays from inside the tracer). Each hit's light is clamped as without AO,
  so where the primary hit's light saturates the same caveat as Gouraud's holds.
- **radiosity and path tracing** find the light that bounces between surfaces themselves and
  have no ambient term: the scene schema refuses ``ambient_occlusion`` with them.

AO is measured at the surface the pixel's centre ray meets, whatever the method (as the
``ambient_occlusion`` view shows it); with several samples per pixel the ambient weighed is the
centre ray's surface's. Where nothing occludes, AO is exactly 1 and the image is the one without
AO, bit for bit. The ``ambient`` view shows the weighed term ``AO · ka·I_a·C``; so does the
``light:N`` view of an ambient light; the other views are unchanged.
"""

from __future__ import annotations

import numpy as np

from raster_edu.scene.schema import Scene, light_output_index
from raster_edu.shade import views
from raster_edu.shade.lighting import (
    M_COLOR,
    M_KA,
    OUT_AMBIENT,
    OUT_COLOR,
    OUT_RADIANCE,
    pack_lights,
    pack_materials,
)
from raster_edu.shade.shading import shade_fragments


def weighs_ambient(render: dict) -> bool:
    """Whether this ``[render]`` table's AO weighs an ambient term its view shows: the colour,
    the ambient term and the ``light:N`` views; not the diffuse, specular or data views."""
    output = render["output"]
    shows_ambient = output in ("color", "ambient") or light_output_index(output) is not None
    return render["ambient_occlusion"] != "none" and shows_ambient


def kernel_output(render: dict, clamp: bool = True) -> int:
    """The ``OUT_*`` id the rasterizer's kernels compute (:func:`raster_edu.shade.views.kernel_output`),
    except that with AO on and flat or Phong shading the colour leaves them unclamped: the frame
    buffer clamps it after the ambient term is weighed."""
    output = views.kernel_output(render, clamp)
    if output == OUT_COLOR and weighs_ambient(render) and render["shading"] != "gouraud":
        return OUT_RADIANCE
    return output


def measure(scene: Scene) -> tuple[np.ndarray, object]:
    """``(ao (H, W), fragments)`` by ``render.ambient_occlusion`` (ray-traced when it is
    ``"none"``: what the ``ambient_occlusion`` view shows then)."""
    # Imported here: the tracer's modules are a fifth of ``import raster_edu``, and a render
    # without AO only asks this module whether to weigh its ambient term.
    from raster_edu.gi.occlusion import occlusion_view, screen_space_view

    if scene.render["ambient_occlusion"] == "screen-space":
        return screen_space_view(scene)
    return occlusion_view(scene)


def ambient_only(lighting):
    """``lighting`` with the kernels computing the ambient term alone (the ``ambient`` view's
    ``OUT_AMBIENT``): ``ka·I_a·C`` with each object's material and colour map."""
    return lighting._replace(output=OUT_AMBIENT)


def raster_ambient(mode: str, visibility, shading_arrays: tuple, lighting) -> np.ndarray:
    """``(H, W, 3)`` the ambient term the rasterizer's kernels added at each pixel, lit by the
    same kernels in the same shading mode (each object's ``ka`` and ``C``, textured ``C``
    included); ``shading_arrays`` are what :func:`raster_edu.shade.shading.shade_fragments`
    takes between the visibility and the lighting."""
    return shade_fragments(mode, visibility, *shading_arrays, ambient_only(lighting))


def traced_ambient(scene: Scene, face_id: np.ndarray) -> np.ndarray:
    """``(H, W, 3)`` the ambient term of each pixel's primary hit as it enters the ray-traced
    colour: ``(1 − kr − kt) · ka·I_a·C`` of the hit object's material (``kr = kt = 0`` for a
    term view, which shows the first hit alone); 0 where the ray met nothing. ``face_id`` holds
    the tracer's face ids (:func:`raster_edu.raytrace.trace.trace_scene`)."""
    from raster_edu.raytrace.world import face_tables as traced_face_tables  # see measure()

    ambient, _ = pack_lights(scene.lights, only=light_output_index(scene.render["output"]))
    whitted = views.kernel_output(scene.render) in (OUT_COLOR, OUT_RADIANCE)
    materials = scene.object_materials()
    rows = []
    for (material, _), packed in zip(materials, pack_materials(materials).packed):
        keep = 1.0 - material.get("reflectivity", 0.0) - material.get("transparency", 0.0) if whitted else 1.0
        rows.append(keep * packed[M_KA] * ambient * packed[M_COLOR : M_COLOR + 3])
    rows.append(np.zeros(3))  # the row of "no hit"
    owner = np.append(traced_face_tables(scene)[0], len(rows) - 1)  # face −1 reads the last
    return np.asarray(rows)[owner[face_id]]


def weigh(color: np.ndarray, ambient: np.ndarray, ao: np.ndarray) -> np.ndarray:
    """``color − (1 − ao) · ambient``: the frame with its ambient term weighed by ``ao`` (H, W);
    ``ambient`` is (3,) or (H, W, 3). Where ``ao`` is 1 the colour is returned unchanged."""
    return color - (1.0 - ao)[..., None] * ambient
