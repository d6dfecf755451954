"""Every example scene in scenes/ loads, renders at a small size, and shows what it says it shows."""

from pathlib import Path

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.teaching.course import SCENE_DIR

SCENES = sorted(SCENE_DIR.glob("*.toml"))
SMALL = {"width": 48, "height": 40}


def test_the_teachers_scenes_are_there():
    names = {path.stem for path in SCENES}
    assert {"teapot", "spotlight", "cook_torrance", "oren_nayar", "area_light_shadows", "knot_blinn"} <= names


@pytest.mark.parametrize("path", SCENES, ids=[path.stem for path in SCENES])
def test_scene_renders_something(path: Path):
    scene = load_scene(path)
    room = scene.render["method"] == "radiosity"  # a room seen from its open side fills the frame
    if room:
        scene = scene.with_values({"radiosity.patches": 150})
    frame = render(scene, **SMALL, shadow_map_size=128)
    covered = frame.face_id >= 0
    assert 0.05 < covered.mean() < (1.0 if room else 0.95), (
        "the objects should fill part of the frame, not all or none"
    )
    lit = frame.color[covered].max(axis=1)
    assert lit.max() > 0.3 and lit.std() > 0.02, "a lit, shaded object, not a flat or dark silhouette"
    assert np.all((frame.color >= 0) & (frame.color <= 1))
    # The scene's [image] size is what a student gets without overrides.
    assert scene.size[0] >= 320 and scene.size[1] >= 240


def test_area_light_casts_a_soft_shadow():
    path = SCENE_DIR / "area_light_shadows.toml"
    lit = render(path, **SMALL, shadows=False).color
    shadowed = render(path, **SMALL).color
    darker = (lit - shadowed).max(axis=2)
    assert (darker > 0.05).sum() > 10  # the sphere shadows the floor
    # A penumbra: pixels partly darkened, between the unshadowed and the ambient-only value.
    ambient = render(path, **SMALL, output="ambient").color
    partial = (shadowed.max(axis=2) > ambient.max(axis=2) + 0.05) & (darker > 0.02)
    assert partial.sum() > 5
    # One sample makes it a hard shadow: fewer partly lit pixels.
    hard = load_scene(path).with_values({"lights.1.samples": 1})
    hard_shadowed = render(hard, **SMALL).color
    hard_partial = (hard_shadowed.max(axis=2) > ambient.max(axis=2) + 0.05) & (
        (render(hard, **SMALL, shadows=False).color - hard_shadowed).max(axis=2) > 0.02
    )
    assert hard_partial.sum() < partial.sum()


def test_oren_nayar_scene_at_sigma_zero_is_lambert():
    path = SCENE_DIR / "oren_nayar.toml"
    rough = load_scene(path).with_values({"material.sigma": 0.0})
    lambert = load_scene(path).with_values({"render.model": "lambert"})
    np.testing.assert_allclose(render(rough, **SMALL).color, render(lambert, **SMALL).color, atol=1e-6)


def test_cook_torrance_scene_needs_its_tone_mapping():
    path = SCENE_DIR / "cook_torrance.toml"
    radiance = render(path, **SMALL, tone_mapping="none", gamma=1.0, mistakes=("no_clamp",)).color
    assert radiance.max() > 1.0  # the highlights exceed 1: without Reinhard they would clip
