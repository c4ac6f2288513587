// The timeline of a scene document: frame times and each moving body's pose per frame,
// decoded from base64 float32 (x y z qx qy qz qw per frame, from frame `first` on for `count`
// frames; before them the body stands as at the first, after them as at the last). Poses between two frames are
// interpolated (positions linearly, rotations by slerp); at a frame they are the engine's.

export function decodeFloat32(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}

export function decodeUint32(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Uint32Array(bytes.buffer);
}

export class Timeline {
  constructor(doc) {
    const tl = doc.timeline || { times: [0], tracks: [], duration: 0 };
    this.times = Float64Array.from(tl.times);
    this.duration = tl.duration || 0;
    this.tracks = new Map();  // body index -> { first, count, poses: Float32Array }
    for (const tr of tl.tracks || []) {
      const poses = decodeFloat32(tr.poses);
      this.tracks.set(tr.body, { first: tr.first || 0, count: poses.length / 7, poses });
    }
    this.tool = tl.tool ? decodeFloat32(tl.tool) : new Float32Array(0);
    // A program run from robot code names each segment's line and command (a .pts: none).
    this.segments = (doc.program && doc.program.segments) || [];
    this.file = doc.program_file || '';
  }

  // "FILE:LINE: COMMAND" of the move running at time t (the segment that has not ended by t,
  // else the last), or '' for a program without lines.
  lineAt(t) {
    let s = null;
    for (const g of this.segments) {
      s = g;
      if (t < g.t_end) break;
    }
    return s && s.line ? `${this.file}:${s.line}: ${s.command}` : '';
  }

  // The index i of the last frame at or before t, and how far t is toward frame i + 1.
  locate(t) {
    const ts = this.times;
    const n = ts.length;
    if (n === 0 || t <= ts[0]) return { i: 0, a: 0 };
    if (t >= ts[n - 1]) return { i: n - 1, a: 0 };
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid; else hi = mid;
    }
    const span = ts[hi] - ts[lo];
    return { i: lo, a: span > 0 ? (t - ts[lo]) / span : 0 };
  }

  // The pose of body `index` at time t as [x, y, z, qx, qy, qz, qw], or null when it has
  // no track (it never moves).
  poseAt(index, t) {
    const tr = this.tracks.get(index);
    if (!tr) return null;
    const { i, a } = this.locate(t);
    const k = Math.min(Math.max(i - tr.first, 0), tr.count - 1);
    const p = tr.poses, o = k * 7;
    if (a === 0 || i < tr.first || k + 1 >= tr.count) return Array.from(p.subarray(o, o + 7));
    return interpolate(p.subarray(o, o + 7), p.subarray(o + 7, o + 14), a);
  }

  // The frame nearest before (dir < 0) or after (dir > 0) time t.
  step(t, dir) {
    const ts = this.times;
    if (dir > 0) {
      for (let i = 0; i < ts.length; ++i) if (ts[i] > t + 1e-9) return ts[i];
      return ts[ts.length - 1];
    }
    for (let i = ts.length - 1; i >= 0; --i) if (ts[i] < t - 1e-9) return ts[i];
    return ts[0];
  }
}

function interpolate(p, q, a) {
  const out = [0, 0, 0, 0, 0, 0, 0];
  for (let k = 0; k < 3; ++k) out[k] = p[k] + (q[k] - p[k]) * a;
  let [x1, y1, z1, w1] = [q[3], q[4], q[5], q[6]];
  const [x0, y0, z0, w0] = [p[3], p[4], p[5], p[6]];
  let dot = x0 * x1 + y0 * y1 + z0 * z1 + w0 * w1;
  if (dot < 0) { x1 = -x1; y1 = -y1; z1 = -z1; w1 = -w1; dot = -dot; }
  let s0 = 1 - a, s1 = a;
  if (dot < 0.9995) {
    const th = Math.acos(Math.min(1, dot));
    const sn = Math.sin(th);
    s0 = Math.sin((1 - a) * th) / sn;
    s1 = Math.sin(a * th) / sn;
  }
  const x = s0 * x0 + s1 * x1, y = s0 * y0 + s1 * y1, z = s0 * z0 + s1 * z1, w = s0 * w0 + s1 * w1;
  const len = Math.hypot(x, y, z, w) || 1;
  out[3] = x / len; out[4] = y / len; out[5] = z / len; out[6] = w / len;
  return out;
}
