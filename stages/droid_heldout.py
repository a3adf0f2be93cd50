"""DVC stages droid-heldout-<phase>@<reality> (and @heldout for DR's policies and the table): Tab. 5.2
on held-out realities (realgap.droid.heldout). Opt-in: droid.heldout.realities and droid.heldout.run
are empty by default, so DVC builds none of these stages.

A foreach stage has no entry of its own name in dvc.yaml's text, so its declared params are the
template's, with ${item} filled in (what DVC itself resolves).

    python stages/droid_heldout.py measure|identify|train|transfer <reality>
    python stages/droid_heldout.py dr|table heldout
"""

import sys

import yaml
from _common import ROOT, executing, folder

from realgap.droid import heldout
from realgap.params import view

STAGES = {"measure": "droid-heldout-measure@", "identify": "droid-heldout-identify@", "train": "droid-heldout-train@",
          "transfer": "droid-heldout-transfer@", "dr": "droid-heldout-dr@", "table": "droid-heldout-table@"}


def params(phase: str, item: str):
    template = STAGES[phase].rstrip("@")
    do = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"][template]["do"]
    declared = [str(k).replace("${item}", item) for k in do["params"]]
    return view(yaml.safe_load((ROOT / "params.yaml").read_text()), declared, STAGES[phase] + item)["droid"]


if __name__ == "__main__":
    phase, item = sys.argv[1], sys.argv[2]
    p = params(phase, item)
    models, reports = ROOT / "models", ROOT / "reports"
    if phase == "measure":
        heldout.stage_measure(p, item, ROOT / "data/droid/demo", folder("data", "droid_heldout", item))
    elif phase == "identify":
        heldout.stage_identify(p, item, ROOT / "data/droid_heldout" / item, folder("models", "droid_heldout", item),
                               folder("reports", "droid_heldout", item))
    elif phase == "train":
        with executing("droid-train"):
            heldout.stage_train(p, models / "droid_heldout" / item, folder("models", "droid_heldout_policies", item))
    elif phase == "dr":
        with executing("droid-train"):
            heldout.stage_train_dr(p, folder("models", "droid_heldout_policies", "DR"))
    elif phase == "transfer":
        heldout.stage_transfer(p, item, models / "droid_heldout" / item, models / "droid_heldout_policies" / "DR",
                               models / "droid_heldout_policies" / item,
                               folder("reports", "droid_heldout", item) / "transfer.json")
    elif phase == "table":
        heldout.stage_table(p, reports / "droid_heldout", list(p["heldout"]["realities"]),
                            reports / "droid_heldout_table.md", reports / "droid_heldout.json")
    else:
        raise SystemExit(f"{sys.argv[0]}: unknown phase {phase!r}; expected one of {', '.join(STAGES)}")
