"""Curvature, field models, holonomy and transport against the command line and identities."""
import math

import numpy as np
import pytest

import gyrogauss as gg
from conftest import BUNDLED_MESHES, bundled, read_csv, shared


def cli_curvature(cli_json, tmp_path, path, *args):
    csv = tmp_path / "k.csv"
    j = cli_json("curvature", path, "-o", csv, *args)
    return j, read_csv(csv)


@pytest.mark.parametrize("name", BUNDLED_MESHES)
@pytest.mark.parametrize("area", ["barycentric", "voronoi"])
def test_curvature_equals_the_cli_bit_for_bit(name, area, cli_json, tmp_path):
    path = bundled(name)
    c = gg.curvature(gg.load(str(path)), area=area)
    j, csv = cli_curvature(cli_json, tmp_path, path, "--area", area)
    for key in ("angle_defect", "K"):
        assert np.array_equal(c[key], csv[key]), key
    assert np.array_equal(c["area"], csv["area"])
    assert np.array_equal(c["boundary"], csv["boundary"].astype(bool))
    assert c["gauss_bonnet"] == j["gauss_bonnet"]
    assert c["components"] == j["components"]
    for key in ("K_min", "K_max", "vertices", "faces", "area_kind", "method"):
        assert c[key] == j[key], key
    assert c["total_area"] == j["area"]


@pytest.mark.parametrize("name", BUNDLED_MESHES)
def test_gauss_bonnet_and_array_identities(name):
    m = gg.load(str(bundled(name)))
    c = gg.curvature(m)
    chi = gg.info(m)["euler_characteristic"]
    gb = c["gauss_bonnet"]
    total = c["angle_defect"].sum() + c["boundary_turning"].sum()
    assert abs(total - 2 * math.pi * chi) < 1e-9 * max(1.0, abs(2 * math.pi * chi)) + 1e-10
    assert abs(gb["residual"]) < 1e-12
    # Barycentric vertex areas add up to the face areas; K = defect / area inside.
    assert abs(c["area"].sum() - c["face_area"].sum()) < 1e-12 * c["face_area"].sum()
    inner = ~c["boundary"]
    assert np.allclose(c["K"][inner], c["angle_defect"][inner] / c["area"][inner], rtol=1e-15, atol=0)
    assert np.all(c["angle_defect"][c["boundary"]] == 0)
    assert np.allclose(c["angle_sum"][inner], 2 * math.pi - c["angle_defect"][inner], atol=1e-12)


@pytest.mark.parametrize("spec, level", [("sphere:R=1", 3), ("ellipsoid:a=1,b=1.5,c=2", 2)])
def test_curvature_against_its_reference(spec, level, cli_json, tmp_path):
    path = tmp_path / "m.obj"
    m = gg.generate(spec, level, output=str(path))
    c = gg.curvature(m, reference=spec)
    if spec.startswith("sphere"):
        assert np.allclose(c["K_exact"], 1.0, rtol=1e-14)
    assert np.array_equal(c["K_error"], c["K"] - c["K_exact"])
    assert c["error"]["max"] == np.abs(c["K_error"]).max()
    A = c["area"]
    assert c["error"]["l2"] == pytest.approx(np.sqrt(np.sum(A * c["K_error"] ** 2) / A.sum()), rel=1e-12)
    assert c["error"] == cli_json("curvature", path, "--reference", spec)["error"]


def test_jet_curvature_equals_the_cli(cli_json, tmp_path):
    path = bundled("torus-irregular.obj")
    c = gg.curvature(gg.load(str(path)), method="jet", reference="torus:a=2,b=1")
    j, csv = cli_curvature(cli_json, tmp_path, path, "--method", "jet", "--reference", "torus:a=2,b=1")
    for key in ("K", "H", "k1", "k2"):
        assert np.array_equal(c[key], csv[key]), key
    assert c["jet"] == j["jet"] and c["error"] == j["error"]


def test_curvature_usage_errors():
    m = gg.load(str(bundled("sphere.obj")))
    for kwargs in ({"method": "magic"}, {"area": "cotan"}, {"reference": "blob"}, {"method": "jet", "jet_degree": 7}):
        with pytest.raises(gg.UsageError):
            gg.curvature(m, **kwargs)


def test_curvature_of_the_bunny(cli_json):
    p = shared("bunny.ply")
    c = gg.curvature(gg.load(str(p)))
    j = cli_json("curvature", p)
    assert c["gauss_bonnet"] == j["gauss_bonnet"] and c["K_max"] == j["K_max"]


