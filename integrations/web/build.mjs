// Bundles the viewer (src/main.js with three.js from node_modules and the exported look)
// into OUT_DIR: index.html, viewer.css, viewer.js. Nothing is fetched at run time.
//   node build.mjs OUT_DIR LOOK_DIR [NODE_MODULES_DIR]
// LOOK_DIR holds look_es.glsl and look_es.json (`primshade export glsl --es --uniforms`).
import { copyFileSync, mkdirSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const [outDir, lookDir, nodeModules] = process.argv.slice(2);
if (!outDir || !lookDir) {
  console.error('usage: node build.mjs OUT_DIR LOOK_DIR [NODE_MODULES_DIR]');
  process.exit(2);
}
// esbuild comes from NODE_MODULES_DIR (the build folder's `npm ci`), not from a node_modules
// beside this file: a bare `import 'esbuild'` resolves from the source folder, which a fresh
// checkout does not have.
const modules = nodeModules ? path.resolve(nodeModules) : path.join(here, 'node_modules');
const { build } = createRequire(import.meta.url)(path.join(modules, 'esbuild'));
mkdirSync(outDir, { recursive: true });
await build({
  entryPoints: [path.join(here, 'src/main.js')],
  bundle: true,
  format: 'esm',
  target: 'es2022',
  minify: true,
  legalComments: 'eof',
  outfile: path.join(outDir, 'viewer.js'),
  loader: { '.glsl': 'text' },
  alias: { 'primshade-look': path.resolve(lookDir) },
  nodePaths: [modules],
  logLevel: 'warning',
});
for (const f of ['index.html', 'viewer.css']) copyFileSync(path.join(here, f), path.join(outDir, f));
console.log(`web viewer: ${outDir}`);
