'use strict';
// Frames per second of the live view in headless Chromium (software WebGL:
// SwiftShader, on the machine's CPUs), over a window after the page has
// settled: a benchmark, never a test assertion. Prints one JSON line with
// the frames/s, the quality level the page settled on and its pixel ratio.
//   node web_fps.js --url URL [--seconds 10] [--settle 8] [--quality auto|high|medium|low]
//                   [--size 1280x720] [--chromium /usr/bin/chromium]
const { chromium } = require('playwright-core');

const argv = process.argv.slice(2);
const opt = (n, d) => { const i = argv.indexOf('--' + n); return i >= 0 ? argv[i + 1] : d; };
const url = opt('url');
const seconds = Number(opt('seconds', 10));
const settle = Number(opt('settle', 8));
const quality = opt('quality', 'auto');
const [w, h] = opt('size', '1280x720').split('x').map(Number);

(async () => {
  const browser = await chromium.launch({
    executablePath: opt('chromium', '/usr/bin/chromium'), headless: true,
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--disable-gpu', '--no-first-run', '--disable-background-networking'],
  });
  const page = await browser.newPage({ viewport: { width: w, height: h } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(`${url}?view=orbit&quality=${quality}`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.hilsim && window.hilsim.ready && window.hilsim.state, null, { timeout: 60000 });
  await page.waitForTimeout(settle * 1000);
  const f0 = await page.evaluate(() => window.hilsim.frames);
  const t0 = Date.now();
  await page.waitForTimeout(seconds * 1000);
  const r = await page.evaluate(() => ({ frames: window.hilsim.frames, vehicles: window.hilsim.state.vehicles.length,
    quality: window.hilsim.quality }));
  const fps = (r.frames - f0) / ((Date.now() - t0) / 1000);
  console.log(JSON.stringify({ vehicles: r.vehicles, size: `${w}x${h}`, requested: quality, fps: Number(fps.toFixed(2)),
    quality: r.quality, page_errors: errors.length }));
  await browser.close();
})().catch((e) => { console.error('web fps: ' + (e.message || e)); process.exit(1); });
