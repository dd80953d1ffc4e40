// hilsim's live view: connects to the server's WebSocket (/ws), builds the
// world and the vehicles from the "scene" message, then draws every "state"
// message (docs/web.md). Controls call the HTTP control API.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import uPlot from 'uplot';
import { applyLighting, buildWorld, quatOf } from './scene.js';
import { Fleet, vehicleColor } from './vehicles.js';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const params = new URLSearchParams(location.search);
const $ = (id) => document.getElementById(id);

// exposed for tests and the curious: the last scene and state, frames drawn
const hilsim = (window.hilsim = { scene: null, state: null, frames: 0, ready: false, errors: [], camera: null, quality: null });

// ---- quality: what the machine can draw ------------------------------------
// ?quality=high|medium|low fixes it; auto (the default) starts at high (medium
// on a software WebGL: SwiftShader or llvmpipe, as on a server without a GPU),
// steps down while the view draws under 20 frames/s and back up above 45
const QUALITY = {
  high: { pixelRatio: Math.min(window.devicePixelRatio, 2), shadows: true, shadowMap: 2048, soft: true, anisotropy: 4 },
  medium: { pixelRatio: 0.75, shadows: true, shadowMap: 1024, soft: false, anisotropy: 1 },
  low: { pixelRatio: 0.5, shadows: false, shadowMap: 1024, soft: false, anisotropy: 1 },
};
const LEVELS = ['low', 'medium', 'high'];
function softwareWebGL() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2') || document.createElement('canvas').getContext('webgl');
    const ext = gl && gl.getExtension('WEBGL_debug_renderer_info');
    const name = ext ? String(gl.getParameter(ext.UNMASKED_RENDERER_WEBGL)) : '';
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  } catch (e) {
    return false;
  }
}
const asked = QUALITY[params.get('quality')] ? params.get('quality') : 'auto';
const software = softwareWebGL();
let level = asked !== 'auto' ? asked : software ? 'medium' : 'high';
// multisampling is chosen once, with the context: only where the GPU can afford it;
// no preserveDrawingBuffer (a copy per frame): tests read frames through hilsim.snapshot()
const renderer = new THREE.WebGLRenderer({ antialias: level === 'high' });
const quality = { asked, level, software, antialias: level === 'high', fps: 0, changes: 0 };
function applyQuality() {
  const q = QUALITY[level];
  renderer.setPixelRatio(q.pixelRatio);
  renderer.shadowMap.type = q.soft ? THREE.PCFSoftShadowMap : THREE.PCFShadowMap;
  if (sun) {
    sun.castShadow = q.shadows;
    if (sun.shadow.mapSize.x !== q.shadowMap) {
      sun.shadow.mapSize.set(q.shadowMap, q.shadowMap);
      if (sun.shadow.map) { sun.shadow.map.dispose(); sun.shadow.map = null; }
    }
  }
  // anisotropic filtering costs a software WebGL as much as the rest of the ground
  scene3.traverse((o) => {
    const map = o.material && o.material.map;
    if (map && map.anisotropy !== q.anisotropy) { map.anisotropy = q.anisotropy; map.needsUpdate = true; }
  });
  Object.assign(quality, { level, pixelRatio: q.pixelRatio, shadows: q.shadows });
  if (typeof resize === 'function') resize();
}
$('view').appendChild(renderer.domElement);
const scene3 = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(Number(params.get('fov') || 50), 1, 0.1, 3000);
camera.position.set(-18, -22, 14);
hilsim.camera = camera;
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 2);
controls.enableDamping = true;

let fleet = null, objects = new Map(), sun = null, sunDir = null;
let selected = Number(params.get('vehicle') || 0);
let mode = params.get('view') || 'orbit';
$('camera-mode').value = mode;
const trails = [];
const impactsSeen = [];
const markers = [];
const timeline = [];  // {sim_s, kind, text}
const textSeen = new Set();
let readonly = false;

