"""End-to-end: the droid stage functions on a tiny profile, with MLflow tracking on."""

import copy
import json

import numpy as np
import pytest

from realgap.droid import pipeline
from realgap.tracking import project_root


@pytest.fixture(scope="module")
def tiny(tmp_path_factory, fresh_droid_params):
    p = fresh_droid_params()
    p["measure"].update(n_trials=3, variants=["door", "door_2spring"])
    p["identify"].update(popsize=10, elite=3, max_iter=6, warm_iters=3, min_iter=2)
    return p, tmp_path_factory.mktemp("droid")


def test_pipeline_tiny_profile(tiny, monkeypatch, stage_view):
    p, root = tiny
    monkeypatch.setenv("REALGAP_MLFLOW", "1")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{root / 'mlflow.db'}")
    d = {k: root / k for k in ("demo", "meas", "models", "reports")}
    for v in d.values():
        v.mkdir()
    # each stage reads its params through the view its DVC stage gets: an undeclared key fails here
    def view(stage):
        return stage_view(p, stage)

    pipeline.stage_demo(view("droid-demo"), d["demo"])
    pipeline.stage_measure(view("droid-measure"), d["demo"], d["meas"])
    ident = pipeline.stage_identify(view("droid-identify"), d["meas"], d["models"], d["reports"], progress=False)
    ev = pipeline.stage_evaluate(view("droid-evaluate"), d["meas"], d["models"], d["reports"])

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
    # the inputs each run read, hashed at its start: code deps and declared params
    demo = runs[runs["tags.stage"] == "droid-demo"].iloc[0]
    assert demo["tags.dvc.param:droid.demo"] and demo["tags.dvc.dep:src/realgap/droid/collect.py"] != "missing"
    assert demo["tags.dvc_inputs_md5"] != "none"
    assert not list(root.rglob("*.tmp*")), "an atomic write left its temporary file"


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


def test_a_warm_start_can_place_each_pad_apart(droid_params):
    """A start listing one offset per contact puts each pad's frictions at their own mu_init + k sigma
    (the order of `uncertainty.contacts`: left, then right); a list of the wrong length is refused
    with the contacts it should have named."""
    from realgap.gap.identify import IdentifyConfig, _start_offsets
    from realgap.spec import ModelSpec

    spec = ModelSpec.from_dict(droid_params["model"])
    cfg = IdentifyConfig(warm_starts=[0, [0, 2], [2.0, 0.0]])
    assert cfg.warm_starts == (0.0, (0.0, 2.0), (2.0, 0.0))
    k = _start_offsets(spec, cfg.warm_starts[1])
    names = spec.free_names
    assert {names[i] for i in np.flatnonzero(k == 2.0)} == {"finger_friction.sliding[right]",
                                                              "finger_friction.torsional[right]"}
    assert np.count_nonzero(k) == 2 and _start_offsets(spec, 2.0) == 2.0
    with pytest.raises(ValueError, match=r"lists 3 offsets; expected one per stick-slip contact of the spec \(2: "
                                         r"finger_friction.sliding\[left\] \+ finger_friction.torsional\[left\]; "
                                         r"finger_friction.sliding\[right\]"):
        _start_offsets(spec, (0.0, 1.0, 2.0))


# ---------------------------------------------------------------- held-out realities (issue 12)

def _heldout_params(fresh_droid_params):
    """The committed droid section with the working tree's droid.heldout (tiny budgets)."""
    import yaml

    p = fresh_droid_params()
    p["heldout"] = yaml.safe_load((project_root() / "params.yaml").read_text())["droid"]["heldout"]
    p["measure"].update(n_trials=2)
    p["identify"].update(popsize=8, elite=3, max_iter=2, min_iter=1, warm_start=False)
    p["policy"].update(workers=1)  # in process: a spawned worker's imports cost more than 256 PPO steps
    p["policy"]["ppo"].update(n_envs=2, n_steps=64, batch_size=64, n_epochs=1)
    # the check runs, with params.yaml's stress draws; its retries: the test below
    gate = {**p["heldout"]["policy"]["gate"], "runs": 2, "success": 0.0}
    p["heldout"]["policy"].update(seeds=2, eval_runs=2, total_timesteps=256, gate=gate)
    p["heldout"].update(bootstrap=200, realities=["sample1"], run=["heldout"])
    return p


def _template_view(p: dict, template: str, item: str):
    """The params view stages/droid_heldout.py builds for `template@item` (dvc.yaml's foreach template)."""
    import yaml

    from realgap.params import view
    do = yaml.safe_load((project_root() / "dvc.yaml").read_text())["stages"][template]["do"]
    return view({"droid": p}, [str(k).replace("${item}", item) for k in do["params"]], f"{template}@{item}")["droid"]


