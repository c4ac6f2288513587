// The studio's page in a real browser (Debian's chromium, headless, driven over the DevTools
// protocol on a pipe; no npm package needed): a user teaches the bundled pick-and-place from
// an empty program with the sliders, the CURRENT OBJECTS boxes and the ADD button, sets each
// point's speed and acceleration in the list, computes, vets and saves; the saved .pts holds
// the scene's points exactly, and a second tab followed every step. A slider dragged with the
// mouse moves the arm while it moves (its response time is printed); Ctrl-Z and Ctrl-Shift-Z
// take back a point and make it again; EXPORT writes its file; the toolbar stays in view at
// 1280 x 800 and 1920 x 1080 (screenshots of both into IMAGES, when given).
//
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
const children = [];
function fail(msg) {
  console.error("FAIL: " + msg);
  for (const c of children) c.kill("SIGKILL");
  process.exit(1);
}
setTimeout(() => fail("timed out"), 170000).unref();

// -- the studio --
const server = spawn(olp, ["studio", cell, "--no-open", "--token", "browsertest"], { stdio: ["ignore", "pipe", "inherit"] });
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
fromBrowser.on("data", (d) => {
  buffer += d.toString();
  let i;
  while ((i = buffer.indexOf("\0")) >= 0) {
    const msg = JSON.parse(buffer.slice(0, i));
    buffer = buffer.slice(i + 1);
    if (msg.id && pending.has(msg.id)) { pending.get(msg.id)(msg); pending.delete(msg.id); }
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
for (const t of [A, B]) await until(t, "!!(window.olpStudio && window.olpStudio.snapshot())", "the first snapshot");

// -- teach: the scene's points, as a user would set them --
const lines = fs.readFileSync(expected, "utf8").split("\n");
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
const points = records(lines.join("\n"), "JOINT ANGLES");
const status = records(lines.join("\n"), "OBJECT STATUS");
const objects = await evaluate(A, "window.olpStudio.snapshot().state.objects.map(o => o.name)");
for (let k = 0; k < points.length; ++k) {
  const p = points[k];
  const joints = p.slice(5, 10).map(Number), grip = Number(p[11]);
  await evaluate(A, `(() => {
    ${JSON.stringify(joints)}.forEach((v, i) => { document.getElementById("j" + (i + 1)).value = v; });
    const g = document.getElementById("grip"); g.value = ${grip};
    g.dispatchEvent(new Event("input"));
  })()`);
  await until(A, `(() => { const s = window.olpStudio.snapshot().state;
    return Math.abs(s.gripper - ${grip}) < 1e-9 && ${JSON.stringify(joints)}.every((v, i) => Math.abs(s.joints[i] - v) < 1e-9); })()`,
    `point ${k + 1}'s joints`);
  const flags = status[k].slice(3).map((f) => f === "1");
  for (let i = 0; i < objects.length; ++i) {
    const held = await evaluate(A, `window.olpStudio.snapshot().state.objects[${i}].held`);
    if (held === flags[i]) continue;
    await evaluate(A, `[...document.querySelectorAll("#held label")].find(l => l.textContent.trim() === ${JSON.stringify(objects[i])}).firstChild.click()`);
    await until(A, `window.olpStudio.snapshot().state.objects[${i}].held === ${flags[i]}`, `${objects[i]} in the hand`);
  }
  await evaluate(A, `document.querySelector("[data-points=add]").click()`);
  await until(A, `window.olpStudio.snapshot().program.points.length === ${k + 1}`, `point ${k + 1} added`);
  const accel = p[4] === "1" ? "H" : "L";
  await evaluate(A, `(() => { const row = document.querySelectorAll("#points tr")[${k}], s = row.querySelector("select.speed"), a = row.querySelector("select.accel");
    s.value = "${p[3]}"; s.dispatchEvent(new Event("change")); a.value = "${accel}"; a.dispatchEvent(new Event("change")); })()`);
  await until(A, `(() => { const q = window.olpStudio.snapshot().program.points[${k}]; return q.speed === ${Number(p[3])} && q.accel === "${accel}"; })()`,
    `point ${k + 1}'s speed and acceleration`);
}

stage("taught");
// -- compute, vet, save --
await evaluate(A, `document.getElementById("compute").click()`);
await until(A, `document.getElementById("timeline").textContent.startsWith("cycle time")`, "the computed path");
await evaluate(A, `document.getElementById("vet").click()`);
await until(A, `document.getElementById("timeline").textContent.startsWith("verdict: pass")`, "a passing vet");
if (!(await evaluate(A, `document.getElementById("dirty").textContent.includes("unsaved")`))) fail("unsaved changes are not marked");
await evaluate(A, `document.getElementById("save-as").value = ${JSON.stringify(saved)}; document.getElementById("save").click()`);
await until(A, `document.getElementById("dirty").textContent === ""`, "the saved mark");
if (!fs.existsSync(saved)) fail("nothing saved");
const got = fs.readFileSync(saved, "utf8");
for (const section of ["JOINT ANGLES", "OBJECT STATUS"]) {
  const a = JSON.stringify(records(got, section).map((r) => r.map(Number)));
  const b = JSON.stringify(records(lines.join("\n"), section).map((r) => r.map(Number)));
  if (a !== b) fail(`${section} differs from the scene's:\n${got}`);
}

stage("saved");
// -- the second tab followed --
await until(B, `window.olpStudio.snapshot().program.points.length === ${points.length}`, "the second tab's points");
await until(B, `document.getElementById("dirty").textContent === ""`, "the second tab's saved mark");
const labels = [await evaluate(A, `document.getElementById("label").textContent`), await evaluate(B, `document.getElementById("label").textContent`)];
if (labels[0] !== labels[1] || labels[0] !== `${points.length}:${points.length} 0`) fail("labels " + labels);

stage("two tabs");
// -- undo and redo of a point from the keyboard --
async function key(session, k, shift) {
  const modifiers = 2 | (shift ? 8 : 0);  // Ctrl (and Shift)
  for (const type of ["rawKeyDown", "keyUp"])
    await send("Input.dispatchKeyEvent", { type, modifiers, key: shift ? k.toUpperCase() : k, code: "Key" + k.toUpperCase(),
      windowsVirtualKeyCode: k.toUpperCase().charCodeAt(0) }, session);
}
await evaluate(A, `document.querySelector("[data-points=add]").click()`);
await until(A, `window.olpStudio.snapshot().program.points.length === ${points.length + 1}`, "a point more");
await evaluate(A, `document.activeElement && document.activeElement.blur()`);
await key(A, "z", false);
await until(A, `window.olpStudio.snapshot().program.points.length === ${points.length}`, "the point undone (Ctrl-Z)");
await key(A, "z", true);
await until(A, `window.olpStudio.snapshot().program.points.length === ${points.length + 1}`, "the point made again (Ctrl-Shift-Z)");
await evaluate(A, `document.getElementById("undo").click()`);
await until(A, `window.olpStudio.snapshot().program.points.length === ${points.length}`, "the point undone (UNDO)");

stage("undo and redo");
// -- EXPORT into a file --
const exported = path.join(tmp, "pick.mvm");
await evaluate(A, `document.getElementById("dialect").value = "movemaster"; document.getElementById("export-file").value = ${JSON.stringify(exported)}; document.getElementById("export").click()`);
await until(A, `document.getElementById("message").textContent === ${JSON.stringify("wrote " + exported)}`, "the export's file");
const code = await evaluate(A, `document.getElementById("code").textContent`);
if (fs.readFileSync(exported, "utf8") !== code) fail("the exported file is not the code shown");

stage("exported");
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
