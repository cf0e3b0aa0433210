#!/usr/bin/env node
// Opens a generated report from file:// in headless Debian chromium (playwright-core) and
// checks what a person would: no console errors, no network requests, the robot drawn in
// the 3-D canvas in its first pose before any animation frame, one fitness point per
// generation with hover values, the time slider changing the rendered pose, the world of
// the trajectory drawn where its JSON puts it (a ground plane z = 0 when it has none).
// Saves screenshots under --out-dir.
//
// usage: node browser_test.mjs --report FILE.html --out-dir DIR --node-modules DIR
//          [--generations N] [--expect-problem TEXT] [--max-bytes N]
//          [--strip KEY,KEY]   first removes these keys from the page's data (a report with
//                              missing parts; dotted for nested keys: trajectory.world),
//                              writes it under --out-dir and opens that
//          [--world FILE]      first sets the trajectory's world to FILE's JSON, likewise
import { mkdirSync, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import zlib from 'node:zlib';

const args = process.argv.slice(2);
function arg(name, fallback) {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
}
let reportPath = path.resolve(arg('--report'));
const outDir = path.resolve(arg('--out-dir', '.'));
const strip = arg('--strip', null);
const nodeModules = path.resolve(arg('--node-modules', 'node_modules'));
const generations = arg('--generations') === undefined ? null : Number(arg('--generations'));
const expectProblem = arg('--expect-problem', null);
const maxBytes = Number(arg('--max-bytes', String(5 * 1024 * 1024)));
const chromiumPath = arg('--chromium', '/usr/bin/chromium');
const worldFile = arg('--world', null);
mkdirSync(outDir, { recursive: true });

// The page's data block: where it starts and ends in the html, and its JSON.
function pageData(html) {
  const open = '<script type="application/json" id="gaitevo-data">';
  const a = html.indexOf(open) + open.length;
  const b = html.indexOf('</script>', a);
  return { a, b, data: JSON.parse(html.slice(a, b)) };
}
// The same page with its data changed by edit(data), written under --out-dir.
function rewritePage(file, suffix, edit) {
  const html = readFileSync(file, 'utf8');
  const { a, b, data } = pageData(html);
  edit(data);
  const out = path.join(outDir, `${path.basename(file, '.html')}-${suffix}.html`);
  writeFileSync(out, html.slice(0, a) + JSON.stringify(data).replace(/</g, '\\u003c') + html.slice(b));
  return out;
}
if (strip !== null) {
  reportPath = rewritePage(reportPath, `without-${strip.replace(/,/g, '-')}`, (data) => {
    for (const key of strip.split(',')) {
      const parts = key.split('.');
      const owner = parts.slice(0, -1).reduce((o, k) => (o ? o[k] : undefined), data);
      if (owner) delete owner[parts.at(-1)];
    }
  });
}
let robustness = null;  // the battery set into the --world page
if (worldFile !== null) {
  const world = JSON.parse(readFileSync(worldFile, 'utf8'));
  // A cached robustness battery of two conditions, in the form `gaitevo robustness --json` gives.
  const entry = (name, group, passed) => ({ name, group, duration_s: 30, overrides: [], passed, forward_m: passed ? 20 : 3,
    distance_m: 20, speed_mps: passed ? 0.667 : 0.1, fell: !passed, fall_time_s: passed ? 0 : 4.2, status: 'ok',
    gait_class: 'walk' });
  robustness = { battery_version: 1, push_impulse: 20, min_speed_mps: 0.5, conditions: 2, passed: 1, pass_rate: 0.5,
    groups: { nominal: { conditions: 1, passed: 1, pass_rate: 1 }, push: { conditions: 1, passed: 0, pass_rate: 0 } },
    entries: [entry('nominal-60s', 'nominal', true), entry('push-000-0', 'push', false)], genome_path: 'g.genome' };
  // With a course's outcome too, as `gaitevo eval` gives it for a course trial.
  const course = { waypoints: 3, reached: 2, completed: false, progress_m: 11.2, length_m: 17.4, heading_error_deg: 6.1 };
  reportPath = rewritePage(reportPath, `with-${path.basename(worldFile, '.json')}`, (data) => {
    data.trajectory.world = world;
    if (data.result) data.result.course = course;
    data.robustness = robustness;
  });
}
const name = path.basename(reportPath, '.html');

const require = createRequire(path.join(nodeModules, 'index.js'));
const { chromium } = require('playwright-core');

let passed = 0;
let failed = 0;
function check(what, ok, detail = '') {
  if (ok) { passed++; console.log(`ok   ${what}${detail ? ` (${detail})` : ''}`); }
  else { failed++; console.log(`FAIL ${what}${detail ? `: ${detail}` : ''}`); }
}

// Minimal PNG decoder (8-bit RGB/RGBA, not interlaced): what chromium's screenshots are.
function decodePng(buf) {
  let pos = 8;
  let width = 0; let height = 0; let colorType = 0; let depth = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('latin1', pos + 4, pos + 8);
    const body = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4); depth = body[8]; colorType = body[9];
      if (body[12] !== 0) throw new Error('interlaced PNG');
    } else if (type === 'IDAT') idat.push(body);
    else if (type === 'IEND') break;
    pos += 12 + len;
  }
  if (depth !== 8 || (colorType !== 6 && colorType !== 2)) throw new Error(`PNG type ${colorType}/${depth} unsupported`);
  const bpp = colorType === 6 ? 4 : 3;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const out = Buffer.alloc(width * height * 4);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)];
    const line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let i = 0; i < stride; i++) {
      const a = i >= bpp ? line[i - bpp] : 0;
      const b = prev[i];
      const c = i >= bpp ? prev[i - bpp] : 0;
      let v = line[i];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) {
        const p = a + b - c; const pa = Math.abs(p - a); const pb = Math.abs(p - b); const pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      line[i] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      out[(y * width + x) * 4] = line[x * bpp];
      out[(y * width + x) * 4 + 1] = line[x * bpp + 1];
      out[(y * width + x) * 4 + 2] = line[x * bpp + 2];
      out[(y * width + x) * 4 + 3] = bpp === 4 ? line[x * bpp + 3] : 255;
    }
    prev = line;
  }
  return { width, height, data: out };
}
// Pixel counts: differing from the scene background, and robot-coloured (blue left side,
// red right side).
function pixelStats(img) {
  const bg = [0xdf, 0xe8, 0xf0];
  let nonBackground = 0; let blue = 0; let red = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    const r = img.data[i]; const g = img.data[i + 1]; const b = img.data[i + 2];
    if (Math.abs(r - bg[0]) + Math.abs(g - bg[1]) + Math.abs(b - bg[2]) > 24) nonBackground++;
    if (b - r > 60 && b > 110) blue++;
    if (r - b > 60 && r > 140) red++;
  }
  return { nonBackground, blue, red, total: img.width * img.height };
}
function differingPixels(a, b) {
  if (a.width !== b.width || a.height !== b.height) return a.width * a.height;
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    if (Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]) > 30) n++;
  }
  return n;
}

