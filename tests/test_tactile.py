"""The tactile pipeline: the taxel model, the stand-in, kinematic calibration, files, identification."""

from __future__ import annotations

import json
from importlib import resources

import mujoco
import numpy as np
import pandas as pd
import pytest
import yaml
from mujoco import rollout

from realgap.measurements import MeasurementError
from realgap.params import declared_params, view
from realgap.tactile import calibration, files, indentation, reality
from realgap.tactile import identify as idf
from realgap.tactile import sensor as S
from realgap.tracking import project_root

ROOT = project_root()
GEO = S.Geometry()
PROFILE = indentation.Profile()


@pytest.fixture(scope="module")
def params():
    return yaml.safe_load((ROOT / "params.yaml").read_text())


def _dyn(**over) -> S.Dynamics:
    d = {k: getattr(S.NOMINAL, k) for k in S.PARAMS}
    return S.Dynamics(**{**d, **over})


# ---- the sensor model --------------------------------------------------------------------------
def test_taxel_step_response_matches_mass_spring_damper():
    """A step of the slide joint's spring rest length by -a (a force step k·a) with the base out of
    reach: the taxel follows x(t) = -a (1 - e^{-ζωt}(cos ω_d t + ζω/ω_d sin ω_d t))."""
    m, k, c, a = 2e-3, 150.0, 0.5, 1e-4
    model = mujoco.MjModel.from_xml_string(S.cells_xml(1, _dyn(mass=m, stiffness=k, damping=c, gap=5e-3)))
    model.qpos_spring[0] = -a
    data = mujoco.MjData(model)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    init = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, init, spec)
    n = 400  # 0.1 s: several periods
    state, _ = rollout.rollout(model, data, init[None], nstep=n)
    x = state[0, :, 1]  # state = time, qpos, ...
    t = (np.arange(n) + 1) * model.opt.timestep
    w = np.sqrt(k / m)
    z = c / (2 * np.sqrt(k * m))
    wd = w * np.sqrt(1 - z ** 2)
    exact = -a * (1 - np.exp(-z * w * t) * (np.cos(wd * t) + z * w / wd * np.sin(wd * t)))
    assert 0.1 < z < 0.9  # underdamped: the test sees the oscillation, not only a creep
    assert np.max(np.abs(x - exact)) < 0.02 * a


def test_filterparent_is_disabled_so_the_base_contact_is_sensed():
    """On a finger the pad is a moving link and the base a geom of the taxel's parent: with MuJoCo's
    default parent filter the taxel sinks through its base and the touch sensor reads nothing."""
    tips = indentation.tip_paths(PROFILE, S.grid_uv(GEO)[[0]], np.array([1e-3]), GEO)
    cells = indentation.Cells(tips, np.array([0]), S.grid_uv(GEO), PROFILE, GEO)
    fixed = cells.simulate(S.NOMINAL.matrix(1)[None])
    peak = {}
    for filtered in (False, True):
        cells.base = mujoco.MjModel.from_xml_string(S.cells_xml(1, mounted=True, filterparent=filtered))
        cells.fields = S.Fields.of(cells.base, 1, S.NOMINAL.gap)
        peak[filtered] = cells.simulate(S.NOMINAL.matrix(1)[None]).max()
    assert fixed.max() > 0.02 and peak[False] > 0.02 and peak[True] == 0.0


def test_shipped_pad_scene_is_the_generated_one_and_cells_match_it():
    shipped = resources.files("realgap.sim").joinpath("scenes/tactile_pad.xml").read_text()
    assert shipped == S.pad_xml(), "regenerate src/realgap/sim/scenes/tactile_pad.xml from sensor.pad_xml()"
    uv = S.grid_uv(GEO)
    tax = np.array([3, 40])
    tips = indentation.tip_paths(PROFILE, uv[tax], np.array([0.95e-3, 1.05e-3]), GEO)
    pad = indentation.simulate_pad(mujoco.MjModel.from_xml_string(shipped), tips, ["small_sphere"] * 2, PROFILE, GEO)
    cell = indentation.Cells(tips, tax, uv, PROFILE, GEO).simulate(S.NOMINAL.matrix(2)[None])[0]
    np.testing.assert_allclose(cell, pad[np.arange(2), :, tax].T, atol=1e-6)
    others = np.delete(pad, tax, axis=2)
    assert others.max() < 1e-9  # the small sphere presses one taxel only


