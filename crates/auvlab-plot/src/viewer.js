// auvlab 3-D view: the vehicle along the tracking study's paths, every controller at once.
// Plain JavaScript on a 2-D canvas (perspective projection, painter's algorithm); no
// library, no network. Data: the JSON in <script id="viewer-data">.
(function () {
  "use strict";
  var errorsBox = document.getElementById("js-errors");
  function report(msg) {
    if (!errorsBox) return;
    errorsBox.hidden = false;
    errorsBox.setAttribute("data-count", String((+errorsBox.getAttribute("data-count") || 0) + 1));
    errorsBox.textContent += msg + "\n";
  }
  window.addEventListener("error", function (e) { report("error: " + (e.message || e)); });
  window.addEventListener("unhandledrejection", function (e) { report("rejection: " + e.reason); });

  var canvas = document.getElementById("view3d");
  var dataEl = document.getElementById("viewer-data");
  if (!canvas || !dataEl) return;
  var data = JSON.parse(dataEl.textContent);
  var trajs = data.trajectories || [];
  if (!trajs.length) return;
  var ctx = canvas.getContext("2d");
  var el = function (id) { return document.getElementById(id); };
  var playBtn = el("play"), scrub = el("scrub"), timeOut = el("time"), frameOut = el("frame-index");
  var trajSel = el("traj"), speedSel = el("speed"), follow = el("follow"), toggles = el("toggles");
  var scaleSel = el("scale");
  function vscale() { return scaleSel ? (parseFloat(scaleSel.value) || 1) : 1; }

  var state = { traj: 0, frame: 0, pos: 0, playing: false, timer: null, visible: {} };
  var cam = { yaw: -2.2, pitch: 0.55, dist: 20, target: [0, 0, 0], pan: [0, 0, 0] };

  trajs.forEach(function (t, i) {
    var o = document.createElement("option");
    o.value = String(i);
    o.textContent = t.title || t.name;
    trajSel.appendChild(o);
  });

  // World (NED: x north, y east, z down) to view coordinates (east, north, up).
  function toView(x, y, z) { return [y, x, -z]; }

  function frames(t) { return t.t.length; }

  function bounds(t) {
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    function add(x, y, z) {
      var v = toView(x, y, z);
      for (var k = 0; k < 3; k++) { if (v[k] < lo[k]) lo[k] = v[k]; if (v[k] > hi[k]) hi[k] = v[k]; }
    }
    for (var i = 0; i < t.ref.x.length; i++) add(t.ref.x[i], t.ref.y[i], t.ref.z[i]);
    t.runs.forEach(function (r) { for (var i = 0; i < r.x.length; i++) add(r.x[i], r.y[i], r.z[i]); });
    return { lo: lo, hi: hi };
  }

  function resetView() {
    var t = trajs[state.traj], b = bounds(t);
    cam.target = [(b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2, (b.lo[2] + b.hi[2]) / 2];
    var d = Math.hypot(b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]);
    cam.dist = Math.max(4, 1.15 * d);
    cam.yaw = -2.2; cam.pitch = 0.55; cam.pan = [0, 0, 0];
  }

  function setupToggles() {
    toggles.textContent = "";
    var t = trajs[state.traj];
    t.runs.forEach(function (r) {
      if (state.visible[r.controller] === undefined) state.visible[r.controller] = true;
      var lab = document.createElement("label");
      var cb = document.createElement("input");
      cb.type = "checkbox"; cb.checked = state.visible[r.controller];
      cb.setAttribute("data-controller", r.controller);
      cb.addEventListener("change", function () { state.visible[r.controller] = cb.checked; draw(); });
      var sw = document.createElement("span");
      sw.className = "swatch"; sw.style.background = r.colour;
      lab.appendChild(cb); lab.appendChild(sw);
      var txt = r.label + (r.cost !== null && r.cost !== undefined ? " (J = " + r.cost.toFixed(2) + ")" : "") + (r.diverged ? " — left the envelope" : "");
      lab.appendChild(document.createTextNode(" " + txt));
      toggles.appendChild(lab);
    });
  }

  function selectTraj(i) {
    state.traj = i; state.frame = 0; state.pos = 0;
    scrub.max = String(frames(trajs[i]) - 1);
    setupToggles(); resetView(); setFrame(0);
  }

  // Camera basis.
  function basis() {
    var cp = Math.cos(cam.pitch), sp = Math.sin(cam.pitch), cy = Math.cos(cam.yaw), sy = Math.sin(cam.yaw);
    var tgt = [cam.target[0] + cam.pan[0], cam.target[1] + cam.pan[1], cam.target[2] + cam.pan[2]];
    if (follow.checked) {
      var t = trajs[state.traj], r = firstVisible(t);
      if (r) { var k = Math.min(state.frame, r.x.length - 1); tgt = toView(r.x[k], r.y[k], r.z[k]); }
    }
    var eye = [tgt[0] + cam.dist * cp * cy, tgt[1] + cam.dist * cp * sy, tgt[2] + cam.dist * sp];
    var f = norm(sub(tgt, eye));
    var rgt = norm(cross(f, [0, 0, 1]));
    var up = cross(rgt, f);
    return { eye: eye, f: f, r: rgt, u: up };
  }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function norm(a) { var l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; }

  var B = null, W = 0, H = 0, focal = 1;
  function project(v) {
    var d = sub(v, B.eye);
    var z = dot(d, B.f);
    if (z < 0.05) return null;
    return [W / 2 + focal * dot(d, B.r) / z, H / 2 - focal * dot(d, B.u) / z, z];
  }

  function firstVisible(t) {
    for (var i = 0; i < t.runs.length; i++) if (state.visible[t.runs[i].controller]) return t.runs[i];
    return null;
  }

  // The vehicle: a body of revolution (Myring-like profile) and four tail fins, body frame
  // x forward, y starboard, z down (metres).
  var L = (data.vehicle && data.vehicle.length) || 1.6, R = ((data.vehicle && data.vehicle.diameter) || 0.19) / 2;
  var stations = [], ring = 10;
  (function () {
    var xs = [0, 0.04, 0.1, 0.2, 0.35, 0.65, 0.8, 0.9, 0.97, 1.0];
    xs.forEach(function (s) {
      var rad;
      if (s < 0.2) rad = R * Math.sqrt(Math.max(0, 1 - Math.pow((0.2 - s) / 0.2, 2)));
      else if (s < 0.7) rad = R;
      else rad = R * (1 - 0.8 * Math.pow((s - 0.7) / 0.3, 1.6));
      stations.push([L * (0.5 - s), Math.max(rad, 0.004)]);
    });
  })();
  function rot(phi, theta, psi) {
    var cf = Math.cos(phi), sf = Math.sin(phi), ct = Math.cos(theta), st = Math.sin(theta), cs = Math.cos(psi), ss = Math.sin(psi);
    return [
      [cs * ct, -ss * cf + cs * st * sf, ss * sf + cs * cf * st],
      [ss * ct, cs * cf + sf * st * ss, -cs * sf + st * ss * cf],
      [-st, ct * sf, ct * cf]
    ];
  }
  function bodyToView(Rm, p, pos) {
    var n = Rm[0][0] * p[0] + Rm[0][1] * p[1] + Rm[0][2] * p[2];
    var e = Rm[1][0] * p[0] + Rm[1][1] * p[1] + Rm[1][2] * p[2];
    var d = Rm[2][0] * p[0] + Rm[2][1] * p[1] + Rm[2][2] * p[2];
    return toView(pos[0] + n, pos[1] + e, pos[2] + d);
  }
  function vehicleFaces(r, k, faces) {
    var Rm = rot(r.phi[k], r.theta[k], r.psi[k]), pos = [r.x[k], r.y[k], r.z[k]];
    var sc = vscale();
    Rm = Rm.map(function (row) { return row.map(function (v) { return v * sc; }); });
    var pts = stations.map(function (st) {
      var a = [];
      for (var j = 0; j < ring; j++) {
        var ang = 2 * Math.PI * j / ring;
        a.push(bodyToView(Rm, [st[0], st[1] * Math.cos(ang), st[1] * Math.sin(ang)], pos));
      }
      return a;
    });
    for (var i = 0; i + 1 < pts.length; i++) {
      for (var j = 0; j < ring; j++) {
        var q = [pts[i][j], pts[i][(j + 1) % ring], pts[i + 1][(j + 1) % ring], pts[i + 1][j]];
        faces.push({ pts: q, colour: r.colour, shade: true });
      }
    }
    var xt = -L * 0.42, xe = -L * 0.5, span = 2.2 * R;
    [[0, 1], [0, -1], [1, 0], [-1, 0]].forEach(function (dir) {
      var f = [[xt, dir[0] * R, dir[1] * R], [xe, dir[0] * span, dir[1] * span], [xe, dir[0] * R * 0.6, dir[1] * R * 0.6]];
      faces.push({ pts: f.map(function (p) { return bodyToView(Rm, p, pos); }), colour: "#222222", shade: false });
    });
    // A white nose cap marks the front.
    faces.push({ pts: [pts[0][0], pts[1][0], pts[1][ring / 2], pts[0][ring / 2]], colour: "#ffffff", shade: false });
  }

  function hexToRgb(h) { var n = parseInt(h.slice(1), 16); return [(n >> 16) & 255, (n >> 8) & 255, n & 255]; }
  var light = norm([0.3, -0.5, 0.8]);

  function polyline(pts, style, width, dash) {
    ctx.strokeStyle = style; ctx.lineWidth = width; ctx.setLineDash(dash || []);
    ctx.beginPath();
    var open = false;
    for (var i = 0; i < pts.length; i++) {
      var p = project(pts[i]);
      if (!p) { open = false; continue; }
      if (!open) { ctx.moveTo(p[0], p[1]); open = true; } else ctx.lineTo(p[0], p[1]);
    }
    ctx.stroke(); ctx.setLineDash([]);
  }

  function draw() {
    W = canvas.width; H = canvas.height; focal = 0.9 * Math.min(W, H) * 1.2;
    B = basis();
    var g = ctx.createLinearGradient(0, 0, 0, H);
    g.addColorStop(0, "#1d5a86"); g.addColorStop(1, "#061a2c");
    ctx.fillStyle = g; ctx.fillRect(0, 0, W, H);
    var t = trajs[state.traj], bb = bounds(t), k = state.frame;
    // Seafloor grid under the paths.
    var floorZ = bb.lo[2] - 1.0, pad = 2;
    var x0 = Math.floor(bb.lo[0] - pad), x1 = Math.ceil(bb.hi[0] + pad), y0 = Math.floor(bb.lo[1] - pad), y1 = Math.ceil(bb.hi[1] + pad);
    var stepG = Math.max(1, Math.round((x1 - x0 + y1 - y0) / 30));
    ctx.strokeStyle = "rgba(180,200,220,0.25)"; ctx.lineWidth = 1;
    for (var gx = x0; gx <= x1; gx += stepG) polyline([[gx, y0, floorZ], [gx, y1, floorZ]], "rgba(180,200,220,0.25)", 1);
    for (var gy = y0; gy <= y1; gy += stepG) polyline([[x0, gy, floorZ], [x1, gy, floorZ]], "rgba(180,200,220,0.25)", 1);
    // Sea surface outline and axes at the origin.
    polyline([[0, 0, 0], [stepG * 2, 0, 0]], "#ff6666", 2);
    polyline([[0, 0, 0], [0, stepG * 2, 0]], "#66ff66", 2);
    polyline([[0, 0, 0], [0, 0, -stepG]], "#6699ff", 2);
    ctx.fillStyle = "#dde"; ctx.font = "13px sans-serif";
    [["E", [stepG * 2.2, 0, 0]], ["N", [0, stepG * 2.2, 0]], ["down", [0, 0, -stepG * 1.15]]].forEach(function (a) {
      var p = project(a[1]); if (p) ctx.fillText(a[0], p[0] + 3, p[1] - 3);
    });
    // Reference path.
    var refPts = [];
    for (var i = 0; i < t.ref.x.length; i++) refPts.push(toView(t.ref.x[i], t.ref.y[i], t.ref.z[i]));
    polyline(refPts, "rgba(255,255,255,0.85)", 2, [6, 5]);
    // Trails and shadows.
    var faces = [];
    t.runs.forEach(function (r) {
      if (!state.visible[r.controller]) return;
      var n = Math.min(k, r.x.length - 1), all = [], done = [], shadow = [];
      for (var i = 0; i < r.x.length; i++) all.push(toView(r.x[i], r.y[i], r.z[i]));
      for (var j = 0; j <= n; j++) { done.push(all[j]); shadow.push([all[j][0], all[j][1], floorZ]); }
      polyline(all, hexAlpha(r.colour, 0.25), 1.5);
      polyline(shadow, "rgba(0,0,0,0.35)", 2);
      polyline(done, r.colour, 3);
      vehicleFaces(r, n, faces);
    });
    // Painter's algorithm over every vehicle's faces.
    var proj = [];
    faces.forEach(function (f) {
      var ps = [], depth = 0, ok = true;
      for (var i = 0; i < f.pts.length; i++) { var p = project(f.pts[i]); if (!p) { ok = false; break; } ps.push(p); depth += p[2]; }
      if (!ok) return;
      var c = f.colour;
      if (f.shade) {
        var nrm = norm(cross(sub(f.pts[1], f.pts[0]), sub(f.pts[3], f.pts[0])));
        var lam = 0.35 + 0.65 * Math.abs(dot(nrm, light));
        var rgb = hexToRgb(f.colour);
        c = "rgb(" + Math.round(rgb[0] * lam) + "," + Math.round(rgb[1] * lam) + "," + Math.round(rgb[2] * lam) + ")";
      }
      proj.push({ ps: ps, depth: depth / ps.length, c: c });
    });
    proj.sort(function (a, b) { return b.depth - a.depth; });
    proj.forEach(function (f) {
      ctx.fillStyle = f.c; ctx.beginPath(); ctx.moveTo(f.ps[0][0], f.ps[0][1]);
      for (var i = 1; i < f.ps.length; i++) ctx.lineTo(f.ps[i][0], f.ps[i][1]);
      ctx.closePath(); ctx.fill();
    });
    // Text overlay.
    ctx.fillStyle = "#ffffff"; ctx.font = "16px sans-serif";
    var tt = t.t[Math.min(k, t.t.length - 1)];
    ctx.fillText((t.title || t.name) + "   t = " + tt.toFixed(1) + " s", 14, 24);
    ctx.font = "13px sans-serif"; ctx.fillStyle = "#cfe";
    ctx.fillText("dashed: reference; dark line: shadow on the grid " + Math.abs(floorZ).toFixed(1) + " m deep; disturbances " + data.disturbances + ", seed " + data.seed, 14, H - 12);
    canvas.setAttribute("data-frame", String(k));
    canvas.setAttribute("data-drawn", String((+canvas.getAttribute("data-drawn") || 0) + 1));
  }
  function hexAlpha(h, a) { var c = hexToRgb(h); return "rgba(" + c[0] + "," + c[1] + "," + c[2] + "," + a + ")"; }

  function setFrame(k) {
    var t = trajs[state.traj];
    k = Math.max(0, Math.min(frames(t) - 1, k | 0));
    state.frame = k;
    scrub.value = String(k);
    frameOut.textContent = String(k);
    timeOut.textContent = t.t[k].toFixed(1);
    draw();
  }

  var TICK = 40; // ms
  function tick() {
    if (!state.playing) return;
    var t = trajs[state.traj];
    var speed = parseFloat(speedSel.value) || 1;
    state.pos += speed * (TICK / 1000) / (t.dt || 0.1);
    if (state.pos >= frames(t) - 1) { state.pos = frames(t) - 1; setFrame(state.pos); pause(); return; }
    setFrame(Math.floor(state.pos));
    state.timer = setTimeout(tick, TICK);
  }
  function play() {
    var t = trajs[state.traj];
    if (state.frame >= frames(t) - 1) { state.pos = 0; setFrame(0); }
    state.pos = state.frame;
    state.playing = true; playBtn.textContent = "Pause";
    clearTimeout(state.timer); state.timer = setTimeout(tick, TICK);
  }
  function pause() { state.playing = false; playBtn.textContent = "Play"; clearTimeout(state.timer); }

  playBtn.addEventListener("click", function () { if (state.playing) pause(); else play(); });
  scrub.addEventListener("input", function () { state.pos = +scrub.value; setFrame(+scrub.value); });
  trajSel.addEventListener("change", function () { pause(); selectTraj(+trajSel.value); });
  el("reset-view").addEventListener("click", function () { resetView(); draw(); });
  follow.addEventListener("change", draw);
  if (scaleSel) scaleSel.addEventListener("change", draw);

  // Rotate (drag), pan (shift- or right-drag), zoom (wheel, pinch via ctrl-wheel).
  var drag = null;
  canvas.addEventListener("contextmenu", function (e) { e.preventDefault(); });
  canvas.addEventListener("pointerdown", function (e) {
    drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
    if (canvas.setPointerCapture) canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", function (e) {
    if (!drag) return;
    var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      var s = cam.dist / 600;
      for (var i = 0; i < 3; i++) cam.pan[i] += (-dx * B.r[i] + dy * B.u[i]) * s;
    } else {
      cam.yaw -= dx * 0.008;
      cam.pitch = Math.max(-1.45, Math.min(1.45, cam.pitch + dy * 0.008));
    }
    draw();
  });
  function endDrag() { drag = null; }
  canvas.addEventListener("pointerup", endDrag);
  canvas.addEventListener("pointercancel", endDrag);
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    cam.dist = Math.max(1, Math.min(500, cam.dist * Math.exp(e.deltaY * 0.0015)));
    draw();
  }, { passive: false });
  document.addEventListener("keydown", function (e) {
    if (e.target && (e.target.tagName === "INPUT" || e.target.tagName === "SELECT")) return;
    if (e.key === " ") { e.preventDefault(); if (state.playing) pause(); else play(); }
    if (e.key === "ArrowRight") { pause(); setFrame(state.frame + 1); }
    if (e.key === "ArrowLeft") { pause(); setFrame(state.frame - 1); }
  });

  selectTraj(0);
  var q = window.location.search || "";
  var m = /[?&]traj=([^&]+)/.exec(q);
  if (m) {
    for (var i = 0; i < trajs.length; i++) if (trajs[i].name === decodeURIComponent(m[1])) { trajSel.value = String(i); selectTraj(i); }
  }
  if (/[?&]autoplay(=|&|$)/.test(q)) {
    var sp = /[?&]speed=([0-9.]+)/.exec(q);
    if (sp) speedSel.value = sp[1];
    play();
  }
  if (/[?&]only=viewer(&|$)/.test(q)) document.body.classList.add("only-viewer");
  if (window.location.hash === "#viewer") { var v = document.getElementById("viewer"); if (v) v.scrollIntoView(); }
})();
