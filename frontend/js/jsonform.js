// A form built from a vehicle definition (SI), one control per field, each control named by the
// field path the service's validation errors use (stages.0.mass, launcher.rail_length), so that an
// error shows at its field. Lists of numbers are edited as comma-separated text, tables (lists of
// lists) one row per line. readForm() turns the controls back into the document it came from;
// values that do not parse as numbers are sent as typed, for the service to reject by name.

import { h } from "./dom.js";

// SI units of the vehicle fields (the definition is stored in SI); shown next to every label.
const UNITS = {
  reference_area: "m²", reference_length: "m", body_length: "m", body_diameter: "m", launcher_msl: "m",
  ignition_time_s: "s", time_s: "s", mass: "kg", cg_from_nose: "m from nose", roll_inertia: "kg m²",
  pitch_inertia: "kg m²", thrust: "N", jet_damping: "N m s", mach: "–", incidence_deg: "deg",
  normal_force: "C_N, rows per Mach", axial_force: "C_A, rows per Mach",
  center_of_pressure: "m from nose, rows per Mach", pitch_damping: "C_mq per rad",
  pitch_damping_etadot: "per rad", rail_length: "m", cg_height: "m", elevation_limits_deg: "deg",
  azimuth_limits_deg: "deg", elevation_deg: "deg", azimuth_deg: "deg", t_e_s: "s", gust_speed: "m/s",
  altitude: "m", factor: "–", speeds: "m/s", cut_altitude: "m", sensitivity_threshold: "fraction",
};

function kindOf(value) {
  if (Array.isArray(value)) {
    if (value.every((v) => Array.isArray(v))) return "matrix";
    if (value.every((v) => v !== null && typeof v === "object")) return value.length ? "objects" : "list";
    return "list";
  }
  if (value === null) return "null";
  return typeof value === "object" ? "object" : typeof value;
}

/** The form element for a document; `document` is left untouched. */
export function buildForm(document) {
  return h("div", { class: "jsonform" }, objectFields(document, ""));
}

function objectFields(obj, prefix) {
  return Object.entries(obj).map(([key, value]) => control(key, value, prefix ? `${prefix}.${key}` : key));
}

function control(key, value, path) {
  const kind = kindOf(value);
  const unit = UNITS[key];
  const label = h("span", {}, key, unit ? h("span", { class: "unit" }, ` (${unit})`) : null);
  if (kind === "object") {
    return h("fieldset", { class: "group", dataset: { path, kind } }, h("legend", {}, key), objectFields(value, path));
  }
  if (kind === "objects") {
    return h("fieldset", { class: "group", dataset: { path, kind } }, h("legend", {}, key),
      value.map((item, i) => h("fieldset", { class: "group", dataset: { path: `${path}.${i}`, kind: "object" } },
        h("legend", {}, `${key} ${i + 1}${item.name ? `: ${item.name}` : ""}`),
        objectFields(item, `${path}.${i}`))));
  }
  let input;
  if (kind === "matrix") {
    input = h("textarea", { rows: Math.min(value.length + 1, 10), spellcheck: "false" });
    input.value = value.map((row) => row.join(", ")).join("\n");
  } else if (kind === "list") {
    input = h("input", { type: "text", size: 60, spellcheck: "false" });
    input.value = value.join(", ");
  } else if (kind === "boolean") {
    input = h("input", { type: "checkbox" });
    input.checked = value;
  } else {
    input = h("input", { type: "text", size: kind === "string" ? 40 : 14, spellcheck: "false" });
    input.value = value === null ? "" : String(value);
  }
  input.dataset.field = path;
  input.dataset.kind = kind;
  input.dataset.original = kind === "number" || kind === "null" ? kind : "";
  const id = `vf-${path.replace(/\W/g, "-")}`;
  input.id = id;
  return h("div", { class: "field" }, h("label", { for: id }, label), input);
}

function parseValue(text) {
  const trimmed = text.trim();
  if (trimmed === "") return null;
  const number = Number(trimmed);
  return Number.isFinite(number) ? number : trimmed;
}

/** The document as the controls now say. */
export function readForm(root) {
  const out = {};
  for (const input of root.querySelectorAll("[data-field]")) {
    const path = input.dataset.field.split(".");
    let value;
    switch (input.dataset.kind) {
      case "matrix":
        value = input.value.split("\n").filter((line) => line.trim()).map((line) => line.split(",").map(parseValue));
        break;
      case "list":
        value = input.value.trim() ? input.value.split(",").map(parseValue) : [];
        break;
      case "boolean":
        value = input.checked;
        break;
      case "string":
        value = input.value;
        break;
      default:
        value = parseValue(input.value);
    }
    setPath(out, path, value);
  }
  return fixArrays(out);
}

function setPath(obj, path, value) {
  let node = obj;
  path.slice(0, -1).forEach((part) => { node[part] ??= {}; node = node[part]; });
  node[path[path.length - 1]] = value;
}

// {"0": {...}, "1": {...}} made of numbered keys becomes a list again
function fixArrays(node) {
  if (!node || typeof node !== "object" || Array.isArray(node)) return node;
  const keys = Object.keys(node);
  const fixed = Object.fromEntries(keys.map((k) => [k, fixArrays(node[k])]));
  if (keys.length && keys.every((k, i) => String(i) === k)) return keys.map((k) => fixed[k]);
  return fixed;
}
