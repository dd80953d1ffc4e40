'use strict';
// A ground station that signs (node-mavlink, an independent MAVLink 2
// signing implementation) talking to a vehicle through a hilsim router link
// that requires signing and signs what it sends. It asks, signed, for
// AUTOPILOT_VERSION (148) and, unsigned, for the autopilot's capabilities
// (MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 520): the first must come back,
// signed with the shared key (checked here with node-mavlink's own signature
// code); the second must never reach the vehicle, so no COMMAND_ACK for 520
// may come (an autopilot acknowledges every COMMAND_LONG it gets). Prints one JSON line; exit 0 only then.
//
//   node signed_gcs.js --port P --passphrase TEXT [--sysid 1] [--timeout 30]
const dgram = require('dgram');
const { PassThrough } = require('stream');
const { loadMavlink, options } = require('./gcs_common');
const mavlink = loadMavlink();
const { common, minimal } = mavlink;

const opt = options();
const port = Number(opt('port', 14550));
const sysid = Number(opt('sysid', 1));
const timeoutS = Number(opt('timeout', 30));
const key = mavlink.MavLinkPacketSignature.key(String(opt('passphrase', '')));

const sock = dgram.createSocket('udp4');
let peer = null;
let seq = 0;
const plain = new mavlink.MavLinkProtocolV2(255, 190);
const signing = new mavlink.MavLinkProtocolV2(255, 190, mavlink.MavLinkProtocolV2.IFLAG_SIGNED);
let t = Date.now();
function send(msg, signed) {
  if (!peer) return;
  let b = (signed ? signing : plain).serialize(msg, seq++ & 255);
  if (signed) b = signing.sign(b, 1, key, (t = Math.max(t + 1, Date.now())));
  sock.send(b, peer.port, peer.address);
}
function command(cmd, p1, signed) {
  const c = new common.CommandLong();
  c.targetSystem = sysid; c.targetComponent = 1; c.command = cmd; c.confirmation = 0;
  [c._param1, c._param2, c._param3, c._param4, c._param5, c._param6, c._param7] = [p1, 0, 0, 0, 0, 0, 0];
  send(c, signed);
}

const s = { heard: 0, signedIn: 0, validIn: 0, unsignedIn: 0, version: false, unsignedReached: false };
function onPacket(packet) {
  if (packet.header.sysid !== sysid) return;
  ++s.heard;
  if (packet.signature) {
    ++s.signedIn;
    if (packet.signature.matches(key)) ++s.validIn;
  } else {
    ++s.unsignedIn;
  }
  if (packet.header.msgid === 148) s.version = true;
  if (packet.header.msgid === common.CommandAck.MSG_ID) {
    const m = packet.protocol.data(packet.payload, common.CommandAck);
    if (m.command === 520) s.unsignedReached = true;
  }
}
const input = new PassThrough();
input.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser()).on('data', onPacket);
sock.on('message', (msg, rinfo) => { if (!peer) peer = rinfo; input.write(msg); });
sock.on('error', (e) => { process.stderr.write(`signed_gcs: ${e.message}\n`); process.exit(2); });
sock.bind(port, '127.0.0.1');
const start = Date.now();
const ticker = setInterval(() => {
  const hb = new minimal.Heartbeat();
  hb.type = minimal.MavType.GCS; hb.autopilot = minimal.MavAutopilot.INVALID; hb.systemStatus = minimal.MavState.ACTIVE;
  hb.mavlinkVersion = 3;
  send(hb, true);
  command(common.MavCmd.REQUEST_MESSAGE, 148, true);
  command(520, 1, false);
  // a few seconds after the signed answer came: the unsigned request had its chances
  if (s.version && Date.now() - s.versionAt > 4000) finish();
  if (s.version && !s.versionAt) s.versionAt = Date.now();
}, 250);
setTimeout(finish, timeoutS * 1000);

function finish() {
  clearInterval(ticker);
  const ok = s.version && !s.unsignedReached && s.heard > 0 && s.unsignedIn === 0 && s.validIn === s.signedIn;
  console.log(JSON.stringify({ ok, ...s, wall_s: (Date.now() - start) / 1000 }));
  process.exit(ok ? 0 : 1);
}
