"""Property tests (hypothesis) over random meshes, cameras, lights and render options.

Whatever the input, render() either raises the documented ValueError (naming a field) or returns
a frame whose colours are finite and in [0, 1], whose depth is in [0, 1] where something was drawn
(and exactly 1 elsewhere) and whose face ids name real faces. The rasterizer alone gets random clip
coordinates, including points behind the eye, at w = 0 and far outside the view.

The search is derandomized and small (tens of examples per property), so the suite stays fast
and gives the same result on every run; tools/fuzz.py is the long random run.
"""

import re

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from raster_edu import load_scene, render
from raster_edu.raster.rasterize import RASTERIZERS, rasterize
from raster_edu.shade import reflection
from raster_edu.shade.shading import SHADING_MODES

SETTINGS = settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
FIELD = re.compile(r"^[a-z_]+(\[\d+\])?(\.[a-z_0-9]+(\[\d+\])?)*: ")

coordinate = st.floats(-4.0, 4.0, allow_nan=False, width=32)
point = st.lists(coordinate, min_size=3, max_size=3)
unit_interval = st.floats(0.0, 1.0, allow_nan=False)
color = st.lists(st.floats(0.0, 2.0), min_size=3, max_size=3)


@st.composite
def meshes(draw):
    n = draw(st.integers(3, 24))
    vertices = draw(st.lists(point, min_size=n, max_size=n))
    faces = draw(st.lists(st.lists(st.integers(0, n - 1), min_size=3, max_size=3), max_size=40))
    mesh = {"vertices": vertices, "faces": faces}
    if draw(st.booleans()):  # given normals, some of them zero or tiny
        normal = st.lists(st.sampled_from([0.0, 1e-30, -1.0, 0.5, 3.0]), min_size=3, max_size=3)
        mesh["normals"] = draw(st.lists(normal, min_size=n, max_size=n))
    if draw(st.booleans()):
        mesh["scale"] = draw(st.sampled_from([1.0, 0.01, 100.0, [1.0, -2.0, 0.5]]))
        mesh["rotate_deg"] = draw(point)
        mesh["translate"] = draw(point)
    return mesh


primitives = st.sampled_from(
    [
        {"primitive": "icosphere", "subdivisions": 1},
        {"primitive": "cube"},
        {"primitive": "plane", "size": 50.0, "rotate_deg": [-90.0, 0.0, 0.0]},
        {"primitive": "teapot", "subdivisions": 2},
        {"primitive": "torus_knot", "segments": 32, "sides": 6},
    ]
)


@st.composite
def cameras(draw):
    camera = {
        "eye": draw(point),
        "target": draw(point),
        "up": draw(st.sampled_from([[0, 1, 0], [1, 0, 0], [0, 0, 1]])),
    }
    camera["projection"] = draw(st.sampled_from(["perspective", "orthographic"]))
    camera["fov_y"] = draw(st.floats(1.0, 170.0))
    camera["near"] = draw(st.sampled_from([0.01, 0.1, 1.0]))
    camera["far"] = draw(st.sampled_from([5.0, 100.0, 1e6]))
    camera["height"] = draw(st.floats(0.1, 10.0))
    return camera


@st.composite
def lights(draw):
    kind = draw(st.sampled_from(["ambient", "directional", "point", "spot", "area"]))
    light = {"type": kind, "color": draw(color), "intensity": draw(st.floats(0.0, 5.0))}
    if kind in ("directional", "spot"):
        light["direction"] = draw(point)
    if kind in ("point", "spot", "area"):
        light["position"] = draw(point)
        falloff = [[1, 0, 0], [0, 0, 1], [0, 1, 0], [0.5, 0.2, 0.1], "inverse-square"]
        light["attenuation"] = draw(st.sampled_from(falloff))
    if kind == "spot":
        light["inner_deg"] = draw(st.floats(0.0, 89.0))
        light["outer_deg"] = draw(st.floats(light["inner_deg"], 89.0))
    if kind == "area":
        light.update(normal=draw(point), up=draw(point), size=[draw(st.floats(0.01, 2.0))] * 2)
        light["samples"] = draw(st.sampled_from([1, 4, 9]))
    return light


