"""The 3D view (cosim.view) in a real browser: headless Chromium with SwiftShader's WebGL,
driven through the DevTools protocol (browser.py). The page examples/paper.lua writes
loads from disk with no console error and no request but its own file:// URL; the arm is
drawn where the page's camera projects the recorded tip, at t = 0 and at the end, and
nothing else on screen moves; the slider, the trial menu and the deflection factor change
the drawing; a 40,000-row recording is decimated to at most 2,000 frames and its opening
time is printed. The animated GIF of the same example is checked frame by frame. Run by
`cargo xtask test`."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import browser

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("COSIM_FMU_DIR", ROOT / "target" / "fmu"))
COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
W, H = 800, 600


def cosim(*args, cwd=ROOT):
    run = subprocess.run([COSIM, *args], cwd=cwd, capture_output=True, text=True, timeout=900,
                         env={**os.environ, "COSIM_FMU_DIR": str(FMU_DIR)})
    assert run.returncode == 0, run.stdout + run.stderr
    return run


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    """examples/paper.lua, 2 trials of 0.5 s: its arm.html and arm.gif."""
    out = tmp_path_factory.mktemp("paper")
    cosim("--output", str(out), "examples/paper.lua", "2", "0.5")
    return out


@pytest.fixture(scope="module")
def chromium():
    b = browser.Browser()
    yield b
    b.close()


@pytest.fixture()
def page(chromium, paper):
    p = chromium.open(paper / "arm.html", W, H)
    yield p
    p.socket.close()


def project(page, point):
    """The page camera's pixel for a point (three.js matrices are column-major)."""
    m = page.evaluate("(() => { const c = cosimView.camera; c.updateMatrixWorld();"
                      " return [c.projectionMatrix.elements, c.matrixWorldInverse.elements]; })()")
    projection, view = (np.array(e).reshape(4, 4).T for e in m)
    clip = projection @ view @ np.array([*point, 1.0])
    ndc = clip[:3] / clip[3]
    return (ndc[0] + 1) / 2 * W, (1 - ndc[1]) / 2 * H


def shown_points(page, frame):
    """The shown trial's chain at a frame, as recorded (deflection ×1)."""
    return page.evaluate(f"(() => {{ const t = cosimView.data.trials[cosimView.state.trial], P = cosimView.data.points;"
                         f" return Array.from({{length: P}}, (_, k) => t.points.slice(3 * (P * {frame} + k),"
                         f" 3 * (P * {frame} + k) + 3)); }})()")


def arm_coloured(image, x, y, reach=4):
    """Pixels of the shown arm's colour (0xd1495b, shaded) within `reach` of (x, y)."""
    a = np.asarray(image).astype(int)
    x0, y0 = int(round(x)), int(round(y))
    patch = a[max(0, y0 - reach):y0 + reach + 1, max(0, x0 - reach):x0 + reach + 1]
    r, g, b = patch[..., 0], patch[..., 1], patch[..., 2]
    return int(np.sum((r > 120) & (r - g > 60) & (r - b > 40)))


def only_the_shown_arm(page):
    page.evaluate("(() => { cosimView.setGhost(-1); document.getElementById('target').checked = false;"
                  " cosimView.setExaggeration(1); })()")


def test_the_page_loads_offline_with_no_error_and_no_request_but_itself(page):
    assert page.requests() == [page.url]
    assert page.errors() == []
    assert page.evaluate("!!cosimView.renderer.getContext()"), "WebGL context"
    # The page opened on the last trial with the first ghosted, the target shown.
    state = page.evaluate("cosimView.state")
    assert (state["trial"], state["ghost"]) == (1, 0)
    readout = page.evaluate("document.getElementById('readout').textContent")
    assert "trial 2" in readout and "tip deflection" in readout and "deflection ×5 (1 = true scale)" in readout


def test_the_arm_is_drawn_where_the_camera_projects_the_recorded_tip(page):
    only_the_shown_arm(page)
    frames = page.evaluate("cosimView.data.trials[cosimView.state.trial].time.length")
    shots, tips, chains = [], [], []
    for frame in (0, frames - 1):
        page.evaluate(f"cosimView.setFrame({frame})")
        shots.append(page.screenshot())
        chain = shown_points(page, frame)
        chains.append([project(page, p) for p in chain])
        tips.append(chains[-1][-1])
    assert np.hypot(tips[0][0] - tips[1][0], tips[0][1] - tips[1][1]) > 20, "the tip moved on screen"
    for shot, tip in zip(shots, tips):
        assert arm_coloured(shot, *tip) >= 5, tip
    # Far from both poses (and from the base axis and the text), the two shots are equal.
    a, b = (np.asarray(s).astype(int) for s in shots)
    ys, xs = np.mgrid[0:H, 0:W]
    near = np.zeros((H, W), bool)
    for chain in chains + [[project(page, (0, 0, z)) for z in np.linspace(-0.3, 0, 8)]]:
        for (x0, y0), (x1, y1) in zip(chain, chain[1:]):
            for s in np.linspace(0, 1, 30):
                near |= np.hypot(xs - (x0 + s * (x1 - x0)), ys - (y0 + s * (y1 - y0))) < 40
    text = (ys < 110) & (xs < 400) | (ys > H - 70)
    far = ~near & ~text
    assert far.sum() > 0.5 * W * H
    assert np.array_equal(a[far], b[far]), "something other than the arm changed"
    assert not np.array_equal(a[near], b[near]), "the arm moved"


