"""Stage scripts that can run apart from the stage (another seed, another input folder) refuse a
half-given pair of flags, so such a run can never overwrite the stage's own outputs."""

import subprocess
import sys
from pathlib import Path

import pytest

STAGES = Path(__file__).resolve().parent.parent / "stages"


@pytest.mark.parametrize("script, args, pair", [
    ("bottleneck_evaluate.py", ["--data", "elsewhere"], "--data and --out"),
    ("bottleneck_execute.py", ["--out", "elsewhere"], "--seed and --out"),
])
def test_a_half_given_pair_of_flags_is_refused(script, args, pair, tmp_path):
    r = subprocess.run([sys.executable, str(STAGES / script), *args], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 2
    assert f"{pair} go together" in r.stderr
    assert not (tmp_path / "elsewhere").exists()
