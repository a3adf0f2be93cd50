"""The execution layer: local and Ray back ends give bit-identical identifications, also when a
Ray worker is killed in the middle of a generation. The Ray cluster is private to this module:
started on loopback inside the test, with two worker CPUs, and shut down after."""

import threading
import time

import numpy as np
import psutil
import pytest

from realgap import exec as executor
from realgap.gap.identify import IdentifyConfig, identify
from realgap.gap.reality import Reality, reality_spec
from realgap.spec import ModelSpec, with_values

SPEC = {"task": "door", "effects": {
    "hinge_friction": {"frictionloss": {"mean": 0.05, "std": 0.025}},
    "hinge_damping": {"damping": {"mean": 2.0, "std": 1.0}},
}}
CFG = IdentifyConfig(popsize=8, elite=3, max_iter=3, warm_start=False, seed=3)


@pytest.fixture(scope="module")
def data(demo_a):
    return Reality(with_values(reality_spec("plain"), []), seed=0).measure(demo_a, n_trials=2)


@pytest.fixture(scope="module")
def ray_ex():
    pytest.importorskip("ray")
    ex = executor.RayExecutor(address="local", num_cpus=2)
    yield ex
    ex.close()


def _identify(data):
    return identify(ModelSpec.from_dict(SPEC), data, CFG, progress=False)


@pytest.fixture(scope="module")
def local_result(data):
    return _identify(data)


def _same(a, b):
    np.testing.assert_array_equal(a.mu, b.mu)
    np.testing.assert_array_equal(a.cov, b.cov)
    assert a.cost_final == b.cost_final and len(a.trace) == len(b.trace)


def test_identification_on_ray_equals_local_bit_for_bit(data, ray_ex, local_result):
    assert ray_ex.workers == 2
    with executor.use(ray_ex):
        on_ray = _identify(data)
    _same(on_ray, local_result)
    assert on_ray.cost_final < on_ray.cost_init


def _chunk_workers() -> list[psutil.Process]:
    out = []
    for p in psutil.process_iter(["cmdline"]):
        try:
            if any("_simulate_rows" in a for a in (p.info["cmdline"] or [])):
                out.append(p)
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            pass
    return out


def test_a_worker_killed_mid_generation_changes_nothing(data, ray_ex, local_result):
    killed = []

    def killer():  # SIGKILL the first worker seen running a chunk of a population
        deadline = time.time() + 120
        while not killed and time.time() < deadline:
            for p in _chunk_workers():
                p.kill()
                killed.append(p.pid)
                break
            time.sleep(0.005)

    t = threading.Thread(target=killer, daemon=True)
    t.start()
    with executor.use(ray_ex):
        on_ray = _identify(data)
    t.join()
    assert killed, "no chunk of a generation was seen running on a worker"
    _same(on_ray, local_result)


def test_chunks_cover_a_batch_in_order(ray_ex):
    for n in (1, 2, 7, 30):
        sl = ray_ex.chunks(n)
        assert [i for s in sl for i in range(n)[s]] == list(range(n))
        assert len(sl) == min(n, ray_ex.workers)


def test_local_executor_keeps_order_in_processes():
    ex = executor.LocalExecutor(workers=2)
    assert ex.map(abs, [-3, 1, -2], processes=True) == [3, 1, 2]
    assert ex.map(pow, [1, 2, 3], shared=2) == [2, 4, 8]


def test_bad_executor_config_is_refused_by_field():
    with pytest.raises(ValueError, match="executor.kind: expected one of local, ray, got 'dask'"):
        executor.from_config({"kind": "dask"})
    with pytest.raises(ValueError, match=r"unknown keys \['adress'\]"):
        executor.from_config({"kind": "ray", "adress": "auto"})
    assert isinstance(executor.current(), executor.LocalExecutor)
