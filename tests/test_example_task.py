"""A task added from outside the package — a damped pendulum with one joint and one torque
channel — runs measure -> compare -> identify -> diagnose through the same code and commands
as the shipped tasks. This module is also the worked example of README "Add a task"."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from realgap import tasks
from realgap.cli import app
from realgap.effects import library as lib
from realgap.tasks import SignalGroup, Task

PENDULUM_XML = """
<mujoco model="pendulum">
  <option timestep="0.001" integrator="implicitfast"/>
  <worldbody>
    <body name="rod" pos="0 0 1">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0.05"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.01" mass="0.1" contype="0" conaffinity="0"/>
      <body name="bob" pos="0 0 -0.5">
        <geom type="sphere" size="0.04" mass="1.0" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <actuator><position name="servo" joint="hinge" kp="40" kv="2"/></actuator>
  <sensor>
    <jointpos name="q1" joint="hinge"/>
    <jointvel name="dq1" joint="hinge"/>
    <jointactuatorfrc name="tau1" joint="hinge"/>
  </sensor>
</mujoco>
"""


def swing(task):
    """The stand-in's command: a slow swing of the servo target."""
    from realgap.sim.replay import Command

    t = np.arange(0, 2.0 + 1e-9, 1e-3)
    return Command(t=t, q_cmd=0.8 * np.sin(2 * np.pi * 0.7 * t) * np.minimum(1.0, t / 0.3))


PENDULUM = Task(
    name="pendulum",
    description="a damped pendulum on a position servo",
    scene=PENDULUM_XML,
    robot="pendulum",
    joints=("hinge",),
    groups=(SignalGroup("q", ("q1",), "rad", noise=1e-4), SignalGroup("dq", ("dq1",), "rad/s", noise=2e-3),
            SignalGroup("tau", ("tau1",), "N·m", noise=0.02),
            SignalGroup("q_cmd", ("q_cmd1",), "rad", kind="command")),
    effects=(lib.dof_field("joint_damping", "viscous torque at the hinge", "dof_damping", "damping", "N·m·s/rad",
                           ("hinge",), (0.05,), 0.0, 5.0, spread=0.05),
             lib.dof_field("joint_friction", "Coulomb friction at the hinge", "dof_frictionloss", "frictionloss",
                           "N·m", ("hinge",), (0.0,), 0.0, 5.0, spread=0.1),
             lib.body_mass("bob_mass", "mass of the bob", ("bob",), (1.0,), 0.1, 5.0, spread=0.2)),
    mode="replay",
    plain={"joint_damping": {"damping": {"mean": 0.05, "std": 0.05}},
           "bob_mass": {"mass": {"mean": 1.0, "std": 0.2}}},
    variants={"pendulum": {"joint_damping": {"damping": {"value": 0.12}}, "bob_mass": {"mass": {"value": 1.15}}}},
    command=swing,
)


@pytest.fixture
def pendulum():
    tasks.register(PENDULUM)
    yield PENDULUM
    tasks.unregister(PENDULUM.name)


runner = CliRunner()


def _run(*args):
    r = runner.invoke(app, [str(a) for a in args])
    assert r.exit_code == 0, r.output
    return json.loads(r.output) if "--json" in args else r.output


def test_pendulum_task_runs_the_gap_loop_through_the_cli(pendulum, tmp_path):
    listed = _run("tasks", "--json")
    assert "pendulum" in [t["name"] for t in listed]
    data, spec, fitted = tmp_path / "p.csv", tmp_path / "P.yaml", tmp_path / "P2.yaml"
    # reality: the variant's hidden damping and mass plus a hidden Coulomb friction not in the plain spec
    _run("measure", "--task", "pendulum", "--out", data, "--trials", 4, "--effect", "joint_friction=0.15", "--json")
    _run("spec", "--task", "pendulum", "--out", spec)
    before = _run("compare", "--data", data, "--model", spec, "--json")
    assert set(before["rmse_per_channel"]) == {"tau1"} and before["unit"] == "N·m"

    d = _run("diagnose", "--data", data, "--model", spec, "--json")
    assert d["ranking"][0]["effect"] == "joint_friction", d["ranking"][:3]
    assert d["verdict"] == "explained"

    _run("effects", "add", "joint_friction", "--model", spec)
    s = _run("identify", "--data", data, "--model", spec, "--out", fitted, "--max-iter", 8, "--json")
    assert s["cost_final"] < 0.5 * s["cost_init"]
    assert abs(s["mu"]["joint_friction.frictionloss"] - 0.15) < 0.03
    after = _run("compare", "--data", data, "--model", fitted, "--json")
    assert after["rmse"] < 1.3 * d["noise_floor"] < before["rmse"]


def test_pendulum_files_are_checked_against_its_signal_groups(pendulum, tmp_path):
    data = tmp_path / "p.parquet"
    _run("measure", "--task", "pendulum", "--out", data, "--trials", 2, "--json")
    import pandas as pd

    from realgap.measurements import MeasurementError, read_measurements

    df = pd.read_parquet(data).drop(columns="tau1")
    bad = tmp_path / "bad.csv"
    bad.write_text("# task: pendulum\n" + df.to_csv(index=False))
    with pytest.raises(MeasurementError, match=r"column 'tau1'.*task 'pendulum' needs t, trial, q1, dq1, tau1, q_cmd1"):
        read_measurements(bad)
    r = runner.invoke(app, ["measure", "--task", "pendulum", "--out", str(data), "--start-pose", "b"])
    assert r.exit_code == 2 and "--start-pose: task pendulum" in r.output


def test_unknown_task_is_refused_with_the_known_ones(tmp_path):
    r = runner.invoke(app, ["spec", "--task", "fridge"])
    assert r.exit_code == 2 and "unknown task 'fridge'; expected one of door, arm" in r.output