def test_the_slider_moves_the_arm(page):
    only_the_shown_arm(page)
    before = page.screenshot()
    page.evaluate("(() => { const s = document.getElementById('time'); s.value = String(Math.floor(s.max / 2));"
                  " s.dispatchEvent(new Event('input')); })()")
    middle = page.evaluate("Math.floor(Number(document.getElementById('time').max) / 2)")
    assert page.evaluate("cosimView.state.frame") == middle
    after = page.screenshot()
    assert not np.array_equal(np.asarray(before), np.asarray(after))
    tip = project(page, shown_points(page, middle)[-1])
    assert arm_coloured(after, *tip) >= 5
    assert page.evaluate("document.getElementById('readout').textContent").startswith("t = 0.2500 s")


def test_switching_trials_changes_the_drawing(page):
    only_the_shown_arm(page)
    page.evaluate("cosimView.setFrame(Math.floor(cosimView.data.trials[1].time.length / 2))")
    last = page.screenshot()
    page.evaluate("(() => { const s = document.getElementById('trial'); s.value = '0';"
                  " s.dispatchEvent(new Event('change')); })()")
    assert page.evaluate("cosimView.state.trial") == 0
    first = page.screenshot()
    assert not np.array_equal(np.asarray(last), np.asarray(first))
    assert "trial 1" in page.evaluate("document.getElementById('readout').textContent")


def test_the_deflection_factor_scales_the_bending_and_is_shown(page):
    only_the_shown_arm(page)
    page.evaluate("cosimView.setFrame(Math.floor(cosimView.data.trials[1].time.length / 2))")
    true_scale = page.screenshot()
    page.evaluate("(() => { const e = document.getElementById('exaggeration'); e.value = '40';"
                  " e.dispatchEvent(new Event('change')); })()")
    assert "deflection ×40 (1 = true scale)" in page.evaluate("document.getElementById('readout').textContent")
    assert not np.array_equal(np.asarray(true_scale), np.asarray(page.screenshot()))


def test_a_long_recording_opens_decimated_to_at_most_2000_frames(chromium, tmp_path):
    script = tmp_path / "long.lua"
    script.write_text(f"""
package.path = "{ROOT}/examples/lib/?.lua;" .. package.path
local M = require("manipulator")
local sys = M.closed_loop{{ T = 10, learning = false, decimation = 1, stations = true }}
local trial = sys:run()
assert(#trial:column("time") == 40001)
cosim.view(M.arm_view("long.html", {{ trial }}, "40,000 rows", 1))
""")
    cosim("--output", str(tmp_path), str(script))
    page = chromium.open(tmp_path / "long.html", W, H)
    try:
        print(f"\n40,001-row recording: page file {(tmp_path / 'long.html').stat().st_size / 1e6:.1f} MB, "
              f"opened (load event) in {page.load_seconds:.2f} s")
        assert page.errors() == []
        frames = page.evaluate("cosimView.data.trials[0].time.length")
        assert frames <= 2000 and frames >= 1900
        assert page.evaluate("cosimView.data.trials[0].time.at(-1)") == 10
        assert "frames: every 21st of 40001 rows (1906 shown)" in \
            page.evaluate("document.getElementById('readout').textContent")
    finally:
        page.socket.close()


def test_the_animation_has_frames_that_differ_only_where_the_arm_is(paper):
    gif = Image.open(paper / "arm.gif")
    assert gif.n_frames >= 20
    frames = []
    for k in range(gif.n_frames):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("RGB")).astype(int))
    changed = np.zeros(frames[0].shape[:2], bool)
    for a, b in zip(frames, frames[1:]):
        changed |= np.any(a != b, axis=2)
    assert changed.any(), "the arm moves"
    # Every change lies within the region the arm's colours cover in some frame.
    arm = np.zeros_like(changed)
    for f in frames:
        r, g, b = f[..., 0], f[..., 1], f[..., 2]
        background = (abs(r - 0xf5) < 12) & (abs(g - 0xf5) < 12) & (abs(b - 0xf2) < 12)
        grid = (abs(r - g) < 12) & (abs(g - b) < 12)
        arm |= ~background & ~grid
    ys, xs = np.nonzero(arm)
    box = np.zeros_like(arm)
    box[ys.min() - 3:ys.max() + 4, xs.min() - 3:xs.max() + 4] = True
    assert not (changed & ~box).any(), "a change outside the arm's region"
    assert box.mean() < 0.6, "the arm's region is not the whole image"


def test_the_animation_is_the_same_bytes_when_made_again(paper, tmp_path):
    cosim("--output", str(tmp_path), "examples/paper.lua", "2", "0.5")
    assert (tmp_path / "arm.gif").read_bytes() == (paper / "arm.gif").read_bytes()


def test_the_readmes_animation_is_a_small_gif_of_many_frames():
    """docs/arm.gif, which `cargo xtask paper` writes: the paper's trial 1 and trial 15."""
    path = ROOT / "docs" / "arm.gif"
    assert path.stat().st_size < 2e6
    gif = Image.open(path)
    assert gif.format == "GIF" and gif.n_frames >= 20
    assert "docs/arm.gif" in (ROOT / "README.md").read_text()
