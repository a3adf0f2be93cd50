"""The Prefect flow runs offline (ephemeral API) over the same stage functions."""

import copy
import importlib.util
import json

import yaml

from realgap.tracking import project_root


def test_droid_flow_offline_on_a_ray_task_runner(tmp_path, droid_params, monkeypatch):
    """The droid flow offline (ephemeral Prefect API), every Prefect task a Ray task on a private
    loopback cluster. One run covers both: the flow's graph is the same object whatever its task
    runner (`with_options` swaps only how tasks execute), and the stage functions it calls run on
    the default executor in test_droid_pipeline; two full flow runs cost ~2 min more of the budget."""
    import sys

    monkeypatch.setenv("PREFECT_HOME", str(tmp_path / "prefect"))
    monkeypatch.delenv("PREFECT_API_URL", raising=False)
    p = copy.deepcopy(droid_params)
    p["measure"].update(n_trials=2, variants=["door"])
    p["identify"].update(popsize=8, elite=3, max_iter=2, warm_iters=2, min_iter=1)
    p["policy"].update(eval_runs=1, knob_shifts=[-0.05], workers=2, seeds=1)
    p["policy"]["ppo"].update(total_timesteps=256, n_envs=2)
    params = tmp_path / "params.yaml"
    params.write_text(yaml.safe_dump({"droid": p}))
    flows = project_root() / "flows"
    monkeypatch.syspath_prepend(str(flows))
    spec = importlib.util.spec_from_file_location("droid_flow_ray", flows / "droid.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    import _runner
    from prefect.testing.utilities import prefect_test_harness

    runner = _runner.task_runner("ray", "local")
    with prefect_test_harness(server_startup_timeout=120):  # a temporary local API, stopped here
        out = mod.droid_flow.with_options(task_runner=runner)(params_file=str(params), out_root=str(tmp_path))
    assert set(out["identification"]["datasets"]) == {"door", "door_poseb"}
    assert set(out["transfer"]) == {"DR", "DROID_noDR", "DROID_DR", "DROID_DR_cma"} and set(out["generalisation"]) == {"DROID_DR_knob-5cm"}
    assert (tmp_path / "models/droid_policies/DROID_DR_seed0.zip").exists()
    ident = json.loads((tmp_path / "reports/droid/identify.json").read_text())
    assert ident["cost_final"] < ident["cost_init"]
    assert (tmp_path / "models/droid/phi_door.yaml").exists() and (tmp_path / "models/droid_methods/DROID_DR.yaml").exists()
    assert "ray" not in sys.modules or not __import__("ray").is_initialized()  # the runner shut its cluster down


def test_every_flow_script_starts_as_a_script():
    """Run as scripts (the flows folder on sys.path, as users run them): each answers --help. A
    module there named like a library another one imports (e.g. pandas' `bottleneck`) breaks all."""
    import subprocess
    import sys

    flows = sorted(p for p in (project_root() / "flows").glob("*.py") if not p.name.startswith("_"))
    assert {p.stem for p in flows} >= {"droid", "sewing", "tactile", "bottleneck_flow"}
    for p in flows:
        r = subprocess.run([sys.executable, str(p), "--help"], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0 and "--runner" in r.stdout, p.name + r.stderr[-2000:]
