// The camera orbits a target 1.1 m above the ground under the centre of mass and follows it
// (untick follow to hold it); the sun and its shadow box follow the target. Drag to orbit,
// wheel to zoom.
import { Vector3 } from 'three';
import { groundAt } from '../data.js';

const TARGET_HEIGHT = 1.1;               // m above the ground
const SUN_OFFSET = new Vector3(3, -5, 10);  // from the camera's side: lit faces in view

export function createCameraRig(stage, world) {
  const orbit = { azimuth: -1.2, elevation: 0.25, radius: 6.5 };
  const target = new Vector3();
  const rig = {
    orbit,
    follow: true,
    // Aims at the centre of mass c (x y z); `snap` moves the target there even when not following.
    place(c, snap) {
      if (rig.follow || snap) target.set(c[0], c[1], groundAt(world, c[0], c[1]).z + TARGET_HEIGHT);
      const ce = Math.cos(orbit.elevation);
      stage.camera.position.set(
        target.x + orbit.radius * ce * Math.cos(orbit.azimuth),
        target.y + orbit.radius * ce * Math.sin(orbit.azimuth),
        target.z + orbit.radius * Math.sin(orbit.elevation),
      );
      stage.camera.lookAt(target);
      stage.sun.position.copy(target).add(SUN_OFFSET);
      stage.sun.target.position.copy(target);
    },
  };
  return rig;
}

// Mouse orbit and wheel zoom on the canvas; `moved()` redraws.
export function attachOrbitControls(canvas, orbit, moved) {
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    orbit.azimuth -= (e.clientX - drag.x) * 0.008;
    orbit.elevation = Math.min(1.45, Math.max(0.02, orbit.elevation + (e.clientY - drag.y) * 0.006));
    drag = { x: e.clientX, y: e.clientY };
    moved();
  });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    orbit.radius = Math.min(40, Math.max(2.5, orbit.radius * Math.exp(e.deltaY * 0.001)));
    moved();
  }, { passive: false });
}
