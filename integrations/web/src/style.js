// A style file (docs/STYLE_FORMAT.md) read in the page and resolved for one frame into
// the FrameUniforms of include/primshade/core/frame.hpp: the port of resolveFrame
// (src/core/frame.cpp) that fills the exported shader's uniform blocks. The shading model
// itself is never ported: it is the GLSL that `primshade export glsl` wrote.
//
// What the page does not carry (it says so in the panel, never silently): anchored lights
// (`light.anchor`, they need the mesh's closest point) are used as their written light;
// screen-space curvature is estimated from the normal's derivatives in the page.

import { transformDirection } from './camera.js';

export const BLEND = ['over', 'add', 'multiply', 'screen', 'lighten', 'darken'];
export const INTERPOLATION = ['linear', 'smooth', 'constant'];
export const DRIVER = ['time', 'depth', 'facing', 'light_facing', 'distance'];
export const SPACE = ['view', 'world', 'object'];
export const RAMP_DOMAIN = ['cutoff', 'full'];
export const BLEND_SPACE = ['srgb', 'linear'];
export const CURVATURE_SOURCE = ['object', 'screen'];
const kDeg = Math.PI / 180;

// layer_schema.hpp's kLayerParams (key, label, unit, domain, scale to the uniform's unit,
// CurveTarget, LayerUniforms field); replaced by the export JSON's table when it has one.
export let LAYER_PARAMS = [
  { key: 'specularity', symbol: 'α', label: 'specularity', unit: '', min: 0, max: 1, toUniform: 1, target: 0, field: 'alpha', def: 0 },
  { key: 'extent', symbol: 'τ', label: 'extent', unit: '°', min: -180, max: 180, toUniform: kDeg, target: 1, field: 'extent', def: 0 },
  { key: 'cutoff', symbol: 'c', label: 'cut-off', unit: '°', min: 0.01, max: 180, toUniform: kDeg, target: 2, field: 'cutoff', def: 90 },
  { key: 'falloff', symbol: 'f', label: 'fall-off', unit: '°', min: 0, max: 180, toUniform: kDeg, target: 3, field: 'falloff', def: 60 },
  { key: 'anisotropy', symbol: 'λ', label: 'anisotropy', unit: '', min: -0.999, max: 0.999, toUniform: 1, target: 4, field: 'anisotropy', def: 0 },
  { key: 'enhancement', symbol: 'μ', label: 'enhancement', unit: '°', min: -180, max: 180, toUniform: kDeg, target: 5, field: 'enhancement', def: 0 },
  { key: 'transition', symbol: 'χ', label: 'transition', unit: '', min: -1000, max: 1000, toUniform: 1, target: 6, field: 'transition', def: 1 },
  { key: 'opacity', symbol: '', label: 'opacity', unit: '', min: 0, max: 1, toUniform: 1, target: 7, field: 'opacity', def: 1 },
  { key: 'tint', symbol: 't', label: 'tint', unit: '', min: 0, max: 1, toUniform: 1, target: 8, field: 'tint', def: 0 },
];
// CurveTarget::Ramp (after every parameter's target); replaced by the export JSON's
// kTargetRamp when it has one, so a new schema row cannot shift it under the page.
export let TARGET_RAMP = 9;

// The export JSON's `params` rows ({key, field, symbol, unit: "deg" or "", domain,
// toUniform, target}); labels and defaults from the table above, by key.
export function setLayerParams(rows, constants) {
  if (constants && Number.isInteger(constants.kTargetRamp)) TARGET_RAMP = constants.kTargetRamp;
  const known = Object.fromEntries(LAYER_PARAMS.map((p) => [p.key, p]));
  LAYER_PARAMS = rows.map((r) => {
    const k = known[r.key] || {};
    return {
      key: r.key, field: r.field, symbol: r.symbol ?? k.symbol ?? '', label: k.label ?? r.key,
      unit: r.unit === 'deg' ? '°' : (r.unit ?? ''), min: r.domain ? r.domain[0] : k.min, max: r.domain ? r.domain[1] : k.max,
      toUniform: r.toUniform, target: r.target, def: k.def ?? 0,
    };
  });
}

export class StyleError extends Error {}

// "#rrggbb" or [r, g, b] in [0, 1] (sRGB-encoded) -> [r, g, b].
export function parseColor(c, where) {
  if (typeof c === 'string' && /^#[0-9a-fA-F]{6}$/.test(c)) {
    return [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16) / 255);
  }
  if (Array.isArray(c) && c.length === 3 && c.every((x) => typeof x === 'number' && x >= 0 && x <= 1)) return c.slice();
  throw new StyleError(`${where}: a colour is "#rrggbb" or [r, g, b] in [0, 1]`);
}

