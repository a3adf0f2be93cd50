"""The HTML report renders in a real browser (headless Chromium) and shows what it should."""

import shutil
import subprocess

import numpy as np
import pytest

from realgap.gap.compare import compare
from realgap.gap.diagnose import diagnose
from realgap.gap.reality import Reality, reality_spec
from realgap.gap.report import render
from realgap.spec import plain_spec, with_values

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--no-first-run", "--disable-sync"]


@pytest.fixture(scope="module")
def page(tmp_path_factory, demo_a):
    assert CHROMIUM, "headless Chromium is needed (Debian package 'chromium'; .ci/run installs it)"
    m = Reality(with_values(reality_spec("plain"), ["hinge_spring.stiffness=1.5"]), seed=3).measure(demo_a, n_trials=3)
    spec = plain_spec("door")
    revs = [{"rmse": 0.8}, {"rmse": 0.3}, {"rmse": 0.05}]
    root = tmp_path_factory.mktemp("report")
    path = root / "report.html"
    path.write_text(render(spec, m, compare(spec, m), diagnose(spec, m, top=1), revs, "hidden spring"))
    return path, root


def _chromium(root, *args):
    return subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={root / 'profile'}", *args],
                          capture_output=True, text=True, timeout=120)


def test_report_dom_shows_verdict_segments_and_figures(page):
    path, root = page
    dom = _chromium(root, "--dump-dom", path.as_uri()).stdout
    assert "id=\"verdict\"" in dom and "explained" in dom
    assert "hinge_spring" in dom
    assert dom.count("<li>") == 3 and "door angle" in dom
    for fig in ("overlay", "heatmap", "ranking", "revisions"):
        assert f'id="{fig}"' in dom, fig


def test_report_screenshot_is_drawn(page):
    path, root = page
    shot = root / "shot.png"
    _chromium(root, f"--screenshot={shot}", "--window-size=1000,2600", path.as_uri())
    import matplotlib.image as mpimg

    img = mpimg.imread(shot)[..., :3]
    assert img.shape[0] >= 2000
    # figures below the fold are painted: many non-white pixels, in colour, in the lower half
    lower = img[img.shape[0] // 2:]
    assert (lower.mean(axis=-1) < 0.9).mean() > 0.02
    assert np.abs(lower[..., 0] - lower[..., 2]).max() > 0.3  # red/blue of the heat-map or lines
