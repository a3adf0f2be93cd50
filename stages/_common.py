"""Shared by the DVC stage scripts: the stage's declared params and output folders."""

from __future__ import annotations

from pathlib import Path

from realgap.params import ParamsView, stage_params

ROOT = Path(__file__).resolve().parent.parent


def params(stage: str) -> ParamsView:
    """The pipeline section of params.yaml as `stage` may read it: only what dvc.yaml declares
    for it (the pipeline is the stage name's prefix: droid-train -> droid)."""
    return stage_params(stage, ROOT)[stage.split("-")[0]]


def folder(*parts: str) -> Path:
    p = ROOT.joinpath(*parts)
    p.mkdir(parents=True, exist_ok=True)
    return p
