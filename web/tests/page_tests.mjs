// The viewer page in Debian's Chromium (playwright-core, no browser download):
// no console error, the WebAssembly decode against the native one, the player,
// error view and poser on screen (screenshots checked for the character's
// pixels where its joints project), blending, a scripted drag, and the speed
// of the WebAssembly build beside the native one.
import { writeFileSync, mkdirSync, existsSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { check, assert, run, startViewer } from './harness.mjs';

const kBackground = [0x1d, 0x20, 0x27];  // the scene's background colour (main.js)

// Fraction of `points` (page pixels) with a non-background pixel within
// `radius` in the screenshot.
function coveredFraction(png, points, radius = 3) {
  let covered = 0;
  for (const [x, y] of points) {
    let hit = false;
    for (let dy = -radius; dy <= radius && !hit; ++dy)
      for (let dx = -radius; dx <= radius && !hit; ++dx) {
        const px = Math.round(x) + dx, py = Math.round(y) + dy;
        if (px < 0 || py < 0 || px >= png.width || py >= png.height) continue;
        const i = 4 * (py * png.width + px);
        const d = Math.abs(png.data[i] - kBackground[0]) + Math.abs(png.data[i + 1] - kBackground[1]) + Math.abs(png.data[i + 2] - kBackground[2]);
        hit = d > 60;
      }
    if (hit) ++covered;
  }
  return covered / points.length;
}

// Fraction of pixels of the view (right of the panel) that are background: a blank canvas is 1.
function backgroundFraction(png, left) {
  let background = 0, all = 0;
  for (let y = 0; y < png.height; y += 4)
    for (let x = left; x < png.width; x += 4) {
      const i = 4 * (y * png.width + x);
      const d = Math.abs(png.data[i] - kBackground[0]) + Math.abs(png.data[i + 1] - kBackground[1]) + Math.abs(png.data[i + 2] - kBackground[2]);
      if (d < 12) ++background;
      ++all;
    }
  return background / all;
}

async function screenshotWithJoints(page, out, name) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const joints = await page.evaluate(() => window.wavanim.projectedJoints());
  const buffer = await page.screenshot();
  writeFileSync(join(out, `${name}.png`), buffer);
  const png = PNG.sync.read(buffer);
  // Framed: every joint inside the view (right of the 320 px panel), the character at least a quarter of its height.
  const ys = joints.map(([, y]) => y);
  assert(joints.every(([x, y]) => x >= 320 && x < png.width && y >= 0 && y < png.height), `${name}: joints outside the view`);
  assert(Math.max(...ys) - Math.min(...ys) >= png.height / 4, `${name}: the character is only ${(Math.max(...ys) - Math.min(...ys)).toFixed(0)} px tall`);
  const fraction = coveredFraction(png, joints);
  assert(fraction >= 0.9, `${name}: only ${(100 * fraction).toFixed(0)} % of the ${joints.length} projected joints have the character's pixels`);
  const blank = backgroundFraction(png, 330);
  assert(blank < 0.995, `${name}: the view is blank (${(100 * blank).toFixed(1)} % background)`);
  // The same check must fail away from the character: the pixels are the character's, not everywhere.
  const shifted = joints.map(([x, y]) => [x + 180, y + 500]);
  assert(coveredFraction(png, shifted) < 0.5, `${name}: the screenshot is covered everywhere, not only where the joints are`);
  return joints;
}

// Debian's Chromium, headless, WebGL on SwiftShader (no GPU here), no network of its own.
export function launchChromium() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

export async function openViewer(browser, url, consoleErrors) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.wavanim?.ready === true, null, { timeout: 60000 });
  return page;
}

// Serves `files` with `wavanim view`, starts Chromium, runs fn(browser, url), then stops both.
async function withViewer(wavanim, files, fn) {
  const { url, process: server } = await startViewer(wavanim, files);
  const browser = await launchChromium();
  try {
    await fn(browser, url);
  } finally {
    await browser.close();
    server.kill('SIGTERM');
  }
}

