'use strict';
// The live view in a real browser (Debian's chromium, driven by
// playwright-core): run by scripts/web_view_test.sh against a running
// `hilsim run --web` with the reference autopilot. Checks, each of which
// fails the test:
//   - the page loads and draws with no console errors
//   - a top-down screenshot shows the vehicle's colour blob where the
//     simulation says the vehicle is (pinhole projection computed here)
//   - the vehicle list shows the armed state and flight mode that this
//     script's node-mavlink ground station set and heard
//   - the camera feed panel shows frames
//   - holding D moves the driven object east (read back from the simulation)
//   - the GPS-loss button makes the reference autopilot fail safe (STATUSTEXT
//     heard by the ground station and shown on the page)
//   - the control API refuses bad input with 4xx and a message
// Screenshots go to --out.
//   node web_view_test.js --url URL --gcs-port P --out DIR [--chromium /usr/bin/chromium]
const dgram = require('dgram');
const fs = require('fs');
const path = require('path');
const { PassThrough } = require('stream');
const { chromium } = require('playwright-core');
const mavlink = require('node-mavlink');
const { common, minimal } = mavlink;

const argv = process.argv.slice(2);
const opt = (n, d) => { const i = argv.indexOf('--' + n); return i >= 0 ? argv[i + 1] : d; };
const url = opt('url');
const gcsPort = Number(opt('gcs-port', 14550));
const out = opt('out', 'out/web');
const exe = opt('chromium', '/usr/bin/chromium');
fs.mkdirSync(out, { recursive: true });

const failures = [];
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function until(f, timeoutMs, stepMs = 100) {
  const end = Date.now() + timeoutMs;
  while (Date.now() < end) { const v = await f(); if (v) return v; await sleep(stepMs); }
  return f();
}

// ---- a ground station of our own (node-mavlink) --------------------------------
const gcs = { peer: null, armed: false, customMode: null, autopilot: null, texts: [] };
const sock = dgram.createSocket('udp4');
const proto = new mavlink.MavLinkProtocolV2(255, 190);
let seq = 0;
function command(cmd, p = []) {
  if (!gcs.peer) return;
  const c = new common.CommandLong();
  c.targetSystem = 1; c.targetComponent = 1; c.command = cmd; c.confirmation = 0;
  [c._param1, c._param2, c._param3, c._param4, c._param5, c._param6, c._param7] = [0, 0, 0, 0, 0, 0, 0].map((d, i) => (p[i] === undefined ? d : p[i]));
  sock.send(proto.serialize(c, seq++ & 255), gcs.peer.port, gcs.peer.address);
}
const input = new PassThrough();
input.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser()).on('data', (packet) => {
  if (packet.header.sysid !== 1 || packet.header.compid !== 1) return;
  const clazz = { ...minimal.REGISTRY, ...common.REGISTRY }[packet.header.msgid];
  if (!clazz) return;
  const m = packet.protocol.data(packet.payload, clazz);
  if (packet.header.msgid === minimal.Heartbeat.MSG_ID) {
    gcs.armed = (m.baseMode & 128) !== 0;
    gcs.customMode = m.customMode;
    gcs.autopilot = m.autopilot;
  }
  if (packet.header.msgid === common.StatusText.MSG_ID) gcs.texts.push(String(m.text).replace(/\0.*$/, ''));
});
sock.on('message', (msg, rinfo) => { if (!gcs.peer) gcs.peer = rinfo; input.write(msg); });
sock.bind(gcsPort, '127.0.0.1');

// PX4's custom_mode as a ground station names it (our own table, not the server's)
function px4ModeName(customMode) {
  const main = (customMode >> 16) & 0xff, sub = (customMode >>> 24) & 0xff;
  const auto = { 1: 'AUTO_READY', 2: 'TAKEOFF', 3: 'HOLD', 4: 'MISSION', 5: 'RTL', 6: 'LAND', 9: 'PRECLAND' };
  return { 1: 'MANUAL', 2: 'ALTCTL', 3: 'POSCTL', 4: auto[sub] || 'AUTO', 5: 'ACRO', 6: 'OFFBOARD', 7: 'STABILIZED' }[main];
}

