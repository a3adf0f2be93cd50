"""dvc.yaml's params lists and the params view a stage reads through. The stage functions run through
their views end to end in test_droid_pipeline (demo to evaluate) and test_env (methods to transfer),
and the flow's tasks in test_flow: a stage that reads an undeclared key fails there."""

import re

import pytest
import yaml

from realgap import params as pv
from realgap.tracking import project_root

ROOT = project_root()
DVC = ROOT / "dvc.yaml"
STAGES = ("droid-demo", "droid-measure", "droid-identify", "droid-evaluate", "droid-methods",
          "droid-train", "droid-transfer")


def _stages() -> dict:
    return yaml.safe_load(DVC.read_text())["stages"]


def test_every_stage_script_builds_the_view_of_its_own_stage():
    stages = _stages()
    for name, st in stages.items():
        cmd = st["cmd"] if "cmd" in st else st["do"]["cmd"]  # foreach/matrix stages: their template
        script = ROOT / next(w for w in cmd.split() if w.endswith(".py"))
        text = script.read_text()
        if "cmd" in st and not st.get("params"):  # declares none, so it may read none
            assert "params(" not in text, f"{script}: reads params but {name} declares none in dvc.yaml"
        elif "cmd" in st:
            assert f'params("{name}")' in text, f"{script}: expected params({name!r})"
        else:  # a foreach stage's script names its instances `name@key` and reads the template's params
            assert f'params("{name}' in text or f'"{name}@' in text, f"{script}: expected the view of {name}@<key>"


def test_declared_keys_exist_in_params_yaml():
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    for name in _stages():
        pv.view(params, pv.declared_params(name, DVC), name)  # raises on a declared key that is not there


def _params_of(stage):
    return pv.declared_params(stage, DVC)


def _reads(stage: str, key: str) -> bool:
    return any(key == d or key.startswith(d + ".") for d in _params_of(stage))


def test_what_re_runs_when_a_setting_changes():
    """The issue's cases, read off dvc.yaml: evaluation settings and figures re-run no training;
    the demonstration pose re-runs demo and measure (identify follows from their changed outputs)."""
    stages = _stages()
    assert [s for s in STAGES if _reads(s, "droid.policy.eval_runs")] == ["droid-transfer"]
    assert [s for s in STAGES if _reads(s, "droid.policy.reality")] == ["droid-transfer"]
    assert [s for s in STAGES if _reads(s, "droid.policy.workers")] == []
    assert [s for s in STAGES if _reads(s, "droid.demo.start_pose")] == ["droid-demo", "droid-measure"]
    assert [s for s in STAGES if _reads(s, "droid.measure.noise.door_angle")] == ["droid-measure"]
    # a figure re-runs the one stage that draws it: identification figures, policy figures
    drawn_by = {f: [s for s in STAGES if f"src/realgap/droid/{f}" in stages[s]["deps"]]
                for f in ("figures.py", "policy_figures.py", "tables.py")}
    assert "droid-train" not in drawn_by["figures.py"] + drawn_by["policy_figures.py"] + drawn_by["tables.py"]
    assert drawn_by["policy_figures.py"] == ["droid-transfer"]
    assert "droid-transfer" not in drawn_by["figures.py"]
    train = stages["droid-train"]["deps"]
    assert not any(re.search(r"(figures|tables|transfer)\.py$", dep) for dep in train)


# ---------------------------------------------------------------- the view itself

PARAMS = {"droid": {"seed": 0, "demo": {"start_pose": "a", "rate": 1000.0},
                    "policy": {"eval_runs": 30, "workers": 2, "env": {"substeps": 20}}}}


def test_view_gives_declared_keys_and_refuses_the_rest():
    v = pv.view(PARAMS, ["droid.seed", "droid.policy.env"], "droid-train")["droid"]
    assert v["seed"] == 0 and v["policy"]["env"] == {"substeps": 20}
    assert v["policy"]["workers"] == 2  # execution-only: readable undeclared
    with pytest.raises(KeyError, match=r"stage droid-train: reads params.yaml key 'droid.policy.eval_runs'.*declare it in dvc.yaml"):
        v["policy"]["eval_runs"]
    with pytest.raises(KeyError, match="'droid.demo'"):
        v["demo"]
    with pytest.raises(KeyError, match="eval_runs"):  # no silent default either
        v["policy"].get("eval_runs", 30)
    with pytest.raises(KeyError, match="eval_runs"):
        "eval_runs" in v["policy"]
    assert list(v["policy"]) == ["workers", "env"] and v.to_dict() == {"seed": 0, "policy": {"workers": 2, "env": {"substeps": 20}}}


def test_view_values_are_copies():
    v = pv.view(PARAMS, ["droid.demo"], "droid-demo")["droid"]
    v["demo"]["start_pose"] = "b"
    assert v["demo"]["start_pose"] == "a" and PARAMS["droid"]["demo"]["start_pose"] == "a"


def test_declaring_a_missing_key_is_an_error():
    with pytest.raises(KeyError, match="stage droid-demo declares 'droid.demo.pose'.*no such key"):
        pv.view(PARAMS, ["droid.demo.pose"], "droid-demo")


def test_declared_params_reads_both_forms(tmp_path):
    f = tmp_path / "dvc.yaml"
    f.write_text(yaml.safe_dump({"stages": {"s": {"cmd": "x", "params": ["a.b", {"params.yaml": ["c"]}]}}}))
    assert pv.declared_params("s", f) == ["a.b", "c"]
    with pytest.raises(KeyError, match="no stage 't'"):
        pv.declared_params("t", f)


def test_heldout_stages_are_opt_in_and_declare_keys_that_exist():
    """droid-heldout-* are foreach stages over lists that params.yaml leaves empty, so `make run` builds
    none of them; their templates declare keys params.yaml has."""
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    h = params["droid"]["heldout"]
    assert h["realities"] == [] and h["run"] == []
    held = {n: s for n, s in _stages().items() if n.startswith("droid-heldout-")}
    assert {"droid-heldout-measure", "droid-heldout-identify", "droid-heldout-train", "droid-heldout-dr",
            "droid-heldout-transfer", "droid-heldout-table"} == set(held)
    for name, st in held.items():
        assert st["foreach"] in ("${droid.heldout.realities}", "${droid.heldout.run}"), name
        pv.view(params, [k.replace("${item}", "sample5") for k in st["do"]["params"]], name)
