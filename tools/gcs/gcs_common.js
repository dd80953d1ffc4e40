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

module.exports = { loadMavlink, options };
