// gaitevo report page: reads the JSON that `gaitevo report` embedded in the page and draws
// the fitness curve, the joint traces, the foot contacts and a 3-D replay of the trial.
// Everything is inlined; the page fetches nothing. Format: docs/REPORT.md.
import {
  BoxGeometry, BufferAttribute, BufferGeometry, CapsuleGeometry, Color, DirectionalLight,
  Fog, CanvasTexture, RepeatWrapping, HemisphereLight, Line, LineBasicMaterial, Mesh, MeshStandardMaterial,
  PCFShadowMap, PerspectiveCamera, PlaneGeometry, Quaternion, RingGeometry, Scene,
  SphereGeometry, Vector3, WebGLRenderer, MeshBasicMaterial, DoubleSide, SRGBColorSpace,
} from 'three';
import uPlot from 'uplot';

const LEFT = '#1f6fd1';
const RIGHT = '#d1402f';
const BACKGROUND = 0xdfe8f0;

// ---------------------------------------------------------------------------------------
// Problems: every missing or malformed part of the data is listed at the top of the page
// and in place of the section that needs it; the rest of the page still works.
const problems = [];
function problem(msg) {
  problems.push(msg);
  const box = document.getElementById('problems');
  const li = document.createElement('li');
  li.textContent = msg;
  document.getElementById('problem-list').appendChild(li);
  box.hidden = false;
}
function sectionError(el, msg) {
  el.innerHTML = '';
  const div = document.createElement('div');
  div.className = 'section-error';
  div.textContent = msg;
  el.appendChild(div);
}
function sectionNote(el, msg) {
  el.innerHTML = '';
  const div = document.createElement('div');
  div.className = 'section-note';
  div.textContent = msg;
  el.appendChild(div);
}
function isNum(v) { return typeof v === 'number' && Number.isFinite(v); }
function fmt(v, digits = 3) {
  if (v === null || v === undefined) return '–';
  if (typeof v === 'number' && Number.isInteger(v) && Math.abs(v) > 1e6) return String(v);
  if (typeof v === 'number') return Number.isFinite(v) ? v.toFixed(digits) : String(v);
  return String(v);
}

function readData() {
  const el = document.getElementById('gaitevo-data');
  if (!el) throw new Error('the page has no data block');
  const text = el.textContent.trim();
  if (/^@@[A-Z_]+@@$/.test(text)) throw new Error('the template was never filled with data');
  const data = JSON.parse(text);
  if (data === null || typeof data !== 'object' || Array.isArray(data)) throw new Error('the data is not a JSON object');
  return data;
}

// A {columns, rows} table checked for shape; returns column arrays keyed by name.
function checkTable(t, what) {
  if (!t || !Array.isArray(t.columns) || !Array.isArray(t.rows)) throw new Error(`${what} has no columns and rows`);
  if (t.rows.length === 0) throw new Error(`${what} has no rows`);
  const n = t.columns.length;
  const cols = t.columns.map(() => []);
  t.rows.forEach((row, i) => {
    if (!Array.isArray(row) || row.length !== n) throw new Error(`${what} row ${i + 1} has ${Array.isArray(row) ? row.length : 0} values, expected ${n}`);
    for (let c = 0; c < n; c++) cols[c].push(row[c]);
  });
  return cols;
}

// ---------------------------------------------------------------------------------------
// The API the browser tests use (and handy in the console).
const api = { problems, warnings: [], ready: false };
window.gaitevoReport = api;


// ---------------------------------------------------------------------------------------
function initHeader(d) {
  const title = typeof d.title === 'string' && d.title ? d.title : 'gaitevo report';
  document.getElementById('title').textContent = title;
  document.title = title;
  const r = d.result || {};
  const g = d.gait || {};
  const parts = [];
  const add = (label, value, cls) => {
    const span = document.createElement('span');
    if (cls) span.className = cls;
    span.append(`${label} `);
    const b = document.createElement('b');
    b.textContent = value;
    span.appendChild(b);
    parts.push(span);
  };
  if (isNum(r.fitness)) add('fitness', r.fitness.toFixed(3));
  if (isNum(r.distance_m)) add('distance', `${r.distance_m.toFixed(2)} m`);
  if (isNum(r.speed_mps)) add('speed', `${r.speed_mps.toFixed(3)} m/s`);
  if (isNum(r.time_s)) add('simulated', `${r.time_s.toFixed(2)} s`);
  if (r.fell === true) add('fell at', `${fmt(r.fall_time_s, 2)} s`, 'fell');
  else if (r.fell === false) add('fell', 'no');
  if (typeof g.gait_class === 'string') add('gait', g.gait_class);
  if (isNum(g.steps_left) && isNum(g.steps_right)) add('steps L/R', `${g.steps_left}/${g.steps_right}`);
  if (d.stats && Array.isArray(d.stats.rows)) add('generations', String(d.stats.rows.length));
  if (r.status && r.status !== 'ok') add('status', r.status, 'fell');
  document.getElementById('headline').replaceChildren(...parts);
  const foot = document.getElementById('footer');
  foot.textContent = `${d.generated_by || 'gaitevo'}; format ${d.format || '?'} ${d.version ?? ''}. ` +
    'Self-contained page: three.js and uPlot are inlined, nothing is loaded from the network.';
}

