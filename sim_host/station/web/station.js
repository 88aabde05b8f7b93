// dp-station's page: plan view, numbers, thrusters, alerts, commands, trends and replay, fed by
// the station's Server-Sent Events (live: every status cycle; full: once a second with the trail
// and trends). No framework, no network but the station. window.dpStation holds what was last
// received and drawn (the browser tests read it beside the canvas pixels).
'use strict';

const dpStation = { vessel: null, live: null, history: null, render: {}, events: 0 };
window.dpStation = dpStation;

const $ = (id) => document.getElementById(id);
const fmt = (v, d = 1) => (v === null || v === undefined || Number.isNaN(v) ? '-' : Number(v).toFixed(d));
const RAD = Math.PI / 180;

function message(text) { $('message').textContent = text; }

async function post(path, body) {
  const res = await fetch(path, {
    method: 'POST', credentials: 'same-origin',
    headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
  });
  let data = {};
  try { data = await res.json(); } catch (e) { data = {}; }
  return { status: res.status, data };
}

// ---- plan view -------------------------------------------------------------------------------
// NED of the datum to canvas pixels: north up, east right, centred on the setpoint (or the ship).
function planTransform(live, history, w, h) {
  const est = live.estimate, sp = live.setpoint;
  const c = sp.valid ? { n: sp.north_m, e: sp.east_m } : est.valid ? { n: est.north_m, e: est.east_m } : { n: 0, e: 0 };
  let radius = dpStation.vessel ? dpStation.vessel.length_overall_m : 50;
  const reach = (n, e) => { radius = Math.max(radius, Math.hypot(n - c.n, e - c.e)); };
  if (est.valid) reach(est.north_m, est.east_m);
  if (history) for (const p of history.trail) reach(p[1], p[2]);
  radius *= 1.25;
  const s = (Math.min(w, h) / 2) / radius;
  return { c, s, px: (n, e) => [w / 2 + (e - c.e) * s, h / 2 - (n - c.n) * s] };
}

function niceLength(m) {
  const p = Math.pow(10, Math.floor(Math.log10(m)));
  for (const k of [5, 2, 1]) if (k * p <= m) return k * p;
  return p;
}

function drawArrow(g, x0, y0, x1, y1, color, filled) {
  const a = Math.atan2(y1 - y0, x1 - x0), len = Math.hypot(x1 - x0, y1 - y0);
  if (len < 2) return;
  g.strokeStyle = color; g.fillStyle = color; g.lineWidth = filled ? 3 : 1.5;
  g.beginPath(); g.moveTo(x0, y0); g.lineTo(x1, y1); g.stroke();
  const hl = Math.min(10, len / 2);
  g.beginPath(); g.moveTo(x1, y1);
  g.lineTo(x1 - hl * Math.cos(a - 0.4), y1 - hl * Math.sin(a - 0.4));
  g.lineTo(x1 - hl * Math.cos(a + 0.4), y1 - hl * Math.sin(a + 0.4));
  g.closePath(); if (filled) g.fill(); else g.stroke();
}

