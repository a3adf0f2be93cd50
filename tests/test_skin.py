"""The gap loop on a skin: the skin's sensor effects, the indentation comparison mode, and a
hidden skin effect diagnosed like the door's (task taxel)."""

from __future__ import annotations

import numpy as np
import pytest

from realgap.effects import skin
from realgap.gap.compare import compare
from realgap.gap.diagnose import EXPLAINED_OK, diagnose
from realgap.gap.reality import Noise, Reality, reality_spec
from realgap.measurements import MeasurementError, Measurements
from realgap.sim.modes import comparison_mode
from realgap.spec import plain_spec, with_values
from realgap.tactile.gaploop import stand_in_plan
from realgap.tasks import get_task

TASK = get_task("taxel")


def _apply(name: str, x: np.ndarray, dt: float = 0.005, **values) -> np.ndarray:
    eff = TASK.effect(name)
    v = {p.name: np.atleast_1d(np.asarray(values.get(p.name, p.nominal), float)) for p in eff.params}
    return eff.transform({"taxel": x}, v, dt)["taxel"]


# ---- the effects -------------------------------------------------------------------------------
def test_every_skin_effect_is_off_at_its_nominal_and_acts_on_its_own_terms():
    rng = np.random.default_rng(0)
    x = np.abs(rng.normal(0.0, 0.2, (2, 30, 72)))  # two indentations, 30 samples
    for e in TASK.effects:
        np.testing.assert_allclose(_apply(e.name, x), x, atol=1e-12, err_msg=e.name)
    # crosstalk: a single pressed taxel leaks its share into its 4 neighbours, nowhere else
    one = np.zeros((1, 1, 72))
    one[..., 2 * 6 + 3] = 1.0  # row 3, column 4
    y = _apply("taxel_crosstalk", one, share=0.1)[0, 0]
    assert sorted(np.flatnonzero(y == 0.1)) == [1 * 6 + 3, 2 * 6 + 2, 2 * 6 + 4, 3 * 6 + 3]
    assert y[2 * 6 + 3] == 1.0 and np.count_nonzero(y) == 5
    # saturation: compresses large forces towards F_s, leaves small ones
    f = np.array([[[1e-4], [0.5], [5.0]]]) * np.ones((1, 1, 72))
    s = _apply("taxel_saturation", f, inverse=2.0)[0, :, 0]
    assert abs(s[0] - 1e-4) < 1e-7 and s[1] < 0.5 and s[2] < 0.5 < 5.0
    # lag: a step reaches 1 - (tau/(tau+dt))^k after k samples; each indentation starts settled
    step = np.concatenate([np.zeros(5), np.ones(20)])[None, :, None] * np.ones((2, 1, 72))
    tau, dt = 0.01, 0.005
    lagged = _apply("taxel_lag", step, dt, tau=tau)
    k = np.arange(1, 21)
    np.testing.assert_allclose(lagged[1, 5:, 0], 1 - (tau / (tau + dt)) ** k, rtol=1e-9)
    # hysteresis: loading as before, unloading above the loading curve
    tri = np.concatenate([np.linspace(0, 1, 11), np.linspace(0.9, 0, 10)])[None, :, None] * np.ones((1, 1, 72))
    h = _apply("taxel_hysteresis", tri, share=0.2)[0, :, 0]
    np.testing.assert_allclose(h[:11], tri[0, :11, 0])
    assert np.all(h[11:] > tri[0, 11:, 0])


# ---- the comparison mode -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def saturated():
    """A small stand-in: 4 indentations (one per indenter), 3 repetitions, a saturating read-out."""
    hidden = with_values(reality_spec("skin"), ["taxel_saturation=6.0"])
    return Reality(hidden, Noise(), seed=11).measure(stand_in_plan(points=1, seed=11), n_trials=3)


def test_repetitions_are_grouped_and_unequal_ones_refused(saturated):
    mode = comparison_mode(saturated)
    assert mode.name == "indentation"
    assert mode.observed.y.shape == (3, 4 * 40, 72)  # 3 repetitions of 4 indentations x 40 samples
    assert len(mode.plan.indenters) == 4 and sorted(mode.plan.indenters) == sorted(set(mode.plan.indenters))
    # drop the last trial: one indentation is then repeated twice, the others 3 times
    d = saturated.data
    cut = Measurements(d[d["trial"] < d["trial"].max()].reset_index(drop=True), "taxel", source="cut",
                       sample_rate=saturated.sample_rate, info={"indenters": saturated.info["indenters"][:-1]})
    with pytest.raises(MeasurementError, match="repeated equally often"):
        comparison_mode(cut, where="cut.parquet")


def test_hidden_saturation_is_ranked_first_and_closes_the_gap(saturated):
    spec = plain_spec("taxel")
    c = compare(spec, saturated)
    assert c["mode"] == "indentation" and c["rmse"] > 1.5 * c["noise_floor"]
    d = diagnose(spec, saturated)
    lead = d["ranking"][0]
    assert lead["effect"] == "taxel_saturation", [(e["effect"], e["rmse_after"]) for e in d["ranking"]]
    assert d["verdict"] == "explained"
    assert lead["rmse_after"] <= EXPLAINED_OK * d["noise_floor"]
    # the refit finds the hidden inverse saturation force (6.0 1/N) within a few of its sigmas
    fitted, sd = lead["fitted"]["taxel_saturation.inverse"], lead["uncertainty"]["taxel_saturation.inverse"]
    assert abs(fitted - 6.0) < max(4 * sd, 0.1 * 6.0)
