// Replay controls: play/pause, speed 1–50× and the time slider, over a ReplayTimeline.

import { clock, MAX_SPEED, MIN_SPEED } from "../replay_model.js";

export function mountReplayControls(root, timeline, apply) {
  const play = root.querySelector("#replay-play");
  const speed = root.querySelector("#replay-speed");
  const speedText = root.querySelector("#replay-speed-value");
  const slider = root.querySelector("#replay-slider");
  const time = root.querySelector("#replay-time");
  speed.min = String(MIN_SPEED);
  speed.max = String(MAX_SPEED);
  slider.max = String(timeline.duration);

  function render() {
    play.textContent = timeline.playing ? "Pause" : timeline.ended ? "Play again" : "Play";
    play.setAttribute("aria-pressed", String(timeline.playing));
    speedText.textContent = `${timeline.speed}×`;
    if (document.activeElement !== slider) slider.value = String(timeline.position);
    time.textContent = `${clock(timeline.position)} / ${clock(timeline.duration)}`;
    root.dataset.position = timeline.position.toFixed(1);
    root.dataset.playing = String(timeline.playing);
  }

  play.addEventListener("click", () => {
    const now = performance.now();
    apply(timeline.playing ? timeline.pause(now) : timeline.play(now));
    render();
  });
  speed.addEventListener("input", () => {
    apply(timeline.setSpeed(speed.value, performance.now()));
    render();
  });
  slider.addEventListener("input", () => {
    apply(timeline.seek(Number(slider.value)));
    timeline.lastMs = performance.now(); // play on from here, not from where the last tick was
    render();
  });
  render();
  return { render };
}
