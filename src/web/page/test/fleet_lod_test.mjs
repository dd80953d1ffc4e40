// The fleet's level of detail (src/vehicles.js), in node with three.js and no
// WebGL: which vehicles are drawn detailed or simple as the camera moves, the
// hysteresis at the boundary, and that each drawn slot carries its own
// vehicle's pose and colour. Run by ctest (web.fleet_level_of_detail).
import assert from 'node:assert/strict';
import * as THREE from 'three';
import { Fleet, FAR_PX, vehicleColor } from '../src/vehicles.js';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
// an x500-like quad: body and four rotors on arms (the shape the server sends)
const shape = [{ type: 'box', size: [0.12, 0.12, 0.04], pos: [0, 0, 0], quat: [1, 0, 0, 0], rotor: -1, label: 'body' }];
for (let k = 0; k < 4; ++k) {
  const a = Math.PI / 4 + (k * Math.PI) / 2;
  const p = [0.25 * Math.cos(a), 0.25 * Math.sin(a), 0.03];
  shape.push({ type: 'capsule', size: [0.01, 0.12], pos: [p[0] / 2, p[1] / 2, 0], quat: [1, 0, 0, 0], rotor: -1, label: 'arm' });
  shape.push({ type: 'cylinder', size: [0.12, 0.005], pos: p, quat: [1, 0, 0, 0], rotor: k, label: 'rotor' });
}
const n = 3;
const scene = { vehicles: Array.from({ length: n }, (_, i) => ({ name: 'v' + i, model: 'x500', shape })) };
const root = new THREE.Group();
const fleet = new Fleet(scene, root);
// vehicles 10 m apart along x, hovering
const states = (x0) => Array.from({ length: n }, (_, i) => ({ p: [x0 + 10 * i, 0, 2], q: [1, 0, 0, 0], motors: [0.5, 0.5, 0.5, 0.5] }));
const camera = new THREE.PerspectiveCamera(50, 16 / 9, 0.1, 1000);
camera.position.set(-5, 0, 2);
const H = 720;
const focal = H / (2 * Math.tan((50 * Math.PI) / 360));
const radius = fleet.models[0].radius;
// the distance at which a vehicle covers FAR_PX pixels of radius
const farAt = (radius * focal) / FAR_PX;

// all close: all detailed
fleet.update(states(0), 0.02, camera, H);
assert.deepEqual(fleet.counts, { detailed: 3, simple: 0 }, 'close vehicles are drawn detailed');
// move the fleet so that only the first is nearer than the switch distance
const x0 = farAt - 10 - 5 - 1;  // vehicle 0 at farAt - 11 m, vehicle 1 at farAt - 1 m... from the camera at x = -5
fleet.update(states(x0), 0.02, camera, H);
const d = [0, 1, 2].map((i) => x0 + 10 * i + 5);
const expectFar = d.map((di) => (radius * focal) / di < FAR_PX);
assert.equal(fleet.counts.simple, expectFar.filter(Boolean).length, `simple count at distances ${d.map((x) => x.toFixed(1))}`);
assert.ok(fleet.counts.simple >= 1 && fleet.counts.detailed >= 1, 'a mixed fleet draws both levels');
// the simple mesh's slot 0 holds the first far vehicle: its pose and its colour
const far = [0, 1, 2].filter((i) => expectFar[i]);
const simpleMesh = fleet.models[0].levels[1][0].mesh;
assert.equal(simpleMesh.count, far.length);
const m = new THREE.Matrix4(), c = new THREE.Color();
// colours are stored as float32
const same = (a, b) => Math.abs(a.r - b.r) + Math.abs(a.g - b.g) + Math.abs(a.b - b.b) < 1e-5;
simpleMesh.getMatrixAt(0, m);
assert.ok(Math.abs(m.elements[12] - (x0 + 10 * far[0])) < 1e-6, 'slot 0 is the first far vehicle');
simpleMesh.getColorAt(0, c);
assert.ok(same(c, vehicleColor(far[0])), 'and carries its colour');
// detailed parts hold the near ones only
const bodyMesh = fleet.models[0].levels[0][0].mesh;
assert.equal(bodyMesh.count, 3 - far.length);
bodyMesh.getColorAt(0, c);
assert.ok(same(c, vehicleColor(0)), 'the near vehicle keeps its colour in the detailed body');
// hysteresis: a far vehicle comes back only when clearly bigger than the threshold
const atEdge = (radius * focal) / (FAR_PX * 1.1) - 5;  // vehicle 0 at 1.1x the threshold's pixel size
fleet.update(states(farAt * 2), 0.02, camera, H);  // all far
assert.equal(fleet.counts.simple, 3);
fleet.update(states(atEdge), 0.02, camera, H);
assert.ok(fleet.far[0], 'between FAR_PX and 1.25 FAR_PX a far vehicle stays simple');
fleet.update(states((radius * focal) / (FAR_PX * 1.3) - 5), 0.02, camera, H);
assert.ok(!fleet.far[0], 'above 1.25 FAR_PX it is detailed again');
// the simple model is far cheaper: one mesh, a tenth of the triangles
const tris = (g) => (g.index ? g.index.count : g.attributes.position.count) / 3;
const detailedTris = fleet.models[0].levels[0].reduce((s, p) => s + tris(p.mesh.geometry), 0);
const simpleTris = fleet.models[0].levels[1].reduce((s, p) => s + tris(p.mesh.geometry), 0);
assert.equal(fleet.models[0].levels[1].length, 1, 'the simple model is one instanced mesh');
assert.ok(simpleTris * 5 < detailedTris, `simple ${simpleTris} triangles vs detailed ${detailedTris}`);
// off: always detailed
const all = new Fleet(scene, new THREE.Group(), { lod: false });
all.update(states(farAt * 3), 0.02, camera, H);
assert.deepEqual(all.counts, { detailed: 3, simple: 0 }, '?lod=off draws every vehicle detailed');
console.log(`ok: level of detail switches at ${FAR_PX} px (${farAt.toFixed(1)} m for this quad at ${H} px), ` +
  `simple ${simpleTris} vs detailed ${detailedTris} triangles`);