function resize() {
  const w = window.innerWidth, h = window.innerHeight;
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
applyQuality();
hilsim.quality = quality;
hilsim.three = { scene: scene3, renderer };  // for benchmarks poking at the scene
// the canvas with a frame drawn just now: the drawing buffer is not kept between
// frames (cheaper in software WebGL), so a reader draws and reads in one task
hilsim.snapshot = () => {
  renderer.render(scene3, camera);
  return renderer.domElement;
};

function toast(text, bad) {
  const t = $('toast');
  t.textContent = text;
  t.style.color = bad ? '#ef5350' : '';
  t.hidden = false;
  clearTimeout(toast.timer);
  toast.timer = setTimeout(() => (t.hidden = true), 2500);
}

async function post(path, body) {
  try {
    // a server bound beyond loopback hands out the view's URL with its control token
    const headers = { 'Content-Type': 'application/json' };
    if (params.get('token')) headers.Authorization = `Bearer ${params.get('token')}`;
    const r = await fetch(path, { method: 'POST', headers, body: JSON.stringify(body) });
    const j = await r.json();
    if (!r.ok) toast(j.error || r.statusText, true);
    else if (j.message) toast(j.message);
    return j;
  } catch (e) {
    toast(String(e), true);
    return null;
  }
}

// ---- scene -----------------------------------------------------------------
function onScene(msg) {
  const s = msg.scene;
  hilsim.scene = s;
  readonly = !!msg.readonly;
  $('scenario').textContent = `${s.scenario} · ${s.vehicles.length} vehicle(s) · ${s.sync}`;
  sun = applyLighting(s.lighting, scene3, renderer);
  sunDir = sun.position.clone().normalize();
  objects = buildWorld(s, scene3);
  applyQuality();  // shadows and texture filtering of what was just built
  fleet = new Fleet(s, scene3, { lod: params.get('lod') !== 'off' });
  hilsim.fleet = fleet.counts;
  const trailLimit = s.vehicles.length <= 20 ? 1500 : 0;
  s.vehicles.forEach((v, i) => {
    if (!trailLimit) return;
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(trailLimit * 3), 3));
    geo.setDrawRange(0, 0);
    const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: vehicleColor(i) }));
    line.frustumCulled = false;
    scene3.add(line);
    trails.push({ line, n: 0, max: trailLimit, last: null });
  });
  // vehicle list
  const tbody = $('vehicles').querySelector('tbody');
  tbody.innerHTML = '';
  s.vehicles.forEach((v, i) => {
    const tr = document.createElement('tr');
    tr.dataset.index = i;
    tr.innerHTML = `<td><span class="swatch" style="background:#${vehicleColor(i).getHexString()}"></span></td>` +
      `<td>${v.name}</td><td>${v.sysid}</td><td class="armed-cell">–</td><td class="mode">–</td><td class="link">–</td>` +
      `<td class="bat">–</td><td class="gps">–</td><td class="rtf">–</td>`;
    tr.addEventListener('click', () => select(i));
    tbody.appendChild(tr);
  });
  // camera feeds
  const feeds = $('feeds');
  feeds.innerHTML = '';
  s.vehicles.forEach((v, i) =>
    v.cameras.forEach((c, k) => {
      const fig = document.createElement('figure');
      fig.innerHTML = `<img id="feed-${i}-${k}" alt="${v.name}/${c.name}"><figcaption>${v.name} · ${c.name} · ${c.width}×${c.height} @ ${c.rate_hz} Hz</figcaption>`;
      feeds.appendChild(fig);
    }));
  feeds.hidden = !feeds.children.length;
  // drivable objects
  const sel = $('drive-object');
  sel.innerHTML = '';
  for (const o of s.objects.filter((o) => o.driven)) sel.add(new Option(o.name, o.index));
  $('drive-section').hidden = !sel.options.length;
  if (readonly) {
    document.querySelectorAll('.controls button, .sim-controls button, .sim-controls input, #drive-object').forEach((b) => (b.disabled = true));
    $('readonly-note').hidden = false;
  }
  select(Math.min(selected, s.vehicles.length - 1));
  hilsim.ready = true;
}

