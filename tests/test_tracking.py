"""MLflow conventions: input hashes as DVC computes them, recorded when the stage runs."""

import hashlib
import json

import yaml

from realgap import tracking


def test_md5_path_matches_dvc(tmp_path):
    from dvc_data.hashfile.hash import file_md5

    d = tmp_path / "d"
    (d / "sub").mkdir(parents=True)
    (d / "b.txt").write_text("b\n")
    (d / "sub" / "a.bin").write_bytes(b"\x00\x01")
    assert tracking.md5_path(d / "b.txt") == file_md5(str(d / "b.txt"))
    listing = [{"md5": file_md5(str(d / "b.txt")), "relpath": "b.txt"},
               {"md5": file_md5(str(d / "sub" / "a.bin")), "relpath": "sub/a.bin"}]
    assert tracking.md5_path(d) == hashlib.md5(json.dumps(listing, sort_keys=True).encode()).hexdigest() + ".dir"
    assert tracking.md5_path(tmp_path / "nope") == "missing"


def _project(tmp_path):
    (tmp_path / "code.py").write_text("x = 1\n")
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "f").write_text("1\n")
    (tmp_path / "params.yaml").write_text(yaml.safe_dump({"a": {"b": 1, "c": 2}}))
    (tmp_path / "dvc.yaml").write_text(yaml.safe_dump({"stages": {
        "make": {"cmd": "x", "deps": ["code.py"], "outs": ["data"]},
        "use": {"cmd": "y", "deps": ["code.py", "data"], "params": ["a.b"], "outs": ["out"]}}}))
    return tmp_path


def test_stage_inputs_hash_declared_deps_and_params_only(tmp_path):
    root = _project(tmp_path)
    inputs = tracking.stage_inputs("use", root, data=True)
    assert set(inputs) == {"dep:code.py", "dep:data", "param:a.b"}
    assert inputs["param:a.b"] == hashlib.md5(b"1").hexdigest()
    # outside DVC another stage's output may live elsewhere: only code and params are hashed
    assert set(tracking.stage_inputs("use", root, data=False)) == {"dep:code.py", "param:a.b"}
    assert tracking.stage_inputs("nosuch", root) == {}
    before = tracking.inputs_digest(inputs)
    (root / "params.yaml").write_text(yaml.safe_dump({"a": {"b": 1, "c": 3}}))  # an undeclared key
    assert tracking.inputs_digest(tracking.stage_inputs("use", root, data=True)) == before


def test_stage_run_tags_inputs_hashed_at_its_start(tmp_path, monkeypatch):
    root = _project(tmp_path)
    monkeypatch.chdir(root)
    monkeypatch.setenv("REALGAP_MLFLOW", "1")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{root / 'mlflow.db'}")
    expected = tracking.stage_inputs("use", root)
    with tracking.stage_run("p", "use", {"a": {"b": 1}}):
        (root / "code.py").write_text("x = 2\n")  # what the stage changes while it runs is not what it read
    import mlflow

    mlflow.set_tracking_uri(f"sqlite:///{root / 'mlflow.db'}")
    run = mlflow.search_runs(experiment_names=["p"]).iloc[0]
    assert run["tags.dvc.dep:code.py"] == expected["dep:code.py"] == hashlib.md5(b"x = 1\n").hexdigest()
    assert run["tags.dvc_inputs_md5"] == tracking.inputs_digest(expected)
    assert run["params.a.b"] == "1"


def _spec():
    from realgap.spec import plain_spec

    return plain_spec("door")


def test_revisions_are_spooled_then_written_once_in_order(tmp_path, monkeypatch):
    """Commands spool their revision and return; history writes what is pending before reading
    (waiting for a writer already at work), and nothing is written twice."""
    from realgap import tracking

    monkeypatch.chdir(tmp_path)
    (tmp_path / "params.yaml").write_text("{}\n")  # a project root of its own
    monkeypatch.setenv("REALGAP_MLFLOW", "1")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{tmp_path / 'm.db'}")
    tracking.log_revision(_spec(), "a.parquet", 0.5, "compare", background=False)
    tracking.log_revision(_spec(), "a.parquet", 0.3, "identify", {"cost_final": 0.1})  # a detached writer
    spool = tracking._spool()
    (spool / "1-1.json").write_text(json.dumps({"time_ms": 2, "command": "diagnose", "model": "x", "data": "d",
                                                "effects": "", "git_commit": "c", "spec": {},
                                                "metrics": {"rmse": 0.2}}))
    (spool / "2-1.json").write_text('{"time_ms": 3, "comm')  # a record cut short: set aside, not fatal
    revs = tracking.revisions()
    assert sorted(r["rmse"] for r in revs) == [0.2, 0.3, 0.5]
    assert [r["command"] for r in revs][0] == "diagnose"  # timed when the command ran
    assert not list(spool.iterdir())
    assert len(tracking.revisions()) == 3
