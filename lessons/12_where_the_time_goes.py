# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 12: where the time goes — a visibility buffer, binning and threads
#
# A frame costs something per vertex (the transforms), per triangle (clipping, setup, finding
# the pixels it covers) and per pixel (the depth test, interpolation, the lighting equation).
# A million-triangle mesh on a million-pixel image has both in plenty, so how a rasterizer
# organises its work decides how fast it is. raster_edu does three things:
#
# - **A visibility buffer (shading after visibility).** It rasterizes first, keeping only the
#   nearest face's id and its barycentric weights at each pixel, and lights afterwards. A
#   *forward* renderer lights every fragment that passes the depth test at the moment it is
#   drawn, including the ones a nearer triangle later covers; here every visible pixel is lit
#   exactly once. This is often loosely called deferred shading, but it is not the classic
#   **G-buffer** kind: a G-buffer stores the *attributes* (position, normal, material) of the
#   nearest fragment at every pixel, several floats each, and lighting reads them back. A
#   visibility buffer stores only *which* triangle and *where* in it, and the shading pass
#   fetches the vertices and interpolates the attributes itself — less memory per pixel, at the
#   price of interpolating again when shading (raster_edu's `Fragments`: `face_id`, `bary`,
#   `depth`).
# - **Binning.** The image is cut into bands of rows, and each band gets the list of triangles
#   that reach into it, in the mesh's order. Bands share no pixel, so they can be drawn at the
#   same time, each by one thread.
# - **Threads that cannot change the answer.** Every stage is cut into chunks (vertices,
#   triangles, bands, rows) that write only their own part of the output; which thread takes
#   which chunk then makes no difference to the image, bit for bit.

# %%
import time

import numpy as np

try:
    import resource  # page-fault counts (Linux and macOS; not on Windows)
except ImportError:
    resource = None

from raster_edu import render
from raster_edu.core import workers
from raster_edu.raster.binning import BAND, bin_triangles
from raster_edu.raster.clipping import clip_mesh
from raster_edu.raster.edges import window_coordinates
from raster_edu.raster.rasterize import visible_surfaces
from raster_edu.raster.setup import setup_triangles
from raster_edu.render import framebuffer, scene_lighting, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.shade import shading
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.plotting import compare, image_grid

lesson = setup("12")
sphere = {
    "image": {"width": lesson.size, "height": lesson.size},
    "mesh": {"primitive": "icosphere", "subdivisions": 3},
    "render": {"shading": "phong", "model": "blinn-phong"},
}


def with_subdivisions(scene: dict, subdivisions: int) -> dict:
    return {**scene, "mesh": {"primitive": "icosphere", "subdivisions": subdivisions}}


# %% [markdown]
# ## Exercise 1: how often the lighting equation runs
# Shading after visibility lights each mode's points once: flat shading the faces some pixel shows,
# Gouraud the vertices of those faces, Phong every covered pixel. Count them for a sphere of 80
# to 327 680 triangles. Predict before running: for the finest sphere, which mode evaluates the
# lighting equation most often — flat, gouraud or phong?

# %%
my_busiest_mode = None

# %%
counts = []
for subdivisions in (1, 3, 5, 7):
    scene = with_subdivisions(sphere, subdivisions)
    frame = render(scene)
    faces = transform_mesh(load_scene(scene)).faces
    visible = np.unique(frame.face_id[frame.face_id >= 0])
    counts.append(
        {
            "triangles": len(faces),
            "flat": len(visible),
            "gouraud": len(np.unique(faces[visible])),
            "phong": int(np.count_nonzero(frame.face_id >= 0)),
        }
    )
print(f"{'triangles':>10} {'flat':>8} {'gouraud':>8} {'phong':>8}   (lighting evaluations)")
for row in counts:
    print(f"{row['triangles']:>10} {row['flat']:>8} {row['gouraud']:>8} {row['phong']:>8}")
finest = counts[-1]
predict(
    "busiest mode at 327 680 triangles", my_busiest_mode, max(("flat", "gouraud", "phong"), key=finest.get)
)
# The Phong count follows the pixels, not the triangles: the sphere covers about the same pixels
# however finely it is cut. Once triangles are smaller than pixels, flat shading lights about one
# face per pixel, and Gouraud can light more points than Phong (each visible face brings three
# vertices): per-vertex lighting is cheap only for large triangles.
phong = [row["phong"] for row in counts]
assert max(phong) - min(phong) < 0.1 * max(phong)  # ~the same pixels for 1000× the triangles
assert all(row["flat"] <= min(row["triangles"], row["phong"]) for row in counts)
lesson.save(compare(sphere, vary="mesh.subdivisions", values=[1, 3, 5, 7]), "same_pixels")

# %% [markdown]
# ## Exercise 2: the band lists
# Bin a 20 480-triangle sphere into bands of 16 rows. Every band lists its triangles in the
# mesh's order: when two triangles are equally near at a pixel the depth test keeps the first,
# so the order must not depend on who draws the band. A small triangle lands in one band; a
# triangle crossing a band boundary lands in two. The bars show each band's share of the work
# (the image's rows, top to bottom).

# %%
scene = load_scene(with_subdivisions(sphere, 5))
geometry = transform_mesh(scene)
width, height = scene.size
clipped = clip_mesh(geometry.vertices_clip, geometry.faces)
window = window_coordinates(clipped.vertices_clip, width, height)
offsets, members = bin_triangles(setup_triangles(clipped, window, width, height, False), height)
per_band = np.diff(offsets)
assert all(np.all(np.diff(members[offsets[b] : offsets[b + 1]]) > 0) for b in range(len(per_band)))
print(
    f"{len(members)} band entries for {len(geometry.faces)} triangles in {len(per_band)} bands of {BAND} rows"
)
# Band 0 holds window rows 0..15, which are the *bottom* rows of the image (window y is up).
rows_work = np.repeat(per_band, BAND)[:height][::-1]
bars = (np.arange(width)[None, :] < (width * rows_work / rows_work.max())[:, None]).astype(float)
lesson.save(
    image_grid([[render(scene).color, bars]], [["the frame", "triangles per band (bar length)"]]),
    "band_work",
)

