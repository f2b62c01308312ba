// The wavanim viewer page: loads the WebAssembly module (the project's C++),
// the files `wavanim view` serves or the user drops, and draws what the
// module computes with three.js. Tabs: Play, Compare (original against
// compressed), Blend, Crowd, Pose (the MAP poser), Reports (rd plots, JSON).
// window.wavanim exposes the state and a few calls for the browser tests
// (web/tests).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import createWavanimViewer from './wavanim_viewer.js';
import { SkeletonView, errorColor } from './skeleton_view.js';
import { CrowdView } from './crowd_view.js';
import { MeshView } from './mesh_view.js';
import { PoserController } from './poser_controller.js';
import { showReport } from './reports.js';

const kClipExtensions = ['.bvh', '.amc', '.gltf', '.glb', '.wclip'];
const kSideFiles = ['.asf', '.bin'];  // read by a clip's importer, not opened alone
const $ = (id) => document.getElementById(id);
const extensionOf = (name) => name.slice(name.lastIndexOf('.')).toLowerCase();
const stemOf = (name) => name.slice(0, name.lastIndexOf('.'));

function status(text) {
  $('status').textContent = text;
}

class Viewer {
  constructor(module) {
    this.module = module;
    this.session = new module.Session();
    this.module.FS.mkdir('/files');
    this.clips = [];  // {info, name, views..., bake}
    this.current = null;
    this.time = 0;
    this.playing = true;
    this.tab = 'play';
    this.prior = null;
    this.meshViews = [];
    this.initScene();
    this.initControls();
  }

  call(name, ...args) {
    const answer = JSON.parse(this.session[name](...args));
    if (answer.error) throw new Error(answer.error);
    return answer;
  }

