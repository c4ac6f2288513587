// The studio's page (docs/studio.md): the controls of tools/studio/page.html tied to the
// studio's API. The page's HTML holds the layout; this module, bundled with the viewer, does
// the rest: startStudio() is its whole bootstrap.
//
// Sliders act while they are dragged: each input event asks for the sliders' values, with at
// most one request in flight; events that arrive meanwhile make one more request when the
// answer comes, with the values as they are then (latest()). Every name and message is put into the page as
// text (textContent), never parsed as markup.
import { StudioView } from './studio.js';
import { testHook } from './hook.js';
import { clearanceClass } from './marks.js';

const $ = (id) => document.getElementById(id);
// A number to `d` decimals, never "-0.00".
const fixedText = (v, d) => { const t = v.toFixed(d); return /^-0\.?0*$/.test(t) ? t.slice(1) : t; };

// An element built from data: text is set as text, never parsed as markup.
function el(tag, props = {}, ...children) {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
}

// A sender that keeps one request in flight: push() sends now or, while a request is under
// way, once more when it has answered (any number of pushes meanwhile make that one request).
// `send` reads what it sends when it goes, so the last value wins. `sent(v, ms, at)` hears of
// each answer: what send gave, the ms since the first push it answers (made at `at`).
export function latest(send, sent = () => {}) {
  let busy = false;
  let since = null;
  return async function push() {
    if (since === null) since = performance.now();
    if (busy) return;
    busy = true;
    try {
      while (since !== null) {
        const at = since;
        since = null;
        const v = await send();
        sent(v, performance.now() - at, at);
      }
    } finally {
      busy = false;
    }
  };
}

// A logged line with its numbers to at most two decimals (`j1 36.03`, `goto 0 300 150 -90 0`):
// the studio keeps them exact, the log is read by a person.
export function shortNumbers(line) {
  return line.replace(/(?<![\w.])-?\d+(?:\.\d*)?(?:e[-+]?\d+)?(?![\w.])/gi, (m) => {
    const v = Number(m).toFixed(2).replace(/\.?0+$/, '');
    return v === '-0' ? '0' : v;
  });
}

// Controller coordinates: the axis, its slider's range and the coarse and fine steps.
const CART = [
  ['x', -700, 700, 10, 1], ['y', -700, 700, 10, 1], ['z', -300, 900, 10, 1],
  ['pitch', -180, 180, 5, 0.5], ['roll', -180, 180, 5, 0.5],
];
// A slider in fine mode spans this many coarse steps about where it stands.
const FINE_SPAN = 4;

