"""Loading and building meshes: arrays out, validation and errors as the command line."""
import os

import numpy as np
import pytest

import gyrogauss as gg
from conftest import BUNDLED_MESHES, bundled, shared


@pytest.mark.parametrize("name", BUNDLED_MESHES)
def test_load_arrays_and_info_match_the_cli(name, cli_json):
    m = gg.load(str(bundled(name)))
    V, F = m.vertices, m.faces
    assert V.dtype == np.float64 and V.shape == (m.num_vertices, 3)
    assert F.dtype == np.uint32 and F.shape == (m.num_faces, 3)
    assert not V.flags.writeable and not F.flags.writeable
    assert F.max() < len(V)
    info = gg.info(m)
    assert info == cli_json("info", bundled(name))


@pytest.mark.parametrize("name", BUNDLED_MESHES)
def test_mesh_from_arrays_is_the_same_mesh(name):
    a = gg.load(str(bundled(name)))
    for F in (a.faces, a.faces.astype(np.int64), a.faces.astype(np.int32)):
        b = gg.Mesh(a.vertices, F)
        assert np.array_equal(b.vertices, a.vertices) and np.array_equal(b.faces, a.faces)
        ia, ib = gg.info(a), gg.info(b)
        for key in ("vertices", "faces", "edges", "euler_characteristic", "genus", "area", "boundary_loops"):
            assert ia[key] == ib[key]
    # A strided (non-contiguous) view is read correctly too.
    V2 = np.zeros((len(a.vertices), 6))
    V2[:, ::2] = a.vertices
    c = gg.Mesh(V2[:, ::2], np.asfortranarray(a.faces))
    assert np.array_equal(c.vertices, a.vertices)


def test_views_keep_the_mesh_alive():
    V = gg.load(str(bundled("sphere.obj"))).vertices  # the Mesh object is gone
    assert np.isfinite(V).all() and np.allclose(np.linalg.norm(V, axis=1), 1.0)


def test_shared_bunny_loads(cli_json):
    p = shared("bunny.ply")
    m = gg.load(str(p))
    assert gg.info(m) == cli_json("info", p)


def test_missing_file_is_file_not_found_with_the_cli_message(cli, tmp_path):
    p = tmp_path / "nope.obj"
    with pytest.raises(FileNotFoundError) as e:
        gg.load(str(p))
    r = cli("info", p, check=False)
    assert r.returncode == 1
    assert r.stderr.strip() == "error: " + e.value.strerror
    assert e.value.filename == str(p)


def test_directory_is_an_oserror(tmp_path):
    with pytest.raises(IsADirectoryError):
        gg.load(str(tmp_path))


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads any file")
def test_unreadable_file_is_a_permission_error(tmp_path):
    p = tmp_path / "x.obj"
    p.write_text("v 0 0 0\n")
    p.chmod(0)
    with pytest.raises(PermissionError):
        gg.load(str(p))


BAD_FILES = {
    "garbage.obj": "this is not a mesh\n",
    "one-vertex.obj": "v 0 0 0\n",
    "bad-index.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n",
    "nan.obj": "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
    "nonmanifold.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n",
    "empty.off": "",
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_file_is_an_input_error_with_the_cli_message(name, cli, tmp_path):
    p = tmp_path / name
    p.write_text(BAD_FILES[name])
    with pytest.raises(gg.InputError) as e:
        gg.load(str(p))
    assert isinstance(e.value, ValueError)
    r = cli("info", p, check=False)
    assert r.returncode == 1
    assert r.stderr.strip().splitlines()[-1] == "error: " + str(e.value)


def tetra():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int64)
    return V, F


def test_a_tetrahedron_from_arrays():
    m = gg.Mesh(*tetra())
    info = gg.info(m)
    assert (info["vertices"], info["faces"], info["edges"], info["euler_characteristic"]) == (4, 4, 6, 2)
    assert info["closed"]


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_vertex_is_refused_as_from_a_file(bad):
    V, F = tetra()
    V[2, 1] = bad
    with pytest.raises(gg.InputError, match="non-finite"):
        gg.Mesh(V, F)


@pytest.mark.parametrize("index", [4, 1000, 2**32 - 2])
def test_index_out_of_range_is_refused(index):
    V, F = tetra()
    F[3, 1] = index
    with pytest.raises(gg.InputError, match="out-of-range"):
        gg.Mesh(V, F)


@pytest.mark.parametrize("index", [-1, 2**32, 2**40])
def test_index_not_representable_is_a_value_error(index):
    V, F = tetra()
    F[1, 2] = index
    with pytest.raises(ValueError, match=r"F\[1, 2\]"):
        gg.Mesh(V, F)


@pytest.mark.parametrize(
    "V, F, match",
    [
        (tetra()[0].astype(np.float32), tetra()[1], "float64"),
        (tetra()[0].astype(np.int64), tetra()[1], "float64"),
        (tetra()[0].astype(complex), tetra()[1], "float64"),
        (tetra()[0], tetra()[1].astype(np.float64), "integer dtype"),
        (tetra()[0], tetra()[1].astype(bool), "integer dtype"),
        (tetra()[0], tetra()[1].astype(object), "integer dtype"),
        (tetra()[0][:, :2].copy(), tetra()[1], r"shape \(n, 3\), got \(4, 2\)"),
        (tetra()[0].ravel(), tetra()[1], r"shape \(n, 3\), got \(12,\)"),
        (tetra()[0], tetra()[1].reshape(2, 6), r"shape \(n, 3\), got \(2, 6\)"),
        (tetra()[0][None], tetra()[1], "shape"),
        ("not an array", tetra()[1], "V"),
    ],
)
def test_wrong_dtype_or_shape_is_a_value_error(V, F, match):
    with pytest.raises(ValueError, match=match):
        gg.Mesh(V, F)


def test_lists_are_accepted_when_they_are_float_and_int():
    V, F = tetra()
    m = gg.Mesh(V.tolist(), F.tolist())
    assert m.num_faces == 4


def test_repair_flag_reaches_the_library(tmp_path):
    # A duplicated face is refused, and repaired on request (as info --repair).
    V, F = tetra()
    F2 = np.vstack([F, F[:1]])
    with pytest.raises(gg.InputError, match="repair"):
        gg.Mesh(V, F2)
    m = gg.Mesh(V, F2, repair=True)
    assert m.num_faces == 4 and m.repairs


def test_generate_writes_the_same_mesh_as_the_cli(cli, tmp_path):
    out_py, out_cli = tmp_path / "a.obj", tmp_path / "b.obj"
    m = gg.generate("torus:a=2,b=1", 12, irregular=True, seed=3, output=str(out_py))
    cli("generate", "torus:a=2,b=1", "--resolution", 12, "--irregular", "--seed", 3, "-o", out_cli)
    assert out_py.read_bytes() == out_cli.read_bytes()
    back = gg.load(str(out_cli))
    assert np.array_equal(back.faces, m.faces)
    assert np.abs(back.vertices - m.vertices).max() < 1e-15 * 4


def test_generate_usage_errors():
    with pytest.raises(gg.UsageError):
        gg.generate("klein_bottle", 4)
    with pytest.raises(gg.UsageError):
        gg.generate("sphere", 99)
