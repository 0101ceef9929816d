// trackd live map: draws /site.json and the /events stream (Server-Sent Events carrying the
// JSON objects of docs/output-format.md, plus APS). Plain browser JavaScript, no build step.
"use strict";

const TRAIL = 20;        // real-time positions kept per entity (the trail)
const PATH = 120;        // smoothed positions kept per entity (the path)
const AP_FRESH_S = 10;   // an AP heard within this is shown as live

const params = new URLSearchParams(location.search);
const token = params.get("token");
const state = {
  site: null, floor: 0, connected: false, positions: 0, t: null, errors: 0,
  entities: new Map(),   // name -> {rt: [{x,y,t}], sm: [{x,y,t}], room, floor, color}
  aps: new Map(),        // id -> {last, frames}
};
const canvas = document.getElementById("map");
const ctx = canvas.getContext("2d");
let dirty = true;

function withToken(url) {
  return token ? url + (url.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token) : url;
}

window.addEventListener("error", () => { state.errors++; document.body.dataset.errors = state.errors; });

// Colours by order of appearance, a golden angle apart: neighbours in the list differ most.
function colorOf(index) {
  return `hsl(${(215 + index * 137.5) % 360}, 70%, 42%)`;
}

// ---- geometry: site metres to canvas pixels (y north is up) ----
function bounds(site, floor) {
  const b = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
  const add = (p) => {
    b.x0 = Math.min(b.x0, p[0]); b.y0 = Math.min(b.y0, p[1]);
    b.x1 = Math.max(b.x1, p[0]); b.y1 = Math.max(b.y1, p[1]);
  };
  const f = (site.floors || [])[floor];
  if (f) f.outline.forEach(add);
  (site.rooms || []).filter((r) => r.floor === floor).forEach((r) => r.poly.forEach(add));
  (site.walls || []).filter((w) => w.floor === floor).forEach((w) => { add(w.a); add(w.b); });
  (site.aps || []).filter((a) => a.floor === floor).forEach((a) => add([a.x, a.y]));
  if (!isFinite(b.x0)) return { x0: 0, y0: 0, x1: 10, y1: 10 };
  return b;
}

function view() {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const b = state.site ? bounds(state.site, state.floor) : { x0: 0, y0: 0, x1: 10, y1: 10 };
  const pad = 24;
  const s = Math.min((w - 2 * pad) / Math.max(b.x1 - b.x0, 1), (h - 2 * pad) / Math.max(b.y1 - b.y0, 1));
  const ox = pad + ((w - 2 * pad) - s * (b.x1 - b.x0)) / 2, oy = pad + ((h - 2 * pad) - s * (b.y1 - b.y0)) / 2;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { s, px: (x) => ox + (x - b.x0) * s, py: (y) => oy + (b.y1 - y) * s };
}

function poly(v, pts) {
  ctx.beginPath();
  pts.forEach((p, i) => (i ? ctx.lineTo(v.px(p[0]), v.py(p[1])) : ctx.moveTo(v.px(p[0]), v.py(p[1]))));
  ctx.closePath();
}

function centroid(pts) {
  let x = 0, y = 0;
  pts.forEach((p) => { x += p[0]; y += p[1]; });
  return [x / pts.length, y / pts.length];
}

function apClass(ap) {
  if (!ap || ap.last === undefined) return "never";
  return state.t !== null && state.t - ap.last <= AP_FRESH_S ? "ok" : "stale";
}

const AP_COLORS = { ok: "#1f7a3a", stale: "#c98a12", never: "#9aa3b0" };