export function startStudio() {
  const token = new URLSearchParams(location.search).get('token') || '';
  let snap = null;
  let studioView = null;
  const timing = { slider: [] };  // ms from an input event to its drawn state (the tests read it)

  async function api(path, body) {
    const opts = { method: body === undefined ? 'GET' : 'POST', headers: { 'X-Olp-Token': token } };
    if (body !== undefined) { opts.body = JSON.stringify(body); opts.headers['Content-Type'] = 'application/json'; }
    const r = await fetch(path, opts);
    let j = {};
    try { j = await r.json(); } catch (e) { j = { error: 'no answer' }; }
    if (!r.ok) say(j.error || ('HTTP ' + r.status), true); else say('', false);
    // An answer that carries the state draws it at once (the socket's copy follows).
    if (r.ok && j && j.joints && j.poses) onState(j);
    return { ok: r.ok, status: r.status, body: j };
  }
  function say(text, refused) {
    const m = $('message');
    m.textContent = text;
    m.className = text ? (refused ? 'refused' : 'ok') : '';
    if (studioView) studioView.say(text, refused);
  }
  const fine = (ev) => $('fine').checked || (ev && ev.shiftKey);
  const frame = () => document.querySelector('input[name=frame]:checked').value;

  // -- sliders, fields and steps ---------------------------------------------------------
  // A row: name, slider (at least 300 px), the value's field, - and +. The rows of one group
  // (the joints and the gripper; the controller's X Y Z P R) share one sender: what it sends
  // is every slider of the group as it stands when the request goes.
  function sliderRow(parent, id, name, { min, max, coarse, fineStep, push, onStep }) {
    const slider = el('input', { type: 'range', min, max, step: 'any', id });
    slider.dataset.min = min;
    slider.dataset.max = max;
    const field = el('input', { type: 'number', step: 'any', id: id + '-value', title: name + ': type a value, Enter goes there' });
    const minus = el('button', { textContent: '-' }), plus = el('button', { textContent: '+' });
    parent.append(el('div', { className: 'row' }, el('span', { textContent: name }), slider, field, minus, plus));
    let dragging = false;
    slider.addEventListener('pointerdown', () => { dragging = true; });
    window.addEventListener('pointerup', () => { dragging = false; });
    slider.addEventListener('input', () => push());
    field.addEventListener('change', () => {
      if (field.value.trim() === '' || !Number.isFinite(Number(field.value))) return;
      slider.min = slider.dataset.min; slider.max = slider.dataset.max;
      slider.value = field.value;
      push();
    });
    minus.onclick = (ev) => onStep(-(fine(ev) ? fineStep : coarse));
    plus.onclick = (ev) => onStep(fine(ev) ? fineStep : coarse);
    return { slider, field, value: () => Number(slider.value), show(v, digits) {
      if (!dragging) {
        if ($('fine').checked) {  // fine: the slider spans a few steps about the value
          slider.min = Math.max(Number(slider.dataset.min), v - FINE_SPAN * coarse);
          slider.max = Math.min(Number(slider.dataset.max), v + FINE_SPAN * coarse);
        } else { slider.min = slider.dataset.min; slider.max = slider.dataset.max; }
        slider.value = v;
      }
      if (document.activeElement !== field) field.value = fixedText(v, digits);
    } };
  }
  // The response time: from the input event to the frame that draws its state.
  const timed = (v, ms, at) => requestAnimationFrame(() => timing.slider.push(performance.now() - at));

  const cartRows = {};
  const pushCart = latest(() => {
    const c = {};
    for (const [axis] of CART) c[axis] = cartRows[axis].value();
    return api('/api/goto', { controller: c });
  }, timed);
  for (const [axis, min, max, coarse, f] of CART)
    cartRows[axis] = sliderRow($('cartesian'), 'c-' + axis, axis.toUpperCase(), {
      min, max, coarse, fineStep: f, push: pushCart,
      onStep: (d) => api('/api/jog', { axis, delta: d, frame: frame(), wrist_compensation: $('wrist').checked }),
    });
  const jointRows = [];
  let gripRow = null;
  const pushJoints = latest(() => api('/api/joints', { joints: jointRows.map((r) => r.value()), gripper: gripRow.value() }), timed);
  function buildJoints(s) {
    s.limits.joints.forEach((j, i) => {
      jointRows.push(sliderRow($('joints'), 'j' + (i + 1), 'J' + (i + 1), {
        min: j.min, max: j.max, coarse: 5, fineStep: 0.5, push: pushJoints,
        onStep: (d) => api('/api/jog', { axis: 'j' + (i + 1), delta: d }),
      }));
    });
    gripRow = sliderRow($('joints'), 'grip', 'grip', {
      min: 0, max: s.limits.gripper, coarse: 10, fineStep: 1, push: pushJoints,
      onStep: (d) => api('/api/joints', { joints: snap.state.joints, gripper: Math.min(Math.max(snap.state.gripper + d, 0), s.limits.gripper) }),
    });
    for (const k of ['x', 'y', 'z', 'pitch', 'roll'])
      $('goto').append(el('label', {}, k + ' ', el('input', { type: 'number', step: 'any', id: 'goto-' + k })));
    for (const k of ['x', 'y', 'z', 'rz', 'ry', 'rx'])
      $('object-pose').append(el('label', {}, k + ' ', el('input', { type: 'number', step: 'any', id: 'obj-' + k })));
  }
  $('goto-button').onclick = () => {
    const c = {};
    for (const k of ['x', 'y', 'z', 'pitch', 'roll']) {
      const v = $('goto-' + k).value.trim();
      if (v === '' || !Number.isFinite(Number(v))) { say(`GO TO: ${k} is empty; give every coordinate`, true); return; }
      c[k] = Number(v);
    }
    api('/api/goto', { controller: c });
  };
  for (const r of document.querySelectorAll('input[name=frame]')) r.onchange = () => api('/api/mode', { frame: r.value });
  $('wrist').onchange = () => api('/api/mode', { wrist_compensation: $('wrist').checked });
  $('fine').onchange = () => { if (snap) renderState(snap.state); };

  // -- points ------------------------------------------------------------------------------
  for (const b of document.querySelectorAll('[data-points]'))
    b.onclick = () => {
      const action = b.dataset.points;
      const body = { action };
      const cur = snap ? snap.state.current : -1;
      if (action === 'insert') body.index = Math.max(cur, 0);
      else if (action !== 'add' && action !== 'via' && cur >= 0) body.index = cur;
      api('/api/points', body);
    };
  const fixed = (v, d) => el('td', { textContent: fixedText(v, d), className: 'num' });
  function renderPoints(p, s) {
    const tb = $('points');
    tb.replaceChildren();
    p.points.forEach((pt, i) => {
      const tr = document.createElement('tr');
      if (i === s.current) tr.className = 'current';
      const option = (v, on) => el('option', { textContent: String(v), defaultSelected: on });
      const c = pt.controller;
      const move = el('select', { className: 'move', title: 'J: joint interpolation; L: a straight line' }, option('J', pt.interp === 'J'), option('L', pt.interp === 'L'));
      const k = el('input', { type: 'number', min: 0, step: 1, value: pt.line_steps, title: 'k: intermediate positions of a line (0: as the dialect chooses)', disabled: pt.interp !== 'L' });
      tr.append(el('td', { textContent: String(pt.number) }), el('td', { textContent: `${pt.segment} ${pt.via}` }),
        fixed(c.x, 1), fixed(c.y, 1), fixed(c.z, 1), fixed(c.pitch, 1), fixed(c.roll, 1),
        el('td', {}, move, k),
        el('td', {}, el('select', { className: 'speed' }, ...[...Array(10).keys()].map((n) => option(n, n === pt.speed)))),
        el('td', {}, el('select', { className: 'accel' }, option('H', pt.accel === 'H'), option('L', pt.accel === 'L'))),
        fixed(pt.grip, 1), el('td', { textContent: pt.hold.join(' ') }));
      tr.onclick = (ev) => { if (!['SELECT', 'OPTION', 'INPUT'].includes(ev.target.tagName)) api('/api/points', { action: 'select', index: i }); };
      const speed = tr.querySelector('select.speed'), accel = tr.querySelector('select.accel');
      const setMove = () => api('/api/points', { action: 'set', index: i, move: move.value, k: Number(k.value) || 0 });
      move.onchange = setMove;
      k.onchange = setMove;
      speed.onchange = () => api('/api/points', { action: 'set', index: i, speed: Number(speed.value) });
      accel.onchange = () => api('/api/points', { action: 'set', index: i, accel: accel.value });
      tb.appendChild(tr);
    });
    // The current row in view inside the list's panel (the page itself does not scroll).
    const cur = tb.children[s.current], panel = $('points-panel');
    if (cur) {
      const head = panel.querySelector('thead').offsetHeight;
      if (cur.offsetTop - head < panel.scrollTop) panel.scrollTop = cur.offsetTop - head;
      else if (cur.offsetTop + cur.offsetHeight > panel.scrollTop + panel.clientHeight)
        panel.scrollTop = cur.offsetTop + cur.offsetHeight - panel.clientHeight;
    }
  }

  // -- compute, vet, export, save, undo --------------------------------------------------------
  function showFindings(rep, text) {
    $('timeline').textContent = `verdict: ${rep.verdict} (cycle ${rep.cycle_time.toFixed(2)} s)`;
    const ul = $('findings');
    ul.replaceChildren();
    for (const f of rep.findings) {
      const li = document.createElement('li');
      li.textContent = `${f.severity} ${f.kind} at ${f.t_worst.toFixed(2)} s (segment ${f.segment}): ${f.message}`;
      const i = ul.children.length;
      li.onclick = () => studioView && studioView.view.selectFinding(i);
      ul.appendChild(li);
    }
    if (text !== undefined) $('report-text').textContent = text;
  }
  $('compute').onclick = async () => {
    const r = await api('/api/path', {});
    if (!r.ok) return;
    $('timeline').textContent = `cycle time ${r.body.path.cycle_time.toFixed(3)} s, ${r.body.path.segments.length} segments`;
    $('findings').replaceChildren();
    if (studioView) studioView.showScene(r.body.scene, 'path');
  };
  async function vet(html) {
    $('timeline').textContent = 'vetting...';
    const r = await api('/api/vet', html ? { html } : {});
    if (!r.ok) { $('timeline').textContent = ''; return r; }
    showFindings(r.body.report, r.body.text);
    if (html && r.body.written) say('wrote ' + r.body.written.join(', '), false);
    if (studioView) studioView.showScene(r.body.scene, 'vet');
    return r;
  }
  $('vet').onclick = () => vet();
  $('vet-html').onclick = () => {
    const f = $('report-file').value.trim();
    if (!f) { say('REPORT: give the HTML file\'s name', true); return; }
    vet(f);
  };
  $('export').onclick = async () => {
    const file = $('export-file').value.trim();
    const body = { dialect: $('dialect').value, force: $('force').checked };
    if (file) body.file = file;
    const r = await api('/api/export', body);
    $('code').hidden = !r.ok;
    if (r.ok) {
      $('code').textContent = r.body.code;
      if (file) say('wrote ' + file, false);
    }
  };
  $('save').onclick = () => api('/api/save', $('save-as').value ? { program: $('save-as').value } : {});
  $('save-cell').onclick = () => {
    const file = snap && snap.program.cell;
    if (file && !window.confirm(`Overwrite ${file}? The records that did not change are kept as they are.`)) return;
    api('/api/save', { cell: true });
  };
  $('undo').onclick = () => api('/api/undo', {});
  $('redo').onclick = () => api('/api/redo', {});
  document.addEventListener('keydown', (ev) => {
    if (!(ev.ctrlKey || ev.metaKey) || ev.key.toLowerCase() !== 'z' && ev.key.toLowerCase() !== 'y') return;
    const t = document.activeElement;
    if (t && (t.tagName === 'INPUT' && t.type !== 'range' && t.type !== 'checkbox' && t.type !== 'radio' || t.tagName === 'TEXTAREA')) return;
    ev.preventDefault();
    api(ev.shiftKey || ev.key.toLowerCase() === 'y' ? '/api/redo' : '/api/undo', {});
  });
  window.addEventListener('beforeunload', (ev) => { if (snap && snap.state.dirty) { ev.preventDefault(); ev.returnValue = ''; } });

  // -- objects -----------------------------------------------------------------------------------
  $('object').onchange = () => renderObject();
  function renderObject() {
    if (!snap) return;
    const o = snap.state.objects.find((x) => x.name === $('object').value);
    if (!o) return;
    ['x', 'y', 'z', 'rz', 'ry', 'rx'].forEach((k, i) => { if (document.activeElement !== $('obj-' + k)) $('obj-' + k).value = o.initial[i].toFixed(2); });
    $('object-fixed').checked = o.fixed;
    if (document.activeElement !== $('object-name')) $('object-name').value = o.name;
  }
  $('object-set').onclick = () => api('/api/object', { name: $('object').value, pose: ['x', 'y', 'z', 'rz', 'ry', 'rx'].map((k) => Number($('obj-' + k).value)) });
  $('object-reset').onclick = () => api('/api/object', { name: $('object').value, reset: true });
  $('object-fixed').onchange = () => api('/api/object', { name: $('object').value, fixed: $('object-fixed').checked });
  $('object-rename').onclick = () => api('/api/object', { name: $('object').value, rename: $('object-name').value });

  // -- command window ------------------------------------------------------------------------------
  async function command(line) {
    const r = await api('/api/command', { line });
    if (r.ok && !r.body.ok) say(r.body.output, true);
    if (r.ok && r.body.report) showFindings(r.body.report, r.body.output);
    if (r.ok && r.body.scene && studioView) studioView.showScene(r.body.scene, r.body.report ? 'vet' : 'path');
    return r;
  }
  $('command').onkeydown = (ev) => {
    if (ev.key !== 'Enter' || !$('command').value.trim()) return;
    const line = $('command').value;
    $('command').value = '';
    command(line);
  };

  // -- teaching by the part: PICK and PLACE add four points each (the commands of the same names)
  $('pick').onclick = () => {
    if (!$('pick-object').value) { say('PICK: choose the part to pick', true); return; }
    command('pick ' + $('pick-object').value);
  };
  $('place').onclick = () => {
    const x = $('place-x').value.trim(), y = $('place-y').value.trim();
    if (x === '' || y === '' || !Number.isFinite(Number(x)) || !Number.isFinite(Number(y))) {
      say('PLACE: give x and y, where the part goes down', true);
      return;
    }
    command(`place ${Number(x)} ${Number(y)}`);
  };
  $('guard').onchange = () => command('guard ' + ($('guard').checked ? 'on' : 'off'));

  // -- the 3D view: the cell live, the computed path, measuring, the workspace map -------------------
  studioView = new StudioView($('view3d'), { api, height: 440, wristCompensation: () => $('wrist').checked });
  window.olpView = testHook(studioView.view);
  studioView.on('measure', (m) => {
    const f = (p) => p.point.map((v) => v.toFixed(1)).join(' ');
    $('measure-readout').textContent = !m.points.length ? (studioView.measuring ? 'click a point on a body' : '') :
      m.points.map((p, i) => `${'AB'[i]} ${f(p)} (${p.name})`).join('  ') +
      (m.distance === null ? '' : `  distance ${m.distance.toFixed(2)} mm`);
  });
  $('measure').onchange = () => studioView.setMeasuring($('measure').checked);
  $('workspace').onchange = () => studioView.setMap($('workspace').checked);
  $('gizmo').onchange = () => studioView.setGizmo($('gizmo').checked);

  // -- the state -----------------------------------------------------------------------------------
  let built = false;
  let stateKey = null;
  // A state from an answer or the socket; the same state twice is drawn once.
  function onState(s) {
    if (!snap) return;
    const key = JSON.stringify(s.poses) + s.current + s.dirty + s.gripper + s.guard + s.frame + s.wrist_compensation;
    snap.state = s;
    if (key === stateKey) return;
    stateKey = key;
    renderState(s);
  }
  function renderState(s) {
    if (!built) { buildJoints(s); built = true; }
    s.joints.forEach((q, i) => jointRows[i].show(q, 2));
    gripRow.show(s.gripper, 1);
    for (const k of ['x', 'y', 'z', 'pitch', 'roll']) {
      cartRows[k].show(s.controller[k], 2);
      if (document.activeElement !== $('goto-' + k)) $('goto-' + k).value = fixedText(s.controller[k], 2);
    }
    document.querySelector(`input[name=frame][value=${s.frame}]`).checked = true;
    $('wrist').checked = s.wrist_compensation;
    $('label').textContent = `${s.point}:${s.segment} ${s.via}`;
    $('dirty').textContent = s.dirty ? '\u25cf unsaved changes' : '';
    document.title = (s.dirty ? '* ' : '') + 'olp studio';
    const cl = $('clearance');
    cl.className = clearanceClass(s.clearance);
    cl.textContent = s.clearance.distance === null ? 'nothing near' :
      `${s.clearance.distance.toFixed(1)} mm  ${s.clearance.bodies[0]} \u2013 ${s.clearance.bodies[1]}`;
    [...$('points').children].forEach((tr, i) => { tr.className = i === s.current ? 'current' : ''; });
    const held = $('held');
    held.replaceChildren();
    for (const o of s.objects) {
      if (o.fixed) continue;
      const box = el('input', { type: 'checkbox', defaultChecked: o.held });
      box.onchange = (ev) => api('/api/hold', { object: o.name, held: ev.target.checked });
      held.appendChild(el('label', { className: 'object' }, box, ' ' + o.name));
    }
    $('guard').checked = s.guard;
    const free = s.objects.filter((o) => !o.fixed).map((o) => o.name), pick = $('pick-object');
    if (pick.dataset.names !== free.join('\n')) {
      const was = pick.value;
      pick.replaceChildren(...free.map((n) => el('option', { textContent: n })));
      pick.dataset.names = free.join('\n');
      if (free.includes(was)) pick.value = was;
    }
    const sel = $('object'), chosen = sel.value;
    const names = s.objects.map((o) => o.name).join('\n');
    if (sel.dataset.names !== names) {
      sel.replaceChildren(...s.objects.map((o) => el('option', { textContent: o.name })));
      sel.dataset.names = names;
      if (chosen && s.objects.some((o) => o.name === chosen)) sel.value = chosen;
    }
    renderObject();
    if (studioView) studioView.setState(s);
  }
  function appendLog(entries) {
    const log = $('log');
    for (const e of entries) {
      const d = document.createElement('div');
      d.textContent = '> ' + shortNumbers(e.line) + (e.text ? '\n' + e.text : '');
      if (!e.ok) d.className = 'bad';
      log.appendChild(d);
    }
    while (log.children.length > 200) log.firstChild.remove();
    log.scrollTop = log.scrollHeight;
  }
  // A snapshot (when a page opens and after a change to the program or the cell): everything.
  function render(m) {
    snap = m;
    stateKey = null;
    $('files').textContent = `${m.program.cell}  ${m.program.path || '(new program)'}`;
    renderPoints(m.program, m.state);
    onState(m.state);
    $('log').replaceChildren();
    appendLog(m.log);
  }
  const modelKey = (m) => JSON.stringify([m.program.points, m.state.objects.map((o) => [o.name, o.fixed, o.initial])]);
  function onMessage(m) {
    if (m.type === 'snapshot') {
      // Only a change of the points or the objects makes a path shown old: a save (under
      // another name too) does not.
      if (snap && studioView && modelKey(snap) !== modelKey(m)) studioView.programChanged();
      render(m);
    } else if (m.type === 'state' && snap) {
      snap.log = snap.log.concat(m.log).slice(-200);
      onState(m.state);
      appendLog(m.log);
    }
  }
  function connect() {
    const ws = new WebSocket(`ws://${location.host}/ws?token=${encodeURIComponent(token)}`);
    ws.onmessage = (ev) => onMessage(JSON.parse(ev.data));
    ws.onclose = () => { say('connection to the studio lost; retrying', true); setTimeout(connect, 1000); };
  }
  // The help, from the command table the parser is made of.
  api('/api/commands').then((r) => {
    if (!r.ok) return;
    $('help').replaceChildren(...r.body.commands.map((c) => el('div', {}, el('code', { textContent: c.usage }), ' ' + c.help)));
  });
  window.olpStudio = { snapshot: () => snap, api, view: studioView, timing };
  connect();
  studioView.start();
}