function drawPlan() {
  const cv = $('plan-view'), g = cv.getContext('2d'), w = cv.width, h = cv.height;
  const live = dpStation.live, v = dpStation.vessel;
  g.fillStyle = '#0a2438'; g.fillRect(0, 0, w, h);
  if (!live || !v) return;
  const T = planTransform(live, dpStation.history, w, h);
  const r = { scale_px_per_m: T.s, center_n: T.c.n, center_e: T.c.e, ship_px: null, setpoint_px: null, trail_px: [] };
  // range rings every scale-bar length
  const bar = niceLength((w / 4) / T.s);
  g.strokeStyle = '#1c3a52'; g.lineWidth = 1;
  for (let k = 1; k * bar * T.s < w; ++k) { g.beginPath(); g.arc(w / 2, h / 2, k * bar * T.s, 0, 2 * Math.PI); g.stroke(); }
  // footprint trail
  if (dpStation.history && dpStation.history.trail.length > 1) {
    g.strokeStyle = '#4fc3f7'; g.lineWidth = 2; g.beginPath();
    dpStation.history.trail.forEach((p, i) => {
      const [x, y] = T.px(p[1], p[2]); r.trail_px.push([x, y]);
      if (i === 0) g.moveTo(x, y); else g.lineTo(x, y);
    });
    g.stroke();
  }
  // ship: outline at true scale (at least 60 px long so that a far view still shows her heading)
  const ss = Math.max(T.s, 60 / v.length_overall_m);
  const body = (psi, x, y) => [x * Math.cos(psi) - y * Math.sin(psi), x * Math.sin(psi) + y * Math.cos(psi)];
  const hull = (L, B) => [[L / 2, 0], [L / 2 - B, B / 2], [-L / 2, B / 2], [-L / 2, -B / 2], [L / 2 - B, -B / 2]];
  const drawHull = (n, e, psi, fill, stroke) => {
    const [cx, cy] = T.px(n, e);
    g.beginPath();
    hull(v.length_overall_m, v.beam_m).forEach(([x, y], i) => {
      const [dn, de] = body(psi, x, y); const px = cx + de * ss, py = cy - dn * ss;
      if (i === 0) g.moveTo(px, py); else g.lineTo(px, py);
    });
    g.closePath();
    if (fill) { g.fillStyle = fill; g.fill(); }
    if (stroke) { g.strokeStyle = stroke; g.lineWidth = 2; g.stroke(); }
    return [cx, cy];
  };
  if (live.setpoint.valid) {
    r.setpoint_px = drawHull(live.setpoint.north_m, live.setpoint.east_m, live.setpoint.heading_deg * RAD, null, '#ffd166');
    const [x, y] = r.setpoint_px;
    g.strokeStyle = '#ffd166'; g.beginPath(); g.moveTo(x - 8, y); g.lineTo(x + 8, y); g.moveTo(x, y - 8); g.lineTo(x, y + 8); g.stroke();
  }
  if (live.estimate.valid) {
    const psi = live.estimate.heading_deg * RAD;
    r.ship_px = drawHull(live.estimate.north_m, live.estimate.east_m, psi, '#f4f4f4', '#9fb3c8');
    r.heading_deg = live.estimate.heading_deg;
    // thrust arrows: at each unit, along its thrust; length sqrt(|ratio|) x 0.6 L, so that the
    // few per cent a unit gives in station keeping still shows (rated thrust: 0.6 L)
    const [cx, cy] = r.ship_px;
    const unit = 0.6 * v.length_overall_m * ss;
    v.thrusters.forEach((t, k) => {
      const th = live.thrusters[k]; if (!th) return;
      const [dn, de] = body(psi, t.x_m, t.y_m); const x0 = cx + de * ss, y0 = cy - dn * ss;
      const arrow = (ratio, az_deg, color, filled) => {
        if (ratio === null) return;
        const a = psi + (t.type === 'azimuth' ? az_deg : t.direction_deg) * RAD;
        const len = Math.sign(ratio) * Math.sqrt(Math.abs(ratio)) * unit;
        drawArrow(g, x0, y0, x0 + Math.sin(a) * len, y0 - Math.cos(a) * len, color, filled);
      };
      if (th.command.seen) arrow(th.command.ratio, th.command.azimuth_deg, '#ff9f43', false);
      if (th.feedback.seen) arrow(th.feedback.ratio, th.feedback.azimuth_deg, '#7bed9f', true);
    });
  }
  // north arrow and scale bar
  g.fillStyle = '#d8e0e8'; g.font = '12px sans-serif';
  drawArrow(g, 24, 50, 24, 18, '#d8e0e8', true); g.fillText('N', 20, 64);
  const bx = 20, by = h - 20; g.strokeStyle = '#d8e0e8'; g.lineWidth = 2;
  g.beginPath(); g.moveTo(bx, by); g.lineTo(bx + bar * T.s, by); g.moveTo(bx, by - 5); g.lineTo(bx, by + 5);
  g.moveTo(bx + bar * T.s, by - 5); g.lineTo(bx + bar * T.s, by + 5); g.stroke();
  g.fillText(bar + ' m (rings every ' + bar + ' m)', bx, by - 8);
  // wind: where it blows to, from the anemometer on the sensor bus (apparent wind turned to north
  // with the heading)
  const wd = live.wind;
  if (wd && wd.valid && wd.from_north_deg !== null) {
    const to = (wd.from_north_deg + 180) * RAD, cx = w - 50, cy = 50, len = 18 + Math.min(wd.speed_m_s, 30);
    g.strokeStyle = '#5c7a94'; g.beginPath(); g.arc(cx, cy, 32, 0, 2 * Math.PI); g.stroke();
    drawArrow(g, cx - Math.sin(to) * len / 2, cy + Math.cos(to) * len / 2, cx + Math.sin(to) * len / 2, cy - Math.cos(to) * len / 2, '#d8e0e8', true);
    g.fillStyle = '#d8e0e8';
    g.fillText('wind ' + fmt(wd.speed_m_s, 1) + ' m/s from ' + fmt(wd.from_north_deg, 0) + '\u00b0', w - 150, 98);
    r.wind = { from_north_deg: wd.from_north_deg, speed_m_s: wd.speed_m_s, center_px: [cx, cy] };
  } else {
    g.fillText(wd && wd.source === 'sensor bus' ? 'wind: no anemometer data' : 'wind: no sensor bus', w - 150, 98);
  }
  // the observer's bias (DpEnvironment): current, wave drift and model error, as a force
  const env = live.environment;
  if (env && env.valid && env.towards_deg !== null) {
    const to = env.towards_deg * RAD, cx = w - 50, cy = h - 70, len = 18 + Math.min(env.force_kN / 5, 30);
    g.strokeStyle = '#5c7a94'; g.beginPath(); g.arc(cx, cy, 32, 0, 2 * Math.PI); g.stroke();
    drawArrow(g, cx - Math.sin(to) * len / 2, cy + Math.cos(to) * len / 2, cx + Math.sin(to) * len / 2, cy - Math.cos(to) * len / 2, '#4fc3f7', true);
    g.fillStyle = '#d8e0e8';
    g.fillText('current + waves ' + fmt(env.force_kN, 0) + ' kN to ' + fmt(env.towards_deg, 0) + '\u00b0', w - 200, h - 22);
    g.fillText('(observer bias)', w - 200, h - 8);
    r.environment = { towards_deg: env.towards_deg, force_kN: env.force_kN, center_px: [cx, cy] };
  } else {
    g.fillText('current: no estimate', w - 150, h - 8);
  }
  dpStation.render = r;
  dpStation.render.frames_drawn = (dpStation.render.frames_drawn || 0) + 1;
}

