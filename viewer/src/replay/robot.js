// The robot: one mesh per body with its real shape and size, left side blue, right side red,
// posed between two frames (positions interpolated, orientations slerped).
import { BoxGeometry, CapsuleGeometry, Mesh, MeshStandardMaterial, Quaternion, SphereGeometry } from 'three';

function bodyGeometry(b) {
  if (b.shape === 'box') return new BoxGeometry(b.size[0], b.size[1], b.size[2]);
  if (b.shape === 'sphere') return new SphereGeometry(b.size[0], 32, 20);
  // Capsule: radius, cylinder length, lying along the body's z axis (three.js: along y).
  const g = new CapsuleGeometry(b.size[0], b.size[1], 8, 20);
  g.rotateX(Math.PI / 2);
  return g;
}

// Side from the start pose: y > 0 is the robot's left; the centre line is grey, the head skin.
function bodyColor(b, y0) {
  if (y0 > 0.02) return 0x4f8fe0;
  if (y0 < -0.02) return 0xe06a5a;
  return b.shape === 'sphere' ? 0xe8c9a8 : 0xb8bec6;
}

// Adds the bodies to the scene, named after them; `poses0` is the first frame's poses.
export function addRobot(scene, bodies, poses0) {
  return bodies.map((b, i) => {
    const m = new Mesh(bodyGeometry(b), new MeshStandardMaterial({ color: bodyColor(b, poses0[i][1]), roughness: 0.6, metalness: 0.05 }));
    m.castShadow = true;
    m.receiveShadow = true;
    m.name = b.name || `body${i}`;
    scene.add(m);
    return m;
  });
}

const qa = new Quaternion();
const qb = new Quaternion();

// Poses the meshes a fraction `a` of the way from poses A to poses B (x y z qw qx qy qz each).
export function poseRobot(meshes, A, B, a) {
  meshes.forEach((m, i) => {
    const p = A[i]; const q = B[i];
    m.position.set(p[0] + a * (q[0] - p[0]), p[1] + a * (q[1] - p[1]), p[2] + a * (q[2] - p[2]));
    qa.set(p[4], p[5], p[6], p[3]);  // three.js order x y z w; ours w x y z
    qb.set(q[4], q[5], q[6], q[3]);
    m.quaternion.slerpQuaternions(qa, qb, a);
  });
}

// World position and quaternion (w x y z) of every body as drawn now.
export function drawnPoses(meshes) {
  return meshes.map((m) => [m.position.x, m.position.y, m.position.z, m.quaternion.w, m.quaternion.x, m.quaternion.y, m.quaternion.z]);
}
