// What the countdown page holds between its parts: the choices, the typed grid, the sounding and
// the last answer of the service.

import { speedIn } from "../units.js";

export const state = {
  vehicles: [], tables: [], table: null, unit: "ft/s", source: "layers", sounding: null, result: null,
  grid: null,
  outdated: null, // why the shown answer no longer fits the entries (countdown-answer.js markOutdated)
};

// The service answers in SI (m/s); speeds are shown in the operator's unit.
export function inUnit(valueMS) {
  return valueMS === undefined || valueMS === null ? undefined : speedIn(valueMS, state.unit);
}
