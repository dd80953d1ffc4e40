'use strict';
// Screenshots of a running live view (scripts/demo.sh --web): the follow
// view and the top-down view, after --wait seconds, into --out.
//   node web_snapshot.js --url URL --out DIR [--wait S] [--chromium /usr/bin/chromium]
const fs = require('fs');
const path = require('path');
const { chromium } = require('playwright-core');

const argv = process.argv.slice(2);
const opt = (n, d) => { const i = argv.indexOf('--' + n); return i >= 0 ? argv[i + 1] : d; };
const url = opt('url');
const out = opt('out', 'out/web');
const waitS = Number(opt('wait', 20));
fs.mkdirSync(out, { recursive: true });

(async () => {
  const browser = await chromium.launch({
    executablePath: opt('chromium', '/usr/bin/chromium'), headless: true,
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--disable-gpu', '--no-first-run', '--disable-background-networking'],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  await page.goto(`${url}?view=follow`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.hilsim && window.hilsim.ready, null, { timeout: 30000 });
  await page.waitForTimeout(waitS * 1000);
  await page.screenshot({ path: path.join(out, 'web-follow.png') });
  await page.goto(`${url}?view=top&height=16`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.hilsim && window.hilsim.ready && window.hilsim.frames > 10, null, { timeout: 30000 });
  await page.waitForTimeout(1000);
  await page.screenshot({ path: path.join(out, 'web-top.png') });
  await browser.close();
  console.log(`web view screenshots: ${path.join(out, 'web-follow.png')}, ${path.join(out, 'web-top.png')}`);
})().catch((e) => { console.error('web snapshot: ' + (e.message || e)); process.exit(1); });
