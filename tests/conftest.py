import os

import pytest

# Tests track to a throw-away store unless a test asks for MLflow explicitly.
os.environ.setdefault("REALGAP_MLFLOW", "0")


@pytest.fixture(scope="session")
def demo_a():
    from realgap.sim.demo import DemoConfig, make_demo

    return make_demo(DemoConfig(start_pose="a"))


def committed_params() -> dict:
    """params.yaml as committed: `realgap effects add` edits the working copy by default, and a
    user's gap loop must not change what the tests check (outside git: the file as it is)."""
    import subprocess

    import yaml

    from realgap.tracking import project_root

    root = project_root()
    try:
        text = subprocess.run(["git", "show", "HEAD:params.yaml"], cwd=root, capture_output=True, text=True,
                              check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        text = (root / "params.yaml").read_text()
    return yaml.safe_load(text)


@pytest.fixture(scope="session")
def fresh_droid_params():
    """A function giving a fresh copy of the committed droid section (for fixtures of any scope)."""
    return lambda: committed_params()["droid"]


@pytest.fixture
def droid_params(fresh_droid_params):
    """A fresh copy of the droid section for each test: tests may edit it freely."""
    return fresh_droid_params()


@pytest.fixture(scope="session")
def stage_view():
    """stage_view(droid_section, "droid-x"): the params view that DVC stage's script gets (only
    its declared keys), so a stage reading an undeclared key fails in the test that runs it."""
    from realgap import params as pv
    from realgap.tracking import project_root

    return lambda p, stage: pv.pipeline_view({"droid": p}, stage, project_root())


# With pytest-xdist (`make test` runs two workers, `--dist loadgroup`): one group per test file, so a
# module's fixtures are built once, except that the files that start a local Ray cluster share one
# group: two clusters at once on two cores would starve each other's workers.
RAY_FILES = {"test_exec.py", "test_flow.py"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        name = item.path.name
        item.add_marker(pytest.mark.xdist_group("ray" if name in RAY_FILES else name))
