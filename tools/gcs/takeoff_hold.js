'use strict';
// A scripted ground station (node-mavlink) that measures how steadily a
// vehicle holds its takeoff altitude: it arms the vehicle, sends
// MAV_CMD_NAV_TAKEOFF (PX4 climbs to MIS_TAKEOFF_ALT, 2.5 m by default),
// then records GLOBAL_POSITION_INT.relative_alt against the vehicle's own
// clock (time_boot_ms, which in lockstep is sim time) and every
// HOME_POSITION the vehicle reports (a home move shifts relative_alt).
// Prints one JSON line: the altitude's min / max / mean over the hold window
// and the number of home changes.
// With --cpu NAME=PID[,NAME=PID...] it also measures, from the moment the
// hold window opens, each process's CPU (utime + stime from /proc/PID/stat)
// over --cpu-window wall seconds against the vehicle's clock: CPU % of one
// core, real-time factor, and CPU % per simulated second (the figure the
// lean-exchange benchmark compares between simulators).
//
//   node takeoff_hold.js [--port 14550] [--sysid 1] [--settle 10] [--hold 60] [--timeout 300]
//                        [--cpu sim=PID,px4=PID] [--cpu-window 20]
// --settle: sim seconds after the takeoff command before the window opens
// --hold:   sim seconds of the window
const dgram = require('dgram');
const fs = require('fs');
const { PassThrough } = require('stream');
const { loadMavlink, options, keepFrames } = require('./gcs_common');
const mavlink = loadMavlink();
const { common, minimal } = mavlink;

const opt = options();
const port = Number(opt('port', 14550));
const sysid = Number(opt('sysid', 1));
const settleS = Number(opt('settle', 10));
const holdS = Number(opt('hold', 60));
const timeoutS = Number(opt('timeout', 300));
const cpuPids = String(opt('cpu', '')).split(',').filter((x) => x).map((x) => {
  const [name, pid] = x.split('=');
  if (!name || !/^[0-9]+$/.test(pid || '')) throw new Error(`takeoff_hold: --cpu: expected NAME=PID, got '${x}'`);
  return { name, pid: Number(pid) };
});
const cpuWindowS = Number(opt('cpu-window', 20));
const clkTck = 100;  // USER_HZ on Linux

// utime + stime of a process (all its threads), in seconds; null when it is gone
function cpuSeconds(pid) {
  try {
    const stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
    const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');  // fields from 3 (state) on
    return (Number(f[11]) + Number(f[12])) / clkTck;  // fields 14 and 15
  } catch (e) {
    return null;
  }
}
function cpuSnapshot() {
  return { wall: Number(process.hrtime.bigint()) / 1e9, simMs: s.lastMs, cpu: cpuPids.map((p) => cpuSeconds(p.pid)) };
}

const sock = dgram.createSocket('udp4');
let peer = null;
const protocol = new mavlink.MavLinkProtocolV2(255, 190);
let seq = 0;
function send(msg) {
  if (peer) sock.send(protocol.serialize(msg, seq++ & 255), peer.port, peer.address);
}
function command(cmd, p = []) {
  const c = new common.CommandLong();
  c.targetSystem = sysid; c.targetComponent = 1; c.command = cmd; c.confirmation = 0;
  [c._param1, c._param2, c._param3, c._param4, c._param5, c._param6, c._param7] = [0, 0, 0, 0, 0, 0, 0].map((d, i) => (p[i] === undefined ? d : p[i]));
  send(c);
}

const s = { phase: 'wait', armed: false, askedRate: false, tTakeoffMs: null, takeoffAcked: false, takeoffSentMs: null, lastMs: 0, samples: [], homes: [], lastSend: 0, maxAlt: -1e9 };

function phase(p) {
  process.stderr.write(`takeoff_hold: ${s.phase} -> ${p} at vehicle time ${(s.lastMs / 1000).toFixed(2)} s\n`);
  s.phase = p;
}

