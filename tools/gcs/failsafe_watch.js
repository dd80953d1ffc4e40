'use strict';
// A scripted ground station (node-mavlink) for fault-injection tests: it
// arms each vehicle of --vehicles, takes it off (MAV_CMD_NAV_TAKEOFF, the
// autopilot's takeoff altitude) and watches. The vehicle of --faulty must
// say --expect (a STATUSTEXT, e.g. the reference autopilot's failsafe) while
// airborne, and then disarm (that it is on the ground then is for the
// simulator's truth to say: without a position it reports no altitude);
// every other vehicle must stay in the
// air (above half its takeoff altitude) and say nothing of the kind until
// the faulty one has disarmed. Times are the vehicles' own clocks
// (time_boot_ms: sim time in lockstep). Prints one JSON line; exit 0 only
// when all of that held.
//
//   node failsafe_watch.js [--port 14550] [--vehicles 1,2] [--faulty 1]
//                          [--expect "Failsafe: no position estimate, landing"] [--timeout 200]
const dgram = require('dgram');
const { PassThrough } = require('stream');
const { loadMavlink, options } = require('./gcs_common');
const mavlink = loadMavlink();
const { common, minimal } = mavlink;

const opt = options();
const port = Number(opt('port', 14550));
const vehicles = String(opt('vehicles', '1')).split(',').map(Number);
const faulty = Number(opt('faulty', vehicles[0]));
const expect = String(opt('expect', 'Failsafe: no position estimate, landing'));
const timeoutS = Number(opt('timeout', 200));

const sock = dgram.createSocket('udp4');
const protocol = new mavlink.MavLinkProtocolV2(255, 190);
let seq = 0;
const state = new Map(vehicles.map((id) => [id, {
  id, peer: null, phase: 'arm', armed: false, wasArmed: false, askedRate: false, lastSend: 0, tMs: 0, alt: 0,
  maxAlt: 0, minAltAfterClimb: null, texts: [], expectedAtMs: null, altAtExpected: null, disarmedAtMs: null,
}]));

function send(v, msg) {
  if (v.peer) sock.send(protocol.serialize(msg, seq++ & 255), v.peer.port, v.peer.address);
}
function command(v, cmd, p = []) {
  const c = new common.CommandLong();
  c.targetSystem = v.id; c.targetComponent = 1; c.command = cmd; c.confirmation = 0;
  [c._param1, c._param2, c._param3, c._param4, c._param5, c._param6, c._param7] =
    [0, 0, 0, 0, 0, 0, 0].map((d, i) => (p[i] === undefined ? d : p[i]));
  send(v, c);
}

function onPacket(packet, rinfo) {
  const v = state.get(packet.header.sysid);
  if (!v || packet.header.compid !== 1) return;
  v.peer = rinfo;
  const clazz = { ...minimal.REGISTRY, ...common.REGISTRY }[packet.header.msgid];
  if (!clazz) return;
  const m = packet.protocol.data(packet.payload, clazz);
  switch (packet.header.msgid) {
    case minimal.Heartbeat.MSG_ID:
      v.armed = (m.baseMode & 128) !== 0;
      if (!v.askedRate) {
        command(v, common.MavCmd.SET_MESSAGE_INTERVAL, [common.GlobalPositionInt.MSG_ID, 100000]);
        v.askedRate = true;
      }
      if (v.armed) v.wasArmed = true;
      if (v.phase === 'arm' && v.armed) { v.phase = 'takeoff'; v.lastSend = 0; }
      if (v.wasArmed && !v.armed && v.expectedAtMs !== null && v.disarmedAtMs === null) v.disarmedAtMs = v.tMs;
      break;
    case common.Attitude.MSG_ID:
      v.tMs = m.timeBootMs;  // sent with or without a position
      break;
    case common.GlobalPositionInt.MSG_ID:
      v.tMs = m.timeBootMs;
      v.alt = m.relativeAlt / 1000;
      v.maxAlt = Math.max(v.maxAlt, v.alt);
      if (v.phase === 'takeoff' && v.alt > 1.0) v.phase = 'flying';
      break;
    case common.StatusText.MSG_ID: {
      const text = String(m.text).replace(/\0.*$/, '');
      v.texts.push({ t_s: v.tMs / 1000, text });
      if (text === expect && v.expectedAtMs === null) { v.expectedAtMs = v.tMs; v.altAtExpected = v.alt; }
      break;
    }
    default: break;
  }
  check();
}

function check() {
  const f = state.get(faulty);
  if (!f || f.disarmedAtMs === null) return;
  finish();
}

const input = new PassThrough();
let lastRinfo = null;
input.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser())
  .on('data', (p) => onPacket(p, lastRinfo));
sock.on('message', (msg, rinfo) => { lastRinfo = rinfo; input.write(msg); });
sock.on('error', (e) => { process.stderr.write(`failsafe_watch: ${e.message}\n`); process.exit(2); });
sock.bind(port, '127.0.0.1');
const ticker = setInterval(() => {
  const now = Date.now();
  for (const v of state.values()) {
    // the others: track the lowest altitude once they have climbed
    if (v.id !== faulty && v.phase === 'flying' && v.maxAlt > 2.0)
      v.minAltAfterClimb = v.minAltAfterClimb === null ? v.alt : Math.min(v.minAltAfterClimb, v.alt);
    if (now - v.lastSend < 1000) continue;
    v.lastSend = now;
    if (v.phase === 'arm') command(v, common.MavCmd.COMPONENT_ARM_DISARM, [1]);
    if (v.phase === 'takeoff') command(v, common.MavCmd.NAV_TAKEOFF, [0, 0, 0, NaN, NaN, NaN, NaN]);
  }
}, 20);
setTimeout(finish, timeoutS * 1000);

function finish() {
  clearInterval(ticker);
  const f = state.get(faulty);
  const problems = [];
  if (f.expectedAtMs === null) problems.push(`vehicle ${faulty} never said '${expect}'`);
  else if (f.altAtExpected < 1.0) problems.push(`vehicle ${faulty} said it on the ground (${f.altAtExpected} m)`);
  if (f.disarmedAtMs === null) problems.push(`vehicle ${faulty} did not land and disarm`);
  for (const v of state.values()) {
    if (v.id === faulty) continue;
    if (v.texts.some((t) => t.text === expect)) problems.push(`vehicle ${v.id} said '${expect}' too`);
    if (v.phase !== 'flying') problems.push(`vehicle ${v.id} never flew`);
    else if (v.minAltAfterClimb === null || v.minAltAfterClimb < 0.5 * v.maxAlt)
      problems.push(`vehicle ${v.id} came down (${v.minAltAfterClimb} of ${v.maxAlt} m)`);
    if (!v.armed) problems.push(`vehicle ${v.id} disarmed`);
  }
  const r = (x) => (x === null ? null : Number(Number(x).toFixed(3)));
  const out = {
    ok: problems.length === 0,
    problems,
    vehicles: [...state.values()].map((v) => ({
      sysid: v.id, faulty: v.id === faulty, max_alt_m: r(v.maxAlt), alt_m: r(v.alt),
      expected_at_s: v.expectedAtMs === null ? null : v.expectedAtMs / 1000, alt_at_expected_m: r(v.altAtExpected),
      disarmed_at_s: v.disarmedAtMs === null ? null : v.disarmedAtMs / 1000, min_alt_after_climb_m: r(v.minAltAfterClimb),
      statustext: v.texts.slice(-4),
    })),
  };
  console.log(JSON.stringify(out));
  process.exit(out.ok ? 0 : 1);
}
