"""Per-channel honesty in `realgap history`: each channel's RMSE before and after every revision,
and a channel that got worse flagged with its likely reason."""

import json

from realgap.gap.revisions import likely_reason
from realgap.measurements import write_measurements
from realgap.spec import add_effect, plain_spec, with_values

from test_reallog import _cli, real_log


def test_history_flags_a_channel_that_got_worse_with_the_parameter_that_moved(tmp_path, monkeypatch):
    monkeypatch.setenv("REALGAP_MLFLOW", "1")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{tmp_path / 'm.db'}")
    data, m0, m1 = tmp_path / "log.parquet", tmp_path / "M0.yaml", tmp_path / "M1.yaml"
    write_measurements(real_log(["sensor_bias.bias=0.3"], duration=3.0, seed=7), data)
    plain_spec("arm").save(m0)
    # the offsets found on every joint but the third, where it is set the wrong way
    with_values(plain_spec("arm"), ["sensor_bias.bias=0.3,0.3,-0.2,0.3,0.3,0.3,0.3"]).save(m1)
    for model in (m0, m1):
        assert _cli("compare", "--model", model, "--data", data)[0] == 0
    code, out = _cli("history", "--json")
    assert code == 0, out
    revs = json.loads(out[out.index("["):])
    assert len(revs) == 2 and "per_channel_change" not in revs[0] and revs[1]["compared_with"] == 0
    change = revs[1]["per_channel_change"]
    assert set(change) == {f"tau{j}" for j in range(1, 8)} and change["tau1"]["change"] < -0.5
    assert [w["channel"] for w in revs[1]["worse_channels"]] == ["tau3"]
    reason = revs[1]["worse_channels"][0]["reason"]
    assert "traded between joints" in reason and "sensor_bias.bias[joint3] 0 -> -0.2" in reason
    assert "joint1" not in reason  # only what acts on tau3
    code, text = _cli("history")
    assert code == 0 and "per channel against #0: tau1 " in text
    assert "WORSE: tau3 rose" in text and "sensor_bias.bias[joint3] 0 -> -0.2" in text
    # the report of M1 shows the same under its model revisions
    page = tmp_path / "r.html"
    assert _cli("report", "--model", m1, "--data", data, "--no-diagnose", "--out", page)[0] == 0
    assert "revision 0 (compare): <b>tau3 got worse</b>" in page.read_text()


def test_likely_reason_names_what_acts_on_the_channel_or_says_nothing_does():
    plain = plain_spec("arm")
    # a centre-of-mass shift of link 3 loads joints 1-3 (they carry link 3), not joint 4
    com = with_values(add_effect(plain, "link_inertia"), ["link_inertia.com_x=" + ",".join(
        f"{v + (0.03 if k == 2 else 0.0):.9g}" for k, v in enumerate(
            plain.task_def.effect("link_inertia").param("com_x").nominal))])
    assert "link_inertia.com_x[link3]" in likely_reason(plain.to_dict(), com.to_dict(), "tau2")
    assert "does not reach tau4" in likely_reason(plain.to_dict(), com.to_dict(), "tau4")
    fric = with_values(add_effect(plain, "joint_friction"), ["joint_friction.frictionloss=0.5,0,0,0,0,0,0"])
    assert "joint_friction.frictionloss[joint1]" in likely_reason(plain.to_dict(), fric.to_dict(), "tau1")
    assert "the new effect joint_friction does not reach tau5" in likely_reason(plain.to_dict(), fric.to_dict(), "tau5")