const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];

export async function pageTests(wavanim, fx, out) {
  const shots = join(out, 'screenshots');
  mkdirSync(shots, { recursive: true });
  const speed = {};
  await withViewer(wavanim, [fx.bvh, fx.wclip, fx.svg, fx.report, '--prior', fx.prior], async (browser, url) => {
    const consoleErrors = [];
    let page;
    await check('the page loads the module and the served files with no console error', async () => {
      page = await openViewer(browser, url, consoleErrors);
      const names = await page.evaluate(() => window.wavanim.clipNames());
      assert(names.join() === 'walk.bvh,walk.wclip', `clips ${names}`);
      const statusText = await page.textContent('#status');
      assert(statusText.trim() === '', `status: ${statusText}`);
      assert(consoleErrors.length === 0, `console errors: ${consoleErrors.join('\n')}`);
    });

    await check('the WebAssembly decode of a .wclip equals the native decode within 1e-5', async () => {
      const native = JSON.parse(run(wavanim, ['sample', fx.wclip, '--count', '20']));
      const wasm = await page.evaluate((times) => window.wavanim.sampleWclip('walk.wclip', times), native.times);
      let worst = 0;
      native.positions.forEach((pose, t) => pose.forEach((p, j) => p.forEach((v, k) => { worst = Math.max(worst, Math.abs(v - wasm[t][j][k])); })));
      assert(native.times.length === 20 && native.positions[0].length === native.joints.length, 'native answer has the wrong shape');
      assert(worst <= 1e-5, `largest difference ${worst} m`);
      writeFileSync(join(out, 'decode_native.json'), JSON.stringify(native));
      writeFileSync(join(out, 'decode_wasm.json'), JSON.stringify(wasm));
    });

    await check('player: the clip is drawn where its joints project', async () => {
      await page.evaluate(() => { window.wavanim.select('walk.bvh'); });
      await page.click('#tabs button[data-tab=play]');
      await page.evaluate(() => window.wavanim.pause(0.5));
      await screenshotWithJoints(page, shots, 'player');
    });

    await check('error view: the compressed clip, coloured by its error, and its metrics', async () => {
      await page.click('#tabs button[data-tab=compare]');
      await page.evaluate(() => window.wavanim.pause(0.5));
      const report = await page.evaluate(() => window.wavanim.report());
      assert(report && report.bytes > 0 && Number.isFinite(report.ep_cm) && Number.isFinite(report.max_vv_error_cm), `report ${JSON.stringify(report)}`);
      // walk.bvh is served with walk.wclip, so that is its compressed version; its error is the bake's.
      const bake = JSON.parse(run(wavanim, ['eval', fx.bvh, fx.wclip]));
      assert(Math.abs(report.ep_cm - bake.ep_cm) <= 1e-6 + 1e-3 * bake.ep_cm, `e_p ${report.ep_cm} against wavanim eval's ${bake.ep_cm}`);
      const errors = await page.evaluate(() => window.wavanim.errors());
      assert(errors.length > 0 && errors.every((e) => e >= 0 && e <= 2 * report.max_joint_error_cm + 1e-4), `joint errors ${errors}`);
      await screenshotWithJoints(page, shots, 'error_view');
      // Levels of detail: the resident clip's keys alone (LOD 1) are coarser than the whole clip.
      const lods = report.levels_of_detail;
      assert(lods.length === 2 && lods[1].mean_joint_error_cm > lods[0].mean_joint_error_cm, `levels of detail ${JSON.stringify(lods)}`);
      assert((await page.$$eval('#lod option', (o) => o.length)) === 2, 'the level-of-detail selector does not list both levels');
      await page.selectOption('#lod', '1');
      const coarse = await page.evaluate(() => window.wavanim.errors());
      assert(Math.max(...coarse) > Math.max(...errors), `LOD 1's largest joint error ${Math.max(...coarse)} cm is not above LOD 0's ${Math.max(...errors)} cm`);
      await page.selectOption('#lod', '0');
    });

    await check('blending: weight 0 is the first pose, weight 1 (whole body) the second', async () => {
      const [a, b, w0, w1, half] = await page.evaluate(() => {
        const v = window.wavanim.viewer;
        const id = v.clips[0].info.id;
        const copy = (x) => Array.from(x);
        return [copy(v.session.sourcePositions(id, 0.2)), copy(v.session.sourcePositions(id, 0.9)), copy(v.session.blend(id, id, 0.2, 0.9, 0, 0)),
          copy(v.session.blend(id, id, 0.2, 0.9, 1, 0)), copy(v.session.blend(id, id, 0.2, 0.9, 0.5, 1))];
      });
      const diff = (x, y) => Math.max(...x.map((v, i) => Math.abs(v - y[i])));
      assert(diff(a, w0) < 1e-4 && diff(b, w1) < 1e-4, `weight 0: ${diff(a, w0)}, weight 1: ${diff(b, w1)}`);
      assert(diff(half, a) > 1e-3 && diff(half, b) > 1e-3, 'the upper-body blend at 0.5 equals one of its inputs');
      await page.click('#tabs button[data-tab=blend]');
    });

    await check('crowd: characters sampled and drawn, the cost shown', async () => {
      await page.click('#tabs button[data-tab=crowd]');
      for (const count of [1000, 10000]) {
        const costs = [];
        for (let i = 0; i < 5; ++i) costs.push(await page.evaluate((n) => window.wavanim.crowd(n), count));
        assert(costs.every((c) => c.characters === count && c.per_character_us > 0), `crowd ${JSON.stringify(costs)}`);
        const native = JSON.parse(run(wavanim, ['sample', fx.wclip, '--crowd', String(count), '--frames', '20']));
        const wasm = await page.evaluate((n) => window.wavanim.crowdTiming('walk.wclip', n, 20), count);
        speed[`crowd_${count}_per_character_us`] = { wasm, native: native.sample_us_per_character };
      }
      const text = await page.textContent('#crowd-stats');
      assert(/10000 characters: sampling/.test(text), `crowd stats: ${text}`);
      await page.evaluate(() => window.wavanim.crowd(100));
    });

    await check('reports: the rd plot as a picture and the bake report as a table', async () => {
      await page.click('#tabs button[data-tab=reports]');
      const [images, rows] = await page.evaluate(() => [document.querySelectorAll('#reports img').length, document.querySelectorAll('#reports table tr').length]);
      assert(images === 1 && rows > 3, `${images} pictures, ${rows} table rows`);
      const loaded = await page.evaluate(() => new Promise((resolve) => {
        const img = document.querySelector('#reports img');
        if (img.complete) resolve(img.naturalWidth);
        else img.onload = () => resolve(img.naturalWidth);
      }));
      assert(loaded > 0, 'the SVG did not render');
    });

    await check('poser: a click pins the foot; a drag takes the hand to within 1 mm, the pin within 1 mm', async () => {
      await page.click('#tabs button[data-tab=pose]');
      await page.evaluate(() => window.wavanim.pause(0));
      // The fixture's prior is of one synthetic walk, far narrower than a prior of many people: at weight 1
      // it outweighs the pin. The slider sets 0.1 (log scale), as a user posing beyond the data would.
      await page.fill('#prior-weight', '-1');
      await page.dispatchEvent('#prior-weight', 'input');
      assert((await page.textContent('#prior-weight-label')) === '0.10', 'the prior weight slider did not set 0.10');
      const names = await page.evaluate(() => window.wavanim.poserJoints());
      const find = (candidates) => names.findIndex((n) => candidates.includes(n));
      const hand = find(['LeftHand', 'lhand', 'lHand', 'lwrist']), foot = find(['RightFoot', 'rfoot', 'rFoot']), head = find(['Head', 'head']);
      assert(hand >= 0 && foot >= 0 && head >= 0, `no hand, foot or head in ${names}`);
      let pixels = await page.evaluate(() => window.wavanim.projectedJoints());
      // Click the foot: a pin.
      await page.mouse.click(pixels[foot][0], pixels[foot][1]);
      const pins = await page.evaluate(() => window.wavanim.pins());
      assert(pins.length === 1 && pins[0][0] === foot, `pins after the click: ${JSON.stringify(pins)}`);
      const pinned = pins[0][1];
      // Drag the hand half way to the head (a reach the pinned body can make) in 15 moves.
      pixels = await page.evaluate(() => window.wavanim.projectedJoints());
      const [x0, y0] = pixels[hand];
      const [x1, y1] = [(x0 + pixels[head][0]) / 2, (y0 + pixels[head][1]) / 2];
      assert(Math.hypot(x1 - x0, y1 - y0) > 50, `the drag is only ${Math.hypot(x1 - x0, y1 - y0)} px`);
      await page.mouse.move(x0, y0);
      await page.mouse.down();
      await page.mouse.move(x1, y1, { steps: 15 });
      await page.mouse.up();
      const target = await page.evaluate(() => window.wavanim.dragTarget());
      const after = await page.evaluate(() => window.wavanim.poserPositions());
      const distance = (p, q) => Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
      assert(target, 'no drag target recorded');
      const handMiss = distance(after[hand], target), pinMiss = distance(after[foot], pinned);
      speed.drag_hand_miss_mm = 1000 * handMiss;
      speed.drag_pin_miss_mm = 1000 * pinMiss;
      assert(handMiss <= 1e-3, `the hand is ${(1000 * handMiss).toFixed(2)} mm from the drag target`);
      assert(pinMiss <= 1e-3, `the pinned foot moved ${(1000 * pinMiss).toFixed(2)} mm`);
      await screenshotWithJoints(page, shots, 'poser');
    });

    await check('speed: WebAssembly sampling and cold solves beside the native figures', async () => {
      const wasm = await page.evaluate(() => window.wavanim.timeSampling('walk.wclip', 20000));
      const native = JSON.parse(run(wavanim, ['sample', fx.wclip, '--timing', '20000']));
      speed.sample_forward_ns = { wasm: wasm.forward_ns, native: native.forward_ns, ratio: wasm.forward_ns / native.forward_ns };
      speed.sample_random_ns = { wasm: wasm.random_ns, native: native.random_ns, ratio: wasm.random_ns / native.random_ns };
      const cold = [];
      for (let i = 0; i < 15; ++i) cold.push((await page.evaluate(() => window.wavanim.coldSolveTypical(3))).ms);
      speed.poser_cold_solve_ms = { median: median(cold), max: Math.max(...cold) };
      assert(Number.isFinite(wasm.forward_ns) && wasm.forward_ns > 0 && native.forward_ns > 0, 'no timing');
      console.log(`       sampling per pose, forward: WebAssembly ${wasm.forward_ns.toFixed(0)} ns, native ${native.forward_ns.toFixed(0)} ns (x${speed.sample_forward_ns.ratio.toFixed(2)})`);
      console.log(`       sampling per pose, random:  WebAssembly ${wasm.random_ns.toFixed(0)} ns, native ${native.random_ns.toFixed(0)} ns (x${speed.sample_random_ns.ratio.toFixed(2)})`);
      for (const count of [1000, 10000]) {
        const c = speed[`crowd_${count}_per_character_us`];
        console.log(`       crowd of ${count}, sampling per character: WebAssembly ${c.wasm.toFixed(2)} us, native ${c.native.toFixed(2)} us (x${(c.wasm / c.native).toFixed(2)})`);
      }
      console.log(`       poser cold solve (3 starts; feet pinned, hand dragged): median ${speed.poser_cold_solve_ms.median.toFixed(2)} ms, max ${speed.poser_cold_solve_ms.max.toFixed(2)} ms`);
    });

    await check('a dropped file that does not parse gives the reader\'s error; the page goes on', async () => {
      await page.evaluate(() => {
        const transfer = new DataTransfer();
        transfer.items.add(new File(['HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 nan\n'], 'bad.bvh'));
        document.body.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true, cancelable: true }));
      });
      await page.waitForFunction(() => document.getElementById('status').textContent.includes('bad.bvh'), null, { timeout: 10000 });
      const text = await page.textContent('#status');
      assert(/bad\.bvh:4: .*finite/.test(text), `status: ${text}`);
      const names = await page.evaluate(() => window.wavanim.clipNames());
      assert(names.join() === 'walk.bvh,walk.wclip', `clips after the bad drop: ${names}`);
      await page.click('#tabs button[data-tab=play]');
      await page.evaluate(() => window.wavanim.pause(1.0));
      await screenshotWithJoints(page, shots, 'after_bad_drop');
    });

    await check('no console error in the whole session', async () => {
      assert(consoleErrors.length === 0, `console errors: ${consoleErrors.join('\n')}`);
    });
  });
  writeFileSync(join(out, 'speed.json'), JSON.stringify(speed, null, 2));
}