// ---- trends ----------------------------------------------------------------------------------
function drawTrend(id, t, series, unit) {
  const cv = $(id), g = cv.getContext('2d'), w = cv.width, h = cv.height;
  g.fillStyle = '#0d1b26'; g.fillRect(0, 0, w, h);
  if (!t || t.length < 2) { g.fillStyle = '#8fa0b0'; g.fillText('no data yet', 10, 20); return; }
  let lo = Infinity, hi = -Infinity;
  for (const s of series) for (const y of s.data) if (y !== null) { lo = Math.min(lo, y); hi = Math.max(hi, y); }
  if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
  if (hi - lo < 1e-6) { hi += 0.5; lo -= 0.5; }
  const t0 = t[t.length - 1] - 600, t1 = t[t.length - 1];
  const X = (x) => 40 + (x - t0) / (t1 - t0) * (w - 50), Y = (y) => h - 18 - (y - lo) / (hi - lo) * (h - 30);
  g.strokeStyle = '#26323c'; g.beginPath(); g.moveTo(40, Y(lo)); g.lineTo(w - 10, Y(lo)); g.stroke();
  if (lo < 0 && hi > 0) { g.beginPath(); g.moveTo(40, Y(0)); g.lineTo(w - 10, Y(0)); g.stroke(); }
  series.forEach((s, k) => {
    g.strokeStyle = s.color; g.lineWidth = 1.5; g.beginPath(); let pen = false;
    s.data.forEach((y, i) => { if (y === null) { pen = false; return; } const x = X(t[i]), yy = Y(y); if (pen) g.lineTo(x, yy); else g.moveTo(x, yy); pen = true; });
    g.stroke(); g.fillStyle = s.color; g.fillText(s.label, 50 + 90 * k, 12);
  });
  g.fillStyle = '#8fa0b0'; g.fillText(fmt(hi, 2) + ' ' + unit, 2, 22); g.fillText(fmt(lo, 2), 2, h - 18);
  g.fillText('-10 min', 40, h - 4); g.fillText('now', w - 30, h - 4);
}

function drawTrends() {
  const tr = dpStation.history && dpStation.history.trends; if (!tr) return;
  drawTrend('trend-position', tr.time_s, [{ data: tr.position_error_m, color: '#4fc3f7', label: 'position error' }], 'm');
  drawTrend('trend-heading', tr.time_s, [{ data: tr.heading_error_deg, color: '#ffd166', label: 'heading error' }], 'deg');
  drawTrend('trend-thrust', tr.time_s, [
    { data: tr.surge_kN, color: '#7bed9f', label: 'surge kN' },
    { data: tr.sway_kN, color: '#ff9f43', label: 'sway kN' },
    { data: tr.yaw_kNm.map((y) => (y === null ? null : y / 10)), color: '#d980fa', label: 'yaw 10 kNm' }], 'kN');
}