function select(i) {
  selected = i;
  document.querySelectorAll('#vehicles tbody tr').forEach((tr) => tr.classList.toggle('selected', Number(tr.dataset.index) === i));
  const v = hilsim.scene && hilsim.scene.vehicles[i];
  $('fault-target').textContent = v ? '· ' + v.name : '';
  $('plot-vehicle').textContent = v ? '· ' + v.name : '';
  plotData.forEach((a) => (a.length = 0));
}

// ---- plots -----------------------------------------------------------------
const plotData = [[], [], [], []];  // wall s, L_sim us, T_sns us, RTF
const axis = (scale, side) => ({ scale, side, size: 52, stroke: '#9aa0a6', grid: { stroke: '#333', show: side !== 1 } });
const plotOpts = (title, series, axes, height) => ({
  width: 320, height, title, legend: { show: true },
  scales: { x: { time: false } },
  axes: [{ stroke: '#9aa0a6', grid: { stroke: '#333' } }, ...axes],
  series: [{ label: 'wall s' }, ...series],
});
// L_sim (tens of µs) and T_sns (the sensor period, ms) on their own axes
const plotLsim = new uPlot(plotOpts('L_sim (µs, left) · T_sns (ms, right)', [
  { label: 'L_sim µs', stroke: '#4fc3f7', width: 1, scale: 'us' }, { label: 'T_sns ms', stroke: '#ffb74d', width: 1, scale: 'ms' }],
  [axis('us', 3), axis('ms', 1)], 160), [[], [], []], $('plot-lsim'));
const plotRtf = new uPlot(plotOpts('real-time factor', [{ label: 'RTF', stroke: '#66bb6a', width: 1.5 }], [axis('y', 3)], 110), [[], []], $('plot-rtf'));
let lastPlot = 0, lastTable = -1;

