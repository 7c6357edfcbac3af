// End to end in a real browser (Debian's Chromium, headless, driven by
// playwright-core): mono_fw --viewer on a short rendered flight, then its
// report.html.
//  - the viewer page loads without console errors; the frame panel shows an
//    image; the counters advance while the run goes on; once the run is over
//    (during --viewer-hold) the 3D canvas is not blank: where the map's points
//    project, the screenshot's pixels differ from the background; Ctrl-C ends
//    the hold with the run's exit status (0).
//  - report.html: every plot is there as a loaded image, no console error.
// Screenshots are kept in ARTIFACTS (viewer.png, report.png).
//
// node viewer_e2e.cjs MONO_FW VOCABULARY SETTINGS SEQUENCE OUT ARTIFACTS FRAMES
'use strict';

const { spawn } = require('child_process');
const fs = require('fs');
const path = require('path');

const modules = process.env.FWSLAM_NODE_MODULES;
const { chromium } = require(modules ? path.join(modules, 'playwright-core') : 'playwright-core');

const [monoFw, vocabulary, settings, sequence, out, artifacts, frames] = process.argv.slice(2);
const CHROMIUM = process.env.FWSLAM_CHROMIUM || '/usr/bin/chromium';
// Sanitizer builds run mono_fw 2-15x slower (FWSLAM_TEST_TIMEOUT_SCALE in CMake).
const SCALE = Number(process.env.FWSLAM_TIMEOUT_SCALE || '1');
const BACKGROUND = [0x10, 0x14, 0x18];  // viewer.js BACKGROUND.
// The plots report.py writes for a run with ground truth, stabilizer on.
const REPORT_PLOTS = ['trajectory', 'error', 'timeline', 'features', 'flapping', 'correction', 'spectrum',
  'psnr', 'frame-pairs', 'stage-times', 'mapping'];

let failures = 0;
let passes = 0;
function check(condition, what) {
  if (condition) {
    passes++;
    console.log(`ok      ${what}`);
  } else {
    failures++;
    console.log(`FAILED  ${what}`);
  }
}

function waitFor(predicate, timeoutMs, what) {
  const start = Date.now();
  return new Promise((resolve, reject) => {
    const poll = async () => {
      try {
        const value = await predicate();
        if (value) return resolve(value);
      } catch (error) {
        return reject(error);
      }
      if (Date.now() - start > timeoutMs * SCALE) return reject(new Error(`timed out waiting for ${what}`));
      setTimeout(poll, 100);
    };
    poll();
  });
}

