// The view's primitive frames (web/src/frames.js) against the engine's Shape::X_GF: for each
// primitive kind, the centre the view draws a shape about is the engine's, and neither has
// one for a mesh.
//
//   node test/frames_test.mjs POSES_BIN     (olp_engine_poses, which prints the engine's frames)
import { execFileSync } from 'node:child_process';
import { primitiveCentre } from '../src/frames.js';

const [bin] = process.argv.slice(2);
if (!bin) { console.error('frames_test: usage: frames_test.mjs OLP_ENGINE_POSES'); process.exit(2); }
const cases = JSON.parse(execFileSync(bin, ['--frames'], { encoding: 'utf8' }));
const faults = [];
const kinds = new Set();
for (const { shape, X_GF } of cases) {
  kinds.add(shape.type);
  const p = primitiveCentre(shape);
  const what = JSON.stringify(shape);
  if (X_GF === null || p === null) {
    if (X_GF !== p) faults.push(`${what}: the engine's frame is ${JSON.stringify(X_GF)}, the view's ${JSON.stringify(p)}`);
    continue;
  }
  // Row-major 4x4: the rotation is the identity, the translation the view's centre.
  const want = [1, 0, 0, p[0], 0, 1, 0, p[1], 0, 0, 1, p[2], 0, 0, 0, 1];
  if (X_GF.some((v, i) => Math.abs(v - want[i]) > 1e-12))
    faults.push(`${what}: the engine's X_GF is ${JSON.stringify(X_GF)}, the view's centre ${JSON.stringify(p)}`);
}
for (const k of ['box', 'cylinder', 'sphere', 'mesh'])
  if (!kinds.has(k)) faults.push(`no case of a ${k}`);
for (const f of faults) console.error(`frames_test: ${f}`);
console.log(faults.length ? `frames_test: ${faults.length} faults` : `frames_test: ${cases.length} shapes agree`);
process.exit(faults.length ? 1 : 0);
