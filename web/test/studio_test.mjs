// Browser tests of the studio's 3D view: `olp studio` serves on 127.0.0.1 (port 0), headless
// Chromium (software WebGL) opens the page, and what the view draws is read through
// window.olpView and compared with the engine's answers (olp_engine_poses: forward kinematics
// of the timed path), not with pixels.
//
//   node test/studio_test.mjs --olp BIN --poses BIN --chromium BIN --out DIR --scenes DIR
//
// Checks: the view draws every body of the cell; jogging with the joint sliders moves the
// drawn arm to the engine's pose of those joints; COMPUTE plays the path to its end, where
// every body is drawn as the engine has it; a second tab follows; a refusal shows over the
// view; the gizmo moves the tool through the engine, a drag out of reach is refused, and a
// mouse drag on its arrow does not turn the camera;
// measuring reads the distance of two clicked points; the workspace map is drawn as
// the engine gave it; VET of a failing scene marks its findings on the timeline, and clicking
// one seeks its worst moment and highlights its bodies. Screenshots go to DIR.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import puppeteer from 'puppeteer-core';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['olp', 'poses', 'chromium', 'out', 'scenes'])
  if (!args[k]) { console.error(`studio_test: --${k} is required`); process.exit(2); }
fs.mkdirSync(args.out, { recursive: true });

const failures = [];
const check = (ok, what) => {
  if (ok) console.log(`ok: ${what}`);
  else { console.log(`FAILED: ${what}`); failures.push(what); }
};
const servers = [];
function studio(cell, program) {
  const child = spawn(args.olp, ['studio', cell, program, '--no-open', '--token', 'viewtest'], { stdio: ['ignore', 'pipe', 'inherit'] });
  servers.push(child);
  return new Promise((resolve, reject) => {
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=viewtest/);
      if (m) resolve(m[0]);
    });
    child.on('exit', (code) => reject(new Error(`olp studio exited ${code}`)));
  });
}
// The largest difference between two lists of row-major 4x4 poses by name, in units of
// 1e-3 mm (translation) and 1e-5 (rotation): <= 1 is equal.
function poseError(got, want) {
  let worst = 0, at = '';
  for (const [name, m] of Object.entries(want)) {
    const g = got[name];
    if (!g) return { worst: Infinity, at: `${name} not drawn` };
    for (let k = 0; k < 12; ++k) {
      const e = Math.abs(g[k] - m[k]) / (k % 4 === 3 ? 1e-3 : 1e-5);
      if (e > worst) { worst = e; at = `${name} entry ${k}: ${g[k]} vs ${m[k]}`; }
    }
  }
  return { worst, at };
}
const engine = (cell, program, times) =>
  JSON.parse(execFileSync(args.poses, [cell, program, ...times.map(String)], { encoding: 'utf8' }));

const browser = await puppeteer.launch({
  executablePath: args.chromium,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-dev-shm-usage', '--no-first-run', '--no-default-browser-check'],
});
const errors = [];
async function open(url) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1500, height: 1000 });
  page.on('pageerror', (e) => errors.push(String(e.message || e)));
  // A refusal is a 409 answer, which the browser logs as a failed resource: that one is meant.
  page.on('console', (m) => { if (m.type() === 'error' && !/status of 409/.test(m.text())) errors.push(m.text()); });
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.olpView && window.olpStudio && window.olpStudio.snapshot(), { timeout: 30000 });
  await page.evaluate(() => window.olpView.ready);
  await page.waitForFunction(() => window.olpView.bodies().length > 0 && window.olpStudio.view.kind === 'cell', { timeout: 30000 });
  return page;
}
const drawnPoses = (page, names) => page.evaluate((names) => Object.fromEntries(names.map((n) => [n, window.olpView.pose(n)])), names);

