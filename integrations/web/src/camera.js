// The orbit camera of `primshade render` (src/core/camera.cpp, orbitCamera and
// Camera::projectionMatrix), so that a page with ?camera=AZ,EL,D&fov=F&size=WxH frames
// the model exactly as the render does: the same auto-fit distance (kFitMargin), basis,
// near and far. Matrices are row-vector ones as in primshade (p' = p M), stored as
// arrays of 4 rows; toThree() hands them to three.js.

export const kFitMargin = 1.1;
const kDegToRad = Math.PI / 180;

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const normalized = (a) => {
  const l = Math.sqrt(dot(a, a));
  return [a[0] / l, a[1] / l, a[2] / l];
};

export function identity() {
  return [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
}

// p M for a row vector p = (x, y, z, 1).
export function transformPoint(p, m) {
  const out = [0, 0, 0];
  for (let c = 0; c < 3; ++c) out[c] = p[0] * m[0][c] + p[1] * m[1][c] + p[2] * m[2][c] + m[3][c];
  return out;
}

export function transformDirection(v, m) {
  const out = [0, 0, 0];
  for (let c = 0; c < 3; ++c) out[c] = v[0] * m[0][c] + v[1] * m[1][c] + v[2] * m[2][c];
  return out;
}

export function multiply(a, b) {
  const m = [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]];
  for (let r = 0; r < 4; ++r)
    for (let c = 0; c < 4; ++c)
      for (let k = 0; k < 4; ++k) m[r][c] += a[r][k] * b[k][c];
  return m;
}

// orbitCamera(sphere, {azimuthDeg, elevationDeg, distanceRadii (null: fit), fovYDeg,
// orthographic}, aspect): {worldToCamera, projection, fovY, orthoHeight, aspect, near,
// far, distance, eye}.
export function orbitCamera(sphere, params, aspect) {
  const cam = { aspect, fovY: params.fovYDeg * kDegToRad, orthographic: !!params.orthographic };
  const R = sphere.radius;
  const halfFov = Math.min(cam.fovY / 2, Math.atan(Math.tan(cam.fovY / 2) * aspect));
  const fitDistance = R / Math.sin(Math.atan(Math.tan(halfFov) / kFitMargin));
  let distance = params.distanceRadii != null ? params.distanceRadii * R : fitDistance;
  if (cam.orthographic && params.distanceRadii == null) distance = 3 * R;
  cam.distance = distance;
  cam.orthoHeight = 2 * R * kFitMargin * (aspect < 1 ? 1 / aspect : 1);
  const az = params.azimuthDeg * kDegToRad;
  const el = params.elevationDeg * kDegToRad;
  const toCamera = [Math.sin(az) * Math.cos(el), Math.sin(el), Math.cos(az) * Math.cos(el)];
  const c = sphere.center;
  const eye = [c[0] + distance * toCamera[0], c[1] + distance * toCamera[1], c[2] + distance * toCamera[2]];
  const z = toCamera;
  let up = [0, 1, 0];
  if (Math.abs(dot(up, z)) > 0.999999) {
    const s = el < 0 || Object.is(el, -0) ? -1 : 1;  // std::copysign(1.0, el)
    up = [-Math.sin(az) * s, 0, -Math.cos(az) * s];
  }
  const x = normalized(cross(up, z));
  const y = cross(z, x);
  const m = identity();
  for (let i = 0; i < 3; ++i) {
    m[i][0] = x[i];
    m[i][1] = y[i];
    m[i][2] = z[i];
  }
  m[3][0] = -dot(eye, x);
  m[3][1] = -dot(eye, y);
  m[3][2] = -dot(eye, z);
  cam.worldToCamera = m;
  cam.eye = eye;
  const margin = 0.01 * R;
  cam.far = distance + R + margin;
  cam.near = Math.max(distance - R - margin, cam.far * 1e-4);
  return cam;
}

// Camera::projectionMatrix (row vectors).
export function projectionMatrix(cam) {
  const m = [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]];
  const n = cam.near, f = cam.far;
  if (!cam.orthographic) {
    const t = 1 / Math.tan(cam.fovY / 2);
    m[0][0] = t / cam.aspect;
    m[1][1] = t;
    m[2][2] = -(f + n) / (f - n);
    m[2][3] = -1;
    m[3][2] = (-2 * f * n) / (f - n);
  } else {
    const halfH = cam.orthoHeight / 2, halfW = halfH * cam.aspect;
    m[0][0] = 1 / halfW;
    m[1][1] = 1 / halfH;
    m[2][2] = -2 / (f - n);
    m[3][2] = -(f + n) / (f - n);
    m[3][3] = 1;
  }
  return m;
}

// sphereDepthRange: view depths of the sphere's nearest and farthest points (SPEC §6).
export function sphereDepthRange(cam, sphere) {
  const depth = -transformPoint(sphere.center, cam.worldToCamera)[2];
  return [Math.max(0, depth - sphere.radius), depth + sphere.radius];
}

// A row-vector matrix as three.js's Matrix4.set arguments (row-major of the column-vector
// matrix = the transpose of the row-vector one).
export function toThreeElements(m) {
  return [m[0][0], m[1][0], m[2][0], m[3][0], m[0][1], m[1][1], m[2][1], m[3][1],
          m[0][2], m[1][2], m[2][2], m[3][2], m[0][3], m[1][3], m[2][3], m[3][3]];
}

// The camera's azimuth, elevation (degrees) and distance (in radii) from an eye position
// around `sphere`: how the page's orbit controls map back to `--camera AZ,EL,D`.
export function orbitFromEye(eye, sphere) {
  const d = [eye[0] - sphere.center[0], eye[1] - sphere.center[1], eye[2] - sphere.center[2]];
  const len = Math.sqrt(dot(d, d));
  const el = Math.asin(Math.max(-1, Math.min(1, d[1] / len))) / kDegToRad;
  const az = Math.atan2(d[0], d[2]) / kDegToRad;
  return { azimuthDeg: az, elevationDeg: el, distanceRadii: len / sphere.radius };
}

// boundingSphere(mesh) of src/geometry/mesh.cpp over positions (Float32Array, xyz) in
// object space: centre of the box, radius the largest distance to a vertex.
export function boundingSphere(positions) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3)
    for (let a = 0; a < 3; ++a) {
      lo[a] = Math.min(lo[a], positions[i + a]);
      hi[a] = Math.max(hi[a], positions[i + a]);
    }
  const center = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])];
  let r2 = 0;
  for (let i = 0; i < positions.length; i += 3) {
    const dx = positions[i] - center[0], dy = positions[i + 1] - center[1], dz = positions[i + 2] - center[2];
    r2 = Math.max(r2, dx * dx + dy * dy + dz * dz);
  }
  return { center, radius: r2 > 0 ? Math.sqrt(r2) : 1 };
}
