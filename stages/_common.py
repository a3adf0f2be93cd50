"""Shared by the DVC stage scripts: the stage's declared params and output folders."""

from __future__ import annotations

import argparse
import contextlib
import os
from pathlib import Path

from realgap import exec as executor, io
from realgap.params import ParamsView, stage_params

ROOT = Path(__file__).resolve().parent.parent


def params(stage: str) -> ParamsView:
    """The pipeline section of params.yaml as `stage` may read it: only what dvc.yaml declares
    for it (the pipeline is the stage name's prefix: droid-train -> droid)."""
    return stage_params(stage, ROOT)[stage.split("-")[0]]


def folder(*parts: str) -> Path:
    return io.folder(ROOT, *parts)


def elsewhere(ap: argparse.ArgumentParser, a: argparse.Namespace, flag: str, out: str = "out") -> Path | None:
    """The folder `--out` names when `--flag` asks for a run apart from the stage's own, made;
    None for the stage as dvc.yaml runs it. One without the other is refused, so a run on other
    inputs can never overwrite the stage's outputs."""
    if (getattr(a, flag) is None) != (getattr(a, out) is None):
        ap.error(f"--{flag} and --{out} go together: a run apart from the stage's must not overwrite its outputs")
    where = getattr(a, out)
    if where is not None:
        where.mkdir(parents=True, exist_ok=True)
    return where


@contextlib.contextmanager
def executing(stage: str):
    """Run the enclosed stage on the executor params.yaml's `executor:` names (local by default;
    REALGAP_RAY_ADDRESS overrides it with a Ray cluster). Execution-only: results are the same."""
    cfg = stage_params(stage, ROOT).get("executor")
    ex = executor.from_config(dict(cfg) if cfg else None, os.environ.get("REALGAP_RAY_ADDRESS"))
    try:
        with executor.use(ex):
            yield ex
    finally:
        ex.close()