# Each reflection model's parameters over their whole valid range, ends included (ior is left
# out: it is the alternative to f0).
MODEL_PARAMETERS = {
    "shininess": st.sampled_from([0.0, 0.5, 1.0, 32.0, 1000.0, 1e6]),
    "m": st.floats(1e-3, 1.0),
    "roughness": st.floats(0.01, 1.0),
    "metallic": unit_interval,
    "f0": unit_interval,
    "sigma": st.floats(0.0, np.pi / 2),
    "alpha_x": st.floats(0.01, 1.0),
    "alpha_y": st.floats(0.01, 1.0),
    "tangent_axis": st.lists(st.sampled_from([0.0, 1.0, -1.0, 1e-3]), min_size=3, max_size=3),
    "distribution": st.sampled_from(sorted(reflection.DISTRIBUTIONS)),
    "geometry": st.sampled_from(sorted(reflection.GEOMETRIES)),
    "denominator": st.sampled_from(sorted(reflection.DENOMINATORS)),
}


@st.composite
def scenes(draw):
    model = draw(st.sampled_from(sorted(reflection.MODELS)))
    material = {
        "color": draw(color),
        "ka": draw(unit_interval),
        "kd": draw(unit_interval),
        "ks": draw(unit_interval),
    }
    for key in reflection.MODEL_KEYS[model]:
        if key in MODEL_PARAMETERS and draw(st.booleans()):
            material[key] = draw(MODEL_PARAMETERS[key])
    return {
        "image": {"width": draw(st.integers(1, 24)), "height": draw(st.integers(1, 24))},
        "camera": draw(cameras()),
        "mesh": draw(st.one_of(meshes(), primitives)),
        "material": material,
        "lights": draw(st.lists(lights(), max_size=3)),
        "render": {
            "shading": draw(st.sampled_from(sorted(SHADING_MODES))),
            "model": model,
            "rasterizer": draw(st.sampled_from(RASTERIZERS)),
            "interpolation": draw(st.sampled_from(["perspective", "affine"])),
            "cull_backfaces": draw(st.booleans()),
            "gamma": draw(st.sampled_from([1.0, 2.2, "srgb", 0.5])),
            "shadows": draw(st.booleans()),
            "shadow_map_size": 16,
            "pcf": draw(st.sampled_from([1, 3])),
            "output": draw(
                st.sampled_from(
                    ["color", "ambient", "diffuse", "specular", "normals", "depth", "face_id", "light:0"]
                )
            ),
            "tone_mapping": draw(st.sampled_from(["none", "reinhard"])),
        },
    }


def check_frame(frame, width, height, face_count):
    assert frame.color.shape == (height, width, 3) and frame.color.dtype == np.float32
    assert np.all(np.isfinite(frame.color))
    assert frame.color.min() >= 0.0 and frame.color.max() <= 1.0
    covered = frame.face_id >= 0
    assert np.all((frame.depth[covered] >= 0.0) & (frame.depth[covered] <= 1.0))
    assert np.all(frame.depth[~covered] == 1.0)
    assert frame.face_id.min() >= -1 and frame.face_id.max() < face_count


@SETTINGS
@given(scenes())
def test_render_gives_a_valid_frame_or_a_value_error(data):
    try:
        scene = load_scene(data)
        frame = render(scene)
    except ValueError as error:
        assert FIELD.match(str(error)), f"the error does not name a field: {error}"
        return
    check_frame(frame, data["image"]["width"], data["image"]["height"], len(scene.build_mesh().faces))


