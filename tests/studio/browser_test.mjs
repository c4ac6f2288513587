// The studio's page in a real browser (Debian's chromium, headless, driven over the DevTools
// protocol on a pipe; no npm package needed): a user teaches the bundled pick-and-place from
// an empty program with GO TO, ADD, PICK and PLACE, undoes and redoes a point from the
// keyboard, vets, exports to a file and saves the program and the cell, every UI action
// counted (28; the issue's bound is 30); the saved .pts holds the scene's points, the saved
// cell is the file as it was, and a second tab followed every step. A slider dragged with the
// mouse moves the arm while it moves (its response time is printed); the toolbar stays in view
// at 1280 x 800 and 1920 x 1080 (screenshots of both into IMAGES, when given).
//   node tests/studio/browser_test.mjs OLP SOURCE_DIR [SCREENSHOT.png [IMAGES]]
import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const [olp, root, shot, images] = process.argv.slice(2);
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), "olp-studio-browser-"));
const cell = path.join(root, "scenes/pick-place/pick-place.olp");
const expected = path.join(root, "scenes/pick-place/pick-place.pts");
const saved = path.join(tmp, "taught.pts");
// The studio works in a folder of its own on a copy of the cell, named as the user typed it:
// nothing it shows is a machine's path.
fs.copyFileSync(cell, path.join(tmp, "pick-place.olp"));
const children = [];
function fail(msg) {
  console.error("FAIL: " + msg);
  for (const c of children) c.kill("SIGKILL");
  process.exit(1);
}
setTimeout(() => fail("timed out"), 170000).unref();

// -- the studio --
const server = spawn(path.resolve(olp), ["studio", "pick-place.olp", "--no-open", "--token", "browsertest"], { cwd: tmp, stdio: ["ignore", "pipe", "inherit"] });
children.push(server);
const url = await new Promise((resolve) => {
  let out = "";
  server.stdout.on("data", (d) => {
    out += d;
    const m = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=browsertest/);
    if (m) resolve(m[0]);
  });
});

// -- the browser, over the DevTools protocol on fds 3 and 4 --
// WebGL through SwiftShader, as the other browser tests have it: with --disable-gpu alone a
// frame of the studio took seconds, and the slider's response time measured that, not the page.
const browser = spawn(process.env.OLP_CHROMIUM || "chromium", ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--remote-debugging-pipe",
  "--user-data-dir=" + path.join(tmp, "profile"), "--window-size=1400,900", "about:blank"],
  { stdio: ["ignore", "ignore", "ignore", "pipe", "pipe"] });
