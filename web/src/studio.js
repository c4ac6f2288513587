// The studio's 3D view (docs/studio.md): the reports' viewer, drawing the cell live from the
// studio's state (every body where the engine put it: setPoses of the state's poses), playing
// the path COMPUTE timed and the one VET ran with its findings on the timeline, and the
// studio's marks: the live clearance's nearest pair, two points measured by clicking, the
// workspace map at the tool's height, and refusals written over the view where the user looks.
//
//   const sv = new StudioView(element, { api });   // api(path, body) -> { ok, status, body }
//   await sv.start();                              // GET /api/scene: the cell as it is now
//   sv.setState(state);                            // each state the server pushes
//   sv.showScene(doc, 'path' | 'vet');             // a computed or vetted path: play it
//   sv.setMeasuring(true); sv.setMap(true); sv.say('refused: ...', true);
//   sv.setGizmo(true);                             // the handle that drags the tool (gizmo.js)
import { Group } from 'three';
import { createView } from './viewer.js';
import { Gizmo } from './gizmo.js';
import { CLEARANCE_COLOURS, clearanceClass, pointMark, segmentMark, workspaceMark } from './marks.js';

export class StudioView {
  constructor(container, { api, height = 460, wristCompensation = () => false } = {}) {
    this.api = api;
    this.wristCompensation = wristCompensation;
    this.gizmo = null;       // made when first asked for (it needs the renderer)
    this.view = createView(container, { controls: true, height, keys: 'view' });
    this.kind = null;        // what the view holds: 'cell' (the cell now), 'path', 'vet'
    this.state = null;
    this.pair = new Group();
    this.measured = new Group();
    this.map = new Group();
    this.view.overlay.add(this.pair, this.measured, this.map);
    this.notice = document.createElement('div');
    this.notice.className = 'olp-notice';
    this.view.stage.appendChild(this.notice);
    this.staleNote = document.createElement('div');
    this.staleNote.className = 'olp-stale';
    this.staleNote.textContent = 'the program changed: COMPUTE or VET again to play it';
    this.view.stage.appendChild(this.staleNote);
    this.stale = false;
    this.measuring = false;
    this.picks = [];
    this.listeners = { measure: [] };
    this.mapOn = false;
    this.mapKey = null;
    this.mapData = null;
    this.view.on('pick', (e) => this.onPick(e));
    // The cell's own document has no timeline to play: whatever seeks it, the bodies stay
    // where the studio has them now.
    this.view.on('time', () => {
      if (this.kind === 'cell' && !this.view.live && this.state) this.view.setPoses(this.state.poses);
    });
  }

  on(event, fn) { this.listeners[event]?.push(fn); }

  async start() {
    const r = await this.api('/api/scene');
    if (r.ok) this.showScene(r.body, 'cell');
    return r.ok;
  }

  // Shows a scene document of this cell: 'cell' (now), or a timed path to play ('path', and
  // 'vet' with its findings on the timeline and in the panel).
  showScene(doc, kind) {
    const first = !this.view.doc;
    this.view.load(doc, { keepCamera: !first });
    this.kind = kind;
    this.setStale(false);
    if (kind === 'cell') {
      if (this.state) this.view.setPoses(this.state.poses);
    } else {
      this.view.seek(0);
      this.view.play();
    }
  }

  // The studio's state, as each snapshot and state message carries it.
  setState(state) {
    this.state = state;
    // Objects renamed or made fixed: the cell's document is redrawn.
    const stale = this.view.doc && state.objects.some((o) => {
      const b = this.view.byName.get(o.name);
      return !b || b.info.fixed !== o.fixed;
    });
    if (stale && this.view.renderer) {
      this.start();
      return;
    }
    // Only a move redraws: a message that changed nothing drawn (the log line of COMPUTE)
    // leaves a playback running.
    const key = JSON.stringify(state.poses);
    const moved = key !== this.posesKey;
    this.posesKey = key;
    if (moved || this.kind === 'cell') this.view.setPoses(state.poses);
    this.drawPair(state.clearance);
    this.gizmo?.setState(state);
    if (this.mapOn) this.requestMap();
  }

  // The program or the cell changed after the path shown was computed: it is marked as old.
  programChanged() { if (this.kind === 'path' || this.kind === 'vet') this.setStale(true); }
  setStale(on) {
    this.stale = on;
    this.staleNote.style.display = on ? 'block' : 'none';
  }

  drawPair(c) {
    this.pair.clear();
    if (c && c.points && c.points.length === 2)
      this.pair.add(segmentMark(c.points[0], c.points[1], CLEARANCE_COLOURS[clearanceClass(c)]));
    this.view.requestRender();
  }

  // A message over the view; a refusal stays until the next message, anything else fades.
  say(text, refused) {
    clearTimeout(this.noticeTimer);
    this.notice.textContent = text || '';
    this.notice.className = 'olp-notice' + (text ? (refused ? ' refused' : ' ok') : '');
    if (text && !refused) this.noticeTimer = setTimeout(() => this.say(''), 4000);
  }

  // --- the tool gizmo: drag the tool point in {S} ------------------------------------------
  setGizmo(on) {
    if (!this.view.renderer) return;
    if (!this.gizmo && on) this.gizmo = new Gizmo(this.view, { api: this.api, wristCompensation: this.wristCompensation });
    if (!this.gizmo) return;
    this.gizmo.setState(this.state);
    this.gizmo.setEnabled(on);
  }

  // --- measuring: two points clicked on bodies, their distance --------------------------
  setMeasuring(on) {
    this.measuring = on;
    this.picks = [];
    this.measured.clear();
    this.view.requestRender();
    this.emitMeasure();
  }

  onPick({ name, point }) {
    if (!this.measuring || !point) return;
    if (this.picks.length === 2) { this.picks = []; this.measured.clear(); }
    this.picks.push({ name, point });
    this.measured.add(pointMark(point, 0x1f3f8f, 10));
    if (this.picks.length === 2) this.measured.add(segmentMark(this.picks[0].point, this.picks[1].point, 0x1f3f8f));
    this.view.requestRender();
    this.emitMeasure();
  }

  // The points picked (1 or 2) and, with two, their distance (mm).
  measurement() {
    const [a, b] = this.picks;
    const distance = a && b ? Math.hypot(b.point[0] - a.point[0], b.point[1] - a.point[1], b.point[2] - a.point[2]) : null;
    return { points: this.picks.map((p) => ({ ...p })), distance };
  }

  emitMeasure() { for (const fn of this.listeners.measure) fn(this.measurement()); }

  // --- the workspace map at the tool's height ----------------------------------------------------
  setMap(on) {
    this.mapOn = on;
    this.mapKey = null;
    if (on) this.requestMap();
    else { this.map.clear(); this.mapData = null; this.view.requestRender(); }
  }

  // The map depends on the tool's height and pitch: asked again only when they change.
  async requestMap() {
    const c = this.state && this.state.controller;
    if (!c) return;
    const key = `${c.z.toFixed(2)} ${c.pitch.toFixed(2)}`;
    if (key === this.mapKey) return;
    if (this.mapBusy) { this.mapAgain = true; return; }
    this.mapKey = key;
    this.mapBusy = true;
    try {
      const r = await this.api('/api/workspace');
      if (r.ok && this.mapOn) {
        this.mapData = r.body;
        this.map.clear();
        this.map.add(workspaceMark(r.body));
        this.view.requestRender();
      }
    } finally {
      this.mapBusy = false;
      if (this.mapAgain) { this.mapAgain = false; this.requestMap(); }
    }
  }
}