# ---- the stand-in and kinematic calibration ---------------------------------------------------
def test_kinematic_calibration_recovers_the_misaligned_sheet(params):
    sheet = reality.make_sheet(params["tactile"]["reality"], GEO)
    probes = reality.probe(sheet, [1, 5, 9, 12], repeats=5, noise=5e-5, seed=0, geo=GEO)
    uv = calibration.calibrate(probes, GEO)
    before = calibration.position_error(S.grid_uv(GEO), sheet.uv)["mean"]
    after = calibration.position_error(uv, sheet.uv)
    assert before > 3e-4 and after["mean"] < 0.1 * before and after["max"] < 1e-4


def test_readout_is_nonlinear_with_baseline_and_noise(params):
    sheet = reality.make_sheet(params["tactile"]["reality"], GEO)
    f = np.linspace(0, 0.3, 7)[:, None] * np.ones(S.N_TAXELS)
    counts = sheet.read_out(f, np.random.default_rng(0)) - sheet.baseline
    per_newton = np.diff(counts, axis=0).mean(axis=1)
    assert per_newton[0] > 1.5 * per_newton[-1]  # saturating, not linear
    assert np.std(sheet.gain) > 0.1 * np.mean(sheet.gain)


# ---- files ------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def indent_file(tmp_path_factory):
    uv = S.grid_uv(GEO)[[0, 7]]
    tips = indentation.tip_paths(PROFILE, uv, np.array([1e-3, 0.9e-3]), GEO)
    resp = np.random.default_rng(0).normal(0, 1, (2, tips.shape[1], S.N_TAXELS))
    path = tmp_path_factory.mktemp("tactile") / "ind.parquet"
    files.write_indentations(path, tips, resp, ["small_sphere", "cross"], PROFILE.rate, "test")
    return path, tips, resp


def test_indentation_file_round_trip(indent_file):
    path, tips, resp = indent_file
    got = files.read_indentations(path)
    np.testing.assert_allclose(got.tips, tips)
    np.testing.assert_allclose(got.responses, resp)
    assert got.indenters == ["small_sphere", "cross"] and got.rate == PROFILE.rate


def _edit(path, tmp_path, name, fn_df=None, fn_info=None):
    from realgap.measurements import read_measurements, write_measurements
    from realgap.measurements.schema import Measurements

    m = read_measurements(path)
    df = fn_df(m.data.copy()) if fn_df else m.data
    info = fn_info(dict(m.info)) if fn_info else m.info
    out = tmp_path / name
    if out.suffix == ".csv":
        df.to_csv(out, index=False)
        return out
    write_measurements(Measurements(df, m.task, source=m.source, sample_rate=m.sample_rate, info=info), out)
    return out


