// The 3D view: createView(container, options) gives a View that loads a scene document and
// draws it with three.js. It computes nothing about the robot: poses come from the
// document's timeline (play, seek) or from the caller (setPoses, for a live studio).
//
//   const view = createView(element, { controls: true });
//   view.load(sceneDocument);            // bodies, cameras, lights, timeline, findings
//   await view.ready;                    // the first frame is drawn
//   view.seek(1.25); view.play(); view.pause(); view.setSpeed(2);
//   view.setPoses({ 'rvm1.hand': [x, y, z, qx, qy, qz, qw] or 16 row-major numbers });
//                                        // live poses, drawn until the next seek or play
//   view.overlay                         // a group drawn with every scene (the studio's marks)
//   view.highlight(['rvm1.hand', 'pin']); view.selectFinding(0);
//   view.setCamera(1); view.setRenderMode('wire');   // null: as the cell says
//   view.on('pick', ({ name }) => ...);  // also 'hover', 'time', 'finding'
import {
  Box3, PerspectiveCamera, Raycaster, Scene, Color, Vector2, Vector3, WebGLRenderer, Group,
  BufferGeometry, Float32BufferAttribute, LineSegments, LineBasicMaterial, Points, PointsMaterial,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { Body, buildFloor, buildLights, buildPath, worldBounds } from './scene.js';
import { Timeline } from './timeline.js';
import { Controls } from './controls.js';
import css from './style.css';

export const RENDER_MODES = ['box', 'wire', 'flat', 'smooth'];
const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];

function injectStyle() {
  if (document.getElementById('olp-view-style')) return;
  const s = document.createElement('style');
  s.id = 'olp-view-style';
  s.textContent = css;
  document.head.appendChild(s);
}

