// Opens the viewer at URL in Debian's headless Chromium and keeps it open
// until the run it shows has ended (or TIMEOUT_S); prints what it received.
// scripts/benchmark_viewer.sh uses it to measure the cost of an open page.
//   node watch_viewer.cjs URL [TIMEOUT_S]
'use strict';
const path = require('path');
const modules = process.env.FWSLAM_NODE_MODULES;
const { chromium } = require(modules ? path.join(modules, 'playwright-core') : 'playwright-core');

(async () => {
  const [url, timeout = '600'] = process.argv.slice(2);
  const browser = await chromium.launch({
    executablePath: process.env.FWSLAM_CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const opened = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.fwViewer && window.fwViewer.status.lastFrame &&
    window.fwViewer.status.lastFrame.run !== 'running', null, { timeout: Number(timeout) * 1000, polling: 500 });
  const status = await page.evaluate(() => window.fwViewer.status);
  console.log(`page: open ${((Date.now() - opened) / 1000).toFixed(1)} s, ${status.framesReceived} frame and ` +
              `${status.mapsReceived} map messages received, ${status.framesDrawn} frames drawn`);
  await browser.close();
})().catch((error) => { console.error(`watch_viewer.cjs: ${error.message}`); process.exit(1); });
