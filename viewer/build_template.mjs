#!/usr/bin/env node
// Builds the report template: bundles src/main.js, the ES modules it imports (src/*.js,
// src/replay/*.js), three.js and uPlot into one classic script (esbuild: file:// pages
// cannot import modules), inlines it and the CSS into src/template.html, and writes ONE html
// file that `gaitevo report` fills by replacing @@GAITEVO_TITLE@@ and @@GAITEVO_DATA@@.
//
// usage: node build_template.mjs --node-modules DIR --out FILE
import { mkdirSync, readFileSync, writeFileSync, renameSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
function arg(name, fallback) {
  const i = args.indexOf(name);
  if (i >= 0 && i + 1 < args.length) return args[i + 1];
  if (fallback !== undefined) return fallback;
  console.error(`build_template: missing ${name}`);
  process.exit(2);
}
const nodeModules = path.resolve(arg('--node-modules', path.join(here, 'node_modules')));
const out = path.resolve(arg('--out'));

const require = createRequire(path.join(nodeModules, 'index.js'));
const esbuild = require('esbuild');

const bundle = esbuild.buildSync({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['chrome100', 'firefox100', 'safari15'],
  nodePaths: [nodeModules],
  legalComments: 'eof',
  write: false,
  logLevel: 'warning',
});
const js = bundle.outputFiles[0].text;
const css = readFileSync(path.join(nodeModules, 'uplot', 'dist', 'uPlot.min.css'), 'utf8') + '\n' +
            readFileSync(path.join(here, 'src', 'style.css'), 'utf8');
const template = readFileSync(path.join(here, 'src', 'template.html'), 'utf8');

function fail(msg) {
  console.error(`build_template: ${msg}`);
  process.exit(1);
}
if (/<\/script/i.test(js)) fail('the bundled script contains "</script"; it cannot be inlined');
if (/<\/style/i.test(css)) fail('the CSS contains "</style"; it cannot be inlined');
for (const token of ['/*@@GAITEVO_CSS@@*/', '//@@GAITEVO_JS@@']) {
  if (template.split(token).length !== 2) fail(`template must hold ${token} exactly once`);
}
const html = template.replace('/*@@GAITEVO_CSS@@*/', () => css)
                     .replace('//@@GAITEVO_JS@@', () => js);
// The C++ side fills these two; each must occur exactly once in the final file.
for (const token of ['@@GAITEVO_TITLE@@', '@@GAITEVO_DATA@@']) {
  const n = html.split(token).length - 1;
  if (n !== 1) fail(`the template holds ${token} ${n} times, expected once`);
}
if (html.indexOf('@@GAITEVO_TITLE@@') > html.indexOf('@@GAITEVO_DATA@@')) fail('title placeholder must come first');

mkdirSync(path.dirname(out), { recursive: true });
const tmp = `${out}.tmp${process.pid}`;
writeFileSync(tmp, html);
renameSync(tmp, out);
console.log(`build_template: wrote ${out} (${html.length} bytes; script ${js.length}, css ${css.length})`);