// A skinned glTF of boxes on the walk's glTF skeleton (skinned_fixture.mjs),
// skinned by walk.bvh: a skeleton of Euler channels against the glTF's
// quaternions, so the page retargets the BVH onto the mesh's skeleton. Each
// box's centre must land on its joint.
export async function meshTests(wavanim, fx, out) {
  await withViewer(wavanim, [fx.bvh, fx.boxes], async (browser, url) => {
    const consoleErrors = [];
    const page = await openViewer(browser, url, consoleErrors);
    await check('skinned glTF: the mesh follows another skeleton\'s clip through retargeting, each box on its joint', async () => {
      await page.evaluate(() => window.wavanim.select('walk.bvh'));
      await page.selectOption('#mesh', { label: 'walk_boxes.glb' });
      await page.evaluate(() => window.wavanim.pause(0.7));
      const status = await page.textContent('#status');
      assert(status.trim() === '', `status: ${status}`);
      const [boxes, joints, meshJoints, bvhJoints] = await page.evaluate(() => {
        const v = window.wavanim.viewer;
        const mesh = v.clips.find((c) => c.name === 'walk_boxes.glb'), bvh = v.clips.find((c) => c.name === 'walk.bvh');
        return [Array.from(v.session.skinnedVertices(mesh.info.id, 0, bvh.info.id, 0.7)), Array.from(v.session.sourcePositions(bvh.info.id, 0.7)),
          mesh.info.joints.map((j) => j.name), bvh.info.joints.map((j) => j.name)];
      });
      assert(boxes.length === meshJoints.length * 8 * 3, `${boxes.length / 3} vertices for ${meshJoints.length} joints`);
      let worst = 0;
      meshJoints.forEach((name, j) => {
        const k = bvhJoints.indexOf(name);
        assert(k >= 0, `joint ${name} of the mesh is not in the BVH`);
        for (let a = 0; a < 3; ++a) {
          let centre = 0;
          for (let v = 0; v < 8; ++v) centre += boxes[3 * (8 * j + v) + a] / 8;
          worst = Math.max(worst, Math.abs(centre - joints[3 * k + a]));
        }
      });
      assert(worst < 1e-3, `a box is ${(1000 * worst).toFixed(2)} mm from its joint`);
      await screenshotWithJoints(page, join(out, 'screenshots'), 'mesh_retargeted');
      assert(consoleErrors.length === 0, `console errors: ${consoleErrors.join('\n')}`);
    });
    await check('the page\'s bake is the tool\'s: the same bytes and errors as `wavanim bake` at the defaults', async () => {
      await page.selectOption('#mesh', '');
      await page.click('#tabs button[data-tab=compare]');
      await page.waitForFunction(() => window.wavanim.report()?.bake_ms > 0, null, { timeout: 120000 });
      const report = await page.evaluate(() => window.wavanim.report());
      const native = JSON.parse(readFileSync(fx.report, 'utf8'));
      assert(report.bytes === statSync(fx.wclip).size, `the page baked ${report.bytes} bytes, wavanim bake ${statSync(fx.wclip).size}`);
      // The same asset; its mean error summed in another order by the other compiler: equal to 1e-12.
      assert(Math.abs(report.ep_cm - native.ep_cm) <= 1e-12 * native.ep_cm && Math.abs(report.max_vv_error_cm - native.max_vv_error_cm) <= 1e-12 * native.max_vv_error_cm,
        `e_p ${report.ep_cm} / ${native.ep_cm}, max vv ${report.max_vv_error_cm} / ${native.max_vv_error_cm}`);
    });
  });
}

