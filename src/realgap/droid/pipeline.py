"""Stage functions of the droid pipeline: pure functions of a params section and paths.

DVC stages (stages/droid_*.py) and the Prefect flow (flows/droid.py) both call these, so a
scheduled run and `dvc repro` do the same work. Each gets the `droid` section as a
realgap.params.ParamsView of what its dvc.yaml entry declares, so reading anything else raises.
Each stage's code is its own module, so that dvc.yaml can name exactly the code a stage runs.
"""

from realgap.droid.collect import MeasureConfig, stage_demo, stage_measure
from realgap.droid.datasets import PIPELINE, VALIDATION, datasets
from realgap.droid.evaluation import stage_evaluate
from realgap.droid.identification import identify_config, stage_identify
from realgap.droid.methods import stage_methods
from realgap.droid.training import stage_train
from realgap.droid.transfer import stage_transfer

__all__ = ["MeasureConfig", "PIPELINE", "VALIDATION", "datasets", "identify_config", "stage_demo", "stage_evaluate",
           "stage_identify", "stage_measure", "stage_methods", "stage_train", "stage_transfer"]