def test_heldout_one_reality_end_to_end_tiny(tmp_path, demo_a, fresh_droid_params):
    """measure -> identify (+ methods) -> train -> transfer -> table for one sampled reality, each stage
    through the view of exactly what dvc.yaml declares for it."""
    from realgap.droid import heldout
    from realgap.sim.demo import save_command

    p = _heldout_params(fresh_droid_params)
    demo = tmp_path / "demo"
    demo.mkdir()
    save_command(demo_a, demo / "demo_a.parquet")
    r = "sample1"
    meas, models, rep = tmp_path / "data" / r, tmp_path / "models" / r, tmp_path / "reports"
    heldout.stage_measure(_template_view(p, "droid-heldout-measure", r), r, demo, meas)
    ident = heldout.stage_identify(_template_view(p, "droid-heldout-identify", r), r, meas, models, rep / r)
    assert ident["role"] == "development" and np.isfinite(ident["cost_final"])
    # cost_init/cost_final are means over popsize samples of each distribution (noisy with 8); the
    # identified mean itself must fit the trials better than the prior's
    assert ident["cost_at_mu"] < ident["cost_at_mu_init"] and not ident["lost_at_mu"]
    assert {n for n, e in ident["elements"].items() if e["sigma"] > 0} == set(ident["elements"])
    assert list(ident["elements"]) == heldout.prior(p).free_names
    trained = heldout.stage_train(_template_view(p, "droid-heldout-train", r), models, tmp_path / "pol" / r)
    assert all(t["gate"]["passed"] and len(t["gate"]["attempts"]) == 1 for t in trained.values())
    heldout.stage_train_dr(_template_view(p, "droid-heldout-dr", "heldout"), tmp_path / "pol" / "DR")
    out = heldout.stage_transfer(_template_view(p, "droid-heldout-transfer", r), r, models, tmp_path / "pol" / "DR",
                                 tmp_path / "pol" / r, rep / r / "transfer.json")
    for m in heldout.METHODS:
        for where in ("sim", "real"):
            c = out["methods"][m][where]
            assert c["runs"] == 2 and c["policies"] == 2
            for lo, hi in (c["binomial95"], c["seeds_runs95"]):
                assert lo <= c["rate"] <= hi
    table = heldout.stage_table(_template_view(p, "droid-heldout-table", "heldout"), rep, [r],
                                tmp_path / "table.md", tmp_path / "heldout.json")
    assert set(table["mean"]) == {"all"}  # sample1 is a development reality: no evaluation mean
    assert "| sample1 | development |" in (tmp_path / "table.md").read_text()


def test_heldout_seeds_apart_and_realities_known(fresh_droid_params):
    from realgap.droid import heldout

    h = _heldout_params(fresh_droid_params)["heldout"]
    heldout.check(h, ["door_2spring", f"sample{h['eval_seeds'][0]}"])
    with pytest.raises(ValueError, match="field 'droid.heldout.eval_seeds'.*also a development seed"):
        heldout.check({**h, "eval_seeds": [h["dev_seeds"][0]]}, [])
    with pytest.raises(ValueError, match="field 'droid.heldout.realities'.*unknown reality 'dor'"):
        heldout.check(h, ["dor"])
    with pytest.raises(ValueError, match="sample999 is neither a development nor an evaluation seed"):
        heldout.check(h, ["sample999"])


def test_intervals_count_the_seeds():
    """A training seed that fails everything widens the seeds-and-runs interval beyond the binomial one;
    the Wilson interval holds the rate and narrows with more runs."""
    from realgap.droid import intervals

    lo10, hi10 = intervals.wilson(8, 10)
    lo100, hi100 = intervals.wilson(80, 100)
    assert lo10 < 0.8 < hi10 and lo10 < lo100 < 0.8 < hi100 < hi10
    ok = np.r_[np.ones(20), np.zeros(10)].astype(bool)  # seeds 0 and 1 always succeed, seed 2 never
    who = np.r_[np.zeros(10), np.ones(10), 2 * np.ones(10)]
    s = intervals.summarise(ok, who, 2000, seed=0)
    assert s["seeds_runs95"][0] < s["binomial95"][0] and s["seeds_runs95"][1] >= s["binomial95"][1] - 1e-9
    spread = intervals.summarise(np.tile([True, True, False], 10), np.repeat(np.arange(3), 10), 2000, seed=0)  # every seed 2/3
    assert spread["seeds_runs95"][1] - spread["seeds_runs95"][0] < s["seeds_runs95"][1] - s["seeds_runs95"][0]


