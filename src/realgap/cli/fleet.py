"""`realgap identify --each`: fleet mode, one identification per dataset (see realgap.gap.fleet)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from realgap.cli.common import _emit, _fail, _load_spec, _log_revision


def identify_each(data: Path, model: str, out: Optional[Path], cfg, as_json: bool) -> None:
    from realgap.gap import fleet
    from realgap.io import atomic_write_text, expand
    from realgap.measurements import MeasurementError, read_measurements
    from realgap.spec import ModelSpec

    spec = _load_spec(model)
    if not spec.free:
        _fail(f"{spec.source}: nothing to identify: no parameter has a mean and std")
    try:
        paths = expand(data)
        for p in paths:  # refuse a bad file before any work starts, naming it
            m = read_measurements(p, task=spec.task)
            if m.task != spec.task:
                _fail(f"{p}: measurements are for task {m.task!r} but the model spec {spec.source} is for {spec.task!r}")
    except (MeasurementError, FileNotFoundError) as exc:
        _fail(str(exc))
    report = fleet.identify_each(spec, paths, cfg)
    for r in report["datasets"]:
        r.pop("trace", None)
        _log_revision(ModelSpec.from_dict(r["spec"], source=f"{spec.source} @ {r['data']}"), Path(r["data"]), None,
                      "identify", {"cost_init": r["cost_init"], "cost_final": r["cost_final"]}, rmse=r["cost_final"])
    if out:
        out.mkdir(parents=True, exist_ok=True)
        for r in report["datasets"]:
            ModelSpec.from_dict(r["spec"], source=str(out)).save(out / f"{Path(r['data']).stem}.yaml")
        atomic_write_text(out / "fleet.md", fleet.table(report) + "\n")
    text = fleet.table(report) + (f"\nwrote one spec per dataset and fleet.md to {out}/" if out else "")
    _emit(report, as_json, text)
