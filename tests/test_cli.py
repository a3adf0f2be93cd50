import json

import pytest
from typer.testing import CliRunner

from realgap.cli import app

runner = CliRunner()


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    path = tmp_path_factory.mktemp("cli") / "m.parquet"
    r = runner.invoke(app, ["measure", "--out", str(path), "--trials", "3", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["door_angle_deg"] > 30
    return path


def test_compare_json(data, tmp_path):
    r = runner.invoke(app, ["compare", "--data", str(data), "--json"])
    assert r.exit_code == 0, r.output
    out = json.loads(r.output)
    assert set(out["rmse_per_channel"]) == {f"tau{i}" for i in range(1, 8)}
    assert out["rmse"] > 0.1  # Phi_init is far from the hidden reality
    seg = out["worst_segments"]
    assert len(seg) == 3 and all(s["text"].startswith("tau") and "door angle" in s["text"] for s in seg)
    assert seg[0]["rms"] >= seg[-1]["rms"]
    assert set(out["residual_correlation"]["tau1"]) >= {"position", "velocity", "sign of velocity", "acceleration"}


def test_identify_json_small_spec(data, tmp_path):
    spec = tmp_path / "m.yaml"
    spec.write_text("task: door\neffects:\n  hinge_friction: {frictionloss: {mean: 0.05, std: 0.025}}\n"
                    "  joint_damping: {damping: {mean: [100, 100, 100, 100, 100, 10, 0.4], std: 2.0}}\n")
    out = tmp_path / "m2.yaml"
    r = runner.invoke(app, ["identify", "--data", str(data), "--model", str(spec), "--max-iter", "3",
                            "--out", str(out), "--json"])
    assert r.exit_code == 0, r.output
    s = json.loads(r.output)
    assert {"cost_init", "cost_final", "mu", "sigma", "parameters"} <= set(s)
    assert s["cost_final"] < s["cost_init"]
    assert out.exists()
    # the spec lacks the stand-in's finger frictions: the fit stops far above the floor, and says so
    assert s["groups_above_floor"]["tau"] > 3
    r = runner.invoke(app, ["identify", "--data", str(data), "--model", str(spec), "--max-iter", "3"])
    assert r.exit_code == 0 and "still above the noise floor after identification: tau" in r.output


def test_identify_nothing_free_writes_spec_unchanged(data, tmp_path):
    spec = tmp_path / "fixed.yaml"
    spec.write_text("task: door\neffects:\n  hinge_friction: {frictionloss: {value: 0.1}}\n")
    out = tmp_path / "same.yaml"
    r = runner.invoke(app, ["identify", "--data", str(data), "--model", str(spec), "--out", str(out)])
    assert r.exit_code == 0 and "nothing to identify" in r.output
    assert out.exists()


def test_bad_inputs_exit_with_clear_message(data, tmp_path):
    r = runner.invoke(app, ["compare", "--data", str(tmp_path / "missing.parquet")])
    assert r.exit_code == 2 and "missing.parquet: file not found" in r.output
    bad = tmp_path / "bad.yaml"
    bad.write_text("task: door\neffects:\n  hinge_sprong: {}\n")
    r = runner.invoke(app, ["compare", "--data", str(data), "--model", str(bad)])
    assert r.exit_code == 2 and "field 'effects.hinge_sprong'" in r.output


def test_history_records_each_revision(data, tmp_path, monkeypatch):
    monkeypatch.setenv("REALGAP_MLFLOW", "1")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{tmp_path / 'm.db'}")
    spec = tmp_path / "M.yaml"
    assert runner.invoke(app, ["spec", "--task", "door", "--out", str(spec)]).exit_code == 0
    assert runner.invoke(app, ["compare", "--data", str(data), "--model", str(spec)]).exit_code == 0
    assert runner.invoke(app, ["effects", "add", "hinge_friction", "--model", str(spec)]).exit_code == 0
    assert runner.invoke(app, ["compare", "--data", str(data), "--model", str(spec)]).exit_code == 0
    r = runner.invoke(app, ["history", "--json"])
    assert r.exit_code == 0, r.output
    revs = json.loads(r.output[r.output.index("["):])
    assert [("hinge_friction" in x["effects"]) for x in revs] == [False, True]
    assert all(x["rmse"] > 0 for x in revs)


def test_identify_with_params_section_matches_the_pipeline_stage_settings(data, tmp_path, droid_params):
    """`realgap identify --params FILE:droid` builds the very IdentifyConfig the droid-identify stage builds."""
    from realgap.droid.pipeline import identify_config
    from realgap.gap.identify import IdentifyConfig, identify
    from realgap.measurements import read_measurements
    from realgap.spec import ModelSpec

    import yaml

    droid_params["identify"].update(max_iter=2, popsize=6, elite=2, warm_start=False)
    droid_params["seed"] = 4
    params = tmp_path / "params.yaml"
    params.write_text(yaml.safe_dump({"droid": droid_params}))
    small = {"task": "door", "effects": {"hinge_damping": {"damping": {"mean": 2.0, "std": 1.0}}}}
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(small))
    r = runner.invoke(app, ["identify", "--data", str(data), "--model", str(tmp_path / "m.yaml"),
                            "--params", f"{params}:droid", "--json"])
    assert r.exit_code == 0, r.output
    cli = json.loads(r.output[r.output.index("{"):])
    cfg = identify_config(droid_params)
    assert cfg == IdentifyConfig.from_params(droid_params)
    stage = identify(ModelSpec.from_dict(small), read_measurements(data), cfg, progress=False).summary()
    assert cli["mu"] == stage["mu"] and cli["sigma"] == stage["sigma"] and cli["generations"] == 2
    bad = runner.invoke(app, ["identify", "--data", str(data), "--params", f"{params}:droid.nothing"])
    assert bad.exit_code == 2 and "has no section 'droid.nothing'" in bad.output


def test_measure_refuses_an_unknown_suffix_before_simulating(tmp_path):
    r = runner.invoke(app, ["measure", "--out", str(tmp_path / "m.txt"), "--trials", "1"])
    assert r.exit_code == 2 and "m.txt: unsupported file suffix '.txt'; expected one of .parquet" in r.output
    assert not (tmp_path / "m.txt").exists()
