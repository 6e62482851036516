// rprime's view: draws the world, the robot, its sonar and a panel, from
// the live stream (/events, schema rprime-view/1) or from a run folder's
// world.json + trajectory.csv (replay). Plain JavaScript, no libraries.
// window.rprimeView holds the page's state (what was drawn where) for
// tests and for a curious user's console.
'use strict';

const SCHEMA = 'rprime-view/1';
const CLASS_COLOURS = ['#d62728', '#ff7f0e', '#bcbd22', '#2ca02c'];  // nearest, near, far, farthest
const CLASS_NAMES = ['nearest', 'near', 'far', 'farthest'];
const ROBOT_COLOUR = '#1f5fb4';
const BUMP_COLOUR = '#e00000';
const TRAIL_POINTS = 400;
// A Pioneer 1's discs (x forward, y left mm, heading deg), when the world does not say.
const PIONEER1 = {
  radius_mm: 220, cone_half_angle_deg: 15, max_range_mm: 5000,
  sonars: [[100, 100, 90], [120, 80, 30], [130, 40, 15], [130, 0, 0], [130, -40, -15], [120, -80, -30], [100, -100, -90]],
};

const V = window.rprimeView = {
  schema: SCHEMA,
  mode: null,          // 'live' or 'replay'
  connected: false,    // live: the stream is up
  world: null,         // world.json
  robot: PIONEER1,     // body and sonar poses
  snapshot: null,      // the frame drawn last (live: as received)
  frames: 0,           // frames drawn
  received: 0,         // live: frames received (drawn or not)
  paused: false,       // live: the picture is frozen on `drawn`; frames are received, not drawn
  pending: null,       // live: the newest frame received while paused
  drawn: null,         // {seq, step, x_mm, y_mm, theta_deg, px, py, bump}: the robot as drawn, px/py in CSS pixels of the viewport
  sonarShown: [],      // the readings in the panel, mm (null: no echo)
  trail: [],
  chart: [],
  replay: null,        // {rows, index, playing, speed}
};

const $ = (id) => document.getElementById(id);
const canvas = $('map');
const ctx = canvas.getContext('2d');

// ------------------------------------------------------------ geometry

let view = { scale: 0.05, ox: 0, oy: 0, w: 0, h: 0 };

function fitCanvas() {
  const r = canvas.getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(r.width * dpr));
  const h = Math.max(1, Math.round(r.height * dpr));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const b = (V.world && V.world.bounds) || [-5000, -5000, 5000, 5000];
  const margin = 46;
  const bw = Math.max(1, b[2] - b[0]);
  const bh = Math.max(1, b[3] - b[1]);
  const s = Math.min((r.width - 2 * margin) / bw, (r.height - 2 * margin) / bh);
  view = {
    scale: s > 0 ? s : 0.01,
    ox: (r.width - bw * s) / 2 - b[0] * s,
    oy: (r.height + bh * s) / 2 + b[1] * s,
    w: r.width,
    h: r.height,
  };
}

const px = (x) => view.ox + x * view.scale;
const py = (y) => view.oy - y * view.scale;

// ------------------------------------------------------------ drawing

function niceStep(mm) {
  for (const s of [100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000]) if (s >= mm) return s;
  return 100000;
}

function drawAxes() {
  const b = (V.world && V.world.bounds) || [-5000, -5000, 5000, 5000];
  const step = niceStep(60 / view.scale);
  ctx.save();
  ctx.strokeStyle = '#ececec';
  ctx.fillStyle = '#778';
  ctx.lineWidth = 1;
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'center';
  for (let x = Math.ceil(b[0] / step) * step; x <= b[2]; x += step) {
    ctx.beginPath(); ctx.moveTo(px(x), py(b[1])); ctx.lineTo(px(x), py(b[3])); ctx.stroke();
    ctx.fillText((x / 1000).toFixed(step < 1000 ? 1 : 0), px(x), py(b[1]) + 14);
  }
  ctx.textAlign = 'right';
  for (let y = Math.ceil(b[1] / step) * step; y <= b[3]; y += step) {
    ctx.beginPath(); ctx.moveTo(px(b[0]), py(y)); ctx.lineTo(px(b[2]), py(y)); ctx.stroke();
    ctx.fillText((y / 1000).toFixed(step < 1000 ? 1 : 0), px(b[0]) - 5, py(y) + 4);
  }
  ctx.textAlign = 'left';
  ctx.fillText('x (m)', px(b[2]) + 14, py(b[1]) + 14);
  ctx.fillText('y (m)', px(b[0]) - 30, py(b[3]) - 10);
  // Scale bar: one `step`, bottom left.
  const x0 = 12, y0 = view.h - 12, len = step * view.scale;
  ctx.strokeStyle = '#223';
  ctx.lineWidth = 3;
  ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x0 + len, y0); ctx.stroke();
  ctx.fillStyle = '#223';
  ctx.fillText(step >= 1000 ? `${step / 1000} m` : `${step} mm`, x0 + len + 6, y0 + 4);
  ctx.restore();
}

