// The replay's clock: simulated time between t0 and t1 (s), advanced by animation frames at
// `speed` while playing; with `loop` it holds 1.2 s at the end, then starts again.
export function createClock(t0, t1, render, onPlaying) {
  const clock = { time: t0, playing: false, speed: 1, loop: true };
  let last = 0;
  let holdUntil = 0;

  // One animation frame at `now` (ms); false when playback stopped at the end.
  function advance(now) {
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    if (now >= holdUntil) {
      clock.time += dt * clock.speed;
      if (clock.time >= t1) {
        clock.time = t1;
        if (!clock.loop) return false;
        holdUntil = now + 1200;
      }
    } else if (clock.time >= t1) {
      clock.time = t0;  // the hold at the end is over: start again
      holdUntil = now + 400;
    }
    return true;
  }
  function tick(now) {
    if (!clock.playing) return;
    const going = advance(now);
    render();
    if (going) requestAnimationFrame(tick);
    else clock.setPlaying(false);
  }

  clock.setPlaying = (p) => {
    clock.playing = p;
    onPlaying(p);
    if (p) { last = performance.now(); requestAnimationFrame(tick); }
  };
  // Play, or pause; at the end, play from the start.
  clock.toggle = () => {
    if (!clock.playing && clock.time >= t1) clock.time = t0;
    clock.setPlaying(!clock.playing);
  };
  // Pauses and shows time t.
  clock.seek = (t) => {
    if (clock.playing) clock.setPlaying(false);
    clock.time = Math.min(t1, Math.max(t0, t));
    render(true);
  };
  return clock;
}
