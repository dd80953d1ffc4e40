'use strict';
// A scripted ground station on node-mavlink (an independent MAVLink
// implementation), as QGroundControl would act: it binds UDP PORT (14550),
// waits for each vehicle's HEARTBEAT, uploads a mission with the mission
// protocol (MISSION_COUNT -> MISSION_REQUEST_INT -> MISSION_ITEM_INT ->
// MISSION_ACK), arms, starts the mission, and follows it until the vehicle
// has landed and disarmed. Prints one JSON line per vehicle and a summary.
//
//   node mission_gcs.js [--port 14550] [--vehicles 1,2,3] [--side 20] [--alt 10]
//                       [--timeout 120] [--land rtl|land] [--reply last|first|all]
//                       [--plan FILE.plan] [--tcp 5760,5770,...] [--tol 1.0]
// --tcp: ArduPilot SITL instead: connect to each vehicle's MAVLink TCP port
// (SERIAL0, 5760 + 10 N; the n-th port is the n-th of --vehicles) and fly it
// as MAVProxy or QGroundControl would fly ArduCopter: item 0 of the upload is
// the home slot ArduPilot keeps for itself, GUIDED before arming (ArduCopter
// does not arm in AUTO without a throttle stick), MISSION_START switches to
// AUTO; done when it has disarmed after its last item.
// --plan: upload a QGroundControl plan file (its mission's SimpleItems, in
// order, as QGroundControl would) instead of the built-in square; a
// comma-separated list gives each vehicle of --vehicles its own, in order.
// --reply: whom it answers. last (default): the address it heard last;
// first: only the first address it ever heard (pymavlink's udpin, many
// scripts); all: every address it has heard (QGroundControl).
// Exit code 0 when every vehicle completed its mission.
const dgram = require('dgram');
const net = require('net');
const { PassThrough } = require('stream');
const { loadMavlink, options } = require('./gcs_common');
const mavlink = loadMavlink();
const { common, minimal } = mavlink;

const opt = options();
const port = Number(opt('port', 14550));
const vehicles = opt('vehicles', '1').split(',').map(Number);
const side = Number(opt('side', 20));
const alt = Number(opt('alt', 10));
const timeoutS = Number(opt('timeout', 120));
const landMode = opt('land', 'rtl');
// how close the track must pass each waypoint (m); ArduCopter turns inside
// WPNAV_RADIUS (2 m by default) of a waypoint, PX4 flies through it
const tolM = Number(opt('tol', 1.0));
const planFiles = opt('plan', '') ? opt('plan', '').split(',') : [];
if (planFiles.length > 1 && planFiles.length !== vehicles.length) {
  console.error(`mission_gcs: --plan: ${planFiles.length} plans for ${vehicles.length} vehicles`);
  process.exit(2);
}
const plans = planFiles.map((file) => {
  let plan;
  try {
    plan = JSON.parse(require('fs').readFileSync(file, 'utf8'));
  } catch (e) {
    console.error(`mission_gcs: --plan ${file}: ${e.message}`);
    process.exit(2);
  }
  if (plan.fileType !== 'Plan' || !plan.mission || !Array.isArray(plan.mission.items)) {
    console.error(`mission_gcs: --plan ${file}: not a QGroundControl plan (fileType "Plan", mission.items)`);
    process.exit(2);
  }
  return { file, plan };
});
// the plan of vehicle sysid id (one plan for all, or one each)
function planOf(id) {
  if (plans.length === 0) return null;
  return plans.length === 1 ? plans[0] : plans[vehicles.indexOf(id)];
}

const tcpPorts = opt('tcp', '') ? opt('tcp', '').split(',').map(Number) : [];
const ardupilot = tcpPorts.length > 0;
if (ardupilot && tcpPorts.length !== vehicles.length) {
  console.error(`mission_gcs: --tcp: ${tcpPorts.length} ports for ${vehicles.length} vehicles`);
  process.exit(2);
}
const replyTo = opt('reply', 'last');
if (!['last', 'first', 'all'].includes(replyTo)) {
  console.error(`mission_gcs: --reply must be last, first or all, not '${replyTo}'`);
  process.exit(2);
}
const sock = dgram.createSocket('udp4');
let peer = null;  // the address it answers (last / first)
const peers = new Map();  // every address heard (all)
const protocol = new mavlink.MavLinkProtocolV2(255, 190);
let seq = 0;
function send(msg) {
  const bytes = protocol.serialize(msg, seq++ & 255);
  if (ardupilot) {
    const v = state[msg.targetSystem];
    if (v && v.conn) v.conn.write(bytes);
    return;
  }
  if (replyTo === 'all') {
    for (const p of peers.values()) sock.send(bytes, p.port, p.address);
    return;
  }
  if (!peer) return;
  sock.send(bytes, peer.port, peer.address);
}

