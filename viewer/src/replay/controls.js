// The replay's readouts (HUD line, time readout, FALLEN banner, the slider's position and
// its red tick at the fall) and controls (play/pause and the space bar, speed, loop, follow,
// CoM path, the time slider: scrubbing pauses).
const el = (id) => document.getElementById(id);

function showFallTick(t0, t1, fallTime) {
  const tick = el('fall-tick');
  const frac = t1 > t0 ? (fallTime - t0) / (t1 - t0) : 0;
  tick.style.left = `calc(7px + (100% - 14px) * ${Math.min(1, Math.max(0, frac))})`;
  tick.title = `fall at ${fallTime.toFixed(2)} s`;
  tick.hidden = false;
}

export function createReadouts(t0, t1, fallTime) {
  const [hud, banner, slider, readout, playBtn] = ['hud', 'fall-banner', 'time', 'time-readout', 'play'].map(el);
  slider.min = String(t0);
  slider.max = String(t1);
  slider.step = '0.01';
  if (fallTime !== null) showFallTick(t0, t1, fallTime);
  const r = {
    scrubbing: false,  // the slider is being moved: it shows the time already
    // Time t (s) and centre of mass c (x y z, m).
    update(t, c) {
      banner.hidden = !(fallTime !== null && t >= fallTime - 1e-9);
      hud.textContent = `t = ${t.toFixed(2)} s   CoM x ${c[0].toFixed(2)} y ${c[1].toFixed(2)} z ${c[2].toFixed(2)} m` +
        (fallTime !== null ? `\nfell at ${fallTime.toFixed(2)} s` : '');
      readout.textContent = `${t.toFixed(2)} / ${t1.toFixed(2)} s`;
      if (document.activeElement !== slider || !r.scrubbing) slider.value = String(t);
    },
    playing(p) { playBtn.textContent = p ? 'Pause' : 'Play'; },
  };
  return r;
}

// `view.showPath` and `rig.follow` are the two view switches; `render(snap)` redraws.
export function bindControls({ clock, rig, view, readouts, render }) {
  const checkbox = (id, set) => el(id).addEventListener('change', (e) => { set(e.target.checked); render(); });
  el('play').addEventListener('click', () => clock.toggle());
  el('speed').addEventListener('change', (e) => { clock.speed = Number(e.target.value) || 1; });
  el('loop').addEventListener('change', (e) => { clock.loop = e.target.checked; });
  checkbox('follow', (on) => { rig.follow = on; });
  checkbox('com-path', (on) => { view.showPath = on; });
  const slider = el('time');
  slider.addEventListener('input', () => {
    readouts.scrubbing = true;
    clock.seek(Number(slider.value));
    readouts.scrubbing = false;
  });
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); el('play').click(); }
  });
}
