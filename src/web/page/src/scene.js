// Builds the three.js scene from the server's scene description
// (docs/web.md): world geoms as MuJoCo sizes them, textures, height fields,
// meshes, and the lighting preset. Everything is in the world file's ENU
// frame with z up, so nothing is converted here.
import * as THREE from 'three';

// the lighting presets of render/lighting.h, as a viewer approximates them
const LIGHTING = {
  'as-is': { sky: 0x9ec3e6, sun: 1.6, sunColor: 0xffffff, sunDir: [-0.3, -0.2, 1], ambient: 0.9 },
  noon: { sky: 0x8fbbe8, sun: 2.0, sunColor: 0xffffff, sunDir: [-0.2, -0.1, 1], ambient: 0.9 },
  morning: { sky: 0xc9d6e8, sun: 1.5, sunColor: 0xffe2b8, sunDir: [1, 0.3, 0.35], ambient: 0.7 },
  dusk: { sky: 0xd98a5a, sun: 0.9, sunColor: 0xff9a55, sunDir: [-1, 0.2, 0.15], ambient: 0.45 },
  overcast: { sky: 0xb4b9bf, sun: 0.4, sunColor: 0xffffff, sunDir: [0, 0, 1], ambient: 1.4 },
  fog: { sky: 0xbfc4c8, sun: 0.5, sunColor: 0xffffff, sunDir: [0, 0, 1], ambient: 1.3, fog: [5, 70] },
  night: { sky: 0x0b1020, sun: 0.15, sunColor: 0x8aa0ff, sunDir: [0.2, 0.4, 1], ambient: 0.25 },
};

export function quatOf(q) {
  return new THREE.Quaternion(q[1], q[2], q[3], q[0]);
}

function geometryOf(g, scene) {
  const [a, b, c] = g.size;
  switch (g.type) {
    case 'plane': {
      const w = a > 0 ? 2 * a : 2000, h = b > 0 ? 2 * b : 2000;
      return new THREE.PlaneGeometry(w, h);
    }
    case 'box': return new THREE.BoxGeometry(2 * a, 2 * b, 2 * c);
    case 'sphere': return new THREE.SphereGeometry(a, 24, 16);
    case 'ellipsoid': return new THREE.SphereGeometry(1, 24, 16).scale(a, b, c);
    case 'cylinder': return new THREE.CylinderGeometry(a, a, 2 * b, 24).rotateX(Math.PI / 2);
    case 'capsule': return new THREE.CapsuleGeometry(a, 2 * b, 6, 16).rotateX(Math.PI / 2);
    case 'mesh': {
      const m = scene.meshes[g.mesh];
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
      geo.setIndex(m.faces);
      geo.computeVertexNormals();
      return geo;
    }
    case 'hfield': {
      const h = scene.hfields[g.hfield];
      const [rx, ry, elev] = h.size;
      const geo = new THREE.PlaneGeometry(2 * rx, 2 * ry, h.ncol - 1, h.nrow - 1);
      const pos = geo.attributes.position;
      // PlaneGeometry's rows run from +y down; MuJoCo's from -y up
      for (let r = 0; r < h.nrow; ++r)
        for (let col = 0; col < h.ncol; ++col)
          pos.setZ(r * h.ncol + col, h.heights[(h.nrow - 1 - r) * h.ncol + col] * elev);
      geo.computeVertexNormals();
      return geo;
    }
    default: return new THREE.BoxGeometry(2 * a, 2 * b, 2 * c);
  }
}

export function buildWorld(scene, root) {
  const textures = (scene.textures || []).map((t) => {
    const tex = new THREE.TextureLoader().load(t.url);
    tex.wrapS = tex.wrapT = THREE.RepeatWrapping;
    tex.colorSpace = THREE.SRGBColorSpace;
    tex.anisotropy = 4;
    return tex;
  });
  const objects = new Map();  // object index -> Group posed from the state
  for (const g of scene.geoms) {
    const geo = geometryOf(g, scene);
    const mat = new THREE.MeshLambertMaterial({ color: new THREE.Color(g.rgba[0], g.rgba[1], g.rgba[2]) });
    if (g.rgba[3] < 1) { mat.transparent = true; mat.opacity = g.rgba[3]; }
    if (g.texture !== undefined && textures[g.texture]) {
      const tex = textures[g.texture].clone();
      const [rx, ry] = g.texrepeat;
      // uniform: repeats per metre; otherwise per geom
      if (g.texuniform) tex.repeat.set(rx * 2 * g.size[0], ry * 2 * g.size[1]);
      else tex.repeat.set(rx, ry);
      tex.needsUpdate = true;
      mat.map = tex;
      if (g.rgba[0] === 0.5 && g.rgba[1] === 0.5 && g.rgba[2] === 0.5) mat.color.set(0xffffff);
    }
    const mesh = new THREE.Mesh(geo, mat);
    mesh.name = g.name;
    mesh.receiveShadow = true;
    mesh.castShadow = g.type !== 'plane' && g.type !== 'hfield';
    mesh.position.set(g.pos[0], g.pos[1], g.pos[2]);
    mesh.quaternion.copy(quatOf(g.quat));
    if (g.type === 'plane') mesh.renderOrder = g.pos[2] > 0 ? 1 : 0;  // pads above the floor
    if (g.object !== undefined) {
      if (!objects.has(g.object)) {
        const group = new THREE.Group();
        group.name = 'object:' + g.object;
        root.add(group);
        objects.set(g.object, group);
      }
      objects.get(g.object).add(mesh);
    } else {
      root.add(mesh);
    }
  }
  return objects;
}

export function applyLighting(name, scene3, renderer) {
  const L = LIGHTING[name] || LIGHTING['as-is'];
  scene3.background = new THREE.Color(L.sky);
  scene3.fog = L.fog ? new THREE.Fog(L.sky, L.fog[0], L.fog[1]) : null;
  const hemi = new THREE.HemisphereLight(L.sky, 0x404030, L.ambient);
  scene3.add(hemi);
  const sun = new THREE.DirectionalLight(L.sunColor, L.sun);
  const d = new THREE.Vector3(...L.sunDir).normalize();
  sun.position.copy(d.multiplyScalar(80));
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  const s = sun.shadow.camera;
  s.left = -60; s.right = 60; s.top = 60; s.bottom = -60; s.near = 1; s.far = 250;
  scene3.add(sun);
  scene3.add(sun.target);
  renderer.shadowMap.enabled = true;
  return sun;
}
