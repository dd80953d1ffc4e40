'use strict';
// What the scripted ground stations share: node-mavlink (from the npm
// install in test/node when not on the module path) and `--name value`
// command-line options.
const path = require('path');

function loadMavlink() {
  try {
    return require('node-mavlink');
  } catch (e) {
    return require(path.join(__dirname, '..', '..', 'test', 'node', 'node_modules', 'node-mavlink'));
  }
}

// opt('port', 14550) -> the value after --port, or the default
function options(argv = process.argv.slice(2)) {
  return (name, def) => {
    const i = argv.indexOf(`--${name}`);
    return i >= 0 && i + 1 < argv.length ? argv[i + 1] : def;
  };
}

// The MAVLink frames of a datagram whose message id is in `ids` (a Set),
// the rest dropped before node-mavlink parses them. PX4 in lockstep at 32x
// sends thousands of messages a second of wall time; parsing them all takes
// longer than that, the socket's buffer overflows, and what is lost is
// whatever arrives then (a COMMAND_ACK as likely as a stream).
function keepFrames(buf, ids) {
  const out = [];
  let i = 0;
  while (i < buf.length) {
    const stx = buf[i];
    let frameLen, msgid;
    if (stx === 0xfd && i + 10 <= buf.length) {
      frameLen = 12 + buf[i + 1] + ((buf[i + 2] & 1) ? 13 : 0);
      msgid = buf[i + 7] | (buf[i + 8] << 8) | (buf[i + 9] << 16);
    } else if (stx === 0xfe && i + 6 <= buf.length) {
      frameLen = 8 + buf[i + 1];
      msgid = buf[i + 5];
    } else {
      ++i;  // not a frame start: resynchronise on the next byte
      continue;
    }
    if (ids.has(msgid)) out.push(buf.subarray(i, Math.min(i + frameLen, buf.length)));
    i += frameLen;
  }
  return out.length === 1 ? out[0] : Buffer.concat(out);
}

module.exports = { loadMavlink, options, keepFrames };