function launchBrowser() {
  // SwiftShader renders WebGL on the CPU: the test machines have no GPU.
  return chromium.launch({
    executablePath: CHROMIUM,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
}

function collectErrors(page) {
  const errors = [];
  page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
  page.on('pageerror', (error) => errors.push(String(error)));
  page.on('requestfailed', (request) => errors.push(`request failed: ${request.url()}`));
  return errors;
}

// Pixels of a PNG screenshot at the given CSS positions, decoded by the page itself.
async function pixelsAt(page, png, positions) {
  return page.evaluate(async ({ data, positions }) => {
    const bytes = Uint8Array.from(atob(data), (c) => c.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const context = canvas.getContext('2d');
    context.drawImage(bitmap, 0, 0);
    const image = context.getImageData(0, 0, bitmap.width, bitmap.height).data;
    const at = (x, y) => {
      const i = 4 * (Math.round(y) * bitmap.width + Math.round(x));
      return [image[i], image[i + 1], image[i + 2]];
    };
    // Per position, the colour in its 3x3 neighbourhood furthest from the corner's (the background).
    const background = at(2, 2);
    const far = positions.map(([x, y]) => {
      let best = 0;
      for (let dy = -1; dy <= 1; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const xx = Math.min(bitmap.width - 1, Math.max(0, x + dx));
          const yy = Math.min(bitmap.height - 1, Math.max(0, y + dy));
          const c = at(xx, yy);
          best = Math.max(best, Math.abs(c[0] - background[0]) + Math.abs(c[1] - background[1]) +
                                Math.abs(c[2] - background[2]));
        }
      }
      return best;
    });
    let differing = 0;
    for (let i = 0; i < image.length; i += 4) {
      if (Math.abs(image[i] - background[0]) + Math.abs(image[i + 1] - background[1]) +
          Math.abs(image[i + 2] - background[2]) > 30) differing++;
    }
    return { background, far, differingFraction: differing / (bitmap.width * bitmap.height) };
  }, { data: png.toString('base64'), positions });
}

async function checkViewer(page, url, run) {
  const errors = collectErrors(page);
  const opened = Date.now();
  await page.goto(url);
  await waitFor(() => page.evaluate(() => window.fwViewer && window.fwViewer.status.imagesShown > 0), 30000,
    'the first frame image');
  console.log(`viewer: first frame shown ${Date.now() - opened} ms after opening the page`);
  const frameNumber = async () => Number(await page.textContent('#c-frame'));
  const first = await frameNumber();
  const firstRun = await page.textContent('#c-run');
  let advanced = false;
  try {
    advanced = await waitFor(async () => (await frameNumber()) > first + 5, 10000, 'the frame counter');
  } catch (error) {
    advanced = false;
  }
  const second = await frameNumber();
  check(firstRun === 'running' && advanced && !run.exited,
    `the counters advance while the run goes on (frame ${first} -> ${second}, run "${firstRun}")`);
  const frameCanvas = await page.evaluate(() => {
    const canvas = document.getElementById('frame');
    const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let sum = 0, sum2 = 0;
    for (let i = 0; i < data.length; i += 4) { sum += data[i + 1]; sum2 += data[i + 1] * data[i + 1]; }
    const n = data.length / 4;
    return { width: canvas.width, frame: canvas.dataset.frame, std: Math.sqrt(sum2 / n - (sum / n) ** 2) };
  });
  check(frameCanvas.frame !== undefined && frameCanvas.width > 100 && frameCanvas.std > 10,
    `the frame panel shows an image (${frameCanvas.width} px wide, grey-level std ${frameCanvas.std.toFixed(1)})`);

  await waitFor(async () => (await page.textContent('#c-run')) === 'finished', 120000, 'the end of the run');
  await waitFor(() => page.evaluate(() => window.fwViewer.status.activePoints > 0), 10000, 'the final map');
  await page.waitForTimeout(300);  // The last animation frame.
  const status = await page.evaluate(() => window.fwViewer.status);
  console.log(`viewer: ${status.framesReceived} frame and ${status.mapsReceived} map messages received, ` +
              `${status.activePoints} points in the active map`);
  const positions = await page.evaluate(() => window.fwViewer.projectActivePoints(400));
  const canvas = await page.$('#view3d canvas');
  const shot = await canvas.screenshot();
  const pixels = await pixelsAt(page, shot, positions);
  const hit = pixels.far.filter((d) => d > 30).length;
  check(positions.length >= 50 && hit >= 0.8 * positions.length,
    `the 3D canvas shows the points: ${hit} of ${positions.length} point positions differ from the background`);
  check(pixels.differingFraction > 0.002 && pixels.differingFraction < 0.9,
    `the 3D canvas is neither blank nor filled (${(100 * pixels.differingFraction).toFixed(2)} % of its pixels drawn)`);
  check(pixels.background.every((c, i) => Math.abs(c - BACKGROUND[i]) <= 2), 'the background is the viewer\'s');
  await page.screenshot({ path: path.join(artifacts, 'viewer.png') });
  check(errors.length === 0, `no console error on the viewer page${errors.length ? ': ' + errors.join(' | ') : ''}`);
  await page.close();
}

async function checkReport(browser, report) {
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const errors = collectErrors(page);
  await page.goto('file://' + report);
  await page.waitForLoadState('load');
  const plots = await page.evaluate((ids) => ids.map((id) => {
    const element = document.getElementById('plot-' + id);
    if (!element) return { id, present: false };
    const images = element.tagName === 'IMG' ? [element] : [...element.querySelectorAll('img')];
    return { id, present: true, images: images.length,
      loaded: images.every((image) => image.complete && image.naturalWidth > 0) };
  }), REPORT_PLOTS);
  for (const plot of plots) {
    check(plot.present && plot.images > 0 && plot.loaded,
      `report.html: ${plot.id} ${plot.present ? `(${plot.images} image(s), ${plot.loaded ? 'loaded' : 'BROKEN'})` : 'MISSING'}`);
  }
  const broken = await page.evaluate(() => [...document.images].filter((i) => !(i.complete && i.naturalWidth > 0)).length);
  check(broken === 0, `report.html: no broken image (${broken})`);
  const ate = await page.textContent('#summary');
  check(/ATE vs ground truth/.test(ate), 'report.html: the summary gives the ATE against the ground truth');
  await page.screenshot({ path: path.join(artifacts, 'report.png'), fullPage: true });
  check(errors.length === 0, `no console error on report.html${errors.length ? ': ' + errors.join(' | ') : ''}`);
  await page.close();
}

async function main() {
  fs.rmSync(out, { recursive: true, force: true });
  fs.mkdirSync(artifacts, { recursive: true });
  const started = Date.now();
  // The browser first (its start takes seconds on a loaded machine), and
  // mono_fw at a lower priority: on the test's 2 cores it would otherwise
  // starve the page it serves (a viewer normally runs on another computer).
  const browser = await launchBrowser();
  // The page's tab too: opening one takes seconds on a loaded machine.
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  console.log(`browser: started in ${Date.now() - started} ms`);
  const child = spawn('nice', ['-n', '10', monoFw, vocabulary, settings, sequence, '--out', out, '--max-frames', frames,
    '--realtime', '--viewer', '127.0.0.1:0', '--viewer-hold', '60', '--quiet'], { stdio: ['ignore', 'pipe', 'pipe'] });
  const run = { exited: false, code: null, stderr: '', stdout: '' };
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => {
    run.exited = true;
    run.code = code === null ? 128 + (signal === 'SIGINT' ? 2 : 15) : code;
    resolve();
  }));
  child.stdout.on('data', (d) => { run.stdout += d; });
  child.stderr.on('data', (d) => { run.stderr += d; });
  const url = await waitFor(() => (run.stderr.match(/viewer at (http:\/\/\S+)/) || [])[1] || run.exited, 60000,
    'the viewer address');
  if (url === true) throw new Error(`mono_fw exited before serving: ${run.stderr}`);
  console.log(`viewer: ${url} after ${Date.now() - started} ms`);
  try {
    await checkViewer(page, url, run);
    await waitFor(() => /serving the final map/.test(run.stderr), 30000, 'the hold');
    const stopping = Date.now();
    child.kill('SIGINT');
    await Promise.race([exited, new Promise((r) => setTimeout(r, 15000))]);
    check(run.exited && run.code === 0,
      `Ctrl-C during --viewer-hold ends mono_fw with the run's status 0 (exit ${run.code}, ` +
      `${Date.now() - stopping} ms)`);
    check(/^viewer {6}\d+ frame and \d+ map messages sent/m.test(run.stdout), 'mono_fw reports what the viewer sent');
    const report = path.join(out, 'report.html');
    check(fs.existsSync(report), 'mono_fw wrote report.html');
    if (fs.existsSync(report)) await checkReport(browser, report);
  } finally {
    await browser.close();
    if (!run.exited) child.kill('SIGKILL');
  }
  if (failures) console.log(`mono_fw stderr:\n${run.stderr}\nstdout:\n${run.stdout}`);
  console.log(`${passes} passed, ${failures} failed (${((Date.now() - started) / 1000).toFixed(1)} s)`);
  return failures === 0 ? 0 : 1;
}

main().then((code) => process.exit(code), (error) => {
  console.log(`FAILED  ${error.message}`);
  console.log(`0 passed, 1 failed`);
  process.exit(1);
});