const R = 6378137.0;
function offset(home, north, east) {
  const lat = home.lat + (north / R) * (180 / Math.PI);
  const lon = home.lon + (east / (R * Math.cos(home.lat * Math.PI / 180))) * (180 / Math.PI);
  return { lat, lon };
}
function distanceM(a, b) {
  const dn = (b.lat - a.lat) * Math.PI / 180 * R;
  const de = (b.lon - a.lon) * Math.PI / 180 * R * Math.cos(a.lat * Math.PI / 180);
  return Math.hypot(dn, de);
}

const state = {};
for (const id of vehicles) {
  state[id] = { id, phase: 'wait-heartbeat', home: null, pos: null, items: [], requested: new Set(),
                reached: [], passed: [], reachErrors: [], armed: false, landed: null, t0: Date.now(), done: false,
                statustext: [], lastSend: 0, ackResult: null, closest: {}, askedRate: false };
}

function planMission(v) {
  const { file, plan } = planOf(v.id);
  const items = [];
  for (const [k, it] of plan.mission.items.entries()) {
    if (it.type !== 'SimpleItem' || !Array.isArray(it.params) || it.params.length !== 7) {
      console.error(`mission_gcs: --plan ${file}: mission item ${k}: expected a SimpleItem with 7 params`);
      process.exit(2);
    }
    const m = new common.MissionItemInt();
    const p = it.params.map((x) => (x === null ? NaN : Number(x)));
    m.targetSystem = v.id; m.targetComponent = 1; m.seq = items.length; m.frame = it.frame;
    m.command = it.command; m.current = 0; m.autocontinue = it.autoContinue === false ? 0 : 1;
    m.param1 = p[0]; m.param2 = p[1]; m.param3 = p[2]; m.param4 = p[3];
    m.x = Math.round((Number.isNaN(p[4]) ? 0 : p[4]) * 1e7); m.y = Math.round((Number.isNaN(p[5]) ? 0 : p[5]) * 1e7);
    m.z = p[6]; m.missionType = 0;
    items.push(m);
  }
  return items;
}

function buildMission(v) {
  if (planOf(v.id)) return planMission(v);
  const h = v.home;
  const pts = [[side, 0], [side, side], [0, side], [0, 0]];
  const items = [];
  const item = (command, lat, lon, z, p1 = 0, p2 = 0) => {
    const m = new common.MissionItemInt();
    m.targetSystem = v.id; m.targetComponent = 1; m.seq = items.length; m.frame = common.MavFrame.GLOBAL_RELATIVE_ALT_INT;
    m.command = command; m.current = 0; m.autocontinue = 1; m.param1 = p1; m.param2 = p2; m.param3 = 0; m.param4 = NaN;
    m.x = Math.round(lat * 1e7); m.y = Math.round(lon * 1e7); m.z = z; m.missionType = 0;
    items.push(m);
  };
  if (ardupilot) item(common.MavCmd.NAV_WAYPOINT, h.lat, h.lon, 0);  // the home slot: ArduPilot overwrites it
  item(common.MavCmd.NAV_TAKEOFF, h.lat, h.lon, alt);
  for (const [n, e] of pts) {
    const p = offset(h, n, e);
    item(common.MavCmd.NAV_WAYPOINT, p.lat, p.lon, alt, 0, 0.5);
  }
  if (landMode === 'land') item(common.MavCmd.NAV_LAND, h.lat, h.lon, 0);
  else item(common.MavCmd.NAV_RETURN_TO_LAUNCH, 0, 0, 0);
  return items;
}

// a waypoint to be flown through (not ArduPilot's home slot, item 0)
function isWaypoint(it, k) { return it.command === common.MavCmd.NAV_WAYPOINT && !(ardupilot && k === 0); }

function command(v, cmd, p1 = 0, p2 = 0) {
  const c = new common.CommandLong();
  c.targetSystem = v.id; c.targetComponent = 1; c.command = cmd; c.confirmation = 0;
  c._param1 = p1; c._param2 = p2; c._param3 = 0; c._param4 = 0; c._param5 = 0; c._param6 = 0; c._param7 = 0;
  send(c);
}

