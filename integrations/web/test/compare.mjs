// The web viewer against `primshade render` (CTest web.*): for each model and style, the
// page's screenshot (headless Chromium, software WebGL2) and `primshade render` of the
// same model, camera and size are compared away from silhouettes: mean |difference| <=
// 2/255 and 99% of pixels within 8/255. The page loads the model as `primshade export
// gltf` writes it (κ and tangents per vertex); render reads the original file.
// Silhouettes (the outline and every depth jump inside it, from the page's own depth
// pass) and a 2-pixel band around them are left out; their share is printed. A pixel that
// is background in one image only, outside that band, counts as a difference.
//   node compare.mjs --primshade BIN --dist DIR --node-modules DIR --out DIR
//        --styles DIR --model FILE... --style NAME... [--camera AZ,EL,D]... [--size WxH]
//        [--frame-time STYLE] [--chromium PATH]
//   node compare.mjs ... --matcap STYLE...: a sphere drawn by three.js's MeshMatcapMaterial with
//        `primshade bake matcap STYLE` against `primshade render` of the sphere (orthographic,
//        the camera far away so that three.js's view direction is +Z as the bake's).
// Writes OUT/<case>.page.png, .render.png and .diff.png; exits 1 when a case fails.
import { spawnSync } from 'node:child_process';
import { createServer } from 'node:http';
import { mkdirSync, readFileSync, writeFileSync, mkdtempSync, rmSync, existsSync } from 'node:fs';
import path from 'node:path';

function parseArgs(argv) {
  const a = { model: [], style: [], camera: [], matcap: [], size: '320x240', chromium: '/usr/bin/chromium', frameTime: false };
  for (let i = 0; i < argv.length; ++i) {
    const k = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) throw new Error(`${k}: needs a value`);
      return argv[++i];
    };
    if (k === '--primshade') a.primshade = next();
    else if (k === '--dist') a.dist = next();
    else if (k === '--node-modules') a.nodeModules = next();
    else if (k === '--out') a.out = next();
    else if (k === '--styles') a.styles = next();
    else if (k === '--model') a.model.push(next());
    else if (k === '--style') a.style.push(next());
    else if (k === '--camera') a.camera.push(next());
    else if (k === '--size') a.size = next();
    else if (k === '--chromium') a.chromium = next();
    else if (k === '--frame-time') a.frameTime = next();  // the style of the timed frames
    else if (k === '--matcap') a.matcap.push(next());
    else throw new Error(`unknown argument ${k}`);
  }
  for (const k of ['primshade', 'dist', 'nodeModules', 'out', 'styles']) if (!a[k]) throw new Error(`--${k} is required`);
  if (a.camera.length === 0) a.camera.push('30,20,auto');
  return a;
}

let args;
try {
  args = parseArgs(process.argv.slice(2));
} catch (e) {
  console.error(`compare.mjs: ${e.message}`);
  process.exit(2);
}
const { chromium } = await import(path.join(path.resolve(args.nodeModules), 'playwright-core/index.mjs'));
mkdirSync(args.out, { recursive: true });
const data = mkdtempSync(path.join(args.out, 'data-'));

function run(cmd, argv) {
  const r = spawnSync(cmd, argv, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`${path.basename(cmd)} ${argv.join(' ')}: ${r.stderr || r.error}`);
  return r.stdout;
}