  // --- scene -------------------------------------------------------------
  initScene() {
    const host = $('view');
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    host.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x1d2027);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(3, 6, 4);
    this.scene.add(sun);
    this.grid = new THREE.GridHelper(20, 40, 0x3b4252, 0x2e3440);
    this.scene.add(this.grid);
    this.root = new THREE.Group();  // model space: turned so that the clip's up axis is +Y
    this.scene.add(this.root);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 500);
    this.orbit = new OrbitControls(this.camera, this.renderer.domElement);
    this.resize();
    new ResizeObserver(() => this.resize()).observe(host);
  }

  resize() {
    const host = $('view');
    const w = Math.max(1, host.clientWidth), h = Math.max(1, host.clientHeight);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  setUpAxis(axis) {
    this.root.rotation.set(axis === 2 ? -Math.PI / 2 : 0, 0, axis === 0 ? Math.PI / 2 : 0);
    this.root.updateMatrixWorld();
  }

  // Aims the camera at the model-space points: by default from the front and
  // a little above (a character), `view` = {side, above, back} in multiples
  // of the points' extent (the crowd: from above).
  frame(xyz, view = { side: 0.3, above: 0.12, back: 2.2 }) {
    const box = new THREE.Box3();
    const v = new THREE.Vector3();
    for (let i = 0; i < xyz.length; i += 3) box.expandByPoint(v.set(xyz[i], xyz[i + 1], xyz[i + 2]).applyMatrix4(this.root.matrixWorld));
    const centre = box.getCenter(new THREE.Vector3());
    const size = Math.max(0.5, box.getSize(new THREE.Vector3()).length());
    this.orbit.target.copy(centre);
    this.camera.position.set(centre.x + view.side * size, centre.y + view.above * size, centre.z + view.back * size);
    this.camera.near = size / 100;
    this.camera.far = size * 200;
    this.camera.updateProjectionMatrix();
    this.orbit.update();
    this.grid.position.set(0, box.min.y, 0);
    this.grid.scale.setScalar(Math.max(1, size / 8));  // 20 m, or wider under a crowd
    this.followed = null;
  }

  // Keeps the camera on a travelling character: moves the camera and its
  // target by the root's horizontal motion (the grid follows in whole cells).
  follow(xyz) {
    const p = new THREE.Vector3(xyz[0], xyz[1], xyz[2]).applyMatrix4(this.root.matrixWorld);
    if (this.followed) {
      const d = p.clone().sub(this.followed).setY(0);
      this.camera.position.add(d);
      this.orbit.target.add(d);
      this.orbit.update();
    }
    this.followed = p;
    this.grid.position.x = Math.round(p.x * 2) / 2;
    this.grid.position.z = Math.round(p.z * 2) / 2;
  }

  // --- files ---------------------------------------------------------------
  async loadServed() {
    const listing = await (await fetch('files.json')).json();
    const names = listing.files.map((f) => f.name);
    const fetched = await Promise.all(names.map(async (name) => {
      const response = await fetch(`files/${encodeURIComponent(name)}`);
      if (!response.ok) throw new Error(`files/${name}: ${response.status}`);
      return [name, new Uint8Array(await response.arrayBuffer())];
    }));
    let prior = null;
    if (listing.prior) prior = ['prior.wprior', new Uint8Array(await (await fetch('prior.wprior')).arrayBuffer())];
    this.addFiles(fetched, prior);
  }

  // files: [name, bytes]. All are written before any is opened, so that a
  // clip finds its side files (.asf, .bin) whatever the order.
  addFiles(files, prior = null) {
    for (const [name, bytes] of files) this.module.FS.writeFile(`/files/${name}`, bytes);
    const problems = [];
    if (prior) {
      this.module.FS.writeFile('/files/prior.wprior', prior[1]);
      try {
        this.prior = this.call('loadPrior', '/files/prior.wprior');
      } catch (e) {
        problems.push(e.message);
      }
    }
    for (const [name, bytes] of files) {
      const ext = extensionOf(name);
      try {
        if (ext === '.wprior') this.prior = this.call('loadPrior', `/files/${name}`);
        else if (ext === '.svg' || ext === '.json') showReport($('reports'), name, bytes);
        else if (kClipExtensions.includes(ext)) this.openClip(name);
        else if (!kSideFiles.includes(ext)) problems.push(`${name}: the viewer does not open ${ext} files`);
      } catch (e) {
        problems.push(e.message);
      }
    }
    // A .wclip beside its source (walk.bvh + walk.wclip) is the source's compressed version.
    for (const clip of this.clips)
      if (clip.info.format !== 'wclip' && !clip.report) {
        const baked = this.clips.find((c) => c.info.format === 'wclip' && stemOf(c.name) === stemOf(clip.name));
        if (baked) {
          try {
            clip.report = this.call('pair', clip.info.id, baked.info.id);
            clip.paired = true;
            if (clip === this.current) this.updateLod();
          } catch (e) {
            problems.push(e.message);
          }
        }
      }
    this.refreshClipLists();
    if (!this.current && this.clips.length) this.select(this.clips.find((c) => c.info.format !== 'wclip') ?? this.clips[0]);
    if (files.some(([name]) => extensionOf(name) === '.wprior')) this.poser = null;  // a new prior: pose with it
    if (this.tab === 'pose' && this.current) this.showTab('pose');
    status(problems.join('\n'));
  }

  openClip(name) {
    const info = this.call('open', `/files/${name}`);
    const clip = { name, info, parents: info.joints.map((j) => j.parent), report: null, target: null };
    clip.meshes = info.format === 'gltf' ? this.call('meshes', info.id).meshes : [];
    if (info.wclip) clip.report = { bytes: info.wclip.file_bytes, runtime_bytes: info.wclip.loaded_bytes };
    this.clips.push(clip);
    return clip;
  }

  refreshClipLists() {
    for (const id of ['clip', 'blend-clip']) {
      const select = $(id);
      const value = select.value;
      select.innerHTML = '';
      this.clips.forEach((c, i) => select.add(new Option(`${c.name} (${c.info.frames} frames)`, String(i))));
      if (value) select.value = value;
    }
    const mesh = $('mesh');
    const meshValue = mesh.value;
    mesh.innerHTML = '';
    mesh.add(new Option('(none)', ''));
    this.clips.forEach((c, i) => { if (c.meshes.length) mesh.add(new Option(c.name, String(i))); });
    mesh.value = meshValue;
    if (this.clips.length > 1 && $('blend-clip').value === $('clip').value) $('blend-clip').value = String((Number($('clip').value) + 1) % this.clips.length);
  }

  // --- the current clip ---------------------------------------------------
  select(clip) {
    this.disposeViews();
    this.current = clip;
    $('clip').value = String(this.clips.indexOf(clip));
    this.setUpAxis(clip.info.up_axis);
    const first = Float32Array.from(this.session.sourcePositions(clip.info.id, 0));
    this.height = this.extent(first);
    const radius = Math.max(0.004, 0.011 * this.height);
    this.sourceView = new SkeletonView(this.root, clip.parents, { radius, color: 0xe8e8e8 });
    this.compressedView = new SkeletonView(this.root, clip.parents, { radius: radius * 1.15, color: 0x4a90d9, boneColor: 0x4a90d9 });
    this.blendView = new SkeletonView(this.root, clip.parents, { radius, color: 0xf0a050, boneColor: 0xf0a050 });
    if (clip.meshes.length) $('mesh').value = String(this.clips.indexOf(clip));
    this.meshViews = [];
    this.meshOwner = null;
    this.time = 0;
    $('time').max = String(clip.info.duration || 0);
    $('clip-info').textContent = `${clip.info.format}, ${clip.info.joints.length} joints, ${clip.info.frames} frames at ${+clip.info.rate.toFixed(3)} Hz` +
      (clip.info.wclip ? `, ${clip.info.wclip.file_bytes} bytes (${clip.info.wclip.coding}; ${clip.info.wclip.loaded_bytes} bytes loaded)` : '');
    this.frame(first);
    this.updateLod();
    this.showTab(this.tab);
  }

  extent(xyz) {
    let lo = Infinity, hi = -Infinity;
    const up = this.current.info.up_axis;
    for (let i = up; i < xyz.length; i += 3) [lo, hi] = [Math.min(lo, xyz[i]), Math.max(hi, xyz[i])];
    return Math.max(0.1, hi - lo);
  }

  disposeViews() {
    for (const v of [this.sourceView, this.compressedView, this.blendView, this.crowdView, this.poserView, ...(this.meshViews ?? [])]) v?.dispose();
    this.meshViews = [];
    this.sourceView = this.compressedView = this.blendView = this.crowdView = this.poserView = null;
  }

  // Bakes the current clip at the chosen target unless it is a .wclip or was paired / baked at it.
  // Whether the current clip's compressed version is missing or of another target (a bake is due).
  needsBake() {
    const clip = this.current;
    return clip.info.format !== 'wclip' && !clip.paired && !(clip.report && clip.target === Number($('target').value));
  }

  // Bakes the current clip at the chosen target unless it is a .wclip, was
  // paired with one, or was baked at that target. The bake runs on the page's
  // thread (a CMU capture of 23 s: about 5 s): the status line says so first.
  async ensureCompressed() {
    const clip = this.current;
    if (!this.needsBake()) return clip.report;
    const target = Number($('target').value);
    status(`baking ${clip.name} at ${target} cm ...`);
    await new Promise((resolve) => setTimeout(resolve, 30));  // lets the status line be drawn
    clip.report = this.call('bake', clip.info.id, target);
    clip.target = target;
    this.updateLod();
    return clip.report;
  }

  updateLod() {
    const select = $('lod');
    select.innerHTML = '';
    const levels = this.current?.report?.levels_of_detail ?? [];
    const count = Math.max(1, levels.length || (this.current?.info.wclip?.levels_of_detail ?? 1));
    for (let l = 0; l < count; ++l) select.add(new Option(l === 0 ? '0 (full)' : String(l), String(l)));
  }

  compareStats() {
    const r = this.current.report;
    const rows = [['bytes', r.bytes], ['loaded bytes', r.runtime_bytes], ['ratio', r.ratio?.toFixed(1)],
      ['e_p', r.ep_cm !== undefined ? `${r.ep_cm.toFixed(4)} cm` : ''], ['max virtual-vertex error', r.max_vv_error_cm !== undefined ? `${r.max_vv_error_cm.toFixed(4)} cm` : ''],
      ['footskate', r.foot_contact_error_cm !== undefined ? `${r.foot_contact_error_cm.toFixed(4)} cm` : ''], ['bake', r.bake_ms ? `${r.bake_ms.toFixed(0)} ms` : '']];
    (r.levels_of_detail ?? []).forEach((l, i) => rows.push([`LOD ${i}`, `joints: mean ${l.mean_joint_error_cm.toFixed(4)} cm, max ${l.max_joint_error_cm.toFixed(4)} cm` +
      (l.bytes !== undefined ? `; e_p ${l.ep_cm.toFixed(4)} cm, max vv ${l.max_vv_error_cm.toFixed(4)} cm, ${l.bytes} bytes read` : '')]));
    const t = $('compare-stats');
    t.innerHTML = '';
    for (const [k, v] of rows) {
      const tr = t.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v ?? '';
    }
  }

  // --- tabs ------------------------------------------------------------------
  async showTab(tab) {
    // The poser's skeleton and the crowd are framed on their own: leaving them, frame the clip again.
    const reframe = (this.tab === 'pose' || this.tab === 'crowd') && tab !== this.tab;
    this.crowdFramedFor = null;
    this.tab = tab;
    for (const b of document.querySelectorAll('#tabs button')) b.classList.toggle('active', b.dataset.tab === tab);
    for (const s of document.querySelectorAll('section[data-panel]')) s.classList.toggle('active', s.dataset.panel === tab);
    if (!this.current) return;
    try {
      if (tab === 'compare' || tab === 'crowd') {
        await this.ensureCompressed();
        if (this.tab !== tab) return;  // another tab was chosen while it baked
        if (tab === 'compare') this.compareStats();
      }
      if (tab === 'pose') {
        this.startPoser();
        this.setUpAxis(this.poserInfo.up_axis);
        this.frame(Float32Array.from(this.session.poserPositions()));
      }
      if (reframe && tab !== 'pose') {
        this.setUpAxis(this.current.info.up_axis);
        this.frame(Float32Array.from(this.session.sourcePositions(this.current.info.id, this.time)));
      }
      status('');
    } catch (e) {
      status(e.message);
    }
    this.update();
  }

  startPoser() {
    if (this.poser && this.poser.clipId === this.current.info.id) return;
    const info = this.call('startPoser', this.current.info.id);
    this.poserView?.dispose();
    const radius = Math.max(0.004, 0.013 * this.height);
    this.poserInfo = info;
    this.poserView = new SkeletonView(this.root, info.joints.map((j) => j.parent), { radius, color: 0xe8e8e8 });
    this.poser = new PoserController({
      camera: this.camera,
      root: this.root,
      canvas: this.renderer.domElement,
      positions: () => this.session.poserPositions(),
      jointNames: info.joints.map((j) => j.name),
      solve: (request) => this.call('solve', JSON.stringify(request)),
      onChange: () => this.update(),
    });
    this.poser.clipId = this.current.info.id;
    this.poser.priorWeight = 10 ** Number($('prior-weight').value);
    $('poser-info').textContent = info.prior
      ? `MAP poser with the prior (${this.prior.components} components, ${this.prior.dofs} DOFs) on its training skeleton`
      : 'no prior loaded (give --prior or drop a .wprior): plain IK on the clip\'s skeleton';
  }

  // --- per frame ------------------------------------------------------------
  update() {
    if (!this.current) return;
    const clip = this.current;
    const id = clip.info.id;
    const lod = Number($('lod').value || 0);
    for (const v of [this.sourceView, this.compressedView, this.blendView, this.poserView]) if (v) v.visible = false;
    if (this.crowdView) this.crowdView.visible = false;
    for (const m of this.meshViews) m.visible = false;
    $('time').value = String(this.time);
    $('time-label').textContent = `${this.time.toFixed(2)} s`;
    if (this.tab === 'play' || this.tab === 'reports') {
      const xyz = this.session.sourcePositions(id, this.time);
      this.follow(xyz);
      this.sourceView.setPositions(xyz);
      this.sourceView.visible = true;
      this.drawMesh();
    } else if (this.tab === 'compare' && clip.report) {
      const errors = Float32Array.from(this.session.jointErrors(id, this.time, lod));
      const frameTime = Math.round(this.time * clip.info.rate) / clip.info.rate;
      const target = clip.target ?? Math.max(0.01, clip.report.max_vv_error_cm ?? 0.01);
      const side = $('layout').value === 'side';
      const offset = [0, 0, 0];
      offset[clip.info.up_axis === 0 ? 1 : 0] = side ? 0.6 * this.height : 0;
      const xyz = this.session.sourcePositions(id, frameTime);
      this.follow(xyz);
      this.sourceView.setPositions(xyz);
      this.compressedView.setPositions(this.session.compressedPositions(id, frameTime, lod), offset);
      if (errors.length) this.compressedView.setColors(Array.from(errors, (e) => errorColor(e, target)));
      this.lastErrors = errors;
      this.sourceView.visible = this.compressedView.visible = true;
    } else if (this.tab === 'blend' && this.clips.length) {
      const other = this.clips[Number($('blend-clip').value)] ?? clip;
      const tb = other.info.duration > 0 ? this.time % other.info.duration : 0;
      try {
        const xyz = this.session.blend(id, other.info.id, this.time, tb, Number($('blend-weight').value), Number($('blend-mask').value));
        if (!xyz.length) throw new Error(this.session.lastError());
        this.follow(xyz);
        this.blendView.setPositions(xyz);
        this.blendView.visible = true;
      } catch (e) {
        status(`blend: ${e.message ?? e}`);
      }
    } else if (this.tab === 'crowd' && clip.report) {
      const count = Number($('crowd-count').value);
      const cost = this.call('crowd', id, count, this.time, lod);
      if (!this.crowdView) this.crowdView = new CrowdView(this.root, clip.parents, clip.info.up_axis, 0.9 * this.height);
      this.crowdView.setPositions(this.session.crowdPositions(), count);
      this.crowdView.visible = true;
      if (this.crowdFramedFor !== count) {
        this.frame(this.crowdView.lines.geometry.attributes.position.array, { side: 0, above: 0.5, back: 0.95 });
        this.crowdFramedFor = count;
      }
      this.lastCrowd = cost;
      $('crowd-stats').textContent = `${count} characters: sampling ${cost.sample_ms.toFixed(2)} ms per frame (${cost.per_character_us.toFixed(2)} µs per character), model space ${cost.model_ms.toFixed(2)} ms`;
    } else if (this.tab === 'pose' && this.poserView) {
      this.poserView.setPositions(this.session.poserPositions());
      const colors = this.poserInfo.joints.map((_, j) => new THREE.Color(this.poser.pins.has(j) ? 0xff4136 : this.poser.drag?.joint === j ? 0xffa040 : 0xe8e8e8));
      this.poserView.setColors(colors);
      this.poserView.visible = true;
      const r = this.poser.lastResult;
      if (r) $('poser-stats').textContent = `solve ${r.ms.toFixed(2)} ms, ${r.iterations} iterations, largest pin miss ${r.max_point_residual_mm.toFixed(2)} mm`;
    }
  }

  // The chosen skinned glTF's meshes, skinned by the current clip (retargeted onto the mesh's skeleton when they differ).
  drawMesh() {
    const owner = this.clips[Number($('mesh').value)];
    if (!$('mesh').value || !owner) return;
    if (this.meshOwner !== owner) {
      for (const m of this.meshViews) m.dispose();
      this.meshViews = owner.meshes.map((m, i) => new MeshView(this.root, this.session.meshTriangles(owner.info.id, i), m.vertices, m.colour));
      this.meshOwner = owner;
    }
    this.meshViews.forEach((view, i) => {
      const xyz = this.session.skinnedVertices(owner.info.id, i, this.current.info.id, this.time);
      if (!xyz.length) {
        status(`${owner.name} on ${this.current.name}: ${this.session.lastError()}`);
        return;
      }
      view.setVertices(xyz);
      view.visible = true;
    });
  }

  tick(dt) {
    if (this.playing && this.current && this.tab !== 'pose') {
      const d = this.current.info.duration;
      this.time += dt * Number($('speed').value);
      if (this.time > d) this.time = $('loop').checked && d > 0 ? this.time % d : d;
      this.update();
    }
    this.renderer.render(this.scene, this.camera);
  }

  // --- controls -----------------------------------------------------------------
  initControls() {
    for (const b of document.querySelectorAll('#tabs button')) b.onclick = () => this.showTab(b.dataset.tab);
    $('clip').onchange = () => this.select(this.clips[Number($('clip').value)]);
    $('play').onclick = () => {
      this.playing = !this.playing;
      $('play').textContent = this.playing ? 'Pause' : 'Play';
    };
    $('time').oninput = () => {
      this.time = Number($('time').value);
      this.update();
    };
    $('target').onchange = () => this.showTab(this.tab);
    $('layout').onchange = $('lod').onchange = $('mesh').onchange = () => this.update();
    $('blend-clip').onchange = $('blend-mask').onchange = () => this.update();
    $('blend-weight').oninput = () => {
      $('blend-weight-label').textContent = Number($('blend-weight').value).toFixed(2);
      this.update();
    };
    $('crowd-count').oninput = () => {
      $('crowd-count-label').textContent = $('crowd-count').value;
      this.update();
    };
    $('prior-weight').oninput = () => {
      const w = 10 ** Number($('prior-weight').value);
      $('prior-weight-label').textContent = w.toFixed(2);
      if (this.poser) this.poser.priorWeight = w;
    };
    $('starts').oninput = () => { $('starts-label').textContent = $('starts').value; };
    $('solve-cold').onclick = () => this.poser?.solve({ starts: Number($('starts').value), maxIterations: 20 });
    $('poser-reset').onclick = () => {
      this.session.resetPoser();
      this.update();
    };
    $('unpin').onclick = () => {
      this.poser?.pins.clear();
      this.update();
    };
    const canvas = this.renderer.domElement;
    const local = (e) => {
      const r = canvas.getBoundingClientRect();
      return [e.clientX - r.left, e.clientY - r.top];
    };
    canvas.addEventListener('pointerdown', (e) => {
      if (this.tab !== 'pose' || !this.poser) return;
      if (this.poser.pointerDown(...local(e))) {
        this.orbit.enabled = false;
        canvas.setPointerCapture(e.pointerId);
      }
    });
    canvas.addEventListener('pointermove', (e) => {
      if (this.poser?.drag) this.poser.pointerMove(...local(e));
    });
    canvas.addEventListener('pointerup', () => {
      if (!this.poser?.drag) return;
      this.poser.pointerUp();
      this.orbit.enabled = true;
    });
    // Dropped files: read, written into the module's file system, opened.
    document.body.addEventListener('dragover', (e) => {
      e.preventDefault();
      document.body.classList.add('dropping');
    });
    document.body.addEventListener('dragleave', () => document.body.classList.remove('dropping'));
    document.body.addEventListener('drop', async (e) => {
      e.preventDefault();
      document.body.classList.remove('dropping');
      const files = await Promise.all([...e.dataTransfer.files].map(async (f) => [f.name, new Uint8Array(await f.arrayBuffer())]));
      this.addFiles(files);
    });
  }
}

