// The text parts of the page: the headline, gaitevo's warnings, the result, gait and genome
// tables, the configuration and the footer.
import { isNum } from './data.js';
import { api, fmt, kvTable, problem, sectionError, sectionNote } from './page.js';

// The headline's label-value pairs, one <span> each.
function headlineParts(d) {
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
  return parts;
}

export function initHeader(d) {
  const title = typeof d.title === 'string' && d.title ? d.title : 'gaitevo report';
  document.getElementById('title').textContent = title;
  document.title = title;
  document.getElementById('headline').replaceChildren(...headlineParts(d));
  document.getElementById('footer').textContent = `${d.generated_by || 'gaitevo'}; format ${d.format || '?'} ${d.version ?? ''}. ` +
    'Self-contained page: three.js and uPlot are inlined, nothing is loaded from the network.';
}

// Warnings of the C++ side (a replay that differs from the recorded fitness, a model
// fingerprint that changed): shown, but the page is complete.
export function initWarnings(w) {
  if (!Array.isArray(w) || w.length === 0) return;
  const list = document.getElementById('warning-list');
  for (const msg of w) {
    const li = document.createElement('li');
    li.textContent = String(msg);
    list.appendChild(li);
  }
  document.getElementById('warnings').hidden = false;
  api.warnings = w.map(String);
}

// A table of `value`'s rows, or a problem in its place when `value` is missing.
function requiredTable(id, value, what, rows) {
  const el = document.getElementById(id);
  if (!value || typeof value !== 'object') {
    problem(`${what} is missing.`);
    sectionError(el, `${what} is missing.`);
  } else {
    kvTable(el, rows(value));
  }
}

const resultRows = (r) => [
  ['fitness', fmt(r.fitness, 4)],
  ['distance (m)', fmt(r.distance_m, 3)],
  ['forward progress (m)', fmt(r.forward_m, 3)],
  ['speed (m/s)', fmt(r.speed_mps, 3)],
  ['simulated time (s)', fmt(r.time_s, 3)],
  ['fell', r.fell ? `yes, at ${fmt(r.fall_time_s, 3)} s` : 'no'],
  ['status', fmt(r.status)],
  ['uprightness (mean cos tilt)', fmt(r.upright, 3)],
  ['physics steps', fmt(r.steps, 0)],
  ...('energy_j' in r
    ? [['motor work (J)', fmt(r.energy_j, 1)], ['cost of transport', fmt(r.cost_of_transport, 3)]] : []),
  ...(r.course && typeof r.course === 'object' ? courseRows(r.course) : []),
  ...('engine' in r ? [['physics engine', fmt(r.engine)]] : []),
];

// A course trial's outcome (the "course" object of `gaitevo eval`, docs/FORMATS.md).
function courseRows(c) {
  return [
    ['course: waypoints reached', `${fmt(c.reached, 0)} of ${fmt(c.waypoints, 0)}`],
    ['course: completed', c.completed ? 'yes' : 'no'],
    ['course: progress along the path (m)', `${fmt(c.progress_m, 2)} of ${fmt(c.length_m, 2)}`],
    ['course: heading error (deg)', fmt(c.heading_error_deg, 1)],
  ];
}

const pct = (v) => (isNum(v) ? `${(100 * v).toFixed(1)} %` : '–');
const gaitRows = (g) => [
  ['gait class', fmt(g.gait_class)],
  ['steps left / right', `${fmt(g.steps_left, 0)} / ${fmt(g.steps_right, 0)}`],
  ['double support', pct(g.double_support)],
  ['flight', pct(g.flight)],
  ['largest torso tilt (deg)', fmt(g.max_tilt_deg, 1)],
];

function initGenome(gen) {
  const el = document.getElementById('genome-table');
  if (!gen || typeof gen !== 'object') { sectionNote(el, 'No genome details.'); return; }
  const order = ['generation', 'fitness', 'seed', 'genes', 'topology', 'model_fingerprint', 'gaitevo_version'];
  const keys = [...order.filter((k) => k in gen), ...Object.keys(gen).filter((k) => !order.includes(k))];
  kvTable(el, keys.map((k) => [k.replace(/_/g, ' '), Number.isInteger(gen[k]) ? String(gen[k]) : fmt(gen[k], 4)]));
}

function initConfig(config) {
  const el = document.getElementById('config');
  if (typeof config === 'string' && config.length > 0) {
    el.textContent = config;
  } else {
    problem('The configuration is missing.');
    el.textContent = '(missing)';
  }
}

export function initSummary(d) {
  requiredTable('result-table', d.result, 'The trial result', resultRows);
  requiredTable('gait-table', d.gait, 'The gait summary', gaitRows);
  initGenome(d.genome);
  initConfig(d.config);
}
