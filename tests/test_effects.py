"""Every catalogued effect moves what it claims to move; spec edits refuse bad requests cleanly."""

import numpy as np
import pytest
from typer.testing import CliRunner

from realgap.cli import app
from realgap.tasks import get_task
from realgap.gap.reality import reality_spec
from realgap.spec import ModelSpec, SpecError, add_effect, plain_spec, remove_effect, with_values
from realgap.sim.replay import Replayer

runner = CliRunner()


@pytest.mark.parametrize("name", sorted(get_task("door").catalogue))
def test_effect_changes_the_simulated_signals(name, demo_a):
    eff = get_task("door").effect(name)
    base = plain_spec("door")
    ref = Replayer(base, demo_a).simulate(base.mean()[None])
    # move every parameter of the effect well away from its nominal, up or down inside its bounds
    # (more finger friction changes nothing while the grasp holds; less makes it slip)
    moved = 0.0
    for sign in (1, -1):
        changes = []
        for p in eff.params:
            step = np.maximum(4 * p.spread, 0.05 * (p.upper - p.lower))
            target = np.clip(np.array(p.nominal) + sign * step, p.lower, p.upper)
            changes.append(f"{name}.{p.name}=" + ",".join(f"{v:g}" for v in target))
        spec = with_values(base, changes)
        sig = Replayer(spec, demo_a).simulate(spec.mean()[None])
        moved = max(moved, *(float(np.abs(sig[g] - ref[g]).max()) for g in ("tau", "q", "door_angle")))
    assert moved > 1e-4, f"{name} left every signal unchanged"


def test_joint_stribeck_at_its_nominal_time_constant_is_joint_friction(demo_a):
    """The declared containment holds: the smooth friction at MuJoCo's default time constant gives
    every signal of plain Coulomb friction, bit for bit, and a spec holding it names the other nested."""
    from realgap.gap.diagnose import nested

    signals = []
    for effect in ("joint_friction", "joint_stribeck"):
        spec = with_values(add_effect(plain_spec("door"), effect), [f"{effect}.frictionloss=0.5,0.3,0.5,0.3,0.2,0.1,0.1"])
        signals.append(Replayer(spec, demo_a).simulate(spec.mean()[None]))
    moved = float(np.abs(signals[0]["tau"] - Replayer(plain_spec("door"), demo_a).simulate(
        plain_spec("door").mean()[None])["tau"]).max())
    assert moved > 0.1  # the friction acts
    for g in ("tau", "q", "door_angle"):
        np.testing.assert_array_equal(signals[0][g], signals[1][g])
    assert [x["effect"] for x in nested(add_effect(plain_spec("door"), "joint_stribeck"))] == ["joint_friction"]


def test_add_and_remove_round_trip():
    s = add_effect(plain_spec("door"), "hinge_spring")
    assert "hinge_spring.stiffness" in s.free_names
    assert "hinge_spring.rest_angle" not in s.free_names  # no spread: added fixed
    assert "hinge_spring" not in remove_effect(s, "hinge_spring").effects


@pytest.mark.parametrize("task, name, message", [
    ("door", "hinge_sprong", "did you mean hinge_spring"),
    ("door", "joint_damping", "already present"),
    ("arm", "hinge_spring", "unknown effect 'hinge_spring' for task 'arm'"),
    ("arm", "backlash", "not available for task 'arm': it changes only q"),
])
def test_effects_add_refuses_and_leaves_file_untouched(tmp_path, task, name, message):
    path = tmp_path / "M.yaml"
    plain_spec(task).save(path)
    before = path.read_bytes()
    r = runner.invoke(app, ["effects", "add", name, "--model", str(path)])
    assert r.exit_code == 2 and message in r.output and str(path) in r.output
    assert path.read_bytes() == before


def test_effects_add_edits_a_params_section_and_keeps_comments(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text("# my project\ndroid:\n  model:  # the spec\n" +
                    "".join("    " + line + "\n" for line in
                            __import__("yaml").safe_dump(plain_spec("door").to_dict()).splitlines()))
    r = runner.invoke(app, ["effects", "add", "hinge_friction", "--model", f"{path}:droid.model"])
    assert r.exit_code == 0, r.output
    assert "# my project" in path.read_text()
    assert "hinge_friction.frictionloss" in ModelSpec.load(path, "droid.model").free_names


def test_hidden_effect_assignment_forms():
    s = with_values(reality_spec("door"), ["joint_friction=0.4", "hinge_spring.stiffness=1.5"])
    vals = s.values()
    assert np.allclose(vals["joint_friction"]["frictionloss"], 0.4)  # one number: every joint
    assert vals["hinge_spring"]["stiffness"][0] == 1.5
    with pytest.raises(ValueError, match="write hinge_spring.PARAM=VALUE"):
        with_values(reality_spec("door"), ["hinge_spring=1"])
    with pytest.raises(ValueError, match="expected 1 or 7 values"):
        with_values(reality_spec("door"), ["joint_friction=0.1,0.2"])
