// The mind inspector: draws the model of an event log (uxo.report.model) and follows a cursor.
// No library, no network: the model is embedded in the page (or, live, polled from the server
// that served the page).
"use strict";
(function () {
  const NS = "http://www.w3.org/2000/svg";
  const LANE_H = 24, TOP = 22, LEFT = 104, RIGHT = 12, AXIS = 16;
  const POLICY = /^(whendo|wheneverdo|ifdo)\(/;
  let M = null;            // the model
  let cursor = -1;         // the index of the record the cursor is at
  let cursorT = 0;         // and its time (between that record's and the next one's)
  let follow = true;       // live: the cursor follows the newest record
  let zoom = 1;
  const $ = (id) => document.getElementById(id);

  function esc(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
  }
  function fmt(t) { return (Math.round(t * 100) / 100).toFixed(2); }

  // -------------------------------------------------------------------- the cursor
  function lastAtOrBefore(list, i, key) {  // the last element of list (sorted by key) with key <= i
    let lo = 0, hi = list.length - 1, best = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (key(list[mid]) <= i) { best = mid; lo = mid + 1; } else { hi = mid - 1; }
    }
    return best;
  }
  function indexAtTime(t) {  // the last record at or before time t
    return lastAtOrBefore(M.times, t, (x) => x);
  }
  function setCursor(i, opts) {
    if (!M) return;
    cursor = Math.max(-1, Math.min(M.n - 1, i));
    const t0 = cursor >= 0 ? M.times[cursor] : 0;
    const t1 = cursor + 1 < M.n ? M.times[cursor + 1] : M.t_end;
    cursorT = opts && opts.t !== undefined ? Math.max(t0, Math.min(t1, opts.t)) : t0;
    follow = cursor >= M.n - 1;
    drawCursor();
    drawMap();
    drawMind();
    markTranscript(!(opts && opts.fromTranscript));
  }
  function cursorTime() { return cursorT; }

  // -------------------------------------------------------------------- the timeline
  // The lanes, the axis, the decision lines and the cursor are SVG elements (a few hundred);
  // the bars and the marks (thousands in a long run) are painted on a canvas under them, and
  // found under the mouse by their coordinates (barAt, markAt), not as elements.
  let xScale = 1, width = 800, drawn = null;
  function x(t) { return LEFT + t * xScale; }
  function colours() {
    const css = getComputedStyle(document.documentElement), c = {};
    for (const v of ["done", "stop", "fail", "abort", "nogoal", "open", "percept", "input", "warning"]) {
      c[v] = css.getPropertyValue("--" + v).trim() || "#888";
    }
    c.end = c.done;
    return c;
  }
  function paintMarks(g, C) {  // the bars and the marks on the canvas; what was painted, counted
    const count = { bars: 0, percept: 0, input: 0, warning: 0, stop: 0, resume: 0, fail: 0, abort: 0 };
    const tEnd = M.t_end, h = LANE_H - 8;
    g.lineWidth = 0.5;
    for (let k = 0; k < M.bars.length; k++) {
      const b = M.bars[k];
      const t1 = b[3] === null ? tEnd : b[3];
      const bx = x(b[2]), y = TOP + b[0] * LANE_H + 4, w = Math.max(1.5, (t1 - b[2]) * xScale);
      g.fillStyle = C[b[6]] || C.nogoal;
      g.fillRect(bx, y, w, h);
      g.strokeStyle = "rgba(0,0,0,.25)"; g.lineWidth = 0.5;
      g.strokeRect(bx, y, w, h);
      if (b[7]) { g.strokeStyle = C.stop; g.lineWidth = 1.5; g.strokeRect(bx, y, w, h); }
      count.bars++;
    }
    for (let k = 0; k < M.marks.length; k++) {
      const [kind, lane, t] = M.marks[k];
      const cx = x(t);
      g.beginPath();
      if (lane < 0) {
        if (kind === "input") { g.moveTo(cx - 5, 4); g.lineTo(cx + 5, 4); g.lineTo(cx, 13); }
        else { g.moveTo(cx, 4); g.lineTo(cx + 5, 13); g.lineTo(cx - 5, 13); }
        g.closePath(); g.fillStyle = C[kind] || C.input; g.fill();
      } else {
        const y = TOP + lane * LANE_H;
        if (kind === "percept") { g.arc(cx, y + LANE_H / 2, 3, 0, 2 * Math.PI); g.fillStyle = C.percept; g.fill(); }
        else if (kind === "stop") { g.moveTo(cx - 4, y + 1); g.lineTo(cx + 4, y + 1); g.lineTo(cx, y + 7); g.closePath(); g.fillStyle = C.stop; g.fill(); }
        else if (kind === "resume") { g.moveTo(cx, y + LANE_H - 7); g.lineTo(cx + 6, y + LANE_H - 3.5); g.lineTo(cx, y + LANE_H); g.closePath(); g.fillStyle = C.stop; g.fill(); }
        else { g.moveTo(cx - 4, y + 2); g.lineTo(cx + 4, y + 10); g.moveTo(cx + 4, y + 2); g.lineTo(cx - 4, y + 10); g.strokeStyle = C[kind] || C.fail; g.lineWidth = 2.2; g.stroke(); }
      }
      if (kind in count) count[kind]++;
    }
    return count;
  }
  function barAt(px, py) {  // the bar under the point (px, py) of the timeline, or -1
    const lane = Math.floor((py - TOP) / LANE_H), dy = py - TOP - lane * LANE_H;
    if (lane < 0 || lane >= M.lanes.length || dy < 4 || dy > LANE_H - 4) return -1;
    let best = -1;
    for (let k = 0; k < M.bars.length; k++) {
      const b = M.bars[k];
      if (b[0] !== lane) continue;
      const x0 = x(b[2]), x1 = x0 + Math.max(1.5, ((b[3] === null ? M.t_end : b[3]) - b[2]) * xScale);
      if (px >= x0 - 0.5 && px <= x1 + 0.5) best = k;  // the last painted, on top
    }
    return best;
  }
  function markAt(px, py) {  // the mark nearest the point, within 6 pixels, or -1
    let best = -1, dist = 6;
    for (let k = 0; k < M.marks.length; k++) {
      const [kind, lane, t] = M.marks[k];
      const my = lane < 0 ? 8 : TOP + lane * LANE_H + (kind === "percept" ? LANE_H / 2 : kind === "resume" ? LANE_H - 3.5 : kind === "stop" ? 4 : 6);
      const dd = Math.hypot(px - x(t), py - my);
      if (dd <= dist) { dist = dd; best = k; }
    }
    return best;
  }
  function drawTimeline() {
    const wrap = $("timeline-wrap");
    width = Math.max(400, (wrap.clientWidth || 900) * zoom);
    const span = Math.max(M.t_end, 1e-9);
    xScale = (width - LEFT - RIGHT) / span;
    const lanes = M.lanes, H = TOP + lanes.length * LANE_H + AXIS;
    const out = [];
    out.push(`<div id="timeline-box" style="position:relative;width:${width}px;height:${H}px">`);
    out.push(`<canvas id="timeline-marks" width="1" height="1" style="position:absolute;left:0;top:0;width:${width}px;height:${H}px"></canvas>`);
    out.push(`<svg xmlns="${NS}" id="timeline" width="${width}" height="${H}" data-lanes="${lanes.length}" data-bars="${M.bars.length}" data-decisions="${M.decisions.length}" style="position:absolute;left:0;top:0">`);
    lanes.forEach((name, n) => {
      const y = TOP + n * LANE_H;
      out.push(`<g class="lane" data-lane="${esc(name)}"><text class="lane-label" x="6" y="${y + 15}">${esc(name)}</text></g>`);
    });
    // the axis
    const step = niceStep(span / Math.max(2, (width - LEFT) / 90));
    out.push(`<g class="axis">`);
    for (let t = 0; t <= span + 1e-9; t += step) {
      out.push(`<line x1="${x(t)}" x2="${x(t)}" y1="${TOP + lanes.length * LANE_H}" y2="${H - 10}"/><text x="${x(t) + 2}" y="${H - 2}">${Math.round(t)} s</text>`);
    }
    out.push(`</g><text class="lane-label" x="6" y="14">told · warned</text>`);
    const y2 = TOP + lanes.length * LANE_H;
    M.decisions.forEach((d, k) => {
      out.push(`<line class="decision" data-d="${k}" data-i="${d[1]}" x1="${x(d[0])}" x2="${x(d[0])}" y1="${TOP - 4}" y2="${y2}"/>`);
    });
    out.push(`<line id="cursor" x1="0" x2="0" y1="0" y2="${y2}"/></svg></div>`);
    wrap.innerHTML = out.join("");
    // the canvas: as sharp as the screen, within the size a canvas may have
    const canvas = $("timeline-marks");
    const ratio = Math.min(window.devicePixelRatio || 1, 32000 / width, 32000 / H);
    canvas.width = Math.round(width * ratio); canvas.height = Math.round(H * ratio);
    const g = canvas.getContext("2d");
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    const css = getComputedStyle(document.documentElement);
    lanes.forEach((name, n) => {
      g.fillStyle = n % 2 ? (css.getPropertyValue("--lane-odd").trim() || "#efefea") : (css.getPropertyValue("--lane").trim() || "#f6f6f2");
      g.fillRect(0, TOP + n * LANE_H, width, LANE_H);
    });
    drawn = paintMarks(g, colours());
    for (const [k, v] of Object.entries(drawn)) canvas.dataset[k] = String(v);
    const svg = $("timeline");
    let dragging = false;
    const at = (ev) => { const r = svg.getBoundingClientRect(); return [ev.clientX - r.left, ev.clientY - r.top]; };
    const hitOf = (ev) => {  // the record of what is under the mouse: a decision line, a mark, a bar
      const ds = ev.target && ev.target.dataset;
      if (ds && ds.i !== undefined) return Number(ds.i);
      const [px, py] = at(ev);
      const m = markAt(px, py);
      if (m >= 0) return M.marks[m][3];
      const b = barAt(px, py);
      return b >= 0 ? M.bars[b][4] : null;
    };
    const pick = (ev) => {
      const t = Math.max(0, (at(ev)[0] - LEFT) / xScale);
      const hit = dragging ? null : hitOf(ev);
      if (hit !== null) setCursor(hit);
      else setCursor(indexAtTime(t), { t });
    };
    svg.addEventListener("mousedown", (ev) => { pick(ev); dragging = true; });
    svg.addEventListener("mousemove", (ev) => { if (dragging) pick(ev); else tip(ev); });
    svg.addEventListener("mouseout", () => { $("tip").hidden = true; });
    window.addEventListener("mouseup", () => { dragging = false; });
  }
  function tip(ev) {  // what a bar, a mark or a decision line is, under the mouse
    const box = $("tip"), ds = (ev.target && ev.target.dataset) || {};
    const r = $("timeline").getBoundingClientRect(), px = ev.clientX - r.left, py = ev.clientY - r.top;
    let text = null;
    const m = ds.d === undefined ? markAt(px, py) : -1;
    const k = ds.d === undefined && m < 0 ? barAt(px, py) : -1;
    if (ds.d !== undefined) {
      const d = M.decisions[Number(ds.d)];
      text = `decision at ${fmt(d[0])} s: top ${d[3].join(", ")}${d[4].length ? "; stopped " + d[4].join(", ") : ""}`;
    } else if (m >= 0) {
      const mk = M.marks[m];
      text = `${mk[0]} at ${fmt(mk[2])} s: ${mk[4]}`;
    } else if (k >= 0) {
      const b = M.bars[k];
      text = `${b[1]} (${M.lanes[b[0]]}): ${fmt(b[2])}–${b[3] === null ? "…" : fmt(b[3])} s, ${b[6]}${b[7] ? ", resumed" : ""}`;
    }
    if (text === null) { box.hidden = true; return; }
    box.textContent = text;
    box.hidden = false;
    box.style.left = Math.min(ev.clientX + 12, window.innerWidth - 420) + "px";
    box.style.top = ev.clientY + 14 + "px";
  }
  function niceStep(raw) {
    const p = Math.pow(10, Math.floor(Math.log10(Math.max(raw, 1e-9))));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }
  function drawCursor() {
    const c = $("cursor");
    if (!c) return;
    const cx = x(cursorTime());
    c.setAttribute("x1", cx); c.setAttribute("x2", cx);
    $("clock").textContent = cursor >= 0 ? `t = ${fmt(cursorTime())} s · record ${cursor + 1}/${M.n}` : "t = 0";
    const k = lastDecision();
    document.querySelectorAll("#timeline .decision.current").forEach((e) => e.classList.remove("current"));
    if (k >= 0) {
      const e = document.querySelector(`#timeline .decision[data-d="${k}"]`);
      if (e) e.classList.add("current");
    }
  }
  function lastDecision() { return lastAtOrBefore(M.decisions, cursor, (d) => d[1]); }

  // -------------------------------------------------------------------- the map
  function robotAt() {
    const k = lastAtOrBefore(M.poses, cursor, (p) => p[0]);
    if (k < 0) return null;
    const p = M.poses[k], T = cursorTime();
    let px = p[2], py = p[3], h = p[4];
    const until = p[9];
    if (until !== null && until !== undefined && until > p[1]) {
      const f = Math.max(0, Math.min(1, (T - p[1]) / (until - p[1])));
      if (p[7] !== null && p[7] !== undefined) { px = p[2] + (p[7] - p[2]) * f; py = p[3] + (p[8] - p[3]) * f; }
      if (p[10] !== null && p[10] !== undefined) {
        let d = ((p[10] - p[4]) % 360 + 540) % 360 - 180;
        h = p[4] + d * f;
      }
    }
    let battery = p[5];
    const q = M.poses[k + 1];  // the battery drains (or charges) steadily between two poses
    if (q && battery !== null && q[5] !== null && q[1] > p[1]) {
      battery = p[5] + (q[5] - p[5]) * Math.max(0, Math.min(1, (T - p[1]) / (q[1] - p[1])));
    }
    return { k, x: px, y: py, h, battery, holding: p[6] };
  }
  // The zones and their names are SVG elements; the objects, the charges and the blasts (a
  // thousand or more in a big field), the robot's path and the robot are painted on a canvas
  // over them, in the same coordinates (the SVG's viewBox, fitted to the box and centred).
  const INK = {
    uxo: "#ff8c1a", clutter: "#fff", dropped: "#b35900", edge: "#555", examined: "#000",
    destroyed: "#aaa", path: "rgba(21,101,192,.8)", fail: "#c62828", dud: "#999",
    robot: "#0d47a1", holding: "#ff6f00",
  };
  function drawMap() {
    const box = $("map-view");
    const S = M.scene;
    if (!S) {
      box.innerHTML = `<p class="nomap">This log has no map: the default event log does not say where things are. Run the mission with <code>--inspect</code> (or <code>--web</code>) to have it.</p>`;
      $("robot-state").textContent = "";
      return;
    }
    const [x0, y0, x1, y1] = S.bounds;
    const pad = Math.max(x1 - x0, y1 - y0) * 0.03;
    const vb = [x0 - pad, -(y1 + pad), x1 - x0 + 2 * pad, y1 - y0 + 2 * pad];
    const unit = Math.max(vb[2], vb[3]) / 300;  // a pixel, roughly, of a 300-pixel-wide map
    const out = [`<svg xmlns="${NS}" viewBox="${vb.join(" ")}" data-objects="${S.objects.length}"><g transform="scale(1,-1)">`];
    for (const z of S.zones) {
      const [a, b, c, d] = z.area;
      const role = ["field", "parking", "recharge", "drop-off", "safe"].includes(z.role) ? z.role : "other";
      out.push(`<rect class="zone ${role}" x="${a}" y="${b}" width="${c - a}" height="${d - b}"><title>${esc(z.name)} (${esc(z.role)})</title></rect>`);
    }
    out.push(`</g>`);
    for (const z of S.zones) {
      const size = Math.min(unit * 10, (z.area[3] - z.area[1]) * 0.45, (z.area[2] - z.area[0]) / 8);
      out.push(`<text class="zone-label" x="${z.area[0] + size * 0.3}" y="${-z.area[3] + size * 1.1}" font-size="${size}">${esc(z.name)} · ${esc(z.role)}</text>`);
    }
    out.push(`</svg><canvas id="map-marks" width="1" height="1"></canvas>`);
    box.innerHTML = out.join("");
    const rob = robotAt();
    paintMap(S, vb, unit, rob);
    $("robot-state").textContent = rob
      ? `robot at (${fmt(rob.x)}, ${fmt(rob.y)}), heading ${Math.round(rob.h)}°` +
        (rob.battery !== null && rob.battery !== undefined ? `, battery ${fmt(rob.battery)}` : "") +
        (rob.holding ? `, holding a ${rob.holding}` : "")
      : "";
  }
  function paintMap(S, vb, unit, rob) {  // the canvas of the map; what was painted, counted
    const canvas = $("map-marks"), svg = canvas.previousElementSibling;
    const W = svg.clientWidth || 300, H = svg.clientHeight || 300;
    const ratio = window.devicePixelRatio || 1;
    canvas.width = Math.round(W * ratio); canvas.height = Math.round(H * ratio);
    const g = canvas.getContext("2d");
    // the viewBox fitted and centred (preserveAspectRatio xMidYMid meet), y up (scale(1,-1))
    const k = Math.min(W / vb[2], H / vb[3]);
    const ox = (W - vb[2] * k) / 2 - vb[0] * k, oy = (H - vb[3] * k) / 2 - vb[1] * k;
    g.setTransform(ratio * k, 0, 0, -ratio * k, ratio * ox, ratio * oy);
    const px = 1 / k;  // a screen pixel, in the map's units
    // objects as they were at the cursor
    const state = new Map();
    for (const o of S.objects) state.set(o.id, { kind: o.kind, x: o.at[0], y: o.at[1], where: o.where, examined: false });
    for (const c of M.objects) {
      if (c[0] > cursor) break;
      const o = state.get(c[1]);
      if (o) { o.x = c[2]; o.y = c[3]; o.where = c[4]; o.examined = c[5]; }
    }
    const count = { objects: 0, destroyed: 0, armed: 0, blasts: 0, path: 0, robot: 0 };
    const r = Math.max(unit * 2.2, 0.5);
    for (const o of state.values()) {
      if (o.where === "gripper") continue;
      g.beginPath();
      if (o.where === "destroyed") {
        g.moveTo(o.x - r, o.y - r); g.lineTo(o.x + r, o.y + r); g.moveTo(o.x + r, o.y - r); g.lineTo(o.x - r, o.y + r);
        g.strokeStyle = INK.destroyed; g.lineWidth = 0.7 * px; g.stroke();
        count.destroyed++;
      } else {
        g.arc(o.x, o.y, r, 0, 2 * Math.PI);
        g.fillStyle = o.where === "drop-off" ? INK.dropped : (o.kind === "uxo" ? INK.uxo : INK.clutter);
        g.fill();
        g.strokeStyle = o.examined ? INK.examined : INK.edge; g.lineWidth = (o.examined ? 1.4 : 0.7) * px;
        g.stroke();
      }
      count.objects++;
    }
    // charges and blasts
    const T = cursorTime();
    for (const c of M.charges) {
      if (c[0] > cursor) continue;
      const rad = c[5] !== null ? c[5] : S.blast_radius;
      g.beginPath(); g.arc(c[2], c[3], rad, 0, 2 * Math.PI);
      if (c[1] === null || c[1] > cursor) {
        g.setLineDash([4 * px, 3 * px]); g.strokeStyle = INK.fail; g.lineWidth = px; g.stroke(); g.setLineDash([]);
        count.armed++;
      } else {
        const colour = c[4] ? INK.dud : INK.fail;
        g.globalAlpha = T - M.times[c[1]] < 30 ? 0.3 : 0.08; g.fillStyle = colour; g.fill();
        g.globalAlpha = 0.3; g.strokeStyle = colour; g.lineWidth = px; g.stroke(); g.globalAlpha = 1;
        count.blasts++;
      }
    }
    if (rob) {  // the robot's path so far
      g.beginPath();
      g.moveTo(M.poses[0][2], M.poses[0][3]);
      for (let n = 1; n <= rob.k; n++) g.lineTo(M.poses[n][2], M.poses[n][3]);
      g.lineTo(rob.x, rob.y);
      g.strokeStyle = INK.path; g.lineWidth = 1.2 * px; g.stroke();
      count.path = rob.k + 2;
      const s = unit * 7;  // the robot, pointing where it heads
      g.save(); g.translate(rob.x, rob.y); g.rotate(rob.h * Math.PI / 180);
      g.beginPath(); g.moveTo(s, 0); g.lineTo(-s * 0.7, s * 0.6); g.lineTo(-s * 0.7, -s * 0.6); g.closePath();
      g.fillStyle = rob.holding ? INK.holding : INK.robot; g.fill();
      g.strokeStyle = "#fff"; g.lineWidth = px; g.stroke(); g.restore();
      count.robot = 1;
    }
    for (const [name, v] of Object.entries(count)) canvas.dataset[name] = String(v);
  }

  // -------------------------------------------------------------------- the mind
  function list(id, items, render, emptyText) {
    const ul = $(id);
    ul.innerHTML = items.length ? items.map(render).join("") : `<li class="empty">${esc(emptyText)}</li>`;
    const counter = $(id + "-n");
    if (counter) counter.textContent = String(items.length);
  }
  function drawMind() {
    const i = cursor;
    const held = M.beliefs.filter((b) => b[1] <= i && (b[2] === null || b[2] > i));
    held.sort((a, b) => b[1] - a[1]);
    const at = (j) => (j < 0 ? "start" : fmt(M.times[j]) + " s");
    const li = (b) => `<li class="${b[1] === i ? "new" : ""}" data-i="${b[1]}">${esc(b[0])}<span class="when">${at(b[1])}</span></li>`;
    list("policies", held.filter((b) => POLICY.test(b[0])), li, "none");
    list("beliefs", held.filter((b) => !POLICY.test(b[0])), li, "none");
    const ongoing = M.bars.filter((b) => b[4] <= i && (b[5] === null || b[5] > i));
    list("pi", ongoing, (b) => `<li>${esc(b[1])} <span class="when">${esc(M.lanes[b[0]])} since ${fmt(b[2])} s${b[7] ? ", resumed" : ""}</span></li>`, "none");
    const k = lastDecision();
    const dbox = $("decision");
    if (k < 0) {
      list("sigma", [], (a) => a, "no decision yet");
      dbox.innerHTML = `<p class="empty">No p-do-all decision yet.</p>`;
      return;
    }
    const d = M.decisions[k], mind = d[6];
    const sigma = mind ? mind.sigma : d[2];
    list("sigma", sigma, (a) => `<li>${esc(a)}</li>`, "empty");
    $("sigma-note").textContent = mind ? "the acts it decided over, besides Π" : "the acts decided over (Σ ∪ Π: this log has no mind records)";
    const top = new Set(d[3]), stopped = new Set(d[4]);
    const prios = mind ? mind.priorities.concat(mind.ready_first.map((p) => p + " (ready first)")) : d[5];
    const why = mind ? mind.stopped_by : null;
    const rows = d[2].map((a) => {
      const cls = top.has(a) ? "top" : (stopped.has(a) ? "stopped" : "");
      return `<li class="${cls}">${esc(a)}</li>`;
    });
    // a top act that is a part of an act decided over (a cascade's first act)
    for (const a of d[3]) if (!d[2].includes(a)) rows.push(`<li class="top">${esc(a)} <span class="when">first of its cascade</span></li>`);
    let html = `<p>at <a href="#" data-i="${d[1]}" class="goto">${fmt(d[0])} s</a>, over ${d[2].length} act(s): <b>top</b> in bold, <span style="color:var(--stop)">stopped</span> in orange.</p><ul class="terms" id="decision-acts">${rows.join("")}</ul>`;
    html += `<h2>Priorities used <small>(p-higher pairs deduced at NOW)</small></h2>`;
    if (prios === null || prios === undefined) html += `<p class="empty">Not in this log (run with --trace or --inspect).</p>`;
    else html += prios.length ? `<ul class="terms" id="priorities">${prios.map((p) => `<li>${esc(p)}</li>`).join("")}</ul>` : `<p class="empty">none</p>`;
    html += `<h2>Why stopped</h2>`;
    if (!d[4].length) html += `<p class="empty">Nothing was stopped.</p>`;
    else html += `<ul class="terms" id="why-stopped">${d[4].map((s) => {
      const pairs = why ? (why[s] || []) : (prios || []).filter((p) => p.endsWith(" > " + s) && d[3].some((t) => p.startsWith(t + " > ")));
      return `<li class="stopped">${esc(s)}<span class="why">${pairs.length ? "below " + pairs.map(esc).join("; ") : (why ? "below a top act" : "(the priorities are not in this log)")}</span></li>`;
    }).join("")}</ul>`;
    dbox.innerHTML = html;
    dbox.querySelectorAll("a.goto").forEach((a) => a.addEventListener("click", (ev) => { ev.preventDefault(); setCursor(Number(a.dataset.i)); }));
  }

  // -------------------------------------------------------------------- the transcript
  // Only a window of the transcript is in the page (a long log has tens of thousands of lines):
  // the lines around the cursor, more as the transcript is scrolled to either end.
  const WINDOW = 120;
  let currentLine = null, winLo = 0, winHi = 0;
  function lineHtml(n) {
    const l = M.lines[n];
    return `<div class="line voice-${l[2]}" data-n="${n}" data-i="${l[0]}"><span class="t">${fmt(l[1])}</span>${esc(l[3])}</div>`;
  }
  function renderLines(lo, hi) {
    winLo = lo; winHi = hi;
    const out = [];
    for (let n = lo; n < hi; n++) out.push(lineHtml(n));
    $("lines").innerHTML = out.join("");
    currentLine = null;
  }
  function drawTranscript() {
    const L = M.lines.length;
    const n = Math.max(0, lastAtOrBefore(M.lines, cursor, (l) => l[0]));
    renderLines(Math.max(0, n - WINDOW), Math.min(L, n + WINDOW));
  }
  function moreLines() {
    const box = $("transcript"), lines = $("lines"), L = M.lines.length;
    if (box.scrollTop < 40 && winLo > 0) {
      const lo = Math.max(0, winLo - WINDOW), before = lines.scrollHeight;
      const out = [];
      for (let n = lo; n < winLo; n++) out.push(lineHtml(n));
      lines.insertAdjacentHTML("afterbegin", out.join(""));
      winLo = lo;
      box.scrollTop += lines.scrollHeight - before;
    } else if (box.scrollTop + box.clientHeight > box.scrollHeight - 40 && winHi < L) {
      const hi = Math.min(L, winHi + WINDOW), out = [];
      for (let n = winHi; n < hi; n++) out.push(lineHtml(n));
      lines.insertAdjacentHTML("beforeend", out.join(""));
      winHi = hi;
    }
  }
  function markTranscript(scroll) {
    if (currentLine) currentLine.classList.remove("current");
    const n = lastAtOrBefore(M.lines, cursor, (l) => l[0]);
    if (n >= 0 && (n < winLo || n >= winHi)) {
      renderLines(Math.max(0, n - WINDOW), Math.min(M.lines.length, n + WINDOW));
    }
    currentLine = n >= 0 ? $("lines").children[n - winLo] : null;
    if (currentLine) {
      currentLine.classList.add("current");
      if (scroll) currentLine.scrollIntoView({ block: "center" });
    }
    const ans = $("answers");
    if (ans) {
      const inputs = M.lines.filter((l) => l[2] === "input");
      const from = inputs.length ? inputs[inputs.length - 1][0] : M.n;
      ans.textContent = M.lines.filter((l) => l[0] > from && l[2] === "agent").slice(0, 6).map((l) => l[3]).join(" ");
    }
  }

  // -------------------------------------------------------------------- the whole
  function header() {
    $("title").textContent = M.title || (M.scene && M.scene.name) || "event log";
    const st = $("status");
    if (M.end) { st.textContent = M.end.status; st.className = "status " + M.end.status; }
    else { st.textContent = window.UXO_LIVE ? "running" : "no end record"; st.className = "status"; }
  }
  function draw(model) {
    M = model;
    cursor = follow ? M.n - 1 : Math.min(cursor, M.n - 1);
    header();
    drawTimeline();
    drawTranscript();
    setCursor(cursor);
  }
  function keys(ev) {
    if (ev.target && ev.target.tagName === "INPUT") return;
    const lines = M.lines;
    if (ev.key === "ArrowRight" || ev.key === "ArrowLeft") {
      const n = lastAtOrBefore(lines, cursor, (l) => l[0]);
      const m = ev.key === "ArrowRight" ? Math.min(lines.length - 1, n + 1) : Math.max(0, n - (lines[n] && lines[n][0] === cursor ? 1 : 0));
      if (lines[m]) setCursor(lines[m][0]);
      ev.preventDefault();
    } else if (ev.key === "PageDown" || ev.key === "PageUp") {
      stepDecision(ev.key === "PageDown" ? 1 : -1); ev.preventDefault();
    } else if (ev.key === "Home") { setCursor(0); } else if (ev.key === "End") { setCursor(M.n - 1); }
  }
  function stepDecision(dir) {
    const k = lastDecision();
    const j = dir > 0 ? k + 1 : (k >= 0 && M.decisions[k][1] === cursor ? k - 1 : k);
    if (j >= 0 && j < M.decisions.length) setCursor(M.decisions[j][1]);
  }
  // The page holds the model in a compact form (uxo.report.page.compact_model), in two parts:
  // the first (before this script) is what the timeline and the map need, drawn at once; the
  // rest (after it: the transcript and the beliefs) is read and drawn once that is on screen.
  function unpackTimes(times) {
    if (Array.isArray(times)) return times;
    const runs = times.runs, out = [];
    for (let k = 0; k < runs.length; k += 2) for (let c = 0; c < runs[k + 1]; c++) out.push(runs[k]);
    return out;
  }
  function unpackLines(lines, times) {
    if (Array.isArray(lines)) return lines;
    const rows = lines.rows, kinds = lines.kinds, texts = lines.texts, out = new Array(rows.length / 3);
    for (let k = 0, n = 0; k < rows.length; k += 3, n++) out[n] = [rows[k], times[rows[k]], kinds[rows[k + 1]], texts[rows[k + 2]]];
    return out;
  }
  function unpackPoses(poses, times) {
    if (Array.isArray(poses)) return poses;
    const rows = poses.rows, held = poses.holding, mv = poses.moving, out = new Array(rows.length / 6);
    for (let k = 0, n = 0; k < rows.length; k += 6, n++) {
      out[n] = [rows[k], times[rows[k]], rows[k + 1], rows[k + 2], rows[k + 3], rows[k + 4],
        rows[k + 5] < 0 ? null : held[rows[k + 5]], null, null, null, null];
    }
    for (let k = 0; k < mv.length; k += 5) {
      const p = out[mv[k]];
      p[7] = mv[k + 1]; p[8] = mv[k + 2]; p[9] = mv[k + 3]; p[10] = mv[k + 4];
    }
    return out;
  }
  function drawFirst(first) {  // the timeline and the map, at the last record
    M = Object.assign({ lines: [], beliefs: [] }, first);
    M.times = unpackTimes(first.times);
    M.poses = unpackPoses(first.poses || [], M.times);
    cursor = M.n - 1;
    cursorT = cursor >= 0 ? M.times[cursor] : 0;
    header();
    drawTimeline();
    drawCursor();
    drawMap();
  }
  function drawRest(rest) {  // the transcript and the mind
    const { minds, ...more } = rest;
    Object.assign(M, more);
    if (minds) M.decisions.forEach((d, k) => { d[6] = minds[k] === undefined ? null : minds[k]; });
    M.lines = unpackLines(rest.lines || [], M.times);
    M.beliefs = rest.beliefs || [];
    drawTranscript();
    setCursor(cursor);
  }
  function start() {
    const timing = { start: performance.now(), parse: 0, first: null, painted: null, ready: null, draw: 0 };
    window.inspector = {
      model: () => M, cursor: () => cursor, time: () => cursorT, setCursor,
      setTime: (t) => setCursor(indexAtTime(t), { t }),
      drawn: () => drawn, barAt, markAt, x: (t) => x(t),
      parts: { draw: () => draw(M), lines: drawTranscript, timeline: drawTimeline, cursor: drawCursor, map: drawMap, mind: drawMind, transcript: markTranscript },
      timing, ready: false,
    };
    $("lines").addEventListener("click", (ev) => {
      const el = ev.target.closest(".line");
      if (el) setCursor(Number(el.dataset.i), { fromTranscript: true });
    });
    $("transcript").addEventListener("scroll", moreLines);
    $("prev-decision").addEventListener("click", () => { if (M) stepDecision(-1); });
    $("next-decision").addEventListener("click", () => { if (M) stepDecision(1); });
    $("zoom").addEventListener("input", (ev) => { zoom = Number(ev.target.value); if (M) { drawTimeline(); drawCursor(); } });
    document.addEventListener("keydown", (ev) => { if (M) keys(ev); });
    window.addEventListener("resize", () => { if (M) { drawTimeline(); drawCursor(); drawMap(); } });
    const embedded = $("model");
    if (window.UXO_LIVE || !embedded || !embedded.textContent.trim()) {
      timing.ready = performance.now();
      window.inspector.ready = true;
      if (window.UXO_LIVE) live();
      return;
    }
    let t = performance.now();
    const first = JSON.parse(embedded.textContent);
    timing.parse = performance.now() - t;
    t = performance.now();
    drawFirst(first);
    timing.first = performance.now();
    timing.draw = timing.first - t;
    const rest = () => {
      let t2 = performance.now();
      const more = $("model-rest");
      const r = more && more.textContent.trim() ? JSON.parse(more.textContent) : {};
      timing.parse += performance.now() - t2;
      t2 = performance.now();
      drawRest(r);
      timing.ready = performance.now();
      timing.draw += timing.ready - t2;
      window.inspector.ready = true;
    };
    // after the frame that shows the first draw (a task queued from its animation frame runs
    // once that frame is painted), and once the rest of the page is read
    requestAnimationFrame(() => setTimeout(() => {
      timing.painted = performance.now();
      if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", rest);
      else rest();
    }, 0));
  }

  // -------------------------------------------------------------------- live
  function live() {
    let busy = false;
    const poll = () => {
      if (busy) return;
      busy = true;
      fetch(`model.json?n=${M ? M.n : -1}${M && M.end ? "&end=1" : ""}`, { cache: "no-store" })
        .then((r) => (r.status === 200 ? r.json() : null))
        .then((m) => { if (m) draw(m); $("live-state").textContent = "live"; })
        .catch(() => { $("live-state").textContent = "the run is over (the server is gone)"; })
        .finally(() => { busy = false; });
    };
    setInterval(poll, 400);
    poll();
    const form = $("tell");
    form.hidden = false;
    $("answers").hidden = false;
    form.addEventListener("submit", (ev) => {
      ev.preventDefault();
      const box = $("say");
      const text = box.value.trim();
      if (!text) return;
      box.value = "";
      follow = true;
      fetch("tell", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify({ text }) })
        .then((r) => r.json()).then((r) => { if (!r.ok) $("answers").textContent = r.error || "not taken"; poll(); });
    });
  }
  start();  // the elements it needs are before this script; the model's rest is read later
})();
