// primshade's web viewer: a glTF/GLB and a style JSON, shaded by the GLSL that
// `primshade export glsl --es --uniforms` wrote (build.mjs's LOOK_DIR, at build time), framed
// and lit as `primshade render` frames them. URL parameters (docs/web.md):
//   ?model=URL&style=URL&camera=AZ,EL,D&size=WxH&fov=F&time=T&ortho=1&ui=0&aa=1&path=forward
//   &matcap=URL (three.js's MeshMatcapMaterial with that texture, e.g. `primshade bake matcap`)
// The page's test hooks are `window.primshade` (ready, frameTime).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import look from 'primshade-look/look_es.glsl';
import lookDesc from 'primshade-look/look_es.json';
import { orbitCamera, projectionMatrix, sphereDepthRange, toThreeElements, transformPoint, orbitFromEye } from './camera.js';
import { normalizeStyle, resolveFrame, dependsOnTime, setLayerParams, StyleError } from './style.js';
import { LookMaterial } from './shader.js';
import { loadModel } from './model.js';
import { buildPanel } from './panel.js';
import defaultStyle from '../../../styles/default.json';

// The schema's rows as the export wrote them (layer_schema.hpp): keys, fields, domains,
// scales and curve targets; the labels are the page's own.
if (Array.isArray(lookDesc.params) && lookDesc.params.length) setLayerParams(lookDesc.params, lookDesc.constants);

const params = new URLSearchParams(location.search);

function parseCameraParam(text) {
  const parts = (text || '30,20,auto').split(',');
  if (parts.length < 2 || parts.length > 3) throw new Error(`camera=${text}: AZ,EL[,D]`);
  const az = Number(parts[0]), el = Number(parts[1]);
  const d = parts.length === 3 && parts[2] !== 'auto' ? Number(parts[2]) : null;
  if (!Number.isFinite(az) || !Number.isFinite(el) || el < -90 || el > 90 || (d !== null && !(d > 0))) {
    throw new Error(`camera=${text}: azimuth, elevation in [-90, 90], distance > 0 or auto`);
  }
  return { azimuthDeg: az, elevationDeg: el, distanceRadii: d };
}

function parseSizeParam(text) {
  if (!text) return null;
  const m = /^(\d+)[xX](\d+)$/.exec(text);
  if (!m) throw new Error(`size=${text}: WxH`);
  return { width: Number(m[1]), height: Number(m[2]) };
}

const state = {
  orbit: parseCameraParam(params.get('camera')),
  fov: params.has('fov') ? Number(params.get('fov')) : 30,
  ortho: params.get('ortho') === '1',
  size: parseSizeParam(params.get('size')),
  time: params.has('time') ? Number(params.get('time')) : 0,
  playing: false,
  ui: params.get('ui') !== '0',
  style: null,
  styleName: 'default.json',
  model: null,
  modelName: '',
  warnings: [],
};
if (!(state.fov >= 1 && state.fov <= 170)) throw new Error('fov: 1 to 170 degrees');

const canvas = document.getElementById('view');
// Colours pass to the canvas as they are: the shader encodes sRGB itself, and the clear
// colour is the display value of the style's background.
THREE.ColorManagement.enabled = false;
// No MSAA by default: render takes each pixel's centre (its coverage anti-aliasing is for
// silhouettes only), and MSAA would blend the faces across every crease. ?aa=1 turns it on.
const renderer = new THREE.WebGLRenderer({ canvas, antialias: params.get('aa') === '1', preserveDrawingBuffer: true, alpha: true, premultipliedAlpha: false });
renderer.setPixelRatio(state.size ? 1 : window.devicePixelRatio);
renderer.autoClear = true;
renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
const lookMaterial = new LookMaterial(look, lookDesc, renderer);
// deferred (default): a G-buffer, then primshade_shade per pixel, as render shades;
// forward: primshade_shade in the mesh's own shader (docs/web.md's ShaderMaterial).
const path = params.get('path') === 'forward' ? 'forward' : 'deferred';
const fullscreen = new THREE.Scene();
fullscreen.add(new THREE.Mesh(new THREE.BufferGeometry().setAttribute('position',
  new THREE.BufferAttribute(new Float32Array([-1, -1, 0, 3, -1, 0, -1, 3, 0]), 3)), lookMaterial.deferred));
