// The studio's marks in the 3D view, as three.js objects in {S} (mm): a segment between two
// points (the live clearance's nearest pair, a measurement), a point, and the workspace map on
// the floor (the reachable annuli at the tool's height, swept over the waist's range).
import {
  BufferGeometry, DoubleSide, Float32BufferAttribute, Group, LineBasicMaterial, LineSegments,
  Mesh, MeshBasicMaterial, Points, PointsMaterial, RingGeometry,
} from 'three';

// The live clearance's colours: clear, within the cell's clearance, in contact.
export const CLEARANCE_COLOURS = { green: 0x2f9e44, yellow: 0xd08c00, red: 0xe0245e };

export function clearanceClass(clearance) {
  const d = clearance ? clearance.distance : null;
  if (d === null || d === undefined) return 'green';
  return d <= 0 ? 'red' : d < clearance.limit ? 'yellow' : 'green';
}

// Marks are drawn over the bodies (no depth test), so that a pair inside a part still shows.
function onTop(object) {
  object.renderOrder = 10;
  return object;
}

export function pointMark(p, colour, size = 9) {
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute(p, 3));
  return onTop(new Points(g, new PointsMaterial({ color: colour, size, sizeAttenuation: false, depthTest: false })));
}

export function segmentMark(a, b, colour) {
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute([...a, ...b], 3));
  const group = new Group();
  group.add(onTop(new LineSegments(g, new LineBasicMaterial({ color: colour, depthTest: false }))));
  group.add(onTop(new Points(g, new PointsMaterial({ color: colour, size: 8, sizeAttenuation: false, depthTest: false }))));
  return group;
}

// `map`: the studio's GET /api/workspace answer: `centre` (the waist axis in {S}), `intervals`
// ([r0, r1] mm from the axis), `theta` (the waist's range, degrees from {S}'s x axis) and
// `floor` (the floor's height). One ring sector per interval, each with its name for tests.
export function workspaceMark(map) {
  const group = new Group();
  group.name = 'workspace';
  if (!map || !map.valid) return group;
  const t0 = (map.theta[0] * Math.PI) / 180;
  const span = ((map.theta[1] - map.theta[0]) * Math.PI) / 180;
  const fill = new MeshBasicMaterial({ color: 0x2f9e44, transparent: true, opacity: 0.25, side: DoubleSide, depthWrite: false });
  const edge = new LineBasicMaterial({ color: 0x1d6b2d });
  map.intervals.forEach(([r0, r1], i) => {
    const ring = new Mesh(new RingGeometry(r0, r1, 120, 1, t0, span), fill);
    ring.name = `workspace-${i}`;
    ring.userData = { inner: r0, outer: r1 };
    ring.position.set(map.centre[0], map.centre[1], map.z);  // at the tool's height, where it reaches
    ring.renderOrder = 1;
    group.add(ring);
    // The outline: both arcs and the ends of the sector.
    const pts = [];
    const arc = (r) => {
      const n = 120;
      for (let k = 0; k < n; ++k) {
        const a = t0 + (span * k) / n, b = t0 + (span * (k + 1)) / n;
        pts.push(r * Math.cos(a), r * Math.sin(a), 0, r * Math.cos(b), r * Math.sin(b), 0);
      }
    };
    arc(r0); arc(r1);
    for (const a of [t0, t0 + span]) pts.push(r0 * Math.cos(a), r0 * Math.sin(a), 0, r1 * Math.cos(a), r1 * Math.sin(a), 0);
    const g = new BufferGeometry();
    g.setAttribute('position', new Float32BufferAttribute(pts, 3));
    const line = new LineSegments(g, edge);
    line.position.copy(ring.position);
    group.add(line);
  });
  return group;
}