# %% [markdown]
# ## Exercise 3: the thread count does not change the image
# Render with every chunk run on the calling thread alone, then with all threads, and compare
# the bytes. Predict first: how many pixels differ?

# %%
my_differing_pixels = None

# %%
together = render(scene)
all_threads = workers.thread_count
workers.thread_count = lambda: 1  # run_chunks asks this on every call
try:
    alone = render(scene)
finally:
    workers.thread_count = all_threads
differing = int(np.count_nonzero(np.any(alone.color != together.color, axis=2)))
predict("pixels that differ between 1 thread and all", my_differing_pixels, differing)
for name in ("color", "depth", "face_id"):
    assert np.array_equal(getattr(alone, name), getattr(together, name)), name
print(f"1 thread and {workers.thread_count()} threads: the same image, bit for bit")

# %% [markdown]
# ## Exercise 4: two threads, one cache line
# Each chunk of the shading kernel keeps its light sums in a small scratch array, written at
# every pixel. Processors move memory between cores in 64-byte *cache lines*: if two threads'
# scratch shared a line, every write by one would take the line away from the other (*false
# sharing*), and two threads would shade more slowly than one. So each chunk's scratch rows are
# `SCRATCH_ROW` doubles long: the part one chunk uses ends far enough before the next chunk's
# that no 64-byte line can hold both.

# %%
scratch = shading._scratch(4 * shading.ROW_CHUNK, shading.ROW_CHUNK)  # four chunks of rows
starts = [slot.ctypes.data for slot in scratch]
last_used = [start + (2 * shading.SCRATCH_ROW + 2) * 8 for start in starts]  # row 2, column 2
gaps = [following - used - 8 for used, following in zip(last_used, starts[1:])]
print("bytes between one chunk's last used double and the next chunk's first:", gaps)
assert min(gaps) >= 64

# %% [markdown]
# ## Exercise 5: time the stages
# The calls `render` makes, one at a time, on the 20 480-triangle sphere at this lesson's
# size. The figures depend on your machine; compare the stages with each other, and try a
# larger `--size` or more subdivisions to see which stage grows with what.


# %%
def milliseconds(call, repeats: int = 5) -> float:
    call()  # the first call may load or compile kernels
    start = time.perf_counter()
    for _ in range(repeats):
        call()
    return 1000 * (time.perf_counter() - start) / repeats


visibility = visible_surfaces(geometry.vertices_clip, geometry.faces, width, height)
lighting = scene_lighting(scene, geometry)
color = shading.shade_fragments("phong", visibility, *geometry.shading_args(), lighting)
buffer = visibility.buffer
stages = {
    "transforms (per vertex)": lambda: transform_mesh(scene),
    "rasterize to the visibility buffer (per triangle and pixel)": lambda: visible_surfaces(
        geometry.vertices_clip, geometry.faces, width, height
    ),
    "resolve and shade (per covered pixel)": lambda: shading.shade_fragments(
        "phong", visibility, *geometry.shading_args(), lighting
    ),
    "framebuffer (per pixel)": lambda: framebuffer(color, buffer, scene),
}
for name, call in stages.items():
    print(f"{name:>60}: {milliseconds(call):7.2f} ms")


# %% [markdown]
# ## Exercise 6: memory that comes back
# Memory a process has just been given is not there yet: the first write to each of its pages
# is a *page fault*, in which the kernel stops the program, finds a page and fills it with
# zeros. Writing the same buffer a second time costs only the writing. A 1024² frame makes
# about 50 MB of buffers and frees most of them as `render` returns; if every frame's buffers
# were new memory, a caller who drops each frame (`render(scene).save(...)` in a loop) would pay
# the first-write price every frame. So `render` asks the C library's allocator to keep freed
# frame memory for the next frame (`raster_edu/core/memory.py`): on the machines these lessons
# were written on, that was 3 000 page faults and 15 ms of a 50 ms frame. Predict first: of two
# writes over the same new 100 MB buffer, which is slower, the first or the second?

# %%
my_slower_write = None  # "first" or "second"


# %%
def page_faults() -> int:
    """Page faults of this process so far that needed no disk (0 where ``resource`` is missing)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt if resource else 0


buffer_100mb = np.empty(100 * 2**20 // 8)  # given, not yet touched
write_ms, write_faults = [], []
for value in (1.0, 2.0):
    faults, start = page_faults(), time.perf_counter()
    buffer_100mb.fill(value)
    write_ms.append(1000 * (time.perf_counter() - start))
    write_faults.append(page_faults() - faults)
for name, ms, faults in zip(("first", "second"), write_ms, write_faults):
    print(f"{name} write over 100 MB: {ms:6.1f} ms, {faults:5d} page faults")
predict("the slower write", my_slower_write, "first" if write_ms[0] > write_ms[1] else "second")
del buffer_100mb
large = {**sphere, "image": {"width": 1024, "height": 1024}}
render(large)  # a first frame, dropped at once
faults = page_faults()
render(large)
print(f"a 1024² render after a dropped frame: {page_faults() - faults} page faults")
# The kernel may hand out 2 MB pages (transparent huge pages) for a large buffer, so the first
# write can fault far fewer times than 100 MB / 4 KB = 25 600, and still cost more than the
# second: each fault zeroes its whole page. The render reuses the pages its predecessor freed.