function drawWorld() {
  const w = V.world;
  if (!w) return;
  ctx.save();
  ctx.setLineDash([6, 6]);
  ctx.strokeStyle = '#c9c2e6';
  ctx.lineWidth = 1;
  for (const path of w.dynamic_paths || []) {
    ctx.beginPath();
    path.forEach((p, i) => (i ? ctx.lineTo(px(p[0]), py(p[1])) : ctx.moveTo(px(p[0]), py(p[1]))));
    ctx.stroke();
  }
  ctx.setLineDash([]);
  ctx.fillStyle = '#6b6b6b';
  for (const box of w.boxes || []) {
    ctx.beginPath();
    box.forEach((p, i) => (i ? ctx.lineTo(px(p[0]), py(p[1])) : ctx.moveTo(px(p[0]), py(p[1]))));
    ctx.closePath();
    ctx.fill();
  }
  for (const c of w.circles || []) {
    ctx.beginPath(); ctx.arc(px(c[0]), py(c[1]), Math.max(1, c[2] * view.scale), 0, 2 * Math.PI); ctx.fill();
  }
  ctx.strokeStyle = '#1b1b1b';
  ctx.lineWidth = 3;
  ctx.lineCap = 'round';
  for (const s of w.segments || []) {
    ctx.beginPath(); ctx.moveTo(px(s[0]), py(s[1])); ctx.lineTo(px(s[2]), py(s[3])); ctx.stroke();
  }
  ctx.restore();
}

function classOf(range, bands) {
  let c = 0;
  while (c < 3 && range >= bands[c]) c++;
  return c;
}

// frame: {x_mm, y_mm, theta_deg, bump, ranges[], valid[], bands[], people[]}
function drawFrame(f) {
  fitCanvas();
  ctx.clearRect(0, 0, view.w, view.h);
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, view.w, view.h);
  drawAxes();
  drawWorld();
  // People.
  ctx.fillStyle = '#8a5cd6';
  for (const p of f.people || []) {
    ctx.beginPath(); ctx.arc(px(p[0]), py(p[1]), Math.max(2, p[2] * view.scale), 0, 2 * Math.PI); ctx.fill();
  }
  // Trail, fading with age.
  const t = V.trail;
  ctx.lineWidth = 2;
  for (let i = 1; i < t.length; i++) {
    ctx.strokeStyle = `rgba(31, 95, 180, ${(0.08 + 0.6 * i / t.length).toFixed(3)})`;
    ctx.beginPath(); ctx.moveTo(px(t[i - 1][0]), py(t[i - 1][1])); ctx.lineTo(px(t[i][0]), py(t[i][1])); ctx.stroke();
  }
  // Sonar cones.
  const th = f.theta_deg * Math.PI / 180;
  const cos = Math.cos(th), sin = Math.sin(th);
  const half = (V.robot.cone_half_angle_deg || 15) * Math.PI / 180;
  const discs = V.robot.sonars || PIONEER1.sonars;
  for (let i = 0; i < discs.length && i < f.ranges.length; i++) {
    const d = discs[i];
    const sx = f.x_mm + d[0] * cos - d[1] * sin;
    const sy = f.y_mm + d[0] * sin + d[1] * cos;
    const dir = th + d[2] * Math.PI / 180;
    const r = f.ranges[i] * view.scale;
    const valid = f.valid[i];
    ctx.beginPath();
    ctx.moveTo(px(sx), py(sy));
    // Canvas angles run clockwise (y down): negate.
    ctx.arc(px(sx), py(sy), Math.max(1, r), -dir - half, -dir + half);
    ctx.closePath();
    if (valid) {
      const colour = CLASS_COLOURS[classOf(f.ranges[i], f.bands)];
      ctx.fillStyle = colour + '40';
      ctx.fill();
      ctx.strokeStyle = colour;
      ctx.lineWidth = 1;
      ctx.stroke();
    } else {
      ctx.strokeStyle = '#bbbbbb';
      ctx.lineWidth = 1;
      ctx.stroke();
    }
  }
  // The robot: body, heading tick (kept off the centre), bump flash.
  const R = Math.max(4, (V.robot.radius_mm || 220) * view.scale);
  const cx = px(f.x_mm), cy = py(f.y_mm);
  ctx.beginPath(); ctx.arc(cx, cy, R, 0, 2 * Math.PI);
  ctx.fillStyle = f.bump ? BUMP_COLOUR : ROBOT_COLOUR;
  ctx.fill();
  if (f.bump) {
    ctx.beginPath(); ctx.arc(cx, cy, R + 5, 0, 2 * Math.PI);
    ctx.strokeStyle = BUMP_COLOUR; ctx.lineWidth = 3; ctx.stroke();
  }
  ctx.strokeStyle = '#ffffff';
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(cx + 0.4 * R * cos, cy - 0.4 * R * sin);
  ctx.lineTo(cx + R * cos, cy - R * sin);
  ctx.stroke();
  const rect = canvas.getBoundingClientRect();
  V.project = (x, y) => ({ x: rect.left + px(x), y: rect.top + py(y) });
  V.frames++;
  V.drawn = {
    seq: f.seq, step: f.step, x_mm: f.x_mm, y_mm: f.y_mm, theta_deg: f.theta_deg, bump: !!f.bump,
    px: rect.left + cx, py: rect.top + cy, radius_px: R,
  };
}

