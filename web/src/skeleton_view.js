// A skeleton drawn as joint spheres (one instanced mesh) and bone lines,
// from model-space joint positions (x, y, z per joint) the module samples.
import * as THREE from 'three';

export class SkeletonView {
  constructor(parent, parents, { radius, color = 0xdddddd, boneColor = 0x8899aa }) {
    this.parents = parents;
    this.group = new THREE.Group();
    parent.add(this.group);
    const n = parents.length;
    this.joints = new THREE.InstancedMesh(new THREE.SphereGeometry(radius, 12, 8), new THREE.MeshStandardMaterial({ roughness: 0.6 }), n);
    this.joints.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    this.baseColor = new THREE.Color(color);
    for (let j = 0; j < n; ++j) this.joints.setColorAt(j, this.baseColor);
    this.group.add(this.joints);
    this.bones = parents.map((p, j) => [p, j]).filter(([p]) => p >= 0);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(this.bones.length * 6), 3));
    this.lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: boneColor }));
    this.lines.frustumCulled = false;
    this.joints.frustumCulled = false;
    this.group.add(this.lines);
    this.positions = new Float32Array(n * 3);
    this.matrix = new THREE.Matrix4();
  }

  // xyz: positions (copied); offset: added to each joint (model space).
  setPositions(xyz, offset = [0, 0, 0]) {
    const n = this.parents.length;
    for (let i = 0; i < n * 3; ++i) this.positions[i] = xyz[i] + offset[i % 3];
    for (let j = 0; j < n; ++j) {
      this.matrix.makeTranslation(this.positions[3 * j], this.positions[3 * j + 1], this.positions[3 * j + 2]);
      this.joints.setMatrixAt(j, this.matrix);
    }
    this.joints.instanceMatrix.needsUpdate = true;
    const line = this.lines.geometry.attributes.position;
    this.bones.forEach(([p, j], b) => {
      for (let k = 0; k < 3; ++k) {
        line.array[6 * b + k] = this.positions[3 * p + k];
        line.array[6 * b + 3 + k] = this.positions[3 * j + k];
      }
    });
    line.needsUpdate = true;
  }

  // colors: one THREE.Color per joint, or null for the base colour.
  setColors(colors) {
    for (let j = 0; j < this.parents.length; ++j) this.joints.setColorAt(j, colors ? colors[j] : this.baseColor);
    this.joints.instanceColor.needsUpdate = true;
  }

  set visible(v) { this.group.visible = v; }

  dispose() {
    this.group.parent?.remove(this.group);
    this.joints.geometry.dispose();
    this.joints.material.dispose();
    this.lines.geometry.dispose();
    this.lines.material.dispose();
  }
}

// Error colour: green at 0, yellow at half the target, red at or above it.
export function errorColor(errorCm, targetCm, out = new THREE.Color()) {
  const x = Math.min(1, Math.max(0, errorCm / targetCm));
  return x < 0.5 ? out.setRGB(0.18 + 1.64 * x, 0.8 + 0.12 * x, 0.25 - 0.5 * x) : out.setRGB(1, 0.86 - 1.2 * (x - 0.5), 0.21 * (x - 0.5) * 2);
}