function drawPlan(v) {
  const site = state.site, fl = state.floor;
  const f = (site.floors || [])[fl];
  if (f && f.outline.length) {
    poly(v, f.outline);
    ctx.fillStyle = "#fafbfc";
    ctx.fill();
  }
  ctx.font = "12px system-ui, sans-serif";
  for (const r of (site.rooms || []).filter((q) => q.floor === fl)) {
    poly(v, r.poly);
    ctx.fillStyle = "rgba(42, 111, 219, 0.05)";
    ctx.fill();
  }
  for (const o of (site.obstacles || []).filter((q) => q.floor === fl)) {
    poly(v, o.poly);
    ctx.fillStyle = "#dfe3e8";
    ctx.fill();
  }
  ctx.lineCap = "round";
  ctx.strokeStyle = "#3b4452";
  ctx.lineWidth = 2;
  for (const w of (site.walls || []).filter((q) => q.floor === fl)) {
    ctx.beginPath();
    ctx.moveTo(v.px(w.a[0]), v.py(w.a[1]));
    ctx.lineTo(v.px(w.b[0]), v.py(w.b[1]));
    ctx.stroke();
  }
  // Doors: the opening in the wall, drawn over it.
  ctx.strokeStyle = "#fafbfc";
  ctx.lineWidth = 4;
  for (const d of (site.doors || []).filter((q) => q.floor === fl)) {
    ctx.beginPath();
    ctx.moveTo(v.px(d.a[0]), v.py(d.a[1]));
    ctx.lineTo(v.px(d.b[0]), v.py(d.b[1]));
    ctx.stroke();
  }
  ctx.fillStyle = "#7a8494";
  ctx.textAlign = "center";
  for (const r of (site.rooms || []).filter((q) => q.floor === fl)) {
    const c = centroid(r.poly);
    ctx.fillText(r.name, v.px(c[0]), v.py(c[1]));
  }
  for (const a of (site.aps || []).filter((q) => q.floor === fl)) {
    ctx.fillStyle = AP_COLORS[apClass(state.aps.get(a.id))];
    ctx.fillRect(v.px(a.x) - 4, v.py(a.y) - 4, 8, 8);
  }
  // Stairs and lifts: their ends on this floor, named.
  ctx.strokeStyle = "#7b3fa0";
  ctx.fillStyle = "#7b3fa0";
  ctx.lineWidth = 1.5;
  ctx.textAlign = "left";
  for (const c of site.connectors || []) {
    for (const [p, f] of [[c.a, c.floor_a], [c.b, c.floor_b]]) {
      if (f !== fl) continue;
      ctx.strokeRect(v.px(p[0]) - 5, v.py(p[1]) - 5, 10, 10);
      ctx.fillText(c.name, v.px(p[0]) + 7, v.py(p[1]) + 4);
    }
  }
}

function line(v, pts, color, width, dash, alpha) {
  if (pts.length < 2) return;
  ctx.save();
  ctx.globalAlpha = alpha;
  ctx.strokeStyle = color;
  ctx.lineWidth = width;
  ctx.setLineDash(dash);
  ctx.beginPath();
  pts.forEach((p, i) => (i ? ctx.lineTo(v.px(p.x), v.py(p.y)) : ctx.moveTo(v.px(p.x), v.py(p.y))));
  ctx.stroke();
  ctx.restore();
}

function draw() {
  dirty = false;
  const v = view();
  ctx.clearRect(0, 0, canvas.clientWidth, canvas.clientHeight);
  if (state.site) drawPlan(v);
  ctx.font = "bold 12px system-ui, sans-serif";
  ctx.textAlign = "left";
  for (const [name, e] of state.entities) {
    if (e.floor !== state.floor) continue;
    line(v, e.sm, e.color, 2, [6, 4], 0.8);
    line(v, e.rt, e.color, 3, [], 0.35);
    const p = e.rt[e.rt.length - 1] || e.sm[e.sm.length - 1];
    if (!p) continue;
    ctx.fillStyle = e.color;
    ctx.beginPath();
    ctx.arc(v.px(p.x), v.py(p.y), 7, 0, 2 * Math.PI);
    ctx.fill();
    ctx.strokeStyle = "#fff";
    ctx.lineWidth = 2;
    ctx.stroke();
    ctx.fillStyle = "#1d2430";
    ctx.fillText(name, v.px(p.x) + 10, v.py(p.y) - 8);
  }
}

function frame() {
  if (dirty) draw();
  requestAnimationFrame(frame);
}

// ---- the side panel: the same state as text, and as data attributes ----
function fmt(v) { return v.toFixed(1); }

