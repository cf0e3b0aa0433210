// The static scene from the trajectory's world (data.js worldOf): planes as large gridded
// quads along their normal, boxes, spheres, markers (a ball, a pole and a label) and
// polylines. Every object is named (world.geom.<i>, world.marker.<i>, world.polyline.<i>,
// i its index in the JSON) so that tests and the console can find it.
import {
  BoxGeometry, BufferGeometry, CanvasTexture, CylinderGeometry, Group, Line, LineBasicMaterial,
  Mesh, MeshStandardMaterial, PlaneGeometry, Quaternion, RepeatWrapping, SphereGeometry, Sprite,
  SpriteMaterial, SRGBColorSpace, Vector3,
} from 'three';

const PLANE_SIZE = 400;   // m, the drawn side of a plane's quad (a plane is unbounded)
const TILE = 10;          // m, one tile of the grid texture: a line per metre, darker at 10 m
const LINE_LIFT = 0.02;   // m, polylines are drawn this far above their points (not in the ground)
const Z = new Vector3(0, 0, 1);

// Colour per role; a role not listed gets `other`.
const ROLE_COLORS = { ground: 0xffffff, obstacle: 0x7a8a6e, course: 0x7b3fa0, other: 0x9aa3b5 };
const roleColor = (role) => ROLE_COLORS[role] ?? ROLE_COLORS.other;
const MARKER_COLOR = 0x2b8a3e;

// Our quaternions are w x y z; three.js takes x y z w.
export function toQuaternion(q) { return new Quaternion(q[1], q[2], q[3], q[0]); }

// The grid texture: a 10 m x 10 m tile with a line every metre and a darker one at its
// border, drawn on a canvas (nothing is loaded).
function gridTexture(maxAnisotropy) {
  const px = 1024;
  const c = document.createElement('canvas');
  c.width = px;
  c.height = px;
  const g = c.getContext('2d');
  g.fillStyle = '#d8d6cf';
  g.fillRect(0, 0, px, px);
  const cell = px / 10;
  g.fillStyle = '#a9a69d';
  for (let i = 1; i < 10; i++) {
    g.fillRect(Math.round(i * cell) - 1, 0, 2, px);
    g.fillRect(0, Math.round(i * cell) - 1, px, 2);
  }
  g.fillStyle = '#84817a';
  g.fillRect(0, 0, 3, px);
  g.fillRect(px - 2, 0, 2, px);
  g.fillRect(0, 0, px, 3);
  g.fillRect(0, px - 2, px, 2);
  const t = new CanvasTexture(c);
  t.wrapS = RepeatWrapping;
  t.wrapT = RepeatWrapping;
  t.colorSpace = SRGBColorSpace;
  t.anisotropy = maxAnisotropy;
  t.repeat.set(PLANE_SIZE / TILE, PLANE_SIZE / TILE);
  return t;
}

function solid(role) {
  return new MeshStandardMaterial({ color: roleColor(role), roughness: 0.8, metalness: 0.02 });
}

// A plane: a quad centred on the plane's point nearest the origin (so grid lines fall on
// whole metres of x and y for z = 0), turned from +z onto the normal.
function planeMesh(g, ctx) {
  const m = new Mesh(new PlaneGeometry(PLANE_SIZE, PLANE_SIZE),
    new MeshStandardMaterial({ color: roleColor(g.role), map: ctx.grid(), roughness: 1 }));
  m.quaternion.setFromUnitVectors(Z, new Vector3(...g.normal));
  m.position.set(...g.normal.map((n) => n * g.offset));
  m.receiveShadow = true;
  return m;
}

function boxMesh(g) {
  const m = new Mesh(new BoxGeometry(...g.size), solid(g.role));
  m.position.set(...g.pos);
  m.quaternion.copy(toQuaternion(g.quat));
  m.castShadow = true;
  m.receiveShadow = true;
  return m;
}

