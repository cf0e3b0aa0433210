// gaitevo report page: reads the JSON that `gaitevo report` embedded in the page and draws
// the fitness curve, the joint traces, the foot contacts and a 3-D replay of the trial.
// Everything is inlined; the page fetches nothing. Format: docs/REPORT.md.
//
// Modules: data.js reads and checks the data; page.js holds the problem box and the test
// API; summary.js the text parts; plots.js the uPlot charts; replay/ the three.js replay.
// This file only wires them, each section on its own, so one broken part leaves the others
// working.
import { readData } from './data.js';
import { api, problem, safely } from './page.js';
import { initFitness, initTraces, noteMissingContacts, resizePlots, showPlotTime } from './plots.js';
import { initReplay } from './replay/index.js';
import { initHeader, initSummary, initWarnings } from './summary.js';
import { initRobustness } from './robustness.js';

window.gaitevoReport = api;  // what the browser tests read (and handy in the console)

// No replay: no empty canvas, no controls that do nothing.
function disableReplay() {
  document.getElementById('viewport').classList.add('failed');
  for (const el of document.querySelectorAll('#replay-section .controls :is(input, select, button)')) el.disabled = true;
}

function start(data) {
  let replay = null;
  safely('Header', null, () => initHeader(data));
  safely('Warnings', null, () => initWarnings(data.warnings));
  safely('3-D replay', document.getElementById('viewport'), () => { replay = initReplay(data.trajectory, showPlotTime); });
  if (replay) api.replay = replay;
  else disableReplay();
  safely('Fitness curve', document.getElementById('fitness-plot'), () => initFitness(data.stats));
  safely('Joint traces', document.getElementById('trace-plots'), () => initTraces(data, (t) => replay && replay.seek(t)));
  noteMissingContacts();
  if (replay) replay.notify();  // the plots' time lines at the replay's time
  safely('Summary', null, () => initSummary(data));
  safely('Robustness battery', document.getElementById('robustness-summary'), () => initRobustness(data.robustness));

  let resizeTimer = 0;
  window.addEventListener('resize', () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => { resizePlots(); if (replay) replay.resize(); }, 100);
  });
}

let data = null;
try {
  data = readData();
} catch (e) {
  problem(`The report data cannot be read: ${e.message}.`);
}
if (data) start(data);
api.ready = true;