// Warnings of the C++ side (a replay that differs from the recorded fitness, a model
// fingerprint that changed): shown, but the page is complete.
function initWarnings(w) {
  if (!Array.isArray(w) || w.length === 0) return;
  const box = document.getElementById('warnings');
  const list = document.getElementById('warning-list');
  for (const msg of w) {
    const li = document.createElement('li');
    li.textContent = String(msg);
    list.appendChild(li);
  }
  box.hidden = false;
  api.warnings = w.map(String);
}

function kvTable(el, rows) {
  el.replaceChildren();
  for (const [k, v] of rows) {
    const tr = document.createElement('tr');
    const a = document.createElement('td');
    const b = document.createElement('td');
    a.textContent = k;
    b.textContent = v;
    tr.append(a, b);
    el.appendChild(tr);
  }
}

function initSummary(d) {
  const r = d.result;
  const resultEl = document.getElementById('result-table');
  if (!r || typeof r !== 'object') {
    problem('The trial result is missing.');
    sectionError(resultEl, 'The trial result is missing.');
  } else {
    kvTable(resultEl, [
      ['fitness', fmt(r.fitness, 4)],
      ['distance (m)', fmt(r.distance_m, 3)],
      ['forward progress (m)', fmt(r.forward_m, 3)],
      ['speed (m/s)', fmt(r.speed_mps, 3)],
      ['simulated time (s)', fmt(r.time_s, 3)],
      ['fell', r.fell ? `yes, at ${fmt(r.fall_time_s, 3)} s` : 'no'],
      ['status', fmt(r.status)],
      ['uprightness (mean cos tilt)', fmt(r.upright, 3)],
      ['physics steps', fmt(r.steps, 0)],
    ]);
  }
  const g = d.gait;
  const gaitEl = document.getElementById('gait-table');
  if (!g || typeof g !== 'object') {
    problem('The gait summary is missing.');
    sectionError(gaitEl, 'The gait summary is missing.');
  } else {
    const pct = (v) => (isNum(v) ? `${(100 * v).toFixed(1)} %` : '–');
    kvTable(gaitEl, [
      ['gait class', fmt(g.gait_class)],
      ['steps left / right', `${fmt(g.steps_left, 0)} / ${fmt(g.steps_right, 0)}`],
      ['double support', pct(g.double_support)],
      ['flight', pct(g.flight)],
      ['largest torso tilt (deg)', fmt(g.max_tilt_deg, 1)],
    ]);
  }
  const gen = d.genome;
  const genomeEl = document.getElementById('genome-table');
  if (gen && typeof gen === 'object') {
    const order = ['generation', 'fitness', 'seed', 'genes', 'topology', 'model_fingerprint', 'gaitevo_version'];
    const keys = [...order.filter((k) => k in gen), ...Object.keys(gen).filter((k) => !order.includes(k))];
    kvTable(genomeEl, keys.map((k) => [k.replace(/_/g, ' '), Number.isInteger(gen[k]) ? String(gen[k]) : fmt(gen[k], 4)]));
  } else {
    sectionNote(genomeEl, 'No genome details.');
  }
  const cfgEl = document.getElementById('config');
  if (typeof d.config === 'string' && d.config.length > 0) {
    cfgEl.textContent = d.config;
  } else {
    problem('The configuration is missing.');
    cfgEl.textContent = '(missing)';
  }
}

// ---------------------------------------------------------------------------------------
// Fitness curve (the paper's Fig. 9): best and mean fitness per generation.
function findColumn(columns, patterns) {
  for (const p of patterns) {
    const i = columns.findIndex((c) => p.test(c));
    if (i >= 0) return i;
  }
  return -1;
}

function plotWidth(el) {
  return Math.max(280, Math.floor(el.getBoundingClientRect().width || el.clientWidth || 600));
}

const plots = [];  // [uPlot, element] resized with the window

