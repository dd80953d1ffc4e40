// Vehicles as instanced meshes: every vehicle of one model shares one
// InstancedMesh per part (body, arms, rotor discs, blades), so a hundred
// vehicles are a few draw calls. Parts come from the vehicle's collision
// shape (body FLU, MuJoCo sizes); the blades spin with the motor commands.
//
// Level of detail: a vehicle that covers only a few pixels is drawn as its
// body and flat rotor discs, merged into one mesh (36 triangles and one
// instance for a quad instead of ~340 triangles in 13 instanced parts). A
// software WebGL (SwiftShader, llvmpipe: a server without a GPU) pays for
// every instance and every vertex; 100 vehicles at the default view drew
// 14 frames/s at quality low before, 27 after.
import * as THREE from 'three';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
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

// below this radius on screen (drawing-buffer pixels) a vehicle is drawn simple;
// back to detailed above FAR_PX * 1.25 (no flicker at the boundary)
export const FAR_PX = 10;

export class Fleet {
  constructor(sceneDesc, root, { lod = true } = {}) {
    this.vehicles = sceneDesc.vehicles;
    this.lod = lod;
    this.models = [];  // {members, radius, levels: [detailed parts, simple parts]}
    this.spin = this.vehicles.map(() => new Float64Array(16));
    this.far = this.vehicles.map(() => false);
    this.colors = this.vehicles.map((v, i) => vehicleColor(i));
    this.counts = { detailed: 0, simple: 0 };  // vehicles drawn at each level in the last frame
    const byModel = new Map();
    this.vehicles.forEach((v, i) => {
      const key = v.model + '|' + JSON.stringify(v.shape);
      if (!byModel.has(key)) byModel.set(key, { shape: v.shape.length ? v.shape : FALLBACK_SHAPE, members: [] });
      byModel.get(key).members.push(i);
    });
    const dark = new THREE.MeshLambertMaterial({ color: 0x30343a });
    const disc = new THREE.MeshLambertMaterial({ color: 0xdadde2, transparent: true, opacity: 0.28, depthWrite: false });
    const blade = new THREE.MeshLambertMaterial({ color: 0x15171a });
    // the simple model's colours: the vehicle's (instance colour) times the vertex colour
    const farMat = new THREE.MeshLambertMaterial({ color: 0xffffff, emissive: 0x222222, vertexColors: true, side: THREE.DoubleSide });
    const bodyMat = () => new THREE.MeshLambertMaterial({ color: 0xffffff, emissive: 0x222222 });
    const coarse = this.vehicles.length > 20;
    const instanced = (geo, mat, n, shadow) => {
      const mesh = new THREE.InstancedMesh(geo, mat, n);
      mesh.castShadow = shadow;
      mesh.frustumCulled = false;
      mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      root.add(mesh);
      return mesh;
    };
    const colored = (mesh, members) => {
      members.forEach((v, k) => mesh.setColorAt(k, this.colors[v]));
      return mesh;
    };
    for (const { shape, members } of byModel.values()) {
      const n = members.length;
      const detailed = [], simpleParts = [];
      const baked = (geo, local, shade) => {
        const g = geo.applyMatrix4(local);
        const c = new Float32Array(g.attributes.position.count * 3).fill(shade);
        g.setAttribute('color', new THREE.BufferAttribute(c, 3));
        return g;
      };
      let radius = 0.1;
      for (const p of shape) {
        const local = new THREE.Matrix4().compose(new THREE.Vector3(...p.pos), quatOf(p.quat), new THREE.Vector3(1, 1, 1));
        radius = Math.max(radius, Math.hypot(...p.pos) + Math.max(...p.size));
        const isBody = p.label === 'body';
        const mat = isBody ? bodyMat() : p.rotor >= 0 ? disc : dark;
        const mesh = instanced(partGeometry(p, coarse), mat, n, p.rotor < 0);
        detailed.push({ mesh: isBody ? colored(mesh, members) : mesh, local, rotor: -1, body: isBody });
        if (p.rotor >= 0) {
          // a blade across the disc, spinning about the disc's axis
          const r = p.size[0];
          const bgeo = new THREE.BoxGeometry(2 * r * 0.95, r * 0.12, 0.008);
          detailed.push({ mesh: instanced(bgeo, blade, n, false), local, rotor: p.rotor, blade: true });
          // far away: a flat disc, darker than the body (the rotor count still shows)
          simpleParts.push(baked(new THREE.CircleGeometry(r, 6), local, 0.45));
        } else if (isBody) {
          simpleParts.push(baked(new THREE.BoxGeometry(2 * p.size[0], 2 * p.size[1], 2 * p.size[2]), local, 1));
        }
      }
      const simple = [];
      if (simpleParts.length) {
        const mesh = colored(instanced(mergeGeometries(simpleParts), farMat, n, true), members);
        simple.push({ mesh, local: new THREE.Matrix4(), rotor: -1, body: true });
      }
      // a model without a body or rotors has no simple form: always detailed
      this.models.push({ members, radius, levels: [detailed, simple], simple: simple.length > 0 });
    }
    this.poses = this.vehicles.map(() => new THREE.Matrix4());
    this._m = new THREE.Matrix4();
    this._r = new THREE.Matrix4();
    this._p = new THREE.Vector3();
    this._q = new THREE.Quaternion();
    this._one = new THREE.Vector3(1, 1, 1);
    this._lists = [[], []];
  }

