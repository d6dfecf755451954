"""``render()``: the whole pipeline, top to bottom.

mesh → model/view/projection → clip → window coordinates → triangle setup → binning →
coverage and depth (visibility buffer) → resolve and shade → framebuffer
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.core.images import png_bytes
from raster_edu.core.memory import keep_freed_memory
from raster_edu.core.mistakes import check_mistakes
from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import kernel, run_chunks
from raster_edu.gi import ambient as ao_term
from raster_edu.raster.binning import bin_triangles
from raster_edu.raster.clipping import clip_mesh
from raster_edu.raster.coverage import PIXEL_CENTRE, sample_coverage
from raster_edu.raster.edges import window_coordinates
from raster_edu.raster.rasterize import ROW_CHUNK, Visibility, resolve
from raster_edu.raster.samples import sample_fragments, sample_offsets, sample_reach
from raster_edu.raster.setup import setup_triangles
from raster_edu.scene import budget
from raster_edu.scene.meshes import UVSource, uvs_of
from raster_edu.scene.schema import Scene, light_output_index, load_scene
from raster_edu.scene.transforms import check_depth_range, normal_matrix, transform_normals, world_and_clip
from raster_edu.scene.uvs import tangent_frames
from raster_edu.scene.validation import did_you_mean
from raster_edu.shade import views
from raster_edu.shade.antialiasing import antialiased_color
from raster_edu.shade.light_passes import shade_light_by_light, volume_masks
from raster_edu.shade.lighting import assign_shadow_maps, pack_lights, pack_materials
from raster_edu.shade.shading import Lighting, shade_fragments
from raster_edu.shade.shadows import ShadowMaps, bounding_sphere, no_shadow_maps, stack_shadow_maps
from raster_edu.shade.textures import SurfaceTextures, has_maps, material_textures, untextured

RENDER_OVERRIDES = (
    *("shading", "model", "rasterizer", "interpolation", "cull_backfaces", "gamma"),
    *("shadows", "shadow_map_size", "shadow_bias", "pcf", "output", "tone_mapping"),
    *("method", "samples", "max_depth", "fresnel", "antialiasing", "ambient_occlusion"),
)
IMAGE_OVERRIDES = ("width", "height", "background")


@dataclass(frozen=True, repr=False)
class Frame:
    """A rendered image and what the rasterizer found at each pixel (row 0 = top).

    Attributes
    ----------
    color : (H, W, 3) float32 in [0, 1] (gamma-encoded if the scene asks for it)
    depth : (H, W) float32 window depth in [0, 1]; 1 (the far plane) where nothing was drawn
    face_id : (H, W) int32 index of the visible face within its object, −1 for background
    object_id : (H, W) int32 index of the visible object (``[[objects]]`` order; 0 in a
        one-object scene), −1 for background

    In Jupyter a Frame shows itself as its image (``_repr_png_``); ``repr`` is one line.
    """

    color: np.ndarray
    depth: np.ndarray
    face_id: np.ndarray
    object_id: np.ndarray | None = None

    def __repr__(self) -> str:
        height, width = self.face_id.shape
        covered = int(np.count_nonzero(self.face_id >= 0))
        return f"Frame({width}×{height}, {covered} of {width * height} pixels covered)"

    def _repr_png_(self) -> bytes:
        return png_bytes(self.color)

    def show(self, title: str | None = None):
        """The image in a matplotlib Figure with pixel axes (:func:`raster_edu.show`)."""
        import raster_edu  # the public API above every layer; it draws with the teaching layer

        return raster_edu.show(self, title)


@dataclass(frozen=True)
class Geometry:
    """The mesh carried through the transforms: world-space vertices and unit normals, clip-space
    vertices and the faces (shared by all three); ``face_material`` (F,) int32 is each face's
    row of the materials table (its object, :meth:`Scene.face_objects`); ``uvs`` (F, 3, 2) the
    faces' corner texture coordinates, computed from the mesh's ``uv_source`` when first read
    (only a textured material reads them)."""

    vertices_world: np.ndarray
    normals_world: np.ndarray
    vertices_clip: np.ndarray
    faces: np.ndarray
    face_material: np.ndarray
    uv_source: UVSource

    @property
    def uvs(self) -> np.ndarray:
        return uvs_of(self.uv_source)

    def shading_args(self) -> tuple:
        return self.vertices_world, self.normals_world, self.faces, self.face_material


def render(scene, mistakes=(), **overrides) -> Frame:
    """Render a scene (a :class:`Scene`, a dict, or a TOML path) to a :class:`Frame`.

    ``overrides`` replace ``[render]`` keys (``shading="gouraud"``, ``output="diffuse"``,
    ``method="raytrace"``: the frame by rays, :mod:`raster_edu.raytrace`) or
    ``[image]`` keys (``width=256``) for this render only. ``Frame.color`` holds the view that
    ``output`` names (:mod:`raster_edu.shade.views`). ``mistakes`` switches on deliberate bugs for
    teaching (:mod:`raster_edu.core.mistakes`); leave it empty for a correct image.

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene, or what :func:`~raster_edu.scene.schema.load_scene` reads it from.
    mistakes : sequence of str, default ()
        Names of deliberate mistakes to switch on.
    **overrides
        ``[render]`` or ``[image]`` keys for this render only, validated like the scene file's.

    Returns
    -------
    Frame
        ``color`` (H, W, 3) float32 in [0, 1], ``depth`` (H, W) float32, ``face_id`` (H, W)
        int32, row 0 at the top.
    """
    keep_freed_memory()  # a dropped frame's pages stay for the next one (raster_edu.core.memory)
    mistakes = check_mistakes(mistakes)
    scene = apply_overrides(load_scene(scene), overrides)
    budget.check_render(scene)
    if scene.render["method"] != "raster" or scene.render["output"] == "ambient_occlusion":
        return render_by_other_methods(scene, mistakes)
    return split_objects(rasterize_and_shade(scene, mistakes), *face_tables(scene))


def render_by_other_methods(scene: Scene, mistakes: frozenset) -> Frame:
    """The frame of every method but the rasterizer's local lighting: ray tracing
    (``raytrace``), the path-traced reference (``pathtrace``), ``radiosity``, and the
    ambient-occlusion view (the same for every method: geometry only)."""
    # Imported on first use: the tracers' modules are a fifth of ``import raster_edu``, which a
    # rasterizer-only session need not pay.
    from raster_edu.gi.pathtrace import path_trace
    from raster_edu.gi.radiosity import radiosity_image
    from raster_edu.raytrace.trace import trace_scene
    from raster_edu.raytrace.world import face_tables as traced_face_tables

    if scene.render["output"] == "ambient_occlusion":  # geometry only: the same for every method
        ao, fragments = ao_term.measure(scene)
        frame = framebuffer(np.repeat(ao[..., None], 3, axis=2), fragments, scene)
        return split_objects(frame, *traced_face_tables(scene))
    if scene.render["method"] == "raytrace":  # the same frame by rays (raster_edu.raytrace)
        color, fragments = trace_scene(scene, clamp="no_clamp" not in mistakes)
        if scene.render["output"] in views.BUFFER_OUTPUTS:
            color = views.buffer_image(scene.render["output"], fragments)
        elif ao_term.weighs_ambient(scene.render):  # AO on the primary hits' ambient term
            ambient = ao_term.traced_ambient(scene, fragments.face_id)
            color = ao_term.weigh(color, ambient, ao_term.measure(scene)[0])
        frame = framebuffer(color, fragments, scene, clamp="no_clamp" not in mistakes)
        return split_objects(frame, *traced_face_tables(scene))
    if scene.render["method"] == "pathtrace":  # the reference: Monte Carlo paths (raster_edu.gi)
        color, _, fragments = path_trace(scene)
        return split_objects(framebuffer(color, fragments, scene), *traced_face_tables(scene))
    color, fragments = radiosity_image(scene)  # method = "radiosity"
    return split_objects(framebuffer(color, fragments, scene), *face_tables(scene))


def rasterize_and_shade(scene: Scene, mistakes: frozenset) -> Frame:
    """The rasterizer's pipeline with local lighting (``render.method = "raster"``)."""
    options = scene.render
    width, height = scene.size
    geometry = transform_mesh(scene, renormalize="unnormalized_normals" not in mistakes)
    budget.check_raster_work(geometry.vertices_clip, geometry.faces, *scene.size)
    # The scene's mesh was validated when it was built, and transform_mesh checked the clip
    # coordinates: no need for rasterize()'s checks of arbitrary input.
    clipped = clip_mesh(geometry.vertices_clip, geometry.faces)
    window = window_coordinates(clipped.vertices_clip, width, height, "no_divide_by_w" not in mistakes)
    # Anti-aliasing: coverage and depth at every sample of the pattern (one sample at the pixel
    # centre without it); the frame's face_id and depth are each pixel's main fragment.
    antialiasing = options["antialiasing"] != "none"
    offsets = sample_offsets(options["samples"]) if antialiasing else PIXEL_CENTRE
    triangles = setup_triangles(
        clipped, window, width, height, options["cull_backfaces"], sample_reach(offsets)
    )
    bins = bin_triangles(triangles, height)
    draw_args = (triangles, bins, window, width, height, offsets, options["rasterizer"] == "scanline")
    depth_clear = 0.0 if "depth_cleared_to_near" in mistakes else 1.0
    if antialiasing:  # only SSAA shades the samples themselves; MSAA shades the fragments
        keep_samples = options["antialiasing"] == "ssaa"
        samples, fragments = sample_fragments(*draw_args, depth_clear, keep_samples)
        buffer = fragments.pixel
    else:
        buffer = sample_coverage(*draw_args, depth_clear).sample(0)
    if buffer.face_id.max(initial=-1) < 0:
        check_depth_range(geometry.vertices_clip)
    perspective = options["interpolation"] == "perspective"
    visibility = Visibility(buffer, triangles, window, perspective)
    if options["output"] in views.BUFFER_OUTPUTS:
        image = views.buffer_image(options["output"], resolve(visibility))
        return framebuffer(image, buffer, scene)
    clamp = "no_clamp" not in mistakes
    lighting = scene_lighting(scene, geometry, clamp=clamp)
    if antialiasing:
        is_light = options["output"] not in views.DATA_OUTPUTS
        linear = antialiased_color(
            options["antialiasing"],
            samples,
            offsets,
            fragments,
            triangles,
            window,
            perspective,
            (options["shading"], *geometry.shading_args()),
            lighting,
            options["tone_mapping"] if is_light else "none",
            scene.image["background"],
            clamp,
        )
        color = encode_gamma(linear, options["gamma"]) if is_light else linear
        return Frame(color.astype(np.float32, copy=False), buffer.depth.astype(np.float32), buffer.face_id)
    if options["shadows"] == "volume":  # one pass per light, masked by its stencil count
        lit = shadow_volume_pass(scene, geometry, buffer.depth, lighting.lights)
        color = shade_light_by_light(options["shading"], visibility, *geometry.shading_args(), lighting, lit)
    else:
        color = shade_fragments(options["shading"], visibility, *geometry.shading_args(), lighting)
    if ao_term.weighs_ambient(options):  # AO on the ambient term (raster_edu.gi.ambient)
        ambient = ao_term.raster_ambient(options["shading"], visibility, geometry.shading_args(), lighting)
        color = ao_term.weigh(color, ambient, ao_term.measure(scene)[0])
    # What the stages handed each other is read no more: at a million triangles it is over
    # 100 MB, freed here before the frame's own buffers are made (a large render's peak memory).
    del geometry, clipped, window, triangles, bins, draw_args, visibility, lighting
    return framebuffer(color, buffer, scene, clamp=clamp)


