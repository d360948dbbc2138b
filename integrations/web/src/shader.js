// The exported look in a three.js ShaderMaterial: `primshade export glsl --es --uniforms`
// (built into the page, src/generated/) gives `primshade_shade` and the JSON of its
// uniform blocks; this file declares the vertex stage (view-space attributes, as
// primshade's G-buffer pass: src/shaders/gbuffer.vert.glsl), the fragment stage that calls
// primshade_shade and encodes sRGB for the canvas, and fills the blocks from a resolved
// frame (style.js) by the JSON's field offsets: no offset is written here.
import * as THREE from 'three';

const VERTEX = /* glsl */ `
in vec4 tangent;
in float _curvature;
out vec3 vPosition;  // view space
out vec3 vNormal;    // view space
out vec3 vTangent;   // view space
out float vCurvature;
void main() {
    vec4 p = modelViewMatrix * vec4(position, 1.0);
    vPosition = p.xyz;
    vNormal = normalMatrix * normal;
    vTangent = mat3(modelViewMatrix) * tangent.xyz;
    vCurvature = _curvature;
    gl_Position = projectionMatrix * p;
}`;

// The forward path: primshade_shade in the mesh's own fragment shader (what docs/web.md
// shows for a ShaderMaterial of one's own). Its §4b footprints come from the triangle's
// own helper pixels, so at creases they differ from render's (which sees the neighbour
// pixel's real values); ?path=forward selects it in the viewer.
function forwardFragment(look) {
  return /* glsl */ `
${look}
in vec3 vPosition;
in vec3 vNormal;
in vec3 vTangent;
in float vCurvature;
uniform float uTime;
uniform int uScreenCurvature;  // 1: an estimate of κ_s (SPEC §5) from the normal's derivatives
uniform float uHeight;         // the canvas height in pixels
out vec4 outColor;
${ENCODE}
void main() {
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) {
        n = -n;  // as primshade's G-buffer: n faces the eye side
    }
    float kappa = vCurvature;
    if (uScreenCurvature != 0) {
        vec2 q = n.xy / (sign(n.z + 1e-30) * max(abs(n.z), 0.01));
        kappa = 0.5 * (dFdx(q.x) + dFdy(q.y)) * (0.5 * uHeight);
    }
    outColor = webEncode(primshade_shade(vPosition, n, vTangent, kappa, uTime));
}`;
}

const ENCODE = /* glsl */ `
float webEncode1(float x) {
    x = clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? x * 12.92 : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}
// primshade_shade's linear RGB and straight alpha as the canvas takes them (sRGB bytes).
vec4 webEncode(vec4 c) { return vec4(webEncode1(c.r), webEncode1(c.g), webEncode1(c.b), c.a); }`;

// The deferred path (the viewer's default), as `primshade render` shades: a G-buffer pass
// writes view-space P, N (back faces flipped) with κ, and T into float targets; a
// full-screen pass calls primshade_shade per pixel, so that SPEC §4b's quad footprints
// and the screen κ_s see the neighbour pixels' own values.
const GBUFFER_FRAGMENT = /* glsl */ `
in vec3 vPosition;
in vec3 vNormal;
in vec3 vTangent;
in float vCurvature;
layout(location = 0) out vec4 outPosition;  // view-space P, w = 1 where covered
layout(location = 1) out vec4 outNormal;    // unit N facing the eye side, w = κ (object)
layout(location = 2) out vec4 outTangent;   // view-space T (0: none)
void main() {
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) {
        n = -n;
    }
    outPosition = vec4(vPosition, 1.0);
    outNormal = vec4(n, vCurvature);
    outTangent = vec4(vTangent, 0.0);
}`;

const FULLSCREEN_VERTEX = /* glsl */ `
void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }`;

