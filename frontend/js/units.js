// Speed units offered to the operator. The service converts (POST /api/compensations takes the
// unit and answers with keys that carry it); the factors here only label the table's design
// speeds, which the service stores in m/s. They are the constants of app/core/units.py.

export const SPEED_UNITS = ["ft/s", "m/s", "kt"];

const M_S_PER = { "m/s": 1, "ft/s": 0.3048, kt: 1852 / 3600 };

/** JSON key suffix of a unit, as the service writes it: ft/s -> ft_s. */
export function suffix(unit) {
  return unit.replace("/", "_");
}

/** A speed in m/s expressed in `unit`, for labels. */
export function speedIn(valueMS, unit) {
  return valueMS / M_S_PER[unit];
}

/** Heights are shown in ft with ft/s and kt (range practice), in m with m/s. */
export function heightUnitFor(speedUnit) {
  return speedUnit === "m/s" ? "m" : "ft";
}

const M_PER = { m: 1, ft: 0.3048 };

/** A height in m expressed in `unit` (m or ft), for labels. */
export function heightIn(valueM, unit) {
  return valueM / M_PER[unit];
}

/** The list inside a list answer, whatever its envelope ([...], {items}, {vehicles}, ...). */
export function listOf(answer, key) {
  if (Array.isArray(answer)) return answer;
  if (!answer || typeof answer !== "object") return [];
  return answer[key] ?? answer.items ?? answer.results ?? answer.data ?? [];
}
