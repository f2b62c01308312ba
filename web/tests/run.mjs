// The browser viewer's tests (docs/viewer.md#tests), run by scripts/test.sh:
//   node web/tests/run.mjs --wavanim BUILD/bake/wavanim --out BUILD/web-test
// Makes its own clips with the tool (the demo walk, baked; a prior trained on
// it), then the server tests and the page tests in Debian's Chromium.
// Screenshots, the two decodes and the speed figures are left in --out.
import { mkdirSync, writeFileSync, rmSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { results, run } from './harness.mjs';
import { serverTests } from './server_tests.mjs';
import { pageTests, meshTests, dataTests } from './page_tests.mjs';
import { writeSkinnedWalk } from './skinned_fixture.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const repository = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const wavanim = resolve(option('--wavanim', join(repository, 'build/release/bake/wavanim')));
const out = resolve(option('--out', join(repository, 'build/release/web-test')));
rmSync(out, { recursive: true, force: true });
const dir = join(out, 'fixtures');
mkdirSync(dir, { recursive: true });

// Fixtures: the demo's walk (BVH and glTF), its bake, a prior trained on it,
// a plot and a report.
run(wavanim, ['demo', '--output-dir', dir]);
const fx = {
  dir,
  bvh: join(dir, 'walk.bvh'),
  wclip: join(dir, 'walk.wclip'),
  prior: join(dir, 'walk.wprior'),
  svg: join(dir, 'basis.svg'),
  report: join(dir, 'bake_report.json'),
  unknown: join(dir, 'notes.txt'),
  boxes: join(dir, 'walk_boxes.glb'),
};
run(wavanim, ['bake', fx.bvh, '-o', fx.wclip, '--report', fx.report]);
run(wavanim, ['train-prior', fx.bvh, '-o', fx.prior, '--components', '3', '--factors', '4', '--no-held-out', '--limit-margin', '0.5']);
run(wavanim, ['wavelet-basis', '-o', fx.svg]);
writeFileSync(fx.unknown, 'not a clip\n');
writeSkinnedWalk(join(dir, 'walk.glb'), fx.boxes);

await serverTests(wavanim, fx);
await pageTests(wavanim, fx, out);
await meshTests(wavanim, fx, out);
await dataTests(wavanim, resolve(process.env.WAVANIM_DATA ?? join(repository, '../shared/data')), fx, out);

const failed = results.filter((r) => !r.ok);
console.log(`${results.length - failed.length} of ${results.length} viewer tests passed; screenshots and figures in ${out}`);
process.exit(failed.length ? 1 : 0);