// ---- state -----------------------------------------------------------------
function onState(st) {
  const prev = hilsim.state;
  hilsim.state = st;
  $('clock').textContent = `sim ${st.sim_s.toFixed(1)} s · wall ${st.wall_s.toFixed(1)} s${st.paused ? ' · PAUSED' : ''}`;
  $('pause').textContent = st.paused ? 'resume' : 'pause';
  if (document.activeElement !== $('speed')) $('speed').value = st.speed;
  // the table is text: 4 Hz is plenty, and a 100-row table redrawn at 30 Hz costs frames
  const rows = st.wall_s - lastTable >= 0.25 ? document.querySelectorAll('#vehicles tbody tr') : [];
  if (rows.length) lastTable = st.wall_s;
  st.vehicles.forEach((v, i) => {
    const tr = rows[i];
    const t = v.telemetry;
    const faults = v.faults || {};  // present only while a fault is active
    const armed = t ? t.armed : v.actuators_armed;
    if (tr) {
    const cell = tr.querySelector('.armed-cell');
    cell.textContent = armed ? 'ARMED' : 'disarmed';
    cell.className = 'armed-cell ' + (armed ? 'armed' : 'disarmed');
    tr.querySelector('.mode').textContent = t ? t.mode : '–';
    tr.querySelector('.link').textContent = v.link + (faults.link_cut ? ' (cut)' : '');
    tr.querySelector('.bat').textContent = t && t.battery_pct >= 0 ? t.battery_pct + '%' : '–';
    tr.querySelector('.gps').textContent = faults.gps_lost ? 'LOST' : t && t.gps_fix >= 0 ? `${t.gps_fix}D/${t.satellites}` : '–';
    tr.querySelector('.rtf').textContent = v.rtf.toFixed(2);
    }
    // collisions: a marker where it happened
    if (impactsSeen[i] !== undefined && v.impacts > impactsSeen[i]) {
      const m = new THREE.Mesh(new THREE.SphereGeometry(0.35, 12, 8), new THREE.MeshBasicMaterial({ color: 0xff1744, transparent: true, opacity: 0.8 }));
      m.position.set(...v.p);
      scene3.add(m);
      markers.push({ m, born: performance.now() });
      timeline.push({ sim_s: v.sim_s, kind: 'impact', text: `${v.name}: collision` });
    }
    impactsSeen[i] = v.impacts;
    // trails
    const tr3 = trails[i];
    if (tr3 && (!tr3.last || Math.hypot(v.p[0] - tr3.last[0], v.p[1] - tr3.last[1], v.p[2] - tr3.last[2]) > 0.05)) {
      const pos = tr3.line.geometry.attributes.position;
      if (tr3.n === tr3.max) {
        pos.array.copyWithin(0, 3);
        tr3.n--;
      }
      pos.setXYZ(tr3.n++, v.p[0], v.p[1], v.p[2]);
      pos.needsUpdate = true;
      tr3.line.geometry.setDrawRange(0, tr3.n);
      tr3.last = v.p;
    }
  });
  for (const o of st.objects) {
    const g = objects.get(o.index);
    if (g) {
      g.position.set(...o.p);
      g.quaternion.copy(quatOf(o.q));
    }
  }
  const list = $('texts');
  for (const t of st.texts) {
    if (textSeen.has(t.seq)) continue;
    textSeen.add(t.seq);
    const v = hilsim.scene.vehicles.find((x) => x.sysid === t.sysid);
    const li = document.createElement('li');
    li.className = 'sev-' + t.severity;
    li.textContent = `${t.wall_s.toFixed(1)} ${v ? v.name : t.sysid}: ${t.text}`;
    list.prepend(li);
    while (list.children.length > 100) list.lastChild.remove();
    timeline.push({ sim_s: st.sim_s, kind: t.severity <= 4 ? 'warn' : 'info', text: t.text });
  }
  // plots of the selected vehicle, at most 10 Hz
  const v = st.vehicles[selected];
  if (v && st.wall_s - lastPlot >= 0.1) {
    lastPlot = st.wall_s;
    plotData[0].push(st.wall_s);
    plotData[1].push(v.l_sim_us);
    plotData[2].push(v.t_sns_us === null ? null : v.t_sns_us / 1000);
    plotData[3].push(v.rtf);
    while (plotData[0].length > 600) plotData.forEach((a) => a.shift());
    plotLsim.setData([plotData[0], plotData[1], plotData[2]]);
    plotRtf.setData([plotData[0], plotData[3]]);
  }
  drawTimeline(st);
  if (!prev) frameCamera();
}

function drawTimeline(st) {
  const c = $('timeline-canvas');
  const w = (c.width = c.clientWidth), h = c.height;
  const g = c.getContext('2d');
  g.clearRect(0, 0, w, h);
  const end = Math.max(st.sim_s, 1);
  g.fillStyle = '#3a4048';
  g.fillRect(0, h / 2 - 2, w, 4);
  g.fillStyle = '#4fc3f7';
  g.fillRect(0, h / 2 - 2, w * (st.sim_s / end), 4);
  for (const e of timeline) {
    g.fillStyle = e.kind === 'impact' ? '#ff1744' : e.kind === 'warn' ? '#ffb74d' : e.kind === 'fault' ? '#b388ff' : '#9aa0a6';
    g.fillRect(Math.round((w - 2) * (e.sim_s / end)), 3, 2, h - 6);
  }
  g.fillStyle = '#e8eaed';
  g.font = '11px system-ui';
  g.fillText(`0 … ${st.sim_s.toFixed(1)} s sim · ${timeline.length} events`, 6, 11);
}

// ---- camera feeds (binary messages: [u8 vehicle][u8 camera][JPEG]) --------
const feedUrls = new Map();
function onFrame(buf) {
  const b = new Uint8Array(buf);
  const img = $(`feed-${b[0]}-${b[1]}`);
  if (!img) return;
  const url = URL.createObjectURL(new Blob([b.subarray(2)], { type: 'image/jpeg' }));
  const key = `${b[0]}-${b[1]}`;
  if (feedUrls.has(key)) URL.revokeObjectURL(feedUrls.get(key));
  feedUrls.set(key, url);
  img.src = url;
}

