// A skinned glTF made from the demo's walk.glb (a skeleton and its animation,
// no mesh): one 2 cm box per joint, bound to that joint alone, its
// inverse bind matrix the inverse of the joint's rest transform. Skinned by
// any motion, box j's centre is then joint j's position — what the mesh
// test checks.
import { readFileSync, writeFileSync } from 'node:fs';
import * as THREE from 'three';

const kHalf = 0.01;  // metres

function readGlb(bytes) {
  const jsonLength = bytes.readUInt32LE(12);
  const json = JSON.parse(bytes.subarray(20, 20 + jsonLength).toString('utf8'));
  const binStart = 20 + jsonLength;
  const binLength = bytes.readUInt32LE(binStart);
  return { json, bin: bytes.subarray(binStart + 8, binStart + 8 + binLength) };
}

function writeGlb(json, bin) {
  const pad = (b, fill) => Buffer.concat([b, Buffer.alloc((4 - (b.length % 4)) % 4, fill)]);
  const jsonBytes = pad(Buffer.from(JSON.stringify(json), 'utf8'), 0x20);
  const binBytes = pad(bin, 0);
  const header = Buffer.alloc(12);
  header.write('glTF', 0, 'ascii');
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + jsonBytes.length + 8 + binBytes.length, 8);
  const chunk = (type, body) => {
    const h = Buffer.alloc(8);
    h.writeUInt32LE(body.length, 0);
    h.write(type, 4, 'ascii');
    return Buffer.concat([h, body]);
  };
  return Buffer.concat([header, chunk('JSON', jsonBytes), chunk('BIN\0', binBytes)]);
}

export function writeSkinnedWalk(walkGlb, out) {
  const { json, bin } = readGlb(readFileSync(walkGlb));
  const joints = json.skins[0].joints;
  // Rest world transforms of the joint nodes, from their TRS.
  const parent = new Map();
  json.nodes.forEach((n, i) => (n.children ?? []).forEach((c) => parent.set(c, i)));
  const local = (i) => {
    const n = json.nodes[i];
    return new THREE.Matrix4().compose(new THREE.Vector3(...(n.translation ?? [0, 0, 0])), new THREE.Quaternion(...(n.rotation ?? [0, 0, 0, 1])),
      new THREE.Vector3(...(n.scale ?? [1, 1, 1])));
  };
  const world = (i) => (parent.has(i) ? world(parent.get(i)).multiply(local(i)) : local(i));

  const positions = [], jointIndices = [], weights = [], indices = [], inverseBinds = [];
  const boxTriangles = [0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1, 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3];
  joints.forEach((node, j) => {
    const w = world(node);
    const centre = new THREE.Vector3().setFromMatrixPosition(w);
    const first = positions.length / 3;
    for (let k = 0; k < 8; ++k) {
      positions.push(centre.x + (k & 4 ? kHalf : -kHalf), centre.y + (k & 2 ? kHalf : -kHalf), centre.z + (k & 1 ? kHalf : -kHalf));
      jointIndices.push(j, 0, 0, 0);
      weights.push(1, 0, 0, 0);
    }
    for (const t of boxTriangles) indices.push(first + t);
    inverseBinds.push(...w.clone().invert().elements);
  });

  const parts = [new Float32Array(positions), new Uint16Array(jointIndices), new Float32Array(weights), new Uint32Array(indices), new Float32Array(inverseBinds)];
  let offset = bin.length + ((4 - (bin.length % 4)) % 4);
  const chunks = [bin, Buffer.alloc(offset - bin.length)];
  const views = parts.map((p) => {
    const view = { buffer: 0, byteOffset: offset, byteLength: p.byteLength };
    chunks.push(Buffer.from(p.buffer));
    offset += p.byteLength;
    return json.bufferViews.push(view) - 1;
  });
  const count = positions.length / 3;
  const lo = [0, 1, 2].map((a) => Math.min(...positions.filter((_, i) => i % 3 === a)));
  const hi = [0, 1, 2].map((a) => Math.max(...positions.filter((_, i) => i % 3 === a)));
  const accessor = (a) => json.accessors.push(a) - 1;
  const position = accessor({ bufferView: views[0], componentType: 5126, count, type: 'VEC3', min: lo, max: hi });
  const jointsAccessor = accessor({ bufferView: views[1], componentType: 5123, count, type: 'VEC4' });
  const weightsAccessor = accessor({ bufferView: views[2], componentType: 5126, count, type: 'VEC4' });
  const indexAccessor = accessor({ bufferView: views[3], componentType: 5125, count: indices.length, type: 'SCALAR' });
  json.skins[0].inverseBindMatrices = accessor({ bufferView: views[4], componentType: 5126, count: joints.length, type: 'MAT4' });
  json.meshes = [{ name: 'boxes', primitives: [{ attributes: { POSITION: position, JOINTS_0: jointsAccessor, WEIGHTS_0: weightsAccessor }, indices: indexAccessor }] }];
  const meshNode = json.nodes.push({ name: 'boxes', mesh: 0, skin: 0 }) - 1;
  json.scenes[json.scene ?? 0].nodes.push(meshNode);
  const body = Buffer.concat(chunks);
  json.buffers[0].byteLength = body.length;
  writeFileSync(out, writeGlb(json, body));
}
