"""droid-identify: CMA-ES identification of Phi* for every dataset (thesis Algorithm 3)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from realgap import tracking
from realgap.droid import figures
from realgap.droid.datasets import PIPELINE, datasets
from realgap.gap.identify import IdentifyConfig, identify
from realgap.io import atomic_write_json, atomic_write_text
from realgap.measurements import read_measurements
from realgap.spec import ModelSpec


def identify_config(p) -> IdentifyConfig:
    """droid.identify and droid.seed of params.yaml, read as `realgap identify --params` reads them."""
    return IdentifyConfig.from_params(p, where="droid", source="params.yaml")


def stage_identify(p: dict, meas_dir: Path, models_dir: Path, reports_dir: Path, progress: bool = True) -> dict:
    """CMA-ES identification of Phi* for every dataset; metrics in reports/droid/identify.json."""
    spec = ModelSpec.from_dict(p["model"], source="params.yaml:droid.model")
    cfg = identify_config(p)
    models_dir, reports_dir = Path(models_dir), Path(reports_dir)
    metrics: dict = {"variants": {}}
    trace_rows = []
    with tracking.stage_run(PIPELINE, "droid-identify", {"identify": p["identify"], "model": p["model"]}) as parent:
        for name in datasets(p):
            m = read_measurements(Path(meas_dir) / f"{name}.parquet")
            with tracking.stage_run(PIPELINE, "droid-identify", {"dataset": name, **p["identify"]},
                                    run_name=f"identify-{name}", nested=True) as run:
                res = identify(spec, m, cfg, progress=progress,
                               on_generation=lambda r: run.log_metrics(
                                   {"cost_mean": r["cost_mean"], "cost_elite": r["cost_elite"]}, step=r["iteration"]))
                s = res.summary()
                run.log_metrics({k: s[k] for k in ("cost_init", "cost_final", "cost_reduction", "wall_time_s")})
                res.spec.save(models_dir / f"phi_{name}.yaml")
                run.log_artifact(models_dir / f"phi_{name}.yaml")
                fig = figures.cost_trace({name: res.trace}, None)
                run.log_figure(fig, f"cost_{name}.png")
                figures.close(fig)
            metrics["variants"][name] = {k: s[k] for k in ("cost_init", "cost_final", "cost_reduction", "mu", "sigma",
                                                          "generations", "wall_time_s", "stop_reason")}
            trace_rows += [{"dataset": name, "iteration": r["iteration"], "cost_mean": r["cost_mean"],
                            "cost_elite": r["cost_elite"],
                            **{f"mu:{n}": v for n, v in zip(res.names, r["mu"])},
                            **{f"sigma:{n}": v for n, v in zip(res.names, r["sigma"])}} for r in res.trace]
        main = metrics["variants"][p["measure"]["variants"][0]]
        metrics.update(cost_init=main["cost_init"], cost_final=main["cost_final"],
                       cost_reduction=main["cost_reduction"], parameters=spec.free_names,
                       units={e.name: e.unit for e in spec.free})
        parent.log_metrics({"cost_init": metrics["cost_init"], "cost_final": metrics["cost_final"]})
        atomic_write_text(reports_dir / "identify_trace.csv", pd.DataFrame(trace_rows).to_csv(index=False))
        atomic_write_json(reports_dir / "identify.json", metrics)
    return metrics