// ------------------------------------------------------------ panel

function setText(id, text) { const e = $(id); if (e.textContent !== text) e.textContent = text; }
const fmt = (v, d) => (v === null || v === undefined || Number.isNaN(v) ? '–' : Number(v).toFixed(d));

function showSonar(ranges, valid, bands) {
  const body = $('sonar').tBodies[0];
  if (body.rows.length !== 2 || body.rows[0].cells.length !== ranges.length) {
    body.innerHTML = '';
    const head = body.insertRow(), vals = body.insertRow();
    ranges.forEach((_, i) => {
      const h = document.createElement('th'); h.textContent = `s${i}`; head.appendChild(h);
      const c = vals.insertCell(); c.id = `sonar-${i}`;
    });
  }
  V.sonarShown = [];
  ranges.forEach((r, i) => {
    const c = $(`sonar-${i}`);
    c.textContent = String(r);
    c.className = valid[i] ? `c${classOf(r, bands)}` : 'invalid';
    c.title = valid[i] ? CLASS_NAMES[classOf(r, bands)] : 'no echo';
    V.sonarShown.push(valid[i] ? r : null);
  });
}

function drawChart(values, windowSteps, current) {
  const c = $('chart');
  const g = c.getContext('2d');
  g.clearRect(0, 0, c.width, c.height);
  g.fillStyle = '#fff';
  g.fillRect(0, 0, c.width, c.height);
  setText('window-steps', String(windowSteps));
  const all = current === null ? values : values.concat([current]);
  if (!all.length) return;
  const top = Math.max(1, ...all);
  const bw = c.width / Math.max(all.length, 20);
  all.forEach((v, i) => {
    const h = (c.height - 14) * v / top;
    g.fillStyle = i === values.length ? '#9ab6dd' : '#1f5fb4';
    g.fillRect(i * bw + 1, c.height - h, Math.max(1, bw - 2), h);
  });
  g.fillStyle = '#556';
  g.font = '10px system-ui, sans-serif';
  g.fillText(`max ${top}`, 4, 10);
}

function showPanel(p) {
  setText('phase', p.phase || '–');
  setText('step', p.step === undefined ? '–' : String(p.step));
  setText('sim-time', p.time_ms === undefined ? '–' : `${(p.time_ms / 1000).toFixed(1)} s`);
  setText('wall-time', p.wall_s === undefined ? '–' : `${p.wall_s.toFixed(1)} s`);
  setText('collisions', p.collisions === undefined || p.collisions === null ? '–' : String(p.collisions));
  setText('rho', p.rho === undefined || p.rho === null ? '–' : fmt(p.rho, 3));
  setText('state', p.state_text || '–');
  setText('phi', fmt(p.phi, 3));
  setText('action', p.action || '–');
  setText('reward', fmt(p.reward, 1));
  setText('pose', `${(p.x_mm / 1000).toFixed(2)}, ${(p.y_mm / 1000).toFixed(2)} m, ${p.theta_deg.toFixed(0)}°`);
}

// ------------------------------------------------------------ live

// Draws snapshot s, unless the view is paused: then s waits in V.pending
// (only the newest) and the canvas and panel keep showing V.drawn.
function liveFrame(s) {
  if (V.paused) {
    V.pending = s;
    return;
  }
  drawLive(s);
}

