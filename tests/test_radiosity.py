"""Radiosity: hemicube form factors against closed forms, reciprocity, energy conservation, the
two solvers against each other and against the closed form of a uniformly glowing closed box,
and the rendered Cornell box (colour bleeding, objects)."""

from pathlib import Path

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.gi import radiosity as rad
from raster_edu.gi.emitters import emitter_form_factors, with_emitter_form_factors
from raster_edu.gi.hemicube import delta_form_factors, form_factors
from raster_edu.gi.patches import make_patches, subdivide

SCENES = Path(__file__).resolve().parent.parent / "scenes"


def square(z, facing_up):
    """A unit square in the plane ``z``, its front towards +z (``facing_up``) or −z."""
    faces = [[0, 1, 2], [0, 2, 3]] if facing_up else [[0, 2, 1], [0, 3, 2]]
    return {"vertices": [[-0.5, -0.5, z], [0.5, -0.5, z], [0.5, 0.5, z], [-0.5, 0.5, z]], "faces": faces}


def inward_box(material=None, patches=600):
    """A closed unit cube seen from inside (its faces turned inwards), one object."""
    cube = load_scene({"mesh": {"primitive": "cube"}}).build_mesh()
    table = {
        "vertices": cube.vertices.tolist(),
        "faces": cube.faces[:, ::-1].tolist(),
        "material": material or {},
    }
    return load_scene({"objects": [table], "radiosity": {"patches": patches, "tolerance": 1e-10}})


def test_delta_form_factors_of_a_hemicube_sum_to_one():
    top, side = delta_form_factors(256)
    assert top.sum() + 4 * side.sum() == pytest.approx(1.0, abs=2e-4)
    assert side[128:].sum() == 0.0  # below the horizon


def test_subdivision_keeps_shared_edges_shared():
    vertices = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    v, f, parent = subdivide(vertices, np.array([[0, 1, 2], [0, 2, 3]]), 4)
    assert len(f) == 32
    assert np.bincount(parent).tolist() == [16, 16]
    # each small triangle lies inside its parent: its centroid is on the parent's side of the diagonal
    centroids = v[f].mean(axis=1)
    assert np.all((centroids[:, 0] > centroids[:, 1]) == (parent == 0))
    # a watertight grid of 2 × 16 triangles has (4 + 1)² corners: nothing doubled on the diagonal
    assert len(np.unique(v.round(12), axis=0)) == len(v) == 25


def test_parallel_unit_squares_match_the_closed_form():
    """Two directly opposed unit squares one unit apart: F = 0.19982 (Siegel & Howell's table)."""
    scene = load_scene(
        {
            "objects": [{**square(0.0, True), "material": {}}, {**square(1.0, False), "material": {}}],
            "radiosity": {"patches": 256},
        }
    )
    patches = make_patches(scene)
    matrix = form_factors(patches, 64, progress=False)
    a, b = patches.object_id == 0, patches.object_id == 1
    f_ab = patches.areas[a] @ matrix[np.ix_(a, b)].sum(axis=1) / patches.areas[a].sum()
    assert f_ab == pytest.approx(0.19982, rel=0.01)


def test_ray_cast_form_factors_to_an_emitter_match_the_closed_form_and_see_blockers():
    """The same squares with the upper one glowing: the rays' area-to-area form factor is the
    closed form (the hemicube's is a centre sample); a third square between them, as large,
    hides the lamp and the form factor drops to 0."""
    lamp = {**square(1.0, False), "material": {"emission": [1.0, 1.0, 1.0]}}
    scene = load_scene(
        {"objects": [{**square(0.0, True), "material": {}}, lamp], "radiosity": {"patches": 64}}
    )
    patches = make_patches(scene)
    emitters, to_lamp = emitter_form_factors(scene, patches)
    floor = patches.object_id == 0
    assert np.all(patches.object_id[emitters] == 1)
    f_ab = patches.areas[floor] @ to_lamp[floor].sum(axis=1) / patches.areas[floor].sum()
    assert f_ab == pytest.approx(0.19982, rel=0.005)
    # reciprocity, as the solver receives it: A_i F_ij = A_j F_ji
    form = with_emitter_form_factors(np.zeros((len(patches), len(patches))), scene, patches)
    transfer = patches.areas[:, None] * form
    np.testing.assert_allclose(
        transfer[np.ix_(floor, emitters)], transfer[np.ix_(emitters, floor)].T, rtol=1e-12
    )
    blocker = {"vertices": [[-0.6, -0.6, 0.5], [0.6, -0.6, 0.5], [0.6, 0.6, 0.5], [-0.6, 0.6, 0.5]]}
    blocker["faces"], blocker["material"] = [[0, 1, 2], [0, 2, 3]], {}
    hidden = scene.with_values({"objects": [*scene.as_dict()["objects"], blocker]})
    hidden_patches = make_patches(hidden)
    _, blocked = emitter_form_factors(hidden, hidden_patches)
    assert blocked[hidden_patches.object_id == 0].max() == 0.0