function step(v) {
  const now = Date.now();
  if (v.done || now - v.lastSend < 1000) return;
  switch (v.phase) {
    case 'upload': {
      // an upload in progress (items being requested) must not be restarted
      if (now - (v.lastRequest || 0) < 3000) return;
      v.lastSend = now;
      const c = new common.MissionCount();
      c.targetSystem = v.id; c.targetComponent = 1; c.count = v.items.length; c.missionType = 0; c.opaqueId = 0;
      send(c);
      break;
    }
    case 'arm':
      v.lastSend = now;
      // ArduCopter: GUIDED first (custom mode 4); arming is refused until its EKF has the GPS, so retried
      if (ardupilot && v.mode !== 4) command(v, common.MavCmd.DO_SET_MODE, 1, 4);
      else command(v, common.MavCmd.COMPONENT_ARM_DISARM, 1);
      break;
    case 'start': v.lastSend = now; command(v, common.MavCmd.MISSION_START, 0, v.items.length - 1); break;
    default: break;
  }
}

function onPacket(packet) {
  const v = state[packet.header.sysid];
  if (!v || packet.header.compid !== 1) return;
  const clazz = { ...minimal.REGISTRY, ...common.REGISTRY }[packet.header.msgid];
  if (!clazz) return;
  const m = packet.protocol.data(packet.payload, clazz);
  switch (packet.header.msgid) {
    case minimal.Heartbeat.MSG_ID:
      v.armed = (m.baseMode & 128) !== 0;
      v.mode = m.customMode;
      if (!v.askedRate) {
        // as QGroundControl does: ask for the position stream at 20 Hz (ArduPilot
        // streams nothing else unasked on a fresh serial port)
        command(v, common.MavCmd.SET_MESSAGE_INTERVAL, common.GlobalPositionInt.MSG_ID, 50000);
        if (ardupilot) {
          command(v, common.MavCmd.SET_MESSAGE_INTERVAL, common.MissionCurrent.MSG_ID, 500000);
          command(v, common.MavCmd.SET_MESSAGE_INTERVAL, common.ExtendedSysState.MSG_ID, 500000);
        }
        v.askedRate = true;
      }
      if (v.phase === 'wait-heartbeat' && v.home) { v.items = buildMission(v); v.phase = 'upload'; }
      // ArduCopter disarms itself once its LAND has touched down
      if (v.phase === 'flying' && !v.armed && (v.landed === 1 || (ardupilot && v.current >= v.items.length - 1))) {
        v.done = true; v.phase = 'done'; v.tEnd = Date.now();
      }
      break;
    case common.GlobalPositionInt.MSG_ID:
      v.pos = { lat: m.lat / 1e7, lon: m.lon / 1e7, rel: m.relativeAlt / 1000 };
      // closest approach of the reported track to each waypoint
      if (v.phase === 'flying')
        v.items.forEach((it, k) => {
          if (!isWaypoint(it, k)) return;
          const d = Math.hypot(distanceM({ lat: it.x / 1e7, lon: it.y / 1e7 }, v.pos), v.pos.rel - it.z);
          v.closest[k] = Math.min(v.closest[k] === undefined ? Infinity : v.closest[k], d);
        });
      // (ArduPilot reports 0, 0 until its EKF has an origin)
      if (!v.home && v.phase === 'wait-heartbeat' && (m.lat !== 0 || m.lon !== 0)) v.home = { lat: v.pos.lat, lon: v.pos.lon };
      break;
    case common.MissionRequestInt.MSG_ID:
    case common.MissionRequest.MSG_ID:
      if (v.phase === 'upload' && m.seq < v.items.length) {
        send(v.items[m.seq]); v.requested.add(m.seq); v.lastRequest = Date.now();
      }
      break;
    case common.MissionAck.MSG_ID:
      if (v.phase === 'upload') {
        v.ackResult = m.type;
        if (m.type === 0) { v.phase = 'arm'; v.lastSend = 0; }
      }
      break;
    case common.CommandAck.MSG_ID:
      if (v.phase === 'arm' && m.command === common.MavCmd.COMPONENT_ARM_DISARM && m.result === 0) { v.phase = 'start'; v.lastSend = 0; }
      else if (v.phase === 'start' && m.command === common.MavCmd.MISSION_START && m.result === 0) { v.phase = 'flying'; v.tFly = Date.now(); }
      break;
    case common.MissionItemReached.MSG_ID:
      if (!v.reached.includes(m.seq)) {
        v.reached.push(m.seq);
        v.passed = v.passed.filter((k) => k !== m.seq);  // the report came after all
        const it = v.items[m.seq];
        if (it && isWaypoint(it, m.seq) && v.pos)
          v.reachErrors.push(distanceM({ lat: it.x / 1e7, lon: it.y / 1e7 }, v.pos));
      }
      break;
    case common.MissionCurrent.MSG_ID:
      // on a lossy link a MISSION_ITEM_REACHED can be lost (it is sent once): the
      // current item moving past an item says it was done too
      if (v.phase === 'flying') v.current = Math.max(v.current || 0, m.seq);
      if (v.phase === 'flying' || v.phase === 'done')
        for (let k = ardupilot ? 1 : 0; k < Math.min(m.seq, v.items.length); ++k)
          if (!v.reached.includes(k) && !v.passed.includes(k)) v.passed.push(k);
      break;
    case common.ExtendedSysState.MSG_ID:
      v.landed = m.landedState;
      break;
    case common.StatusText.MSG_ID:
      v.statustext.push(String(m.text).replace(/\0.*$/, ''));
      break;
    default: break;
  }
}

