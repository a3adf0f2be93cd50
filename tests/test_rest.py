"""The start state of a replay from a resting stretch of the log (`realgap.tasks.rest`)."""

import numpy as np

from realgap.tasks.rest import FIRST, rest_level


def _door_like(rng, n, T=3000, start=1800, noise=0.005):
    t = np.arange(T)
    angle = np.where(t < start, 0.0, (t - start) * 1e-4)  # rests, then opens at 0.1 rad/s (1 kHz)
    return angle + rng.normal(0.0, noise, (n, T))


def test_the_rest_ends_where_the_signal_starts_to_move():
    rng = np.random.default_rng(0)
    for n in (1, 10):  # one long real log, or repeated trials
        _, end = rest_level(_door_like(rng, n))
        assert 1400 <= end <= 1850, (n, end)  # a long window departs before the ramp is 5 s.e. up


def test_averaging_the_whole_rest_beats_a_fixed_first_window():
    """Over many noise draws the level's error is near sigma / sqrt(N * rest), several times below
    the fixed FIRST-sample average it replaces (which a door's start angle used to be)."""
    rng = np.random.default_rng(1)
    err_rest, err_first = [], []
    for _ in range(200):
        x = _door_like(rng, 10)
        err_rest.append(rest_level(x)[0])
        err_first.append(x[:, :FIRST].mean())
    rms_rest, rms_first = np.sqrt(np.mean(np.square(err_rest))), np.sqrt(np.mean(np.square(err_first)))
    assert rms_rest < 1.3 * 0.005 / np.sqrt(10 * 1800)
    assert rms_first > 3.0 * rms_rest


def test_a_signal_moving_from_the_start_keeps_a_short_rest():
    rng = np.random.default_rng(2)
    t = np.arange(2000)
    x = t * 1e-3 + rng.normal(0.0, 0.001, (3, 2000))
    level, end = rest_level(x)
    assert end <= FIRST and abs(level) < 0.1


def test_the_door_replay_starts_where_the_measured_door_rested(fresh_droid_params):
    """The stand-in's door rests at its closed stop (0) for ~1.8 s; the start angle estimated from
    the noisy camera is within 4 standard errors of the whole rest, not of its first 0.1 s."""
    from realgap.gap.reality import Noise, Reality, reality_spec
    from realgap.sim.demo import DemoConfig, make_demo
    from realgap.sim.replay import Command

    p = fresh_droid_params()
    demo = make_demo(DemoConfig(start_pose=p["demo"]["start_pose"], open_angle_deg=p["demo"]["open_angle_deg"],
                                rate=p["demo"]["rate"]))
    noise = p["measure"]["noise"]
    m = Reality(reality_spec("door"), Noise(**noise), seed=3).measure(demo, n_trials=10, nthread=2)
    angle = m.array("door_angle")[:, :, 0]
    _, end = rest_level(angle)
    assert end > 5 * FIRST  # the rest is much longer than the old window
    start = Command.from_measurements(m).start["door_hinge"]
    assert 0.0 <= start <= 4 * noise["door_angle"] / np.sqrt(10 * end)