export class View {
  constructor(container, options = {}) {
    injectStyle();
    this.container = container;
    this.options = { controls: true, height: 480, ...options };
    this.listeners = new Map();
    this.bodies = [];
    this.byName = new Map();
    this.t = 0;
    this.speed = 1;
    this.playing = false;
    this.mode = null;
    this.highlightedNames = [];
    this.doc = null;
    this.live = false;
    this.overlay = new Group();
    container.classList.add('olp-view');
    this.stage = document.createElement('div');
    this.stage.className = 'olp-stage';
    this.stage.style.height = this.options.height + 'px';
    this.stage.tabIndex = 0;
    container.appendChild(this.stage);
    this.label = document.createElement('div');
    this.label.className = 'olp-label';
    this.stage.appendChild(this.label);
    this.badge = document.createElement('div');
    this.badge.className = 'olp-badge';
    this.stage.appendChild(this.badge);

    let resolveReady, rejectReady;
    this.ready = new Promise((res, rej) => { resolveReady = res; rejectReady = rej; });
    this.resolveReady = resolveReady;
    try {
      this.renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      this.stage.classList.add('olp-nogl');
      this.stage.textContent = 'This browser cannot draw WebGL: the 3D view is not available.';
      rejectReady(e);
      return;
    }
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.stage.insertBefore(this.renderer.domElement, this.label);
    this.camera = new PerspectiveCamera(40, 1.5, 1, 20000);
    this.camera.up.set(0, 0, 1);
    this.orbit = new OrbitControls(this.camera, this.renderer.domElement);
    this.orbit.addEventListener('change', () => this.requestRender());
    this.raycaster = new Raycaster();
    this.pointer = new Vector2();
    this.hovered = null;
    if (this.options.controls) this.controls = new Controls(this, container);

    const el = this.renderer.domElement;
    el.addEventListener('pointermove', (e) => this.onPointerMove(e));
    el.addEventListener('pointerleave', () => this.setHovered(null));
    let down = null;
    el.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
    el.addEventListener('pointerup', (e) => {
      if (down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) < 4) this.onClick(e);
      down = null;
    });
    el.addEventListener('pointerdown', () => this.stage.focus({ preventScroll: true }));
    // Keys: when the view has the focus, or anywhere on the page with { keys: 'page' }.
    (this.options.keys === 'page' ? window : this.stage).addEventListener('keydown', (e) => this.onKey(e));
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(this.stage);
    this.lastFrame = null;
    this.loop = (now) => this.frame(now);
    requestAnimationFrame(this.loop);
  }

  on(event, fn) {
    if (!this.listeners.has(event)) this.listeners.set(event, new Set());
    this.listeners.get(event).add(fn);
    return () => this.off(event, fn);
  }
  off(event, fn) { this.listeners.get(event)?.delete(fn); }
  emit(event, data) { for (const fn of this.listeners.get(event) || []) fn(data); }

  // `keepCamera`: a document of the same cell replacing the one shown (the studio's computed
  // path), seen from where the camera is now.
  load(doc, { keepCamera = false } = {}) {
    if (!doc || doc.format !== 'olp-scene' || doc.version !== 1)
      throw new Error('not an olp-scene document of version 1');
    this.doc = doc;
    if (!this.renderer) return;
    const kept = keepCamera && this.scene
      ? { position: this.camera.position.clone(), up: this.camera.up.clone(), target: this.orbit.target.clone(), fov: this.camera.fov, index: this.cameraIndex }
      : null;
    this.scene = new Scene();
    this.scene.background = new Color(...(doc.background || [0.96, 0.96, 0.95]));
    this.root = new Group();
    this.scene.add(this.root);
    this.timeline = new Timeline(doc);
    this.bodies = [];
    this.byName = new Map();
    const floor = [];
    doc.bodies.forEach((b, i) => {
      if (b.kind === 'floor') { floor.push(b); return; }
      const body = new Body(doc, b, i);
      body.setMode(this.mode);
      this.bodies.push(body);
      this.byName.set(body.name, body);
      this.root.add(body.group);
    });
    this.root.updateMatrixWorld(true);
    this.bounds = worldBounds(this.bodies);
    for (const b of floor) {
      const plane = buildFloor(b, this.bounds, this.root);
      const body = { name: b.name, info: b, group: plane, mesh: plane, setHighlight() {}, setHover() {}, setMode() {} };
      this.bodies.push(body);
      this.byName.set(b.name, body);
    }
    buildLights(doc, this.scene);
    buildPath(doc, this.timeline.tool, this.root);
    this.markers = new Group();
    this.root.add(this.markers);
    this.root.add(this.overlay);
    this.findings = (doc.report && doc.report.findings) || [];
    this.selected = undefined;
    this.cameras = doc.cameras || [];
    if (kept) {
      this.camera.position.copy(kept.position);
      this.camera.up.copy(kept.up);
      this.camera.fov = kept.fov;
      this.orbit.target.copy(kept.target);
      this.camera.updateProjectionMatrix();
      this.orbit.update();
      this.cameraIndex = kept.index;
    } else {
      this.setCamera(this.cameras.length ? this.cameras[0].index : 0);
    }
    this.highlightedNames = [];
    this.controls?.load(doc);
    this.live = false;
    this.seek(0);
    return this;
  }

  // --- time -------------------------------------------------------------------------------
  duration() { return this.timeline ? this.timeline.duration : 0; }
  time() { return this.t; }

  seek(t) {
    if (!this.timeline) return;
    this.t = Math.min(Math.max(Number(t) || 0, 0), this.timeline.duration);
    // Leaving live poses: every body back on the timeline, the ones that never move too.
    const wasLive = this.live;
    this.live = false;
    for (const b of this.bodies) {
      if (b.info.track === undefined) {
        if (wasLive && b.info.kind !== 'floor') b.setPose(b.info.pose);
        continue;
      }
      const p = this.timeline.poseAt(b.index, this.t);
      if (p) b.setPose(p);
    }
    this.emit('time', this.t);
    this.controls?.update();
    this.render();
  }

  play() {
    if (!this.timeline) return;
    if (this.t >= this.timeline.duration) this.seek(0);
    else if (this.live) this.seek(this.t);
    this.playing = true;
    this.lastFrame = null;
    this.controls?.update();
  }
  pause() { this.playing = false; this.controls?.update(); }
  toggle() { this.playing ? this.pause() : this.play(); }
  step(dir) { this.pause(); this.seek(this.timeline.step(this.t, dir)); }
  setSpeed(s) { this.speed = s; this.controls?.update(); }
  speeds() { return SPEEDS; }

  // Live poses from elsewhere (the studio): { name: [x y z qx qy qz qw] or 16 row-major }.
  // They stay drawn until the next seek or play puts the bodies back on the timeline.
  setPoses(poses) {
    this.pause();
    this.live = true;
    for (const [name, p] of Object.entries(poses)) this.byName.get(name)?.setPose(p);
    this.controls?.update();
    // Drawn with the next frame: states that come faster than frames are drawn once.
    this.requestRender();
  }

  // --- what is shown ----------------------------------------------------------------------
  bodyNames() { return this.bodies.map((b) => b.name); }

  // The 4x4 world pose of a body's frame as drawn, mm, row-major (null: no such body).
  pose(name) {
    const b = this.byName.get(name);
    if (!b) return null;
    b.group.updateMatrixWorld(true);
    const e = b.group.matrixWorld.elements;  // column-major
    const out = [];
    for (let r = 0; r < 4; ++r) for (let c = 0; c < 4; ++c) out.push(e[c * 4 + r]);
    return out;
  }

  highlight(names) {
    this.highlightedNames = (names || []).filter((n) => this.byName.has(n));
    for (const b of this.bodies) b.setHighlight(this.highlightedNames.includes(b.name));
    this.render();
  }
  highlighted() { return [...this.highlightedNames]; }

  // Seeks finding i's worst moment, highlights its bodies and marks its nearest points.
  selectFinding(i) {
    const f = this.findings[i];
    if (!f) return;
    this.pause();
    this.selected = i;
    this.highlight(f.bodies);
    this.markers.clear();
    if (f.points && f.points.length) {
      const flat = f.points.flat();
      const g = new BufferGeometry();
      g.setAttribute('position', new Float32BufferAttribute(flat, 3));
      this.markers.add(new Points(g, new PointsMaterial({ color: 0x000000, size: 7, sizeAttenuation: false, depthTest: false })));
      if (f.points.length === 2)
        this.markers.add(new LineSegments(g, new LineBasicMaterial({ color: 0x000000, depthTest: false })));
    }
    this.seek(f.t_worst);
    this.focus(f.bodies);
    this.emit('finding', { index: i, finding: f });
    this.controls?.update();
  }

  // Turns the camera, from the direction it looks now, on the bodies named, close enough
  // that they fill about a third of the view.
  focus(names) {
    const box = new Box3();
    for (const n of names) {
      const b = this.byName.get(n);
      if (b && b.mesh && b.info.kind !== 'floor') box.expandByObject(b.mesh);
    }
    if (box.isEmpty()) return;
    const centre = new Vector3(), size = new Vector3();
    box.getCenter(centre); box.getSize(size);
    const r = Math.max(size.length() / 2, 40);
    const d = (3 * r) / Math.tan((this.camera.fov * Math.PI) / 360);
    const dir = this.camera.position.clone().sub(this.orbit.target).normalize();
    this.orbit.target.copy(centre);
    this.camera.position.copy(centre).add(dir.multiplyScalar(d));
    this.camera.updateProjectionMatrix();
    this.orbit.update();
    this.render();
  }

  setRenderMode(mode) {
    this.mode = RENDER_MODES.includes(mode) ? mode : null;
    for (const b of this.bodies) b.setMode(this.mode);
    this.controls?.update();
    this.render();
  }

  // Camera preset `index` (the cell's CAMERA n), or 0 for a view of the whole cell.
  setCamera(index) {
    const c = this.cameras.find((x) => x.index === index);
    if (c) {
      this.camera.fov = c.fovy;
      this.camera.near = Math.min(c.near, 10);
      this.camera.far = Math.max(c.far, 20000);
      this.camera.position.set(...c.eye);
      this.camera.up.set(...c.up);
      this.orbit.target.set(...c.target);
    } else {
      const centre = new Vector3(), size = new Vector3();
      this.bounds.getCenter(centre); this.bounds.getSize(size);
      const r = Math.max(size.length() / 2, 100);
      const d = r / Math.sin((40 * Math.PI) / 360);
      this.camera.fov = 40;
      this.camera.near = 1;
      this.camera.far = Math.max(20000, 10 * d);
      this.camera.up.set(0, 0, 1);
      this.camera.position.copy(centre).add(new Vector3(0.55, -0.65, 0.52).normalize().multiplyScalar(d));
      this.orbit.target.copy(centre);
    }
    this.camera.updateProjectionMatrix();
    this.orbit.update();
    this.cameraIndex = c ? index : 0;
    this.controls?.update();
    this.render();
  }

  // --- drawing ----------------------------------------------------------------------------
  resize() {
    if (!this.renderer) return;
    const w = this.stage.clientWidth || 640, h = this.stage.clientHeight || this.options.height;
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.controls?.resize();
    this.render();
  }

  requestRender() { this.dirty = true; }

  render() {
    if (!this.renderer || !this.scene) return;
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
    this.badge.textContent = this.live ? 'live' : `t = ${this.t.toFixed(3)} s`;
    if (!this.firstFrame) {
      this.firstFrame = performance.now();
      this.resolveReady(this);
    }
  }

  frame(now) {
    requestAnimationFrame(this.loop);
    if (this.playing && this.timeline) {
      if (this.lastFrame !== null) {
        const t = this.t + ((now - this.lastFrame) / 1000) * this.speed;
        if (t >= this.timeline.duration) { this.seek(this.timeline.duration); this.pause(); }
        else this.seek(t);
      }
      this.lastFrame = now;
    }
    if (this.dirty) this.render();
  }

  // --- input ------------------------------------------------------------------------------
  // The nearest body under the pointer and the point hit on it ({S}, mm), or null.
  hitAt(e) {
    if (!this.scene) return null;
    const r = this.renderer.domElement.getBoundingClientRect();
    this.pointer.set(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(this.pointer, this.camera);
    const meshes = this.bodies.filter((b) => b.mesh && b.info.kind !== 'floor' && b.mesh.visible).map((b) => b.mesh);
    const hit = this.raycaster.intersectObjects(meshes, true)[0];  // a visual's pieces are children
    if (!hit) return null;
    const p = this.root.worldToLocal(hit.point.clone());
    return { body: hit.object.userData.body, point: [p.x, p.y, p.z] };
  }
  pick(e) { return this.hitAt(e)?.body ?? null; }

  onPointerMove(e) {
    const b = this.pick(e);
    this.setHovered(b);
    if (b) {
      const r = this.stage.getBoundingClientRect();
      this.label.style.left = `${e.clientX - r.left + 12}px`;
      this.label.style.top = `${e.clientY - r.top + 12}px`;
    }
  }

  setHovered(b) {
    if (b === this.hovered) return;
    this.hovered?.setHover(false);
    this.hovered = b;
    b?.setHover(true);
    this.label.textContent = b ? b.name : '';
    this.label.style.display = b ? 'block' : 'none';
    this.emit('hover', { name: b ? b.name : null });
    this.render();
  }

  onClick(e) {
    const h = this.hitAt(e);
    this.emit('pick', { name: h ? h.body.name : null, point: h ? h.point : null, shift: e.shiftKey });
  }

  onKey(e) {
    if (e.target.closest && e.target.closest('input, select, textarea')) return;
    const k = e.key;
    if (k >= '1' && k <= '6') this.setCamera(Number(k));
    else if (k === '0' || k === 'h') this.setCamera(0);
    else if (k === ' ') this.toggle();
    else if (k === 'ArrowRight') this.step(1);
    else if (k === 'ArrowLeft') this.step(-1);
    else if (k === 'b') this.setRenderMode('box');
    else if (k === 'w') this.setRenderMode('wire');
    else if (k === 'f') this.setRenderMode('flat');
    else if (k === 's') this.setRenderMode('smooth');
    else if (k === 'c') this.setRenderMode(null);
    else return;
    e.preventDefault();
  }

  dispose() {
    this.resizeObserver?.disconnect();
    this.renderer?.dispose();
    this.container.replaceChildren();
  }
}

export function createView(container, options) {
  return new View(container, options);
}
