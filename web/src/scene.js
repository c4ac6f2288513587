// Three.js objects from a scene document: one group per body (its frame, posed from the
// timeline) holding the body's surface and its bounding-box outline, the cell's lights, the
// floor, the tool's path and the program's points. Shapes are in the body's frame: a
// primitive's frame is the centre of its bottom face, z up. A robot link with visual pieces
// is drawn as them (the document's shared meshes and looks); the outline stays its shape's.
import {
  AmbientLight, Box3, BoxGeometry, BufferAttribute, BufferGeometry, Color, CylinderGeometry,
  DirectionalLight, EdgesGeometry, Float32BufferAttribute, GridHelper, Group, HemisphereLight,
  Line, LineBasicMaterial, LineSegments, Mesh, MeshPhongMaterial, MeshStandardMaterial, PlaneGeometry, PointLight,
  Points, PointsMaterial, SphereGeometry, Vector3,
} from 'three';
import { primitiveCentre } from './frames.js';
import { decodeFloat32, decodeUint32 } from './timeline.js';

// Colours for bodies the cell gives no material: as the report's flat views draw them.
const KIND_COLOURS = { link: 0x9fb3c8, finger: 0x7f93a8, fixed: 0xd9d2c5, free: 0xe8c27a };
export const HIGHLIGHT = 0xe0245e;

function meshGeometry(m) {
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(decodeFloat32(m.vertices), 3));
  g.setIndex(new BufferAttribute(decodeUint32(m.triangles), 1));
  g.computeVertexNormals();
  return g;
}

function shapeGeometry(shape, doc) {
  switch (shape.type) {
    case 'box':
      return new BoxGeometry(...shape.size).translate(...primitiveCentre(shape));
    case 'cylinder':  // three.js's cylinder stands along y: turned onto z
      return new CylinderGeometry(shape.radius, shape.radius, shape.height, 32)
        .rotateX(Math.PI / 2).translate(...primitiveCentre(shape));
    case 'sphere':
      return new SphereGeometry(shape.radius, 32, 16).translate(...primitiveCentre(shape));
    case 'mesh':
      // A visual piece names one of the document's shared meshes; a body carries its own.
      return meshGeometry(shape.mesh != null ? doc.meshes[shape.mesh] : shape);
    default:
      return null;
  }
}

function materialFor(doc, body) {
  const m = body.material != null ? (doc.materials || []).find((x) => x.index === body.material) : null;
  const params = { side: 2 /* DoubleSide: BYU faces need not be consistent */ };
  if (m) {
    params.color = new Color(...m.diffuse);
    params.specular = new Color(...m.specular);
    params.shininess = m.shininess;
  } else {
    const key = body.kind === 'object' ? (body.fixed ? 'fixed' : 'free') : body.kind;
    params.color = new Color(KIND_COLOURS[key] ?? 0xbbbbbb);
    params.specular = new Color(0x222222);
    params.shininess = 20;
  }
  return new MeshPhongMaterial(params);
}

// A visual piece's material: the look's colour and roughness.
function lookMaterial(look) {
  return new MeshStandardMaterial({
    side: 2, color: new Color(...look.color), roughness: look.roughness, metalness: 0.1,
  });
}

// A body: its group (posed in {S}), the surface (a mesh, or a group of the visual pieces'
// meshes) and its shape's box outline, and its draw mode.
export class Body {
  constructor(doc, body, index) {
    this.name = body.name;
    this.index = index;
    this.info = body;
    this.group = new Group();
    this.group.name = body.name;
    this.group.matrixAutoUpdate = true;
    this.cellMode = body.mode || 'flat';
    this.highlighted = false;
    const geometry = shapeGeometry(body.shape, doc);
    this.mesh = null;
    this.box = null;
    this.materials = [];
    if (geometry) {
      if (body.visual) {
        this.mesh = new Group();
        for (const piece of body.visual) {
          const m = lookMaterial(doc.looks[piece.look]);
          const part = new Mesh(shapeGeometry(piece.shape, doc), m);
          const [x, y, z, qx, qy, qz, qw] = piece.pose;
          part.position.set(x, y, z);
          part.quaternion.set(qx, qy, qz, qw);
          part.userData.body = this;
          this.mesh.add(part);
          this.materials.push(m);
        }
      } else {
        this.mesh = new Mesh(geometry, materialFor(doc, body));
        this.mesh.userData.body = this;
        this.materials.push(this.mesh.material);
      }
      this.material = this.materials[0];
      this.baseColours = this.materials.map((m) => m.color.clone());
      this.baseColour = this.baseColours[0];
      this.group.add(this.mesh);
      geometry.computeBoundingBox();
      const bb = geometry.boundingBox;
      const size = new Vector3(), centre = new Vector3();
      bb.getSize(size); bb.getCenter(centre);
      const boxGeometry = new EdgesGeometry(new BoxGeometry(size.x, size.y, size.z).translate(centre.x, centre.y, centre.z));
      this.lineMaterial = new LineBasicMaterial({ color: this.baseColour.clone().multiplyScalar(0.6) });
      this.box = new LineSegments(boxGeometry, this.lineMaterial);
      this.group.add(this.box);
    }
    this.setPose(body.pose);
  }

