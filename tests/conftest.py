import os

import pytest

# Tests track to a throw-away store unless a test asks for MLflow explicitly.
os.environ.setdefault("REALGAP_MLFLOW", "0")


@pytest.fixture(scope="session")
def demo_a():
    from realgap.sim.demo import DemoConfig, make_demo

    return make_demo(DemoConfig(start_pose="a"))


@pytest.fixture(scope="session")
def droid_params():
    import yaml

    from realgap.tracking import project_root

    return yaml.safe_load((project_root() / "params.yaml").read_text())["droid"]
