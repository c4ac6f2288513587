// The studio's tool gizmo (docs/studio.md): a handle at the tool point that the user drags
// along {S}'s X, Y and Z (or in one of their planes). It computes no kinematics: on release it
// asks the studio for the same world jogs the X, Y and Z steps send (one per axis moved), the
// engine does the inverse kinematics, and the state that comes back redraws the robot. A
// refused jog shows its message as every refusal does (the page's request function says it)
// and the handle goes back to where the tool is.
//
//   const g = new Gizmo(view, { api, wristCompensation: () => false });
//   g.setEnabled(true);          // shown at the tool point of the last state
//   g.setState(state);           // each state: the handle follows the tool unless dragged
//   await g.dragTo([x, y, z]);   // what a drag ending at (x, y, z) does (the tests' way in)
import { Object3D } from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';

const AXES = ['x', 'y', 'z'];
// A drag shorter than this along an axis asks nothing for that axis (mm).
const MIN_STEP = 0.01;

// The tool point of a state: the translation of its tool_pose (row-major 4x4, mm, {S}).
export function toolPoint(state) {
  const m = state && state.tool_pose;
  return m ? [m[3], m[7], m[11]] : null;
}

export class Gizmo {
  constructor(view, { api, wristCompensation = () => false } = {}) {
    this.view = view;
    this.api = api;
    this.wristCompensation = wristCompensation;
    this.enabled = false;
    this.busy = false;        // jogs of a release in flight
    this.state = null;
    this.handle = new Object3D();
    this.handle.name = 'tool-gizmo-handle';
    this.controls = new TransformControls(view.camera, view.renderer.domElement);
    this.controls.setMode('translate');
    this.controls.setSpace('world');
    this.helper = this.controls.getHelper();
    this.helper.name = 'tool-gizmo';
    this.helper.visible = false;
    view.overlay.add(this.handle, this.helper);
    this.controls.addEventListener('change', () => view.requestRender());
    // While the handle is dragged the camera stays; the drag's end is the request.
    this.controls.addEventListener('dragging-changed', (e) => {
      view.orbit.enabled = !e.value;
      if (!e.value) this.release();
    });
  }

  setEnabled(on) {
    this.enabled = on;
    if (on) this.controls.attach(this.handle);
    else this.controls.detach();
    this.helper.visible = on;
    this.snap();
  }

  setState(state) {
    this.state = state;
    if (!this.controls.dragging && !this.busy) this.snap();
  }

  // The handle back on the tool point.
  snap() {
    const p = toolPoint(this.state);
    if (p) this.handle.position.set(p[0], p[1], p[2]);
    this.handle.updateMatrixWorld(true);
    this.view.requestRender();
  }

  // Where the handle is now (mm, {S}).
  position() { return this.handle.position.toArray(); }

  // A drag that ends at `p`: the handle put there, then what a release does.
  dragTo(p) {
    this.handle.position.set(p[0], p[1], p[2]);
    return this.release();
  }

  // The handle's offset from the tool point, asked of the studio as world jogs, X then Y then
  // Z, each from where the previous one left the tool. The first refusal stops the rest;
  // the answer is { ok, error }. Either way the handle ends on the tool.
  async release() {
    if (this.busy || !this.state) return { ok: false, error: 'busy' };
    const target = this.position();
    this.lastTarget = target;   // where the last drag ended (mm, {S})
    this.busy = true;
    let result = { ok: true, error: null };
    try {
      for (let i = 0; i < 3; ++i) {
        const from = toolPoint(this.state);
        const delta = target[i] - from[i];
        if (Math.abs(delta) < MIN_STEP) continue;
        const r = await this.api('/api/jog', { axis: AXES[i], delta, frame: 'world', wrist_compensation: !!this.wristCompensation() });
        const state = r.ok ? r.body : r.body && r.body.state;
        if (state && state.tool_pose) this.state = state;
        if (!r.ok) { result = { ok: false, error: (r.body && r.body.error) || `HTTP ${r.status}` }; break; }
      }
    } finally {
      this.busy = false;
      this.snap();
    }
    return result;
  }

  dispose() {
    this.controls.detach();
    this.controls.dispose();
    this.view.overlay.remove(this.handle, this.helper);
  }
}