@SETTINGS
@given(scenes(), st.sampled_from([0.0, 0.5]), st.sampled_from([0.0, 0.4, 1.0]), st.sampled_from([1, 4]))
def test_ray_traced_frames_are_valid_too(data, reflectivity, transparency, samples):
    material = {**data.get("material", {}), "reflectivity": reflectivity, "transparency": transparency}
    render_table = {**data.get("render", {}), "method": "raytrace", "samples": samples}
    data = {**data, "material": material, "render": render_table}
    try:
        scene = load_scene(data)
        frame = render(scene)
    except ValueError as error:
        assert FIELD.match(str(error)), f"the error does not name a field: {error}"
        return
    check_frame(frame, data["image"]["width"], data["image"]["height"], len(scene.build_mesh().faces))


@SETTINGS
@given(scenes(), st.sampled_from(["shading", "model", "rasterizer", "width", "gamma", "cull_backfaces"]))
def test_bad_override_values_are_value_errors(data, key):
    bad = {
        "shading": "toon",
        "model": 7,
        "rasterizer": None,
        "width": -1,
        "gamma": float("nan"),
        "cull_backfaces": 1,
    }
    try:
        render(data, **{key: bad[key]})
    except ValueError as error:
        assert FIELD.match(str(error))
    else:
        raise AssertionError(f"override {key}={bad[key]!r} was accepted")


clip_value = st.one_of(
    st.floats(-3.0, 3.0),
    st.sampled_from([0.0, -0.0, 1e-30, -1e-30, 1e6, -1e6, 1e30, -1e30, 3e38]),
)


@SETTINGS
@given(
    st.lists(st.lists(clip_value, min_size=4, max_size=4), min_size=1, max_size=16),
    st.data(),
    st.integers(1, 20),
    st.integers(1, 20),
    st.sampled_from(RASTERIZERS),
    st.booleans(),
)
def test_rasterize_any_clip_coordinates(vertices, data, width, height, rasterizer, cull):
    clip = np.array(vertices)
    n = len(clip)
    faces = np.array(
        data.draw(st.lists(st.lists(st.integers(0, n - 1), min_size=3, max_size=3), max_size=24))
    )
    faces = faces.reshape(-1, 3)
    fragments = rasterize(clip, faces, width, height, rasterizer=rasterizer, cull_backfaces=cull)
    covered = fragments.face_id >= 0
    assert fragments.face_id.max() < max(len(faces), 0) or not covered.any()
    assert np.all((fragments.depth[covered] >= 0.0) & (fragments.depth[covered] <= 1.0))
    assert np.all(np.isfinite(fragments.bary))
    np.testing.assert_allclose(fragments.bary[covered].sum(axis=1), 1.0, atol=1e-6)
    assert np.all(fragments.bary[covered] >= -1e-6)
    other = rasterize(
        clip, faces, width, height, rasterizer=RASTERIZERS[rasterizer == "barycentric"], cull_backfaces=cull
    )
    np.testing.assert_array_equal(fragments.face_id, other.face_id)


scalar = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**20), 10**20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
)
anything = st.recursive(
    scalar,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=3),
    max_leaves=8,
)


@SETTINGS
@given(
    st.sampled_from(["image", "camera", "mesh", "material", "render", "lights"]),
    st.sampled_from(
        [
            "width",
            "height",
            "background",
            "eye",
            "target",
            "up",
            "fov_y",
            "near",
            "far",
            "projection",
            "primitive",
            "vertices",
            "faces",
            "normals",
            "scale",
            "color",
            "ka",
            "shininess",
            "shading",
            "model",
            "gamma",
            "cull_backfaces",
        ]
    ),
    anything,
)
def test_any_value_for_any_key_is_accepted_or_a_value_error(section, key, value):
    data = {"image": {"width": 6, "height": 5}}
    if section == "lights":
        data["lights"] = [{"type": "point", "position": [1, 1, 1], key: value}]
    else:
        data.setdefault(section, {})[key] = value
    try:
        frame = render(data)
    except ValueError as error:
        assert FIELD.match(str(error)), f"the error does not name a field: {error}"
        return
    assert np.all(np.isfinite(frame.color)) and frame.color.min() >= 0 and frame.color.max() <= 1