// ---- camera modes ------------------------------------------------------------
function vehiclePose(i) {
  const v = hilsim.state && hilsim.state.vehicles[i];
  if (!v) return null;
  return { p: new THREE.Vector3(...v.p), q: quatOf(v.q) };
}
function frameCamera() {
  const pose = vehiclePose(selected);
  if (!pose) return;
  controls.target.copy(pose.p);
  camera.position.copy(pose.p).add(new THREE.Vector3(-14, -18, 10));
}
$('camera-mode').addEventListener('change', (e) => {
  mode = e.target.value;
  controls.enabled = mode === 'orbit';
  if (mode === 'orbit') frameCamera();
});
function placeCamera() {
  const pose = vehiclePose(selected);
  if (mode === 'top') {
    const c = params.get('center');
    const [x, y] = c ? c.split(',').map(Number) : pose ? [pose.p.x, pose.p.y] : [0, 0];
    const height = Number(params.get('height') || 30);
    camera.position.set(x, y, height);
    camera.up.set(0, 1, 0);  // north up on screen
    camera.lookAt(x, y, 0);
    camera.up.set(0, 0, 1);
    return;
  }
  if (!pose) return;
  if (mode === 'follow') {
    const back = new THREE.Vector3(-8, 0, 0).applyQuaternion(pose.q);
    back.z = 0;
    if (back.lengthSq() < 1e-6) back.set(-8, 0, 0);
    back.setLength(8);
    const want = pose.p.clone().add(back).add(new THREE.Vector3(0, 0, 3.5));
    camera.position.lerp(want, 0.15);
    camera.lookAt(pose.p);
  } else if (mode === 'fpv') {
    const v = hilsim.scene.vehicles[selected];
    const cam = v.cameras[0];
    // the vehicle camera: its mount on the body, looking along its optical axis
    const axis = cam ? new THREE.Vector3(...cam.axis_flu) : new THREE.Vector3(1, 0, 0);
    const mount = cam ? new THREE.Vector3(...cam.pos_flu) : new THREE.Vector3();
    let dir;
    if (cam && cam.stabilized) {
      // stabilized: axis in the horizontal frame turned with the vehicle's heading
      const fwd = new THREE.Vector3(1, 0, 0).applyQuaternion(pose.q);
      const yaw = Math.atan2(fwd.y, fwd.x);
      dir = axis.clone().applyAxisAngle(new THREE.Vector3(0, 0, 1), yaw);
    } else {
      dir = axis.clone().applyQuaternion(pose.q);
    }
    camera.position.copy(pose.p).add(mount.applyQuaternion(pose.q));
    const up = Math.abs(dir.z) > 0.9 ? new THREE.Vector3(1, 0, 0).applyQuaternion(pose.q) : new THREE.Vector3(0, 0, 1);
    camera.up.copy(up);
    camera.lookAt(camera.position.clone().add(dir));
    camera.up.set(0, 0, 1);
  }
}

// ---- controls ----------------------------------------------------------------
$('pause').addEventListener('click', () => post('/api/sim', { action: hilsim.state && hilsim.state.paused ? 'resume' : 'pause' }));
$('step').addEventListener('click', () => post('/api/sim', { action: 'step', seconds: 0.1 }));
$('speed').addEventListener('change', (e) => post('/api/sim', { action: 'speed', value: Number(e.target.value) }));
document.querySelectorAll('[data-fault]').forEach((b) =>
  b.addEventListener('click', () => {
    const fault = b.dataset.fault;
    const body = { vehicle: selected, fault };
    if (fault === 'motor_failure') body.motor = 1;
    if (fault === 'wind_gust') Object.assign(body, { speed_m_s: 8, direction_deg: 90, duration_s: 3 });
    if (fault === 'sensor_noise') body.scale = 10;
    if (fault === 'link_cut') body.seconds = 3;
    if (hilsim.state) timeline.push({ sim_s: hilsim.state.sim_s, kind: 'fault', text: fault });
    post('/api/fault', body);
  }));

