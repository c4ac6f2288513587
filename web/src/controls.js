// The controls under the view: play / pause / step / speed, the camera presets (the cell's
// CAMERA records, keys 1-6), RS's render modes, a time scrubber with the clearance curve
// drawn under it and the findings marked, and the findings panel. Clicking a finding (in the
// panel or on the scrubber) seeks its worst moment and highlights its two bodies.

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

const MODE_TITLES = { box: 'bounding boxes (b)', wire: 'wire frame (w)', flat: 'flat shaded (f)', smooth: 'smooth shaded (s)' };

export class Controls {
  constructor(view, container) {
    this.view = view;
    this.bar = el('div', { class: 'olp-bar' });
    this.playButton = el('button', { type: 'button', class: 'olp-play', title: 'play / pause (space)', onclick: () => view.toggle() }, 'play');
    const back = el('button', { type: 'button', title: 'previous frame (left arrow)', onclick: () => view.step(-1) }, '\u25c0 step');
    const fwd = el('button', { type: 'button', title: 'next frame (right arrow)', onclick: () => view.step(1) }, 'step \u25b6');
    this.speedSelect = el('select', { title: 'playback speed', onchange: (e) => view.setSpeed(Number(e.target.value)) });
    for (const s of view.speeds()) this.speedSelect.append(el('option', { value: String(s) }, `${s}\u00d7`));
    this.clock = el('span', { class: 'olp-clock' });
    this.cameraGroup = el('span', { class: 'olp-group', title: 'the cell\u2019s cameras (keys 1-6; 0: the whole cell)' });
    this.modeGroup = el('span', { class: 'olp-group' });
    this.modeButtons = new Map();
    const cellMode = el('button', { type: 'button', title: 'as the cell says (c)', onclick: () => view.setRenderMode(null) }, 'cell');
    this.modeButtons.set(null, cellMode);
    this.modeGroup.append(cellMode);
    for (const m of ['box', 'wire', 'flat', 'smooth']) {
      const b = el('button', { type: 'button', title: MODE_TITLES[m], onclick: () => view.setRenderMode(m) }, m);
      this.modeButtons.set(m, b);
      this.modeGroup.append(b);
    }
    this.bar.append(this.playButton, back, fwd, this.speedSelect, this.clock,
      el('span', { class: 'olp-sep' }, 'camera'), this.cameraGroup,
      el('span', { class: 'olp-sep' }, 'draw'), this.modeGroup);
    this.scrubber = el('canvas', { class: 'olp-scrubber', height: '84' });
    this.programLine = el('div', { class: 'olp-program-line', title: 'the program line the robot runs now' });
    this.panel = el('div', { class: 'olp-findings' });
    container.append(this.bar, this.scrubber, this.programLine, this.panel);

    let dragging = false;
    const seekAt = (e) => {
      const f = this.findingAt(e);
      if (f !== null && !dragging) { view.selectFinding(f); return; }
      view.pause();
      view.seek(this.timeAt(e));
    };
    this.scrubber.addEventListener('pointerdown', (e) => {
      seekAt(e);
      dragging = true;
      this.scrubber.setPointerCapture(e.pointerId);
    });
    this.scrubber.addEventListener('pointermove', (e) => {
      if (dragging) view.seek(this.timeAt(e));
      this.scrubber.style.cursor = this.findingAt(e) !== null ? 'pointer' : 'ew-resize';
    });
    this.scrubber.addEventListener('pointerup', () => { dragging = false; });
  }

  load(doc) {
    this.doc = doc;
    this.cameraGroup.replaceChildren();
    const home = el('button', { type: 'button', title: 'the whole cell (0)', onclick: () => this.view.setCamera(0) }, 'all');
    this.cameraButtons = new Map([[0, home]]);
    this.cameraGroup.append(home);
    for (const c of doc.cameras || []) {
      const b = el('button', { type: 'button', title: `CAMERA ${c.index} (key ${c.index})`, onclick: () => this.view.setCamera(c.index) }, String(c.index));
      this.cameraButtons.set(c.index, b);
      this.cameraGroup.append(b);
    }
    this.buildPanel(doc);
    this.resize();
  }

  buildPanel(doc) {
    this.panel.replaceChildren();
    this.findingItems = [];
    const r = doc.report;
    if (!r) {
      const still = !(doc.timeline && doc.timeline.duration > 0);
      this.panel.append(el('p', { class: 'olp-note' }, still ? 'The cell at one moment: no path to play.' : 'A timed path, not vetted: no findings.'));
      return;
    }
    const list = el('ol', { class: 'olp-finding-list' });
    r.findings.forEach((f, i) => {
      const when = `t = ${f.t_worst.toFixed(3)} s`;
      const dist = f.distance != null ? `, ${f.distance.toFixed(2)} mm` : '';
      const item = el('li', { class: `olp-finding ${f.severity}`, 'data-finding': String(i) },
        el('button', { type: 'button', class: 'olp-finding-button', onclick: () => this.view.selectFinding(i) },
          el('b', {}, `${i + 1} ${f.kind}`), ` ${f.bodies.join(' \u2194 ')} \u2014 ${when}${dist}`));
      this.findingItems.push(item);
      list.append(item);
    });
    if (r.findings.length === 0) this.panel.append(el('p', { class: 'olp-note' }, 'No findings.'));
    else this.panel.append(list);
  }