function initFitness(stats) {
  const el = document.getElementById('fitness-plot');
  if (stats === undefined || stats === null) {
    // A single genome's page (gaitevo eval --replay): no run, no fitness curve.
    document.getElementById('fitness-section').hidden = true;
    return;
  }
  const cols = checkTable(stats, 'stats.csv');
  const gi = findColumn(stats.columns, [/^generation$/, /^gen$/]);
  const bi = findColumn(stats.columns, [/^best_fitness$/, /^best$/, /^best/]);
  const mi = findColumn(stats.columns, [/^mean_fitness$/, /^mean$/, /^mean/]);
  const missing = [];
  if (gi < 0) missing.push('generation');
  if (bi < 0) missing.push('best_fitness');
  if (mi < 0) missing.push('mean_fitness');
  if (missing.length) throw new Error(`stats have no ${missing.join(', ')} column (columns: ${stats.columns.join(', ')})`);
  const x = cols[gi].map(Number);
  const best = cols[bi].map((v) => (isNum(v) ? v : null));
  const mean = cols[mi].map((v) => (isNum(v) ? v : null));
  const plotData = [x, best, mean];
  const series = [
    { label: 'generation', value: (u, v) => (v === null || v === undefined ? '–' : String(v)) },
    { label: 'best', stroke: '#2b8a3e', width: 2, points: { show: true, size: 5, fill: '#2b8a3e' }, value: (u, v) => fmt(v, 3) },
    { label: 'mean', stroke: '#1f6fd1', width: 2, points: { show: true, size: 5, fill: '#1f6fd1' }, value: (u, v) => fmt(v, 3) },
  ];
  const si = findColumn(stats.columns, [/^std_fitness$/, /^std/]);
  if (si >= 0) {
    plotData.push(cols[si].map((v) => (isNum(v) ? v : null)));
    series.push({ label: 'std', stroke: '#9aa3ad', width: 1, dash: [4, 4], points: { show: false }, value: (u, v) => fmt(v, 3) });
  }
  el.replaceChildren();
  const u = new uPlot({
    width: plotWidth(el),
    height: 300,
    series,
    scales: { x: { time: false } },
    axes: [
      { label: 'generation', grid: { stroke: '#eef0f3' }, incrs: [1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000] },
      { label: 'fitness', grid: { stroke: '#eef0f3' } },
    ],
    cursor: { points: { size: 8 } },
    legend: { live: true },
  }, plotData, el);
  plots.push([u, el]);
  api.fitness = { generations: x.slice(), points: x.length, plot: u };
}

// ---------------------------------------------------------------------------------------
// Joint angles and motor outputs (the paper's Fig. 7), left and right overlaid per joint.
// Trace columns: "t" (s), per actuated axis "<axis>_angle" (rad), "<axis>_out" (-1..1),
// foot contacts "<side>_contact" (0/1); see docs/REPORT.md. Names are matched loosely.
function sideOf(name) {
  if (/^(l|left)[_.]/i.test(name) || /[_.](l|left)$/i.test(name)) return 'L';
  if (/^(r|right)[_.]/i.test(name) || /[_.](r|right)$/i.test(name)) return 'R';
  return null;
}
function baseOf(name) {
  return name.replace(/^(l|left|r|right)[_.]/i, '').replace(/[_.](l|left|r|right)$/i, '');
}

function classifyTrace(columns, axisNames) {
  const timeIdx = findColumn(columns, [/^t$/, /^time$/, /^time_s$/, /^t_s$/]);
  const used = new Set([timeIdx]);
  const groups = new Map();  // base joint name -> {L: {angle, out}, R: {...}}
  const names = axisNames && axisNames.length ? axisNames
    : [...new Set(columns.map((c) => c.replace(/_(angle|angle_rad|angle_deg|rad|deg|out|output|target|cmd)$/, '')))]
      .filter((c) => sideOf(c) && !/contact/.test(c));
  for (const axis of names) {
    const side = sideOf(axis) || 'L';
    const base = baseOf(axis);
    let angle = -1;
    let out = -1;
    let angleUnit = 'rad';
    columns.forEach((c, i) => {
      if (used.has(i)) return;
      if (!c.startsWith(axis)) return;
      const rest = c.slice(axis.length);
      if (/^_(out|output|act|activation)$/.test(rest)) out = i;
      else if (/^(_angle|_angle_rad|_rad|_q)?$/.test(rest)) angle = i;
      else if (/^(_angle_deg|_deg)$/.test(rest)) { angle = i; angleUnit = 'deg'; }
    });
    if (angle < 0 && out < 0) continue;
    if (angle >= 0) used.add(angle);
    if (out >= 0) used.add(out);
    if (!groups.has(base)) groups.set(base, {});
    groups.get(base)[side] = { angle, out, angleUnit, axis };
  }
  const contacts = {};
  columns.forEach((c, i) => {
    if (/contact/i.test(c)) {
      const s = sideOf(c.replace(/_?(foot_)?contact/i, '').replace(/^_|_$/g, '') || c) || sideOf(c);
      if (s && contacts[s] === undefined) contacts[s] = i;
    }
  });
  return { timeIdx, groups, contacts };
}

