// The crowd: every character's bones as one line set, the characters on a
// grid, each held in place (its root's horizontal motion removed).
import * as THREE from 'three';

export class CrowdView {
  constructor(parent, parents, upAxis, spacing) {
    this.parents = parents;
    this.bones = parents.map((p, j) => [p, j]).filter(([p]) => p >= 0);
    this.horizontal = [0, 1, 2].filter((a) => a !== upAxis);
    this.spacing = spacing;
    this.lines = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x9fc5ff }));
    this.lines.frustumCulled = false;
    parent.add(this.lines);
    this.count = 0;
  }

  setPositions(xyz, count) {
    const n = this.parents.length;
    const size = count * this.bones.length * 6;
    let attribute = this.lines.geometry.attributes.position;
    if (!attribute || attribute.array.length !== size) {
      attribute = new THREE.BufferAttribute(new Float32Array(size), 3);
      attribute.setUsage(THREE.DynamicDrawUsage);
      this.lines.geometry.setAttribute('position', attribute);
    }
    const columns = Math.ceil(Math.sqrt(count));
    const [h0, h1] = this.horizontal;
    const out = attribute.array;
    let o = 0;
    for (let c = 0; c < count; ++c) {
      const base = c * n * 3;
      const shift = [0, 0, 0];
      shift[h0] = (c % columns - (columns - 1) / 2) * this.spacing - xyz[base + h0];
      shift[h1] = (Math.floor(c / columns) - (columns - 1) / 2) * this.spacing - xyz[base + h1];
      for (const [p, j] of this.bones) {
        for (let k = 0; k < 3; ++k) out[o + k] = xyz[base + 3 * p + k] + shift[k];
        for (let k = 0; k < 3; ++k) out[o + 3 + k] = xyz[base + 3 * j + k] + shift[k];
        o += 6;
      }
    }
    attribute.needsUpdate = true;
    this.count = count;
  }

  set visible(v) { this.lines.visible = v; }

  dispose() {
    this.lines.parent?.remove(this.lines);
    this.lines.geometry.dispose();
    this.lines.material.dispose();
  }
}
