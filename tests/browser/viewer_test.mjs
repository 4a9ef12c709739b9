// Browser test of the web viewer (issue 8): headless Chromium (Debian `chromium`)
// driven by playwright-core loads the page from `plantshadow serve` and checks
// that the plan shows every facility and highlights exactly the changed ones.
//
//   node tests/browser/viewer_test.mjs PATH/TO/plantshadow
//
// It installs playwright-core itself with npm (into $PLANTSHADOW_NPM_CACHE or
// $TMPDIR/plantshadow-browser-test). Missing chromium or npm FAILS the test.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

const CHROMIUM = '/usr/bin/chromium';
const cli = process.argv[2] || process.env.PLANTSHADOW_CLI;
let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
}
function fatal(message) {
  console.error(`FAIL ${message}`);
  process.exit(1);
}

if (!cli || !fs.existsSync(cli)) fatal(`the plantshadow binary is needed as the first argument (got ${cli})`);
if (!fs.existsSync(CHROMIUM)) fatal(`${CHROMIUM} is missing: install the Debian package chromium (scripts/install-deps.sh)`);
if (spawnSync('npm', ['--version']).status !== 0) fatal('npm is missing: it installs playwright-core for this test');

const cache = process.env.PLANTSHADOW_NPM_CACHE || path.join(os.tmpdir(), 'plantshadow-browser-test');
fs.mkdirSync(cache, { recursive: true });
if (!fs.existsSync(path.join(cache, 'node_modules', 'playwright-core'))) {
  const npm = spawnSync('npm', ['install', '--no-save', '--no-audit', '--no-fund', '--prefix', cache, 'playwright-core@1'],
                        { stdio: 'inherit' });
  if (npm.status !== 0) fatal('npm install playwright-core failed');
}
const require = createRequire(path.join(cache, 'package.json'));
const { chromium } = require('playwright-core');

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ps-viewer-'));
const db = path.join(work, 'history.sqlite');
let serve = null;
let context = null;
try {
  // Two captures of paper-line on the virtual camera: F2 moved 0.5 m and F4 rotated 10 deg in between.
  const watch = spawnSync(cli, ['watch', '--scenario', 'paper-line', '--count', '2', '--every', '10m', '--quiet',
                                '--sim-move', 'F2:0.5:0:0@0', '--sim-move', 'F4:0:0:10@0', '--db', db],
                          { encoding: 'utf8' });
  if (watch.status !== 0) fatal(`watch failed: ${watch.stdout}${watch.stderr}`);
  console.log(watch.stdout.trim());

  serve = spawn(cli, ['serve', '--db', db, '--listen', '127.0.0.1:0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const port = await new Promise((resolve, reject) => {
    let text = '';
    const timer = setTimeout(() => reject(new Error(`serve did not start: ${text}`)), 20000);
    serve.stdout.on('data', (d) => {
      text += d;
      const m = text.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); resolve(Number(m[1])); }
    });
    serve.on('exit', (code) => reject(new Error(`serve exited ${code}: ${text}`)));
  });
  const base = `http://127.0.0.1:${port}`;
  const captures = await (await fetch(`${base}/api/captures`)).json();
  check(captures.length === 2, `the history holds 2 captures (${captures.length})`);
  const [newest, oldest] = [captures[0].id, captures[1].id];
  const plan = await (await fetch(`${base}/api/captures/${newest}/plan`)).json();
  const expectedIds = plan.facilities.map((f) => f.id).sort();
  const changes = await (await fetch(`${base}/api/changes?since=${oldest}&until=${newest}`)).json();
  const expectedChanged = changes.facilities.filter((f) => f.change !== 'unchanged' && f.change !== 'not seen')
                                 .map((f) => f.id).sort();
  check(JSON.stringify(expectedChanged) === JSON.stringify(['F2', 'F4']),
        `the API reports F2 and F4 changed (${expectedChanged})`);

  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'ps-chromium-'));
  context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${base}/?since=${oldest}`);
  await page.waitForSelector('#status[data-ready="true"]', { timeout: 20000 });
  const shown = await page.$$eval('#plan g.facility', (gs) => gs.map((g) => g.dataset.id).sort());
  check(JSON.stringify(shown) === JSON.stringify(expectedIds),
        `the plan shows every facility (${shown.length} of ${expectedIds.length})`);
  const highlighted = await page.$$eval('#plan g.facility.changed', (gs) => gs.map((g) => g.dataset.id).sort());
  check(JSON.stringify(highlighted) === JSON.stringify(expectedChanged),
        `the plan highlights exactly the changed facilities (${highlighted})`);
  const ellipses = await page.$$eval('#plan ellipse.sigma', (es) => es.length);
  check(ellipses === expectedIds.length, `every facility has its uncertainty ellipse (${ellipses})`);
  const status = await page.textContent('#status');
  check(/2 changed/.test(status), `the status line says 2 changed ("${status}")`);

  // History slider to the oldest capture: compared with itself, nothing is highlighted.
  await page.$eval('#history', (s) => { s.value = s.min; s.dispatchEvent(new Event('input')); });
  await page.waitForFunction((id) => document.getElementById('status').dataset.ready === 'true' &&
                                     document.getElementById('status').textContent.startsWith(`capture #${id}:`),
                             oldest, { timeout: 20000 });
  const label = await page.textContent('#capture-label');
  check(label.startsWith(`#${oldest}`), `the slider shows capture #${oldest} ("${label}")`);
  const after = await page.$$eval('#plan g.facility.changed', (gs) => gs.length);
  check(after === 0, `no highlight when the capture is the one compared with (${after})`);
  check(errors.length === 0, `no script errors (${errors.join('; ')})`);
} catch (e) {
  console.error(e);
  failures++;
} finally {
  if (context) await context.close();
  if (serve) serve.kill('SIGTERM');
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(failures === 0 ? 'viewer test: passed' : `viewer test: ${failures} failure(s)`);
process.exit(failures === 0 ? 0 : 1);