@pytest.mark.parametrize("case, match", [
    ("no_indenters", "info.indenters is missing"),
    ("unknown_indenter", r"info.indenters\[1\] is 'needle'; expected one of small_sphere"),
    ("count", "names 1 indenters for 2 trials"),
    ("missing_taxel", "column 'taxel5': missing required column"),
    ("nan", "column 'taxel3': 1 NaN/inf"),
    ("never_touches", "trial 0: the tip never reaches the pad surface"),
])
def test_bad_indentation_files_are_refused_clearly(indent_file, tmp_path, case, match):
    path = indent_file[0]
    edits = {
        "no_indenters": dict(fn_info=lambda i: {k: v for k, v in i.items() if k != "indenters"}),
        "unknown_indenter": dict(fn_info=lambda i: {**i, "indenters": ["small_sphere", "needle"]}),
        "count": dict(fn_info=lambda i: {**i, "indenters": ["cross"]}),
        "missing_taxel": dict(fn_df=lambda d: d.drop(columns="taxel5")),  # written as a bare CSV: the
        "nan": dict(fn_df=lambda d: d.assign(taxel3=d["taxel3"].where(d.index != 4))),  # writer refuses these
        "never_touches": dict(fn_df=lambda d: d.assign(tip_z=d["tip_z"].where(d["trial"] != 0, 5e-3))),
    }[case]
    suffix = ".csv" if case in ("missing_taxel", "nan") else ".parquet"
    bad = _edit(path, tmp_path, case + suffix, **edits)
    with pytest.raises(MeasurementError, match=match) as e:
        files.read_indentations(bad)
    assert str(bad) in str(e.value)


@pytest.mark.parametrize("edit, match", [
    (lambda d: d.drop(columns="z"), "column 'z': missing column"),
    (lambda d: d.assign(row=d["row"].replace(12, 13)), "column 'row': value 13; expected integers 1..12"),
    (lambda d: d[~((d["row"] == 5) & (d["col"] == 2))], r"row 5 lacks columns \[2\]"),
    (lambda d: d[d["row"] == 1], r"only row\(s\) \[1\] measured"),
])
def test_bad_probe_files_are_refused_clearly(params, tmp_path, edit, match):
    sheet = reality.make_sheet(params["tactile"]["reality"], GEO)
    path = tmp_path / "p.csv"
    edit(reality.probe(sheet, [1, 5, 9, 12], 2, 5e-5, 0, GEO)).to_csv(path, index=False)
    with pytest.raises(MeasurementError, match=match):
        files.read_probes(path)


# ---- identification ---------------------------------------------------------------------------
def test_identification_recovers_a_hidden_taxel_within_2_sigma(params):
    """A hidden taxel (damping, gap, contact time constant and read-out saturation away from μ_init)
    under three small-sphere indentations, a gain and the stand-in's read-out noise: every parameter
    lies within 2σ of Ω*, and the gap, which the normalised responses pin down, within 10 %."""
    prior = idf.Prior.from_params(params["tactile"]["prior"])
    truth = prior.decode(np.array([0.0, 0.0, -0.6, -0.8, -0.6, -1.2]))
    uv = S.grid_uv(GEO)
    tax = np.array([20, 20, 20])
    tips = indentation.tip_paths(PROFILE, uv[tax], np.array([0.92e-3, 1.0e-3, 1.08e-3]), GEO)
    cells = indentation.Cells(tips, tax, uv, PROFILE, GEO)
    force = cells.simulate(np.tile(truth[:5], (1, 3, 1)))[0].T  # (3 trials, T)
    noise = float(params["tactile"]["reality"]["readout"]["noise"])
    real = 800.0 * S.saturating(force, truth[5]) + np.random.default_rng(1).normal(0, noise, force.shape)
    cfg = idf.Config(popsize=10, elite=5, generations=25, seed=0, threads=2)
    res = idf.identify(tips, real, tax, uv, prior, cfg, PROFILE, GEO)
    assert res.cost_final[0] < 0.3 * res.cost_init[0]
    err = (prior.encode(truth) - res.mean_z[0]) / res.std_z()[0]
    assert np.all(np.abs(err) <= 2.0), dict(zip(idf.IDENTIFIED, err.round(2)))
    gap = res.mean(prior)[0, S.PARAMS.index("gap")]
    assert abs(gap / truth[S.PARAMS.index("gap")] - 1) < 0.1
    assert res.rollout_calls == cfg.generations + cfg.refine + 4  # one batched call per generation or step


