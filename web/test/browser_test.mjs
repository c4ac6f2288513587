// Browser tests of the 3D report: headless Chromium (software WebGL) opens a page that `olp`
// wrote, from file://, and reads what the view draws through window.olpView.
//
//   node test/browser_test.mjs --olp BIN --poses BIN --chromium BIN --out DIR \
//        --name NAME --cell CELL --program PROG [--path] [--max-bytes N]
//
// Checks: nothing but the page itself is requested, no script error, the WebGL canvas shows
// the cell, every body of the cell is drawn, the drawn poses at seeked times are the engine's
// (olp_engine_poses: forward kinematics of the timed path; among them a frame in the middle of
// a disturbed or dropped part's fall), a finding's click seeks its worst
// moment and highlights its bodies (from the panel and from the findings table), hovering
// names a body, a failing verdict is readable (contrast >= 4.5), the program line under the
// timeline is the move's while it plays and a selected finding's own. Saves screenshots in DIR.
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';

const args = {};
for (let i = 2; i < process.argv.length; ++i) {
  const a = process.argv[i];
  if (!a.startsWith('--')) throw new Error(`unexpected argument ${a}`);
  const key = a.slice(2);
  if (key === 'path') args.path = true;
  else args[key] = process.argv[++i];
}
for (const k of ['olp', 'poses', 'chromium', 'out', 'name', 'cell', 'program'])
  if (!args[k]) { console.error(`browser_test: --${k} is required`); process.exit(2); }

const failures = [];
const check = (ok, what) => {
  if (ok) console.log(`ok: ${what}`);
  else { console.log(`FAILED: ${what}`); failures.push(what); }
};

fs.mkdirSync(args.out, { recursive: true });
const page_file = path.resolve(args.out, `${args.name}.html`);
const olpArgs = args.path ? ['path', args.cell, args.program, '--html', page_file]
  : ['vet', args.cell, args.program, '--html', page_file];
const run = spawnSync(args.olp, olpArgs, { encoding: 'utf8' });
if (run.status !== 0 && run.status !== 1) {
  console.error(`olp ${olpArgs.join(' ')} exited ${run.status}\n${run.stderr}`);
  process.exit(1);
}
const bytes = fs.statSync(page_file).size;
console.log(`page: ${page_file}, ${(bytes / 1e6).toFixed(2)} MB`);
if (args['max-bytes']) check(bytes < Number(args['max-bytes']), `page under ${args['max-bytes']} bytes (${bytes})`);