fullscreen.children[0].frustumCulled = false;
let gbufferTarget = null;
// ?matcap=URL: the model drawn with three.js's own MeshMatcapMaterial (the texture's bytes
// as they are: ColorManagement is off), on the style's background.
let matcapMaterial = null;
async function loadMatcap(url) {
  const texture = await new THREE.TextureLoader().loadAsync(url);
  texture.colorSpace = THREE.NoColorSpace;
  matcapMaterial = new THREE.MeshMatcapMaterial({ matcap: texture });
}
const scene = new THREE.Scene();
const camera = new THREE.Camera();
camera.matrixAutoUpdate = false;
camera.matrixWorldAutoUpdate = false;
const group = new THREE.Group();
scene.add(group);
// The orbit controls move a proxy camera; its eye becomes --camera's AZ,EL,D.
const proxy = new THREE.PerspectiveCamera();
let controls = null;
let worldSphere = { center: [0, 0, 0], radius: 1 };

function canvasSize() {
  if (state.size) return state.size;
  const r = canvas.parentElement.getBoundingClientRect();
  return { width: Math.max(1, Math.floor(r.width)), height: Math.max(1, Math.floor(r.height)) };
}

function setStyle(json, name) {
  state.style = normalizeStyle(json);
  state.styleName = name || state.styleName;
  state.timeDriven = dependsOnTime(state.style);
  if (state.ui) buildPanel(ui);
  requestRender();
}

function setModel(model, name) {
  group.clear();
  for (const p of model.parts) {
    const mesh = new THREE.Mesh(p.geometry, matcapMaterial ?? (path === 'forward' ? lookMaterial.forward : lookMaterial.gbuffer));
    mesh.matrixAutoUpdate = false;
    mesh.matrix.copy(p.matrix);
    if (model.exported) mesh.matrix.copy(model.objectToWorld);
    mesh.frustumCulled = false;
    group.add(mesh);
  }
  group.updateMatrixWorld(true);
  state.model = model;
  state.modelName = name;
  const m = model.objectToWorld.elements;  // column-major = row-vector rows
  state.objectToWorld = [[m[0], m[1], m[2], m[3]], [m[4], m[5], m[6], m[7]], [m[8], m[9], m[10], m[11]], [m[12], m[13], m[14], m[15]]];
  worldSphere = { center: transformPoint(model.sphere.center, state.objectToWorld), radius: model.sphere.radius };
  placeProxy();
  requestRender();
}

// The proxy camera at the orbit's eye, the controls' target at the sphere's centre.
function placeProxy() {
  const size = canvasSize();
  const cam = orbitCamera(worldSphere, { ...state.orbit, fovYDeg: state.fov, orthographic: state.ortho }, size.width / size.height);
  proxy.position.set(...(state.ortho ? cam.eye : cam.eye));
  proxy.up.set(0, 1, 0);
  if (!state.ui) return;
  if (!controls) {
    controls = new OrbitControls(proxy, canvas);
    controls.enableDamping = false;
    controls.addEventListener('change', () => {
      const o = orbitFromEye([proxy.position.x, proxy.position.y, proxy.position.z], worldSphere);
      state.orbit = { azimuthDeg: o.azimuthDeg, elevationDeg: o.elevationDeg, distanceRadii: o.distanceRadii };
      requestRender();
    });
  }
  controls.target.set(...worldSphere.center);
  proxy.lookAt(controls.target);
  controls.update();
}

let pending = false;
function requestRender() {
  if (pending) return;
  pending = true;
  requestAnimationFrame(() => {
    pending = false;
    try {
      draw();
    } catch (e) {
      showError(e);
    }
    if (state.playing) {
      state.time += 1 / 60;
      if (ui.onTime) ui.onTime(state.time);
      requestRender();
    }
  });
}

