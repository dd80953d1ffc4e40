// Vehicles as instanced meshes: every vehicle of one model shares one
// InstancedMesh per part (body, arms, rotor discs, blades), so a hundred
// vehicles are a few draw calls. Parts come from the vehicle's collision
// shape (body FLU, MuJoCo sizes); the blades spin with the motor commands.
import * as THREE from 'three';
import { quatOf } from './scene.js';

const PALETTE = [0xff2bd6, 0xffd400, 0x00e5ff, 0x7cff4f, 0xff7a1a, 0x9d7bff, 0xff4f6d, 0x2bffb0];
export function vehicleColor(i) {
  if (i < PALETTE.length) return new THREE.Color(PALETTE[i]);
  return new THREE.Color().setHSL((i * 0.618) % 1, 0.85, 0.55);
}

// coarse: fewer segments for big fleets (a software WebGL spends its time on their triangles)
function partGeometry(p, coarse) {
  const [a, b, c] = p.size;
  switch (p.type) {
    case 'sphere': return coarse ? new THREE.SphereGeometry(a, 8, 6) : new THREE.SphereGeometry(a, 16, 12);
    case 'cylinder': return new THREE.CylinderGeometry(a, a, 2 * b, coarse ? 10 : 24, 1, coarse).rotateX(Math.PI / 2);
    case 'capsule': return new THREE.CapsuleGeometry(a, 2 * b, coarse ? 1 : 4, coarse ? 5 : 8).rotateX(Math.PI / 2);
    default: return new THREE.BoxGeometry(2 * a, 2 * b, 2 * c);
  }
}

const FALLBACK_SHAPE = [{ type: 'box', size: [0.2, 0.2, 0.06], pos: [0, 0, 0], quat: [1, 0, 0, 0], rotor: -1, label: 'body' }];

export class Fleet {
  constructor(sceneDesc, root) {
    this.vehicles = sceneDesc.vehicles;
    this.parts = [];  // {mesh, local: Matrix4, members: [vehicle index], rotor, blade}
    this.spin = this.vehicles.map(() => new Float64Array(16));
    const byModel = new Map();
    this.vehicles.forEach((v, i) => {
      const key = v.model + '|' + JSON.stringify(v.shape);
      if (!byModel.has(key)) byModel.set(key, { shape: v.shape.length ? v.shape : FALLBACK_SHAPE, members: [] });
      byModel.get(key).members.push(i);
    });
    const dark = new THREE.MeshLambertMaterial({ color: 0x30343a });
    const disc = new THREE.MeshLambertMaterial({ color: 0xdadde2, transparent: true, opacity: 0.28, depthWrite: false });
    const blade = new THREE.MeshLambertMaterial({ color: 0x15171a });
    const coarse = this.vehicles.length > 20;
    for (const { shape, members } of byModel.values()) {
      for (const p of shape) {
        const local = new THREE.Matrix4().compose(new THREE.Vector3(...p.pos), quatOf(p.quat), new THREE.Vector3(1, 1, 1));
        const isBody = p.label === 'body';
        const mat = isBody ? new THREE.MeshLambertMaterial({ color: 0xffffff, emissive: 0x222222 }) : p.rotor >= 0 ? disc : dark;
        const mesh = new THREE.InstancedMesh(partGeometry(p, coarse), mat, members.length);
        mesh.castShadow = p.rotor < 0;
        mesh.frustumCulled = false;
        mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
        if (isBody) members.forEach((v, k) => mesh.setColorAt(k, vehicleColor(v)));
        root.add(mesh);
        this.parts.push({ mesh, local, members, rotor: -1 });
        if (p.rotor >= 0) {
          // a blade across the disc, spinning about the disc's axis
          const r = p.size[0];
          const bgeo = new THREE.BoxGeometry(2 * r * 0.95, r * 0.12, 0.008);
          const bmesh = new THREE.InstancedMesh(bgeo, blade, members.length);
          bmesh.frustumCulled = false;
          bmesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
          root.add(bmesh);
          this.parts.push({ mesh: bmesh, local, members, rotor: p.rotor, blade: true });
        }
      }
    }
    this.poses = this.vehicles.map(() => new THREE.Matrix4());
    this._m = new THREE.Matrix4();
    this._r = new THREE.Matrix4();
  }

  // state.vehicles in scene order; dt: wall seconds since the last call
  update(vehicles, dt) {
    vehicles.forEach((s, i) => {
      this.poses[i].compose(new THREE.Vector3(...s.p), quatOf(s.q), new THREE.Vector3(1, 1, 1));
      const spin = this.spin[i];
      for (let k = 0; k < spin.length; ++k) {
        const cmd = s.motors && k < s.motors.length ? s.motors[k] : 0;
        // visible spin: up to ~6 turns per second shown (faster aliases anyway); direction alternates
        spin[k] += (k % 2 ? -1 : 1) * cmd * 40 * dt;
      }
    });
    for (const part of this.parts) {
      part.members.forEach((v, k) => {
        this._m.multiplyMatrices(this.poses[v], part.local);
        if (part.blade) {
          this._r.makeRotationZ(this.spin[v][part.rotor] || 0);
          this._m.multiply(this._r);
        }
        part.mesh.setMatrixAt(k, this._m);
      });
      part.mesh.instanceMatrix.needsUpdate = true;
    }
  }
}
