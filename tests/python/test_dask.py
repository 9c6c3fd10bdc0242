"""examples/python/sweep_dask.py on a LocalCluster of 2 worker processes equals the serial sweep."""
import importlib.util
import sys

import numpy as np
import pytest

from conftest import SOURCE_DIR

distributed = pytest.importorskip("distributed")


def load_example():
    path = SOURCE_DIR / "examples" / "python" / "sweep_dask.py"
    spec = importlib.util.spec_from_file_location("sweep_dask", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["sweep_dask"] = mod
    spec.loader.exec_module(mod)
    return mod


# Debian 12's tornado and distributed 2022.12 warn about their own event-loop use.
@pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")
def test_dask_sweep_equals_the_serial_sweep():
    sd = load_example()
    tasks = sd.grid(["sphere:R=1@3", "torus:a=2,b=1@20"], [0.5, 2.0], [0.7, 1.3])
    serial = sd.sweep_serial(tasks, 6, 1.5, 3)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        parallel = sd.sweep_dask(tasks, 6, 1.5, 3, client)
    assert len(serial["mesh"]) == len(tasks) * 6
    assert sd.tables_equal(parallel, serial)
    # Not vacuous: the disks moved, and differ between charges.
    x = np.asarray(serial["x"])
    assert np.all(np.asarray(serial["crossings"]) > 0)
    assert len(np.unique(x)) == len(x)


def test_tables_equal_sees_a_difference():
    sd = load_example()
    tasks = sd.grid(["sphere:R=1@2"], [1.0], [1.0])
    a = sd.sweep_serial(tasks, 3, 1.0, 1)
    b = sd.sweep_serial(tasks, 3, 1.0, 2)
    assert sd.tables_equal(a, a) and not sd.tables_equal(a, b)
