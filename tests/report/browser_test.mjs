#!/usr/bin/env node
// Opens a generated report from file:// in headless Debian chromium (playwright-core) and
// checks what a person would: no console errors, no network requests, the robot drawn in
// the 3-D canvas in its first pose before any animation frame, one fitness point per
// generation with hover values, the time slider changing the rendered pose. Saves
// screenshots under --out-dir.
//
// usage: node browser_test.mjs --report FILE.html --out-dir DIR --node-modules DIR
//          [--generations N] [--expect-problem TEXT] [--max-bytes N]
//          [--strip KEY,KEY]   first removes these keys from the page's data (a report with
//                              missing parts), writes it under --out-dir and opens that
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
mkdirSync(outDir, { recursive: true });
if (strip !== null) {
  // The same page with parts of its data taken out.
  const html = readFileSync(reportPath, 'utf8');
  const open = '<script type="application/json" id="gaitevo-data">';
  const a = html.indexOf(open) + open.length;
  const b = html.indexOf('</script>', a);
  const data = JSON.parse(html.slice(a, b));
  for (const key of strip.split(',')) delete data[key];
  const stripped = path.join(outDir, `${path.basename(reportPath, '.html')}-without-${strip.replace(/,/g, '-')}.html`);
  writeFileSync(stripped, html.slice(0, a) + JSON.stringify(data).replace(/</g, '\\u003c') + html.slice(b));
  reportPath = stripped;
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
  await page.goto(pathToFileURL(reportPath).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.gaitevoReport && window.gaitevoReport.ready, null, { timeout: 30000 });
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