def test_closed_box_rows_sum_to_one_and_are_reciprocal():
    scene = inward_box()
    patches = make_patches(scene)
    matrix = form_factors(patches, 64, progress=False)
    np.testing.assert_allclose(matrix.sum(axis=1), 1.0, atol=0.01)
    # reciprocity, wall against wall: A_I F_IJ = A_J F_JI (walls told apart by their normals)
    wall = np.argmax(np.abs(patches.normals) * 3 + (patches.normals > 0), axis=1)
    for i in range(6):
        for j in range(i + 1, 6):
            forward = patches.areas[wall == i] @ matrix[np.ix_(wall == i, wall == j)].sum(axis=1)
            back = patches.areas[wall == j] @ matrix[np.ix_(wall == j, wall == i)].sum(axis=1)
            assert forward == pytest.approx(back, rel=0.02)


def test_a_uniformly_glowing_closed_box_has_the_closed_form():
    """Every wall emits E and reflects ρ: L = E + ρ L everywhere, so L = E/(1 − ρ)."""
    emission, rho = np.array([0.5, 1.0, 2.0]), 0.6
    scene = inward_box({"emission": emission.tolist(), "color": [1.0, 1.0, 1.0], "kd": rho})
    solution = rad.radiosity(scene, progress=False)
    np.testing.assert_allclose(
        solution.radiance, np.tile(emission / (1 - rho), (len(solution.radiance), 1)), rtol=0.02
    )


@pytest.fixture(scope="module")
def cornell():
    scene = load_scene(SCENES / "cornell_box.toml").with_values(
        {"radiosity.patches": 400, "radiosity.tolerance": 1e-10, "image.width": 96, "image.height": 96}
    )
    return (
        scene,
        rad.radiosity(scene, progress=False),
        rad.radiosity(scene, solver="progressive", progress=False),
    )


def test_both_solvers_reach_the_same_solution(cornell):
    _, gathering, shooting = cornell
    scale = gathering.radiance.max()
    assert np.abs(gathering.radiance - shooting.radiance).max() <= 1e-4 * scale
    assert gathering.solver == "gauss-seidel" and shooting.solver == "progressive"
    for solution in (gathering, shooting):
        assert rad.residual(solution.reciprocal, solution.patches, solution.radiance) <= 1e-8 * scale
        assert solution.residuals[-1] < solution.residuals[0]  # the convergence record falls


def test_energy_is_conserved(cornell):
    _, solution, _ = cornell
    energy = solution.energy()
    np.testing.assert_allclose(energy["absorbed"] + energy["escaped"], energy["emitted"], rtol=1e-6)
    assert np.all(energy["escaped"] > 0)  # the box is open at the front


def test_the_ambient_term_stands_in_for_the_unshot_light(cornell):
    """An unfinished progressive solution plus its ambient estimate is nearer the converged
    brightness than the unfinished solution alone."""
    scene, converged, _ = cornell
    early = rad.radiosity(
        scene.with_values({"radiosity.max_iterations": 1}), solver="progressive", progress=False
    )
    assert early.unshot.max() > 0 and np.all(converged.unshot == 0)
    areas = early.patches.areas

    def mean(radiance):
        return areas @ radiance / areas.sum()

    target = mean(converged.radiance)
    without = np.abs(mean(early.display_radiance(ambient=False)) - target)
    with_ambient = np.abs(mean(early.display_radiance()) - target)
    assert np.all(with_ambient < without)
    full = rad.ambient_estimate(early.patches, early.patches.emission)
    assert rad.ambient_estimate(early.patches, 0.1 * early.patches.emission) == pytest.approx(0.1 * full)


