// Bundles the viewer's page into OUT (scripts/build_web.sh): viewer.js (src/
// and three.js), index.html and viewer.css. The WebAssembly module
// (wavanim_viewer.js/.wasm) is built by emscripten and copied beside them.
import { build } from 'esbuild';
import { copyFileSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUT_DIR');
  process.exit(2);
}
await build({
  entryPoints: [join(here, 'src/main.js')],
  bundle: true,
  format: 'esm',
  target: 'es2020',
  minify: true,
  legalComments: 'none',
  external: ['./wavanim_viewer.js'],
  outfile: join(out, 'viewer.js'),
  logLevel: 'warning',
});
for (const file of ['index.html', 'viewer.css']) copyFileSync(join(here, file), join(out, file));