function onPacket(packet) {
  if (packet.header.sysid !== sysid || packet.header.compid !== 1) return;
  const clazz = { ...minimal.REGISTRY, ...common.REGISTRY }[packet.header.msgid];
  if (!clazz) return;
  const m = packet.protocol.data(packet.payload, clazz);
  switch (packet.header.msgid) {
    case minimal.Heartbeat.MSG_ID:
      s.armed = (m.baseMode & 128) !== 0;
      if (!s.askedRate) {
        command(common.MavCmd.SET_MESSAGE_INTERVAL, [common.GlobalPositionInt.MSG_ID, 50000]);
        s.askedRate = true;
      }
      // PX4 in AUTO.TAKEOFF (main mode 4, sub mode 2): the command took, even if its ACK was lost
      if (((m.customMode >> 16) & 0xff) === 4 && ((m.customMode >> 24) & 0xff) === 2) s.takeoffAcked = true;
      if (s.phase === 'wait') phase('arm');
      if (s.phase === 'arm' && s.armed) { phase('takeoff'); s.lastSend = 0; }
      // disarmed before it climbed (PX4 disarms an idle vehicle after COM_DISARM_PRFLT): arm again
      if (s.phase === 'takeoff' && !s.armed && s.tTakeoffMs === null) { phase('arm'); s.takeoffAcked = false; s.takeoffSentMs = null; }
      break;
    case common.CommandAck.MSG_ID:
      // PX4 takes off to MIS_TAKEOFF_ALT above where it is when the command
      // arrives: a repeat once it climbs would raise the target. Repeated
      // only while unanswered, as QGroundControl retries a command.
      if (m.command === common.MavCmd.NAV_TAKEOFF && m.result === common.MavResult.ACCEPTED) s.takeoffAcked = true;
      break;
    case common.HomePosition.MSG_ID: {
      const alt = m.altitude / 1000;
      const last = s.homes[s.homes.length - 1];
      if (!last || Math.abs(last.alt - alt) > 0.005 || last.lat !== m.latitude || last.lon !== m.longitude) {
        s.homes.push({ t_s: s.lastMs / 1000, lat: m.latitude, lon: m.longitude, alt });
      }
      break;
    }
    case common.GlobalPositionInt.MSG_ID: {
      s.lastMs = m.timeBootMs;
      const rel = m.relativeAlt / 1000;
      s.maxAlt = Math.max(s.maxAlt, rel);
      if (s.phase === 'takeoff' && s.tTakeoffMs === null && rel > 0.5) s.tTakeoffMs = m.timeBootMs;  // climbing
      if (s.tTakeoffMs !== null) {
        const t = (m.timeBootMs - s.tTakeoffMs) / 1000;
        if (t >= settleS && t <= settleS + holdS) s.samples.push(rel);
        if (t >= settleS && cpuPids.length && !s.cpu0) s.cpu0 = cpuSnapshot();
        const cpuDone = !cpuPids.length || (s.cpu0 && cpuSnapshot().wall - s.cpu0.wall >= cpuWindowS);
        if (cpuDone && cpuPids.length && !s.cpu1) s.cpu1 = cpuSnapshot();
        if (t > settleS + holdS && cpuDone) finish(0);
      }
      break;
    }
    default: break;
  }
}

const input = new PassThrough();
input.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser()).on('data', onPacket);
const wanted = new Set([minimal.Heartbeat.MSG_ID, common.CommandAck.MSG_ID, common.HomePosition.MSG_ID,
  common.GlobalPositionInt.MSG_ID]);
sock.on('message', (msg, rinfo) => { if (!peer) peer = rinfo; input.write(keepFrames(msg, wanted)); });
sock.on('error', (e) => { process.stderr.write(`takeoff_hold: ${e.message}\n`); process.exit(2); });
sock.bind(port, '127.0.0.1');
const ticker = setInterval(() => {
  const now = Date.now();
  if (now - s.lastSend < 1000) return;
  s.lastSend = now;
  if (s.phase === 'arm') command(common.MavCmd.COMPONENT_ARM_DISARM, [1]);
  // a repeat after 10 s of the vehicle's time (PX4 lifts off within 5 s), not of ours: at 32x a wall
  // second is half a minute of flight
  if (s.phase === 'takeoff' && !s.takeoffAcked && s.tTakeoffMs === null &&
      (s.takeoffSentMs === null || s.lastMs - s.takeoffSentMs >= 10000)) {
    s.takeoffSentMs = s.lastMs;
    command(common.MavCmd.NAV_TAKEOFF, [0, 0, 0, NaN, NaN, NaN, NaN]);
  }
}, 50);
setTimeout(() => finish(1), timeoutS * 1000);

function finish(code) {
  clearInterval(ticker);
  const n = s.samples.length;
  const mean = n ? s.samples.reduce((a, b) => a + b, 0) / n : null;
  const r = (x) => (x === null ? null : Number(x.toFixed(3)));
  const cpu = {};
  if (s.cpu0 && s.cpu1) {
    const wall = s.cpu1.wall - s.cpu0.wall;
    const sim = (s.cpu1.simMs - s.cpu0.simMs) / 1000;
    cpu.window_wall_s = r(wall);
    cpu.rtf = r(sim / wall);
    cpuPids.forEach((p, i) => {
      const used = s.cpu0.cpu[i] !== null && s.cpu1.cpu[i] !== null ? s.cpu1.cpu[i] - s.cpu0.cpu[i] : null;
      cpu[p.name] = used === null ? null : { cpu_pct: r((100 * used) / wall), cpu_pct_per_sim_s: r((100 * used) / sim) };
    });
  }
  process.stdout.write(JSON.stringify({
    sysid, samples: n, hold_window_s: holdS,
    alt_min_m: n ? r(Math.min(...s.samples)) : null, alt_max_m: n ? r(Math.max(...s.samples)) : null, alt_mean_m: r(mean),
    home_changes: Math.max(s.homes.length - 1, 0), homes: s.homes.map((h) => ({ t_s: r(h.t_s), alt_m: r(h.alt) })),
    ...(cpuPids.length ? { cpu } : {}),
  }) + '\n');
  sock.close();
  process.exit(code === 0 && n > 0 ? 0 : 1);
}
