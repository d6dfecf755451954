"""Scene files: the documented keys load as written; mistakes name the key."""

import textwrap

import pytest

from raster_edu import load_scene

ISSUE_SCENE = """
[image]
width = 512
height = 512
background = [0.0, 0.0, 0.0]

[camera]
eye = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
projection = "perspective"
fov_y = 45.0
near = 0.1
far = 100.0

[mesh]
primitive = "icosphere"
subdivisions = 5

[material]
color = [0.8, 0.3, 0.2]
specular_color = [1.0, 1.0, 1.0]
ka = 0.1
kd = 0.7
ks = 0.5
shininess = 32.0

[[lights]]
type = "ambient"
color = [1.0, 1.0, 1.0]
intensity = 1.0

[[lights]]
type = "point"
position = [2.0, 2.0, 3.0]
color = [1.0, 1.0, 1.0]
intensity = 1.0
attenuation = [1.0, 0.0, 0.0]

[render]
shading = "phong"
model = "blinn-phong"
rasterizer = "barycentric"
interpolation = "perspective"
cull_backfaces = false
gamma = 1.0
"""


def test_the_documented_scene_file_loads(tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text(ISSUE_SCENE)
    scene = load_scene(path)
    assert scene.size == (512, 512)
    assert scene.mesh["subdivisions"] == 5
    assert [light["type"] for light in scene.lights] == ["ambient", "point"]
    assert scene.render["model"] == "blinn-phong"
    assert scene.base_dir == str(tmp_path)


def test_defaults_make_a_complete_scene():
    scene = load_scene({})
    assert scene.render["shading"] == "phong"
    assert scene.build_mesh().faces.shape[1] == 3


def test_lambert_is_an_accepted_old_name_of_flat():
    assert load_scene({"render": {"shading": "lambert"}}).render["shading"] == "flat"


def test_mesh_file_is_relative_to_the_scene(tmp_path):
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "scene.toml").write_text('[mesh]\nfile = "models/tri.obj"\n')
    assert len(load_scene(tmp_path / "scene.toml").build_mesh().faces) == 1


def test_inline_mesh():
    scene = load_scene({"mesh": {"vertices": [[0, 2, -2], [-1, -1, 1], [1, -1, 1]], "faces": [[0, 1, 2]]}})
    assert scene.build_mesh().vertices.shape == (3, 3)


def test_with_values_changes_dotted_keys_and_revalidates():
    scene = load_scene({})
    changed = scene.with_values(
        {"render.shading": "gouraud", "material.shininess": 8, "lights.1.intensity": 2}
    )
    assert changed.render["shading"] == "gouraud"
    assert changed.material["shininess"] == 8
    assert changed.lights[1]["intensity"] == 2
    assert scene.render["shading"] == "phong"  # the original is untouched
    with pytest.raises(ValueError, match=r"material\.ks"):
        scene.with_values({"material.ks": -1})


@pytest.mark.parametrize(
    "data, message",
    [
        ({"imgae": {}}, r"scene\.imgae: unknown key \(did you mean 'image'\?\)"),
        ({"image": {"widht": 3}}, r"image\.widht: unknown key \(did you mean 'width'\?\)"),
        ({"image": {"width": 0}}, r"image\.width: 0 must be between 1 and 8192"),
        ({"image": {"width": 2.5}}, r"image\.width: 2\.5 is not a whole number"),
        ({"image": {"background": [0, 0]}}, r"image\.background"),
        ({"camera": {"fov_y": 0}}, r"camera\.fov_y"),
        ({"camera": {"near": -1}}, r"camera\.near"),
        ({"camera": {"eye": [0, 0, 0]}}, r"camera\.target"),
        ({"camera": {"projection": "fisheye"}}, r"camera\.projection: 'fisheye' is not one of"),
        ({"mesh": {"primitive": "icosahedron"}}, r"mesh\.primitive: 'icosahedron'.*did you mean 'icosphere'"),
        ({"mesh": {"primitive": "icosphere", "subdivisions": 99}}, r"mesh\.subdivisions"),
        ({"mesh": {"primitive": "cube", "subdivisions": 2}}, r"mesh\.subdivisions: unknown key"),
        ({"mesh": {"primitive": "cube", "file": "x.obj"}}, r"mesh: give only one of"),
        ({"mesh": {"file": "missing.obj"}}, None),
        ({"material": {"shininess": -1}}, r"material\.shininess: -1 must be >= 0"),
        ({"material": {"color": [1, -0.5, 0]}}, r"material\.color"),
        ({"material": {"kd": "high"}}, r"material\.kd: 'high' is not a number"),
        ({"lights": [{"type": "spotlight"}]}, r"lights\[0\]\.type"),
        ({"lights": [{"type": "point"}]}, r"lights\[0\]\.position"),
        (
            {"lights": [{"type": "point", "position": [0, 0, 1], "attenuation": [0, 0, 0]}]},
            r"lights\[0\]\.attenuation",
        ),
        ({"lights": [{"type": "directional", "direction": [0, 0, 0]}]}, r"lights\[0\]\.direction"),
        ({"lights": [{"type": "ambient", "position": [0, 0, 0]}]}, r"lights\[0\]\.position: unknown key"),
        ({"render": {"shading": "smooth"}}, r"render\.shading"),
        ({"render": {"model": "blin-phong"}}, r"render\.model: 'blin-phong'.*did you mean 'blinn-phong'"),
        ({"render": {"rasterizer": "raytrace"}}, r"render\.rasterizer"),
        ({"render": {"cull_backfaces": "yes"}}, r"render\.cull_backfaces"),
        ({"render": {"gamma": 0}}, r"render\.gamma"),
    ],
)
def test_bad_values_name_the_key(data, message):
    with pytest.raises(ValueError, match=message or r"mesh\.file"):
        load_scene(data).build_mesh()


def test_bad_toml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        textwrap.dedent("""
        [image
        width = 3
    """)
    )
    with pytest.raises(ValueError, match="not valid TOML"):
        load_scene(bad)
    with pytest.raises(ValueError, match="does not exist"):
        load_scene(tmp_path / "nope.toml")
    with pytest.raises(ValueError, match="expected a TOML path or a dict"):
        load_scene(42)