// A static server: / is the built page, /data/ the test's files.
const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.glb': 'model/gltf-binary', '.png': 'image/png' };
const server = createServer((req, res) => {
  const url = new URL(req.url, 'http://localhost');
  const rel = decodeURIComponent(url.pathname);
  const file = rel.startsWith('/data/') ? path.join(data, rel.slice(6)) : path.join(args.dist, rel === '/' ? 'index.html' : rel);
  if (!file.startsWith(data) && !file.startsWith(path.resolve(args.dist))) {
    res.writeHead(403).end();
    return;
  }
  try {
    const body = readFileSync(file);
    res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' }).end(body);
  } catch {
    res.writeHead(404).end();
  }
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const base = `http://127.0.0.1:${server.address().port}`;

const userData = mkdtempSync(path.join(args.out, 'chromium-'));
const browser = await chromium.launchPersistentContext(userData, {
  executablePath: args.chromium,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const page = await browser.newPage();
const consoleLines = [];
page.on('console', (m) => consoleLines.push(m.text()));
page.on('pageerror', (e) => consoleLines.push(String(e)));

// In the page: both images decoded, the silhouette mask from the page's depth, the stats.
async function comparePage(renderPng) {
  return page.evaluate(async (renderB64) => {
    const decode = async (src) => {
      const img = new Image();
      img.src = src;
      await img.decode();
      const c = new OffscreenCanvas(img.width, img.height);
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, img.width, img.height);
    };
    const canvas = document.getElementById('view');
    const act = await decode(canvas.toDataURL('image/png'));
    const ref = await decode('data:image/png;base64,' + renderB64);
    if (act.width !== ref.width || act.height !== ref.height) return { error: `page ${act.width}x${act.height}, render ${ref.width}x${ref.height}` };
    const W = ref.width, H = ref.height;
    const edge = window.primshade.silhouettes(2);  // Uint8Array W*H, top row first
    const isBg = (d, i) => d[4 * i] === 255 && d[4 * i + 1] === 0 && d[4 * i + 2] === 255;
    let sum = 0, n = 0, within = 0, maxd = 0, edges = 0, fg = 0;
    const diff = new ImageData(W, H);
    for (let i = 0; i < W * H; ++i) {
      let m = 0, s = 0;
      for (let c = 0; c < 3; ++c) {
        const d = Math.abs(act.data[4 * i + c] - ref.data[4 * i + c]);
        m = Math.max(m, d);
        s += d;
      }
      const e = edge[i];
      diff.data[4 * i + 3] = 255;
      if (e) {
        ++edges;
        diff.data[4 * i + 2] = 90;
        continue;
      }
      // Background in both images: not counted (it matches by construction). Background in
      // one only, away from the silhouettes, counts as a difference (a wrong outline).
      if (isBg(ref.data, i) && isBg(act.data, i)) continue;
      ++fg;
      diff.data[4 * i] = Math.min(255, m * 16);
      diff.data[4 * i + 1] = Math.min(255, m * 16);
      sum += s / 3;
      ++n;
      if (m <= 8) ++within;
      maxd = Math.max(maxd, m);
    }
    const c = new OffscreenCanvas(W, H);
    c.getContext('2d').putImageData(diff, 0, 0);
    const toB64 = async (cv) => {
      const blob = await cv.convertToBlob({ type: 'image/png' });
      const bytes = new Uint8Array(await blob.arrayBuffer());
      let s = '';
      for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
      return btoa(s);
    };
    const pageC = new OffscreenCanvas(W, H);
    pageC.getContext('2d').putImageData(act, 0, 0);
    return { mean: sum / n, within: within / n, max: maxd, compared: n, foreground: fg, edges, total: W * H, diff: await toB64(c), page: await toB64(pageC) };
  }, renderPng.toString('base64'));
}

let failed = 0;
// Loads the page with query q, compares it with the render, keeps the diff and the page's
// picture as NAME.diff.png and NAME.page.png; ok when the mean is at most 2/255, 99% of the
// pixels within 8/255, over at least 2000 pixels (enough of the model to mean something).
async function checkPage(name, q, renderPng) {
  await page.goto(`${base}/index.html?${q}`);
  const ready = await page.evaluate(() => window.primshade.ready.then((r) => r, (e) => ({ error: String(e) })));
  if (ready.error) throw new Error(`${name}: the page failed: ${ready.error}\n${consoleLines.join('\n')}`);
  const r = await comparePage(readFileSync(renderPng));
  if (r.error) throw new Error(`${name}: ${r.error}`);
  writeFileSync(path.join(args.out, `${name}.diff.png`), Buffer.from(r.diff, 'base64'));
  writeFileSync(path.join(args.out, `${name}.page.png`), Buffer.from(r.page, 'base64'));
  const ok = r.mean <= 2 && r.within >= 0.99 && r.compared >= 2000;
  if (!ok) ++failed;
  return { r, ok };
}

const [W, H] = args.size.split('x').map(Number);
try {
  for (const model of args.model) {
    const mname = path.basename(model).replace(/\.[^.]+$/, '');
    const glb = path.join(data, `${mname}.glb`);
    run(args.primshade, ['export', 'gltf', model, '-o', glb, '-q']);
    for (const styleName of args.style) {
      const style = JSON.parse(readFileSync(path.join(args.styles, `${styleName}.json`), 'utf8'));
      style.background = '#ff00ff';  // the outline: a colour no preset shades
      const styleFile = path.join(data, `${styleName}.json`);
      writeFileSync(styleFile, JSON.stringify(style));
      for (const cam of args.camera) {
        const name = `${mname}-${styleName}-${cam.replace(/,/g, '_')}`;
        const renderPng = path.join(args.out, `${name}.render.png`);
        // --no-normal-maps: the page shades the mesh's own normals (docs/web.md: no textures on the web yet).
        run(args.primshade, ['render', model, '-s', styleFile, '--camera', cam, '--size', args.size, '--no-normal-maps', '-o', renderPng, '-q']);
        const q = new URLSearchParams({ model: `/data/${mname}.glb`, style: `/data/${styleName}.json`, camera: cam, size: args.size, ui: '0' });
        const { r, ok } = await checkPage(name, q, renderPng);
        console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}: mean ${(r.mean).toFixed(3)}/255, ${(100 * r.within).toFixed(2)}% within 8/255, ` +
          `max ${r.max}/255 over the model's ${r.compared} pixels away from silhouettes (${(100 * r.edges / r.total).toFixed(1)}% of the image in the silhouette band)`);
      }
    }
  }
  if (args.matcap.length) {
    // A UV sphere, finely tessellated (its normals are the sphere's to within 0.1°).
    const N = 256, M = 128, v = [], n = [], f = [];
    for (let i = 0; i <= M; ++i)
      for (let j = 0; j <= N; ++j) {
        const th = (Math.PI * i) / M, ph = (2 * Math.PI * j) / N;
        const p = [Math.sin(th) * Math.sin(ph), Math.cos(th), Math.sin(th) * Math.cos(ph)];
        v.push(`v ${p.join(' ')}`);
        n.push(`vn ${p.join(' ')}`);
      }
    for (let i = 0; i < M; ++i)
      for (let j = 0; j < N; ++j) {
        const a = i * (N + 1) + j + 1, b = a + N + 1;
        f.push(`f ${a}//${a} ${b}//${b} ${a + 1}//${a + 1}`, `f ${a + 1}//${a + 1} ${b}//${b} ${b + 1}//${b + 1}`);
      }
    const sphere = path.join(data, 'sphere.obj');
    writeFileSync(sphere, [...v, ...n, ...f].join('\n') + '\n');
    run(args.primshade, ['export', 'gltf', sphere, '-o', path.join(data, 'sphere.glb'), '-q']);
    const side = Number(args.size.split('x')[1]);
    for (const styleName of args.matcap) {
      const style = JSON.parse(readFileSync(path.join(args.styles, `${styleName}.json`), 'utf8'));
      style.background = '#ff00ff';
      const styleFile = path.join(data, `${styleName}.json`);
      writeFileSync(styleFile, JSON.stringify(style));
      const name = `matcap-${styleName}`;
      run(args.primshade, ['bake', 'matcap', styleFile, '-o', path.join(data, `${name}.png`), '--size', '512', '-q']);
      const renderPng = path.join(args.out, `${name}.render.png`);
      run(args.primshade, ['render', sphere, '-s', styleFile, '--ortho', '--camera', '0,0,1000', '--size', `${side}x${side}`, '-o', renderPng, '-q']);
      const q = new URLSearchParams({ model: '/data/sphere.glb', style: `/data/${styleName}.json`, matcap: `/data/${name}.png`,
        ortho: '1', camera: '0,0,1000', size: `${side}x${side}`, ui: '0' });
      const { r, ok } = await checkPage(name, q, renderPng);
      console.log(`${ok ? 'ok  ' : 'FAIL'} ${name} (MeshMatcapMaterial with bake matcap vs render): mean ${r.mean.toFixed(3)}/255, ` +
        `${(100 * r.within).toFixed(2)}% within 8/255, max ${r.max}/255 over ${r.compared} pixels away from the outline`);
    }
  }
  if (args.frameTime) {
    const model = args.model[0], mname = path.basename(model).replace(/\.[^.]+$/, '');
    writeFileSync(path.join(data, 'timed.json'), readFileSync(path.join(args.styles, `${args.frameTime}.json`)));
    const q = new URLSearchParams({ model: `/data/${mname}.glb`, style: '/data/timed.json', size: '1280x720', ui: '0' });
    await page.goto(`${base}/index.html?${q}`);
    const ready = await page.evaluate(() => window.primshade.ready);
    const ms = await page.evaluate(() => window.primshade.frameTime(5));
    console.log(`frame time at 1280x720 (${mname}, ${args.frameTime}, ${ready.renderer}): ${ms.toFixed(1)} ms per frame over 5 frames`);
  }
} catch (e) {
  console.error(`compare.mjs: ${e.message}`);
  failed = Math.max(failed, 1);
} finally {
  await browser.close();
  server.close();
  rmSync(userData, { recursive: true, force: true });
  rmSync(data, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
