// A skinned glTF mesh as the module skins it (its vertices in model space
// each frame), drawn with three.js.
import * as THREE from 'three';

export class MeshView {
  // triangles: Uint32Array of vertex indices; colour: [r, g, b, a].
  constructor(parent, triangles, vertexCount, colour) {
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * vertexCount), 3).setUsage(THREE.DynamicDrawUsage));
    this.geometry.setIndex(new THREE.BufferAttribute(Uint32Array.from(triangles), 1));
    const [r, g, b, a] = colour;
    this.material = new THREE.MeshStandardMaterial({ color: new THREE.Color(r, g, b), roughness: 0.7, side: THREE.DoubleSide, transparent: a < 1, opacity: a });
    this.mesh = new THREE.Mesh(this.geometry, this.material);
    this.mesh.frustumCulled = false;
    parent.add(this.mesh);
  }

  setVertices(xyz) {
    this.geometry.attributes.position.array.set(xyz);
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.computeVertexNormals();
  }

  set visible(v) { this.mesh.visible = v; }

  dispose() {
    this.mesh.parent?.remove(this.mesh);
    this.geometry.dispose();
    this.material.dispose();
  }
}