function deferredFragment(look) {
  return /* glsl */ `
${look}
uniform highp sampler2D gPosition;
uniform highp sampler2D gNormal;
uniform highp sampler2D gTangent;
uniform float uTime;
uniform int uScreenCurvature;  // 1: κ_s of SPEC §5 (src/shaders/screen_curvature.frag.glsl's rule)
out vec4 outColor;
${ENCODE}
ivec2 inside(ivec2 q) { return clamp(q, ivec2(0), textureSize(gNormal, 0) - 1); }
bool covered(ivec2 q) { return texelFetch(gPosition, inside(q), 0).w > 0.5; }
vec2 slopes(ivec2 q) {
    vec3 n = texelFetch(gNormal, inside(q), 0).xyz;
    float m = max(abs(n.z), 0.01);
    return n.xy / ((floatBitsToUint(n.z) >> 31) != 0u ? -m : m);
}
float depthAt(ivec2 q) { return -texelFetch(gPosition, inside(q), 0).z; }
bool usable(ivec2 c, ivec2 nb, ivec2 size) {
    if (nb.x < 0 || nb.y < 0 || nb.x >= size.x || nb.y >= size.y || !covered(nb)) {
        return false;
    }
    float zc = depthAt(c);
    return abs(depthAt(nb) - zc) <= 0.01 * abs(zc);
}
float slopeDerivative(int axis, ivec2 c, ivec2 lo, ivec2 hi, ivec2 size) {
    bool l = usable(c, lo, size);
    bool h = usable(c, hi, size);
    if (l && h) {
        return 0.5 * (slopes(hi)[axis] - slopes(lo)[axis]);
    }
    if (h) {
        return slopes(hi)[axis] - slopes(c)[axis];
    }
    if (l) {
        return slopes(c)[axis] - slopes(lo)[axis];
    }
    return 0.0;
}
void main() {
    ivec2 c = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(gNormal, 0);
    vec4 P = texelFetch(gPosition, c, 0);
    vec4 N = texelFetch(gNormal, c, 0);
    vec3 T = texelFetch(gTangent, c, 0).xyz;
    bool shaded = P.w > 0.5;
    float kappa = N.w;
    if (uScreenCurvature != 0) {
        kappa = 0.0;
        if (shaded) {
            float dx = slopeDerivative(0, c, c - ivec2(1, 0), c + ivec2(1, 0), size);
            float dy = slopeDerivative(1, c, c - ivec2(0, 1), c + ivec2(0, 1), size);
            kappa = 0.5 * (dx + dy) * (0.5 * float(size.y));
        }
    }
    // Unshaded pixels: a zero normal (primshade_shade gives the background there).
    outColor = webEncode(primshade_shade(P.xyz, shaded ? N.xyz : vec3(0.0), T, kappa, uTime));
}`;
}

const TYPE_SIZE = { float: 4, int: 4, vec4: 16 };