// ---- the world: what the trajectory's JSON says against what the replay drew -----------
const dot3 = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const unit = (v) => { const n = Math.hypot(...v); return v.map((x) => x / n); };
const maxDiff = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));
const quatDiff = (a, b) => Math.min(maxDiff(a, b), maxDiff(a, b.map((x) => -x)));  // q and -q: one rotation
const fmtVec = (v) => `[${v.map((x) => x.toFixed(4)).join(', ')}]`;
// What a trajectory without a world must show.
const GROUND_Z0 = { geoms: [{ type: 'plane', normal: [0, 0, 1], offset: 0, role: 'ground' }], markers: [], polylines: [] };

// The ground under (x, y) from the JSON: the highest plane that faces up there.
function groundUnder(world, x, y) {
  let best = { z: 0, normal: [0, 0, 1] };
  let found = false;
  for (const g of world.geoms) {
    if (g.type !== 'plane') continue;
    const n = unit(g.normal);
    if (n[2] < 0.05) continue;
    const z = (g.offset / Math.hypot(...g.normal) - n[0] * x - n[1] * y) / n[2];
    if (!found || z > best.z) { best = { z, normal: n }; found = true; }
  }
  return best;
}

// One geom of the JSON against the drawn object d (world.js describeWorld).
function checkGeom(g, i, d) {
  const what = `world geom ${i} (${g.type}, ${g.role})`;
  check(`${what} is drawn as a ${g.type} with its role`, d && d.kind === g.type && d.role === g.role && d.visible,
    d ? `${d.kind}, ${d.role}` : 'not found');
  if (!d) return;
  if (g.type === 'plane') {
    const n = unit(g.normal);
    check(`${what}: the drawn quad faces along the JSON normal`, maxDiff(d.normal, n) < 1e-6, `${fmtVec(d.normal)} vs ${fmtVec(n)}`);
    const off = dot3(n, d.position);
    check(`${what}: the drawn quad lies in the plane (normal . centre = offset)`, Math.abs(off - g.offset / Math.hypot(...g.normal)) < 1e-6, `${off}`);
  } else {
    check(`${what}: drawn at its pos`, maxDiff(d.position, g.pos) < 1e-9, fmtVec(d.position));
  }
  if (g.type === 'box') {
    check(`${what}: drawn with its full extents`, maxDiff(d.size, g.size) < 1e-9, fmtVec(d.size));
    check(`${what}: drawn with its orientation (w x y z)`, quatDiff(d.quat, unit(g.quat)) < 1e-6, fmtVec(d.quat));
  }
  if (g.type === 'sphere') check(`${what}: drawn with its radius`, Math.abs(d.radius - g.radius) < 1e-9, String(d.radius));
}