// Test hooks: what the browser tests read and drive (web/tests).
function exposeForTests(viewer) {
  const modelToPixel = (p) => {
    const v = new THREE.Vector3(p[0], p[1], p[2]).applyMatrix4(viewer.root.matrixWorld).project(viewer.camera);
    const c = viewer.renderer.domElement.getBoundingClientRect();
    return [c.left + (v.x + 1) / 2 * c.width, c.top + (1 - v.y) / 2 * c.height];
  };
  const joints = (xyz) => Array.from({ length: xyz.length / 3 }, (_, j) => [xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]]);
  window.wavanim = {
    viewer,
    clipNames: () => viewer.clips.map((c) => c.name),
    // The runtime's decode of a served .wclip at `times` (model-space positions).
    sampleWclip(name, times) {
      const clip = viewer.clips.find((c) => c.name === name);
      return times.map((t) => joints(viewer.session.compressedPositions(clip.info.id, t, 0)));
    },
    select(name) { viewer.select(viewer.clips.find((c) => c.name === name)); },
    pause(time) {
      viewer.playing = false;
      viewer.time = time;
      viewer.update();
      viewer.renderer.render(viewer.scene, viewer.camera);
    },
    // Window pixels of the joints drawn now in the active tab (the crowd: none).
    projectedJoints() {
      const view = viewer.tab === 'pose' ? viewer.poserView : viewer.tab === 'compare' ? viewer.compressedView : viewer.sourceView;
      return joints(view.positions).map(modelToPixel);
    },
    poserJoints: () => viewer.poserInfo?.joints.map((j) => j.name) ?? [],
    poserPositions: () => joints(viewer.session.poserPositions()),
    dragTarget: () => viewer.poser?.lastTarget ?? null,
    pins: () => [...(viewer.poser?.pins ?? [])],
    coldSolve: (starts) => viewer.poser.solve({ starts, maxIterations: 20 }),
    // A cold solve of an editor's typical request, from the start pose: both feet pinned, the left
    // hand dragged 40 px right and up at its depth; what the speed figures time.
    coldSolveTypical(starts) {
      const p = viewer.poser;
      viewer.session.resetPoser();
      const names = viewer.poserInfo.joints.map((j) => j.name);
      const find = (candidates) => names.findIndex((n) => candidates.includes(n));
      const [hand, left, right] = [find(['LeftHand', 'lhand', 'lHand']), find(['LeftFoot', 'lfoot', 'lFoot']), find(['RightFoot', 'rfoot', 'rFoot'])];
      const xyz = joints(viewer.session.poserPositions());
      const { viewport } = p.cameraRequest();
      const h = p.project(xyz[hand]);
      const constraints = [{ type: 'fixed', joint: names[left], target: xyz[left], weight: 100 }, { type: 'fixed', joint: names[right], target: xyz[right], weight: 100 },
        { type: 'point', space: 'screen', joint: names[hand], target: [h.x + 40, viewport[3] - (h.y - 40)], weight: 100 },
        { type: 'depth', joint: names[hand], depth: h.depth, weight: 100 }];
      const result = viewer.call('solve', JSON.stringify(p.request(constraints, { starts })));
      viewer.session.resetPoser();
      return result;
    },
    timeSampling: (name, calls) => viewer.call('timeSampling', viewer.clips.find((c) => c.name === name).info.id, calls),
    crowd: (count) => {
      $('crowd-count').value = String(count);
      $('crowd-count-label').textContent = String(count);
      viewer.update();
      return viewer.lastCrowd;
    },
    // The crowd's sampling cost per character (µs, the median of `frames` frames at 60 Hz run back to
    // back, as `wavanim sample --crowd` runs them natively).
    crowdTiming(name, count, frames) {
      const id = viewer.clips.find((c) => c.name === name).info.id;
      const costs = Array.from({ length: frames }, (_, f) => viewer.call('crowd', id, count, f / 60, 0).per_character_us);
      return costs.sort((a, b) => a - b)[Math.floor(frames / 2)];
    },
    report: () => viewer.current?.report,
    errors: () => Array.from(viewer.lastErrors ?? []),
  };
}

async function main() {
  const module = await createWavanimViewer();
  const viewer = new Viewer(module);
  exposeForTests(viewer);
  let last = performance.now();
  const loop = (now) => {
    viewer.tick(Math.min(0.1, (now - last) / 1000));
    last = now;
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);
  try {
    await viewer.loadServed();
  } catch (e) {
    status(`could not load the served files: ${e.message}`);
  }
  window.wavanim.ready = true;
}

main();
