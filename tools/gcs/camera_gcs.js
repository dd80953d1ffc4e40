'use strict';
// A scripted ground station (node-mavlink) that finds a vehicle's MAVLink
// camera the way QGroundControl does and takes pictures with it: it waits
// for a camera HEARTBEAT (MAV_TYPE_CAMERA), asks with MAV_CMD_REQUEST_MESSAGE
// for CAMERA_INFORMATION, VIDEO_STREAM_INFORMATION, CAMERA_SETTINGS,
// STORAGE_INFORMATION and CAMERA_CAPTURE_STATUS, then sends
// MAV_CMD_IMAGE_START_CAPTURE for --images N single pictures (each with its
// own sequence number, one every --every sim seconds) and waits for their
// CAMERA_IMAGE_CAPTURED. Commands are re-sent until acknowledged, as a
// ground station does over a lossy link. Prints one JSON line.
//
//   node camera_gcs.js [--port 14550] [--sysid 1] [--camera 100] [--images 2] [--every 0.5] [--timeout 60]
const dgram = require('dgram');
const { PassThrough } = require('stream');
const { loadMavlink, options } = require('./gcs_common');
const mavlink = loadMavlink();
const { common, minimal } = mavlink;

const opt = options();
const port = Number(opt('port', 14550));
const sysid = Number(opt('sysid', 1));
const camera = Number(opt('camera', 100));
const images = Number(opt('images', 2));
const everyS = Number(opt('every', 0.5));
const timeoutS = Number(opt('timeout', 60));

const sock = dgram.createSocket('udp4');
let peer = null;
const protocol = new mavlink.MavLinkProtocolV2(255, 190);
let seq = 0;
function command(cmd, p = []) {
  if (!peer) return;
  const c = new common.CommandLong();
  c.targetSystem = sysid; c.targetComponent = camera; c.command = cmd; c.confirmation = 0;
  [c._param1, c._param2, c._param3, c._param4, c._param5, c._param6, c._param7] = [0, 0, 0, 0, 0, 0, 0].map((d, i) => (p[i] === undefined ? d : p[i]));
  sock.send(protocol.serialize(c, seq++ & 255), peer.port, peer.address);
}

const text = (bytes) => Buffer.from(bytes.filter((b) => b !== 0)).toString();
const wanted = [common.CameraInformation.MSG_ID, common.VideoStreamInformation.MSG_ID, common.CameraSettings.MSG_ID,
  common.StorageInformation.MSG_ID, common.CameraCaptureStatus.MSG_ID];
const s = { heard: false, got: {}, acks: {}, shots: [], asked: 0, captured: [], lastSimMs: 0, lastShotMs: null };

function onPacket(packet) {
  if (packet.header.sysid !== sysid || packet.header.compid !== camera) return;
  const clazz = { ...minimal.REGISTRY, ...common.REGISTRY }[packet.header.msgid];
  if (!clazz) return;
  const m = packet.protocol.data(packet.payload, clazz);
  const id = packet.header.msgid;
  if (id === minimal.Heartbeat.MSG_ID) {
    if (m.type === minimal.MavType.CAMERA) s.heard = true;
  } else if (id === common.CommandAck.MSG_ID) {
    s.acks[`${m.command}`] = m.result;
    if (m.command === common.MavCmd.IMAGE_START_CAPTURE && m.result === 0) s.shots[s.shots.length - 1].acked = true;
  } else if (id === common.CameraImageCaptured.MSG_ID) {
    if (!s.captured.some((c) => c.image_index === m.imageIndex)) {
      if (s.lastShotMs === null || m.timeBootMs > s.lastShotMs) s.lastShotMs = m.timeBootMs;
    s.captured.push({ image_index: m.imageIndex, result: m.captureResult, lat: m.lat / 1e7, lon: m.lon / 1e7,
        alt_m: m.alt / 1e3, relative_alt_m: m.relativeAlt / 1e3, time_boot_ms: m.timeBootMs, file_url: m.fileUrl });
    }
  } else if (wanted.includes(id)) {
    if (!s.got[id]) s.got[id] = m;  // the first answer: what the camera said before any picture
  }
  if ('timeBootMs' in m && m.timeBootMs > s.lastSimMs) s.lastSimMs = m.timeBootMs;
}

const input = new PassThrough();
input.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser()).on('data', onPacket);
sock.on('message', (msg, rinfo) => {
  if (!peer) peer = rinfo;  // hilsim's router: every component of the vehicle comes from there
  input.write(msg);
});
sock.on('error', (e) => { process.stderr.write(`camera_gcs: ${e.message}\n`); process.exit(2); });
sock.bind(port, '127.0.0.1');

// every 200 ms: ask for what is still missing, then take the pictures one by one
const ticker = setInterval(() => {
  if (!s.heard) return;
  const missing = wanted.filter((id) => !s.got[id]);
  for (const id of missing) command(common.MavCmd.REQUEST_MESSAGE, [id]);
  if (missing.length) return;
  const last = s.shots[s.shots.length - 1];
  if (last && (!last.acked || s.captured.length < s.shots.length)) {
    if (!last.acked) command(common.MavCmd.IMAGE_START_CAPTURE, [0, 0, 1, last.sequence]);  // the same number again
    return;
  }
  if (s.shots.length >= images) return finish(0);
  if (s.lastShotMs !== null && s.lastSimMs - s.lastShotMs < everyS * 1000) {
    // the camera's clock, as QGroundControl polls it: CAMERA_CAPTURE_STATUS carries time_boot_ms
    command(common.MavCmd.REQUEST_MESSAGE, [common.CameraCaptureStatus.MSG_ID]);
    return;
  }
  s.lastShotMs = s.lastSimMs;
  s.shots.push({ sequence: s.shots.length + 1, acked: false });
  command(common.MavCmd.IMAGE_START_CAPTURE, [0, 0, 1, s.shots.length]);
}, 200);
setTimeout(() => finish(1), timeoutS * 1000);

function finish(code) {
  clearInterval(ticker);
  const info = s.got[common.CameraInformation.MSG_ID];
  const video = s.got[common.VideoStreamInformation.MSG_ID];
  const storage = s.got[common.StorageInformation.MSG_ID];
  const status = s.got[common.CameraCaptureStatus.MSG_ID];
  const settings = s.got[common.CameraSettings.MSG_ID];
  process.stdout.write(JSON.stringify({
    heard: s.heard,
    camera: info ? { vendor: text(info.vendorName), model: text(info.modelName), width: info.resolutionH,
      height: info.resolutionV, flags: info.flags } : null,
    video: video ? { uri: video.uri, width: video.resolutionH, height: video.resolutionV, framerate: video.framerate,
      running: (video.flags & 1) === 1 } : null,
    settings: settings ? { mode: settings.modeId } : null,
    storage: storage ? { status: storage.status, total_mib: storage.totalCapacity, free_mib: storage.availableCapacity,
      name: storage.name } : null,
    capture_status_before: status ? { image_status: status.imageStatus, image_count: status.imageCount } : null,
    captured: s.captured,
  }) + '\n');
  sock.close();
  process.exit(code === 0 && s.captured.length === images ? 0 : 1);
}