def face_tables(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """``(object_of_face, local_face)`` for the rasterizer's face ids: the objects' faces merged
    in object order (:meth:`Scene.build_mesh`); ``(None, None)`` for one object, whose face ids
    need no translation (two full-frame passes saved)."""
    counts = scene.object_face_counts()
    if len(counts) == 1:
        return None, None
    owner = np.repeat(np.arange(len(counts), dtype=np.int32), counts)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    return owner, (np.arange(counts.sum()) - np.repeat(starts, counts)).astype(np.int32)


def split_objects(frame: Frame, object_of_face: np.ndarray, local_face: np.ndarray) -> Frame:
    """The frame with ``face_id`` counted within each object and ``object_id`` filled in."""
    if object_of_face is None:  # one object: its face ids are the frame's, its id is 0
        if frame.object_id is not None:  # the framebuffer's pass wrote it
            return frame
        return Frame(frame.color, frame.depth, frame.face_id, np.minimum(frame.face_id, 0))
    drawn = frame.face_id >= 0
    ids = frame.face_id[drawn]
    object_id = np.full(frame.face_id.shape, -1, dtype=np.int32)
    face_id = np.full(frame.face_id.shape, -1, dtype=np.int32)
    object_id[drawn] = object_of_face[ids]
    face_id[drawn] = local_face[ids]
    return Frame(frame.color, frame.depth, face_id, object_id)


def apply_overrides(scene: Scene, overrides: dict) -> Scene:
    """The scene with keyword overrides applied, every value checked again.

    Checked again even without overrides: a :class:`Scene`'s dicts can be changed after
    :func:`load_scene` checked them (``scene.render["pcf"] = 2``), and no renderer (this one, the
    numpy and OpenGL twins, ``explain``) may draw a value that was never checked.
    """
    return scene.with_values(override_keys(overrides))


def override_keys(overrides: dict) -> dict:
    """Keyword overrides as the dotted scene keys they replace: ``shading`` is ``render.shading``,
    ``width`` is ``image.width`` (the one place that routes them; the command line uses it too)."""
    changes = {}
    for key, value in overrides.items():
        if key in RENDER_OVERRIDES:
            changes[f"render.{key}"] = value
        elif key in IMAGE_OVERRIDES:
            changes[f"image.{key}"] = value
        else:
            allowed = RENDER_OVERRIDES + IMAGE_OVERRIDES
            hint = did_you_mean(str(key), allowed)
            raise SceneError(f"render: unknown override {key!r}{hint}; allowed: {', '.join(allowed)}")
    return changes


def transform_mesh(scene: Scene, renormalize: bool = True) -> Geometry:
    """Object → world (positions and normals) → clip space.

    The normal matrix scales normals when the model matrix scales; they are made unit length
    again unless ``renormalize=False`` (the ``unnormalized_normals`` mistake).

    Clip coordinates are rounded to float32, the precision of a GPU's vertex stage, so that the
    OpenGL cross-check sees exactly the vertices this rasterizer sees.
    """
    mesh = scene.build_mesh()
    model = scene.model_matrix()
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    vertices_world, vertices_clip = world_and_clip(model, clip_from_world, mesh.vertices)
    if renormalize:
        normals_world = transform_normals(normal_matrix(model), mesh.normals)
    else:  # the unnormalized-normals mistake
        normals_world = mesh.normals @ normal_matrix(model).T
    if not np.isfinite(vertices_clip.sum()):  # one pass: a NaN or inf anywhere makes the sum so
        # Scene values are bounded (raster_edu.scene.validation.MAX_MAGNITUDE), so this takes an extreme
        # mix of them, e.g. a narrow field of view on a far, scaled-up mesh.
        raise SceneError(
            "mesh: clip-space coordinates overflow float32; bring mesh.scale, the mesh "
            "coordinates and camera.fov_y/height nearer to ordinary values"
        )
    return Geometry(
        vertices_world, normals_world, vertices_clip, mesh.faces, scene.face_objects(), mesh.uv_source
    )


def scene_lighting(scene: Scene, geometry: Geometry | None = None, clamp: bool = True) -> Lighting:
    """The camera, the objects' materials, the lights and shadow maps packed for the shading
    kernels.

    For a ``light:N`` output only light N is packed. The shadow pass needs the transformed mesh;
    ``geometry`` saves transforming it again. ``clamp=False`` (the ``no_clamp`` mistake) has the
    kernels return the colour unclamped (:func:`raster_edu.shade.views.kernel_output`), as they
    do with ambient occlusion on (:func:`raster_edu.gi.ambient.kernel_output`).
    """
    cam = scene.camera
    eye = np.asarray(cam["eye"], dtype=float)
    view_dir = np.asarray(cam["target"], dtype=float) - eye
    view_dir /= np.linalg.norm(view_dir)
    ambient, lights = pack_lights(scene.lights, only=light_output_index(scene.render["output"]))
    shadows = no_shadow_maps()
    if scene.render["shadows"] == "map":
        shadows = shadow_pass(scene, geometry or transform_mesh(scene), lights)
    return Lighting(
        eye,
        view_dir,
        cam["projection"] == "orthographic",
        pack_materials(scene.object_materials()),
        ambient,
        lights,
        shadows.kernel_args(),
        ao_term.kernel_output(scene.render, clamp),
        scene_textures(scene, geometry),
    )


def scene_textures(scene: Scene, geometry: Geometry | None = None) -> SurfaceTextures:
    """The objects' texture maps (:mod:`raster_edu.scene.texture_images`), packed with their
    filter and wrap, the mesh's corner UVs and, if a material has a normal map, its world-space
    tangent frames. Without maps, nothing is loaded or transformed."""
    materials = [material for material, _ in scene.object_materials()]
    if not has_maps(materials):
        return untextured(len(materials))
    sections = [
        f"objects[{index}].material" if scene.objects else "material" for index in range(len(materials))
    ]
    table = material_textures(materials, scene.base_dir, sections)
    geometry = geometry or transform_mesh(scene)
    tangents = np.zeros((0, 3, 4))
    if any("normal_map" in material for material in materials):
        tangents = tangent_frames(
            geometry.vertices_world, geometry.faces, geometry.normals_world, geometry.uvs
        )
    return SurfaceTextures(table, np.ascontiguousarray(geometry.uvs), tangents)


def shadow_pass(scene: Scene, geometry: Geometry, lights: np.ndarray) -> ShadowMaps:
    """Render every light's shadow map(s) with the scene's rasterizer; fills the packed lights'
    ``L_SHADOW`` columns in place. Maps are framed on the mesh's bounding sphere."""
    centre, radius = bounding_sphere(geometry.vertices_world)
    size = scene.render["shadow_map_size"]
    light_views = assign_shadow_maps(lights, centre, radius, size)
    return stack_shadow_maps(
        light_views,
        geometry.vertices_world,
        geometry.faces,
        size,
        scene.render["shadow_bias"],
        scene.render["pcf"],
    )


def shadow_volume_pass(scene: Scene, geometry: Geometry, depth: np.ndarray, lights: np.ndarray) -> np.ndarray:
    """``(k, H, W) bool``: where each packed light reaches the surface in the depth buffer past
    the shadow volumes of the mesh's closed parts (z-fail counting, right with the eye inside a
    volume too; :mod:`raster_edu.shade.shadows.volumes`)."""
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    _, radius = bounding_sphere(geometry.vertices_world)
    return volume_masks(
        lights,
        geometry.vertices_world,
        geometry.vertices_clip,
        geometry.faces,
        clip_from_world,
        depth,
        radius,
    )


def encode_gamma(linear: np.ndarray, gamma) -> np.ndarray:
    """Linear [0, 1] values to display values: ``c^(1/γ)``, or the sRGB transfer curve."""
    if gamma == "srgb":
        return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.power(linear, 1 / 2.4) - 0.055)
    if gamma == 1.0:
        return linear
    return np.power(linear, 1.0 / gamma)