let code = 0;
try {
  const cell = path.join(args.scenes, 'pick-place/pick-place.olp');
  const program = path.join(args.scenes, 'pick-place/pick-place.pts');
  const url = await studio(cell, program);
  const A = await open(url), B = await open(url);
  await A.bringToFront();  // a tab in the background draws no animation frames

  // Every body of the cell, named as the engine names them.
  const reference = engine(cell, program, [0]);
  const drawn = await A.evaluate(() => window.olpView.bodies());
  check(JSON.stringify([...drawn].sort()) === JSON.stringify([...reference.bodies].sort()),
    `the view draws every body of the cell (${drawn.length})`);

  // COMPUTE: the arrival time of each point, for the engine's poses below.
  await A.click('#compute');
  await A.waitForFunction(() => window.olpStudio.view.kind === 'path', { timeout: 30000 });
  const doc = await A.evaluate(() => window.olpView.view.doc);
  const T = doc.timeline.duration;
  check(T > 0 && doc.program.points.length === 26, `COMPUTE loads the timed path into the view (${doc.program.points.length} points, ${T.toFixed(3)} s)`);
  await A.evaluate(() => window.olpView.view.setSpeed(4));  // the whole cycle, four times as fast
  await A.waitForFunction(() => !window.olpView.view.playing, { timeout: 120000 });
  const end = await A.evaluate(() => window.olpView.time());
  const atEnd = engine(cell, program, [T]).poses[0].pose;
  const e1 = poseError(await drawnPoses(A, Object.keys(atEnd)), atEnd);
  check(Math.abs(end - T) < 1e-9 && e1.worst <= 1, `play reaches the end (t = ${end}) with every body where the engine has it${e1.worst > 1 ? ': ' + e1.at : ''}`);

  // Jogging with the sliders: point 3's joints, one slider at a time, as a user would.
  const pts = fs.readFileSync(program, 'utf8').split('\n').filter((l) => /^\s*\d+\s+\d+\s+\d+\s+\d+\s+\d+\s+-?\d/.test(l));
  const p3 = pts[2].trim().split(/\s+/).map(Number);
  const joints = p3.slice(5, 10), grip = p3[11];
  for (let j = 0; j < 5; ++j) {
    await A.evaluate((j, v) => { const s = document.getElementById('j' + (j + 1)); s.value = v; s.dispatchEvent(new Event('input')); }, j, joints[j]);
    await A.waitForFunction((j, v) => Math.abs(window.olpStudio.snapshot().state.joints[j] - v) < 1e-6, { timeout: 10000 }, j, joints[j]);
  }
  await A.evaluate((v) => { const s = document.getElementById('grip'); s.value = v; s.dispatchEvent(new Event('input')); }, grip);
  await A.waitForFunction((v) => Math.abs(window.olpStudio.snapshot().state.gripper - v) < 1e-6, { timeout: 10000 }, grip);
  const t3 = doc.program.points[2].t;
  const at3 = engine(cell, program, [t3]).poses[0].pose;
  const arm = Object.fromEntries(Object.entries(at3).filter(([n]) => n.startsWith('rvm1.')));
  await A.waitForFunction(() => window.olpView.view.live, { timeout: 10000 });
  const e2 = poseError(await drawnPoses(A, Object.keys(arm)), arm);
  check(e2.worst <= 1, `the sliders move the drawn arm to the engine's pose of point 3's joints (${Object.keys(arm).length} bodies)${e2.worst > 1 ? ': ' + e2.at : ''}`);

  // The second tab drew the same.
  await B.waitForFunction((v) => Math.abs(window.olpStudio.snapshot().state.gripper - v) < 1e-6 && window.olpView.view.live, { timeout: 10000 }, grip);
  const e3 = poseError(await drawnPoses(B, Object.keys(arm)), arm);
  check(e3.worst <= 1, `the second tab draws the arm where the first moved it${e3.worst > 1 ? ': ' + e3.at : ''}`);

  // An edit of the program marks the path shown as old.
  const before = await A.evaluate(() => window.olpStudio.view.stale);
  await A.click('[data-points=add]');
  await A.waitForFunction(() => window.olpStudio.snapshot().program.points.length === 27, { timeout: 10000 });
  const stale = await A.evaluate(() => ({ on: window.olpStudio.view.stale, shown: getComputedStyle(document.querySelector('#view3d .olp-stale')).display !== 'none' }));
  check(!before && stale.on && stale.shown, 'adding a point marks the computed path as old');

  // A refusal shows over the view.
  await A.evaluate(() => window.olpStudio.api('/api/joints', { joints: [0, 200, 0, 0, 0] }));
  const notice = await A.evaluate(() => { const n = document.querySelector('#view3d .olp-notice'); return { text: n.textContent, shown: getComputedStyle(n).display !== 'none' }; });
  check(notice.shown && notice.text.startsWith('joint 2 (shoulder) would leave its range'), `a refusal shows over the view ("${notice.text}")`);

  // The gizmo: its handle stands at the tool point; a drag of it 20 mm along X is asked of
  // the engine (world jogs), and the state the engine gives has the tool there.
  await A.click('#gizmo');
  const state = async () => (await A.evaluate(() => window.olpStudio.api('/api/state'))).body;
  const tp = (s) => [s.tool_pose[3], s.tool_pose[7], s.tool_pose[11]];
  const s0 = await state();
  const g0 = await A.evaluate(() => { const g = window.olpStudio.view.gizmo; return { at: g.position(), shown: g.helper.visible }; });
  check(g0.shown && Math.max(...g0.at.map((v, i) => Math.abs(v - tp(s0)[i]))) < 1e-9,
    `the gizmo shows at the tool point (${tp(s0).map((v) => v.toFixed(2)).join(' ')})`);
  const want = [tp(s0)[0] + 20, tp(s0)[1], tp(s0)[2]];
  const drag = await A.evaluate((p) => window.olpStudio.view.gizmo.dragTo(p), want);
  const s1 = await state();
  const moved = Math.max(...tp(s1).map((v, i) => Math.abs(v - want[i])));
  check(drag.ok && moved < 0.1, `a drag of the gizmo 20 mm along X puts the engine's tool there (off by ${moved.toExponential(2)} mm; x ${tp(s0)[0].toFixed(2)} -> ${tp(s1)[0].toFixed(2)})`);
  await A.waitForFunction((x) => Math.abs(window.olpStudio.snapshot().state.tool_pose[3] - x) < 1e-9, { timeout: 10000 }, tp(s1)[0]);
  const g1 = await A.evaluate(() => window.olpStudio.view.gizmo.position());
  const handDrawn = await A.evaluate(() => window.olpView.pose('rvm1.hand'));
  check(Math.max(...g1.map((v, i) => Math.abs(v - tp(s1)[i]))) < 1e-9 && Math.abs(handDrawn[3] - s1.poses['rvm1.hand'][3]) < 1e-6,
    'after the drag the handle is on the new tool point and the drawn hand is where the engine put it');
  // A drag far out of reach is refused: the joints stay, the refusal shows over the view and
  // in the message bar, and the handle goes back to the tool.
  const far = await A.evaluate((p) => window.olpStudio.view.gizmo.dragTo(p), [want[0] + 3000, want[1], want[2]]);
  const shown = await A.evaluate(() => ({ view: document.querySelector('#view3d .olp-notice').textContent, bar: document.getElementById('message').textContent, refused: document.getElementById('message').className, at: window.olpStudio.view.gizmo.position() }));
  const s2 = await state();
  check(!far.ok && far.error.startsWith('out of the workspace') && JSON.stringify(s2.joints) === JSON.stringify(s1.joints),
    `a drag of the gizmo out of reach is refused and the joints stay (${far.error})`);
  check(shown.view === far.error && shown.bar === far.error && shown.refused === 'refused' && Math.max(...shown.at.map((v, i) => Math.abs(v - tp(s1)[i]))) < 1e-9,
    'the gizmo\'s refusal shows over the view and in the message bar, and the handle snaps back to the tool');
  // The same with the mouse: a drag on the handle's X arrow moves the tool along X only, and
  // the camera does not turn with it. (The arrow points to whichever side of X faces the
  // camera, so the drag goes along the arrow as drawn, by 40 px.)
  const arrow = await A.evaluate(() => {
    const v = window.olpView.view, g = window.olpStudio.view.gizmo;
    g.helper.updateMatrixWorld(true);
    const x = g.controls._gizmo.picker.translate.children.find((o) => o.name === 'X');
    const project = (p) => {
      const q = p.clone().project(v.camera);
      const r = v.renderer.domElement.getBoundingClientRect();
      return [r.left + ((q.x + 1) / 2) * r.width, r.top + ((1 - q.y) / 2) * r.height];
    };
    x.geometry.computeBoundingBox();  // the arrow's picking shape, its transform baked in
    const centre = x.geometry.boundingBox.getCenter(new (v.camera.position.constructor)()).applyMatrix4(x.matrixWorld);
    const a = project(g.handle.position), b = project(centre);
    return { at: b, dir: [b[0] - a[0], b[1] - a[1]], camera: v.camera.position.toArray(), target: v.orbit.target.toArray() };
  });
  const len = Math.hypot(...arrow.dir);
  await A.mouse.move(arrow.at[0], arrow.at[1]);
  await A.mouse.down();
  for (let k = 1; k <= 10; ++k)
    await A.mouse.move(arrow.at[0] + (arrow.dir[0] / len) * 4 * k, arrow.at[1] + (arrow.dir[1] / len) * 4 * k);
  await A.mouse.up();
  await A.waitForFunction(() => { const g = window.olpStudio.view.gizmo; return g.lastTarget && !g.busy; }, { timeout: 10000 });
  const s3 = await state();
  const mouse = await A.evaluate(() => ({ target: window.olpStudio.view.gizmo.lastTarget, camera: window.olpView.view.camera.position.toArray(), orbit: window.olpView.view.orbit.target.toArray() }));
  const off = Math.max(...tp(s3).map((v, i) => Math.abs(v - mouse.target[i])));
  const still = Math.max(...mouse.camera.map((v, i) => Math.abs(v - arrow.camera[i])), ...mouse.orbit.map((v, i) => Math.abs(v - arrow.target[i])));
  check(Math.abs(tp(s3)[0] - tp(s1)[0]) > 1 && Math.abs(tp(s3)[1] - tp(s1)[1]) < 0.1 && Math.abs(tp(s3)[2] - tp(s1)[2]) < 0.1 && off < 0.1,
    `a mouse drag on the gizmo's X arrow moves the engine's tool along X to where the handle was let go (x ${tp(s1)[0].toFixed(2)} -> ${tp(s3)[0].toFixed(2)}, off by ${off.toExponential(2)} mm)`);
  check(still < 1e-9, `the camera does not turn while the gizmo is dragged (moved ${still.toExponential(2)} mm)`);
  await A.screenshot({ path: path.join(args.out, 'studio-gizmo.png') });
  await A.click('#gizmo');

  // Measuring: two clicks on the arm and the table.
  await A.click('#measure');
  const screenOf = (name, dz) => A.evaluate((name, dz) => {
    const v = window.olpView.view;
    const b = v.byName.get(name);
    const box = new (v.bounds.constructor)().setFromObject(b.mesh);
    const p = box.getCenter(new (v.camera.position.constructor)());
    p.z = box.max.z + dz;
    p.project(v.camera);
    const r = v.renderer.domElement.getBoundingClientRect();
    return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
  }, name, dz);
  for (const [name, dz] of [['table', -1], ['block_b', -1]]) {
    const at = await screenOf(name, dz);
    await A.mouse.click(at.x, at.y);
  }
  const m = await A.evaluate(() => ({ m: window.olpStudio.view.measurement(), text: document.getElementById('measure-readout').textContent }));
  const d = m.m.points.length === 2 ? Math.hypot(...m.m.points[0].point.map((v, i) => v - m.m.points[1].point[i])) : NaN;
  check(m.m.points.length === 2 && Math.abs(m.m.distance - d) < 1e-9 && m.text.includes(`distance ${d.toFixed(2)} mm`),
    `measuring two clicked points reads their distance (${m.text})`);

  // The workspace map, drawn as the engine gave it.
  await A.click('#workspace');
  await A.waitForFunction(() => window.olpStudio.view.mapData, { timeout: 10000 });
  const map = await A.evaluate(async () => {
    const sv = window.olpStudio.view;
    const api = (await window.olpStudio.api('/api/workspace')).body;
    const rings = [];
    sv.map.traverse((o) => { if (o.name.startsWith('workspace-')) rings.push([o.geometry.parameters.innerRadius, o.geometry.parameters.outerRadius, o.position.z]); });
    return { api, rings };
  });
  check(map.rings.length === map.api.intervals.length && map.rings.length > 0 &&
    map.rings.every(([r0, r1, z], i) => Math.abs(r0 - map.api.intervals[i][0]) < 1e-9 && Math.abs(r1 - map.api.intervals[i][1]) < 1e-9 &&
      Math.abs(z - map.api.z) < 1e-9),
    `the workspace map draws the engine's annuli at the tool's height, ${map.api.z.toFixed(1)} mm (${map.api.intervals.map((x) => x.map((v) => v.toFixed(1)).join('..')).join(', ')} mm)`);
  // The README's picture: the cell's first camera, the arm over block_a, the map and a measurement.
  await A.evaluate(() => { window.olpView.view.setCamera(1); });
  await A.screenshot({ path: path.join(args.out, 'studio.png') });

  // VET of a failing scene: its findings on the timeline, a click seeks and highlights.
  const fcell = path.join(args.scenes, 'faults/fixture-collision/fixture-collision.olp');
  const fprog = path.join(args.scenes, 'faults/fixture-collision/fixture-collision.pts');
  const C = await open(await studio(fcell, fprog));
  await C.bringToFront();
  await C.click('#vet');
  await C.waitForFunction(() => window.olpStudio.view.kind === 'vet', { timeout: 120000 });
  const findings = await C.evaluate(() => window.olpView.view.findings);
  const items = await C.evaluate(() => document.querySelectorAll('#view3d .olp-finding').length);
  check(findings.length > 0 && items === findings.length, `VET marks its ${findings.length} findings on the view's timeline and panel`);
  for (const [how, selector] of [['panel', '#view3d .olp-finding[data-finding="0"] button'], ['findings list', '#findings li:first-child']]) {
    await C.evaluate(() => { window.olpView.seek(0); window.olpView.view.highlight([]); });
    await C.click(selector);
    const s = await C.evaluate(() => ({ t: window.olpView.time(), h: window.olpView.highlighted() }));
    check(Math.abs(s.t - findings[0].t_worst) < 1e-9 && JSON.stringify([...s.h].sort()) === JSON.stringify([...findings[0].bodies].sort()),
      `clicking finding 1 in the ${how} seeks its worst moment (${s.t}) and highlights ${s.h.join(', ')}`);
  }
  await C.screenshot({ path: path.join(args.out, 'studio-vet.png') });
  check(errors.length === 0, `no script error (${errors.join('; ') || 'none'})`);
} catch (e) {
  console.log(`FAILED: ${e.stack || e}`);
  code = 1;
} finally {
  await browser.close();
  for (const s of servers) s.kill('SIGTERM');
}
if (failures.length) code = 1;
process.exit(code);