function sphereMesh(g) {
  const m = new Mesh(new SphereGeometry(g.radius, 32, 20), solid(g.role));
  m.position.set(...g.pos);
  m.castShadow = true;
  m.receiveShadow = true;
  return m;
}

// One builder per geom type (data.js checks the same types).
const GEOM_MESHES = { plane: planeMesh, box: boxMesh, sphere: sphereMesh };

// Text on a canvas as a sprite `height` metres tall, its bottom at the sprite's position.
function labelSprite(text, height) {
  const c = document.createElement('canvas');
  const g = c.getContext('2d');
  const font = 'bold 40px system-ui, sans-serif';
  g.font = font;
  c.width = Math.ceil(g.measureText(text).width) + 24;
  c.height = 60;
  g.font = font;
  g.fillStyle = 'rgba(255, 255, 255, 0.85)';
  g.fillRect(0, 0, c.width, c.height);
  g.fillStyle = '#1d2733';
  g.textBaseline = 'middle';
  g.fillText(text, 12, c.height / 2);
  const map = new CanvasTexture(c);
  map.colorSpace = SRGBColorSpace;
  const s = new Sprite(new SpriteMaterial({ map }));
  s.center.set(0.5, 0);
  s.scale.set((height * c.width) / c.height, height, 1);
  return s;
}

// A marker: a ball of its radius at its position, a 1.2 m pole above it, the label on top.
function markerObject(mk) {
  const pole = 1.2;
  const group = new Group();
  group.position.set(...mk.pos);
  const color = { color: MARKER_COLOR, roughness: 0.6 };
  const ball = new Mesh(new SphereGeometry(mk.radius, 24, 16), new MeshStandardMaterial(color));
  ball.castShadow = true;
  const stick = new Mesh(new CylinderGeometry(0.015, 0.015, pole, 8), new MeshStandardMaterial(color));
  stick.rotateX(Math.PI / 2);  // three.js cylinders lie along y
  stick.position.z = pole / 2;
  group.add(ball, stick);
  if (mk.label) {
    const label = labelSprite(mk.label, 0.22);
    label.position.z = pole + 0.03;
    group.add(label);
  }
  return group;
}

function polylineObject(p) {
  const points = p.points.map((q) => new Vector3(q[0], q[1], q[2] + LINE_LIFT));
  return new Line(new BufferGeometry().setFromPoints(points), new LineBasicMaterial({ color: roleColor(p.role) }));
}

// Adds the world to the scene; returns its entries {name, kind, role, label, object}.
export function addWorld(scene, world, maxAnisotropy) {
  let texture = null;
  const ctx = { grid: () => (texture ??= gridTexture(maxAnisotropy)) };  // one texture for all planes
  const entries = [];
  const add = (name, kind, role, object, label) => {
    object.name = name;
    scene.add(object);
    entries.push({ name, kind, role, label, object });
  };
  for (const g of world.geoms) add(`world.geom.${g.index}`, g.type, g.role, GEOM_MESHES[g.type](g, ctx));
  for (const m of world.markers) add(`world.marker.${m.index}`, 'marker', 'marker', markerObject(m), m.label);
  for (const p of world.polylines) add(`world.polyline.${p.index}`, 'polyline', p.role, polylineObject(p));
  return entries;
}

// The entries as drawn (world frame): what the browser tests compare with the JSON.
export function describeWorld(entries) {
  return entries.map(({ name, kind, role, label, object }) => {
    const q = object.quaternion;
    const d = { name, kind, role, visible: object.visible, position: object.position.toArray(), quat: [q.w, q.x, q.y, q.z] };
    const p = object.geometry && object.geometry.parameters;
    if (kind === 'plane') d.normal = Z.clone().applyQuaternion(q).toArray();
    if (kind === 'box') d.size = [p.width, p.height, p.depth];
    if (kind === 'sphere') d.radius = p.radius;
    if (kind === 'marker') d.label = label;
    if (kind === 'polyline') d.points = object.geometry.getAttribute('position').count;
    return d;
  });
}