// The world objects, the markers, the polylines and the CoM path on the ground.
async function checkWorld(page, data) {
  const given = data.trajectory && data.trajectory.world;
  const world = given || GROUND_Z0;
  const drawn = await page.evaluate(() => {
    const r = window.gaitevoReport.replay;
    const c = r.comPath();
    return { objects: r.world(), fallback: r.worldFallback, com: Array.from(c.points) };
  });
  check(given ? 'the replay draws the world of the trajectory' : 'a trajectory without a world is drawn on a ground plane z = 0',
    drawn.fallback === !given);
  const byName = new Map(drawn.objects.map((o) => [o.name, o]));
  const expected = world.geoms.length + world.markers.length + world.polylines.length;
  check('one drawn world object per geom, marker and polyline', drawn.objects.length === expected, `${drawn.objects.length}, expected ${expected}`);
  world.geoms.forEach((g, i) => checkGeom(g, i, byName.get(`world.geom.${i}`)));
  world.markers.forEach((m, i) => {
    const d = byName.get(`world.marker.${i}`);
    check(`world marker ${i} is drawn at its pos with its label`, d && maxDiff(d.position, m.pos) < 1e-9 && d.label === m.label,
      d ? `${fmtVec(d.position)} "${d.label}"` : 'not found');
  });
  world.polylines.forEach((p, i) => {
    const d = byName.get(`world.polyline.${i}`);
    check(`world polyline ${i} (${p.role}) is drawn through its ${p.points.length} points`, d && d.points === p.points.length && d.role === p.role,
      d ? `${d.points} points` : 'not found');
  });
  // The CoM path: one point per frame, 1 cm above the ground under the centre of mass.
  const frames = data.trajectory.frames;
  let worst = 0;
  frames.forEach((f, k) => {
    const g = groundUnder(world, f.com[0], f.com[1]);
    const want = [f.com[0] + 0.01 * g.normal[0], f.com[1] + 0.01 * g.normal[1], g.z + 0.01 * g.normal[2]];
    worst = Math.max(worst, maxDiff(drawn.com.slice(3 * k, 3 * k + 3), want));
  });
  check('the CoM path has a point per frame, 1 cm above the ground under the centre of mass',
    drawn.com.length === 3 * frames.length && worst < 1e-4, `${drawn.com.length / 3} points, largest error ${worst.toExponential(2)} m`);
  return drawn.objects.map((o) => o.name);
}

// Every world object whose centre is in the view of frame 0 is seen: hiding it changes the image.
async function checkWorldSeen(page, names) {
  await page.evaluate(() => window.gaitevoReport.replay.seek(-1e9));
  const base = await canvasShot(page, path.join(outDir, `${name}-world.png`));
  for (const n of names) {
    const inView = await page.evaluate((objName) => {
      const r = window.gaitevoReport.replay;
      const v = r.scene.getObjectByName(objName).position.clone().project(r.camera);
      return Math.abs(v.x) < 1 && Math.abs(v.y) < 1 && v.z < 1;
    }, n);
    if (!inView) { console.log(`     (${n}: its centre is out of view at frame 0, not looked for)`); continue; }
    const setVisible = (on) => page.evaluate(([objName, v]) => {
      const r = window.gaitevoReport.replay;
      r.scene.getObjectByName(objName).visible = v;
      r.notify();
    }, [n, on]);
    await setVisible(false);
    const without = await canvasShot(page, undefined);
    await setVisible(true);
    const diff = differingPixels(base, without);
    check(`${n} is seen in the first view (hiding it changes the image)`, diff > 100, `${diff} pixels differ`);
  }
}

const flags = ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

