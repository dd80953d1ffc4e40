'use strict';
// A scripted ground station (node-mavlink) for ArduCopter SITL over its
// MAVLink TCP port (SERIAL0, 5760 + 10 × instance): switches to GUIDED,
// arms (retrying until ArduPilot's pre-arm checks pass: its EKF needs the
// simulated GPS first), takes off to --alt metres, holds for --hold seconds
// of the vehicle's own time while recording GLOBAL_POSITION_INT's relative
// altitude, then lands and waits for the disarm. Prints one JSON line and
// exits 0 only when it took off, held within --tol of the altitude, landed
// and disarmed.
//   node copter_takeoff.js [--port 5760] [--alt 5] [--hold 10] [--tol 0.5] [--timeout 240]
const net = require('net');
const { loadMavlink, options } = require('./gcs_common');
const mavlink = loadMavlink();
const { common, minimal, ardupilotmega } = mavlink;

const opt = options();
const port = Number(opt('port', 5760));
const alt = Number(opt('alt', 5));
const holdS = Number(opt('hold', 10));
const tol = Number(opt('tol', 0.5));
const timeoutS = Number(opt('timeout', 240));
const kGuided = 4, kLand = 9;

const proto = new mavlink.MavLinkProtocolV2(255, 190);
let seq = 0;
let sock = null;
function send(msg) { if (sock) sock.write(proto.serialize(msg, seq++ & 255)); }
function command(cmd, p = []) {
  const c = new common.CommandLong();
  c.targetSystem = 1; c.targetComponent = 1; c.command = cmd; c.confirmation = 0;
  [c._param1, c._param2, c._param3, c._param4, c._param5, c._param6, c._param7] = [0, 0, 0, 0, 0, 0, 0].map((d, i) => (p[i] === undefined ? d : p[i]));
  send(c);
}

const s = { phase: 'connect', armed: false, mode: -1, everArmed: false, tHoldStartMs: null, lastMs: 0, rel: 0, maxRel: -1e9,
  samples: [], texts: [], trace: [], lastSend: 0, tookOffWall: null };
const registry = { ...minimal.REGISTRY, ...common.REGISTRY, ...(ardupilotmega ? ardupilotmega.REGISTRY : {}) };

function onPacket(packet) {
  if (packet.header.sysid !== 1 || packet.header.compid !== 1) return;
  const clazz = registry[packet.header.msgid];
  if (!clazz) return;
  const m = packet.protocol.data(packet.payload, clazz);
  switch (packet.header.msgid) {
    case minimal.Heartbeat.MSG_ID:
      s.armed = (m.baseMode & 128) !== 0;
      s.everArmed = s.everArmed || s.armed;
      s.mode = m.customMode;
      if (s.phase === 'connect') {
        command(common.MavCmd.SET_MESSAGE_INTERVAL, [common.GlobalPositionInt.MSG_ID, 100000]);
        s.phase = 'arm';
      }
      if (s.phase === 'arm' && s.armed && s.mode === kGuided) { s.phase = 'takeoff'; s.lastSend = 0; }
      if (s.phase === 'land' && !s.armed) finish(0);
      break;
    case common.GlobalPositionInt.MSG_ID: {
      s.lastMs = m.timeBootMs;
      s.rel = m.relativeAlt / 1000;
      s.maxRel = Math.max(s.maxRel, s.rel);
      if (m.timeBootMs - (s.lastTrace || 0) >= 1000) {
        s.lastTrace = m.timeBootMs;
        s.trace.push([Number((m.timeBootMs / 1000).toFixed(1)), Number(s.rel.toFixed(2)), s.phase]);
      }
      if (s.phase === 'takeoff' && s.rel >= alt - tol) { s.phase = 'settle'; s.tHoldStartMs = m.timeBootMs + 3000; }
      if (s.phase === 'settle' && m.timeBootMs >= s.tHoldStartMs) s.phase = 'hold';
      if (s.phase === 'hold') {
        s.samples.push(s.rel);
        if (m.timeBootMs - s.tHoldStartMs >= holdS * 1000) { s.phase = 'land'; s.lastSend = 0; }
      }
      break;
    }
    case common.StatusText.MSG_ID:
      s.texts.push(String(m.text).replace(/\0.*$/, ''));
      break;
    default: break;
  }
}

function connect() {
  sock = net.connect(port, '127.0.0.1');
  sock.on('connect', () => process.stderr.write(`copter_takeoff: connected to 127.0.0.1:${port}\n`));
  sock.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser()).on('data', onPacket);
  sock.on('error', () => { sock = null; setTimeout(connect, 1000); });  // ArduPilot still starting
}
connect();

const ticker = setInterval(() => {
  const now = Date.now();
  if (now - s.lastSend < 2000) return;
  s.lastSend = now;
  if (s.phase === 'arm') {
    if (s.mode !== kGuided) command(common.MavCmd.DO_SET_MODE, [1, kGuided]);
    else command(common.MavCmd.COMPONENT_ARM_DISARM, [1]);
  }
  if (s.phase === 'takeoff') command(common.MavCmd.NAV_TAKEOFF, [0, 0, 0, 0, 0, 0, alt]);
  if (s.phase === 'land') command(common.MavCmd.DO_SET_MODE, [1, kLand]);
}, 100);
setTimeout(() => finish(1), timeoutS * 1000);

function finish(code) {
  clearInterval(ticker);
  const n = s.samples.length;
  const r = (x) => Number(x.toFixed(3));
  const min = n ? Math.min(...s.samples) : null, max = n ? Math.max(...s.samples) : null;
  const held = n > 0 && Math.abs(min - alt) <= tol && Math.abs(max - alt) <= tol;
  process.stdout.write(JSON.stringify({
    result: code === 0 && held ? 'ok' : 'failed', phase: s.phase, alt_target_m: alt, hold_samples: n,
    alt_min_m: n ? r(min) : null, alt_max_m: n ? r(max) : null, alt_peak_m: r(s.maxRel), disarmed: s.everArmed && !s.armed,
    statustext: s.texts.slice(-12),
    trace_1hz: process.env.COPTER_TRACE ? s.trace : undefined,
  }) + '\n');
  if (sock) sock.destroy();
  process.exit(code === 0 && held ? 0 : 1);
}
