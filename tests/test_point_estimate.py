"""The point estimate (`identify --point`) and the least-squares stopping rules that make it cheap.

The data come from the plain door reality; the spec holds its physics exactly, with the hinge
damping and the door mass free at wrong priors, so the truth is inside the model class."""

import dataclasses
import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from realgap.cli import app
from realgap.gap.identify import IdentifyConfig, identify
from realgap.gap.reality import Reality, reality_spec
from realgap.measurements import write_measurements
from realgap.spec import ModelSpec, with_values

runner = CliRunner()
TRUTH = {"hinge_damping.damping": 0.1, "door_mass.mass": 1.5}


def _spec() -> dict:
    d = reality_spec("plain").to_dict()
    d["effects"]["hinge_damping"] = {"damping": {"mean": 2.0, "std": 1.0}}
    d["effects"]["door_mass"] = {"mass": {"mean": 3.0, "std": 1.0}}
    return d


@pytest.fixture(scope="module")
def data(demo_a, tmp_path_factory):
    m = Reality(with_values(reality_spec("plain"), []), seed=0).measure(demo_a, n_trials=2)
    path = tmp_path_factory.mktemp("point") / "m.parquet"
    write_measurements(m, path)
    return m, path


def test_point_estimate_from_the_cli_finds_the_hidden_values_without_cma(data, tmp_path):
    spec = tmp_path / "m.yaml"
    spec.write_text(yaml.safe_dump(_spec()))
    out = tmp_path / "point.yaml"
    r = runner.invoke(app, ["identify", "--data", str(data[1]), "--model", str(spec), "--point", "--out", str(out),
                            "--json"])
    assert r.exit_code == 0, r.output
    s = json.loads(r.output)
    assert s["generations"] == 0 and s["stop_reason"].startswith("point estimate")
    assert s["cost_final"] < 0.5 * s["cost_init"]
    for name, truth in TRUTH.items():
        assert abs(s["mu"][name] - truth) < max(3 * s["uncertainty"]["sigma"][name], 0.05 * truth), name
    assert ModelSpec.load(out).free_names == s["parameters"]


def test_least_squares_stops_at_the_floor_with_the_same_answer(data):
    """ls_tol stops iterations that only trade noise; ls_tol = 0 runs them all. Same estimate, fewer rollouts."""
    spec, m = ModelSpec.from_dict(_spec()), data[0]
    base = IdentifyConfig(distribution=False)
    quick = identify(spec, m, base, progress=False)
    full = identify(spec, m, dataclasses.replace(base, ls_tol=0.0), progress=False)
    assert quick.steps < full.steps
    assert quick.cost_final <= 1.02 * full.cost_final
    np.testing.assert_allclose(quick.mu, full.mu, atol=0, rtol=0.02)