# ---- encoders ---------------------------------------------------------------------------------
def test_encoders_round_trip_and_map_reality_onto_the_sim_latent(tmp_path):
    """The autoencoder reconstructs frames it was not trained on; the real encoder, trained on pairs
    whose real frames are a distorted copy of the simulated ones, lands in the sim latent; saved and
    loaded encoders give the same latents."""
    from realgap.tactile import encoders as enc

    rng = np.random.default_rng(0)
    # frames: Gaussian blobs on the 12 x 6 grid (what an indenter leaves), centre and width random
    r, c = np.meshgrid(np.arange(S.ROWS), np.arange(S.COLS), indexing="ij")

    def blobs(n):
        cr, cc, w, a = rng.uniform(0, 11, n), rng.uniform(0, 5, n), rng.uniform(0.6, 2.0, n), rng.uniform(0.2, 1, n)
        g = np.exp(-((r.ravel() - cr[:, None]) ** 2 + (c.ravel() - cc[:, None]) ** 2) / (2 * w[:, None] ** 2))
        return a[:, None] * g

    cfg = enc.Config(epochs=20, seed=0)
    train, test = blobs(1500), blobs(300)
    s_enc, s_dec, losses = enc.train_sim(train, cfg)
    assert losses[-1] < 0.2 * losses[0]
    rec = enc.encode(s_dec, enc.encode(s_enc, test))
    assert np.mean((rec - test) ** 2) < 0.1 * np.var(test)
    distort = lambda x: 1.6 * x ** 0.7 + 0.02  # noqa: E731  (a saturating read-out with an offset)
    r_enc, _ = enc.train_real(distort(train), train, s_enc, cfg)
    zs, zr = enc.encode(s_enc, test), enc.encode(r_enc, distort(test))
    assert enc.minmax_mse(zs, zr, zs) < enc.minmax_mse(zs, enc.encode(s_enc, distort(test)), zs) / 3
    path = enc.save(tmp_path / "e.pt", cfg, S.N_TAXELS, sim_encoder=s_enc, sim_decoder=s_dec, real_encoder=r_enc)
    back = enc.load(path)
    np.testing.assert_array_equal(enc.encode(back["real_encoder"], test), enc.encode(r_enc, test))
    np.testing.assert_array_equal(enc.encode(back["sim_decoder"], zs), enc.encode(s_dec, zs))


def test_the_joint_phase_drops_what_no_real_encoder_can_undo_frame_by_frame():
    """Reality adds a fixed pattern of random strength to every frame: the real frame does not say
    how much of that pattern the simulated twin had, so the two-step real encoder cannot land on
    the sim latent; the joint phase lets the sim latent drop the pattern and the gap on unseen pairs
    falls (≥ 3×) while the autoencoder still reconstructs unseen simulated frames."""
    from realgap.tactile import encoders as enc

    rng = np.random.default_rng(1)
    r, c = np.meshgrid(np.arange(S.ROWS), np.arange(S.COLS), indexing="ij")

    def blobs(n):
        cr, cc, w, a = rng.uniform(0, 11, n), rng.uniform(0, 5, n), rng.uniform(0.6, 2.0, n), rng.uniform(0.2, 1, n)
        return a[:, None] * np.exp(-((r.ravel() - cr[:, None]) ** 2 + (c.ravel() - cc[:, None]) ** 2) / (2 * w[:, None] ** 2))

    pattern = np.exp(-((r.ravel() - 5.5) ** 2 + (c.ravel() - 2.5) ** 2) / (2 * 1.5 ** 2))
    to_real = lambda x: x + rng.uniform(0, 0.4, (len(x), 1)) * pattern  # noqa: E731
    cfg = enc.Config(epochs=20, seed=0, align=10.0, align_epochs=20)
    sim, pairs, test = blobs(1500), blobs(600), blobs(300)
    pairs_real, test_real = to_real(pairs), to_real(test)
    s_enc, s_dec, _ = enc.train_sim(sim, cfg)
    r_enc, _ = enc.train_real(pairs_real, pairs, s_enc, cfg)

    def gap():
        zs = enc.encode(s_enc, test)
        return enc.minmax_mse(zs, enc.encode(r_enc, test_real), zs), np.mean((enc.encode(s_dec, zs) - test) ** 2)

    two_step, _ = gap()
    losses = enc.align(s_enc, s_dec, r_enc, sim, pairs_real, pairs, cfg)
    joint, reconstruction = gap()
    assert joint < two_step / 3
    assert reconstruction < 0.1 * np.var(test)
    assert len(losses) == cfg.align_epochs and losses[-1]["pairs"] < losses[0]["pairs"]
    with pytest.raises(ValueError, match="align must be >= 0"):
        enc.Config.from_params({"latent": 16, "hidden": [8], "batch": 8, "epochs": 1, "lr": 1e-3, "seed": 0,
                                "align": -1.0})