// The page's uniform blocks: one WebGL buffer per block of the JSON, filled by field name.
export class LookMaterial {
  constructor(look, desc, renderer) {
    this.desc = desc;
    this.gl = renderer.getContext();
    this.renderer = renderer;
    const uniforms = { uTime: { value: 0 }, uScreenCurvature: { value: 0 }, uHeight: { value: 1 } };
    for (const u of desc.uniforms) {
      uniforms[u.name] = { value: u.type === 'vec4' ? new THREE.Vector4() : 0 };
    }
    // The forward material (the mesh's own) and the deferred pair (G-buffer, full screen).
    this.forward = new THREE.ShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader: VERTEX,
      fragmentShader: forwardFragment(look),
      uniforms,
      side: THREE.DoubleSide,
      depthFunc: THREE.LessDepth,  // GL_LESS, as primshade's G-buffer pass: the first of coplanar faces wins
    });
    this.gbuffer = new THREE.ShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader: VERTEX,
      fragmentShader: GBUFFER_FRAGMENT,
      side: THREE.DoubleSide,
      depthFunc: THREE.LessDepth,
    });
    this.deferred = new THREE.ShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader: FULLSCREEN_VERTEX,
      fragmentShader: deferredFragment(look),
      uniforms: { ...uniforms, gPosition: { value: null }, gNormal: { value: null }, gTangent: { value: null } },
      depthTest: false,
      depthWrite: false,
    });
    this.material = this.forward;
    this.blocks = desc.blocks.map((b, binding) => {
      const bytes = new ArrayBuffer(b.size);
      const buffer = this.gl.createBuffer();
      this.gl.bindBuffer(this.gl.UNIFORM_BUFFER, buffer);
      this.gl.bufferData(this.gl.UNIFORM_BUFFER, b.size, this.gl.DYNAMIC_DRAW);
      this.gl.bindBuffer(this.gl.UNIFORM_BUFFER, null);
      // Binding points from 8 up: three.js's own UniformsGroups start at 0.
      return { ...b, binding: 8 + binding, bytes, f32: new Float32Array(bytes), i32: new Int32Array(bytes), buffer, fields: desc.structs[b.struct].fields ?? desc.structs[b.struct] };
    });
    this.boundPrograms = new Set();
  }

  // Called by the mesh before each draw (Mesh.onBeforeRender): the blocks bound to the
  // program three.js compiled for this material.
  bind(material = this.material) {
    const gl = this.gl;
    const props = this.renderer.properties.get(material);
    const program = props.currentProgram ? props.currentProgram.program : null;
    if (program && !this.boundPrograms.has(program)) {
      for (const b of this.blocks) {
        const index = gl.getUniformBlockIndex(program, b.name);
        if (index !== gl.INVALID_INDEX) gl.uniformBlockBinding(program, index, b.binding);
      }
      this.boundPrograms.add(program);
    }
    for (const b of this.blocks) gl.bindBufferBase(gl.UNIFORM_BUFFER, b.binding, b.buffer);
  }

  // Uploads a frame of style.js's resolveFrame. Errors (a style beyond the capacities)
  // are thrown before anything is written.
  upload(frame, time) {
    for (const b of this.blocks) {
      const items = frame[b.member];
      if (items.length > b.capacity) {
        throw new Error(`the style needs ${items.length} ${b.member}; the exported shader holds ${b.capacity}`);
      }
    }
    const gl = this.gl;
    for (const b of this.blocks) {
      const items = frame[b.member];
      b.f32.fill(0);
      items.forEach((item, k) => {
        const base = (k * b.stride) / 4;
        for (const f of b.fields) {
          const v = item[f.name];
          if (v === undefined) continue;  // padding and per-pixel scratch: 0
          const at = base + f.offset / 4;
          if (f.type === 'vec4') for (let c = 0; c < 4; ++c) b.f32[at + c] = v[c] ?? 0;
          else if (f.type === 'int') b.i32[at] = v;
          else b.f32[at] = v;
        }
      });
      const used = Math.max(16, items.length * b.stride);
      gl.bindBuffer(gl.UNIFORM_BUFFER, b.buffer);
      gl.bufferSubData(gl.UNIFORM_BUFFER, 0, new Uint8Array(b.bytes, 0, Math.min(used, b.size)));
      gl.bindBuffer(gl.UNIFORM_BUFFER, null);
    }
    const u = this.forward.uniforms;  // shared with the deferred material (the same objects)
    const scalar = {
      uLayerCount: frame.layers.length,
      primshade_base: frame.base,
      primshade_background: frame.background,
      primshade_transparent: frame.transparent,
      primshade_blendSpace: frame.blendSpace,
      primshade_curvatureSource: frame.curvatureSource,
      primshade_curvatureScale: frame.curvatureScale,
      primshade_needsDepth: frame.needsDepth ? 1 : 0,
      primshade_needsFacing: frame.needsFacing ? 1 : 0,
      primshade_depthNear: frame.depthNear,
      primshade_depthScale: frame.depthScale,
      primshade_distance: frame.distance ?? 0,
    };
    for (const d of this.desc.uniforms) {
      const v = scalar[d.name];
      if (v === undefined) continue;
      if (d.type === 'vec4') u[d.name].value.set(v[0], v[1], v[2], v[3]);
      else u[d.name].value = typeof v === 'boolean' ? (v ? 1 : 0) : v;
    }
    u.uTime.value = time;
    u.uScreenCurvature.value = frame.curvatureSource === 1 ? 1 : 0;
  }
}

export { TYPE_SIZE };