  // state.vehicles in scene order; dt: wall seconds since the last call; the
  // camera and the drawing buffer's height choose each vehicle's level of detail
  update(vehicles, dt, camera, heightPx) {
    vehicles.forEach((s, i) => {
      this._p.set(s.p[0], s.p[1], s.p[2]);
      this._q.set(s.q[1], s.q[2], s.q[3], s.q[0]);
      this.poses[i].compose(this._p, this._q, this._one);
      const spin = this.spin[i];
      for (let k = 0; k < spin.length; ++k) {
        const cmd = s.motors && k < s.motors.length ? s.motors[k] : 0;
        // visible spin: up to ~6 turns per second shown (faster aliases anyway); direction alternates
        spin[k] += (k % 2 ? -1 : 1) * cmd * 40 * dt;
      }
    });
    // pixels per metre at unit distance
    const focal = camera && heightPx ? heightPx / (2 * Math.tan((camera.fov * Math.PI) / 360)) : 0;
    this.counts.detailed = this.counts.simple = 0;
    for (const model of this.models) {
      const lists = this._lists;
      lists[0].length = lists[1].length = 0;
      for (const v of model.members) {
        if (this.lod && model.simple && focal > 0 && v < vehicles.length) {
          const e = this.poses[v].elements;
          const d = Math.max(0.01, camera.position.distanceTo(this._p.set(e[12], e[13], e[14])));
          const px = (model.radius * focal) / d;
          this.far[v] = this.far[v] ? px < FAR_PX * 1.25 : px < FAR_PX;
        } else {
          this.far[v] = false;
        }
        lists[this.far[v] ? 1 : 0].push(v);
      }
      this.counts.detailed += lists[0].length;
      this.counts.simple += lists[1].length;
      model.levels.forEach((parts, level) => {
        const list = lists[level];
        for (const part of parts) {
          const mesh = part.mesh;
          for (let k = 0; k < list.length; ++k) {
            const v = list[k];
            this._m.multiplyMatrices(this.poses[v], part.local);
            if (part.blade) {
              this._r.makeRotationZ(this.spin[v][part.rotor] || 0);
              this._m.multiply(this._r);
            }
            mesh.setMatrixAt(k, this._m);
            if (part.body) mesh.setColorAt(k, this.colors[v]);
          }
          mesh.count = list.length;
          mesh.visible = list.length > 0;
          mesh.instanceMatrix.needsUpdate = true;
          if (part.body && mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
        }
      });
    }
  }
}
