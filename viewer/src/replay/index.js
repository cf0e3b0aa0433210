// The 3-D replay of a trial: the world it ran in, the robot posed frame by frame, the marks
// on the ground, a following camera and the playback controls. The robot is drawn in its
// first pose before any animation frame; playback then starts.
import { checkTrajectory, comPerFrame, isNum, lerp3, timeline, worldOf } from '../data.js';
import { problem } from '../page.js';
import { attachOrbitControls, createCameraRig } from './camera.js';
import { createClock } from './clock.js';
import { bindControls, createReadouts } from './controls.js';
import { addGroundMarks } from './marks.js';
import { addRobot, drawnPoses, poseRobot } from './robot.js';
import { createStage, fitStage } from './stage.js';
import { addWorld, describeWorld } from './world.js';

// Everything drawn, built from the trajectory tr (checked).
function buildScene(tr, canvas) {
  const world = worldOf(tr);
  for (const msg of world.skipped) problem(`3-D replay: ${msg}; not drawn.`);
  const line = timeline(tr.frames);
  const com = comPerFrame(tr);
  const fallTime = tr.fell && isNum(tr.fall_time_s) ? tr.fall_time_s : null;
  const comAt = (t) => { const s = line.at(t); return lerp3(com[s.k], com[s.k2], s.a); };
  const stage = createStage(canvas);
  return {
    tr, world, line, com, fallTime, comAt, stage,
    worldEntries: addWorld(stage.scene, world, stage.renderer.capabilities.getMaxAnisotropy()),
    meshes: addRobot(stage.scene, tr.bodies, tr.frames[0].poses),
    marks: addGroundMarks(stage.scene, world, com, fallTime !== null ? comAt(fallTime) : null),
    rig: createCameraRig(stage, world),
  };
}

// The API of the replay (window.gaitevoReport.replay): seek, pause, what is drawn.
function replayApi(s, clock, view, resize, render) {
  return {
    seek: (t) => clock.seek(t),
    resize,
    notify() { render(); },
    get time() { return clock.time; },
    get playing() { return clock.playing; },
    pause() { clock.setPlaying(false); },
    frameIndex: () => view.frame,
    poses: () => drawnPoses(s.meshes),
    // The world as drawn (names, kinds, roles, placement; see world.js describeWorld), and
    // whether it is the ground plane z = 0 of a trajectory without a world.
    world: () => describeWorld(s.worldEntries),
    worldFallback: s.world.fallback,
    comPath: () => ({ points: s.marks.path.geometry.getAttribute('position').array.slice(), drawn: s.marks.path.geometry.drawRange.count }),
    renderer: s.stage.renderer,
    scene: s.stage.scene,
    camera: s.stage.camera,
    duration: s.line.t1 - s.line.t0,
    frames: s.tr.frames.length,
    fallTime: s.fallTime,
  };
}

// Draws the replay into #scene; `onTime(t)` hears every drawn time (the plots' time line).
export function initReplay(tr, onTime = () => {}) {
  checkTrajectory(tr);
  const s = buildScene(tr, document.getElementById('scene'));
  const { t0, t1 } = s.line;
  const view = { showPath: true, frame: 0 };
  const readouts = createReadouts(t0, t1, s.fallTime);
  let clock = null;
  function render(snap) {
    const { k, k2, a } = s.line.at(clock.time);
    poseRobot(s.meshes, tr.frames[k].poses, tr.frames[k2].poses, a);
    view.frame = k;
    const c = lerp3(s.com[k], s.com[k2], a);
    s.marks.show(k, c, view.showPath);
    s.rig.place(c, snap);
    s.stage.draw();
    readouts.update(clock.time, c);
    onTime(clock.time);
  }
  clock = createClock(t0, t1, render, (p) => readouts.playing(p));
  bindControls({ clock, rig: s.rig, view, readouts, render });
  attachOrbitControls(s.stage.renderer.domElement, s.rig.orbit, () => { if (!clock.playing) render(); });
  const viewport = document.getElementById('viewport');
  const resize = () => { fitStage(s.stage, viewport); render(); };
  resize();
  render(true);  // the first pose, drawn now: before any animation frame
  clock.setPlaying(true);
  return replayApi(s, clock, view, resize, render);
}