// A vertical line at the replay time inside a plot, cheap to move.
function addReplayLine(u) {
  const line = document.createElement('div');
  line.className = 'replay-line';
  u.over.appendChild(line);
  return (t) => {
    const x = u.valToPos(t, 'x');
    line.style.transform = `translateX(${x}px)`;
  };
}

// Draws a red dashed line at the fall time.
function fallLinePlugin(fallTime) {
  return {
    hooks: {
      draw: [(u) => {
        if (!isNum(fallTime)) return;
        const x = u.valToPos(fallTime, 'x', true);
        const { ctx } = u;
        ctx.save();
        ctx.strokeStyle = '#b3261e';
        ctx.lineWidth = 1.5 * devicePixelRatio;
        ctx.setLineDash([5 * devicePixelRatio, 4 * devicePixelRatio]);
        ctx.beginPath();
        ctx.moveTo(x, u.bbox.top);
        ctx.lineTo(x, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.restore();
      }],
    },
  };
}

const replayLines = [];
function seekFromPlot(u) {
  u.over.addEventListener('click', () => {
    const idx = u.cursor.idx;
    if (replay && idx !== null && idx !== undefined) replay.seek(u.data[0][idx]);
  });
}

function initTraces(d) {
  const el = document.getElementById('trace-plots');
  const cel = document.getElementById('contact-plot');
  const trace = d.trace;
  if (!trace) throw new Error('the trace of the trial is missing');
  const cols = checkTable(trace, 'the trace');
  const axisNames = Array.isArray(d.axes) ? d.axes.map((a) => a.name).filter((n) => typeof n === 'string') : [];
  const { timeIdx, groups, contacts } = classifyTrace(trace.columns, axisNames);
  if (timeIdx < 0) throw new Error(`the trace has no time column "t" (columns: ${trace.columns.join(', ')})`);
  const t = cols[timeIdx];
  const fallTime = d.result && d.result.fell ? d.result.fall_time_s : null;
  const sync = uPlot.sync('trace');
  el.replaceChildren();
  if (groups.size === 0) {
    sectionError(el, `No joint angle or motor output columns found in the trace (columns: ${trace.columns.join(', ')}).`);
    problem('The trace holds no joint angle or motor output columns.');
  }
  const toDeg = (unit) => (unit === 'deg' ? (v) => v : (v) => (isNum(v) ? (v * 180) / Math.PI : null));
  for (const [base, sides] of groups) {
    const box = document.createElement('div');
    box.className = 'plot';
    const h = document.createElement('h4');
    h.textContent = base.replace(/_/g, ' ');
    box.appendChild(h);
    el.appendChild(box);
    const series = [{ label: 't (s)', value: (u, v) => fmt(v, 2) }];
    const plotData = [t];
    for (const side of ['L', 'R']) {
      const s = sides[side];
      if (!s) continue;
      const color = side === 'L' ? LEFT : RIGHT;
      if (s.angle >= 0) {
        plotData.push(cols[s.angle].map(toDeg(s.angleUnit)));
        series.push({ label: `${side} angle°`, stroke: color, width: 1.6, scale: 'deg', value: (u, v) => fmt(v, 1) });
      }
      if (s.out >= 0) {
        plotData.push(cols[s.out].map((v) => (isNum(v) ? v : null)));
        series.push({ label: `${side} out`, stroke: `${color}88`, width: 1, dash: [4, 3], scale: 'out', value: (u, v) => fmt(v, 2) });
      }
    }
    const u = new uPlot({
      width: plotWidth(box),
      height: 190,
      series,
      scales: { x: { time: false }, out: { range: [-1.05, 1.05] } },
      axes: [
        { grid: { stroke: '#eef0f3' }, size: 30 },
        { scale: 'deg', label: 'deg', grid: { stroke: '#eef0f3' }, size: 46 },
        { scale: 'out', side: 1, label: 'output', grid: { show: false }, size: 46 },
      ],
      cursor: { sync: { key: sync.key }, points: { size: 6 } },
      legend: { live: true },
      plugins: [fallLinePlugin(fallTime)],
    }, plotData, box);
    sync.sub(u);
    plots.push([u, box]);
    replayLines.push(addReplayLine(u));
    seekFromPlot(u);
  }
  api.traces = { joints: [...groups.keys()], rows: t.length };

  // Foot contacts as two stepped bands: left above, right below.
  if (contacts.L === undefined && contacts.R === undefined) {
    sectionError(cel, 'The trace has no foot contact columns.');
    problem('The trace holds no foot contact columns.');
    return;
  }
  const series = [{ label: 't (s)', value: (u, v) => fmt(v, 2) }];
  const plotData = [t];
  const stepped = uPlot.paths.stepped({ align: 1 });
  const bands = [['L', 1.1, LEFT, 'left foot'], ['R', 0, RIGHT, 'right foot']];
  for (const [side, base, color, label] of bands) {
    const ci = contacts[side];
    if (ci === undefined) continue;
    plotData.push(cols[ci].map((v) => (isNum(v) ? base + (v > 0.5 ? 0.9 : 0) : null)));
    series.push({ label, stroke: color, fill: `${color}55`, width: 1, paths: stepped, fillTo: base,
      value: (u, v) => (v === null || v === undefined ? '–' : (v - base > 0.45 ? 'down' : 'up')) });
  }
  cel.replaceChildren();
  const u = new uPlot({
    width: plotWidth(cel),
    height: 130,
    series,
    scales: { x: { time: false }, y: { range: [0, 2.05] } },
    axes: [
      { grid: { stroke: '#eef0f3' }, label: 't (s)' },
      { values: (u, splits) => splits.map((v) => (Math.abs(v - 0.45) < 0.3 ? 'R' : Math.abs(v - 1.55) < 0.3 ? 'L' : '')),
        splits: () => [0.45, 1.55], grid: { show: false }, size: 30 },
    ],
    cursor: { sync: { key: sync.key }, points: { show: false } },
    legend: { live: true },
    plugins: [fallLinePlugin(fallTime)],
  }, plotData, cel);
  sync.sub(u);
  plots.push([u, cel]);
  replayLines.push(addReplayLine(u));
  seekFromPlot(u);
  api.contacts = { sides: Object.keys(contacts) };
  if (replay) replay.notify();
}

let resizeTimer = 0;
window.addEventListener('resize', () => {
  clearTimeout(resizeTimer);
  resizeTimer = setTimeout(() => {
    for (const [u, el] of plots) u.setSize({ width: plotWidth(el), height: u.height });
    if (replay) replay.resize();
  }, 100);
});

// ---------------------------------------------------------------------------------------
// 3-D replay. World frame of the simulation: x forward, y left, z up (metres); the camera's
// up vector is +z so no axis is swapped. Bodies are drawn with their real shapes and sizes.
function checkTrajectory(tr) {
  if (!tr || typeof tr !== 'object') throw new Error('the trajectory (body poses per frame) is missing');
  if (!Array.isArray(tr.bodies) || tr.bodies.length === 0) throw new Error('the trajectory lists no bodies');
  if (!Array.isArray(tr.frames) || tr.frames.length === 0) throw new Error('the trajectory has no frames');
  const n = tr.bodies.length;
  tr.bodies.forEach((b, i) => {
    if (!b || !['box', 'capsule', 'sphere'].includes(b.shape)) throw new Error(`body ${i} has no known shape (box, capsule, sphere)`);
    if (!Array.isArray(b.size) || b.size.length !== 3 || !b.size.every(isNum)) throw new Error(`body ${i} (${b.name}) has no size`);
  });
  tr.frames.forEach((f, k) => {
    if (!f || !isNum(f.t) || !Array.isArray(f.poses) || f.poses.length !== n) {
      throw new Error(`trajectory frame ${k} is malformed (needs t and ${n} poses)`);
    }
    for (const p of f.poses) {
      if (!Array.isArray(p) || p.length !== 7 || !p.every(isNum)) throw new Error(`trajectory frame ${k} has a bad pose`);
    }
  });
}

function bodyGeometry(b) {
  if (b.shape === 'box') return new BoxGeometry(b.size[0], b.size[1], b.size[2]);
  if (b.shape === 'sphere') return new SphereGeometry(b.size[0], 32, 20);
  // Capsule: radius, cylinder length, lying along the body's z axis (three.js: along y).
  const g = new CapsuleGeometry(b.size[0], b.size[1], 8, 20);
  g.rotateX(Math.PI / 2);
  return g;
}

// The ground's texture: a 10 m x 10 m tile with a line every metre and a darker one at
// its border, drawn on a canvas (nothing is loaded).
function gridTexture(maxAnisotropy) {
  const px = 1024;
  const c = document.createElement('canvas');
  c.width = px;
  c.height = px;
  const g = c.getContext('2d');
  g.fillStyle = '#d8d6cf';
  g.fillRect(0, 0, px, px);
  const cell = px / 10;
  g.fillStyle = '#a9a69d';
  for (let i = 1; i < 10; i++) {
    g.fillRect(Math.round(i * cell) - 1, 0, 2, px);
    g.fillRect(0, Math.round(i * cell) - 1, px, 2);
  }
  g.fillStyle = '#84817a';
  g.fillRect(0, 0, 3, px);
  g.fillRect(px - 2, 0, 2, px);
  g.fillRect(0, 0, px, 3);
  g.fillRect(0, px - 2, px, 2);
  const t = new CanvasTexture(c);
  t.wrapS = RepeatWrapping;
  t.wrapT = RepeatWrapping;
  t.colorSpace = SRGBColorSpace;
  t.anisotropy = maxAnisotropy;
  return t;
}

function initReplay(tr) {
  const viewport = document.getElementById('viewport');
  checkTrajectory(tr);
  const canvas = document.getElementById('scene');
  const frames = tr.frames;
  const bodies = tr.bodies;
  const t0 = frames[0].t;
  const t1 = frames[frames.length - 1].t;
  const fallTime = tr.fell && isNum(tr.fall_time_s) ? tr.fall_time_s : null;

  const renderer = new WebGLRenderer({ canvas, antialias: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = PCFShadowMap;

  const scene = new Scene();
  scene.background = new Color(BACKGROUND);
  scene.fog = new Fog(BACKGROUND, 25, 70);

  const camera = new PerspectiveCamera(40, 1, 0.05, 200);
  camera.up.set(0, 0, 1);

  scene.add(new HemisphereLight(0xffffff, 0x8d8a80, 1.4));
  const sun = new DirectionalLight(0xffffff, 2.2);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  sun.shadow.camera.left = -4;
  sun.shadow.camera.right = 4;
  sun.shadow.camera.top = 4;
  sun.shadow.camera.bottom = -4;
  sun.shadow.camera.near = 0.5;
  sun.shadow.camera.far = 30;
  sun.shadow.bias = -0.0005;
  scene.add(sun);
  scene.add(sun.target);
  const sunOffset = new Vector3(3, -5, 10);  // from the camera's side: lit faces in view

  // Ground with a 1 m grid (10 m lines darker), start line at x = 0.
  const groundSize = 400;
  const tex = gridTexture(renderer.capabilities.getMaxAnisotropy());
  tex.repeat.set(groundSize / 10, groundSize / 10);
  const ground = new Mesh(new PlaneGeometry(groundSize, groundSize),
    new MeshStandardMaterial({ color: 0xffffff, map: tex, roughness: 1 }));
  ground.receiveShadow = true;
  scene.add(ground);
  const startLine = new Line(
    new BufferGeometry().setFromPoints([new Vector3(0, -3, 0.003), new Vector3(0, 3, 0.003)]),
    new LineBasicMaterial({ color: 0x2b8a3e }),
  );
  scene.add(startLine);

  // Bodies. Side from the start pose: y > 0 is the robot's left.
  const meshes = bodies.map((b, i) => {
    const y0 = frames[0].poses[i][1];
    const side = y0 > 0.02 ? 'L' : y0 < -0.02 ? 'R' : 'C';
    const color = side === 'L' ? 0x4f8fe0 : side === 'R' ? 0xe06a5a : (b.shape === 'sphere' ? 0xe8c9a8 : 0xb8bec6);
    const m = new Mesh(bodyGeometry(b), new MeshStandardMaterial({ color, roughness: 0.6, metalness: 0.05 }));
    m.castShadow = true;
    m.receiveShadow = true;
    m.name = b.name || `body${i}`;
    scene.add(m);
    return m;
  });

  // Centre of mass per frame: given, or the mass-weighted mean of the body centres.
  const com = frames.map((f) => {
    if (Array.isArray(f.com) && f.com.length === 3 && f.com.every(isNum)) return f.com;
    let m = 0; const c = [0, 0, 0];
    f.poses.forEach((p, i) => {
      const w = isNum(bodies[i].mass) && bodies[i].mass > 0 ? bodies[i].mass : 1;
      m += w; c[0] += w * p[0]; c[1] += w * p[1]; c[2] += w * p[2];
    });
    return c.map((v) => v / m);
  });
  const pathPos = new Float32Array(frames.length * 3);
  com.forEach((c, k) => { pathPos[3 * k] = c[0]; pathPos[3 * k + 1] = c[1]; pathPos[3 * k + 2] = 0.01; });
  const pathGeom = new BufferGeometry();
  pathGeom.setAttribute('position', new BufferAttribute(pathPos, 3));
  const comPath = new Line(pathGeom, new LineBasicMaterial({ color: 0xe08a00 }));
  scene.add(comPath);
  const comDot = new Mesh(new SphereGeometry(0.05, 16, 10), new MeshBasicMaterial({ color: 0xe08a00 }));
  scene.add(comDot);

  // The fall: a red ring on the ground under the centre of mass at the fall time.
  let fallMarker = null;
  if (fallTime !== null) {
    const c = comAt(fallTime);
    fallMarker = new Mesh(new RingGeometry(0.25, 0.34, 40), new MeshBasicMaterial({ color: 0xb3261e, side: DoubleSide }));
    fallMarker.position.set(c[0], c[1], 0.012);
    scene.add(fallMarker);
  }

  // Index of the last frame at or before time t (binary search).
  function frameIndex(t) {
    let lo = 0; let hi = frames.length - 1;
    if (t <= frames[0].t) return 0;
    if (t >= frames[hi].t) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (frames[mid].t <= t) lo = mid; else hi = mid;
    }
    return lo;
  }
  function comAt(t) {
    const k = frameIndex(t);
    const k2 = Math.min(k + 1, frames.length - 1);
    const span = frames[k2].t - frames[k].t;
    const a = span > 0 ? Math.min(1, Math.max(0, (t - frames[k].t) / span)) : 0;
    return [0, 1, 2].map((j) => com[k][j] + a * (com[k2][j] - com[k][j]));
  }

  const qa = new Quaternion();
  const qb = new Quaternion();
  let time = t0;
  let frameK = 0;
  function applyPose(t) {
    const k = frameIndex(t);
    const k2 = Math.min(k + 1, frames.length - 1);
    const span = frames[k2].t - frames[k].t;
    const a = span > 0 ? Math.min(1, Math.max(0, (t - frames[k].t) / span)) : 0;
    const A = frames[k].poses;
    const B = frames[k2].poses;
    meshes.forEach((m, i) => {
      const p = A[i]; const q = B[i];
      m.position.set(p[0] + a * (q[0] - p[0]), p[1] + a * (q[1] - p[1]), p[2] + a * (q[2] - p[2]));
      qa.set(p[4], p[5], p[6], p[3]);  // three.js order x y z w; ours w x y z
      qb.set(q[4], q[5], q[6], q[3]);
      m.quaternion.slerpQuaternions(qa, qb, a);
    });
    frameK = k;
    pathGeom.setDrawRange(0, showPath ? k + 1 : 0);
    const c = comAt(t);
    comDot.position.set(c[0], c[1], 0.01);
    comDot.visible = showPath;
    return c;
  }

  // Camera: orbit around a target that follows the centre of mass.
  const orbit = { azimuth: -1.2, elevation: 0.25, radius: 6.5 };
  const target = new Vector3();
  let follow = true;
  let showPath = true;
  function placeCamera(c, snap) {
    const want = new Vector3(c[0], c[1], 1.1);
    if (follow || snap) target.copy(want);
    const ce = Math.cos(orbit.elevation);
    camera.position.set(
      target.x + orbit.radius * ce * Math.cos(orbit.azimuth),
      target.y + orbit.radius * ce * Math.sin(orbit.azimuth),
      target.z + orbit.radius * Math.sin(orbit.elevation),
    );
    camera.lookAt(target);
    sun.position.copy(target).add(sunOffset);
    sun.target.position.copy(target);
  }

  function resize() {
    const w = Math.max(1, viewport.clientWidth);
    const h = Math.max(1, viewport.clientHeight);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }

  const hud = document.getElementById('hud');
  const banner = document.getElementById('fall-banner');
  const slider = document.getElementById('time');
  const readout = document.getElementById('time-readout');
  slider.min = String(t0);
  slider.max = String(t1);
  slider.step = '0.01';
  if (fallTime !== null) {
    const tick = document.getElementById('fall-tick');
    const frac = t1 > t0 ? (fallTime - t0) / (t1 - t0) : 0;
    tick.style.left = `calc(7px + (100% - 14px) * ${Math.min(1, Math.max(0, frac))})`;
    tick.title = `fall at ${fallTime.toFixed(2)} s`;
    tick.hidden = false;
  }

  function render(snap) {
    const c = applyPose(time);
    placeCamera(c, snap);
    renderer.render(scene, camera);
    const fallen = fallTime !== null && time >= fallTime - 1e-9;
    banner.hidden = !fallen;
    hud.textContent = `t = ${time.toFixed(2)} s   CoM x ${c[0].toFixed(2)} y ${c[1].toFixed(2)} z ${c[2].toFixed(2)} m` +
      (fallTime !== null ? `\nfell at ${fallTime.toFixed(2)} s` : '');
    readout.textContent = `${time.toFixed(2)} / ${t1.toFixed(2)} s`;
    if (document.activeElement !== slider || !scrubbing) slider.value = String(time);
    for (const f of replayLines) f(time);
  }

  // Playback.
  let playing = false;
  let speed = 1;
  let loop = true;
  let last = 0;
  let holdUntil = 0;
  let scrubbing = false;
  const playBtn = document.getElementById('play');
  function setPlaying(p) {
    playing = p;
    playBtn.textContent = p ? 'Pause' : 'Play';
    if (p) { last = performance.now(); requestAnimationFrame(tick); }
  }
  function tick(now) {
    if (!playing) return;
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    if (now >= holdUntil) {
      time += dt * speed;
      if (time >= t1) {
        time = t1;
        if (loop) { holdUntil = now + 1200; } else { render(); setPlaying(false); return; }
      }
    } else if (time >= t1) {
      time = t0;  // the hold at the end is over: start again
      holdUntil = now + 400;
    }
    render();
    requestAnimationFrame(tick);
  }
  playBtn.addEventListener('click', () => {
    if (!playing && time >= t1) time = t0;
    setPlaying(!playing);
  });
  document.getElementById('speed').addEventListener('change', (e) => { speed = Number(e.target.value) || 1; });
  document.getElementById('loop').addEventListener('change', (e) => { loop = e.target.checked; });
  document.getElementById('follow').addEventListener('change', (e) => { follow = e.target.checked; render(); });
  document.getElementById('com-path').addEventListener('change', (e) => {
    showPath = e.target.checked;
    comPath.visible = showPath;
    render();
  });
  slider.addEventListener('input', () => {
    scrubbing = true;
    if (playing) setPlaying(false);
    time = Math.min(t1, Math.max(t0, Number(slider.value)));
    render(true);
    scrubbing = false;
  });
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); playBtn.click(); }
  });

  // Orbit with the mouse, zoom with the wheel.
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    orbit.azimuth -= (e.clientX - drag.x) * 0.008;
    orbit.elevation = Math.min(1.45, Math.max(0.02, orbit.elevation + (e.clientY - drag.y) * 0.006));
    drag = { x: e.clientX, y: e.clientY };
    if (!playing) render();
  });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    orbit.radius = Math.min(40, Math.max(2.5, orbit.radius * Math.exp(e.deltaY * 0.001)));
    if (!playing) render();
  }, { passive: false });

  // The first pose, drawn now: before any animation frame.
  resize();
  render(true);
  setPlaying(true);

  const r = {
    seek(t) { if (playing) setPlaying(false); time = Math.min(t1, Math.max(t0, t)); render(true); },
    resize,
    notify() { render(); },
    get time() { return time; },
    get playing() { return playing; },
    pause() { setPlaying(false); },
    frameIndex: () => frameK,
    // World position and quaternion (w x y z) of every body as drawn now.
    poses: () => meshes.map((m) => [m.position.x, m.position.y, m.position.z, m.quaternion.w, m.quaternion.x, m.quaternion.y, m.quaternion.z]),
    renderer,
    scene,
    camera,
    duration: t1 - t0,
    frames: frames.length,
    fallTime,
  };
  api.replay = r;
  return r;
}

