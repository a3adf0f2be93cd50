"""End-to-end: the droid stage functions on a tiny profile, with MLflow tracking on."""

import copy
import json

import numpy as np
import pytest

from realgap.droid import pipeline


@pytest.fixture(scope="module")
def tiny(tmp_path_factory, fresh_droid_params):
    p = fresh_droid_params()
    p["measure"].update(n_trials=3, variants=["door", "door_2spring"])
    p["identify"].update(popsize=10, elite=3, max_iter=6, warm_iters=3, min_iter=2)
    return p, tmp_path_factory.mktemp("droid")


def test_pipeline_tiny_profile(tiny, monkeypatch):
    p, root = tiny
    monkeypatch.setenv("REALGAP_MLFLOW", "1")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{root / 'mlflow.db'}")
    d = {k: root / k for k in ("demo", "meas", "models", "reports")}
    for v in d.values():
        v.mkdir()
    pipeline.stage_demo(p, d["demo"])
    pipeline.stage_measure(p, d["demo"], d["meas"])
    ident = pipeline.stage_identify(p, d["meas"], d["models"], d["reports"], progress=False)
    ev = pipeline.stage_evaluate(p, d["meas"], d["models"], d["reports"])

    # the cost falls from Phi_init
    for name, v in ident["variants"].items():
        assert v["cost_final"] < 0.5 * v["cost_init"], name
    # identified parameters move toward the hidden truth
    truth = json.loads((d["meas"] / "reality_truth.json").read_text())["door"]
    init = {n: m for n, m in ident["variants"]["door"]["mu"].items()}
    from realgap.spec import ModelSpec

    spec0 = ModelSpec.from_dict(p["model"])
    for k, n in enumerate(spec0.free_names):
        if n.startswith("joint_damping") or n == "hinge_damping.damping":
            assert abs(init[n] - truth[n]) < abs(spec0.mean()[k] - truth[n]), n
    # two springs: a stiffer hinge than none
    assert ev["stiffness_by_variant"]["door_2spring"] > ev["stiffness_by_variant"]["door"] + 0.5
    assert "id='verdict'" in (d["reports"] / "report.html").read_text()
    for f in ("identify.json", "evaluate.json", "table_5_1.md", "torque_before_after.csv", "report.html",
              "figures/fig5_5a_torque.png", "figures/fig5_5c_cost.png", "figures/fig5_4_poses.png"):
        assert (d["reports"] / f).stat().st_size > 0, f
    # one MLflow run per stage execution, tagged with its stage
    import mlflow

    mlflow.set_tracking_uri(f"sqlite:///{root / 'mlflow.db'}")
    runs = mlflow.search_runs(experiment_names=["droid"])
    stages = set(runs["tags.stage"])
    assert {"droid-demo", "droid-measure", "droid-identify", "droid-evaluate"} <= stages
    assert "metrics.cost_final" in runs and runs["metrics.cost_final"].notna().any()


def test_unknown_identify_setting_is_refused(droid_params):
    p = copy.deepcopy(droid_params)
    p["identify"]["popsze"] = 3
    with pytest.raises(ValueError, match="field 'droid.identify.popsze': unknown"):
        pipeline.identify_config(p)


def test_least_squares_keeps_the_cheapest_of_its_starts(demo_a, droid_params):
    """Several least-squares starts (stick-slip parameters shifted), tried in order: the first that fits within
    floor_factor x the noise floor ends the search; otherwise the fit with the lowest Eq. 5.1 cost wins."""
    from realgap.gap.identify import DroidObjective, IdentifyConfig, _least_squares
    from realgap.gap.reality import Reality, reality_spec
    from realgap.gap.sensitivity import noise_floor
    from realgap.spec import ModelSpec

    spec = ModelSpec.from_dict(droid_params["model"])
    m = Reality(reality_spec("door"), seed=5).measure(demo_a, n_trials=2)
    cfg = IdentifyConfig(warm_iters=2, warm_starts=[0.0, 2.0], nthread=2)
    obj = DroidObjective(spec, m, cfg)
    try:
        floor = noise_floor(obj.tau_real)
        single = [_least_squares(obj, floor, IdentifyConfig(warm_iters=2, warm_starts=[k]))[0] for k in cfg.warm_starts]
        x, _, start = _least_squares(obj, floor, cfg)
        J = obj(np.array([x, *single]))[0]
    finally:
        obj.close()
    assert start in cfg.warm_starts
    if J[1] <= cfg.floor_factor * floor:  # the first start already fits to the floor: the rest are skipped
        assert start == cfg.warm_starts[0] and J[0] == J[1]
    else:
        assert J[0] == pytest.approx(J[1:].min())
    assert not np.allclose(single[0], single[1])  # the shifted start really is another fit


def test_identify_config_refuses_an_empty_start_list():
    from realgap.gap.identify import IdentifyConfig

    with pytest.raises(ValueError, match="warm_starts"):
        IdentifyConfig(warm_starts=[])
