'use strict';
// A ground station built on node-mavlink (an independent MAVLink
// implementation): binds UDP HOST:PORT, listens for SECONDS, parses every
// datagram and prints one JSON line: the systems whose HEARTBEAT it heard,
// with counts, plus CRC errors. Used by hilsim's core tests.
//   node gcs_listen.js PORT SECONDS [HOST]     (PORT 0: the OS picks; the first line says which)
const dgram = require('dgram');
const { PassThrough } = require('stream');
const mavlink = require('node-mavlink');

const port = Number(process.argv[2] || 14550);
const seconds = Number(process.argv[3] || 3);
const host = process.argv[4] || '127.0.0.1';

let crcErrors = 0;
const input = new PassThrough();
const parser = input
  .pipe(new mavlink.MavLinkPacketSplitter({}, { onCrcError: () => { crcErrors++; } }))
  .pipe(new mavlink.MavLinkPacketParser());
const heartbeats = {};
const messages = {};
parser.on('data', (packet) => {
  const sys = packet.header.sysid;
  const id = packet.header.msgid;
  messages[id] = (messages[id] || 0) + 1;
  if (id === mavlink.minimal.Heartbeat.MSG_ID) heartbeats[sys] = (heartbeats[sys] || 0) + 1;
});

const sock = dgram.createSocket('udp4');
sock.on('message', (msg) => input.write(msg));
sock.on('error', (e) => { process.stderr.write(`gcs_listen: ${e.message}\n`); process.exit(1); });
sock.bind(port, host, () => {
  process.stdout.write(`{"listening":${sock.address().port}}\n`);
  setTimeout(() => {
    sock.close();
    process.stdout.write(JSON.stringify({ heartbeats, messages, crcErrors }) + '\n');
    process.exit(0);
  }, seconds * 1000);
});