function drawLive(s) {
  const r = s.robot;
  const frame = {
    seq: s.seq, step: s.step, x_mm: r.x_mm, y_mm: r.y_mm, theta_deg: r.theta_deg, bump: r.bump,
    ranges: s.sonar.range_mm, valid: s.sonar.valid, bands: s.sonar.bands_mm, people: s.people,
  };
  const last = V.trail[V.trail.length - 1];
  if (!last || Math.hypot(last[0] - r.x_mm, last[1] - r.y_mm) > 1) V.trail.push([r.x_mm, r.y_mm]);
  if (V.trail.length > TRAIL_POINTS) V.trail.splice(0, V.trail.length - TRAIL_POINTS);
  V.snapshot = s;
  drawFrame(frame);
  showSonar(frame.ranges, frame.valid, frame.bands);
  const a = s.agent || {};
  showPanel({
    phase: s.phase, step: s.step, time_ms: s.time_ms, wall_s: s.wall_s, collisions: s.agent ? a.collisions : null,
    rho: a.rho, state_text: a.state_text, phi: a.phi, action: a.action, reward: a.reward,
    x_mm: r.x_mm, y_mm: r.y_mm, theta_deg: r.theta_deg,
  });
  if (s.agent) drawChart(a.chart, a.window_steps, a.window_collisions);
  $('link-section').classList.toggle('hidden', !s.link);
  if (s.link) {
    const l = s.link;
    setText('link-state', l.state);
    setText('link-client', l.client || '–');
    setText('link-sips', fmt(l.sips_per_s, 1));
    setText('link-commands', String(l.commands));
    setText('link-cmd', `${fmt(l.cmd_v_mm_s, 0)} mm/s, ${fmt(l.cmd_omega_deg_s, 0)}°/s`);
  }
}

function showMode() {
  if (!V.connected) setText('mode', 'live: disconnected');
  else setText('mode', `live: ${V.source || ''}${V.paused ? ' (paused)' : ''}`);
}

function setConnected(up) {
  V.connected = up;
  $('banner').classList.toggle('hidden', up);
  showMode();
}

// Freezes (true) or resumes (false) the live picture. While paused, what
// is on screen is exactly V.drawn and the panel of that frame; resuming
// draws the newest frame received meanwhile.
V.setPaused = (on) => {
  V.paused = !!on;
  setText('live-pause', V.paused ? 'resume' : 'pause');
  showMode();
  if (!V.paused && V.pending) {
    const s = V.pending;
    V.pending = null;
    liveFrame(s);
  }
  return V.drawn;
};

async function loadWorld() {
  const res = await fetch('world.json', { cache: 'no-store' });
  if (!res.ok) throw new Error(`world.json: HTTP ${res.status}`);
  V.world = await res.json();
  V.robot = Object.assign({}, PIONEER1, V.world.robot || {});
  setText('world-name', V.world.name ? `world '${V.world.name}'` : '');
}

function startLive() {
  let es = null;
  const connect = () => {
    es = new EventSource('events');
    es.onopen = () => {
      loadWorld().then(() => setConnected(true)).catch(() => {});
    };
    es.addEventListener('snapshot', (ev) => {
      const s = JSON.parse(ev.data);
      if (s.schema !== SCHEMA) return;
      if (!V.connected) setConnected(true);
      V.received++;
      liveFrame(s);
    });
    es.onerror = () => {
      setConnected(false);
      // The browser retries by itself unless it gave up (CLOSED): then we do.
      if (es.readyState === EventSource.CLOSED) {
        es.close();
        setTimeout(connect, 1000);
      }
    };
  };
  connect();
}

// ------------------------------------------------------------ replay

function parseCsv(text) {
  const lines = text.split(/\r?\n/).filter((l) => l.length);
  const head = lines.shift().split(',');
  const col = Object.fromEntries(head.map((h, i) => [h, i]));
  const num = (cells, name) => (col[name] === undefined || cells[col[name]] === '' ? null : Number(cells[col[name]]));
  const str = (cells, name) => (col[name] === undefined ? null : cells[col[name]]);
  const sonarCols = head.filter((h) => /^r\d+$/.test(h)).length;
  let collisions = 0;
  return lines.map((line) => {
    const c = line.split(',');
    const bump = str(c, 'bump') === '1' || str(c, 'bump') === 'true';
    collisions += bump ? 1 : 0;
    const mask = num(c, 'valid_mask');
    const ranges = [], valid = [];
    for (let i = 0; i < sonarCols; i++) {
      ranges.push(num(c, `r${i}`));
      valid.push(mask === null ? true : ((mask >> i) & 1) === 1);
    }
    return {
      step: num(c, 'step'), phase: str(c, 'phase'), x_mm: num(c, 'x_mm'), y_mm: num(c, 'y_mm'),
      theta_deg: num(c, 'theta_deg') ?? 0, bump, collisions, ranges, valid,
      state: num(c, 'state'), state_text: str(c, 'state_text'), phi: num(c, 'phi'),
      action: str(c, 'action'), reward: num(c, 'reward'),
    };
  });
}

