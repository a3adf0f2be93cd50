"""Shared by the DVC stage scripts: read params.yaml and make output folders."""

from __future__ import annotations

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent


def params(section: str) -> dict:
    return yaml.safe_load((ROOT / "params.yaml").read_text())[section]


def folder(*parts: str) -> Path:
    p = ROOT.joinpath(*parts)
    p.mkdir(parents=True, exist_ok=True)
    return p
