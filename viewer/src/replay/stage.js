// The replay's stage: renderer, scene with background and fog, lights, and a camera whose up
// vector is +z (the simulation's frame: x forward, y left, z up, metres; no axis swapped).
import {
  Color, DirectionalLight, Fog, HemisphereLight, PCFShadowMap, PerspectiveCamera, Scene,
  SRGBColorSpace, WebGLRenderer,
} from 'three';

export const BACKGROUND = 0xdfe8f0;

function createRenderer(canvas) {
  const renderer = new WebGLRenderer({ canvas, antialias: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = PCFShadowMap;
  return renderer;
}

// Sky light and a sun whose 8 m x 8 m shadow box follows the camera's target.
function addLights(scene) {
  scene.add(new HemisphereLight(0xffffff, 0x8d8a80, 1.4));
  const sun = new DirectionalLight(0xffffff, 2.2);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  Object.assign(sun.shadow.camera, { left: -4, right: 4, top: 4, bottom: -4, near: 0.5, far: 30 });
  sun.shadow.bias = -0.0005;
  scene.add(sun);
  scene.add(sun.target);
  return sun;
}

export function createStage(canvas) {
  const renderer = createRenderer(canvas);
  const scene = new Scene();
  scene.background = new Color(BACKGROUND);
  scene.fog = new Fog(BACKGROUND, 25, 70);
  const camera = new PerspectiveCamera(40, 1, 0.05, 200);
  camera.up.set(0, 0, 1);
  const sun = addLights(scene);
  return { renderer, scene, camera, sun, draw: () => renderer.render(scene, camera) };
}

// Fits the drawing buffer and the camera's aspect to the viewport element.
export function fitStage(stage, viewport) {
  const w = Math.max(1, viewport.clientWidth);
  const h = Math.max(1, viewport.clientHeight);
  stage.renderer.setSize(w, h, false);
  stage.camera.aspect = w / h;
  stage.camera.updateProjectionMatrix();
}
