"""droid-methods: the model spec each policy method trains on (thesis §5.3.3, Tab. 5.2).

  DR          Phi_init = N(mu_init, Sigma_init) of params.yaml (Tab. 5.1 columns 2-3)
  DROID_noDR  the identified mean mu_opt, fixed
  DROID_DR    Phi* = N(mu_opt, Sigma_opt) on the parameters the torques identify, Phi_init with its
              sigma widened by `policy.unidentified_widen` on the rest (see prior_where_unidentified)
  DROID_DR_cma  the identified distribution Phi* exactly as CMA-ES left it (the thesis's choice)
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from realgap import tracking
from realgap.spec import ModelSpec

PIPELINE = "droid"
METHODS = ("DR", "DROID_noDR", "DROID_DR", "DROID_DR_cma")


def prior_where_unidentified(phi: ModelSpec, prior: ModelSpec, identified: list[str], widen: float) -> ModelSpec:
    """Phi* on the identified parameters (their block of Sigma_opt), N(mu_init, (widen*sigma_init)^2) elsewhere.

    Sigma_init is where the search starts ("small values", thesis §5.3.2), not a statement of how
    far off the initial guess may be; for a parameter the data never constrained, `widen` > 1 keeps
    the randomisation from pretending to know more than the guess.
    """
    if phi.free_names != prior.free_names:
        raise ValueError(f"{phi.source}: free parameters differ from {prior.source}'s")
    if not widen > 0:
        raise ValueError(f"params.yaml: field 'droid.policy.unidentified_widen': expected a number > 0, got {widen}")
    keep = np.array([n in identified for n in phi.free_names])
    mean = np.where(keep, phi.mean(), prior.mean())
    cov = np.diag((widen * prior.std()) ** 2)
    cov[np.ix_(keep, keep)] = phi.cov()[np.ix_(keep, keep)]
    return phi.with_distribution(mean, cov)


def unidentified_widen(p: dict) -> float:
    """params.yaml droid.policy.unidentified_widen, required: a silent default would train another DROID_DR."""
    try:
        return float(p["policy"]["unidentified_widen"])
    except KeyError:
        raise ValueError("params.yaml: field 'droid.policy.unidentified_widen' missing: expected a number > 0 "
                         "(sigma_init is multiplied by it where the torques identify nothing; the default is 3.0)") from None


def method_specs(p: dict, models_dir: Path, reports_dir: Path) -> dict[str, ModelSpec]:
    """The spec each method trains on; reads Phi* and the identified parameters of the main dataset."""
    widen = unidentified_widen(p)  # before any file is read: a missing setting is the first thing to say
    init = ModelSpec.from_dict(p["model"], source="params.yaml:droid.model")
    main = p["measure"]["variants"][0]
    phi = ModelSpec.load(Path(models_dir) / f"phi_{main}.yaml")
    evaluation = Path(reports_dir) / "evaluate.json"
    try:
        identified = json.loads(evaluation.read_text())["datasets"][main]["identified"]
    except (OSError, KeyError, ValueError) as exc:
        raise ValueError(f"{evaluation}: field 'datasets.{main}.identified' unreadable ({exc}); "
                         "run droid-evaluate first") from None
    return {"DR": init, "DROID_noDR": phi.with_fixed(phi.mean()),
            "DROID_DR": prior_where_unidentified(phi, init, identified, widen),
            "DROID_DR_cma": phi}


def stage_methods(p: dict, models_dir: Path, reports_dir: Path, out_dir: Path) -> dict[str, str]:
    """droid-methods: one spec file per method, the only thing droid-train and droid-transfer read.

    Its own stage so that a change which leaves the main dataset's Phi* and identified parameters
    as they were (e.g. a second demonstration) rewrites identical files and retrains nothing.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    specs = method_specs(p, models_dir, reports_dir)
    with tracking.stage_run(PIPELINE, "droid-methods",
                            {"unidentified_widen": unidentified_widen(p)}) as run:
        for m, spec in specs.items():
            spec.save(out_dir / f"{m}.yaml")
            run.log_artifact(out_dir / f"{m}.yaml")
    return {m: str(out_dir / f"{m}.yaml") for m in specs}


def load_methods(methods_dir: Path) -> dict[str, ModelSpec]:
    """The specs stage_methods wrote, by method."""
    methods_dir = Path(methods_dir)
    missing = [f"{m}.yaml" for m in METHODS if not (methods_dir / f"{m}.yaml").exists()]
    if missing:
        raise ValueError(f"{methods_dir}: missing {', '.join(missing)}: expected one spec per method "
                         f"({', '.join(METHODS)}); run droid-methods first")
    return {m: ModelSpec.load(methods_dir / f"{m}.yaml") for m in METHODS}
