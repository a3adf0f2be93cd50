"""The layer contract in pyproject.toml holds, and every package is a real package."""

import fnmatch
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src" / "realgap"


def test_import_contract_is_kept():
    exe = Path(sys.executable).with_name("lint-imports")
    r = subprocess.run([str(exe)], cwd=SRC.parent.parent, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert "broken" in r.stdout and "0 broken" in r.stdout


def test_every_folder_of_python_modules_is_a_package():
    missing = [str(d.relative_to(SRC)) for d in SRC.rglob("*") if d.is_dir() and any(d.glob("*.py"))
               and not (d / "__init__.py").exists()]
    assert not missing, f"folders without __init__.py: {missing}"


def test_no_module_switches_on_a_task_name():
    """Outside realgap/tasks (and the modules named for their task's scene) no code names a task."""
    # the door's demonstration, its environments, the droid pipeline (which names its reality variants)
    task_specific = ("tasks/*", "sim/demo.py", "rl/door*.py", "droid/*")
    hits = []
    for path in SRC.rglob("*.py"):
        rel = path.relative_to(SRC).as_posix()
        if any(fnmatch.fnmatch(rel, pat) for pat in task_specific):
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            code = line.split("#", 1)[0]
            if any(q in code for q in ('"door"', "'door'", '"arm"', "'arm'")):
                hits.append(f"{rel}:{n}: {line.strip()}")
    assert not hits, "\n".join(hits)
