"""DVC stage sewing-sensitivity@<setting>: one reward-weight setting of Tab. 3.2.

A foreach stage has no entry of its own name in dvc.yaml's text, so its declared params are the
template's, with ${key} filled in (what DVC itself resolves).
"""

import sys

import yaml
from _common import ROOT, folder

from realgap.params import view
from realgap.sewing.report import stage_sensitivity


def declared(key: str) -> list[str]:
    do = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]["sewing-sensitivity"]["do"]
    return [str(k).replace("${key}", key) for k in do["params"]]


if __name__ == "__main__":
    key = sys.argv[1]
    p = view(yaml.safe_load((ROOT / "params.yaml").read_text()), declared(key), f"sewing-sensitivity@{key}")
    stage_sensitivity(p["sewing"], key, ROOT / "data/sewing/space", folder("reports", "sewing", "sensitivity"))
