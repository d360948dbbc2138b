// The side panel: files (pick or drop a glTF/GLB and a style JSON), each layer's
// parameters and colours (sliders from the schema rows, LAYER_PARAMS), the light, the
// timeline of time-driven styles, Save (the edited style as JSON) and the
// `primshade render` command of the view. Every edit changes the style JSON and the
// next frame resolves it again (style.js) into the exported shader's uniform blocks.
import { LAYER_PARAMS, BLEND, SPACE, isCurve, parseColor, colorToHex } from './style.js';

const el = (tag, attrs = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (k === 'class') e.className = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
};

// The largest time of any time curve's keys (the timeline's end), at least 1 s.
function timeSpan(style) {
  let end = 0;
  const visit = (v) => {
    if (v === null || typeof v !== 'object') return;
    if (!Array.isArray(v) && v.driver === 'time' && Array.isArray(v.keys)) for (const k of v.keys) end = Math.max(end, k[0]);
    Object.values(v).forEach(visit);
  };
  visit(style.layers);
  return Math.max(end, 1);
}

function slider(label, value, min, max, step, onInput, title = '') {
  const out = el('output', {}, String(value));
  const input = el('input', { type: 'range', min, max, step, value, title });
  input.addEventListener('input', () => {
    out.textContent = input.value;
    onInput(Number(input.value));
  });
  return el('label', { class: 'row', title }, el('span', {}, label), input, out);
}

function colorInput(label, value, onInput) {
  const input = el('input', { type: 'color', value: colorToHex(parseColor(value, label)) });
  input.addEventListener('input', () => onInput(input.value));
  return el('label', { class: 'row' }, el('span', {}, label), input);
}

function layerSection(ui, layer, index) {
  const changed = () => ui.requestRender();
  const box = el('details', { class: 'layer', open: '' });
  const enabled = el('input', { type: 'checkbox' });
  enabled.checked = layer.enabled;
  enabled.addEventListener('change', () => {
    layer.enabled = enabled.checked;
    changed();
  });
  box.append(el('summary', {}, enabled, ` ${index}: ${layer.name || '(unnamed)'}`));
  const blend = el('select', {});
  for (const b of BLEND) blend.append(el('option', { value: b }, b));
  blend.value = layer.blend;
  blend.addEventListener('change', () => {
    layer.blend = blend.value;
    changed();
  });
  box.append(el('label', { class: 'row' }, el('span', {}, 'blend'), blend));
  for (const p of LAYER_PARAMS) {
    const v = layer[p.key];
    const label = p.symbol ? `${p.label} ${p.symbol}${p.unit ? ` (${p.unit})` : ''}` : p.label;
    if (isCurve(v)) {
      box.append(el('div', { class: 'row curve' }, el('span', {}, label), `curve over ${v.driver} (${v.keys.length} keys)`));
      continue;
    }
    const range = p.max - p.min;
    const step = range > 100 ? 0.1 : range > 2 ? 0.01 : 0.001;
    // The slider on the step's grid (cut-off's 0.01° minimum would shift every value), the
    // value clamped into the domain.
    const lo = Math.floor(p.min / step) * step;
    box.append(slider(label, v, lo, p.max, step, (x) => {
      layer[p.key] = Math.min(p.max, Math.max(p.min, x));
      changed();
    }));
  }
  // The light: space, angles (a direction is shown as its angles once edited), colour.
  const light = layer.light;
  const space = el('select', {});
  for (const s of SPACE) space.append(el('option', { value: s }, s));
  space.value = light.space;
  space.addEventListener('change', () => {
    light.space = space.value;
    changed();
  });
  box.append(el('label', { class: 'row' }, el('span', {}, 'light space'), space));
  let az = 0, elev = 0;
  if (light.direction) {
    const d = light.direction, len = Math.hypot(d[0], d[1], d[2]);
    elev = (Math.asin(d[1] / len) * 180) / Math.PI;
    az = (Math.atan2(d[0], d[2]) * 180) / Math.PI;
  } else if (!isCurve(light.azimuth) && !isCurve(light.elevation)) {
    az = light.azimuth;
    elev = light.elevation;
  }
  if (light.direction || (!isCurve(light.azimuth) && !isCurve(light.elevation))) {
    const setAngles = () => {
      delete light.direction;
      light.azimuth = az;
      light.elevation = elev;
      changed();
    };
    box.append(slider('light azimuth (°)', Number(az.toFixed(2)), -180, 180, 0.1, (x) => { az = x; setAngles(); }));
    box.append(slider('light elevation (°)', Number(elev.toFixed(2)), -90, 90, 0.1, (x) => { elev = x; setAngles(); }));
  } else {
    box.append(el('div', { class: 'row curve' }, el('span', {}, 'light'), 'angles driven by curves'));
  }
  box.append(colorInput('light colour', light.color, (c) => { light.color = c; changed(); }));
  const ramp = layer.ramp;
  if (ramp.stops) {
    ramp.stops.forEach((st, k) => {
      box.append(colorInput(`ramp stop ${k} (${st.pos})`, st.color, (c) => { st.color = c; changed(); }));
    });
  } else {
    box.append(el('div', { class: 'row curve' }, el('span', {}, 'ramp'), `keyed over ${ramp.driver}`));
  }
  return box;
}

