"use strict";
// The 3D view of recorded trials: a chain of points per frame drawn as links and
// joints, one trial shown, another ghosted under it, a still target pose. Everything
// it draws is in the page's data; it asks for nothing else.
(function () {
  const data = JSON.parse(document.getElementById("view-data").textContent);
  const P = data.chainLength;
  const look = data.look, COLORS = look.colors;

  // Extent of everything drawn, for the camera and the floor.
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const grow = (xs) => { for (let i = 0; i < xs.length; i++) { const a = i % 3; lo[a] = Math.min(lo[a], xs[i]); hi[a] = Math.max(hi[a], xs[i]); } };
  data.trials.forEach((t) => grow(t.points));
  if (data.target) grow(data.target.points);
  grow([0, 0, 0]);
  const size = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.1);
  const center = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  const floor = Math.min(lo[2], 0) - look.floor * size;

  const container = document.getElementById("view");
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(COLORS.background);
  const camera = new THREE.PerspectiveCamera(40, 1, size / 1000, size * 100);
  camera.up.set(0, 0, 1);
  const eye = new THREE.Vector3(...look.eye);
  camera.position.copy(center).addScaledVector(eye, size);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();
  scene.add(new THREE.AmbientLight(0xffffff, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(1, -1.5, 2);
  scene.add(sun);

  // The floor, and the fixed vertical axis x = y = 0 up to the origin if asked for.
  const grid = new THREE.GridHelper(3 * size, 12, 0xc8c8c8, 0xe0e0e0);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(center.x, center.y, floor);
  scene.add(grid);
  const radius = 0.012 * size;
  const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 16);
  const unitSphere = new THREE.SphereGeometry(1, 16, 12);
  if (data.axis) {
    const axis = new THREE.Mesh(unitCylinder, new THREE.MeshLambertMaterial({ color: COLORS.fixed }));
    axis.rotation.x = Math.PI / 2;
    axis.scale.set(2.2 * radius, -floor, 2.2 * radius);
    axis.position.set(0, 0, floor / 2);
    scene.add(axis);
  }

  // An arm: P - 1 links and P joints, placed from a frame's points; the joints of a
  // bending segment's inner stations are as thick as its links, so it reads as one beam
  // (the GIF draws the same joints).
  const Y = new THREE.Vector3(0, 1, 0);
  const inner = new Set(data.deflection ? data.deflection.stations.slice(0, -1) : []);
  function arm(color, opacity) {
    const material = new THREE.MeshLambertMaterial({ color, transparent: opacity < 1, opacity, depthWrite: opacity >= 1 });
    const group = new THREE.Group();
    const links = [], joints = [];
    for (let k = 0; k < P; k++) {
      const joint = new THREE.Mesh(unitSphere, material);
      joint.scale.setScalar((inner.has(k) ? 1 : 1.6) * radius);
      joints.push(joint);
      group.add(joint);
      if (k > 0) { const link = new THREE.Mesh(unitCylinder, material); links.push(link); group.add(link); }
    }
    scene.add(group);
    const a = new THREE.Vector3(), b = new THREE.Vector3(), d = new THREE.Vector3();
    return {
      group,
      place(points) {
        for (let k = 0; k < P; k++) {
          joints[k].position.set(points[3 * k], points[3 * k + 1], points[3 * k + 2]);
          if (k === 0) continue;
          a.set(points[3 * k - 3], points[3 * k - 2], points[3 * k - 1]);
          b.set(points[3 * k], points[3 * k + 1], points[3 * k + 2]);
          d.subVectors(b, a);
          const length = d.length();
          const link = links[k - 1];
          link.position.addVectors(a, b).multiplyScalar(0.5);
          if (length > 0) link.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
          link.scale.set(radius, Math.max(length, 1e-9), radius);
        }
      },
    };
  }

  // A frame's points with the deflection scaled by `factor`: each station moves by
  // (factor − 1) times its bending offset w·n, which the master worked out (as the
  // GIF's Frames::exaggerated does).
  function framePoints(trial, i, factor) {
    const points = trial.points.slice(3 * P * i, 3 * P * (i + 1));
    const def = data.deflection;
    if (!def || factor === 1) return points;
    const S = def.stations.length;
    for (let k = 0; k < S; k++) {
      const j = def.stations[k];
      for (let a = 0; a < 3; a++) points[3 * j + a] += (factor - 1) * trial.bending[3 * (S * i + k) + a];
    }
    return points;
  }

  const shown = arm(COLORS.shown, 1);
  const ghost = arm(COLORS.ghost, 0.35);
  const target = arm(COLORS.target, 0.3);
  if (data.target) target.place(data.target.points); else target.group.visible = false;

  const $ = (id) => document.getElementById(id);
  const slider = $("time"), trialSelect = $("trial"), ghostSelect = $("ghost");
  const exaggerationInput = $("exaggeration"), targetBox = $("target"), playButton = $("play"), speedSelect = $("speed");
  ghostSelect.add(new Option("none", "-1"));
  data.trials.forEach((t, k) => { trialSelect.add(new Option(t.label, String(k))); ghostSelect.add(new Option(t.label, String(k))); });
  const state = { trial: data.trials.length - 1, ghost: data.trials.length > 1 ? 0 : -1, frame: 0, time: 0,
    exaggeration: data.exaggeration, playing: false };
  trialSelect.value = String(state.trial);
  ghostSelect.value = String(state.ghost);
  if (!data.target) { targetBox.checked = false; targetBox.disabled = true; }

  function showLegend() {
    const entries = [[data.trials[state.trial].label, COLORS.shown]];
    if (state.ghost >= 0) entries.push([data.trials[state.ghost].label + " (ghost)", COLORS.ghost]);
    if (data.target && targetBox.checked) entries.push([data.target.label, COLORS.target]);
    const legend = $("legend");
    legend.replaceChildren();
    for (const [name, c] of entries) {
      const swatch = document.createElement("span");
      swatch.style.background = "#" + c.toString(16).padStart(6, "0");
      legend.append(swatch, name);
    }
  }

  // The frame of `trial` nearest to time t, the earlier on a tie (Frames::nearest).
  function frameAt(trial, t) {
    const time = trial.time;
    let a = 0, b = time.length - 1;
    while (b - a > 1) { const m = (a + b) >> 1; if (time[m] < t) a = m; else b = m; }
    if (time[a] >= t) return a;
    return Math.abs(time[b] - t) < Math.abs(t - time[a]) ? b : a;
  }

  function render() { renderer.render(scene, camera); }

  function update() {
    const trial = data.trials[state.trial];
    const t = trial.time[state.frame];
    shown.place(framePoints(trial, state.frame, state.exaggeration));
    ghost.group.visible = state.ghost >= 0;
    if (state.ghost >= 0) {
      const other = data.trials[state.ghost];
      ghost.place(framePoints(other, frameAt(other, t), state.exaggeration));
    }
    target.group.visible = !!data.target && targetBox.checked;
    const lines = [`t = ${t.toFixed(4)} s   ${trial.label}`];
    if (data.deflection) {
      lines[0] += `   tip deflection ${(1000 * trial.tip[state.frame]).toFixed(3)} mm`;
      lines.push(`deflection ×${state.exaggeration} (1 = true scale)`);
    }
    lines.push(trial.time.length < trial.rows ? `frames: ${trial.time.length} of ${trial.rows} rows, evenly spaced`
      : `frames: all ${trial.rows} rows`);
    $("readout").textContent = lines.join("\n");
    exaggerationInput.value = String(state.exaggeration);
    slider.value = String(state.frame);
    showLegend();
    render();
  }

  function setTrial(k) {
    const t = data.trials[state.trial].time[state.frame];
    state.trial = k;
    trialSelect.value = String(k);
    slider.max = String(data.trials[k].time.length - 1);
    state.frame = frameAt(data.trials[k], t);
    state.time = data.trials[k].time[state.frame];
    update();
  }
  function setGhost(k) { state.ghost = k; ghostSelect.value = String(k); update(); }
  function setFrame(i) {
    const trial = data.trials[state.trial];
    state.frame = Math.max(0, Math.min(i, trial.time.length - 1));
    state.time = trial.time[state.frame];
    update();
  }
  // A factor that is not a number >= 0 (or an empty field) leaves the one shown.
  function setExaggeration(x) { if (Number.isFinite(x) && x >= 0) state.exaggeration = x; update(); }

  slider.addEventListener("input", () => setFrame(Number(slider.value)));
  trialSelect.addEventListener("change", () => setTrial(Number(trialSelect.value)));
  ghostSelect.addEventListener("change", () => setGhost(Number(ghostSelect.value)));
  targetBox.addEventListener("change", update);
  exaggerationInput.addEventListener("change", () =>
    setExaggeration(exaggerationInput.value.trim() === "" ? NaN : Number(exaggerationInput.value)));
  controls.addEventListener("change", render);

  // Play: the time runs continuously at `speed` × wall time from where the slider is,
  // and the frame shown is the one nearest it (so slow speeds move, and at their pace).
  let last = null;
  function tick(now) {
    if (!state.playing) return;
    const trial = data.trials[state.trial];
    if (last !== null) {
      const end = trial.time[trial.time.length - 1];
      state.time += (now - last) / 1000 * Number(speedSelect.value);
      if (state.time > end) state.time = trial.time[0];
      state.frame = frameAt(trial, state.time);
      update();
    }
    last = now;
    requestAnimationFrame(tick);
  }
  playButton.addEventListener("click", () => {
    state.playing = !state.playing;
    playButton.textContent = state.playing ? "pause" : "play";
    last = null;
    if (state.playing) requestAnimationFrame(tick);
  });

  function resize() {
    const w = container.clientWidth, h = container.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }
  window.addEventListener("resize", resize);

  window.cosimView = { camera, controls, renderer, scene, data, state, setFrame, setTrial, setGhost, setExaggeration, render };
  slider.max = String(data.trials[state.trial].time.length - 1);
  resize();
  update();
})();