async function openPage(context, { freezeAnimation }) {
  const page = await context.newPage();
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`uncaught: ${e.message}`));
  if (freezeAnimation) {
    // No animation frame ever runs: whatever the canvas shows was drawn during load.
    await page.addInitScript(() => { window.requestAnimationFrame = () => 0; });
  }
  // Generous: on a loaded machine (two evolutions and the test suite on two cores) a first
  // load took over 30 s; the ctest TIMEOUT (300 s) still bounds the test.
  await page.goto(pathToFileURL(reportPath).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.gaitevoReport && window.gaitevoReport.ready, null, { timeout: 120000 });
  return { page, consoleErrors };
}

async function canvasShot(page, file) {
  // A clip of the page rather than an element screenshot: no waiting for animation frames.
  const box = await page.locator('#scene').boundingBox();
  const clip = { x: Math.ceil(box.x), y: Math.ceil(box.y), width: Math.floor(box.width) - 1, height: Math.floor(box.height) - 1 };
  const buf = await page.screenshot({ path: file, clip });
  return decodePng(buf);
}

async function main() {
  const size = statSync(reportPath).size;
  check(`report size under ${maxBytes} bytes`, size < maxBytes, `${size} bytes`);
  const userDataDir = mkdtempSync(path.join(os.tmpdir(), 'gaitevo-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: chromiumPath, headless: true, args: flags,
    viewport: { width: 1280, height: 900 }, deviceScaleFactor: 1,
  });
  const requests = [];
  const reportUrl = pathToFileURL(reportPath).href;
  context.on('request', (r) => { if (r.url() !== reportUrl) requests.push(r.url()); });
  try {
    if (expectProblem !== null) {
      const { page, consoleErrors } = await openPage(context, { freezeAnimation: false });
      const shown = await page.locator('#problems').isVisible();
      const text = await page.locator('#problems').innerText();
      check('the in-page error box is shown', shown, text.replace(/\s+/g, ' ').slice(0, 200));
      check(`it names the missing part ("${expectProblem}")`, text.includes(expectProblem));
      check('no console errors', consoleErrors.length === 0, consoleErrors.join(' | '));
      await page.screenshot({ path: path.join(outDir, `${name}.png`), fullPage: true });
      await page.close();
    } else {
      // 1 - First pose at load, with animation frames switched off.
      {
        const { page, consoleErrors } = await openPage(context, { freezeAnimation: true });
        const img = await canvasShot(page, path.join(outDir, `${name}-first-pose.png`));
        const s = pixelStats(img);
        check('3-D canvas has non-background pixels before any animation frame', s.nonBackground > s.total * 0.05, JSON.stringify(s));
        check('robot bodies are drawn in the first pose (blue and red pixels)', s.blue > 200 && s.red > 200, `blue ${s.blue}, red ${s.red}`);
        const k = await page.evaluate(() => window.gaitevoReport.replay.frameIndex());
        check('the first pose is frame 0', k === 0, `frame ${k}`);
        check('no console errors (first load)', consoleErrors.length === 0, consoleErrors.join(' | '));
        await page.close();
      }
      // 2 - The live page.
      const { page, consoleErrors } = await openPage(context, { freezeAnimation: false });
      const problems = await page.evaluate(() => window.gaitevoReport.problems);
      check('the page lists no problems', problems.length === 0, problems.join(' | '));
      // The result table: the cost of transport, and a course's outcome when the trial had one.
      const result = pageData(readFileSync(reportPath, 'utf8')).data.result || {};
      const resultText = await page.evaluate(() => document.getElementById('result-table').textContent);
      if (robustness) {
        const rob = await page.evaluate(() => ({
          summary: document.getElementById('robustness-summary').textContent,
          rows: [...document.querySelectorAll('#robustness-table tr')].map((tr) => [tr.className, tr.textContent]),
        }));
        check('the robustness section shows the pass rate overall and per group',
          rob.summary.includes('1 of 2 (50.0 %)') && rob.summary.includes('push') && rob.summary.includes('0 of 1'), rob.summary);
        check('the robustness table has a row per condition, passed and failed marked',
          rob.rows.length === 3 && rob.rows[1][0] === 'pass' && rob.rows[2][0] === 'fail' && rob.rows[2][1].includes('FAIL'),
          JSON.stringify(rob.rows));
      }
      check('the result table shows the cost of transport', resultText.includes('cost of transport'), resultText);
      check(result.course ? 'the result table shows the course: waypoints reached, progress' : 'no course rows without a course',
        resultText.includes('waypoints reached') === Boolean(result.course)
          && (!result.course || resultText.includes(`${result.course.reached} of ${result.course.waypoints}`)), resultText);
      await page.waitForTimeout(700);  // let it play a little
      const playing = await page.evaluate(() => window.gaitevoReport.replay.playing);
      check('the replay plays on its own', playing);

      // Fitness plot: one point per generation, hover shows values.
      const fit = await page.evaluate(() => {
        const f = window.gaitevoReport.fitness;
        return f ? { points: f.points, gens: f.generations, series: f.plot.series.length, len: f.plot.data.map((d) => d.length) } : null;
      });
      if (generations !== null) check('the fitness plot exists', fit !== null);
      else check('a report without a run has no fitness plot', fit === null);
      if (fit && generations !== null) {
        check('the fitness plot has one point per generation', fit.points === generations && fit.len.every((n) => n === generations),
          `points ${fit.points}, expected ${generations}`);
        const distinct = new Set(fit.gens).size;
        check('each generation once', distinct === generations);
      }
      if (fit) {
        const box = await page.locator('#fitness-plot .u-over').boundingBox();
        await page.mouse.move(box.x + box.width * 0.5, box.y + box.height * 0.5);
        await page.waitForTimeout(100);
        const legend = await page.locator('#fitness-plot .u-legend .u-series').nth(1).innerText();
        check('hovering the fitness plot shows the best value', /\d/.test(legend), legend.replace(/\s+/g, ' '));
      }
      const traces = await page.evaluate(() => window.gaitevoReport.traces || null);
      check('joint trace plots are drawn', traces && traces.joints.length > 0, traces ? traces.joints.join(', ') : 'none');
      const contacts = await page.evaluate(() => window.gaitevoReport.contacts || null);
      check('the foot contact plot is drawn', contacts && contacts.sides.length === 2, contacts ? contacts.sides.join(',') : 'none');

      // Time slider: scrubbing pauses and changes the rendered pose.
      const slider = page.locator('#time');
      await slider.scrollIntoViewIfNeeded();
      const sb = await slider.boundingBox();
      await page.mouse.click(sb.x + 3, sb.y + sb.height / 2);
      await page.waitForTimeout(150);
      const a = await page.evaluate(() => ({ t: window.gaitevoReport.replay.time, playing: window.gaitevoReport.replay.playing, poses: window.gaitevoReport.replay.poses() }));
      check('scrubbing pauses the replay', a.playing === false);
      const imgA = await canvasShot(page, path.join(outDir, `${name}-slider-start.png`));
      await page.mouse.click(sb.x + sb.width * 0.6, sb.y + sb.height / 2);
      await page.waitForTimeout(150);
      const b = await page.evaluate(() => ({ t: window.gaitevoReport.replay.time, poses: window.gaitevoReport.replay.poses() }));
      const imgB = await canvasShot(page, path.join(outDir, `${name}-slider-60pct.png`));
      check('the slider moves the replay time', b.t > a.t + 0.1, `${a.t.toFixed(2)} s -> ${b.t.toFixed(2)} s`);
      let maxMove = 0;
      a.poses.forEach((p, i) => { for (let j = 0; j < 7; j++) maxMove = Math.max(maxMove, Math.abs(p[j] - b.poses[i][j])); });
      check('the slider changes the body poses', maxMove > 1e-3, `largest change ${maxMove.toFixed(4)}`);
      const diff = differingPixels(imgA, imgB);
      check('the slider changes the rendered image', diff > 500, `${diff} pixels differ`);
      const sB = pixelStats(imgB);
      check('the robot is still drawn after scrubbing', sB.blue > 100 && sB.red > 100, JSON.stringify(sB));

      // The world.
      const data = pageData(readFileSync(reportPath, 'utf8')).data;
      const worldNames = await checkWorld(page, data);
      await checkWorldSeen(page, worldNames);

      await page.evaluate(() => window.scrollTo(0, 0));
      await page.screenshot({ path: path.join(outDir, `${name}.png`), fullPage: true });
      check('no console errors', consoleErrors.length === 0, consoleErrors.join(' | '));
      await page.close();
    }
    check('no network requests', requests.length === 0, requests.slice(0, 5).join(', '));
  } finally {
    await context.close();
    rmSync(userDataDir, { recursive: true, force: true });
  }
  console.log(`screenshots in ${outDir}`);
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed === 0 ? 0 : 1);
}
main().catch((e) => { console.log(`FAIL ${e.stack || e}`); console.log(`${passed} passed, ${failed + 1} failed`); process.exit(1); });