  // --- the scrubber -----------------------------------------------------------------------
  geometry() {
    const w = this.scrubber.width / this.ratio, h = this.scrubber.height / this.ratio;
    return { w, h, ml: 8, mr: 8, top: 6, bottom: h - 16 };
  }
  timeAt(e) {
    const r = this.scrubber.getBoundingClientRect();
    const { w, ml, mr } = this.geometry();
    const x = ((e.clientX - r.left) / r.width) * w;
    return ((x - ml) / (w - ml - mr)) * this.view.duration();
  }
  xOf(t) {
    const { w, ml, mr } = this.geometry();
    const T = Math.max(this.view.duration(), 1e-9);
    return ml + ((w - ml - mr) * Math.min(Math.max(t, 0), T)) / T;
  }
  findingAt(e) {
    const r = this.scrubber.getBoundingClientRect();
    const x = ((e.clientX - r.left) / r.width) * this.geometry().w;
    const fs = this.view.findings || [];
    let best = null, bd = 7;
    fs.forEach((f, i) => { const d = Math.abs(this.xOf(f.t_worst) - x); if (d < bd) { bd = d; best = i; } });
    return best;
  }

  resize() {
    this.ratio = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(200, this.scrubber.clientWidth || 640);
    this.scrubber.width = Math.round(w * this.ratio);
    this.scrubber.height = Math.round(84 * this.ratio);
    this.update();
  }

  drawScrubber() {
    const c = this.scrubber.getContext('2d');
    if (!c || !this.doc) return;
    const { w, h, top, bottom } = this.geometry();
    c.setTransform(this.ratio, 0, 0, this.ratio, 0, 0);
    c.clearRect(0, 0, w, h);
    c.fillStyle = '#fbfbfb';
    c.fillRect(this.xOf(0), top, this.xOf(this.view.duration()) - this.xOf(0), bottom - top);
    const doc = this.doc;
    const clearance = doc.report ? doc.report.clearance : null;
    // Segments.
    c.strokeStyle = '#c6d0de';
    c.fillStyle = '#5a6f90';
    c.font = '9px sans-serif';
    for (const s of (doc.program && doc.program.segments) || []) {
      const x = Math.round(this.xOf(s.t_start)) + 0.5;
      c.beginPath(); c.moveTo(x, top); c.lineTo(x, bottom); c.stroke();
    }
    // Findings' spans.
    const fs = this.view.findings || [];
    for (const f of fs) {
      c.fillStyle = f.severity === 'fail' ? 'rgba(192,40,60,0.18)' : 'rgba(224,160,0,0.2)';
      const x0 = this.xOf(f.t_start);
      c.fillRect(x0, top, Math.max(2, this.xOf(f.t_end) - x0), bottom - top);
    }
    // The clearance curve, the threshold dashed, on the axes the engine computed for the
    // report's chart too (the document's `chart`: a path alone has no distance axis).
    const curve = doc.curve;
    const chart = doc.chart || { time_ticks: [] };
    const ylo = chart.ylo ?? 0, yhi = chart.yhi ?? 1;
    const Y = (d) => top + ((bottom - top) * (yhi - Math.min(Math.max(d, ylo), yhi))) / (yhi - ylo);
    if (clearance != null) {
      c.strokeStyle = '#d17a00';
      c.setLineDash([5, 3]);
      c.beginPath(); c.moveTo(this.xOf(0), Y(clearance)); c.lineTo(this.xOf(this.view.duration()), Y(clearance)); c.stroke();
      c.setLineDash([]);
    }
    if (curve) {
      c.strokeStyle = '#1f5fbf';
      c.lineWidth = 1.4;
      c.beginPath();
      let pen = false;
      for (let i = 0; i < curve.t.length; ++i) {
        const d = curve.distance[i];
        if (d == null) { pen = false; continue; }
        const x = this.xOf(curve.t[i]), y = Y(d);
        if (pen) c.lineTo(x, y); else c.moveTo(x, y);
        pen = true;
      }
      c.stroke();
      c.lineWidth = 1;
    }
    // Findings' markers at their worst moments.
    fs.forEach((f, i) => {
      const x = this.xOf(f.t_worst), y = Y(f.distance != null ? f.distance : 0);
      c.fillStyle = f.severity === 'fail' ? '#c0283c' : '#d08c00';
      c.beginPath(); c.arc(x, y, i === this.view.selected ? 6 : 4.5, 0, 2 * Math.PI); c.fill();
      c.strokeStyle = '#fff'; c.stroke();
    });
    // Time ticks.
    c.fillStyle = '#555';
    c.font = '10px sans-serif';
    c.textAlign = 'center';
    for (const t of chart.time_ticks) c.fillText(String(t), this.xOf(t), h - 4);
    // Now.
    const x = Math.round(this.xOf(this.view.time())) + 0.5;
    c.strokeStyle = '#111';
    c.lineWidth = 2;
    c.beginPath(); c.moveTo(x, top - 4); c.lineTo(x, bottom + 2); c.stroke();
    c.lineWidth = 1;
  }

  update() {
    const v = this.view;
    this.playButton.textContent = v.playing ? 'pause' : 'play';
    this.speedSelect.value = String(v.speed);
    this.clock.textContent = `${v.time().toFixed(3)} / ${v.duration().toFixed(3)} s`;
    // The program line under the timeline: a selected finding's own at its worst moment, else
    // the line of the move running now.
    const f = v.findings && v.findings[v.selected];
    this.programLine.textContent = f && f.line && v.time() === f.t_worst
      ? `${v.timeline.file}:${f.line}: ${f.command}`
      : (v.timeline ? v.timeline.lineAt(v.time()) : '');
    for (const [m, b] of this.modeButtons) b.classList.toggle('on', m === v.mode);
    for (const [i, b] of this.cameraButtons || []) b.classList.toggle('on', i === v.cameraIndex);
    (this.findingItems || []).forEach((it, i) => it.classList.toggle('on', i === v.selected));
    this.drawScrubber();
  }
}
