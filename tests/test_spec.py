import numpy as np
import pytest

from realgap.spec import ModelSpec, SpecError


def test_params_yaml_spec_round_trip(tmp_path, droid_params):
    spec = ModelSpec.from_dict(droid_params["model"])
    assert len(spec.free) == 16  # every Tab. 5.1 parameter
    path = tmp_path / "m.yaml"
    spec.save(path)
    back = ModelSpec.load(path)
    assert back.free_names == spec.free_names
    np.testing.assert_allclose(back.mean(), spec.mean())
    np.testing.assert_allclose(back.std(), spec.std())


def test_with_distribution_keeps_covariance(tmp_path, droid_params):
    spec = ModelSpec.from_dict(droid_params["model"])
    n = len(spec.free)
    A = np.random.default_rng(0).normal(size=(n, n))
    cov = A @ A.T * 1e-4 + np.diag(spec.std() ** 2)
    phi = spec.with_distribution(spec.mean() * 1.01, cov)
    phi.save(tmp_path / "phi.yaml")
    back = ModelSpec.load(tmp_path / "phi.yaml")
    np.testing.assert_allclose(back.cov(), cov)
    np.testing.assert_allclose(back.mean(), spec.mean() * 1.01)


def test_samples_respect_bounds(droid_params):
    spec = ModelSpec.from_dict(droid_params["model"])
    X = spec.sample(np.random.default_rng(1), 500)
    lo, hi = spec.bounds()
    assert np.all(X >= lo) and np.all(X <= hi)
    # knob mass 0.199 +- 0.1 truncates at 0.01: resampling, not clipping, so no pile-up at the bound
    k = spec.free_names.index("knob_mass.mass")
    assert np.mean(X[:, k] == lo[k]) == 0.0


def test_box_samples_weight_the_tails_like_the_centre_within_bounds(droid_params):
    """The stress check's draws: uniform over mean +- 2 std, cut at the physical bounds. A Gaussian puts
    ~13 % of a parameter beyond 1.5 std (of a two-sided +- 2 std window); the box puts 25 % there."""
    spec = ModelSpec.from_dict(droid_params["model"])
    rng = np.random.default_rng(0)
    X = spec.sample_box(rng, 4000, 2.0)
    lo, hi = spec.bounds()
    mu, sd = spec.mean(), spec.std()
    assert np.all(X >= np.maximum(lo, mu - 2 * sd)) and np.all(X <= np.minimum(hi, mu + 2 * sd))
    k = spec.free_names.index("door_mass.mass")  # 1.144 +- 0.5: the box lies inside the bounds
    z = np.abs(X[:, k] - mu[k]) / sd[k]
    g = np.abs(spec.sample(rng, 4000)[:, k] - mu[k]) / sd[k]
    assert abs(np.mean(z > 1.5) - 0.25) < 0.03 and np.mean(g > 1.5) < 0.16
    j = spec.free_names.index("knob_mass.mass")  # 0.199 +- 0.1: mean - 2 std is below the 0.01 bound
    assert X[:, j].min() >= lo[j] and X[:, j].min() < lo[j] + 0.01


@pytest.mark.parametrize("doc, field", [
    ({"task": "door", "effects": {"hinge_sprong": {}}}, "effects.hinge_sprong"),
    ({"task": "door", "effects": {"hinge_spring": {"stiffnes": {"value": 1.0}}}}, "effects.hinge_spring.stiffnes"),
    ({"task": "door", "effects": {"knob_mass": {"mass": {"mean": -1.0, "std": 0.1}}}}, "effects.knob_mass.mass.mean"),
    ({"task": "door", "effects": {"knob_mass": {"mass": {"mean": 0.2}}}}, "effects.knob_mass.mass"),
    ({"task": "door", "effects": {"joint_damping": {"damping": {"value": [1, 2]}}}}, "effects.joint_damping.damping.value"),
    ({"task": "fridge", "effects": {}}, "task"),
    ({"task": "arm", "effects": {"hinge_spring": {}}}, "effects.hinge_spring"),
])
def test_bad_spec_names_field(doc, field):
    with pytest.raises(SpecError) as exc:
        ModelSpec.from_dict(doc, source="m.yaml")
    assert exc.value.field == field
    assert str(exc.value).startswith("m.yaml: field ")


def test_unknown_effect_suggests_name():
    with pytest.raises(SpecError, match="did you mean hinge_spring"):
        ModelSpec.from_dict({"task": "door", "effects": {"hinge_sprong": {}}})
