// SPDX-License-Identifier: BSD-3-Clause
// host_sim/replay/replay.js - plays a run in replay.html (docs/replay.md).
// The run is the JSON in #replay-data, written by host_sim/replay/replay.c:
// the area, buildings, path, heatmap, intruders, responders, events and the
// UAVs' decimated tracks (integer centimetres from the area's corner).
// URL fragment: #t=0 | #t=end | #t=SECONDS, &ev=K (the K-th event, as a
// click on it), &heat=0|1, &speed=X, &trail=S|all, &play=1. The page reports on <body>: data-ready, data-load-ms,
// data-draw-ms, data-t, data-uavs, data-events, data-frames,
// data-slider-min, data-slider-max, data-duration, data-map-rect.
'use strict';
(function () {
  const t0 = performance.now();
  const dataEl = document.getElementById('replay-data');
  const D = JSON.parse(dataEl.textContent);
  dataEl.textContent = ''; // parsed: not kept twice
  const $ = (id) => document.getElementById(id);

  // ---- colours ----------------------------------------------------------
  // Okabe-Ito for up to 8 UAVs, in ascending id order; more than 8: the
  // viridis-like map below, sampled evenly. The heatmap uses that map too.
  const OKABE_ITO = ['#E69F00', '#56B4E9', '#009E73', '#F0E442',
    '#0072B2', '#D55E00', '#CC79A7', '#000000'];
  // anchors of a viridis-like perceptual map, dark (0) to light (1)
  const MAP = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
    [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
  function mapRGB(f) {
    f = Math.min(1, Math.max(0, f)) * (MAP.length - 1);
    const i = Math.min(MAP.length - 2, Math.floor(f)), u = f - i;
    return MAP[i].map((c, k) => Math.round(c + (MAP[i + 1][k] - c) * u));
  }
  const LUT = Array.from({ length: 256 }, (_, i) => mapRGB(i / 255));
  const hex2 = (c) => c.toString(16).padStart(2, '0');
  const rgbHex = (c) => '#' + c.map(hex2).join('').toUpperCase();
  function uavColour(rank, n) {
    return n <= 8 ? OKABE_ITO[rank] : rgbHex(mapRGB(n === 1 ? 0 : rank / (n - 1)));
  }

  // ---- the run ---------------------------------------------------------
  const dur = D.duration, T = D.t, NF = T.length;
  const [ax0, ay0, ax1, ay1] = D.area;
  const responders = new Set(D.responders);
  // per UAV and kept sample: st (48 no row yet, 49 flying, 50 down: the
  // character codes of the page's digits), x and y (cm from the area's
  // corner); a, b (cm along the path) and k (the intruders it knows, a
  // bit mask) come as runs of value, count
  const FLY = 49, DOWN = 50;
  const digits = new TextEncoder();
  function runs(pairs) {
    if (!pairs) return null;
    const v = new Int32Array(NF);
    for (let i = 0, at = 0; i + 1 < pairs.length; i += 2) {
      v.fill(pairs[i], at, at + pairs[i + 1]);
      at += pairs[i + 1];
    }
    return v;
  }
  const uavs = D.uavs.map((u, rank) => ({
    id: u.id, rank, colour: uavColour(rank, D.uavs.length), st: digits.encode(u.st),
    x: u.x, y: u.y, a: runs(u.a), b: runs(u.b), k: runs(u.k), responder: responders.has(u.id),
  }));
  // a UAV's position in metres in the kept sample f
  const ux = (u, f) => ax0 + u.x[f] / 100, uy = (u, f) => ay0 + u.y[f] / 100;
  const byId = new Map(uavs.map((u) => [u.id, u]));
  const path = D.path; // [s, x, y]
  const pathS = path.map((p) => p[0]);

  // ---- controls ----------------------------------------------------------
  const slider = $('slider'), playBtn = $('play'), clock = $('clock');
  const speedSel = $('speed'), trailSel = $('trail');
  const heatBox = $('heat'), segBox = $('segs'), footBox = $('foot');
  slider.min = '0';
  slider.max = String(dur);
  slider.step = String(D.sample);
  const SPEEDS = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000];
  let speed = SPEEDS.find((s) => s >= dur / 60) || SPEEDS[SPEEDS.length - 1];
  for (const s of SPEEDS) speedSel.add(new Option(s + ' x', String(s), false, s === speed));
  const TRAILS = [[0, 'off'], [30, '30 s'], [120, '2 min'], [600, '10 min'], [3600, '1 h'],
    [Infinity, 'all']];
  let trail = 120;
  for (const [v, name] of TRAILS) trailSel.add(new Option(name, String(v), false, v === trail));
  if (D.grid) segBox.parentElement.hidden = true;
  footBox.checked = uavs.length <= 12;

  // ---- the side panel ------------------------------------------------------
  $('title').textContent = 'Vigil replay: ' + (D.name || 'run');
  document.title = 'Vigil replay: ' + (D.name || 'run');
  $('about').textContent = (D.grid ? 'grid search' : 'patrol') + ', ' + uavs.length +
    ' UAVs, ' + dur + ' s; ' + NF + ' of ' + D.samples + ' samples drawn' +
    (D.every > 1 ? ' (one in ' + D.every + ', and one at each event)' : '') + '. ' + D.generator;
  $('summary').textContent = D.summary;
  const uavList = $('uavs'), uavItems = [];
  for (const u of uavs) {
    const li = document.createElement('li');
    const sw = document.createElement('span');
    sw.className = 'sw';
    sw.style.background = u.colour;
    const name = document.createElement('span');
    name.textContent = 'UAV ' + u.id + (u.responder ? ' (responder)' : '');
    li.append(sw, name);
    li.dataset.id = String(u.id);
    uavList.append(li);
    uavItems.push(name);
  }
  const KIND = {
    join: (e) => 'UAV ' + e[2] + ' joins',
    fail: (e) => 'UAV ' + e[2] + ' fails (silent)',
    leave: (e) => 'UAV ' + e[2] + ' leaves (announced)',
    speed: (e) => 'UAV ' + e[2] + ' speed ' + e[6] + ' m/s',
    intruder: (e) => 'intruder ' + e[3] + ' appears at (' + e[4] + ', ' + e[5] + ')',
    detect: (e) => 'UAV ' + e[2] + ' detects intruder ' + e[3],
  };
  const evList = $('events'), evItems = [], ticks = $('evticks');
  D.events.forEach((e, i) => {
    const li = document.createElement('li');
    const btn = document.createElement('button');
    btn.type = 'button';
    const u = byId.get(e[2]);
    if (u) {
      const sw = document.createElement('span');
      sw.className = 'sw';
      sw.style.background = u.colour;
      btn.append(sw);
    }
    btn.append((KIND[e[1]] ? KIND[e[1]](e) : e[1]) + ', t = ' + e[0].toFixed(1) + ' s');
    btn.addEventListener('click', () => setTime(e[0]));
    li.dataset.t = String(e[0]);
    li.dataset.kind = e[1];
    li.dataset.index = String(i);
    li.append(btn);
    evList.append(li);
    evItems.push(li);
    ticks.append(new Option('', String(e[0])));
  });
  if (!D.events.length) {
    const p = document.createElement('div');
    p.className = 'note';
    p.textContent = 'no events in this run';
    evList.after(p);
  }

  // ---- geometry ----------------------------------------------------------
  const canvas = $('map'), ctx = canvas.getContext('2d');
  let W = 0, H = 0, dpr = 1, sc = 1, ox = 0, oy = 0;
  const X = (x) => ox + (x - ax0) * sc, Y = (y) => oy - (y - ay0) * sc;
  let base = null; // the static layer: area, heatmap, buildings, path

  // the path's point at arc length s
  function pathAt(s) {
    let lo = 0, hi = pathS.length - 1;
    if (hi < 1) return path.length ? [path[0][1], path[0][2]] : [0, 0];
    if (s <= pathS[0]) return [path[0][1], path[0][2]];
    if (s >= pathS[hi]) return [path[hi][1], path[hi][2]];
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (pathS[m] <= s) lo = m; else hi = m; }
    const u = (s - pathS[lo]) / (pathS[hi] - pathS[lo] || 1);
    return [path[lo][1] + (path[hi][1] - path[lo][1]) * u, path[lo][2] + (path[hi][2] - path[lo][2]) * u];
  }

  let heatImg = null, heatMax = 0;
  if (D.heat && D.heat.v.length) {
    const h = D.heat;
    for (const v of h.v) heatMax = Math.max(heatMax, v);
    heatImg = document.createElement('canvas');
    heatImg.width = h.w;
    heatImg.height = h.h;
    const hc = heatImg.getContext('2d'), im = hc.createImageData(h.w, h.h);
    for (let j = 0; j < h.h; j++) {
      for (let i = 0; i < h.w; i++) {
        const v = h.v[j * h.w + i], o = ((h.h - 1 - j) * h.w + i) * 4; // row 0 at the bottom
        if (v < 0) continue;
        const c = LUT[heatMax > 0 ? Math.round(v / heatMax * 255) : 0];
        im.data[o] = c[0]; im.data[o + 1] = c[1]; im.data[o + 2] = c[2]; im.data[o + 3] = 255;
      }
    }
    hc.putImageData(im, 0, 0);
    const bar = $('heatbar'), bc = bar.getContext('2d');
    for (let i = 0; i < bar.width; i++) {
      bc.fillStyle = rgbHex(mapRGB(i / (bar.width - 1)));
      bc.fillRect(i, 0, 1, 1);
    }
    $('heatname').textContent = D.grid ? 'Heatmap: visits per search cell (whole run)'
      : 'Heatmap: coverage per cell (whole run)';
    $('heathi').textContent = String(heatMax);
    $('heatunit').textContent = D.grid ? 'visits' : 'ticks covered by a footprint';
  } else {
    heatBox.parentElement.hidden = true;
  }

  function drawBase() {
    base = document.createElement('canvas');
    base.width = canvas.width;
    base.height = canvas.height;
    const g = base.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#ffffff';
    g.fillRect(X(ax0), Y(ay1), (ax1 - ax0) * sc, (ay1 - ay0) * sc);
    if (heatBox.checked && heatImg) {
      const h = D.heat;
      g.imageSmoothingEnabled = false;
      g.drawImage(heatImg, X(h.x0), Y(h.y0 + h.h * h.cell), h.w * h.cell * sc, h.h * h.cell * sc);
    }
    if (D.grid && D.grid_cell > 0) { // the search grid's cells
      g.strokeStyle = '#e2e2e2';
      g.lineWidth = 1;
      g.beginPath();
      for (let i = 0; i <= D.grid_w; i++) {
        g.moveTo(X(ax0 + i * D.grid_cell), Y(ay0));
        g.lineTo(X(ax0 + i * D.grid_cell), Y(ay0 + D.grid_h * D.grid_cell));
      }
      for (let j = 0; j <= D.grid_h; j++) {
        g.moveTo(X(ax0), Y(ay0 + j * D.grid_cell));
        g.lineTo(X(ax0 + D.grid_w * D.grid_cell), Y(ay0 + j * D.grid_cell));
      }
      g.stroke();
    }
    g.fillStyle = '#9a9a9a';
    g.strokeStyle = '#404040';
    g.lineWidth = 1;
    for (const [x0, y0, x1, y1] of D.obstacles) {
      g.fillRect(X(x0), Y(y1), (x1 - x0) * sc, (y1 - y0) * sc);
      g.strokeRect(X(x0), Y(y1), (x1 - x0) * sc, (y1 - y0) * sc);
    }
    D.polygons.forEach((poly, k) => { // the area first, then the buildings
      g.beginPath();
      poly.forEach(([x, y], i) => (i ? g.lineTo(X(x), Y(y)) : g.moveTo(X(x), Y(y))));
      g.closePath();
      if (k) g.fill();
      g.stroke();
    });
    g.strokeStyle = '#404040';
    g.strokeRect(X(ax0), Y(ay1), (ax1 - ax0) * sc, (ay1 - ay0) * sc);
    if (!D.grid && path.length > 1) {
      g.strokeStyle = '#b0b0b0';
      g.setLineDash([4, 3]);
      g.beginPath();
      path.forEach(([, x, y], i) => (i ? g.lineTo(X(x), Y(y)) : g.moveTo(X(x), Y(y))));
      g.stroke();
      g.setLineDash([]);
    }
    // scale bar: a round length near a fifth of the area's width
    const span = (ax1 - ax0) / 5, p10 = Math.pow(10, Math.floor(Math.log10(span)));
    const len = [1, 2, 5, 10].map((m) => m * p10).filter((l) => l <= span).pop() || p10;
    g.strokeStyle = '#202020';
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(X(ax0), Y(ay0) + 14);
    g.lineTo(X(ax0) + len * sc, Y(ay0) + 14);
    g.stroke();
    g.fillStyle = '#202020';
    g.font = '11px "DejaVu Sans", sans-serif';
    g.fillText(len + ' m', X(ax0) + len * sc + 5, Y(ay0) + 18);
  }

  function resize() {
    const box = $('mapbox').getBoundingClientRect();
    dpr = window.devicePixelRatio || 1;
    W = Math.max(50, box.width);
    H = Math.max(50, box.height);
    canvas.width = Math.round(W * dpr);
    canvas.height = Math.round(H * dpr);
    const m = 28;
    sc = Math.min((W - 2 * m) / (ax1 - ax0 || 1), (H - 2 * m) / (ay1 - ay0 || 1));
    ox = (W - (ax1 - ax0) * sc) / 2;
    oy = (H + (ay1 - ay0) * sc) / 2;
    const r = canvas.getBoundingClientRect();
    document.body.dataset.mapRect = [r.left, r.top, r.width, r.height].map(Math.round).join(',');
    drawBase();
  }

  // ---- one moment --------------------------------------------------------
  let t = 0, playing = false;

  // the last kept sample at or before time s (0 before the first)
  function frameAt(s) {
    if (!NF || s < T[0]) return 0;
    let lo = 0, hi = NF - 1;
    while (lo < hi) { const m = (lo + hi + 1) >> 1; if (T[m] <= s) lo = m; else hi = m - 1; }
    return lo;
  }

  // a UAV's position at time s: between two kept samples in which it
  // flies, interpolated; else the sample's
  function posAt(u, f, s) {
    const x = ux(u, f), y = uy(u, f);
    if (f + 1 < NF && u.st[f] === FLY && u.st[f + 1] === FLY && s > T[f]) {
      const w = Math.min(1, (s - T[f]) / (T[f + 1] - T[f]));
      return [x + (ux(u, f + 1) - x) * w, y + (uy(u, f + 1) - y) * w];
    }
    return [x, y];
  }

  function star(x, y, r) {
    ctx.beginPath();
    for (let i = 0; i < 10; i++) {
      const a = -Math.PI / 2 + i * Math.PI / 5, q = i % 2 ? r * 0.45 : r;
      ctx.lineTo(x + q * Math.cos(a), y + q * Math.sin(a));
    }
    ctx.closePath();
  }

  function draw() {
    const d0 = performance.now();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.drawImage(base, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const f = frameAt(t), early = !NF || t < T[0];
    // segments [a, b] along the path
    if (!D.grid && segBox.checked && !early) {
      ctx.lineWidth = 7;
      ctx.globalAlpha = 0.45;
      ctx.lineCap = 'butt';
      for (const u of uavs) {
        if (u.st[f] !== FLY || !u.a) continue;
        const a = u.a[f] / 100, b = u.b[f] / 100;
        ctx.strokeStyle = u.colour;
        ctx.beginPath();
        let p = pathAt(a);
        ctx.moveTo(X(p[0]), Y(p[1]));
        for (let i = 0; i < path.length; i++) {
          if (pathS[i] > a && pathS[i] < b) ctx.lineTo(X(path[i][1]), Y(path[i][2]));
        }
        p = pathAt(b);
        ctx.lineTo(X(p[0]), Y(p[1]));
        ctx.stroke();
      }
      ctx.globalAlpha = 1;
    }
    // trails: the kept samples of the last `trail` seconds
    if (trail > 0 && !early) {
      const f0 = trail === Infinity ? 0 : frameAt(t - trail);
      ctx.lineWidth = 2;
      ctx.lineJoin = 'round';
      for (const u of uavs) {
        ctx.strokeStyle = u.colour;
        ctx.beginPath();
        let pen = false;
        for (let k = f0; k <= f; k++) {
          if (u.st[k] !== FLY) { pen = false; continue; }
          const px = X(ux(u, k)), py = Y(uy(u, k));
          if (pen) ctx.lineTo(px, py); else ctx.moveTo(px, py);
          pen = true;
        }
        if (pen && u.st[f] === FLY) { const p = posAt(u, f, t); ctx.lineTo(X(p[0]), Y(p[1])); }
        ctx.stroke();
      }
    }
    // intruders: hollow until detected, then filled
    ctx.font = 'bold 11px "DejaVu Sans", sans-serif';
    for (const [id, x, y, ta, td] of D.intruders) {
      if (t < ta || ta >= dur) continue; // appears at or after the end: never in the run
      const detected = td !== null && t >= td; // null: never detected
      star(X(x), Y(y), 9);
      ctx.fillStyle = detected ? '#1a1a1a' : '#ffffff';
      ctx.fill();
      ctx.lineWidth = 1.5;
      ctx.strokeStyle = '#1a1a1a';
      ctx.stroke();
      ctx.fillStyle = '#1a1a1a';
      ctx.fillText('I' + id, X(x) + 10, Y(y) - 8);
    }
    // responders away from the patrol: going (dashed line to the intruder) or dwelling
    for (const [id, phase, intr, ta, tb] of D.away) {
      const u = byId.get(id);
      if (!u || t < ta || t > tb + D.sample || early || u.st[f] !== FLY) continue;
      const p = posAt(u, f, t);
      const target = D.intruders.find((q) => q[0] === intr);
      if (phase === 1 && target) {
        ctx.setLineDash([5, 4]);
        ctx.strokeStyle = u.colour;
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        ctx.moveTo(X(p[0]), Y(p[1]));
        ctx.lineTo(X(target[1]), Y(target[2]));
        ctx.stroke();
        ctx.setLineDash([]);
      }
      ctx.fillStyle = '#1a1a1a';
      ctx.fillText(phase === 1 ? 'to I' + intr : 'at I' + intr, X(p[0]) + 9, Y(p[1]) + 14);
    }
    // UAVs: footprint, marker (responders square), failed ones crossed out
    let live = 0;
    uavs.forEach((u, i) => {
      const s = early && u.st[0] !== FLY ? 0 : u.st[f];
      const name = uavItems[i];
      const cls = s === FLY ? '' : s === DOWN ? 'down' : 'absent';
      if (name.className !== cls) name.className = cls;
      if (s !== FLY && s !== DOWN) return;
      const p = early ? [ux(u, 0), uy(u, 0)] : posAt(u, f, t), px = X(p[0]), py = Y(p[1]);
      if (s === DOWN) {
        ctx.strokeStyle = '#555555';
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.moveTo(px - 5, py - 5); ctx.lineTo(px + 5, py + 5);
        ctx.moveTo(px + 5, py - 5); ctx.lineTo(px - 5, py + 5);
        ctx.stroke();
        return;
      }
      live++;
      if (footBox.checked && D.c > 0) {
        ctx.strokeStyle = u.colour;
        ctx.lineWidth = 1;
        ctx.beginPath();
        ctx.arc(px, py, D.c * sc, 0, 2 * Math.PI);
        ctx.stroke();
      }
      ctx.fillStyle = u.colour;
      ctx.strokeStyle = '#1a1a1a';
      ctx.lineWidth = 1.2;
      ctx.beginPath();
      if (u.responder) ctx.rect(px - 5.5, py - 5.5, 11, 11);
      else ctx.arc(px, py, 5.5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      if (u.k && u.k[f]) { // knows an intruder: a white dot
        ctx.fillStyle = '#ffffff';
        ctx.beginPath();
        ctx.arc(px, py, 2, 0, 2 * Math.PI);
        ctx.fill();
      }
    });
    // events: the ones passed, the latest marked
    let last = -1;
    for (let i = 0; i < evItems.length && D.events[i][0] <= t; i++) last = i;
    evItems.forEach((li, i) => {
      const cls = i === last ? 'past now' : i < last ? 'past' : 'future';
      if (li.className !== cls) li.className = cls;
    });
    clock.textContent = 't = ' + t.toFixed(1) + ' s of ' + dur + ' s, ' + live + ' flying';
    slider.value = String(t);
    const b = document.body.dataset;
    b.t = String(t);
    b.drawMs = (performance.now() - d0).toFixed(1);
  }

  function setTime(s) {
    t = Math.min(dur, Math.max(0, s));
    draw();
  }

  // ---- playing -----------------------------------------------------------
  let lastWall = 0;
  function step(now) {
    if (!playing) return;
    if (lastWall) t += (now - lastWall) / 1000 * speed;
    lastWall = now;
    if (t >= dur) { t = dur; setPlaying(false); }
    draw();
    if (playing) requestAnimationFrame(step);
  }
  function setPlaying(on) {
    if (on && t >= dur) t = 0;
    playing = on;
    playBtn.textContent = on ? 'Pause' : 'Play';
    lastWall = 0;
    if (on) requestAnimationFrame(step);
  }
  playBtn.addEventListener('click', () => setPlaying(!playing));
  slider.addEventListener('input', () => setTime(parseFloat(slider.value)));
  speedSel.addEventListener('change', () => { speed = parseFloat(speedSel.value); });
  trailSel.addEventListener('change', () => { trail = parseFloat(trailSel.value); draw(); });
  for (const box of [heatBox, segBox, footBox]) {
    box.addEventListener('change', () => {
      $('heatkey').hidden = !(heatBox.checked && heatImg);
      drawBase();
      draw();
    });
  }
  document.addEventListener('keydown', (e) => {
    if (e.target.tagName === 'SELECT') return;
    if (e.key === ' ') { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      e.preventDefault();
      const f = frameAt(t) + (e.key === 'ArrowRight' ? 1 : -1);
      setTime(f < 0 ? 0 : f >= NF ? dur : T[f]);
    }
  });
  window.addEventListener('resize', () => { resize(); draw(); });

  // #t=0 | #t=end | #t=S, &ev=K, &heat=0|1, &speed=X, &trail=S|all, &play=1
  function fromHash() {
    const q = new URLSearchParams(location.hash.replace(/^#/, ''));
    if (q.has('heat') && heatImg) heatBox.checked = q.get('heat') === '1';
    $('heatkey').hidden = !(heatBox.checked && heatImg);
    if (q.has('speed') && parseFloat(q.get('speed')) > 0) speed = parseFloat(q.get('speed'));
    if (q.has('trail')) {
      const v = q.get('trail');
      trail = v === 'all' ? Infinity : Math.max(0, parseFloat(v) || 0);
    }
    const ts = q.get('t');
    t = ts === 'end' ? dur : ts !== null && isFinite(parseFloat(ts)) ? parseFloat(ts) : 0;
    t = Math.min(dur, Math.max(0, t));
    resize();
    draw();
    const ev = parseInt(q.get('ev'), 10);
    if (ev >= 1 && ev <= evItems.length) evItems[ev - 1].querySelector('button').click();
    setPlaying(q.get('play') === '1');
  }
  window.addEventListener('hashchange', fromHash);
  fromHash();

  const b = document.body.dataset;
  b.duration = String(dur);
  b.sliderMin = slider.min;
  b.sliderMax = slider.max;
  b.uavs = String(uavList.children.length);
  b.events = String(evList.children.length);
  b.frames = String(NF);
  b.scriptMs = (performance.now() - t0).toFixed(1);
  b.loadMs = performance.now().toFixed(1); // since the navigation started
  b.ready = '1';
})();
