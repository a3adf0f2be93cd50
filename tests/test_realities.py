"""Held-out realities: drawn per seed from the task's documented distribution, reproducibly."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from realgap.cli import app
from realgap.gap.reality import sampled_reality_spec
from realgap.spec import ModelSpec
from realgap.tasks import Task, get_task


def _values(spec):
    return {f"{e}.{p}": np.atleast_1d(v["value"]) for e, d in spec.effects.items() for p, v in d.items()}


def test_a_seed_gives_the_same_reality_and_other_seeds_other_ones():
    a, b, c = (_values(sampled_reality_spec("door", k)) for k in (3, 3, 4))
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert sum(not np.array_equal(a[k], c[k]) for k in a) >= 7


def test_draws_lie_in_the_documented_ranges():
    task = get_task("door")
    base = _values(ModelSpec("door", task.variants["door"]))
    draws = [_values(sampled_reality_spec("door", k)) for k in range(40)]
    for eff, params in task.realities["ranges"].items():
        for param, r in params.items():
            key = f"{eff}.{param}"
            v = np.array([d[key] for d in draws])
            lo, hi = np.asarray(r["low"]), np.asarray(r["high"])
            if r.get("scale") == "relative":
                lo, hi = lo * base[key], hi * base[key]
            assert (v >= lo - 1e-12).all() and (v <= hi + 1e-12).all(), key
            assert v.std() > 0, key
    springs = np.array([d["hinge_spring.stiffness"][0] for d in draws])
    assert (springs > 1.0).any() and (springs < 0.5).any()  # from no closer to a 2-spring one


def test_a_bad_distribution_is_refused_by_field():
    door = get_task("door")
    bad = {"base": "door", "ranges": {"hinge_damping": {"damping": {"low": 0.1}}}}
    with pytest.raises(ValueError, match="realities.ranges.hinge_damping.damping: expected low, high"):
        Task(**{**{f: getattr(door, f) for f in door.__dataclass_fields__}, "realities": bad})


def test_measure_reality_sample_from_the_cli(tmp_path):
    r = CliRunner().invoke(app, ["measure", "--out", str(tmp_path / "m.parquet"), "--reality", "sample",
                                 "--seed", "5", "--trials", "1", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["variant"] == "sample/5"
    r = CliRunner().invoke(app, ["measure", "--out", str(tmp_path / "m.parquet"), "--reality", "sample",
                                 "--variant", "door"])
    assert r.exit_code == 2 and "give one" in r.output
