// A glTF/GLB as the one mesh primshade renders: for a file written by `primshade export
// gltf` (scene extras `primshade`), its one mesh as it is, with κ, tangents, the up-axis
// matrix and render's framing sphere; for any other glTF, every mesh merged into the root
// space (SPEC §1: object space), normals computed where the file has none, no tangents
// (SPEC §1's fallback) and κ = 0 (the panel says so: export it with `primshade export
// gltf` to get κ), framed on the bounding sphere as render frames a still mesh.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { boundingSphere } from './camera.js';

export async function loadModel(source) {
  const loader = new GLTFLoader();
  const gltf = await new Promise((resolve, reject) => {
    if (source instanceof ArrayBuffer) loader.parse(source, '', resolve, reject);
    else loader.load(source, resolve, undefined, reject);
  });
  const root = gltf.scene;
  root.updateMatrixWorld(true);
  const info = root.userData && root.userData.primshade;
  const geometries = [];
  root.traverse((o) => {
    if (!o.isMesh || !o.geometry) return;
    let g = o.geometry.index ? o.geometry.clone() : o.geometry.clone();
    if (g.getAttribute('position') === undefined) return;
    if (info) {
      geometries.push({ geometry: g, matrix: o.matrixWorld.clone() });
      return;
    }
    g.applyMatrix4(o.matrixWorld);  // root space
    geometries.push({ geometry: g, matrix: new THREE.Matrix4() });
  });
  if (geometries.length === 0) throw new Error('the file has no triangle mesh');
  const warnings = [];
  let hasCurvature = true;
  const parts = geometries.map(({ geometry, matrix }) => {
    const g = geometry;
    if (!g.getAttribute('normal')) g.computeVertexNormals();
    const n = g.getAttribute('position').count;
    if (!g.getAttribute('tangent')) g.setAttribute('tangent', new THREE.BufferAttribute(new Float32Array(4 * n), 4));
    if (!g.getAttribute('_curvature')) {
      hasCurvature = false;
      g.setAttribute('_curvature', new THREE.BufferAttribute(new Float32Array(n), 1));
    }
    return { geometry: g, matrix };
  });
  if (!hasCurvature) warnings.push('no κ in this file: curvature layers see κ = 0 (write it with `primshade export gltf MODEL -o model.glb`)');
  let sphere;
  let objectToWorld = new THREE.Matrix4();
  if (info && info.framing) {
    sphere = { center: info.framing.center.slice(), radius: info.framing.radius };
    objectToWorld = parts[0].matrix.clone();
  } else {
    const all = [];
    for (const p of parts) {
      const a = p.geometry.getAttribute('position');
      for (let i = 0; i < a.count; ++i) all.push(a.getX(i), a.getY(i), a.getZ(i));
    }
    sphere = boundingSphere(all);
  }
  return { parts, sphere, objectToWorld, exported: !!info, warnings };
}