children.push(browser);
const toBrowser = browser.stdio[3], fromBrowser = browser.stdio[4];
let nextId = 1, buffer = "";
const pending = new Map();
const dialogs = [];  // what the page asked (confirm); each answered yes, as the user's action
let actions = 0;  // the UI actions of the task, each in `steps`
const steps = [];
fromBrowser.on("data", (d) => {
  buffer += d.toString();
  let i;
  while ((i = buffer.indexOf("\0")) >= 0) {
    const msg = JSON.parse(buffer.slice(0, i));
    buffer = buffer.slice(i + 1);
    if (msg.id && pending.has(msg.id)) { pending.get(msg.id)(msg); pending.delete(msg.id); }
    if (msg.method === "Page.javascriptDialogOpening") {
      dialogs.push(msg.params.message);
      ++actions;
      steps.push("answer OK to: " + msg.params.message);
      send("Page.handleJavaScriptDialog", { accept: true }, msg.sessionId);
    }
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  toBrowser.write(JSON.stringify({ id, method, params, sessionId }) + "\0");
  return new Promise((resolve, reject) => pending.set(id, (m) => (m.error ? reject(new Error(method + ": " + m.error.message)) : resolve(m.result))));
}
async function openTab() {
  const { targetId } = await send("Target.createTarget", { url });
  const { sessionId } = await send("Target.attachToTarget", { targetId, flatten: true });
  return sessionId;
}
async function evaluate(session, expression) {
  const r = await send("Runtime.evaluate", { expression, awaitPromise: true, returnByValue: true }, session);
  if (r.exceptionDetails) throw new Error(expression + ": " + JSON.stringify(r.exceptionDetails));
  return r.result.value;
}
async function until(session, expression, what) {
  for (let k = 0; k < 300; ++k) {
    if (await evaluate(session, expression)) return;
    await new Promise((r) => setTimeout(r, 50));
  }
  fail("waited in vain for " + what + ": " + expression);
}
const stage = (what) => console.error(`${((Date.now() - started) / 1000).toFixed(1)} s: ${what}`);
const started = Date.now();

const A = await openTab(), B = await openTab();
await send("Page.enable", {}, A);
for (const t of [A, B]) await until(t, "!!(window.olpStudio && window.olpStudio.snapshot())", "the first snapshot");

// -- teach: the pick-and-place from an empty program, every UI action counted --
// An action is what a user does: a click, a choice in a list, a value typed into a field, a
// key pressed, a dialog answered. The page must let the whole task be done in at most 30.
const records = (text, section) => {
  const out = [];
  let inside = false;
  for (const l of text.split("\n")) {
    const t = l.trim();
    if (!t || t.startsWith("#")) continue;
    if (/^[A-Z ]+$/.test(t)) { inside = t === section; continue; }
    if (inside) out.push(t.split(/\s+/));
  }
  return out;
};
const reference = fs.readFileSync(expected, "utf8");
const points = records(reference, "JOINT ANGLES");
async function act(what, expression) {
  ++actions;
  steps.push(what);
  await evaluate(A, expression);
}
const q = JSON.stringify;
const type = (id, v) => act(`type ${v} into ${id}`, `(() => { const e = document.getElementById(${q(id)}); e.focus();
  e.value = ${q(String(v))}; e.dispatchEvent(new Event("input")); e.dispatchEvent(new Event("change")); })()`);
const click = (selector) => act(`click ${selector}`, `document.querySelector(${q(selector)}).click()`);
const choose = (selector, v) => act(`choose ${v} in ${selector}`, `(() => { const e = document.querySelector(${q(selector)});
  e.value = ${q(String(v))}; e.dispatchEvent(new Event("change")); })()`);
const count = (n, what) => until(A, `window.olpStudio.snapshot().program.points.length === ${n}`, what);
async function key(session, k, shift) {
  ++actions;
  steps.push(`Ctrl-${shift ? "Shift-" : ""}${k.toUpperCase()}`);
  const modifiers = 2 | (shift ? 8 : 0);  // Ctrl (and Shift)
  for (const type of ["rawKeyDown", "keyUp"])
    await send("Input.dispatchKeyEvent", { type, modifiers, key: shift ? k.toUpperCase() : k, code: "Key" + k.toUpperCase(),
      windowsVirtualKeyCode: k.toUpperCase().charCodeAt(0) }, session);
}

// Home: the studio opens with the tool pointing down over (0, 410, 121); GO TO (0, 300, 150).
await type("goto-y", 300);
await type("goto-z", 150);
await click("#goto-button");
await until(A, `(() => { const c = window.olpStudio.snapshot().state.controller; return Math.abs(c.y - 300) < 1e-6 && Math.abs(c.z - 150) < 1e-6; })()`, "the tool at home");
await until(A, `[...document.querySelectorAll("#log div")].some((d) => d.textContent === "> goto 0 300 150 -90 0")`, "GO logged as its command");
await click("[data-points=add]");
await count(1, "the first point");
await choose("#points tr select.speed", 7);
await until(A, `window.olpStudio.snapshot().program.points[0].speed === 7`, "the first point's speed");
// Each block: PICK it, PLACE it on the tower at (150, 250), four points each.
for (const [k, block] of ["block_a", "block_b", "block_c"].entries()) {
  await choose("#pick-object", block);
  await click("#pick");
  await count(1 + 8 * k + 4, `${block} picked`);
  if (k === 0) {
    await type("place-x", 150);
    await type("place-y", 250);
  }
  await click("#place");
  await count(1 + 8 * k + 8, `${block} placed`);
}
// Back home: point 1 chosen in the list, ADD, undone and made again from the keyboard, speed 7.
await act("click point 1 in the list", `document.querySelector("#points tr td").click()`);
await until(A, `window.olpStudio.snapshot().state.current === 0`, "point 1 current");
await click("[data-points=add]");
await count(26, "the last point");
await evaluate(A, `document.activeElement && document.activeElement.blur()`);
await key(A, "z", false);
await count(25, "the point undone (Ctrl-Z)");
await key(A, "z", true);
await count(26, "the point made again (Ctrl-Shift-Z)");
await choose("#points tr:last-child select.speed", 7);
await until(A, `window.olpStudio.snapshot().program.points[25].speed === 7`, "the last point's speed");
stage("taught");

// -- vet, export into a file, save the program and the cell --
await click("#vet");
await until(A, `document.getElementById("timeline").textContent.startsWith("verdict: pass")`, "a passing vet");
if (!(await evaluate(A, `document.getElementById("dirty").textContent.includes("unsaved")`))) fail("unsaved changes are not marked");
await type("export-file", "pick.bas");
await click("#export");
await until(A, `document.getElementById("message").textContent === "wrote pick.bas"`, "the export's file");
const code = await evaluate(A, `document.getElementById("code").textContent`);
if (fs.readFileSync(path.join(tmp, "pick.bas"), "utf8") !== code) fail("the exported file is not the code shown");
await type("save-as", "taught.pts");
await click("#save");
await until(A, `document.getElementById("dirty").textContent === ""`, "the saved mark");
const got = fs.readFileSync(saved, "utf8");
for (const section of ["JOINT ANGLES", "OBJECT STATUS"]) {
  const mine = records(got, section), theirs = records(reference, section);
  const close = mine.length === theirs.length && mine.every((r, i) => r.length === theirs[i].length &&
    r.every((v, j) => Math.abs(Number(v) - Number(theirs[i][j])) < 2e-6));
  if (!close) fail(`${section} differs from the scene's:\n${got}`);
}
await click("#save-cell");  // asks before it overwrites the opened .olp: answered below
await until(A, `document.getElementById("message").textContent.startsWith("wrote") || document.getElementById("message").className === ""`, "the cell saved");
await new Promise((r) => setTimeout(r, 200));
if (dialogs.join("|") !== "Overwrite pick-place.olp? The records that did not change are kept as they are.")
  fail("SAVE CELL asked " + JSON.stringify(dialogs));
if (fs.readFileSync(path.join(tmp, "pick-place.olp"), "utf8") !== fs.readFileSync(cell, "utf8"))
  fail("the saved cell lost its comments or layout");
console.log(`taught, vetted, exported and saved in ${actions} UI actions:\n  ` + steps.join("\n  "));
if (actions !== 28) fail(`the task took ${actions} UI actions (28 expected, at most 30)`);

stage("saved");
// -- the second tab followed --
await until(B, `window.olpStudio.snapshot().program.points.length === ${points.length}`, "the second tab's points");
await until(B, `document.getElementById("dirty").textContent === ""`, "the second tab's saved mark");
const labels = [await evaluate(A, `document.getElementById("label").textContent`), await evaluate(B, `document.getElementById("label").textContent`)];
if (labels[0] !== labels[1] || labels[0] !== `${points.length}:${points.length} 0`) fail("labels " + labels);

stage("two tabs");
// The log's numbers to two decimals at most; a grip alone logged as `grip 30`.
const short = await evaluate(A, `OlpViewer.shortNumbers("joints 36.027373385 29.79 -0 grip 30.00000000000001")`);
if (short !== "joints 36.03 29.79 0 grip 30") fail("the log shows " + short);
await evaluate(B, `window.olpStudio.api("/api/joints", { joints: window.olpStudio.snapshot().state.joints, gripper: 30 })`);
await until(B, `(() => { const d = [...document.querySelectorAll("#log div")].at(-1); return d && d.textContent === "> grip 30"; })()`, "a grip logged as grip 30");
// The guard's box: off and on again, for every tab.
await evaluate(B, `document.getElementById("guard").click()`);
await until(A, `window.olpStudio.snapshot().state.guard === false && !document.getElementById("guard").checked`, "the guard off in both tabs");
await evaluate(B, `document.getElementById("guard").click()`);
await until(A, `window.olpStudio.snapshot().state.guard === true && document.getElementById("guard").checked`, "the guard on again");
// -- a slider dragged with the mouse: the arm follows while it moves --
await send("Page.bringToFront", {}, A);  // a tab in the background draws no frames
const box = await evaluate(A, `(() => { document.getElementById("j1").scrollIntoView({ block: "center" }); const r = document.getElementById("j1").getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height }; })()`);
if (box.w < 300) fail(`the J1 slider is ${box.w} px wide (at least 300)`);
await evaluate(A, `window.olpStudio.timing.slider.length = 0`);
const y = box.y + box.h / 2, x0 = box.x + box.w / 2;
const before = await evaluate(A, `window.olpStudio.snapshot().state.joints[0]`);
await send("Input.dispatchMouseEvent", { type: "mousePressed", x: x0, y, button: "left", clickCount: 1 }, A);
const moved = [];
for (let k = 1; k <= 12; ++k) {
  await send("Input.dispatchMouseEvent", { type: "mouseMoved", x: x0 - 7 * k, y, button: "left", buttons: 1 }, A);
  await new Promise((r) => setTimeout(r, 16));
  moved.push(await evaluate(A, `window.olpStudio.snapshot().state.joints[0]`));
}
await send("Input.dispatchMouseEvent", { type: "mouseReleased", x: x0 - 84, y, button: "left", clickCount: 1 }, A);
const during = new Set(moved.map((v) => v.toFixed(3))).size;
if (during < 4) fail(`the arm moved to ${during} poses while the slider was dragged (${before} -> ${moved.at(-1)}, J1 slider at ${await evaluate(A, `document.getElementById("j1").value`)})`);
await until(A, `window.olpStudio.timing.slider.length > 0`, "the slider's drawn states");
const times = (await evaluate(A, `window.olpStudio.timing.slider`)).sort((a, b) => a - b);
const median = times[Math.floor(times.length / 2)], worst = times[times.length - 1];
console.log(`slider drag: ${during} poses drawn while dragging, ${times.length} requests; input to drawn pose median ${median.toFixed(1)} ms, max ${worst.toFixed(1)} ms`);

stage("dragged");
// -- the toolbar in view at both sizes, the point list scrolling in its panel --
for (const [w, h] of [[1280, 800], [1920, 1080]]) {
  await send("Emulation.setDeviceMetricsOverride", { width: w, height: h, deviceScaleFactor: 1, mobile: false }, A);
  await evaluate(A, `window.scrollTo(0, document.body.scrollHeight)`);
  const out = await evaluate(A, `["undo", "compute", "vet", "export", "save", "save-cell"].filter((id) => {
    const r = document.getElementById(id).getBoundingClientRect();
    return !(r.top >= 0 && r.bottom <= innerHeight && r.left >= 0 && r.right <= innerWidth);
  })`);
  if (out.length) fail(`at ${w} x ${h} out of view: ${out.join(", ")}`);
  const panel = await evaluate(A, `(() => { const p = document.getElementById("points-panel"); return { scrolls: p.scrollHeight > p.clientHeight, bottom: p.getBoundingClientRect().height }; })()`);
  if (!panel.scrolls) fail(`at ${w} x ${h} the ${points.length}-point list does not scroll inside its panel`);
  if (images) {
    await evaluate(A, `window.scrollTo(0, 0)`);
    await new Promise((r) => setTimeout(r, 300));
    const { data } = await send("Page.captureScreenshot", { format: "png" }, A);
    fs.writeFileSync(path.join(images, `studio-${w}x${h}.png`), Buffer.from(data, "base64"));
  }
}
await send("Emulation.clearDeviceMetricsOverride", {}, A);

stage("toolbar");
// -- a refusal shows where the user looks --
await evaluate(B, `(() => { const s = document.getElementById("j2"); s.value = 99.99; })()`);
await evaluate(B, `window.olpStudio.api("/api/joints", { joints: [0, 200, 0, 0, 0] })`);
const msg = await evaluate(B, `document.getElementById("message").className + ": " + document.getElementById("message").textContent`);
if (!msg.startsWith("refused: joint 2 (shoulder) would leave its range")) fail("refusal shown as " + msg);

if (shot) {
  const { data } = await send("Page.captureScreenshot", { format: "png" }, A);
  fs.writeFileSync(shot, Buffer.from(data, "base64"));
}
// Let both end before their files go (the browser writes its profile as it quits).
await Promise.all(children.map((c) => new Promise((resolve) => {
  if (c.exitCode !== null || c.signalCode !== null) return resolve();
  c.once("exit", resolve);
  c.kill("SIGTERM");
})));
try {
  fs.rmSync(tmp, { recursive: true, force: true, maxRetries: 5 });
} catch (e) {
  console.error("note: could not remove " + tmp + ": " + e.message);
}
console.log(`ok: taught ${points.length} points, vetted, saved, undone and redone, exported; two tabs in step`);
process.exit(0);
