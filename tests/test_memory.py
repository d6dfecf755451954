"""raster_edu.core.memory: a dropped frame's pages are reused by the next render, not faulted in anew."""

import json
import subprocess
import sys

import pytest

from raster_edu.core.memory import keep_freed_memory

# Renders a 1024² frame three times, dropping each, and reports the page faults of the last one.
# In a fresh interpreter, so that no earlier test has shaped the heap.
PROBE = """
import json, resource, sys
import raster_edu
if sys.argv[1] == "glibc-default":  # leave glibc's thresholds alone
    sys.modules["raster_edu.render"].keep_freed_memory = lambda: False
scene = raster_edu.load_scene({
    "image": {"width": 1024, "height": 1024},
    "mesh": {"primitive": "icosphere", "subdivisions": 3},
    "render": {"shading": "phong"},
})
for _ in range(2):
    raster_edu.render(scene)
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
raster_edu.render(scene)
print(json.dumps({"faults": resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before}))
"""

FRAME_PAGES = 1024 * 1024 * (3 * 8 + 3 * 4 + 4 + 4) // 4096  # float64 colour, the frame's arrays


def faults_of_third_render(mode: str) -> int:
    result = subprocess.run(
        [sys.executable, "-c", PROBE, mode], capture_output=True, text=True, check=True, timeout=600
    )
    return json.loads(result.stdout.strip().splitlines()[-1])["faults"]


@pytest.mark.skipif(not keep_freed_memory(), reason="glibc's mallopt is not available here")
def test_dropped_frames_memory_is_reused():
    kept = faults_of_third_render("keep")
    assert kept < FRAME_PAGES / 10
    # Without the thresholds, glibc hands the dropped frame back to the kernel and the next
    # render touches most of its pages fresh: the saving is real, not an accident of the heap.
    assert faults_of_third_render("glibc-default") > 4 * max(kept, 50)