export function colorToHex(c) {
  return '#' + c.map((x) => Math.round(Math.max(0, Math.min(1, x)) * 255).toString(16).padStart(2, '0')).join('');
}

export function srgbToLinear(x) {
  return x <= 0.04045 ? x / 12.92 : Math.pow((x + 0.055) / 1.055, 2.4);
}

const f32 = Math.fround;

// A number or a curve {driver, keys, interpolation} of SPEC §6.
export function isCurve(p) {
  return p !== null && typeof p === 'object' && !Array.isArray(p);
}

export function evaluateCurve(curve, x) {
  const keys = curve.keys;
  if (!(x > keys[0][0])) return keys[0][1];
  if (x >= keys[keys.length - 1][0]) return keys[keys.length - 1][1];
  let i = 0;
  while (i + 1 < keys.length && keys[i + 1][0] <= x) ++i;
  const [x0, y0] = keys[i], [x1, y1] = keys[i + 1];
  let t = (x - x0) / (x1 - x0);
  const interp = curve.interpolation || 'linear';
  if (interp === 'constant') return y0;
  if (interp === 'smooth') t = t * t * (3 - 2 * t);
  return y0 + (y1 - y0) * t;
}

const isPerPixel = (driver) => driver === 'depth' || driver === 'facing';

function sinCosDegrees(deg) {
  let r = deg - 360 * Math.round(deg / 360);  // std::remainder (ties: even; only ±180 differ, same result)
  if (r === 0) return [0, 1];
  if (r === 90) return [1, 0];
  if (r === -90) return [-1, 0];
  if (r === 180 || r === -180) return [0, -1];
  const a = r * kDeg;
  return [Math.sin(a), Math.cos(a)];
}

export function directionFromAngles(azDeg, elDeg) {
  const [as, ac] = sinCosDegrees(azDeg);
  const [es, ec] = sinCosDegrees(elDeg);
  return [as * ec, es, ac * ec];
}

function normalized(v) {
  const l = Math.hypot(v[0], v[1], v[2]);
  return [v[0] / l, v[1] / l, v[2] / l];
}

// A style file's JSON with every default filled in, as the C++ reader sees it. Throws
// StyleError for what the page cannot read (the editor and `primshade validate` check
// every domain; the page checks the shape).
export function normalizeStyle(json) {
  if (json === null || typeof json !== 'object' || Array.isArray(json)) throw new StyleError('a style file is a JSON object');
  if (json.primshade_style !== 1) {
    throw new StyleError(json.primshade_style > 1 ? 'primshade_style: written by a newer primshade' : 'primshade_style: must be 1');
  }
  if (!Array.isArray(json.layers)) throw new StyleError('layers: required, a list');
  const s = structuredClone(json);
  s.name ??= '';
  s.base ??= '#000000';
  s.background ??= '#ffffff';
  s.blend_space ??= 'srgb';
  s.curvature = { source: 'object', scale: 1, ...(s.curvature || {}) };
  s.layers.forEach((layer, i) => {
    const where = `layers[${i}]`;
    layer.name ??= '';
    layer.enabled ??= true;
    layer.blend ??= 'over';
    if (!BLEND.includes(layer.blend)) throw new StyleError(`${where}.blend: one of ${BLEND.join(', ')}`);
    for (const p of LAYER_PARAMS) layer[p.key] ??= p.def;
    if (!layer.light || typeof layer.light !== 'object') throw new StyleError(`${where}.light: required`);
    layer.light.space ??= 'world';
    layer.light.color ??= '#ffffff';
    if (layer.light.direction === undefined && (layer.light.azimuth === undefined || layer.light.elevation === undefined)) {
      throw new StyleError(`${where}.light: give "direction" or "azimuth" and "elevation"`);
    }
    layer.ramp ??= { stops: [{ pos: 0, color: '#ffffff' }] };
    const fillRamp = (r) => {
      r.interpolation ??= 'linear';
      r.domain ??= 'cutoff';
      r.offset ??= 0;
      r.slope ??= 1;
      if (!Array.isArray(r.stops) || r.stops.length === 0) throw new StyleError(`${where}.ramp.stops: at least one stop`);
      r.stops.forEach((st) => {
        st.alpha ??= 1;
      });
    };
    if (layer.ramp.driver !== undefined) {
      layer.ramp.interpolation ??= 'linear';
      for (const k of layer.ramp.keys) fillRamp(k[1]);
    } else {
      fillRamp(layer.ramp);
    }
  });
  return s;
}