const url = pathToFileURL(page_file).href;
const browser = await puppeteer.launch({
  executablePath: args.chromium,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-dev-shm-usage', '--no-first-run', '--no-default-browser-check'],
});
let code = 0;
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 1000 });
  const requests = [], errors = [];
  await page.setRequestInterception(true);
  page.on('request', (req) => {
    if (req.url() !== url) { requests.push(req.url()); req.abort(); } else req.continue();
  });
  page.on('pageerror', (e) => errors.push(String(e.message || e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.olpView, { timeout: 20000 });
  await page.evaluate(() => window.olpView.ready);
  const firstFrame = await page.evaluate(() => window.olpView.view.firstFrame);
  console.log(`time to first frame: ${firstFrame.toFixed(0)} ms after navigation start`);

  const doc = await page.evaluate(() => window.olpScene);
  // Every body of the cell, as the engine names them.
  const times = doc.timeline.times;
  const seekTimes = [times[Math.floor(times.length / 3)], times[Math.floor((2 * times.length) / 3)],
    ...((doc.report && doc.report.findings) || []).map((f) => f.t_worst)];
  // A part that physics moved on its own (a `disturbed` or `dropped` finding's first body)
  // falls in the view: the frame halfway through the frames in which it moves, from the
  // finding's start on, lies neither where it lay nor where it came to rest; that frame and the
  // track's last (where it rests) are seeked as well.
  for (const f of (doc.report && doc.report.findings) || []) {
    if (f.kind !== 'disturbed' && f.kind !== 'dropped') continue;
    const b = doc.bodies.findIndex((x) => x.name === f.bodies[0]);
    const tr = b >= 0 && doc.bodies[b].track !== undefined ? doc.timeline.tracks[doc.bodies[b].track] : null;
    if (!tr) { check(false, `${f.kind} ${f.bodies[0]} has a track in the view`); continue; }
    const buf = Buffer.from(tr.poses, 'base64');
    const p = new Float32Array(buf.buffer, buf.byteOffset, buf.length / 4);
    const at = (k) => [p[7 * k], p[7 * k + 1], p[7 * k + 2]];
    const dist = (a, c) => Math.hypot(a[0] - c[0], a[1] - c[1], a[2] - c[2]);
    const moving = [];
    for (let k = 1; k < tr.count; ++k)
      if (times[tr.first + k] >= f.t_start && dist(at(k), at(k - 1)) > 0.01) moving.push(k);
    if (!moving.length) { check(false, `${f.kind} ${f.bodies[0]} moves in the view`); continue; }
    const mid = moving[Math.floor(moving.length / 2)];
    const from = at(moving[0] - 1), end = at(tr.count - 1);
    check(dist(at(mid), from) > 1 && dist(at(mid), end) > 1,
      `${f.kind} ${f.bodies[0]} falls in ${moving.length} frames: at t = ${times[tr.first + mid]} it is ` +
      `${dist(at(mid), from).toFixed(1)} mm from where it lay and ${dist(at(mid), end).toFixed(1)} mm from its rest`);
    seekTimes.push(times[tr.first + mid], times[tr.first + tr.count - 1]);
  }
  const physics = !args.path && doc.report && doc.report.physics;
  const engine = JSON.parse(execFileSync(args.poses, [args.cell, args.program,
    ...(physics ? ['--physics'] : []), ...seekTimes.map(String)], { encoding: 'utf8' }));
  const drawn = await page.evaluate(() => window.olpView.bodies());
  check(JSON.stringify([...drawn].sort()) === JSON.stringify([...engine.bodies].sort()),
    `every body of the cell is drawn (${engine.bodies.length})`);

  // The canvas shows something other than its background.
  const painted = await page.evaluate(() => {
    const src = document.querySelector('#olp-view canvas');
    const c = document.createElement('canvas');
    c.width = 200; c.height = 130;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0, c.width, c.height);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const bg = [d[0], d[1], d[2]];
    let n = 0;
    for (let i = 0; i < d.length; i += 4)
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) ++n;
    return n / (c.width * c.height);
  });
  check(painted > 0.05, `the WebGL canvas draws the cell (${(100 * painted).toFixed(0)}% of it differs from the background)`);

  // The drawn poses at the seeked times are the engine's.
  let worst = 0, worstAt = '';
  for (const { t, pose } of engine.poses) {
    const got = await page.evaluate((t, names) => {
      window.olpView.seek(t);
      return { t: window.olpView.time(), poses: Object.fromEntries(names.map((n) => [n, window.olpView.pose(n)])) };
    }, t, Object.keys(pose));
    for (const [name, m] of Object.entries(pose)) {
      const g = got.poses[name];
      for (let k = 0; k < 12; ++k) {
        const scale = k % 4 === 3 ? 1e-3 : 1e-5;  // mm for the translation, else rotation
        const e = Math.abs(g[k] - m[k]) / scale;
        if (e > worst) { worst = e; worstAt = `${name} at t = ${t}, entry ${k}: ${g[k]} vs ${m[k]}`; }
      }
    }
  }
  check(worst <= 1, `drawn poses equal the engine's at ${engine.poses.length} seeked times (1e-3 mm, 1e-5)${worst > 1 ? ': ' + worstAt : ''}`);

  // Hovering a body names it.
  const at = await page.evaluate(() => {
    const v = window.olpView.view;
    const b = v.bodies.find((x) => x.info.kind === 'link' && x.mesh);
    const p = b.group.getWorldPosition(new (v.camera.position.constructor)());
    p.z += 30;
    p.project(v.camera);
    const r = v.renderer.domElement.getBoundingClientRect();
    return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
  });
  await page.mouse.move(at.x, at.y);
  const label = await page.evaluate(() => document.querySelector('.olp-label').textContent);
  check(drawn.includes(label), `hovering names a body ("${label}")`);
  await page.mouse.move(5, 5);

  await page.screenshot({ path: path.join(args.out, `${args.name}.png`) });
  // The view alone, with the verdict above it (the README's picture of the pallet report).
  const top = await page.evaluate(() => document.getElementById('olp-view').getBoundingClientRect().bottom + 90);
  await page.screenshot({ path: path.join(args.out, `${args.name}-view.png`), clip: { x: 16, y: 96, width: 1120, height: Math.min(top, 990) - 96 } });

  // Played to the middle of each segment, the line under the timeline is the move's that ends it.
  for (const g of (doc.program && doc.program.segments) || []) {
    const shown = await page.evaluate((t) => { window.olpView.seek(t); return document.querySelector('.olp-program-line').textContent; }, (g.t_start + g.t_end) / 2);
    const want = g.line ? `${doc.program_file}:${g.line}: ${g.command}` : '';
    if (shown !== want) { check(false, `segment ${g.index}: the line under the timeline is '${shown}', expected '${want}'`); break; }
  }

  const findings = (doc.report && doc.report.findings) || [];
  for (let i = 0; i < findings.length; ++i) {
    const f = findings[i];
    for (const [how, selector] of [['panel', `.olp-finding[data-finding="${i}"] button`], ['findings table', `#finding-${i + 1} a.olp-seek`]]) {
      await page.evaluate(() => { window.olpView.seek(0); window.olpView.view.highlight([]); });
      await page.click(selector);
      const s = await page.evaluate(() => ({ t: window.olpView.time(), h: window.olpView.highlighted() }));
      check(Math.abs(s.t - f.t_worst) < 1e-9 && JSON.stringify([...s.h].sort()) === JSON.stringify([...f.bodies].sort()),
        `finding ${i + 1} (${f.kind}) clicked in the ${how}: t = ${s.t} (worst ${f.t_worst}), highlighted ${s.h.join(', ')}`);
    }
    // The program line under the timeline: the finding's own (none for a .pts).
    const shown = await page.evaluate(() => document.querySelector('.olp-program-line').textContent);
    const want = f.line ? `${doc.program_file}:${f.line}: ${f.command}` : '';
    check(shown === want, `finding ${i + 1}: the program line under the timeline is '${shown}', expected '${want}'`);
    if (i === 0) {
      await page.click(`.olp-finding[data-finding="0"] button`);
      await page.evaluate(() => window.scrollTo(0, 0));
      await page.screenshot({ path: path.join(args.out, `${args.name}-finding.png`) });
    }
  }

  if (doc.report) {
    const v = await page.evaluate(() => {
      const e = document.getElementById('verdict');
      const s = getComputedStyle(e), r = e.getBoundingClientRect();
      return { text: e.textContent.trim(), color: s.color, background: s.backgroundColor, top: r.top + window.scrollY, height: r.height };
    });
    const rgb = (c) => c.match(/[\d.]+/g).slice(0, 3).map(Number);
    const lum = ([r, g, b]) => {
      const f = (x) => { x /= 255; return x <= 0.03928 ? x / 12.92 : ((x + 0.055) / 1.055) ** 2.4; };
      return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
    };
    const [l1, l2] = [lum(rgb(v.color)), lum(rgb(v.background))].sort((a, b) => b - a);
    const contrast = (l1 + 0.05) / (l2 + 0.05);
    check(v.text === doc.report.verdict && v.top < 1000 && v.height > 10 && contrast >= 4.5,
      `the verdict "${v.text}" is on the first screen (top ${v.top.toFixed(0)} px), contrast ${contrast.toFixed(2)} (${v.color} on ${v.background})`);
  }

  check(requests.length === 0, `no request but the page (${requests.join(', ') || 'none'})`);
  check(errors.length === 0, `no script error (${errors.join('; ') || 'none'})`);
} catch (e) {
  console.log(`FAILED: ${e.stack || e}`);
  code = 1;
} finally {
  await browser.close();
}
if (failures.length) code = 1;
process.exit(code);
