// Marks on the ground, each laid on the world's ground (data.js onGround), slopes included:
// the green start line at x = 0, the orange path of the centre of mass so far with a dot at
// its end, and the red ring where the centre of mass was when the robot fell.
import {
  BufferAttribute, BufferGeometry, DoubleSide, Line, LineBasicMaterial, Mesh, MeshBasicMaterial,
  RingGeometry, SphereGeometry, Vector3,
} from 'three';
import { groundAt, onGround } from '../data.js';

const PATH_COLOR = 0xe08a00;

function addStartLine(scene, world) {
  const points = [];
  for (let y = -3; y <= 3; y += 0.5) points.push(new Vector3(...onGround(world, 0, y, 0.003)));
  const line = new Line(new BufferGeometry().setFromPoints(points), new LineBasicMaterial({ color: 0x2b8a3e }));
  line.name = 'start-line';
  scene.add(line);
}

// The centre of mass's path on the ground (one point per frame, drawn up to the current one).
function addComPath(scene, world, com) {
  const pos = new Float32Array(com.length * 3);
  com.forEach((c, k) => pos.set(onGround(world, c[0], c[1], 0.01), 3 * k));
  const geom = new BufferGeometry();
  geom.setAttribute('position', new BufferAttribute(pos, 3));
  const path = new Line(geom, new LineBasicMaterial({ color: PATH_COLOR }));
  path.name = 'com-path';
  scene.add(path);
  const dot = new Mesh(new SphereGeometry(0.05, 16, 10), new MeshBasicMaterial({ color: PATH_COLOR }));
  dot.name = 'com-dot';
  scene.add(dot);
  return { path, dot };
}

function addFallRing(scene, world, c) {
  const ring = new Mesh(new RingGeometry(0.25, 0.34, 40), new MeshBasicMaterial({ color: 0xb3261e, side: DoubleSide }));
  ring.name = 'fall-ring';
  ring.position.set(...onGround(world, c[0], c[1], 0.012));
  ring.quaternion.setFromUnitVectors(new Vector3(0, 0, 1), new Vector3(...groundAt(world, c[0], c[1]).normal));
  scene.add(ring);
}

// Adds the marks; `fallCom` is the centre of mass at the fall (null: no fall). Returns
// show(k, c, visible): the path up to frame k and the dot at c, or neither.
export function addGroundMarks(scene, world, com, fallCom) {
  addStartLine(scene, world);
  const { path, dot } = addComPath(scene, world, com);
  if (fallCom) addFallRing(scene, world, fallCom);
  return {
    path,
    show(k, c, visible) {
      path.visible = visible;
      path.geometry.setDrawRange(0, visible ? k + 1 : 0);
      dot.position.set(...onGround(world, c[0], c[1], 0.01));
      dot.visible = visible;
    },
  };
}
