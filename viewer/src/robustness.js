// The robustness battery section: the cached result of `gaitevo robustness` (docs/ROBUSTNESS.md)
// when the report's genome has one, as a pass rate per condition group and one row per condition
// with the command that replays it.
import { fmt, kvTable, sectionNote } from './page.js';

const pct = (p, n) => `${p} of ${n} (${(100 * p / Math.max(1, n)).toFixed(1)} %)`;

function groupRows(b) {
  const rows = [['all conditions', pct(b.passed, b.conditions)]];
  for (const [name, g] of Object.entries(b.groups || {})) rows.push([name, pct(g.passed, g.conditions)]);
  return rows;
}

function conditionTable(el, b) {
  el.replaceChildren();
  const head = document.createElement('tr');
  for (const h of ['condition', 'group', 'forward (m)', 'speed (m/s)', 'fell at (s)', 'result']) {
    const th = document.createElement('th');
    th.textContent = h;
    head.appendChild(th);
  }
  el.appendChild(head);
  for (const e of b.entries || []) {
    const tr = document.createElement('tr');
    tr.className = e.passed ? 'pass' : 'fail';
    tr.title = `gaitevo eval --genome ${b.genome_path || 'FILE'} --condition ${e.name} --replay ${e.name}.html`;
    for (const v of [e.name, e.group, fmt(e.forward_m, 2), fmt(e.speed_mps, 3), e.fell ? fmt(e.fall_time_s, 2) : '–',
      e.passed ? 'pass' : 'FAIL']) {
      const td = document.createElement('td');
      td.textContent = v;
      tr.appendChild(td);
    }
    el.appendChild(tr);
  }
}

export function initRobustness(b) {
  const summary = document.getElementById('robustness-summary');
  const table = document.getElementById('robustness-table');
  if (!b || typeof b !== 'object' || !Array.isArray(b.entries)) {
    sectionNote(summary, 'No battery for this genome yet: `gaitevo robustness --genome FILE` runs it and caches it '
      + 'beside the file (FILE.robustness.json); the report shows it from then on. A run with run.battery = true '
      + 'does it for its champion at the end.');
    return;
  }
  kvTable(summary, groupRows(b));
  conditionTable(table, b);
  const note = document.getElementById('robustness-note');
  note.textContent = `Each condition ${fmt(b.entries[1] ? b.entries[1].duration_s : 30, 0)} s unless named; passed: no fall `
    + `and at least ${fmt(b.min_speed_mps, 1)} m/s forward. Pushes of ${fmt(b.push_impulse, 0)} N s. `
    + 'Hover a row for the command that replays it.';
}
