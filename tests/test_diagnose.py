"""The gap loop on data with hidden effects: diagnose names what is missing, and nothing else."""

import numpy as np
import pytest

from realgap.gap.diagnose import diagnose
from realgap.gap.reality import Reality, reality_spec
from realgap.spec import add_effect, plain_spec, with_values
from realgap.sim.replay import Command, Replayer

pytestmark = pytest.mark.slow


def _measure(demo, effects=(), seed=1):
    spec = with_values(reality_spec("plain"), list(effects))
    return Reality(spec, seed=seed).measure(demo, n_trials=5)


def _identified(spec, m):
    """The spec with its free parameters at the least-squares estimate (a quick identify)."""
    from realgap.gap.leastsq import map_fit
    from realgap.gap.sensitivity import noise_floor

    rep = Replayer(spec, Command.from_measurements(m))
    x, _, _ = map_fit(rep, m.array("tau").mean(axis=0), noise_floor(m.array("tau")), iters=6)
    rep.close()
    return spec.with_fixed(x)


@pytest.mark.parametrize("hidden, effect", [("hinge_spring.stiffness=1.5", "hinge_spring"),
                                            ("sensor_delay=0.005", "sensor_delay")])
def test_single_hidden_effect_ranks_first_and_adding_it_closes_the_gap(demo_a, hidden, effect):
    m = _measure(demo_a, [hidden])
    d = diagnose(plain_spec("door"), m)
    top = d["ranking"][0]
    assert d["verdict"] == "explained"
    # the ranking and the verdict rest on refits only: no unrefitted linear estimate outranks them
    assert all(e["method"] == "refit" for e in d["ranking"])
    assert f"{top['rmse_after']:.4f}" in d["explanation"]
    assert top["effect"] == effect or effect in top["ties"]
    # add it and identify: the error falls to the noise floor
    fixed = _identified(add_effect(plain_spec("door"), effect), m)
    sim = Replayer(fixed, Command.from_measurements(m)).simulate(fixed.mean()[None])["tau"][0]
    rmse = float(np.sqrt(((m.array("tau") - sim[None]) ** 2).mean()))
    assert rmse <= 0.5 * d["rmse"] and rmse <= 1.3 * d["noise_floor"]


def test_no_hidden_effect_is_noise(demo_a):
    m = _measure(demo_a)
    d = diagnose(_identified(plain_spec("door"), m), m)
    assert {"ranking", "verdict", "rmse", "noise_floor"} <= set(d)
    assert {"effect", "predicted_reduction", "fitted", "uncertainty", "ties"} <= set(d["ranking"][0])
    assert d["verdict"] == "noise"
    assert all(e["predicted_reduction"] <= 0.10 for e in d["ranking"] if e["effect"] != "current_parameters")


def test_effect_outside_the_catalogue_is_unexplained(demo_a):
    m = _measure(demo_a)
    # cogging-like torque ripple on joint 2, periodic in its position: no catalogued effect makes it
    q2 = m.data["q2"].to_numpy()
    m.data["tau2"] = m.data["tau2"] + 0.4 * np.sin(40.0 * q2)
    # the first refits' answer (refine=False): the refinement's verdicts on realities outside the
    # catalogue are the sweep's (benchmarks/hidden_effect_sweep.py --parts outside): it holds the suite's time
    d = diagnose(_identified(plain_spec("door"), m), m, refine=False)
    assert d["verdict"] == "unexplained", d["explanation"]