// ---- tables and controls ---------------------------------------------------------------------
// A table is rebuilt only when what it shows changed: a button in it must not be replaced ten
// times a second under the operator's pointer (a click whose press and release land on two
// different elements is lost).
function setRows(tbody, rows, key) {
  if (tbody.dataset.key === key) return;
  tbody.dataset.key = key;
  tbody.replaceChildren(...rows.map(({ cells, cls }) => {
    const tr = document.createElement('tr'); if (cls) tr.className = cls;
    for (const c of cells) { const td = document.createElement('td'); if (c instanceof Node) td.appendChild(c); else td.textContent = c; tr.appendChild(td); }
    return tr;
  }));
}

function renderPanel() {
  const L = dpStation.live; if (!L) return;
  const mode = $('mode'); mode.textContent = L.status.mode;
  mode.className = 'badge ' + (L.status.mode === 'DP' ? 'dp' : L.status.mode === 'DP DEGRADED' ? 'degraded' : 'standby');
  $('source').textContent = L.source === 'replay' ? 'REPLAY' : 'LIVE ' + L.bus.name;
  $('n-pos-err').textContent = L.error ? fmt(L.error.position_m, 2) + ' m (N ' + fmt(L.error.north_m, 2) + ', E ' + fmt(L.error.east_m, 2) + ')' : '-';
  $('n-hdg-err').textContent = L.error ? fmt(L.error.heading_deg, 2) + ' deg' : '-';
  $('n-est').textContent = L.estimate.valid ? fmt(L.estimate.north_m) + ' m N, ' + fmt(L.estimate.east_m) + ' m E, ' + fmt(L.estimate.heading_deg) + ' deg' : 'no estimate';
  $('n-sp').textContent = L.setpoint.valid ? fmt(L.setpoint.north_m) + ' m N, ' + fmt(L.setpoint.east_m) + ' m E, ' + fmt(L.setpoint.heading_deg) + ' deg' : '-';
  $('n-thrust').textContent = fmt(L.thrust.surge_kN) + ' kN / ' + fmt(L.thrust.sway_kN) + ' kN / ' + fmt(L.thrust.yaw_kNm, 0) + ' kN m';
  const sat = Object.entries(L.status.saturated).filter(([, on]) => on).map(([k]) => k);
  $('n-sat').textContent = sat.length ? sat.join(', ') : 'none';
  $('n-cycle').textContent = L.cycle.valid ? fmt(L.cycle.cycle_time_p99_us, 0) + ' us (lateness ' + fmt(L.cycle.lateness_p99_us, 0) + ' us, overruns ' + L.cycle.overruns + ')' : '-';
  $('n-bus').textContent = L.bus.name + ' ' + L.bus.state + ', ' + L.bus.rx_frames + ' frames, E2E rejected ' + L.counters.e2e_rejected;
  $('n-dpfw').textContent = (L.dpfw.alive ? 'alive' : 'SILENT') + ', version ' + (L.dpfw.version || 'unknown');
  const v = dpStation.vessel;
  const thrusterRows = L.thrusters.map((t, k) => ({
    cells: [String(t.index), v ? v.thrusters[k].type : '-', t.command.seen ? fmt(100 * t.command.ratio, 0) : '-',
      t.feedback.seen ? fmt(100 * t.feedback.ratio, 0) : '-',
      t.feedback.seen && v && v.thrusters[k].type === 'azimuth' ? fmt(t.feedback.azimuth_deg, 0) + ' deg' : '-',
      !t.feedback.seen ? 'no feedback' : t.feedback.fault ? 'FAULT' : t.feedback.ready ? 'ready' : 'not ready'],
  }));
  setRows($('thrusters').tBodies[0], thrusterRows, JSON.stringify(thrusterRows));
  const logged = !!L.user && L.can_command;
  const alertKey = JSON.stringify([logged, L.alerts.map((a) => [a.name, a.unit, a.state, a.raised_dpfw_s])]);
  setRows($('alerts').tBodies[0], L.alerts.map((a) => {
    const b = document.createElement('button'); b.textContent = 'Ack'; b.className = 'needs-login ack';
    b.disabled = !logged || a.acknowledged || a.priority === 'caution';
    b.addEventListener('click', () => command({ action: 'ack', alert: a.name, unit: a.unit === null ? null : a.unit + 1 }));
    return { cells: [a.priority, a.name, a.unit_text || '-', a.state, fmt(a.raised_dpfw_s, 1) + ' s', b],
      cls: a.priority + (a.acknowledged ? '' : ' unack') };
  }), alertKey);
  announce(L.commands);
  const commandRows = L.commands.map((c) => ({ cells: [String(c.id), c.text, c.user, c.state, c.detail] }));
  setRows($('command-log').tBodies[0], commandRows, JSON.stringify(commandRows));
  for (const el of document.querySelectorAll('.needs-login:not(.ack)')) el.disabled = !logged;
  $('login-form').hidden = !!L.user; $('user-box').hidden = !L.user; $('user-name').textContent = L.user || '';
  if (L.replay) {
    $('replay').hidden = false;
    const s = $('replay-slider'); s.min = L.replay.start_s; s.max = L.replay.end_s;
    if (!s.matches(':active')) s.value = L.replay.time_s;
    $('replay-time').textContent = fmt(L.replay.time_s - L.replay.start_s, 1) + ' / ' + fmt(L.replay.end_s - L.replay.start_s, 1) + ' s';
    $('replay-play').textContent = L.replay.paused ? 'Play' : 'Pause';
  }
}

