// Opens a report.html in headless Chromium (Debian's, driven by playwright-core) and checks
// what a reader relies on: the page becomes ready, every plot is drawn with data, a click on a
// time plot seeks the replay to the time under the pointer, the replay draws something.
//
//   node test/report_browser_test.mjs REPORT.html [--screenshot PNG] [--chromium PATH]
//
// Exit codes: 0 pass, 1 a check failed, 77 Chromium is missing (a skip, not a pass).
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const option = (name) => {
  const i = args.indexOf(name);
  return i >= 0 ? args.splice(i, 2)[1] : undefined;
};
const screenshot = option('--screenshot');
const executable = option('--chromium') || process.env.CIMPC_CHROMIUM || '/usr/bin/chromium';
const report = args[0];
if (!report) {
  console.error('usage: node test/report_browser_test.mjs REPORT.html [--screenshot PNG] [--chromium PATH]');
  process.exit(2);
}
if (!fs.existsSync(executable)) {
  console.log(`CIMPC-TEST-SKIPPED: chromium not found at ${executable} (apt-get install chromium)`);
  process.exit(77);
}

const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'cimpc-report-chromium-'));
const browser = await chromium.launch({
  executablePath: executable,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--no-first-run', '--disable-quic', '--disable-dev-shm-usage'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  // the page must not reach the network: every request but the file itself is a failure
  const requests = [];
  page.on('request', (r) => { if (!r.url().startsWith('file:')) requests.push(r.url()); });
  await page.goto(pathToFileURL(path.resolve(report)).href + '?paused', { waitUntil: 'load' });
  await page.waitForFunction(() => document.body.dataset.ready !== 'false', null, { timeout: 60000 });
  const ready = await page.evaluate(() => [document.body.dataset.ready, document.body.dataset.error || '']);
  check(ready[0] === 'true', `page ready (data-ready=${ready[0]} ${ready[1]})`);
  check(errors.length === 0, `no page errors ${errors.join('; ')}`);
  check(requests.length === 0, `no network requests ${requests.join(' ')}`);
  if (ready[0] !== 'true') throw new Error('the page is not ready');

  const data = await page.evaluate(() => JSON.parse(document.getElementById('cimpc-report-data').textContent));
  const plots = await page.$$eval('.cimpc-plot', (boxes) => boxes.map((b) => ({
    id: b.dataset.plotId, points: Number(b.dataset.points), canvases: b.querySelectorAll('canvas').length,
    width: b.getBoundingClientRect().width, height: b.getBoundingClientRect().height })));
  check(plots.length === data.plots.length && plots.length > 0,
    `${plots.length} plots on the page for ${data.plots.length} in the data`);
  for (const p of plots) {
    check(p.points > 0 && p.canvases > 0 && p.width > 200 && p.height > 100,
      `plot ${p.id}: ${p.points} values drawn on a ${Math.round(p.width)}x${Math.round(p.height)} canvas`);
  }
  for (const spec of data.plots) {
    check(typeof spec.y_label === 'string' && typeof spec.x_label === 'string' && spec.x_label.length > 0,
      `plot ${spec.id} has axis labels ("${spec.x_label}", "${spec.y_label}")`);
  }

  // a click on each time plot at 75 % of its width seeks the replay there
  const frameTimes = await page.evaluate(() => window.cimpcReport.frameTimes);
  const tStart = frameTimes[0], tEnd = frameTimes[frameTimes.length - 1];
  const timePlots = data.plots.filter((p) => p.time_axis);
  check(timePlots.length > 0, `${timePlots.length} time plots`);
  for (const [i, spec] of timePlots.entries()) {
    const fraction = i % 2 ? 0.3 : 0.75;
    const over = await page.$(`.cimpc-plot[data-plot-id="${spec.id}"] .u-over`);
    await over.scrollIntoViewIfNeeded();
    const box = await over.boundingBox();
    const before = await page.evaluate(() => document.body.dataset.frame);
    await page.mouse.click(box.x + fraction * box.width, box.y + 0.5 * box.height);
    // every time plot spans the replay's time at first
    const expected = tStart + fraction * (tEnd - tStart);
    const after = await page.evaluate(() => [window.cimpcReport.time(), document.body.dataset.frame]);
    const tolerance = 0.02 * (tEnd - tStart) + 1e-9;
    check(Math.abs(after[0] - expected) <= tolerance && after[1] !== before,
      `click on ${spec.id} at ${fraction}: replay at t = ${after[0].toFixed(3)} s (expected ${expected.toFixed(3)}), frame ${before} -> ${after[1]}`);
    const line = await page.$eval(`.cimpc-plot[data-plot-id="${spec.id}"] .cimpc-now`,
      (e) => [e.style.display, parseFloat(e.style.left)]);
    check(line[0] !== 'none' && Math.abs(line[1] - fraction * box.width) < 4,
      `${spec.id}: the time cursor is at the click (${line[1].toFixed(1)} px of ${box.width.toFixed(0)})`);
  }

  // the replay draws the robot: the WebGL canvas is not one flat colour
  const colours = await page.evaluate(() => {
    const c = document.querySelector('#cimpc-view canvas');
    const probe = document.createElement('canvas');
    probe.width = 64; probe.height = 64;
    const g = probe.getContext('2d');
    g.drawImage(c, 0, 0, 64, 64);
    const px = g.getImageData(0, 0, 64, 64).data;
    const seen = new Set();
    for (let i = 0; i < px.length; i += 4) seen.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
    return seen.size;
  });
  check(colours > 20, `the 3-D view shows ${colours} colours`);
  if (screenshot) {
    await page.evaluate(() => { document.getElementById('cimpc-plots').scrollTop = 0; });
    await page.screenshot({ path: screenshot });
    console.log(`wrote ${screenshot}`);
  }
} catch (e) {
  failures.push(String(e && e.message ? e.message : e));
  console.log(`FAIL ${e}`);
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
if (failures.length) {
  console.log(`${failures.length} check(s) failed`);
  process.exit(1);
}
console.log('all checks passed');