// One frame: the camera of orbitCamera, the style resolved for it, the blocks uploaded.
function draw() {
  const size = canvasSize();
  renderer.setSize(size.width, size.height, !state.size ? false : true);
  if (!state.model || !state.style) return;
  const cam = orbitCamera(worldSphere, { ...state.orbit, fovYDeg: state.fov, orthographic: state.ortho }, size.width / size.height);
  const w2c = cam.worldToCamera;
  camera.matrixWorldInverse.set(...toThreeElements(w2c));
  camera.matrixWorld.copy(camera.matrixWorldInverse).invert();
  camera.projectionMatrix.set(...toThreeElements(projectionMatrix(cam)));
  camera.projectionMatrixInverse.copy(camera.projectionMatrix).invert();
  const frame = resolveFrame(state.style, {
    time: state.time,
    worldToCamera: w2c,
    objectToWorld: state.objectToWorld,
    distance: cam.distance,
    depthRange: sphereDepthRange(cam, worldSphere),
  });
  frame.distance = cam.distance;
  lookMaterial.material.uniforms.uHeight.value = size.height;
  lookMaterial.upload(frame, state.time);
  for (const m of [lookMaterial.forward, lookMaterial.deferred]) {
    if (state.ortho !== !!m.defines.PRIMSHADE_ORTHOGRAPHIC) {
      if (state.ortho) m.defines.PRIMSHADE_ORTHOGRAPHIC = 1;
      else delete m.defines.PRIMSHADE_ORTHOGRAPHIC;
      m.needsUpdate = true;
    }
  }
  if (matcapMaterial) {
    const bg = frame.background, enc = (x) => (state.style.blend_space === 'linear' ? (x <= 0.0031308 ? x * 12.92 : 1.055 * Math.pow(x, 1 / 2.4) - 0.055) : x);
    renderer.setClearColor(new THREE.Color(enc(bg[0]), enc(bg[1]), enc(bg[2])), state.style.background === 'transparent' ? 0 : 1);
    renderer.render(scene, camera);
  } else if (path === 'forward') {
    // The background as render writes it (the blend space's colour, encoded for display).
    const bg = state.style.background === 'transparent' ? null : frame.background;
    if (bg) {
      const enc = (x) => (state.style.blend_space === 'linear' ? (x <= 0.0031308 ? x * 12.92 : 1.055 * Math.pow(x, 1 / 2.4) - 0.055) : x);
      renderer.setClearColor(new THREE.Color(enc(bg[0]), enc(bg[1]), enc(bg[2])), 1);
    } else {
      renderer.setClearColor(0x000000, 0);
    }
    if (lookMaterial.forward.version !== state.compiledVersion) {
      renderer.compile(scene, camera);  // the program exists before its blocks are bound
      state.compiledVersion = lookMaterial.forward.version;
    }
    lookMaterial.bind(lookMaterial.forward);
    renderer.render(scene, camera);
  } else {
    drawDeferred(size);
  }
  state.lastFrame = frame;
  state.warnings = [...(state.model.warnings || []), ...frame.warnings];
  if (ui.onFrame) ui.onFrame();
}

// The G-buffer (float targets, 32-bit float depth, GL_LESS: as primshade's G-buffer pass),
// then the full-screen pass that shades it; the background is primshade_shade's own.
function drawDeferred(size) {
  if (!gbufferTarget || gbufferTarget.width !== size.width || gbufferTarget.height !== size.height) {
    if (gbufferTarget) gbufferTarget.dispose();
    gbufferTarget = new THREE.WebGLRenderTarget(size.width, size.height, {
      count: 3, type: THREE.FloatType, format: THREE.RGBAFormat, minFilter: THREE.NearestFilter,
      magFilter: THREE.NearestFilter, depthBuffer: true, depthTexture: new THREE.DepthTexture(size.width, size.height, THREE.FloatType),
    });
    const u = lookMaterial.deferred.uniforms;
    [u.gPosition.value, u.gNormal.value, u.gTangent.value] = gbufferTarget.textures;
  }
  renderer.setRenderTarget(gbufferTarget);
  renderer.setClearColor(0x000000, 0);
  renderer.render(scene, camera);
  renderer.setRenderTarget(null);
  if (lookMaterial.deferred.version !== state.compiledVersion) {
    renderer.compile(fullscreen, camera);  // the program exists before its blocks are bound
    state.compiledVersion = lookMaterial.deferred.version;
  }
  lookMaterial.bind(lookMaterial.deferred);
  renderer.render(fullscreen, camera);
}

function showError(e) {
  const box = document.getElementById('error');
  box.textContent = e instanceof StyleError ? `style: ${e.message}` : String(e.message || e);
  box.hidden = false;
  console.error(e);
}