async function api(pathname, body) {
  const r = await fetch(new URL(pathname, url), body === undefined ? {} : { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  return { status: r.status, json: await r.json() };
}

// the blob of one colour in the WebGL canvas: centroid and pixel count (test code, run in the page)
function findBlob({ r, g, b, tol }) {
  // drawn and read in this one task: the page does not keep its drawing buffer between frames
  const src = window.hilsim.snapshot();
  const c = document.createElement('canvas');
  c.width = src.width; c.height = src.height;
  const g2 = c.getContext('2d');
  g2.drawImage(src, 0, 0);
  const px = g2.getImageData(0, 0, c.width, c.height).data;
  let n = 0, sx = 0, sy = 0;
  for (let y = 0; y < c.height; ++y)
    for (let x = 0; x < c.width; ++x) {
      const i = 4 * (y * c.width + x);
      // hue match: the vehicle's magenta body (strong red and blue, little green)
      if (px[i] > r - tol && px[i + 2] > b - tol && px[i + 1] < g + tol && px[i] - px[i + 1] > 80) { n++; sx += x; sy += y; }
    }
  return { n, x: n ? sx / n : -1, y: n ? sy / n : -1, width: c.width, height: c.height, cssWidth: src.clientWidth };
}

(async () => {
  const browser = await chromium.launch({
    executablePath: exe, headless: true,
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const consoleErrors = [];
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));

  // 1. loads and draws
  await page.goto(url, { waitUntil: 'load' });
  const ready = await until(() => page.evaluate(() => window.hilsim && window.hilsim.ready && window.hilsim.frames > 5 && !!window.hilsim.state), 20000);
  check(!!ready, 'the page loads, builds the scene and draws');

  // 2. the vehicle where the simulation says it is (top view, 24 m up over the origin, fov 50)
  const H = 24, fov = 50;
  // full resolution (the default, auto, lowers it on a software WebGL): the blob needs its pixels
  await page.goto(`${url}?view=top&center=0,0&height=${H}&fov=${fov}&quality=high`, { waitUntil: 'load' });
  await until(() => page.evaluate(() => window.hilsim.ready && window.hilsim.frames > 10), 20000);
  await sleep(500);
  const blob = await page.evaluate(findBlob, { r: 200, g: 90, b: 170, tol: 60 });
  const st = (await api('/api/state')).json;
  const p = st.vehicles[0].p;  // ENU
  const scale = blob.width / blob.cssWidth;
  const f = (blob.height / 2) / Math.tan((fov / 2) * Math.PI / 180);
  const depth = H - p[2];
  const u = blob.width / 2 + f * (p[0] / depth), v = blob.height / 2 - f * (p[1] / depth);
  const err = Math.hypot(blob.x - u, blob.y - v) / scale;
  console.log(`     vehicle at ENU (${p.map((x) => x.toFixed(2)).join(', ')}): projected (${u.toFixed(1)}, ${v.toFixed(1)}) px, blob (${blob.x.toFixed(1)}, ${blob.y.toFixed(1)}) px, ${blob.n} px, ${err.toFixed(1)} css px off`);
  check(blob.n > 30 && err < 8, 'the screenshot shows the vehicle where the simulation says it is (within 8 px)');
  await page.screenshot({ path: path.join(out, 'web-top.png') });

  // 3. the orbit view, armed and mode as our ground station set them
  await page.goto(`${url}?view=follow`, { waitUntil: 'load' });
  await until(() => page.evaluate(() => window.hilsim.ready), 20000);
  await until(() => gcs.peer, 20000);
  const armed = await until(() => { if (!gcs.armed) command(common.MavCmd.COMPONENT_ARM_DISARM, [1]); return gcs.armed; }, 20000, 500);
  await until(() => { command(common.MavCmd.NAV_TAKEOFF, [0, 0, 0, NaN, NaN, NaN, NaN]); return px4ModeName(gcs.customMode) === 'TAKEOFF' || px4ModeName(gcs.customMode) === 'HOLD'; }, 20000, 500);
  const want = px4ModeName(gcs.customMode);
  const row = await until(async () => {
    const r = await page.evaluate(() => { const tr = document.querySelector('#vehicles tbody tr'); return tr && { armed: tr.querySelector('.armed-cell').textContent, mode: tr.querySelector('.mode').textContent }; });
    return r && r.armed === 'ARMED' && r.mode === px4ModeName(gcs.customMode) ? r : null;
  }, 10000);
  console.log(`     ground station: armed ${armed}, mode ${want}; page: ${JSON.stringify(row)}`);
  check(armed && !!row, 'the vehicle list shows the armed state and mode the ground station set');

  // 4. the camera feed panel gets frames
  const feed = await until(() => page.evaluate(() => { const i = document.querySelector('#feeds img'); return i && i.naturalWidth > 0 ? i.naturalWidth : 0; }), 15000);
  check(feed > 0, `the camera feed panel shows frames (${feed} px wide)`);
  await sleep(6000);  // climbing: a flight worth a screenshot
  await page.screenshot({ path: path.join(out, 'web-follow.png') });

  // 5. D held for 1.5 s drives the cart east at 3 m/s (the simulation's own object pose)
  const cart = (await api('/api/scene')).json.objects.find((o) => o.name === 'cart');
  const before = (await api('/api/state')).json.objects[cart.index].p;
  await page.keyboard.down('d');
  await sleep(1500);
  await page.keyboard.up('d');
  await sleep(800);  // the last command lapses (0.5 s)
  const after = (await api('/api/state')).json.objects[cart.index].p;
  await sleep(1000);
  const rest = (await api('/api/state')).json.objects[cart.index].p;
  console.log(`     cart east ${before[0].toFixed(2)} -> ${after[0].toFixed(2)} m, then ${rest[0].toFixed(2)} m a second after the key was released`);
  // 3 m/s while held: 4.5 m when the page's key loop keeps up, less on a loaded machine; east only; then it stops
  check(after[0] - before[0] > 0.5 && after[0] - before[0] < 6 && Math.abs(after[1] - before[1]) < 0.1 && Math.abs(rest[0] - after[0]) < 0.05,
    'holding D drives the cart east in the world, and it stops when released');

  // 6. the GPS-loss button: the reference autopilot fails safe
  await page.click('button[data-fault="gps_loss"]');
  const failsafe = await until(() => gcs.texts.find((t) => t.includes('no position estimate')), 60000);
  check(!!failsafe, `the GPS-loss button makes the autopilot fail safe (ground station heard "${failsafe}")`);
  const shown = await until(() => page.evaluate(() => [...document.querySelectorAll('#texts li')].some((li) => li.textContent.includes('no position estimate'))), 10000);
  check(shown, 'the page shows the failsafe message');
  await page.screenshot({ path: path.join(out, 'web-gps-loss.png') });

  // 7. bad input: 4xx with a message
  const bad = await api('/api/fault', { fault: 'gps_loss' });
  check(bad.status === 400 && /vehicle/.test(bad.json.error), `the control API refuses bad input (${bad.status}: ${bad.json.error})`);
  const unknown = await api('/api/sim', { action: 'warp' });
  check(unknown.status === 400 && /warp/.test(unknown.json.error), `an unknown action is refused (${unknown.status}: ${unknown.json.error})`);

  const stats = (await api('/api/stats')).json;
  for (const c of stats.clients) console.log(`     client ${c.id}: ${(c.bytes_per_s / 1024).toFixed(1)} KiB/s, ${c.messages} messages, ${c.states_dropped} states dropped`);
  const distinct = [...new Set(consoleErrors)];
  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ` (${consoleErrors.length}): ` + distinct.slice(0, 3).join(' | ') : ''}`);
  await browser.close();
  sock.close();
  console.log(failures.length ? `web view: ${failures.length} check(s) failed` : 'web view: OK');
  process.exit(failures.length ? 1 : 0);
})().catch((e) => { console.error('web view test: ' + (e.stack || e)); process.exit(2); });