  setPose(p) {
    if (!p) return;
    if (p.length === 16) {  // a 4x4 row-major matrix
      this.group.matrix.set(...p);
      this.group.matrix.decompose(this.group.position, this.group.quaternion, this.group.scale);
    } else {
      this.group.position.set(p[0], p[1], p[2]);
      this.group.quaternion.set(p[3], p[4], p[5], p[6]);
    }
  }

  // RS's render modes: box (the bounding box), wire, flat, smooth. `mode` null: the cell's.
  setMode(mode) {
    if (!this.mesh) return;
    const m = mode || this.cellMode;
    this.mode = m;
    this.mesh.visible = m !== 'box';
    this.box.visible = m === 'box';
    for (const mat of this.materials) {
      mat.wireframe = m === 'wire';
      mat.flatShading = m === 'flat';
      mat.needsUpdate = true;
    }
  }

  // Highlighted bodies are drawn red and see-through, so that where two of them meet (one
  // inside the other, in a collision) shows.
  setHighlight(on) {
    this.highlighted = on;
    if (!this.mesh) return;
    this.materials.forEach((mat, i) => {
      mat.transparent = on;
      mat.opacity = on ? 0.55 : 1;
      mat.depthWrite = !on;
      mat.needsUpdate = true;
      mat.color.set(on ? HIGHLIGHT : this.baseColours[i]);
      mat.emissive.set(on ? 0x4a0010 : 0x000000);
    });
    this.lineMaterial.color.set(on ? HIGHLIGHT : this.baseColour.clone().multiplyScalar(0.6));
  }

  setHover(on) {
    if (!this.mesh || this.highlighted) return;
    for (const mat of this.materials) mat.emissive.set(on ? 0x303030 : 0x000000);
  }
}

// The lights of the cell (LIGHT records): w = 0 directional from `position`, else a point
// light there; ambient colours add up. A cell without lights gets a sky light.
export function buildLights(doc, root) {
  const lights = (doc.lights || []).filter((l) => l.on);
  if (lights.length === 0) {
    root.add(new HemisphereLight(0xffffff, 0x555555, 2.2));
    const d = new DirectionalLight(0xffffff, 1.2);
    d.position.set(1, -1, 2);
    root.add(d);
    return;
  }
  const ambient = new Color(0, 0, 0);
  for (const l of lights) {
    ambient.r += l.ambient[0]; ambient.g += l.ambient[1]; ambient.b += l.ambient[2];
    const [x, y, z, w] = l.position;
    const colour = new Color(...l.color);
    if (w === 0) {
      const d = new DirectionalLight(colour, 2.5);
      d.position.set(x, y, z);
      root.add(d);
    } else {
      const p = new PointLight(colour, 2.5, 0, 0);
      p.position.set(x / w, y / w, z / w);
      root.add(p);
    }
  }
  // Some fill so that faces turned from the lights keep their shape.
  root.add(new AmbientLight(ambient, 1.0));
  root.add(new HemisphereLight(0xffffff, 0x444444, 0.9));
}

// The floor: a plane at its height sized to the cell, and a 100 mm grid on it.
export function buildFloor(body, bounds, root) {
  const size = new Vector3(), centre = new Vector3();
  bounds.getSize(size); bounds.getCenter(centre);
  const span = Math.max(500, Math.ceil((Math.max(size.x, size.y) * 1.4) / 200) * 200);
  const z = body.pose[2];
  const plane = new Mesh(new PlaneGeometry(span, span),
    new MeshPhongMaterial({ color: 0xe9e6df, transparent: true, opacity: 0.6, depthWrite: false }));
  plane.position.set(Math.round(centre.x / 100) * 100, Math.round(centre.y / 100) * 100, z - 0.5);
  plane.renderOrder = -1;
  root.add(plane);
  const grid = new GridHelper(span, span / 100, 0xb0aa9c, 0xd0ccc2);
  grid.rotateX(Math.PI / 2);
  grid.position.set(plane.position.x, plane.position.y, z - 0.4);
  root.add(grid);
  return plane;
}

// The tool's path (a line through its position at every frame) and the program's points
// (stop points larger than via points).
export function buildPath(doc, tool, root) {
  if (tool.length >= 6) {
    const g = new BufferGeometry();
    g.setAttribute('position', new Float32BufferAttribute(tool, 3));
    root.add(new Line(g, new LineBasicMaterial({ color: 0x1f5fbf, transparent: true, opacity: 0.8 })));
  }
  const pts = (doc.program && doc.program.points) || [];
  for (const [via, size] of [[false, 9], [true, 5]]) {
    const sel = pts.filter((p) => (p.via > 0) === via);
    if (sel.length === 0) continue;
    const g = new BufferGeometry();
    g.setAttribute('position', new Float32BufferAttribute(sel.flatMap((p) => p.position), 3));
    root.add(new Points(g, new PointsMaterial({ color: via ? 0x5a8ad8 : 0x1f3f8f, size, sizeAttenuation: false })));
  }
}

export function worldBounds(bodies) {
  const b = new Box3();
  for (const body of bodies) if (body.mesh && body.info.kind !== 'floor') b.expandByObject(body.mesh);
  if (b.isEmpty()) b.set(new Vector3(-500, -500, 0), new Vector3(500, 500, 500));
  return b;
}
