// The page's own parts: the API the browser tests read (window.gaitevoReport), the problem
// box, messages in place of a section, number formatting and key-value tables.
import { isNum } from './data.js';

// Filled by the sections as they start: problems, warnings, fitness, traces, contacts,
// replay; `ready` once every section has run.
export const api = { problems: [], warnings: [], ready: false };

// Every missing or malformed part of the data is listed at the top of the page and in place
// of the section that needs it; the rest of the page still works.
export function problem(msg) {
  api.problems.push(msg);
  const li = document.createElement('li');
  li.textContent = msg;
  document.getElementById('problem-list').appendChild(li);
  document.getElementById('problems').hidden = false;
}

function sectionMessage(el, className, msg) {
  const div = document.createElement('div');
  div.className = className;
  div.textContent = msg;
  el.replaceChildren(div);
}
export function sectionError(el, msg) { sectionMessage(el, 'section-error', msg); }
export function sectionNote(el, msg) { sectionMessage(el, 'section-note', msg); }

// Runs one section's start; an error becomes a problem, shown in place of the section `el`.
export function safely(name, el, fn) {
  try {
    fn();
  } catch (e) {
    const msg = `${name}: ${e.message}`;
    problem(msg);
    if (el) sectionError(el, msg);
  }
}

export function fmt(v, digits = 3) {
  if (v === null || v === undefined) return '–';
  if (typeof v === 'number' && Number.isInteger(v) && Math.abs(v) > 1e6) return String(v);
  if (typeof v === 'number') return isNum(v) ? v.toFixed(digits) : String(v);
  return String(v);
}

export function kvTable(el, rows) {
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
