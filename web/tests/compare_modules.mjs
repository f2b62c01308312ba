// Two builds of the viewer's module against each other (docs/benchmarks.md#viewer):
//   node web/tests/compare_modules.mjs PAGE_A PAGE_B [--rounds 30]
// PAGE_A and PAGE_B are built pages (BUILD/share/wavanim/web, or a copy with
// another build's wavanim_viewer.js/.wasm). Both open in one browser on the
// demo walk's .wclip; per round, alternately, 20 000 sampled poses in each.
// Prints the medians and the median per-round ratio A / B, forward and random.
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { run, startViewer } from './harness.mjs';
import { launchChromium, openViewer } from './page_tests.mjs';

const args = process.argv.slice(2);
const [pageA, pageB] = args.filter((a, i) => !a.startsWith('--') && args[i - 1] !== '--rounds').map((p) => resolve(p));
const rounds = args.includes('--rounds') ? Number(args[args.indexOf('--rounds') + 1]) : 30;
if (!pageA || !pageB) {
  console.error('usage: node web/tests/compare_modules.mjs PAGE_A PAGE_B [--rounds N]');
  process.exit(2);
}
const wavanim = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'build/release/bake/wavanim');
const dir = mkdtempSync(join(tmpdir(), 'wavanim-modules-'));
run(wavanim, ['demo', '--export-only', '--output-dir', dir]);
run(wavanim, ['bake', join(dir, 'walk.bvh'), '-o', join(dir, 'walk.wclip'), '--quiet']);
const serve = (page) => startViewer(wavanim, [join(dir, 'walk.bvh'), join(dir, 'walk.wclip'), '--web', page]);
const [a, b] = [await serve(pageA), await serve(pageB)];
const browser = await launchChromium();
try {
  const pages = [await openViewer(browser, a.url, []), await openViewer(browser, b.url, [])];
  const figures = { a: { forward: [], random: [] }, b: { forward: [], random: [] }, ratio: { forward: [], random: [] } };
  for (let r = 0; r < rounds; ++r) {
    const [x, y] = [await pages[0].evaluate(() => window.wavanim.timeSampling('walk.wclip', 20000)), await pages[1].evaluate(() => window.wavanim.timeSampling('walk.wclip', 20000))];
    for (const k of ['forward', 'random']) {
      figures.a[k].push(x[`${k}_ns`]);
      figures.b[k].push(y[`${k}_ns`]);
      figures.ratio[k].push(x[`${k}_ns`] / y[`${k}_ns`]);
    }
  }
  const median = (v) => [...v].sort((p, q) => p - q)[Math.floor(v.length / 2)];
  const summary = (f) => ({ forward: median(f.forward), random: median(f.random) });
  console.log(JSON.stringify({ rounds, a_ns: summary(figures.a), b_ns: summary(figures.b), ratio_a_over_b: summary(figures.ratio) }, null, 2));
} finally {
  await browser.close();
  a.process.kill('SIGTERM');
  b.process.kill('SIGTERM');
}