async function fetchJson(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status} ${r.statusText}`);
  return r.json();
}

// What the panel (panel.js) reads and calls.
const ui = {
  state,
  requestRender,
  setStyle,
  async openModel(file) {
    try {
      setModel(await loadModel(await file.arrayBuffer()), file.name);
    } catch (e) {
      showError(e);
    }
  },
  async openStyle(file) {
    try {
      setStyle(JSON.parse(await file.text()), file.name);
    } catch (e) {
      showError(e);
    }
  },
  renderCommand() {
    const size = canvasSize();
    const o = state.orbit;
    const d = o.distanceRadii == null ? 'auto' : o.distanceRadii.toFixed(4);
    return `primshade render ${state.modelName || 'MODEL'} -s ${state.styleName} --camera ${o.azimuthDeg.toFixed(3)},${o.elevationDeg.toFixed(3)},${d} --size ${size.width}x${size.height} --fov ${state.fov}${state.ortho ? ' --ortho' : ''}${state.time ? ` --time ${state.time.toFixed(3)}` : ''}`;
  },
};

// The page's frame time: n frames drawn and waited for (readPixels), in milliseconds.
function frameTime(n = 20) {
  const gl = renderer.getContext();
  const px = new Uint8Array(4);
  draw();
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
  const t0 = performance.now();
  for (let i = 0; i < n; ++i) {
    draw();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
  }
  return (performance.now() - t0) / n;
}

// The page's silhouettes for the tests (test/compare.mjs): pixels where coverage changes
// or the view depth jumps by more than 1% between neighbours, grown by `radius` pixels;
// a Uint8Array of width x height, top row first (as a PNG).
const depthMaterial = new THREE.ShaderMaterial({
  glslVersion: THREE.GLSL3,
  vertexShader: 'out float vDepth; void main() { vec4 p = modelViewMatrix * vec4(position, 1.0); vDepth = -p.z; gl_Position = projectionMatrix * p; }',
  fragmentShader: 'in float vDepth; out vec4 outDepth; void main() { outDepth = vec4(vDepth, 1.0, 0.0, 1.0); }',
  side: THREE.DoubleSide,
  depthFunc: THREE.LessDepth,
});
function silhouettes(radius = 2) {
  const { width: W, height: H } = canvasSize();
  const target = new THREE.WebGLRenderTarget(W, H, { type: THREE.FloatType, format: THREE.RGBAFormat });
  const clear = renderer.getClearColor(new THREE.Color()), clearAlpha = renderer.getClearAlpha();
  scene.overrideMaterial = depthMaterial;
  renderer.setRenderTarget(target);
  renderer.setClearColor(0x000000, 0);
  renderer.render(scene, camera);
  const px = new Float32Array(4 * W * H);
  renderer.readRenderTargetPixels(target, 0, 0, W, H, px);
  renderer.setRenderTarget(null);
  renderer.setClearColor(clear, clearAlpha);
  scene.overrideMaterial = null;
  target.dispose();
  const at = (x, y) => 4 * ((H - 1 - y) * W + x);  // y from the top
  const jump = new Uint8Array(W * H);
  const differ = (a, b) => {
    const ca = px[a + 1] > 0.5, cb = px[b + 1] > 0.5;
    if (ca !== cb) return true;
    return ca && Math.abs(px[a] - px[b]) > 0.01 * Math.min(px[a], px[b]);
  };
  for (let y = 0; y < H; ++y)
    for (let x = 0; x < W; ++x) {
      if (x + 1 < W && differ(at(x, y), at(x + 1, y))) jump[y * W + x] = jump[y * W + x + 1] = 1;
      if (y + 1 < H && differ(at(x, y), at(x, y + 1))) jump[y * W + x] = jump[(y + 1) * W + x] = 1;
    }
  const out = new Uint8Array(W * H);
  for (let y = 0; y < H; ++y)
    for (let x = 0; x < W; ++x) {
      if (!jump[y * W + x]) continue;
      for (let dy = -radius; dy <= radius; ++dy)
        for (let dx = -radius; dx <= radius; ++dx) {
          const xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < W && yy < H) out[yy * W + xx] = 1;
        }
    }
  draw();
  return out;
}

async function start() {
  document.body.classList.toggle('no-ui', !state.ui);
  if (state.size) {
    canvas.parentElement.style.width = `${state.size.width}px`;
    canvas.parentElement.style.height = `${state.size.height}px`;
  }
  if (params.has('style')) setStyle(await fetchJson(params.get('style')), params.get('style').split('/').pop());
  else setStyle(defaultStyle, 'builtin:default');
  if (params.has('matcap')) await loadMatcap(params.get('matcap'));
  if (params.has('model')) {
    const url = params.get('model');
    setModel(await loadModel(url), url.split('/').pop());
  }
  window.addEventListener('resize', () => {
    if (!state.size) requestRender();
  });
  draw();
  renderer.getContext().finish();
}

window.primshade = {
  ready: start().then(() => ({ warnings: state.warnings, renderer: rendererName() }), (e) => {
    showError(e);
    throw e;
  }),
  frameTime,
  silhouettes,
  state,
  renderCommand: () => ui.renderCommand(),
};

function rendererName() {
  const gl = renderer.getContext();
  const ext = gl.getExtension('WEBGL_debug_renderer_info');
  return gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER);
}
