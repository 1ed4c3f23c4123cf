// hybridnav replay: one episode's scene, controls and linked plots, drawn on canvases.
// No network: the data comes from a <script type="application/json"> element of the page.
"use strict";

function hnReplay(root, data) {
  // A new replay in the same root retires the old one: its listeners and its animation.
  if (root.hnRetire) root.hnRetire();
  const life = new AbortController();
  const on = { signal: life.signal };
  root.hnRetire = () => { life.abort(); state.playing = false; state.generation++; };
  const n = data.x.length;
  const state = { frame: 0, playing: false, speed: 1, zoom: 1, pan: [0, 0], last: null, generation: 0 };
  const el = (tag, attrs, parent) => {
    const e = document.createElement(tag);
    Object.entries(attrs || {}).forEach(([k, v]) => (k === "text" ? (e.textContent = v) : e.setAttribute(k, v)));
    if (parent) parent.appendChild(e);
    return e;
  };
  root.innerHTML = "";
  const header = el("div", { class: "hn-header" }, root);
  el("span", { class: "hn-title", text: data.title }, header);
  el("span", { class: "hn-badge hn-" + data.outcome, text: data.outcome }, header);
  el("span", { class: "hn-badge hn-" + data.verdict, text: "verdict " + data.verdict }, header);
  const minLink = el("a", { href: "#", class: "hn-min", id: "hn-min-clearance" }, header);
  minLink.textContent = data.min_clearance === null
    ? "no obstacles"
    : `min clearance ${(1000 * data.min_clearance).toFixed(2)} mm at ${data.min_clearance_time.toFixed(2)} s`;
  const scene = el("canvas", { class: "hn-scene", width: 640, height: 520, id: "hn-scene" }, root);
  const bar = el("div", { class: "hn-controls" }, root);
  const back = el("button", { id: "hn-back", title: "step back (←)", text: "◀︎" }, bar);
  const play = el("button", { id: "hn-play", title: "play / pause (space)", text: "▶︎" }, bar);
  const fwd = el("button", { id: "hn-forward", title: "step forward (→)", text: "▶︎|" }, bar);
  const speed = el("select", { id: "hn-speed", title: "speed (+ / −)" }, bar);
  const speeds = [0.25, 0.5, 1, 2, 4, 8, 16];
  speeds.forEach((s) => el("option", { value: s, text: s + "×" }, speed));
  speed.value = "1";
  const slider = el("input", { id: "hn-slider", type: "range", min: 0, max: n - 1, value: 0, step: 1 }, bar);
  const clock = el("span", { id: "hn-clock", class: "hn-clock" }, bar);
  el("span", { class: "hn-help", text: "space play · ←/→ step · +/− speed · drag to pan · wheel to zoom · click a plot to seek" }, bar);
  const plots = [
    { label: "clearance [mm]", series: [{ v: data.clr, k: 1000, c: "#1565c0" }], lines: [[0, "#c62828"], [1000 * data.delta, "#ef6c00"]] },
    { label: "tracking error [mm]", series: [{ v: data.xe, k: 1000, c: "#6a1b9a" }, { v: data.ye, k: 1000, c: "#2e7d32" }], lines: [[0, "#999"]] },
    { label: "wheel speed [m/s]", series: [{ v: data.vr, k: 1, c: "#d81b60" }, { v: data.vl, k: 1, c: "#00897b" }], lines: [[0, "#999"]] },
  ].map((p, i) => {
    const wrap = el("div", { class: "hn-plot" }, root);
    el("div", { class: "hn-plot-label", text: p.label }, wrap);
    p.canvas = el("canvas", { width: 640, height: 110, id: "hn-plot-" + i }, wrap);
    return p;
  });

  // World box and transform.
  let lo = [Math.min(data.start[0], data.target[0]), Math.min(data.start[1], data.target[1])];
  let hi = [Math.max(data.start[0], data.target[0]), Math.max(data.start[1], data.target[1])];
  const grow = (x, y, r) => { lo = [Math.min(lo[0], x - r), Math.min(lo[1], y - r)]; hi = [Math.max(hi[0], x + r), Math.max(hi[1], y + r)]; };
  for (let i = 0; i < n; i++) grow(data.x[i], data.y[i], data.rr);
  data.obstacles.forEach((o) => grow(o[0], o[1], o[3]));
  const span = Math.max(hi[0] - lo[0], hi[1] - lo[1], 1e-3) * 1.08;
  const mid = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2];
  const scale = () => (Math.min(scene.width, scene.height) / span) * state.zoom;
  const toPx = (x, y) => [scene.width / 2 + (x - mid[0]) * scale() + state.pan[0], scene.height / 2 - (y - mid[1]) * scale() + state.pan[1]];

  function drawScene() {
    const g = scene.getContext("2d");
    const s = scale();
    g.fillStyle = "#fff";
    g.fillRect(0, 0, scene.width, scene.height);
    const f = state.frame;
    const active = data.obs[f];
    data.obstacles.forEach((o, i) => {
      const [px, py] = toPx(o[0], o[1]);
      g.beginPath();
      g.arc(px, py, o[3] * s, 0, 2 * Math.PI);
      g.strokeStyle = i === active ? "#ef6c00" : "rgba(200,60,60,0.6)";
      g.lineWidth = i === active ? 3 : 1;
      g.stroke();
      g.beginPath();
      g.arc(px, py, o[2] * s, 0, 2 * Math.PI);
      g.fillStyle = i === active ? "#8d4b00" : "#5a5a5a";
      g.fill();
    });
    if (data.plan) {
      g.setLineDash([6, 4]);
      g.strokeStyle = "#14963c";
      g.lineWidth = 1.5;
      g.beginPath();
      data.plan.forEach((p, i) => { const [px, py] = toPx(p[0], p[1]); i ? g.lineTo(px, py) : g.moveTo(px, py); });
      g.stroke();
      g.setLineDash([]);
    }
    // The path so far, coloured by mode.
    g.lineWidth = 2;
    for (let i = 1; i <= f; i++) {
      if (i === 1 || data.mode[i] !== data.mode[i - 1]) {
        if (i > 1) g.stroke();
        g.beginPath();
        g.strokeStyle = data.mode[i] ? "#f08c00" : "#1e5adc";
        const [px, py] = toPx(data.x[i - 1], data.y[i - 1]);
        g.moveTo(px, py);
      }
      const [px, py] = toPx(data.x[i], data.y[i]);
      g.lineTo(px, py);
    }
    if (f > 0) g.stroke();
    const [sx, sy] = toPx(data.start[0], data.start[1]);
    g.fillStyle = "#2e7d32";
    g.beginPath(); g.arc(sx, sy, 5, 0, 2 * Math.PI); g.fill();
    const [tx, ty] = toPx(data.target[0], data.target[1]);
    g.strokeStyle = "#000"; g.lineWidth = 2;
    g.beginPath(); g.moveTo(tx - 6, ty - 6); g.lineTo(tx + 6, ty + 6); g.moveTo(tx + 6, ty - 6); g.lineTo(tx - 6, ty + 6); g.stroke();
    // The limit cycle being tracked, with its direction.
    if (active >= 0) {
      const o = data.obstacles[active];
      const [cx, cy] = toPx(o[0], o[1]);
      const a = Math.atan2(data.y[f] - o[1], data.x[f] - o[0]);
      const ahead = a - 0.6 * data.dir[f];
      const [ax, ay] = toPx(o[0] + o[3] * Math.cos(ahead), o[1] + o[3] * Math.sin(ahead));
      g.fillStyle = "#ef6c00";
      g.beginPath(); g.arc(ax, ay, 5, 0, 2 * Math.PI); g.fill();
      g.font = "12px sans-serif";
      g.fillText(data.dir[f] > 0 ? "clockwise" : "counter-clockwise", cx + 6, cy - o[3] * s - 6);
    }
    // The robot: a magenta disc with its heading.
    const [rx, ry] = toPx(data.x[f], data.y[f]);
    g.fillStyle = "#ff00ff";
    g.beginPath(); g.arc(rx, ry, Math.max(data.rr * s, 3), 0, 2 * Math.PI); g.fill();
    g.strokeStyle = "#000"; g.lineWidth = 2;
    g.beginPath(); g.moveTo(rx, ry);
    g.lineTo(rx + Math.cos(data.h[f]) * Math.max(data.rr * s, 3) * 1.4, ry - Math.sin(data.h[f]) * Math.max(data.rr * s, 3) * 1.4);
    g.stroke();
    root.dataset.frame = f;
    root.dataset.time = (f * data.dt).toFixed(4);
    root.dataset.robotPx = rx.toFixed(1) + "," + ry.toFixed(1);
    root.dataset.robotWorld = data.x[f] + "," + data.y[f];
    const box = scene.getBoundingClientRect();
    root.dataset.sceneRect = (box.left + window.scrollX).toFixed(1) + "," + (box.top + window.scrollY).toFixed(1);
  }

  function drawPlot(p) {
    const c = p.canvas, g = c.getContext("2d");
    g.fillStyle = "#fff"; g.fillRect(0, 0, c.width, c.height);
    let vmin = Infinity, vmax = -Infinity;
    p.series.forEach((s) => s.v.forEach((v) => { if (v !== null && isFinite(v)) { vmin = Math.min(vmin, v * s.k); vmax = Math.max(vmax, v * s.k); } }));
    p.lines.forEach(([v]) => { vmin = Math.min(vmin, v); vmax = Math.max(vmax, v); });
    if (!isFinite(vmin)) { vmin = 0; vmax = 1; }
    if (vmax - vmin < 1e-12) vmax = vmin + 1;
    const X = (i) => (i / Math.max(n - 1, 1)) * (c.width - 50) + 45;
    const Y = (v) => c.height - 10 - ((v - vmin) / (vmax - vmin)) * (c.height - 20);
    g.font = "10px sans-serif"; g.fillStyle = "#555";
    g.fillText(vmax.toPrecision(3), 2, 12); g.fillText(vmin.toPrecision(3), 2, c.height - 4);
    p.lines.forEach(([v, col]) => { g.strokeStyle = col; g.lineWidth = 1; g.beginPath(); g.moveTo(45, Y(v)); g.lineTo(c.width - 5, Y(v)); g.stroke(); });
    const stride = Math.max(1, Math.floor(n / (c.width * 2)));
    p.series.forEach((s) => {
      g.strokeStyle = s.c; g.lineWidth = 1.2; g.beginPath();
      let pen = false;
      for (let i = 0; i < n; i += stride) {
        const v = s.v[i];
        if (v === null || !isFinite(v)) { pen = false; continue; }
        pen ? g.lineTo(X(i), Y(v * s.k)) : g.moveTo(X(i), Y(v * s.k));
        pen = true;
      }
      g.stroke();
    });
    g.strokeStyle = "#000"; g.beginPath(); g.moveTo(X(state.frame), 0); g.lineTo(X(state.frame), c.height); g.stroke();
    p.toFrame = (px) => Math.round(((px - 45) / (c.width - 50)) * (n - 1));
  }

  function show(frame) {
    state.frame = Math.max(0, Math.min(n - 1, frame | 0));
    slider.value = state.frame;
    clock.textContent = `t = ${(state.frame * data.dt).toFixed(2)} s / ${((n - 1) * data.dt).toFixed(2)} s`;
    drawScene();
    plots.forEach(drawPlot);
  }
  function setPlaying(playing) {
    state.playing = playing && n > 1;
    play.textContent = state.playing ? "❚❚" : "▶︎";
    state.last = null;
    state.generation++;
    const generation = state.generation;
    if (state.playing) requestAnimationFrame((t) => tick(t, generation));
  }
  function tick(now, generation) {
    if (!state.playing || generation !== state.generation) return;
    if (state.last !== null) {
      const frames = ((now - state.last) / 1000) * state.speed / data.dt;
      state.carry = (state.carry || 0) + frames;
      const whole = Math.floor(state.carry);
      state.carry -= whole;
      if (whole > 0) show(state.frame + whole);
      if (state.frame >= n - 1) return setPlaying(false);
    }
    state.last = now;
    requestAnimationFrame((t) => tick(t, generation));
  }
  const setSpeed = (s) => { state.speed = s; speed.value = String(s); };
  // The frame whose step holds an event at time t: frame i's clearance covers (i·dt, (i+1)·dt].
  const frameOf = (t) => Math.max(0, Math.ceil(t / data.dt - 1e-9) - 1);
  const stepSpeed = (d) => setSpeed(speeds[Math.max(0, Math.min(speeds.length - 1, speeds.indexOf(state.speed) + d))]);

  play.addEventListener("click", () => setPlaying(!state.playing), on);
  back.addEventListener("click", () => { setPlaying(false); show(state.frame - 1); }, on);
  fwd.addEventListener("click", () => { setPlaying(false); show(state.frame + 1); }, on);
  speed.addEventListener("change", () => setSpeed(Number(speed.value)), on);
  slider.addEventListener("input", () => show(Number(slider.value)), on);
  minLink.addEventListener("click", (e) => { e.preventDefault(); setPlaying(false); show(frameOf(data.min_clearance_time)); }, on);
  plots.forEach((p) => p.canvas.addEventListener("click", (e) => {
    const r = p.canvas.getBoundingClientRect();
    setPlaying(false);
    show(p.toFrame(((e.clientX - r.left) / r.width) * p.canvas.width));
  }, on));
  root.tabIndex = 0;
  root.addEventListener("keydown", (e) => {
    const keys = { " ": () => setPlaying(!state.playing), ArrowRight: () => show(state.frame + 1), ArrowLeft: () => show(state.frame - 1),
      "+": () => stepSpeed(1), "=": () => stepSpeed(1), "-": () => stepSpeed(-1), Home: () => show(0), End: () => show(n - 1) };
    if (keys[e.key]) { e.preventDefault(); if (e.key.startsWith("Arrow")) setPlaying(false); keys[e.key](); }
  }, on);
  let drag = null;
  scene.addEventListener("mousedown", (e) => { drag = [e.clientX, e.clientY]; }, on);
  window.addEventListener("mouseup", () => { drag = null; }, on);
  window.addEventListener("mousemove", (e) => {
    if (!drag) return;
    state.pan = [state.pan[0] + e.clientX - drag[0], state.pan[1] + e.clientY - drag[1]];
    drag = [e.clientX, e.clientY];
    drawScene();
  }, on);
  scene.addEventListener("wheel", (e) => { e.preventDefault(); state.zoom *= e.deltaY < 0 ? 1.2 : 1 / 1.2; drawScene(); }, { passive: false, signal: life.signal });

  show(0);
  return {
    show, setPlaying, setSpeed, state,
    frameOf,
    frameAt: (t) => Math.round(t / data.dt),
    controls: { play, back, fwd, speed, slider, minLink, plots: plots.map((p) => p.canvas), scene },
  };
}

