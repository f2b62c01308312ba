// Mouse control of the MAP poser: a click on a joint pins it where it is (a
// fixed constraint); a drag moves it on the screen (a screen-space point
// constraint at the pointer) at the depth it had when grabbed (a depth
// constraint), docs/poser.md#constraints. Each move is a warm solve from the
// pose before; releasing the joint solves once more to convergence.
import * as THREE from 'three';

const kPickPixels = 14;
const kClickPixels = 3;
// Pins and the drag weigh 100 times the poser's defaults (fixed: 10 per cm²;
// point: 1 per pixel²; depth: 1 per cm²): in an editor they mean "here",
// and the prior decides only what they leave free (a pose 1 mm off a pin
// costs about what the prior of many people pays for an unusual pose).
const kPinWeight = 100;
const kDragWeight = 100;

export class PoserController {
  // view: { camera, root, canvas, positions() (model-space xyz), jointNames, solve(request) -> result, onChange() }
  constructor(view) {
    this.view = view;
    this.pins = new Map();  // joint -> [x, y, z] model space
    this.drag = null;
    this.priorWeight = 1;
    this.lastResult = null;
  }

  // The camera as the poser sees it: model space (the root group's frame) to window pixels, y up.
  cameraRequest() {
    const { camera, root, canvas } = this.view;
    camera.updateMatrixWorld();
    root.updateMatrixWorld();
    const vp = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse).multiply(root.matrixWorld);
    return { view_projection: Array.from(vp.elements), viewport: [0, 0, canvas.clientWidth, canvas.clientHeight] };
  }

  // Window pixels (CSS, y down) of a model-space point, and its clip-space w (the depth).
  project(p) {
    const { view_projection: m, viewport } = this.cameraRequest();
    const v = new THREE.Vector4(p[0], p[1], p[2], 1).applyMatrix4(new THREE.Matrix4().fromArray(m));
    return { x: (v.x / v.w + 1) / 2 * viewport[2], y: (1 - v.y / v.w) / 2 * viewport[3], depth: v.w };
  }

  // The model-space point at window pixel (x, y down) and clip-space w = depth.
  unproject(x, y, depth) {
    const { view_projection: m, viewport } = this.cameraRequest();
    const inverse = new THREE.Matrix4().fromArray(m).invert();
    const ndc = [2 * x / viewport[2] - 1, 1 - 2 * y / viewport[3]];
    // Clip coordinates (ndc * w, z, w) for two z on the ray; w is linear along it in clip space.
    const a = new THREE.Vector4(ndc[0], ndc[1], -1, 1).applyMatrix4(inverse);
    const b = new THREE.Vector4(ndc[0], ndc[1], 1, 1).applyMatrix4(inverse);
    const pa = new THREE.Vector3(a.x / a.w, a.y / a.w, a.z / a.w), pb = new THREE.Vector3(b.x / b.w, b.y / b.w, b.z / b.w);
    const fm = new THREE.Matrix4().fromArray(m);
    const wa = new THREE.Vector4(pa.x, pa.y, pa.z, 1).applyMatrix4(fm).w, wb = new THREE.Vector4(pb.x, pb.y, pb.z, 1).applyMatrix4(fm).w;
    const s = (depth - wa) / (wb - wa);
    return pa.lerp(pb, s).toArray();
  }

  jointAt(x, y) {
    const xyz = this.view.positions();
    let best = -1, bestDistance = kPickPixels;
    for (let j = 0; j < xyz.length / 3; ++j) {
      const p = this.project([xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]]);
      const d = Math.hypot(p.x - x, p.y - y);
      if (d < bestDistance) [best, bestDistance] = [j, d];
    }
    return best;
  }

  // The constraints in `wavanim pose`'s format (docs/poser.md#constraint-files), joints by name.
  constraints() {
    const name = (j) => this.view.jointNames[j];
    const list = [...this.pins].map(([joint, target]) => ({ type: 'fixed', joint: name(joint), target, weight: kPinWeight }));
    if (this.drag && this.drag.moved) {
      const { viewport } = this.cameraRequest();
      list.push({ type: 'point', space: 'screen', joint: name(this.drag.joint), target: [this.drag.x, viewport[3] - this.drag.y], weight: kDragWeight });
      list.push({ type: 'depth', joint: name(this.drag.joint), depth: this.drag.depth, weight: kDragWeight });
    }
    return list;
  }

  // A request for the poser: the constraint file of `wavanim pose` plus the page's starts and iterations.
  request(constraints, { starts = 0, maxIterations = 20 } = {}) {
    return { camera: this.cameraRequest(), weights: { prior: this.priorWeight }, constraints, starts, max_iterations: maxIterations };
  }

  solve(settings = {}) {
    const result = this.view.solve(this.request(this.constraints(), settings));
    this.lastResult = result;
    this.view.onChange();
    return result;
  }

  // The 3D point the dragged joint is being moved to (model space), or null.
  dragTarget() {
    return this.drag && this.drag.moved ? this.unproject(this.drag.x, this.drag.y, this.drag.depth) : null;
  }

  pointerDown(x, y) {
    const joint = this.jointAt(x, y);
    if (joint < 0) return false;
    const xyz = this.view.positions();
    const p = this.project([xyz[3 * joint], xyz[3 * joint + 1], xyz[3 * joint + 2]]);
    this.drag = { joint, x, y, startX: x, startY: y, depth: p.depth, moved: false };
    return true;
  }

  pointerMove(x, y) {
    if (!this.drag) return;
    this.drag.x = x;
    this.drag.y = y;
    if (!this.drag.moved && Math.hypot(x - this.drag.startX, y - this.drag.startY) < kClickPixels) return;
    this.drag.moved = true;
    this.solve();
  }

  pointerUp() {
    if (!this.drag) return;
    const { joint, moved } = this.drag;
    if (moved) {
      this.solve({ maxIterations: 100 });
      this.lastTarget = this.dragTarget();
    } else if (this.pins.has(joint)) {
      this.pins.delete(joint);
    } else {
      const xyz = this.view.positions();
      this.pins.set(joint, [xyz[3 * joint], xyz[3 * joint + 1], xyz[3 * joint + 2]]);
    }
    this.drag = null;
    this.view.onChange();
  }
}