# ---- end to end -------------------------------------------------------------------------------
@pytest.mark.slow
def test_pipeline_end_to_end_tiny(params, tmp_path):
    """probe -> calibrate -> indent -> identify -> evaluate with tiny budgets, each stage through
    the params view its dvc.yaml entry declares."""
    from realgap.tactile import pipeline

    p = json.loads(json.dumps(params))
    t = p["tactile"]
    t["indent"].update(per_taxel=1, heldout={"indenters": ["cross"], "per_indenter": 2},
                       encoder={"indenters": ["flat_head"], "per_indenter": 2})
    t["identify"].update(popsize=4, elite=2, generations=2, refine=1, hierarchical=1)
    t["encode"].update(epochs=2, sheets=1)
    t["profile"].update(duration=0.12, speed=0.04, hold=0.02)  # a faster press: fewer steps

    def v(stage):
        return view(p, declared_params(stage, ROOT / "dvc.yaml"), stage)["tactile"]

    d = {k: tmp_path / k for k in ("probe", "cal", "ind", "model", "rep")}
    for x in d.values():
        x.mkdir()
    pipeline.stage_probe(v("tactile-probe"), d["probe"])
    pipeline.stage_calibrate(d["probe"] / "probes.csv", d["cal"])
    pipeline.stage_indent(v("tactile-indent"), d["cal"], d["ind"])
    pipeline.stage_identify(v("tactile-identify"), d["cal"], d["ind"], d["model"])
    pipeline.stage_encode(v("tactile-encode"), d["cal"], d["ind"], d["model"] / "omega.npz", d["model"], d["rep"])
    m = pipeline.stage_evaluate(v("tactile-evaluate"), d["probe"], d["cal"], d["ind"], d["model"] / "omega.npz",
                                d["rep"], d["rep"] / "latent.json")
    on_disk = json.loads((d["rep"] / "metrics.json").read_text())
    assert on_disk["calibration"] == pytest.approx(m["calibration"])
    c = m["calibration"]
    assert set(c) >= {"nrmse_before", "nrmse_after", "heldout_nrmse_after"}
    assert c["position_error_mm_after"] < 0.5 * c["position_error_mm_before"]
    assert c["nrmse_after"] < c["nrmse_before"]
    assert set(m["latent"]) >= {"mse_raw", "mse_encoded"}
    for fig in ("fig6_3_responses.png", "fig6_4_latents.png"):
        assert (d["rep"] / fig).stat().st_size > 10_000
    omega = pipeline.load_omega(d["model"] / "omega.npz")
    assert omega["mean"].shape == (S.N_TAXELS, len(idf.IDENTIFIED)) and np.all(np.isfinite(omega["log_std"]))
    # the hierarchical round ran: the sheet's population is stored, its mean inside the taxels' range
    sheet = json.loads((d["model"] / "identify.json").read_text())["sheet"]
    for i, k in enumerate(idf.IDENTIFIED):
        assert omega["mean"][:, i].min() <= sheet["mean"][k] <= omega["mean"][:, i].max() * 1.001
        assert sheet["log_std"][k] > 0