// ---------------------------------------------------------------------------------------
// Start: every section on its own, so one broken part leaves the others working.
let data = null;
try {
  data = readData();
} catch (e) {
  problem(`The report data cannot be read: ${e.message}.`);
}

function safely(name, el, fn) {
  try {
    fn();
  } catch (e) {
    const msg = `${name}: ${e.message}`;
    problem(msg);
    if (el) sectionError(el, msg);
  }
}

let replay = null;  // set by initReplay; the trace plots move it

if (data) {
  safely('Header', null, () => initHeader(data));
  safely('Warnings', null, () => initWarnings(data.warnings));
  safely('3-D replay', document.getElementById('viewport'), () => { replay = initReplay(data.trajectory); });
  if (!replay) {
    // No replay: no empty canvas, no controls that do nothing.
    document.getElementById('viewport').classList.add('failed');
    for (const el of document.querySelectorAll('#replay-section .controls input, #replay-section .controls select, #replay-section .controls button')) el.disabled = true;
  }
  safely('Fitness curve', document.getElementById('fitness-plot'), () => initFitness(data.stats));
  safely('Joint traces', document.getElementById('trace-plots'), () => initTraces(data));
  if (!api.contacts && !document.querySelector('#contact-plot .section-error')) {
    sectionError(document.getElementById('contact-plot'), 'No foot contacts: the trace is missing or unusable.');
  }
  safely('Summary', null, () => initSummary(data));
}
api.ready = true;