# --- field models -------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["sphere-irregular.obj", "torus-irregular.obj", "saddle.obj"])
@pytest.mark.parametrize("field", ["face", "linear", "vertex", "galerkin", "jet"])
def test_field_model_fluxes(name, field):
    m = gg.load(str(bundled(name)))
    f = gg.field_model(m, field)
    c = gg.curvature(m)
    assert f["corner_values"].shape == (m.num_faces, 3)
    assert np.allclose(f["face_mean"], f["corner_values"].mean(axis=1), rtol=0, atol=1e-12)
    assert np.allclose(f["face_flux"], f["face_mean"] * c["face_area"], rtol=1e-12, atol=1e-14)
    assert abs(f["total_flux"] - f["total_vertex_measure"]) < 1e-9
    if field == "vertex":
        assert np.all(f["corner_values"] == 0)
    if field in ("face", "linear", "galerkin"):
        inner = ~c["boundary"]
        mu = np.where(inner, c["angle_defect"], c["K"] * c["area"])
        assert abs(f["total_vertex_measure"] - mu.sum()) < 1e-9
    if field == "face":
        assert f["constant_in_face"] and np.all(f["corner_values"][:, 0] == f["corner_values"][:, 2])


def test_field_model_errors():
    m = gg.load(str(bundled("sphere.obj")))
    with pytest.raises(gg.UsageError):
        gg.field_model(m, "nonsense")
    with pytest.raises(gg.UsageError, match="--reference"):
        gg.field_model(m, "exact")
    f = gg.field_model(m, "exact", reference="sphere:R=1")
    assert abs(f["total_flux"] - 4 * math.pi) < 1e-6


# --- holonomy and transport ---------------------------------------------------------------

@pytest.mark.parametrize("name", ["sphere-irregular.obj", "torus-irregular.obj", "saddle.obj", "cone.obj"])
def test_vertex_holonomy_is_the_angle_defect(name):
    m = gg.load(str(bundled(name)))
    c = gg.curvature(m)
    rng = np.random.default_rng(7)
    interior = np.flatnonzero(~c["boundary"])
    for v in rng.choice(interior, size=min(25, len(interior)), replace=False):
        h = gg.holonomy(m, vertex=int(v))
        wrapped = math.remainder(c["angle_defect"][v], 2 * math.pi)
        assert abs(math.remainder(h["holonomy"] - wrapped, 2 * math.pi)) < 1e-12
        assert h["encloses_disk"] and h["enclosed_vertices"] == 1
        assert abs(h["unwrapped_holonomy"] - c["angle_defect"][v]) < 1e-12
        # The same ring given as a loop, and a vector carried around it.
        g = gg.holonomy(m, loop=h["faces"])
        assert g["holonomy"] == h["holonomy"]
        ring = list(h["faces"]) + [h["faces"][0]]
        w = m.vertices[m.faces[ring[0], 1]] - m.vertices[m.faces[ring[0], 0]]
        t = gg.transport(m, ring, w)
        a0 = complex(*t["start_vector_2d"])
        a1 = complex(*t["vector_2d"])
        assert abs(abs(a1) - abs(a0)) < 1e-13 * abs(a0)
        assert abs(math.remainder(np.angle(a1 / a0) - h["holonomy"], 2 * math.pi)) < 1e-12


def test_holonomy_equals_the_cli(cli_json, tmp_path):
    path = bundled("torus-irregular.obj")
    m = gg.load(str(path))
    for v in (0, 17, 101):
        h = gg.holonomy(m, vertex=v)
        j = cli_json("holonomy", path, "--vertex", v)
        assert {k: h[k] for k in j} == j
    ring = gg.holonomy(m, vertex=5)["faces"]
    loop = tmp_path / "loop.txt"
    loop.write_text(" ".join(map(str, ring)))
    h = gg.holonomy(m, loop=ring)
    j = cli_json("holonomy", path, "--loop", loop)
    assert {k: h[k] for k in j} == j


def test_holonomy_and_transport_errors(cli):
    m = gg.load(str(bundled("saddle.obj")))
    with pytest.raises(gg.UsageError):
        gg.holonomy(m)
    with pytest.raises(gg.UsageError):
        gg.holonomy(m, vertex=1, loop=[1, 2, 3])
    with pytest.raises(gg.InputError, match="out of range"):
        gg.holonomy(m, vertex=m.num_vertices)
    with pytest.raises(gg.InputError, match="boundary"):
        gg.holonomy(m, vertex=0)  # a corner of the saddle's square
    with pytest.raises(gg.InputError, match="out of range"):
        gg.holonomy(m, loop=[0, 1, m.num_faces])
    with pytest.raises(gg.InputError):
        gg.holonomy(m, loop=[0, 1])
    with pytest.raises(gg.InputError):
        gg.transport(m, [0, m.num_faces // 2], [1, 0, 0])  # not adjacent
    with pytest.raises(ValueError):
        gg.transport(m, [0], [1, 0])
    with pytest.raises(ValueError):
        gg.transport(m, [0.5, 1.5], [1, 0, 0])
    t = gg.transport(m, [3], [1, 2, 3])
    assert np.allclose(t["vector"], t["start_vector"]) and t["rotation_angle"] == 0