// The message line follows the last command sent until dpfw's echo settles it.
let awaiting = null;
async function command(body) {
  const r = await post('/api/command', body);
  message(r.status === 202 ? 'sent: ' + r.data.text + ' (waiting for dpfw\'s echo)' : 'refused (' + r.status + '): ' + (r.data.error || ''));
  awaiting = r.status === 202 ? r.data.id : null;
  return r;
}

function announce(commands) {
  if (awaiting === null) return;
  const c = commands.find((x) => x.id === awaiting);
  if (c && c.state !== 'pending') {
    message(c.text + ': ' + c.state + (c.detail ? ' (' + c.detail + ')' : ''));
    awaiting = null;
  }
}
window.dpCommand = command;

function wire() {
  $('login-form').addEventListener('submit', async (ev) => {
    ev.preventDefault();
    const r = await post('/api/login', { user: $('login-user').value, password: $('login-password').value });
    $('login-password').value = '';
    message(r.status === 200 ? 'logged in as ' + r.data.user : 'login refused (' + r.status + '): ' + (r.data.error || ''));
    if (r.status === 200) connect();
  });
  $('logout-button').addEventListener('click', async () => { await post('/api/logout', {}); message('logged out'); connect(); });
  $('engage').addEventListener('click', () => command({ action: 'engage' }));
  $('standby').addEventListener('click', () => command({ action: 'standby' }));
  $('ack-all').addEventListener('click', () => command({ action: 'ack', all: true }));
  $('setpoint-form').addEventListener('submit', (ev) => {
    ev.preventDefault();
    const n = Number($('sp-north').value), e = Number($('sp-east').value), hd = Number($('sp-heading').value);
    if (![n, e, hd].every(Number.isFinite)) { message('setpoint: north, east and heading must be numbers'); return; }
    command({ action: $('sp-kind').value, north_m: n, east_m: e, heading_deg: hd });
  });
  $('replay-play').addEventListener('click', () => post('/api/replay', { paused: $('replay-play').textContent === 'Pause' }));
  $('replay-speed').addEventListener('change', () => post('/api/replay', { speed: Number($('replay-speed').value) }));
  $('replay-slider').addEventListener('change', () => post('/api/replay', { time_s: Number($('replay-slider').value) }));
}

function take(data) {
  if (data.history) dpStation.history = data.history;
  dpStation.live = data; ++dpStation.events;
  renderPanel(); drawPlan(); if (data.history) drawTrends();
}

async function refresh() {
  const r = await fetch('/api/state', { credentials: 'same-origin' });
  if (r.ok) take(await r.json());
}

// The event stream is opened with the session cookie of its time: after a login or a logout a
// new one is opened, so that what it says about the user (and what the page enables) is current.
let events = null;
async function connect() {
  if (events) events.close();
  await refresh();
  events = new EventSource('/api/events');
  const on = (ev) => { $('link').textContent = 'connected'; $('link').className = ''; take(JSON.parse(ev.data)); };
  events.addEventListener('live', on); events.addEventListener('full', on);
  events.onerror = () => { $('link').textContent = 'connection lost: reconnecting'; $('link').className = 'down'; };
}

async function start() {
  wire();
  const v = await fetch('/api/vessel'); dpStation.vessel = await v.json();
  $('vessel-name').textContent = dpStation.vessel.name;
  await connect();
}

document.addEventListener('DOMContentLoaded', start);