// With ../shared/data: a skinned glTF (the Khronos CesiumMan) played on its
// mesh, a clip whose skeleton the mesh's names do not pair with refused with
// the retargeter's reason, and a CMU ASF/AMC capture (the .amc finds its .asf
// beside it, as natively).
export async function dataTests(wavanim, data, fx, out) {
  const glb = join(data, 'gltf', 'CesiumMan', 'CesiumMan.glb');
  const asf = join(data, 'cmu-amc', '01', '01.asf'), amc = join(data, 'cmu-amc', '01', '01_01.amc');
  if (![glb, asf, amc].every(existsSync)) {
    console.log(`[SKIP] skinned mesh and ASF/AMC: ${glb} or ${amc} is not there (the data tests need ../shared/data or $WAVANIM_DATA)`);
    return;
  }
  await withViewer(wavanim, [glb, fx.bvh, asf, amc], async (browser, url) => {
    const consoleErrors = [];
    const page = await openViewer(browser, url, consoleErrors);
    await check('skinned glTF: the mesh is drawn, skinned by its own animation', async () => {
      await page.evaluate(() => window.wavanim.select('CesiumMan.glb'));
      assert((await page.inputValue('#mesh')) === '0', 'the skinned clip does not show its own mesh');
      await page.evaluate(() => window.wavanim.pause(0.6));
      await screenshotWithJoints(page, join(out, 'screenshots'), 'mesh');
      const vertices = await page.evaluate(() => Array.from(window.wavanim.viewer.session.skinnedVertices(0, 0, 0, 0.6)));
      const rest = await page.evaluate(() => Array.from(window.wavanim.viewer.session.skinnedVertices(0, 0, 0, 0.0)));
      assert(vertices.length > 300 && vertices.every(Number.isFinite), `${vertices.length} skinned coordinates`);
      assert(vertices.some((v, i) => Math.abs(v - rest[i]) > 0.01), 'the mesh does not move with the animation');
    });
    await check('skinned glTF: a clip the mesh cannot be paired with is refused with the reason', async () => {
      await page.evaluate(() => window.wavanim.select('walk.bvh'));
      await page.selectOption('#mesh', { label: 'CesiumMan.glb' });
      await page.evaluate(() => window.wavanim.pause(0.5));
      const text = await page.textContent('#status');
      assert(/CesiumMan\.glb on walk\.bvh: retarget: .*hips/.test(text), `status: ${text}`);
    });
    await check('ASF/AMC: a CMU capture plays on its skeleton', async () => {
      await page.selectOption('#mesh', '');
      await page.evaluate(() => window.wavanim.select('01_01.amc'));
      const info = await page.evaluate(() => window.wavanim.viewer.current.info);
      const native = JSON.parse(run(wavanim, ['inspect', amc]));
      assert(info.format === 'asf/amc' && info.frames === native.frames && info.joints.length === native.joints,
        `the page read ${info.frames} frames, ${info.joints.length} joints; wavanim inspect ${native.frames}, ${native.joints}`);
      await page.evaluate(() => window.wavanim.pause(1.0));
      await screenshotWithJoints(page, join(out, 'screenshots'), 'asf_amc');
      assert(consoleErrors.length === 0, `console errors: ${consoleErrors.join('\n')}`);
    });
  });
}