// A check of the controls through real DOM events (`#selftest` in the address): each action's
// effect on the frame is written to the page for a headless browser to read back.
function hnSelfTest(replay, root) {
  const out = [];
  const frame = () => Number(root.dataset.frame);
  const c = replay.controls;
  const click = (e) => e.dispatchEvent(new MouseEvent("click", { bubbles: true, clientX: 0, clientY: 0 }));
  const f0 = frame();
  click(c.fwd); click(c.fwd); out.push(["forward", frame() === f0 + 2]);
  click(c.back); out.push(["back", frame() === f0 + 1]);
  c.slider.value = "40"; c.slider.dispatchEvent(new Event("input")); out.push(["slider", frame() === 40]);
  root.dispatchEvent(new KeyboardEvent("keydown", { key: "ArrowRight" })); out.push(["key-right", frame() === 41]);
  root.dispatchEvent(new KeyboardEvent("keydown", { key: "+" })); out.push(["key-speed", replay.state.speed === 2]);
  c.speed.value = "16"; c.speed.dispatchEvent(new Event("change")); out.push(["speed-16", replay.state.speed === 16]);
  click(c.minLink); out.push(["min-clearance-link", frame() === replay.frameOf(Number(root.dataset.minTime))]);
  const p = c.plots[0], r = p.getBoundingClientRect();
  p.dispatchEvent(new MouseEvent("click", { bubbles: true, clientX: r.left + r.width * 0.9, clientY: r.top + 10 }));
  out.push(["plot-seek", frame() > 0]);
  click(c.play); out.push(["play", replay.state.playing === true]);
  click(c.play); out.push(["pause", replay.state.playing === false]);
  const pass = out.every(([, ok]) => ok);
  root.dataset.selftest = pass ? "pass" : "fail: " + out.filter(([, ok]) => !ok).map(([k]) => k).join(",");
}

function hnStart() {
  const root = document.getElementById("hn-replay");
  const data = JSON.parse(document.getElementById("hn-data").textContent);
  root.dataset.minTime = data.min_clearance_time;
  const replay = hnReplay(root, data);
  const hash = new URLSearchParams(location.hash.slice(1));
  if (hash.has("t")) replay.show(replay.frameAt(Number(hash.get("t"))));
  if (hash.has("selftest")) hnSelfTest(replay, root);
  document.body.dataset.ready = "1";
}
