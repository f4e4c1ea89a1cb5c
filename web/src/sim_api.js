// REST calls of the simulator (drills, pace, ground truth) and of replay; see docs/station-api.md.

import { request } from "./api.js";

const id = (x) => encodeURIComponent(x);

export const simApi = {
  /** {embedded, speed, loss_rate, unplugged, active_faults, drills, truth}; 404 with a real ESPB. */
  state: () => request("GET", "/sim"),
  drills: () => request("GET", "/sim/drills"),
  fault: (kind, durationS, value) =>
    request("POST", "/sim/faults", { kind, duration_s: durationS, ...(value === null ? {} : { value }) }),
  endFault: (kind) => request("POST", `/sim/faults/${id(kind)}/end`),
  loss: (rate) => request("POST", "/sim/loss", { rate }),
  speed: (speed) => request("POST", "/sim/speed", { speed }),
  unplug: (keepPower) => request("POST", "/sim/serial/unplug", { keep_power: keepPower }),
  replug: () => request("POST", "/sim/serial/replug"),
  /** float-sim's ground truth for a stored mission: {available, reason?, series: [{name, label, points}]}. */
  truth: (missionId) => request("GET", `/missions/${id(missionId)}/truth`),
  /** A stored mission's session as events: {mission, start, end, events}. */
  replay: (missionId) => request("GET", `/missions/${id(missionId)}/replay`),
};