def test_seeds_interval_does_not_collapse_when_every_seed_succeeds():
    """Six policies that each open 10 of 10: the bootstrap has nothing to resample and collapses to
    100 %, the seeds interval keeps the Wilson interval over six draws; with one seed at 5 of 10 it
    reaches 100 % (a rerun without that seed) and the first run's 100 % lies inside it."""
    from realgap.droid import intervals

    who = np.repeat(np.arange(6), 10)
    allok = intervals.summarise(np.ones(60, bool), who, 2000, seed=0)
    assert allok["seeds_runs95"] == (1.0, 1.0)
    assert allok["seeds95"][0] == pytest.approx(intervals.wilson(6, 6)[0]) and allok["seeds95"][0] < 0.7
    one = np.ones(60, bool)
    one[5:10] = False
    onebad = intervals.summarise(one, who, 2000, seed=0)
    assert onebad["seeds95"][1] == 1.0 and onebad["seeds95"][0] <= allok["seeds95"][0] + 0.25
    assert allok["seeds95"][0] <= onebad["rate"] and onebad["per_seed"][0] == 0.5
    # unequal runs per seed (7/10 and 2/2): replicates stay inside [0, 1] and centre between the pooled
    # rate (0.75) and the mean of the seeds' rates (0.85), as resampling seeds then their runs does
    ok = np.r_[np.ones(7), np.zeros(3), np.ones(2)].astype(bool)
    reps = intervals.bootstrap_replicates(ok, np.r_[np.zeros(10), np.ones(2)], 4000, np.random.default_rng(1))
    assert 0 <= reps.min() and reps.max() <= 1 and 0.75 < reps.mean() < 0.85


def test_two_heldout_tables_agree_when_rates_fall_inside_each_others_intervals():
    """issue 12's rerun check: close rates agree; a run whose DROID w/ DR fails half the time does not,
    and its verdict on the 80 % target differs; a reality in one table only is listed, not compared."""
    from realgap.droid import heldout, intervals

    def cell(k, n=30):
        return {"rate": k / n, "binomial95": list(intervals.wilson(k, n)), "seeds_runs95": [k / n, k / n]}

    def table(droid_dr, extra=()):
        row = {m: {"sim": cell(28), "real": cell(droid_dr if m == "DROID_DR" else 15)} for m in heldout.METHODS}
        return {"realities": {"door_2spring": row, **{r: row for r in extra}}}

    same = heldout.agreement(table(28), table(26, extra=("sample5",)))
    assert same["all_rates_agree"] and same["conclusions_agree"] and same["only_one"] == ["sample5"]
    assert same["verdicts"]["door_2spring"]["droid_dr_target_met"] == [True, True]
    near = heldout.agreement(table(27), table(25))  # 25/30: rates agree, the target's lower end (70 %) is missed
    assert near["all_rates_agree"] and not near["conclusions_agree"]
    apart = heldout.agreement(table(28), table(15))
    assert not apart["all_rates_agree"] and not apart["conclusions_agree"]
    assert [c["method"] for c in apart["cells"] if not c["agree"]] == ["DROID_DR"]
    assert not heldout.agreement(table(28), table(26), interval="seeds_runs95")["all_rates_agree"]


def test_a_policy_that_fails_its_simulation_check_is_retrained_with_new_seeds_and_the_best_kept(tmp_path):
    """The held-out profile's training check: a tiny PPO that cannot open the door fails a 100 %
    gate, is retrained twice with seeds + 100 k, every attempt's gate success is recorded, the best
    attempt stays under the job's name and no attempt's file is left behind; at a 0 % gate one
    training suffices."""
    import json

    from realgap.droid.policy import Gate, TrainJob, train
    from realgap.spec import plain_spec

    ppo = {"n_envs": 2, "n_steps": 64, "batch_size": 64, "n_epochs": 1, "total_timesteps": 128}
    spec = plain_spec("door").to_dict()
    strict = train(TrainJob("p", spec, {}, ppo, 5, str(tmp_path / "p.zip"), {"runs": 2, "success": 1.0, "retries": 2}))
    g = strict["gate"]
    assert [a["seed"] for a in g["attempts"]] == [5, 105, 205] and not g["passed"]
    best = max(g["attempts"], key=lambda a: a["gate_success"])
    assert g["kept_seed"] == best["seed"] == json.loads((tmp_path / "p.zip.curve.json").read_text())["seed"]
    assert sorted(f.name for f in tmp_path.iterdir()) == ["p.zip", "p.zip.curve.json"]
    easy = train(TrainJob("q", spec, {}, ppo, 5, str(tmp_path / "q.zip"), {"runs": 2, "success": 0.0}))
    assert [a["seed"] for a in easy["gate"]["attempts"]] == [5] and easy["gate"]["passed"]
    with pytest.raises(ValueError, match="unknown"):
        Gate.from_dict({"episodes": 3})
    with pytest.raises(ValueError, match="box >= 0"):
        Gate.from_dict({"runs": 3, "box": -1})
