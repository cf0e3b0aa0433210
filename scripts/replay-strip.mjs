// An image strip of a replay (the paper's Fig. 8): the 3-D view of a replay page
// (`gaitevo eval --replay FILE.html`) at several times, one PNG each, in headless chromium.
//
// usage: node scripts/replay-strip.mjs --replay FILE.html --times 2,4,6,8 --out-dir DIR
//          [--node-modules build/viewer/npm/node_modules] [--chromium /usr/bin/chromium]
//          [--width 480] [--height 360]
// Writes DIR/<name>-t<seconds>.png per time and prints their paths. The camera follows the
// centre of mass as in the page; the replay is paused at each time before the screenshot.
import { mkdirSync, mkdtempSync } from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
function arg(name, fallback) {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
}
const replay = arg('--replay');
if (!replay) {
  console.error('replay-strip: --replay FILE.html is required');
  process.exit(2);
}
const times = arg('--times', '1,3,5,7').split(',').map(Number);
if (times.some((t) => !Number.isFinite(t) || t < 0)) {
  console.error(`replay-strip: --times ${arg('--times')}: expected seconds separated by commas`);
  process.exit(2);
}
const outDir = path.resolve(arg('--out-dir', '.'));
const nodeModules = path.resolve(arg('--node-modules', 'build/viewer/npm/node_modules'));
const width = Number(arg('--width', '480'));
const height = Number(arg('--height', '360'));
mkdirSync(outDir, { recursive: true });
const require = createRequire(path.join(nodeModules, 'index.js'));
const { chromium } = require('playwright-core');

const context = await chromium.launchPersistentContext(mkdtempSync(path.join(os.tmpdir(), 'gaitevo-strip-')), {
  executablePath: arg('--chromium', '/usr/bin/chromium'), headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--no-first-run'],
  viewport: { width: width + 40, height: height + 400 }, deviceScaleFactor: 1,
});
try {
  const page = await context.newPage();
  await page.goto(pathToFileURL(path.resolve(replay)).href);
  await page.waitForFunction(() => window.gaitevoReport && window.gaitevoReport.replay, null, { timeout: 60000 });
  await page.evaluate(({ w, h }) => {
    const scene = document.getElementById('scene');
    scene.style.width = `${w}px`;
    scene.style.height = `${h}px`;
    window.gaitevoReport.replay.pause();
    window.gaitevoReport.replay.resize();
  }, { w: width, h: height });
  const name = path.basename(replay, '.html');
  for (const t of times) {
    await page.evaluate((s) => { window.gaitevoReport.replay.seek(s); window.gaitevoReport.replay.notify(); }, t);
    await page.waitForTimeout(100);
    const box = await page.locator('#scene').boundingBox();
    const file = path.join(outDir, `${name}-t${t}.png`);
    await page.screenshot({ path: file, clip: { x: Math.ceil(box.x), y: Math.ceil(box.y), width: width - 1, height: height - 1 } });
    console.log(file);
  }
} finally {
  await context.close();
}