def test_the_cornell_box_bleeds_colour(cornell):
    scene, _, _ = cornell
    frame = render(scene, gamma=1.0, tone_mapping="none")  # linear radiance, clamped at 1
    assert frame.color.shape == (96, 96, 3) and frame.color.dtype == np.float32
    names = [
        line.split("#")[1].strip()
        for line in (SCENES / "cornell_box.toml").read_text().splitlines()
        if line.startswith("[[objects]]")
    ]
    red, green, floor = names.index("red wall"), names.index("green wall"), names.index("floor")
    assert set(np.unique(frame.object_id)) >= {-1, red, green, floor}
    mean = {k: frame.color[frame.object_id == k].mean(axis=0) for k in (red, green)}
    assert mean[red][0] > 2 * mean[red][1] and mean[green][1] > 2 * mean[green][0]
    # the floor beside the red wall (image left) is redder than beside the green wall
    on_floor = frame.object_id == floor
    columns = np.nonzero(on_floor.any(axis=0))[0]
    left = frame.color[:, columns[:8]][on_floor[:, columns[:8]]].mean(axis=0)
    right = frame.color[:, columns[-8:]][on_floor[:, columns[-8:]]].mean(axis=0)
    assert left[0] / left[1] > right[0] / right[1]
    assert right[1] / right[0] > left[1] / left[0]


def test_objects_of_one_material_render_as_their_merged_mesh():
    material = {"color": [0.2, 0.6, 0.3]}
    objects = load_scene(
        {
            "objects": [
                {"primitive": "icosphere", "translate": [-0.6, 0.0, 0.0], "scale": 0.5, "material": material},
                {"primitive": "cube", "translate": [0.6, 0.0, 0.0], "scale": 0.5, "material": material},
            ],
            "image": {"width": 64, "height": 48},
        }
    )
    merged = objects.build_mesh()
    single = load_scene(
        {
            "mesh": {
                "vertices": merged.vertices.tolist(),
                "faces": merged.faces.tolist(),
                "normals": merged.normals.tolist(),
            },
            "material": material,
            "image": {"width": 64, "height": 48},
        }
    )
    a, b = render(objects), render(single)
    np.testing.assert_array_equal(a.color, b.color)
    counts = objects.object_face_counts()
    assert set(np.unique(a.object_id)) == {-1, 0, 1}
    np.testing.assert_array_equal(np.where(a.object_id == 1, a.face_id + counts[0], a.face_id), b.face_id)
    assert a.face_id.max() < counts.max()


def test_objects_errors_name_the_field():
    with pytest.raises(ValueError, match=r"objects\[1\]\.material\.shininess"):
        load_scene({"objects": [{"material": {}}, {"material": {"shininess": -1}}]})
    with pytest.raises(ValueError, match=r"objects: give \[\[objects\]\] or \[mesh\]"):
        load_scene({"objects": [{"material": {}}], "mesh": {"primitive": "cube"}})
    with pytest.raises(ValueError, match=r"objects\[0\]\.primitive: 'cubee'"):
        load_scene({"objects": [{"primitive": "cubee", "material": {}}]})
    with pytest.raises(ValueError, match=r"objects\[0\]\.material\.emission: .* must be >= 0"):
        load_scene({"objects": [{"material": {"emission": [1, -1, 0]}}]})
    with pytest.raises(ValueError, match=r"radiosity\.solver: 'jacobi'"):
        load_scene({"radiosity": {"solver": "jacobi"}})
    with pytest.raises(ValueError, match=r"material: kd · color = .* must stay below 1"):
        rad.radiosity(
            {"material": {"kd": 1.0, "color": [1.0, 1.0, 1.0]}, "radiosity": {"patches": 20}}, progress=False
        )