function connectTcp(v, port) {
  const conn = net.connect(port, '127.0.0.1');
  conn.on('connect', () => { v.conn = conn; process.stderr.write(`mission_gcs: connected to tcp 127.0.0.1:${port} (vehicle ${v.id})\n`); });
  conn.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser()).on('data', onPacket);
  conn.on('error', () => { v.conn = null; setTimeout(() => connectTcp(v, port), 1000); });  // ArduPilot still starting
}
if (ardupilot) vehicles.forEach((id, i) => connectTcp(state[id], tcpPorts[i]));

const input = new PassThrough();
input.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser()).on('data', onPacket);
sock.on('message', (msg, rinfo) => {
  if (replyTo === 'last' || (replyTo === 'first' && !peer)) peer = rinfo;
  const key = `${rinfo.address}:${rinfo.port}`;
  if (!peers.has(key)) {
    peers.set(key, rinfo);
    console.error(`mission_gcs: heard ${key}`);
  }
  input.write(msg);
});
sock.on('error', (e) => { process.stderr.write(`mission_gcs: ${e.message}\n`); process.exit(2); });
if (!ardupilot) sock.bind(port, '127.0.0.1', () => process.stderr.write(`mission_gcs: listening on udp 127.0.0.1:${port} for vehicles ${vehicles.join(',')}\n`));

const ticker = setInterval(() => {
  for (const id of vehicles) step(state[id]);
  if (vehicles.every((id) => state[id].done)) finish(0);
}, 50);
setTimeout(() => finish(1), timeoutS * 1000);

function finish(code) {
  clearInterval(ticker);
  let ok = true;
  for (const id of vehicles) {
    const v = state[id];
    const homeErr = v.home && v.pos ? distanceM(v.home, v.pos) : null;
    const wps = v.items.map((it, k) => [it, k]).filter(([it, k]) => isWaypoint(it, k));
    const allDone = wps.every(([, k]) => v.reached.includes(k) || v.passed.includes(k));
    const good = v.done && wps.length > 0 && allDone && Object.values(v.closest).length === wps.length &&
      Object.values(v.closest).every((e) => e <= tolM);
    ok = ok && good;
    process.stdout.write(JSON.stringify({
      sysid: id, result: good ? 'ok' : `failed in phase ${v.phase}`, items: v.items.length,
      reached: v.reached,
      ...(v.passed.length ? { passed_unreported: v.passed } : {}),
      waypoint_closest_m: Object.values(v.closest).map((e) => Number(e.toFixed(3))),
      at_reach_report_m: v.reachErrors.map((e) => Number(e.toFixed(3))),
      landed_from_home_m: homeErr === null ? null : Number(homeErr.toFixed(3)),
      wall_s: Number((((v.tEnd || Date.now()) - v.t0) / 1000).toFixed(2)), statustext: v.statustext.slice(-3),
    }) + '\n');
  }
  if (!ardupilot) sock.close();
  for (const id of vehicles) if (state[id].conn) state[id].conn.destroy();
  process.exit(code === 0 && ok ? 0 : 1);
}