// WASD + QE (and Z/C to turn) drive the chosen object, as the paper's user-driven objects
const keys = new Set();
const DRIVE_KEYS = new Set(['w', 'a', 's', 'd', 'q', 'e', 'z', 'c']);
function driveCommand() {
  const k = (c) => (keys.has(c) ? 1 : 0);
  const speed = 3, climb = 1;
  return {
    object: Number($('drive-object').value),
    v_north: speed * (k('w') - k('s')), v_east: speed * (k('d') - k('a')), v_up: climb * (k('e') - k('q')),
    yaw_rate_deg_s: 45 * (k('c') - k('z')),
  };
}
let driveTimer = null;
window.addEventListener('keydown', (e) => {
  if (readonly || e.target.tagName === 'INPUT' || !$('drive-object').options.length) return;
  const key = e.key.toLowerCase();
  if (!DRIVE_KEYS.has(key)) return;
  keys.add(key);
  if (!driveTimer) {
    post('/api/drive', driveCommand());
    driveTimer = setInterval(() => post('/api/drive', driveCommand()), 200);
  }
});
window.addEventListener('keyup', (e) => {
  keys.delete(e.key.toLowerCase());
  if (!keys.size && driveTimer) {
    clearInterval(driveTimer);
    driveTimer = null;
    post('/api/drive', driveCommand());
  }
});

// ---- connection ----------------------------------------------------------------
function connect() {
  const ws = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
  ws.binaryType = 'arraybuffer';
  ws.onopen = () => { $('conn').textContent = 'live'; $('conn').className = 'good'; };
  ws.onclose = () => {
    $('conn').textContent = 'offline';
    $('conn').className = 'bad';
    setTimeout(connect, 1000);
  };
  ws.onmessage = (e) => {
    if (typeof e.data !== 'string') return onFrame(e.data);
    const msg = JSON.parse(e.data);
    if (msg.type === 'scene') { if (!hilsim.scene) onScene(msg); }
    else if (msg.objects) onState(msg);
  };
}
connect();

// ---- draw loop ---------------------------------------------------------------
let lastT = performance.now();
function frame(t) {
  const dt = Math.min(0.1, (t - lastT) / 1000);
  lastT = t;
  if (fleet && hilsim.state) fleet.update(hilsim.state.vehicles, dt, camera, renderer.domElement.height);
  for (let i = markers.length - 1; i >= 0; --i) {
    const age = (t - markers[i].born) / 1000;
    markers[i].m.material.opacity = Math.max(0, 0.8 - age / 10);
    if (age > 10) { scene3.remove(markers[i].m); markers.splice(i, 1); }
  }
  if (sun && hilsim.state) {
    const p = vehiclePose(selected);
    if (p) {
      // the shadow camera follows the selected vehicle
      sun.target.position.copy(p.p);
      sun.position.copy(p.p).addScaledVector(sunDir, 80);
    }
  }
  if (mode === 'orbit') controls.update();
  else placeCamera();
  renderer.render(scene3, camera);
  hilsim.frames++;
  adapt(t);
  requestAnimationFrame(frame);
}

// every 2 s: the frame rate drawn, and (auto) one step down below 20 frames/s, up above 45
let windowStart = null, windowFrames = 0, fastWindows = 0;
function adapt(t) {
  if (windowStart === null) { windowStart = t; windowFrames = 0; return; }
  ++windowFrames;
  if (t - windowStart < 2000) return;
  quality.fps = Math.round((1000 * windowFrames) / (t - windowStart) * 10) / 10;
  windowStart = t;
  windowFrames = 0;
  if (asked !== 'auto' || !hilsim.scene) return;
  const i = LEVELS.indexOf(level);
  fastWindows = quality.fps > 45 ? fastWindows + 1 : 0;
  if (quality.fps < 20 && i > 0) {
    level = LEVELS[i - 1];
  } else if (fastWindows >= 2 && i < LEVELS.length - 1) {
    level = LEVELS[i + 1];
    fastWindows = 0;
  } else {
    return;
  }
  quality.changes++;
  applyQuality();
}
requestAnimationFrame(frame);
window.addEventListener('error', (e) => hilsim.errors.push(String(e.message)));