// The frame's context: {time, worldToCamera, objectToWorld, distance, depthRange,
// worldLightTurnDeg}; matrices row-vector as in primshade.
function driverValue(driver, ctx, lightFacing, where) {
  switch (driver) {
    case 'time': return ctx.time;
    case 'distance': return ctx.distance;
    case 'light_facing':
      if (lightFacing === undefined) throw new StyleError(`${where}: a light's own direction cannot be driven by "light_facing"`);
      return lightFacing;
    default: throw new StyleError(`${where}: the per-pixel driver "${driver}" cannot drive a light`);
  }
}

function evaluateParam(p, ctx, lightFacing, where) {
  if (!isCurve(p)) return p;
  return evaluateCurve(p, driverValue(p.driver, ctx, lightFacing, where));
}

export function resolveLightDirection(light, ctx) {
  let dir;
  if (light.direction !== undefined) {
    dir = normalized(light.direction);
  } else {
    dir = directionFromAngles(evaluateParam(light.azimuth, ctx, undefined, 'light.azimuth'),
      evaluateParam(light.elevation, ctx, undefined, 'light.elevation'));
  }
  if (light.space === 'view' || !ctx.worldToCamera) return dir;
  if (light.space === 'object' && ctx.objectToWorld) dir = transformDirection(dir, ctx.objectToWorld);
  if (light.space === 'world' && ctx.worldLightTurnDeg) {
    const a = ctx.worldLightTurnDeg * kDeg, c = Math.cos(a), s = Math.sin(a);
    dir = [c * dir[0] + s * dir[2], dir[1], -s * dir[0] + c * dir[2]];
  }
  return normalized(transformDirection(dir, ctx.worldToCamera));
}

export function intensityExponent(falloff, cutoff) {
  const fEff = Math.max(falloff, 0.01 * kDeg);
  if (fEff >= cutoff) return 0;
  const s = Math.sin(fEff / 2) / Math.sin(cutoff / 2);
  return Math.log(0.5) / Math.log1p(-s * s);
}

function rampInSpace(ramp, space) {
  return {
    ...ramp,
    stops: ramp.stops.map((st) => {
      const c = parseColor(st.color, 'ramp stop');
      return { pos: st.pos, alpha: st.alpha, color: space === 'linear' ? c.map(srgbToLinear) : c };
    }),
  };
}

function evaluateKeyedRamp(keyed, x) {
  const keys = keyed.keys;  // [[x, ramp]], ramps already in the blend space
  if (x <= keys[0][0] || keys.length === 1) return keys[0][1];
  if (x >= keys[keys.length - 1][0]) {
    const first = keys[0][1];
    return { ...keys[keys.length - 1][1], interpolation: first.interpolation, domain: first.domain, offset: first.offset, slope: first.slope };
  }
  let i = 0;
  while (i + 1 < keys.length && keys[i + 1][0] <= x) ++i;
  const a = keys[i][1], b = keys[i + 1][1];
  let t = (x - keys[i][0]) / (keys[i + 1][0] - keys[i][0]);
  if (keyed.interpolation === 'constant') t = 0;
  else if (keyed.interpolation === 'smooth') t = t * t * (3 - 2 * t);
  const lerp = (p, q) => p + (q - p) * t;
  const out = { ...keys[0][1] };
  out.stops = out.stops.map((_, s) => ({
    pos: lerp(a.stops[s].pos, b.stops[s].pos),
    alpha: lerp(a.stops[s].alpha, b.stops[s].alpha),
    color: [0, 1, 2].map((c) => lerp(a.stops[s].color[c], b.stops[s].color[c])),
  }));
  return out;
}