export function buildPanel(ui) {
  const panel = document.getElementById('panel');
  const style = ui.state.style;
  panel.replaceChildren();
  const modelInput = el('input', { type: 'file', accept: '.glb,.gltf', id: 'model-file' });
  modelInput.addEventListener('change', () => modelInput.files[0] && ui.openModel(modelInput.files[0]));
  const styleInput = el('input', { type: 'file', accept: '.json', id: 'style-file' });
  styleInput.addEventListener('change', () => styleInput.files[0] && ui.openStyle(styleInput.files[0]));
  panel.append(el('h2', {}, 'primshade'),
    el('label', { class: 'row' }, el('span', {}, 'model'), modelInput),
    el('label', { class: 'row' }, el('span', {}, 'style'), styleInput),
    el('p', { class: 'hint' }, 'or drop a .glb/.gltf and a style .json on the view'));
  const save = el('button', { onclick: () => {
    const blob = new Blob([JSON.stringify(style, null, 2) + '\n'], { type: 'application/json' });
    const a = el('a', { href: URL.createObjectURL(blob), download: ui.state.styleName.replace(/^builtin:/, '') || 'style.json' });
    a.click();
    URL.revokeObjectURL(a.href);
  } }, 'Save style JSON');
  panel.append(el('h3', {}, `style: ${style.name || ui.state.styleName}`), save);
  panel.append(colorInput('base', style.base, (c) => { style.base = c; ui.requestRender(); }));
  if (style.background !== 'transparent') {
    panel.append(colorInput('background', style.background, (c) => { style.background = c; ui.requestRender(); }));
  }
  // Timeline: time-driven styles.
  const timeline = el('div', { class: 'timeline' });
  const span = timeSpan(style);
  const play = el('button', {}, ui.state.playing ? 'Pause' : 'Play');
  const time = el('input', { type: 'range', min: 0, max: span, step: 0.01, value: ui.state.time % span });
  const shown = el('output', {}, `${ui.state.time.toFixed(2)} s`);
  play.addEventListener('click', () => {
    ui.state.playing = !ui.state.playing;
    play.textContent = ui.state.playing ? 'Pause' : 'Play';
    ui.requestRender();
  });
  time.addEventListener('input', () => {
    ui.state.time = Number(time.value);
    shown.textContent = `${ui.state.time.toFixed(2)} s`;
    ui.requestRender();
  });
  ui.onTime = (t) => {
    if (t > span) ui.state.time = t = 0;
    time.value = t;
    shown.textContent = `${t.toFixed(2)} s`;
  };
  timeline.append(el('span', {}, ui.state.timeDriven ? 'time' : 'time (the style has no time curve)'), play, time, shown);
  panel.append(timeline);
  style.layers.forEach((layer, i) => panel.append(layerSection(ui, layer, i)));
  const command = el('pre', { class: 'command', title: 'the same frame from the command line' });
  const warnings = el('ul', { class: 'warnings' });
  ui.onFrame = () => {
    command.textContent = ui.renderCommand();
    warnings.replaceChildren(...ui.state.warnings.map((w) => el('li', {}, w)));
  };
  panel.append(el('h3', {}, 'render command'), command, warnings);

  // Drop a model and/or a style on the view.
  const view = document.getElementById('viewport');
  if (!view.dataset.drop) {
    view.dataset.drop = '1';
    view.addEventListener('dragover', (e) => e.preventDefault());
    view.addEventListener('drop', (e) => {
      e.preventDefault();
      for (const f of e.dataTransfer.files) {
        if (/\.json$/i.test(f.name)) ui.openStyle(f);
        else ui.openModel(f);
      }
    });
  }
}
