// The uPlot charts: fitness per generation (the paper's Fig. 9), joint angles and motor
// outputs per joint with left and right overlaid (Fig. 7), and the foot contacts. The trace
// plots share a cursor, show the replay time as a line, and a click on them seeks the replay.
import uPlot from 'uplot';
import { checkTable, classifyTrace, findColumn, isNum } from './data.js';
import { api, fmt, problem, sectionError } from './page.js';

const LEFT = '#1f6fd1';
const RIGHT = '#d1402f';
const grid = () => ({ stroke: '#eef0f3' });  // a fresh object per axis: uPlot keeps it

const plots = [];        // [uPlot, element], resized with the window
const replayLines = [];  // per trace plot: moves its replay-time line to t

function plotWidth(el) {
  return Math.max(280, Math.floor(el.getBoundingClientRect().width || el.clientWidth || 600));
}

export function resizePlots() {
  for (const [u, el] of plots) u.setSize({ width: plotWidth(el), height: u.height });
}

// Moves the replay-time line of every trace plot to t (s).
export function showPlotTime(t) {
  for (const f of replayLines) f(t);
}

const orNull = (v) => (isNum(v) ? v : null);

// ---------------------------------------------------------------------------------------
// Fitness per generation: best, mean and (when present) standard deviation.
function fitnessSeries(stats, cols) {
  const gi = findColumn(stats.columns, [/^generation$/, /^gen$/]);
  const bi = findColumn(stats.columns, [/^best_fitness$/, /^best$/, /^best/]);
  const mi = findColumn(stats.columns, [/^mean_fitness$/, /^mean$/, /^mean/]);
  const missing = [[gi, 'generation'], [bi, 'best_fitness'], [mi, 'mean_fitness']].filter(([i]) => i < 0).map(([, n]) => n);
  if (missing.length) throw new Error(`stats have no ${missing.join(', ')} column (columns: ${stats.columns.join(', ')})`);
  const value = (u, v) => fmt(v, 3);
  const dots = (color) => ({ show: true, size: 5, fill: color });
  const data = [cols[gi].map(Number), cols[bi].map(orNull), cols[mi].map(orNull)];
  const series = [
    { label: 'generation', value: (u, v) => (v === null || v === undefined ? '–' : String(v)) },
    { label: 'best', stroke: '#2b8a3e', width: 2, points: dots('#2b8a3e'), value },
    { label: 'mean', stroke: '#1f6fd1', width: 2, points: dots('#1f6fd1'), value },
  ];
  const si = findColumn(stats.columns, [/^std_fitness$/, /^std/]);
  if (si >= 0) {
    data.push(cols[si].map(orNull));
    series.push({ label: 'std', stroke: '#9aa3ad', width: 1, dash: [4, 4], points: { show: false }, value });
  }
  return { data, series };
}

export function initFitness(stats) {
  if (stats === undefined || stats === null) {
    // A single genome's page (gaitevo eval --replay): no run, no fitness curve.
    document.getElementById('fitness-section').hidden = true;
    return;
  }
  const el = document.getElementById('fitness-plot');
  const { data, series } = fitnessSeries(stats, checkTable(stats, 'stats.csv'));
  el.replaceChildren();
  const u = new uPlot({
    width: plotWidth(el),
    height: 300,
    series,
    scales: { x: { time: false } },
    axes: [
      { label: 'generation', grid: grid(), incrs: [1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000] },
      { label: 'fitness', grid: grid() },
    ],
    cursor: { points: { size: 8 } },
    legend: { live: true },
  }, data, el);
  plots.push([u, el]);
  api.fitness = { generations: data[0].slice(), points: data[0].length, plot: u };
}

// ---------------------------------------------------------------------------------------
// Trace plots: what they share (cursor, fall line, replay line, click to seek).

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

// A vertical line at the replay time inside a plot, cheap to move.
function addReplayLine(u) {
  const line = document.createElement('div');
  line.className = 'replay-line';
  u.over.appendChild(line);
  return (t) => { line.style.transform = `translateX(${u.valToPos(t, 'x')}px)`; };
}

// A trace plot in `el`: synced cursor, fall line, replay line, a click seeks the replay.
function tracePlot(el, opts, data, link) {
  const u = new uPlot({
    ...opts,
    width: plotWidth(el),
    scales: { x: { time: false }, ...opts.scales },
    cursor: { sync: { key: link.sync.key }, points: opts.cursorPoints },
    legend: { live: true },
    plugins: [fallLinePlugin(link.fallTime)],
  }, data, el);
  link.sync.sub(u);
  plots.push([u, el]);
  replayLines.push(addReplayLine(u));
  u.over.addEventListener('click', () => {
    const idx = u.cursor.idx;
    if (idx !== null && idx !== undefined) link.seek(u.data[0][idx]);
  });
  return u;
}

const timeSeries = () => ({ label: 't (s)', value: (u, v) => fmt(v, 2) });

