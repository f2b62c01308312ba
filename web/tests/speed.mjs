// The viewer's speed against the native build, measured on purpose (not in
// the test suite; docs/benchmarks.md#viewer):
//   node web/tests/speed.mjs [--wavanim BUILD/bake/wavanim] [--rounds N] [--prior P.wprior]
// Per round, alternately, one sampled pose of the demo walk's .wclip in
// WebAssembly (in the page) and natively (`wavanim sample --timing`, the same
// code), 20 000 calls each; then the crowd (in the page and `wavanim sample
// --crowd`, the same code again) and the poser's cold solve in the page (3
// starts; both feet pinned, the left hand dragged 40 px at its depth). Prints medians and the WebAssembly / native ratios as JSON.
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { run, startViewer } from './harness.mjs';
import { launchChromium, openViewer } from './page_tests.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const wavanim = resolve(option('--wavanim', join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'build/release/bake/wavanim')));
const rounds = Number(option('--rounds', '10'));
const dir = mkdtempSync(join(tmpdir(), 'wavanim-speed-'));
run(wavanim, ['demo', '--output-dir', dir]);
const wclip = join(dir, 'walk.wclip');
// The poser's prior: --prior, else one trained on the walk as the tests train theirs.
const prior = option('--prior', join(dir, 'walk.wprior'));
if (!args.includes('--prior'))
  run(wavanim, ['train-prior', join(dir, 'walk.bvh'), '-o', prior, '--components', '3', '--factors', '4', '--no-held-out', '--limit-margin', '0.5', '--quiet']);

const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const quantile = (v, q) => [...v].sort((a, b) => a - b)[Math.min(v.length - 1, Math.floor(q * v.length))];
const { url, process: server } = await startViewer(wavanim, [join(dir, 'walk.bvh'), wclip, '--prior', prior]);
const browser = await launchChromium();
try {
  const page = await openViewer(browser, url, []);
  const wasm = { forward: [], random: [] }, native = { forward: [], random: [] }, ratio = { forward: [], random: [] };
  for (let r = 0; r < rounds; ++r) {
    const w = await page.evaluate(() => window.wavanim.timeSampling('walk.wclip', 20000));
    const n = JSON.parse(run(wavanim, ['sample', wclip, '--timing', '20000']));
    for (const k of ['forward', 'random']) {
      wasm[k].push(w[`${k}_ns`]);
      native[k].push(n[`${k}_ns`]);
      ratio[k].push(w[`${k}_ns`] / n[`${k}_ns`]);
    }
  }
  await page.click('#tabs button[data-tab=crowd]');
  const crowd = {};
  for (const count of [1000, 10000]) {
    const wasm = [], native = [], ratio = [];
    for (let r = 0; r < rounds; ++r) {
      wasm.push(await page.evaluate((c) => window.wavanim.crowdTiming('walk.wclip', c, 20), count));
      native.push(JSON.parse(run(wavanim, ['sample', wclip, '--crowd', String(count), '--frames', '20'])).sample_us_per_character);
      ratio.push(wasm[r] / native[r]);
    }
    crowd[count] = { wasm: median(wasm), native: median(native), ratio: median(ratio) };
  }
  await page.click('#tabs button[data-tab=pose]');
  const cold = [];
  const iterations = [];
  for (let i = 0; i < 100; ++i) {
    const r = await page.evaluate(() => window.wavanim.coldSolveTypical(3));
    cold.push(r.ms);
    iterations.push(r.iterations);
  }
  const isolated = await page.evaluate(() => window.crossOriginIsolated);
  console.log(JSON.stringify({
    rounds,
    cross_origin_isolated: isolated,
    sample_forward_ns: { wasm: median(wasm.forward), native: median(native.forward), ratio: median(ratio.forward) },
    sample_random_ns: { wasm: median(wasm.random), native: median(native.random), ratio: median(ratio.random) },
    crowd_per_character_us: crowd,
    poser_cold_solve_ms: { median: median(cold), p90: quantile(cold, 0.9), max: Math.max(...cold), iterations: median(iterations) },
  }, null, 2));
} finally {
  await browser.close();
  server.kill('SIGTERM');
}
