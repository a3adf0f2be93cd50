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
FLEET_SPEC = {"task": "door", "effects": {"hinge_friction": {"frictionloss": {"mean": 0.1, "std": 0.05}}}}
FLEET_CFG = IdentifyConfig(popsize=6, elite=2, max_iter=2, seed=3)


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


def test_diagnosis_screen_batches_on_ray_equal_local(demo_a, ray_ex):
    """The screen's physics-only path (rows sharing physics, differing in a sensor bias) fans out too."""
    from realgap.gap.screen import simulate
    from realgap.sim.replay import Replayer

    spec = ModelSpec.from_dict({"task": "door", "effects": {
        "hinge_friction": {"frictionloss": {"mean": 0.05, "std": 0.025}},
        "sensor_bias": {"bias": {"mean": 0.0, "std": 0.1}}}})
    rep = Replayer(spec, demo_a, nthread=1)
    base = np.tile(spec.mean(), (6, 1))
    base[:, 0] = [0.05, 0.05, 0.1, 0.1, 0.2, 0.2]  # 3 distinct physics ...
    base[1::2, 1:] = 0.3  # ... each with and without a bias
    try:
        local = simulate(rep, base, "tau")
        with executor.use(ray_ex):
            on_ray = simulate(rep, base, "tau")
    finally:
        rep.close()
    np.testing.assert_array_equal(on_ray, local)
    np.testing.assert_allclose(local[1] - local[0], 0.3)  # the bias is applied after the shared rollout


def test_a_policy_trained_on_ray_equals_the_local_one_bit_for_bit(tmp_path, ray_ex):
    from realgap.droid.policy import TrainJob, train_many
    from realgap.rl import algorithms

    def job(where):
        return TrainJob(name="p", spec=reality_spec("plain").to_dict(), env={"max_steps": 30},
                        ppo={"total_timesteps": 256, "n_envs": 2, "n_steps": 64, "batch_size": 64, "n_epochs": 1},
                        seed=5, out=str(tmp_path / f"{where}.zip"))

    local = train_many([job("local")])
    with executor.use(ray_ex):
        remote = train_many([job("ray")])
    assert [c["return_mean"] for c in local[0]["curve"]] == [c["return_mean"] for c in remote[0]["curve"]]
    a, b = (algorithms.load(tmp_path / f"{w}.zip").policy.state_dict() for w in ("local", "ray"))
    for k in a:
        np.testing.assert_array_equal(a[k].numpy(), b[k].numpy(), err_msg=k)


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


@pytest.fixture(scope="module")
def fleet_files(demo_a, tmp_path_factory):
    """Three robots' logs: two doors alike, one with four times the hinge friction (the rest of the
    scene as the identified spec has it, so the hinge is all there is to find)."""
    from realgap.measurements import write_measurements

    d = tmp_path_factory.mktemp("fleet")
    for name, friction, seed in (("a", 0.08, 1), ("b", 0.08, 2), ("c", 0.3, 3)):
        spec = ModelSpec.from_dict({"task": "door", "effects": {"hinge_friction": {"frictionloss": {"value": friction}}}})
        write_measurements(Reality(spec, seed=seed).measure(demo_a, n_trials=2), d / f"{name}.parquet")
    return d


def test_fleet_identifies_each_dataset_alone_and_names_the_odd_one(fleet_files, ray_ex):
    from realgap.gap import fleet

    spec = ModelSpec.from_dict(FLEET_SPEC)
    with executor.use(ray_ex):
        report = fleet.identify_each(spec, [str(fleet_files / "*.parquet")], FLEET_CFG)
    rows = report["datasets"]
    assert [r["data"].rsplit("/", 1)[-1] for r in rows] == ["a.parquet", "b.parquet", "c.parquet"]
    from realgap.measurements import read_measurements

    alone = identify(spec, read_measurements(fleet_files / "c.parquet"), FLEET_CFG, progress=False)
    # The same as identifying it on its own, locally, up to rounding: Ray runs its workers with
    # OMP_NUM_THREADS=1, so BLAS reductions in the least-squares steps may round differently from
    # a multi-threaded local process (equal to the bit with OPENBLAS_NUM_THREADS=1 on this machine).
    mu_alone = alone.summary()["mu"]
    assert rows[2]["mu"].keys() == mu_alone.keys()
    assert all(rows[2]["mu"][k] == pytest.approx(v, rel=1e-9, abs=1e-12) for k, v in mu_alone.items())
    assert abs(rows[2]["mu"]["hinge_friction.frictionloss"] - 0.3) < 0.03
    z = {tuple(sorted((d["a"].rsplit("/", 1)[-1][0], d["b"].rsplit("/", 1)[-1][0]))): d["z"]
         for d in report["disagreements"]}
    # the odd door disagrees with both others, and more than the two alike disagree with each other
    assert {("a", "c"), ("b", "c")} <= set(z) and min(z[("a", "c")], z[("b", "c")]) > z.get(("a", "b"), 0.0)
    assert "c.parquet" in fleet.table(report)


def test_fleet_refuses_a_pattern_that_matches_nothing(tmp_path):
    from realgap.gap import fleet

    with pytest.raises(FileNotFoundError, match=r"nothing\*\.parquet: no file matches"):
        fleet.expand([str(tmp_path / "nothing*.parquet")])


def test_identify_each_from_the_cli_on_a_private_ray_cluster(fleet_files, tmp_path, ray_ex):
    import json

    from typer.testing import CliRunner

    from realgap.cli import app

    spec = tmp_path / "m.yaml"
    spec.write_text("task: door\neffects:\n  hinge_friction: {frictionloss: {mean: 0.1, std: 0.05}}\n")
    out = tmp_path / "phi"
    r = CliRunner().invoke(app, ["identify", "--data", str(fleet_files / "*.parquet"), "--model", str(spec), "--each",
                                 "--max-iter", "2", "--out", str(out), "--ray", "local", "--json"])
    assert r.exit_code == 0, r.output
    rep = json.loads(r.output)
    assert len(rep["datasets"]) == 3 and {p.name for p in out.iterdir()} == {"a.yaml", "b.yaml", "c.yaml", "fleet.md"}
    r = CliRunner().invoke(app, ["identify", "--data", str(tmp_path / "none*.parquet"), "--model", str(spec), "--each"])
    assert r.exit_code == 2 and "no file matches" in r.output
    assert not executor.current().distributed  # the command's cluster does not outlive it


def test_several_files_read_together_renumber_their_trials(fleet_files):
    from realgap.io import expand
    from realgap.measurements import read_many, read_measurements

    paths = expand(str(fleet_files / "*.parquet"))
    m = read_many(paths)
    assert m.n_trials == sum(read_measurements(p).n_trials for p in paths) == 6