// One joint: angle in degrees (solid, left scale) and output (dashed, right scale) per side.
function jointSeries(sides, cols, t) {
  const toDeg = (unit) => (unit === 'deg' ? (v) => v : (v) => (isNum(v) ? (v * 180) / Math.PI : null));
  const series = [timeSeries()];
  const data = [t];
  for (const [side, color] of [['L', LEFT], ['R', RIGHT]]) {
    const s = sides[side];
    if (!s) continue;
    if (s.angle >= 0) {
      data.push(cols[s.angle].map(toDeg(s.angleUnit)));
      series.push({ label: `${side} angle°`, stroke: color, width: 1.6, scale: 'deg', value: (u, v) => fmt(v, 1) });
    }
    if (s.out >= 0) {
      data.push(cols[s.out].map(orNull));
      series.push({ label: `${side} out`, stroke: `${color}88`, width: 1, dash: [4, 3], scale: 'out', value: (u, v) => fmt(v, 2) });
    }
  }
  return { data, series };
}

function addJointPlot(parent, name, sides, cols, t, link) {
  const box = document.createElement('div');
  box.className = 'plot';
  const h = document.createElement('h4');
  h.textContent = name.replace(/_/g, ' ');
  box.appendChild(h);
  parent.appendChild(box);
  const { data, series } = jointSeries(sides, cols, t);
  tracePlot(box, {
    height: 190,
    series,
    scales: { out: { range: [-1.05, 1.05] } },
    axes: [
      { grid: grid(), size: 30 },
      { scale: 'deg', label: 'deg', grid: grid(), size: 46 },
      { scale: 'out', side: 1, label: 'output', grid: { show: false }, size: 46 },
    ],
    cursorPoints: { size: 6 },
  }, data, link);
}

// Foot contacts as two stepped bands: left above, right below.
function addContactPlot(el, contacts, cols, t, link) {
  const series = [timeSeries()];
  const data = [t];
  const stepped = uPlot.paths.stepped({ align: 1 });
  for (const [side, base, color, label] of [['L', 1.1, LEFT, 'left foot'], ['R', 0, RIGHT, 'right foot']]) {
    const ci = contacts[side];
    if (ci === undefined) continue;
    data.push(cols[ci].map((v) => (isNum(v) ? base + (v > 0.5 ? 0.9 : 0) : null)));
    series.push({ label, stroke: color, fill: `${color}55`, width: 1, paths: stepped, fillTo: base,
      value: (u, v) => (v === null || v === undefined ? '–' : (v - base > 0.45 ? 'down' : 'up')) });
  }
  el.replaceChildren();
  tracePlot(el, {
    height: 130,
    series,
    scales: { y: { range: [0, 2.05] } },
    axes: [
      { grid: grid(), label: 't (s)' },
      { values: (u, splits) => splits.map((v) => (Math.abs(v - 0.45) < 0.3 ? 'R' : Math.abs(v - 1.55) < 0.3 ? 'L' : '')),
        splits: () => [0.45, 1.55], grid: { show: false }, size: 30 },
    ],
    cursorPoints: { show: false },
  }, data, link);
}

// The joint and contact plots from d.trace; `seek(t)` moves the replay.
export function initTraces(d, seek) {
  const el = document.getElementById('trace-plots');
  const trace = d.trace;
  if (!trace) throw new Error('the trace of the trial is missing');
  const cols = checkTable(trace, 'the trace');
  const axisNames = Array.isArray(d.axes) ? d.axes.map((a) => a.name).filter((n) => typeof n === 'string') : [];
  const { timeIdx, groups, contacts } = classifyTrace(trace.columns, axisNames);
  if (timeIdx < 0) throw new Error(`the trace has no time column "t" (columns: ${trace.columns.join(', ')})`);
  const t = cols[timeIdx];
  const link = { sync: uPlot.sync('trace'), fallTime: d.result && d.result.fell ? d.result.fall_time_s : null, seek };
  el.replaceChildren();
  if (groups.size === 0) {
    sectionError(el, `No joint angle or motor output columns found in the trace (columns: ${trace.columns.join(', ')}).`);
    problem('The trace holds no joint angle or motor output columns.');
  }
  for (const [name, sides] of groups) addJointPlot(el, name, sides, cols, t, link);
  api.traces = { joints: [...groups.keys()], rows: t.length };

  const cel = document.getElementById('contact-plot');
  if (contacts.L === undefined && contacts.R === undefined) {
    sectionError(cel, 'The trace has no foot contact columns.');
    problem('The trace holds no foot contact columns.');
    return;
  }
  addContactPlot(cel, contacts, cols, t, link);
  api.contacts = { sides: Object.keys(contacts) };
}

// The contact section when the trace could not be used at all.
export function noteMissingContacts() {
  const cel = document.getElementById('contact-plot');
  if (!api.contacts && !cel.querySelector('.section-error')) {
    sectionError(cel, 'No foot contacts: the trace is missing or unusable.');
  }
}