def framebuffer(color: np.ndarray, fragments, scene: Scene, clamp: bool = True) -> Frame:
    """The Frame of shaded ``(H, W, 3)`` colours and what the rasterizer found: ``fragments`` is
    any record with ``face_id`` and ``depth`` (H, W) arrays — a
    :class:`raster_edu.raster.coverage.VisibilityBuffer` or a
    :class:`raster_edu.raster.rasterize.Fragments`. Tone mapping (views of light only), the
    background where nothing was drawn, then gamma (views of light only; the background is
    linear too). The depth view shows the whole depth buffer, so it gets no background.

    ``clamp=False`` is the ``no_clamp`` mistake: values outside [0, 1] stay in the frame."""
    face_id, depth = fragments.face_id, fragments.depth
    output = scene.render["output"]
    is_light = output not in views.DATA_OUTPUTS
    if is_light:
        color = views.tone_map(color, scene.render["tone_mapping"])
    linear = np.empty(color.shape, dtype=np.float32)
    depth_frame = np.empty(depth.shape, dtype=np.float32)
    object_id = np.empty(face_id.shape, dtype=np.int32)
    background = np.asarray(scene.image["background"], dtype=np.float64)
    with_background = output != "depth"
    run_chunks(
        _frame_rows,
        len(color),
        ROW_CHUNK,
        color,
        face_id,
        depth,
        background,
        with_background,
        clamp,
        linear,
        depth_frame,
        object_id,
    )
    color = encode_gamma(linear, scene.render["gamma"]) if is_light else linear
    # object_id as one object sees it; split_objects gives a scene of several their own ids.
    return Frame(color.astype(np.float32, copy=False), depth_frame, face_id, object_id)


@kernel
def _frame_rows(
    start, stop, color, face_id, depth, background, with_background, clamp, out_color, out_depth, out_object
):
    """Image rows ``[start, stop)`` of the frame: the background where ``face_id`` is −1 (if
    ``with_background``), else the colour clamped to [0, 1] (unless ``clamp`` is off), as
    float32, the depth as float32, and the object id of a one-object scene (0 where a face
    shows, −1 elsewhere) — one pass instead of numpy's where, clip, astype and minimum."""
    for row in range(start, stop):
        for col in range(color.shape[1]):
            out_depth[row, col] = depth[row, col]
            out_object[row, col] = 0 if face_id[row, col] >= 0 else -1
            drawn = face_id[row, col] >= 0 or not with_background
            for c in range(3):
                value = color[row, col, c] if drawn else background[c]
                out_color[row, col, c] = smaller(larger(value, 0.0), 1.0) if clamp else value