// resolveFrame(style, ctx) of frame.cpp for a normalised style: the FrameUniforms with
// C++'s field names (float32 values as the C++ side rounds them).
export function resolveFrame(style, ctx) {
  const space = style.blend_space;
  const toSpace = (c) => (space === 'linear' ? c.map(srgbToLinear) : c);
  const frame = {
    base: [...toSpace(parseColor(style.base, 'base')), 1],
    background: [0, 0, 0, 0],
    transparent: style.background === 'transparent' ? 1 : 0,
    blendSpace: BLEND_SPACE.indexOf(space),
    curvatureSource: CURVATURE_SOURCE.indexOf(style.curvature.source),
    curvatureScale: style.curvature.scale,
    depthNear: 0,
    depthScale: 0,
    needsDepth: false,
    needsFacing: false,
    layers: [],
    stops: [],
    curves: [],
    keys: [],
    warnings: [],
  };
  if (!frame.transparent) frame.background = [...toSpace(parseColor(style.background, 'background')), 1];
  const range = style.depth_range ? style.depth_range : ctx.depthRange;
  const usesDepth = (layer) =>
    LAYER_PARAMS.some((p) => isCurve(layer[p.key]) && layer[p.key].driver === 'depth') || layer.ramp.driver === 'depth';
  style.layers.forEach((layer, i) => {
    if (!layer.enabled || !usesDepth(layer)) return;
    if (!range || !(range[1] - range[0] >= 1e-6)) throw new StyleError(`layers[${i}]: the "depth" driver needs a depth range`);
    frame.needsDepth = true;
  });
  if (frame.needsDepth) {
    frame.depthNear = range[0];
    frame.depthScale = 1 / (range[1] - range[0]);
  }
  style.layers.forEach((layer, i) => {
    if (!layer.enabled) return;
    const where = `layers[${i}]`;
    if (layer.light.anchor) frame.warnings.push(`${where}: the anchored light is shown at its written direction (the page does not solve anchors)`);
    const l = resolveLightDirection(layer.light, ctx);
    const lightFacing = l[2];
    const u = { curveOffset: frame.curves.length };
    const addCurve = (c, target, scale, ys) => {
      frame.curves.push({
        target,
        driver: c.driver === 'depth' ? 0 : 1,
        interpolation: INTERPOLATION.indexOf(c.interpolation || 'linear'),
        keyOffset: frame.keys.length,
        keyCount: c.keys.length,
      });
      c.keys.forEach((k, j) => frame.keys.push({ x: k[0], y: ys ? j : k[1] * scale }));
      if (c.driver === 'facing') frame.needsFacing = true;
    };
    const value = {};
    for (const p of LAYER_PARAMS) {
      const v = layer[p.key];
      if (isCurve(v) && isPerPixel(v.driver)) {
        addCurve(v, p.target, p.toUniform, false);
        value[p.key] = v.keys[0][1] * p.toUniform;
      } else {
        value[p.key] = evaluateParam(v, ctx, lightFacing, `${where}.${p.key}`) * p.toUniform;
      }
    }
    u.light = [l[0], l[1], l[2], 0];
    u.lightColor = [...toSpace(parseColor(layer.light.color, `${where}.light.color`)), 0];
    for (const p of LAYER_PARAMS) u[p.field] = value[p.key];
    u.gamma = intensityExponent(value.falloff, value.cutoff);
    u.sinHalfCutoff = Math.sin(value.cutoff / 2);
    u.blend = BLEND.indexOf(layer.blend);
    u.sourceIndex = i;
    let ramp;
    let keyRamps = [];
    if (layer.ramp.driver !== undefined) {
      const inSpace = { ...layer.ramp, keys: layer.ramp.keys.map(([x, r]) => [x, rampInSpace(r, space)]) };
      if (isPerPixel(layer.ramp.driver)) {
        ramp = inSpace.keys[0][1];
        addCurve({ ...layer.ramp, keys: layer.ramp.keys.map(([x]) => [x, 0]) }, TARGET_RAMP, 1, true);
        keyRamps = inSpace.keys.map(([, r]) => r);
      } else {
        ramp = evaluateKeyedRamp(inSpace, driverValue(layer.ramp.driver, ctx, lightFacing, `${where}.ramp`));
      }
    } else {
      ramp = rampInSpace(layer.ramp, space);
    }
    if (keyRamps.length === 0) keyRamps = [ramp];
    u.curveCount = frame.curves.length - u.curveOffset;
    if (u.curveCount === 0) u.curveOffset = 0;
    u.rampOffset = ramp.offset;
    u.rampSlope = ramp.slope;
    u.rampScale = ramp.domain === 'cutoff' ? 1 / value.cutoff : 1 / Math.PI;
    u.rampDomain = RAMP_DOMAIN.indexOf(ramp.domain);
    u.rampInterpolation = INTERPOLATION.indexOf(ramp.interpolation);
    u.stopOffset = frame.stops.length;
    u.stopCount = ramp.stops.length;
    for (const r of keyRamps) for (const st of r.stops) frame.stops.push({ color: [...st.color, st.alpha], pos: st.pos });
    frame.layers.push(u);
  });
  return frame;
}

// Whether the style changes with time (a "time" curve anywhere): the page animates then.
export function dependsOnTime(style) {
  let found = false;
  const visit = (v) => {
    if (found || v === null || typeof v !== 'object') return;
    if (!Array.isArray(v) && v.driver === 'time') found = true;
    Object.values(v).forEach(visit);
  };
  visit(style.layers);
  return found;
}

export { f32 };