function panel() {
  const ul = document.getElementById("entities");
  for (const [name, e] of state.entities) {
    let li = ul.querySelector(`li[data-entity="${CSS.escape(name)}"]`);
    if (!li) {
      li = document.createElement("li");
      li.dataset.entity = name;
      li.innerHTML = '<span class="chip"></span><span class="name"></span><span class="age"></span><span class="where"></span>';
      li.querySelector(".chip").style.background = e.color;
      li.querySelector(".name").textContent = name;
      ul.appendChild(li);
    }
    const p = e.rt[e.rt.length - 1] || e.sm[e.sm.length - 1];
    li.dataset.x = p.x;
    li.dataset.y = p.y;
    li.dataset.n = e.n;
    li.dataset.room = e.room || "";
    li.querySelector(".where").textContent = `${e.room || "(no room)"}  ${fmt(p.x)}, ${fmt(p.y)} m`;
    li.querySelector(".age").textContent = state.t !== null ? `${Math.max(0, state.t - p.t).toFixed(0)} s` : "";
  }
  const apl = document.getElementById("aps");
  const ids = state.site ? state.site.aps.map((a) => a.id) : [...state.aps.keys()];
  let ok = 0;
  apl.replaceChildren(...ids.map((id) => {
    const li = document.createElement("li");
    const ap = state.aps.get(id);
    li.className = apClass(ap);
    if (li.className === "ok") ok++;
    li.textContent = id;
    li.title = ap && ap.last !== undefined ? `heard ${fmt(state.t - ap.last)} s ago, ${ap.frames} frames` : "never heard";
    return li;
  }));
  document.getElementById("ap-summary").textContent = `${ok} of ${ids.length} heard in the last ${AP_FRESH_S} s`;
  document.getElementById("clock").textContent = state.t !== null ? new Date(state.t * 1000).toISOString().slice(11, 19) + " UTC" : "";
  const b = document.body.dataset;
  b.connected = state.connected ? "1" : "0";
  b.positions = state.positions;
  b.entities = state.entities.size;
}

function setConnected(on) {
  state.connected = on;
  const c = document.getElementById("conn");
  c.className = "conn " + (on ? "on" : "off");
  c.textContent = on ? "live" : "reconnecting";
  document.body.dataset.connected = on ? "1" : "0";
}

// ---- the event stream ----
function onPosition(m) {
  if (m.x === undefined || m.y === undefined) return;
  let e = state.entities.get(m.entity);
  if (!e) {
    e = { rt: [], sm: [], room: "", floor: 0, color: colorOf(state.entities.size), n: 0 };
    state.entities.set(m.entity, e);
  }
  const list = m.kind === "smoothed" ? e.sm : e.rt;
  list.push({ x: m.x, y: m.y, t: m.t });
  if (list.length > (m.kind === "smoothed" ? PATH : TRAIL)) list.shift();
  if (m.kind !== "smoothed" || e.rt.length === 0) {
    e.room = m.room || "";
    e.floor = m.floor || 0;
  }
  e.n++;
  state.positions++;
}

function onMessage(ev) {
  const m = JSON.parse(ev.data);
  if (m.t !== undefined && (state.t === null || m.t > state.t)) state.t = m.t;
  if (m.class === "POSITION") onPosition(m);
  else if (m.class === "APS") for (const a of m.aps) state.aps.set(a.id, { last: a.last, frames: a.frames });
  else if (m.class === "VERSION") setConnected(true);
  dirty = true;
}

function connect() {
  const es = new EventSource(withToken("events"));
  es.onmessage = onMessage;
  es.onopen = () => setConnected(true);
  es.onerror = () => setConnected(false); // EventSource reconnects by itself
}

function floors(site) {
  const sel = document.getElementById("floor");
  const fl = site.floors || [];
  sel.hidden = fl.length < 2;
  sel.replaceChildren(...fl.map((f, i) => new Option(f.name || `floor ${i}`, i)));
  sel.onchange = () => { state.floor = Number(sel.value); dirty = true; };
}

async function start() {
  try {
    const r = await fetch(withToken("site.json"));
    if (r.ok) {
      state.site = await r.json();
      document.getElementById("site-name").textContent = state.site.name;
      floors(state.site);
    } else if (r.status !== 404) {
      console.error(`site.json: HTTP ${r.status}`);
    }
  } catch (err) {
    console.error("site.json:", err);
  }
  connect();
  window.addEventListener("resize", () => { dirty = true; });
  setInterval(panel, 500);
  requestAnimationFrame(frame);
}

// For scripts and tests: the page's state as plain data.
window.trkState = () => ({
  connected: state.connected, positions: state.positions, t: state.t, errors: state.errors,
  entities: Object.fromEntries([...state.entities].map(([k, e]) => [k, {
    rt: e.rt.length, sm: e.sm.length, room: e.room, n: e.n,
    last: e.rt[e.rt.length - 1] || e.sm[e.sm.length - 1] }])),
  aps_heard: [...state.aps.values()].filter((a) => a.last !== undefined).length,
});

start();
