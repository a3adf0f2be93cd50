"""A fixed subset of the hidden-effect size sweep (benchmarks/hidden_effect_sweep.py, profile
`fit`): the arm's smallest size, where an effect is hardest to tell from the noise. The values are
the sweep's sizing (the effect alone moves the torques by 3 noise floors); diagnose must rank the
hidden effect first (or tied first) and its refit must close the gap to <= 1.3x the floor."""

import pytest

from realgap.gap.diagnose import EXPLAINED_OK, diagnose
from realgap.gap.reality import Reality, reality_spec
from realgap.spec import plain_spec, with_values

pytestmark = pytest.mark.slow

CASES = {  # effect -> its --effect assignment at 3x the floor (the sweep's `hidden`)
    "sensor_gain": "sensor_gain.gain=1.0162,0.9838,1.0162,0.9838,1.0162,0.9838,1.0162",
    "joint_friction": "joint_friction.frictionloss=0.149615",
}


@pytest.fixture(scope="module")
def excitation():
    from realgap.sim.excitation import ExcitationConfig, make_excitation
    from realgap.sim.scene import load_model

    return make_excitation(load_model("arm"), ExcitationConfig())


@pytest.mark.parametrize("effect", list(CASES))
def test_an_effect_three_floors_large_is_named_and_closed(excitation, effect):
    m = Reality(with_values(reality_spec("arm"), [CASES[effect]]), seed=100).measure(excitation, n_trials=5)
    d = diagnose(plain_spec("arm"), m)
    top = d["ranking"][0]
    assert top["effect"] == effect or effect in top["ties"], [(e["effect"], e["rmse_after"]) for e in d["ranking"][:4]]
    assert 2.0 * d["noise_floor"] <= d["rmse"] <= 5.0 * d["noise_floor"]  # the size the sweep calibrated
    mine = next(e for e in d["ranking"] if e["effect"] == effect)
    assert mine["rmse_after"] <= EXPLAINED_OK * d["noise_floor"]
    assert d["verdict"] == "explained"
