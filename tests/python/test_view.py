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
    assert p.errors() == [], "no error after the test's interactions either"
    chromium.close_page(p)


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
    return page.evaluate(f"(() => {{ const t = cosimView.data.trials[cosimView.state.trial], P = cosimView.data.chainLength;"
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
    assert arm_coloured(shots[1], *tips[0]) == 0 and arm_coloured(shots[0], *tips[1]) == 0, "each tip only once"
    # Far from both poses (and from the base axis and the text), the two shots are equal.
    a, b = (np.asarray(s).astype(int) for s in shots)
    ys, xs = np.mgrid[0:H, 0:W]
    near = np.zeros((H, W), bool)
    for chain in chains + [[project(page, (0, 0, z)) for z in np.linspace(-0.3, 0, 8)]]:
        for (x0, y0), (x1, y1) in zip(chain, chain[1:]):
            for s in np.linspace(0, 1, 30):
                near |= np.hypot(xs - (x0 + s * (x1 - x0)), ys - (y0 + s * (y1 - y0))) < 16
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
    """At ×40 the tip is drawn at the recorded tip plus 39 times its bending offset."""
    only_the_shown_arm(page)
    frame = page.evaluate("(() => { const t = cosimView.data.trials[1];"
                          " let best = 0; for (let i = 0; i < t.tip.length; i++)"
                          " if (Math.abs(t.tip[i]) > Math.abs(t.tip[best])) best = i; return best; })()")
    page.evaluate(f"cosimView.setFrame({frame})")
    recorded = np.array(shown_points(page, frame)[-1])
    offset = np.array(page.evaluate(f"(() => {{ const t = cosimView.data.trials[1], S = cosimView.data.deflection"
                                    f".stations.length; return t.bending.slice(3 * (S * {frame} + S - 1),"
                                    f" 3 * (S * {frame} + S)); }})()"))
    page.evaluate("(() => { const e = document.getElementById('exaggeration'); e.value = '40';"
                  " e.dispatchEvent(new Event('change')); })()")
    assert "deflection ×40 (1 = true scale)" in page.evaluate("document.getElementById('readout').textContent")
    shot = page.screenshot()
    at_true, at_40 = project(page, recorded), project(page, recorded + 39 * offset)
    assert np.hypot(at_true[0] - at_40[0], at_true[1] - at_40[1]) > 15, "the factor moves the tip on screen"
    assert arm_coloured(shot, *at_40) >= 5 and arm_coloured(shot, *at_true) == 0
    # An empty or negative factor leaves the one shown.
    page.evaluate("(() => { const e = document.getElementById('exaggeration'); e.value = '';"
                  " e.dispatchEvent(new Event('change')); })()")
    assert page.evaluate("cosimView.state.exaggeration") == 40
    assert page.evaluate("document.getElementById('exaggeration').value") == "40"


def test_a_long_recording_opens_decimated_to_at_most_2000_frames(chromium, tmp_path):
    """A 40,001-row trial beside an 801-row one: the first decimated to 2,000 frames, the
    second whole; switching trials keeps the time."""
    script = tmp_path / "long.lua"
    script.write_text(f"""
package.path = "{ROOT}/examples/lib/?.lua;" .. package.path
local M = require("manipulator")
local long = M.closed_loop{{ T = 10, learning = false, decimation = 1, stations = true }}:run()
local short = M.closed_loop{{ T = 0.2, learning = false, decimation = 1, stations = true }}:run()
assert(#long:column("time") == 40001 and #short:column("time") == 801)
cosim.view(M.arm_view("long.html", {{ {{ trial = short, label = "short" }}, {{ trial = long, label = "long" }} }},
  "40,000 rows", 1))
""")
    cosim("--output", str(tmp_path), str(script))
    page = chromium.open(tmp_path / "long.html", W, H)
    try:
        print(f"\n40,001-row recording (and an 801-row one): page file "
              f"{(tmp_path / 'long.html').stat().st_size / 1e6:.1f} MB, opened (load event) in {page.load_seconds:.2f} s")
        assert page.requests() == [page.url]
        lengths = page.evaluate("cosimView.data.trials.map(t => t.time.length)")
        assert lengths == [801, 2000]
        assert page.evaluate("cosimView.data.trials[1].time.at(-1)") == 10
        readout = lambda: page.evaluate("document.getElementById('readout').textContent")
        assert "frames: 2000 of 40001 rows, evenly spaced" in readout()
        page.evaluate("cosimView.setFrame(20)")
        t = page.evaluate("cosimView.data.trials[1].time[20]")
        page.evaluate("(() => { const s = document.getElementById('trial'); s.value = '0';"
                      " s.dispatchEvent(new Event('change')); })()")
        frame = page.evaluate("cosimView.state.frame")
        assert frame == round(t / 2.5e-4)
        assert page.evaluate("document.getElementById('time').max") == "800"
        assert readout().startswith(f"t = {t:.4f} s   short") and "frames: all 801 rows" in readout()
        assert page.errors() == []
    finally:
        chromium.close_page(page)


def test_the_animation_has_frames_that_differ_only_where_the_arm_is(paper):
    """Each pixel that changes between two frames lies within 3 pixels of the moving
    arms (the shown trial's reds, its joints' dark red included, the ghost's blue) in
    one of the two."""
    gif = Image.open(paper / "arm.gif")
    assert gif.n_frames >= 20
    frames = []
    for k in range(gif.n_frames):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("RGB")).astype(int))

    def moving_arms(f):
        r, g, b = f[..., 0], f[..., 1], f[..., 2]
        red = (r - g > 25) & (r - b > 15)
        blue = (b > 120) & (b - r > 40) & (g - r > 10) & (b - g > 0)
        arms = red | blue
        near = arms.copy()
        for dy in range(-3, 4):
            for dx in range(-3, 4):
                near |= np.roll(np.roll(arms, dy, axis=0), dx, axis=1)
        return near, red

    moved = 0
    for a, b in zip(frames, frames[1:]):
        changed = np.any(a != b, axis=2)
        moved += changed.sum()
        (near_a, _), (near_b, _) = moving_arms(a), moving_arms(b)
        assert not (changed & ~near_a & ~near_b).any(), "a change away from the arms"
    assert moved > 1000, "the arms move"
    assert moving_arms(frames[0])[1].sum() > 100 and moving_arms(frames[-1])[1].sum() > 100, "the shown trial is drawn"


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