function replayShow(i) {
  const R = V.replay;
  if (!R.rows.length) return;
  R.index = Math.max(0, Math.min(R.rows.length - 1, i | 0));
  const row = R.rows[R.index];
  V.trail = R.rows.slice(Math.max(0, R.index - TRAIL_POINTS), R.index + 1).map((r) => [r.x_mm, r.y_mm]);
  const bands = [450, 900, 1675];
  drawFrame({
    seq: R.index, step: row.step, x_mm: row.x_mm, y_mm: row.y_mm, theta_deg: row.theta_deg, bump: row.bump,
    ranges: row.ranges.map((r) => r ?? 0), valid: row.valid, bands, people: [],
  });
  V.drawn.row = R.index;
  if (row.ranges.length) showSonar(row.ranges.map((r) => r ?? 0), row.valid, bands);
  showPanel({
    phase: row.phase, step: row.step, time_ms: (row.step + 1) * 100, wall_s: undefined, collisions: row.collisions,
    rho: null, state_text: row.state_text ?? (row.state === null ? null : `state ${row.state}`), phi: row.phi,
    action: row.action, reward: row.reward, x_mm: row.x_mm, y_mm: row.y_mm, theta_deg: row.theta_deg,
  });
  const windowSteps = 500;
  const done = Math.floor(R.index / windowSteps);
  const chart = [];
  for (let w = Math.max(0, done - 47); w < done; w++) {
    const end = R.rows[(w + 1) * windowSteps - 1], start = w ? R.rows[w * windowSteps - 1] : null;
    chart.push(end.collisions - (start ? start.collisions : 0));
  }
  const base = done ? R.rows[done * windowSteps - 1].collisions : 0;
  drawChart(chart, windowSteps, row.collisions - base);
  $('seek').value = String(R.index);
  setText('seek-label', `${R.index} / ${R.rows.length - 1}`);
}

async function startReplay() {
  $('replay').classList.remove('hidden');
  $('banner').classList.add('hidden');
  setText('mode', 'replay');
  await loadWorld();
  const res = await fetch('trajectory.csv', { cache: 'no-store' });
  if (!res.ok) throw new Error(`trajectory.csv: HTTP ${res.status}`);
  const rows = parseCsv(await res.text());
  V.replay = { rows, index: 0, playing: false, speed: Number($('speed').value) };
  $('seek').max = String(Math.max(0, rows.length - 1));
  $('seek').addEventListener('input', () => replayShow(Number($('seek').value)));
  $('speed').addEventListener('change', () => { V.replay.speed = Number($('speed').value); });
  $('play').addEventListener('click', () => {
    V.replay.playing = !V.replay.playing;
    if (V.replay.playing && V.replay.index >= rows.length - 1) replayShow(0);
    setText('play', V.replay.playing ? 'pause' : 'play');
  });
  // 1x is the robot's 10 Hz: one row per 100 ms.
  let carry = 0;
  setInterval(() => {
    const R = V.replay;
    if (!R.playing) return;
    carry += R.speed;
    const n = Math.floor(carry);
    carry -= n;
    if (!n) return;
    if (R.index + n >= R.rows.length - 1) {
      replayShow(R.rows.length - 1);
      R.playing = false;
      setText('play', 'play');
    } else {
      replayShow(R.index + n);
    }
  }, 100);
  replayShow(0);
  V.ready = true;
}

// ------------------------------------------------------------ start

async function start() {
  try {
    const res = await fetch('info.json', { cache: 'no-store' });
    const info = await res.json();
    V.mode = info.mode;
    V.source = info.source;
    if (info.mode === 'replay') {
      await startReplay();
    } else {
      setConnected(false);
      await loadWorld();
      $('live-pause').classList.remove('hidden');
      $('live-pause').addEventListener('click', () => V.setPaused(!V.paused));
      V.ready = true;
      startLive();
    }
  } catch (e) {
    V.error = String(e);
    setText('mode', `error: ${e}`);
    if (V.mode !== 'replay') { setConnected(false); setTimeout(start, 1000); }
  }
}

window.addEventListener('resize', () => {
  if (V.mode === 'replay' && V.replay) replayShow(V.replay.index);
  else if (V.snapshot) drawLive(V.snapshot);
});
start();
