// Countdown: the operator's screen. Choose the vehicle and the table, type the layer winds (or
// upload a sounding), compute: the service weighs the wind, reads the table, optionally solves
// directly against the measured wind, and logs the computation. This page shows its answer.

import { ApiError, api, get } from "../api.js";
import { compensationChart, lineChart, placeholder, weightingChart } from "../charts.js";
import { banner, clearErrors, field, fill, h, num, put, showErrors, when } from "../dom.js";
import { LayerGrid } from "../grid.js";
import { followJob } from "../jobs.js";
import { can, session } from "../session.js";
import { SPEED_UNITS, heightIn, heightUnitFor, listOf, speedIn, suffix } from "../units.js";

const state = {
  vehicles: [], tables: [], table: null, unit: "ft/s", source: "layers", sounding: null, result: null,
  grid: null,
};

export async function render(main) {
  state.result = null;
  state.sounding = null;
  const els = {};
  els.vehicle = h("select", { id: "vehicle" });
  els.table = h("select", { id: "table" });
  els.firing = h("input", { type: "text", inputmode: "decimal", id: "firing-azimuth", size: 8, placeholder: "table's" });
  els.tableInfo = h("div", { id: "table-info", class: "hint" });
  els.units = h("div", { class: "segmented", role: "group", "aria-label": "speed units", id: "units" },
    SPEED_UNITS.map((unit) => h("button", { type: "button", dataset: { unit }, "aria-pressed": String(unit === state.unit),
      onclick: () => setUnit(unit) }, unit)));
  els.source = h("div", { class: "segmented", role: "group", "aria-label": "wind source", id: "source" },
    [["layers", "Layer winds"], ["sounding", "Sounding file"]].map(([key, label]) => h("button", {
      type: "button", dataset: { source: key }, "aria-pressed": String(key === state.source),
      onclick: () => setSource(key) }, label)));
  els.direct = h("input", { type: "checkbox", id: "direct", checked: true });
  els.compute = h("button", { type: "submit", class: "primary big", id: "compute" }, "Compute setting");
  els.gridBox = h("div", { class: "grid-wrap", id: "grid-box" });
  els.soundingBox = h("div", { id: "sounding-box", hidden: true });
  els.formErrors = h("div", { class: "form-errors", hidden: true, id: "compute-errors" });
  els.answer = h("section", { class: "panel", id: "answer", "aria-live": "polite" });
  els.fig12 = h("div", { id: "chart-table", class: "chart tall" });
  els.weighting = h("div", { id: "chart-weighting", class: "tall" });
  els.card = h("section", { class: "launch-card", id: "launch-card" });
  els.root = main;

  const offered = can("compute");
  els.form = h("form", { class: "panel", id: "wind-form", novalidate: true },
    h("div", { class: "row" }, h("h2", { style: "flex:1" }, "Measured wind"), els.source),
    els.gridBox, els.soundingBox, els.formErrors,
    offered
      ? h("div", { class: "row", style: "margin-top:0.75rem" }, els.compute,
        h("label", {}, els.direct, " also solve directly against the measured wind (slower)"))
      : h("p", { class: "muted" }, `Your role (${session.role}) may read settings but not compute them.`));
  els.form.addEventListener("submit", (event) => { event.preventDefault(); compute(els); });
  els.form.addEventListener("grid-submit", () => { if (offered) compute(els); });
  // an answer on screen must never pass for one of winds typed after it
  const outdate = () => markOutdated(els);
  els.form.addEventListener("input", outdate);
  els.form.addEventListener("grid-change", outdate);
  els.firing.addEventListener("input", outdate);

  put(main,
    h("div", { class: "row", style: "justify-content:space-between" }, h("h1", {}, "Countdown")),
    h("section", { class: "panel", id: "setup" }, h("div", { class: "row" },
      field("Vehicle", els.vehicle, { name: "vehicle" }),
      field("Compensation table", els.table, { name: "table_id" }),
      field("Firing azimuth", els.firing, { name: "firing_azimuth_deg", unit: "deg true", hint: "blank: the table's" }),
      h("div", { class: "field" }, h("label", {}, "Speed units"), els.units)), els.tableInfo),
    h("div", { class: "cols" }, els.form, h("div", {}, els.answer,
      h("section", { class: "panel" }, h("h2", {}, "Compensation table (Figure 12), this wind marked"), els.fig12))),
    h("section", { class: "panel" }, els.weighting),
    els.card);

  els.vehicle.addEventListener("change", () => loadTables(els));
  els.table.addEventListener("change", () => loadTable(els));
  renderAnswer(els);
  renderSoundingBox(els);

  state.vehicles = listOf(await get("/api/vehicles"), "vehicles");
  fill(els.vehicle, ...state.vehicles.map((v) => h("option", { value: v.name },
    `${v.name} (v${v.version})`)));
  if (!state.vehicles.length) {
    els.tableInfo.textContent = "No vehicles stored yet.";
    return () => {};
  }
  // the vehicle and table chosen last time in this browser come back first
  const last = JSON.parse(localStorage.getItem(LAST_CHOICE) || "{}");
  if (state.vehicles.some((v) => v.name === last.vehicle)) els.vehicle.value = last.vehicle;
  await loadTables(els, last.table);

  function setUnit(unit) {
    state.unit = unit;
    els.units.querySelectorAll("button").forEach((b) => b.setAttribute("aria-pressed", String(b.dataset.unit === unit)));
    state.grid?.setSpeedUnit(unit);
    renderGrid(els, { keepValues: true });
    if (state.result) renderAnswer(els);
    markOutdated(els, "the speed unit was changed after this computation: the typed numbers now mean " + unit);
  }

  function setSource(source) {
    state.source = source;
    els.source.querySelectorAll("button").forEach((b) => b.setAttribute("aria-pressed", String(b.dataset.source === source)));
    els.gridBox.hidden = source !== "layers";
    els.soundingBox.hidden = source !== "sounding";
    clearErrors(els.form);
    markOutdated(els, "the wind source was changed after this computation");
  }
  return () => {};
}

const LAST_CHOICE = "windcomp.countdown.choice";

async function loadTables(els, preferredTable) {
  const vehicle = els.vehicle.value;
  try {
    state.tables = listOf(await get("/api/tables", { vehicle }), "tables");
  } catch (err) {
    state.tables = [];
    fill(els.tableInfo, h("span", { class: "tag bad" }, "Tables unavailable"), ` ${err.message}`);
    return;
  }
  fill(els.table, ...state.tables.map((t) => h("option", { value: t.id },
    `#${t.id} ${t.mode} · v${t.vehicle_version}${t.stale ? " · STALE" : ""} · ${when(t.created_at)}`)));
  if (state.tables.some((t) => String(t.id) === String(preferredTable))) els.table.value = String(preferredTable);
  if (!state.tables.length) {
    els.table.append(h("option", { value: "" }, "no table for this vehicle"));
    state.table = null;
    fill(els.tableInfo, h("span", { class: "tag warn" }, "No table"),
      " Build one on the Analysis page (engineer).");
    state.result = null;
    renderGrid(els);
    renderAnswer(els);
    return;
  }
  await loadTable(els);
}

async function loadTable(els) {
  const id = els.table.value;
  if (!id) return;
  state.table = await get(`/api/tables/${encodeURIComponent(id)}`);
  state.result = null;
  localStorage.setItem(LAST_CHOICE, JSON.stringify({ vehicle: els.vehicle.value, table: id }));
  const t = state.table;
  const data = t.data ?? {};
  const nominal = data.nominal ?? {};
  fill(els.tableInfo, 
    t.stale ? h("span", { class: "tag bad", id: "stale-tag" }, "STALE TABLE") : h("span", { class: "tag" }, "current"),
    ` ${t.mode} mode, built for ${t.vehicle} version ${t.vehicle_version};`,
    ` nominal elevation ${num(nominal.elevation_deg, 1)} deg, firing azimuth ${num(nominal.azimuth_deg, 1)} deg,`,
    ` t_e ${num(nominal.t_e_s, 1)} s.`,
    t.stale ? h("strong", {}, " The vehicle has a newer version than this table was built for.") : null);
  renderGrid(els);
  renderAnswer(els);
}

function tableLayers() {
  const data = state.table?.data ?? {};
  const layers = data.layers ?? data.sensitivity?.layers;
  if (!layers?.bottom_m) return [];
  return layers.bottom_m.map((bottom, i) => ({ bottom_m: bottom, top_m: layers.top_m[i], weight: layers.weight[i] }));
}

function renderGrid(els, { keepValues = false } = {}) {
  const before = keepValues && state.grid ? state.grid.values() : null;
  const heightUnit = heightUnitFor(state.unit);
  const layers = tableLayers().map((l) => ({ bottom: heightIn(l.bottom_m, heightUnit), top: heightIn(l.top_m, heightUnit),
    weight: l.weight }));
  if (!layers.length) {
    state.grid = null;
    fill(els.gridBox, h("p", { class: "muted" }, "The table defines no wind layers."));
    return;
  }
  state.grid = new LayerGrid(layers, { speedUnit: state.unit, heightUnit });
  fill(els.gridBox, state.grid.element);
  if (before) state.grid.fill(before.map((v) => [v.speed, v.from]));
}

function renderSoundingBox(els) {
  if (!can("upload_sounding")) {
    fill(els.soundingBox, h("p", { class: "muted" }, "Your role may not upload soundings."));
    return;
  }
  const file = h("input", { type: "file", id: "sounding-file" });
  const elevation = h("input", { type: "text", inputmode: "decimal", id: "launcher-elevation", size: 10 });
  // the formats the service reads (app/soundings FORMATS); "detect" lets it recognise the file
  const format = h("select", { id: "sounding-format" },
    [["", "detect from the file"], ["wyoming_list", "Wyoming TEXT:LIST"], ["wyoming_csv", "Wyoming TEXT:CSV"],
      ["igra2", "NOAA IGRA 2"], ["sharppy", "SPC / SHARPpy"], ["generic_csv", "CSV with named columns"]]
      .map(([value, label]) => h("option", { value }, label)));
  const time = h("input", { type: "text", id: "sounding-time", size: 16 });
  const upload = h("button", { type: "button", id: "upload-sounding" }, "Upload sounding");
  const info = h("div", { id: "sounding-info" });
  // a sounding uploaded before (by anyone) can be used again without a new upload
  const stored = h("select", { id: "stored-sounding" }, h("option", { value: "" }, "– choose –"));
  get("/api/soundings", { limit: 50 }).then((list) => {
    stored.append(...listOf(list, "soundings").map((x) => h("option", { value: x.id },
      `#${x.id} ${x.filename} (${x.format}, ${when(x.created_at)} by ${x.created_by})`)));
  }).catch((err) => stored.append(h("option", { value: "", disabled: true }, `unavailable: ${err.message}`)));
  stored.addEventListener("change", async () => {
    clearErrors(els.soundingBox);
    if (!stored.value) return;
    try {
      state.sounding = await get(`/api/soundings/${encodeURIComponent(stored.value)}`);
      renderSoundingInfo(info);
    } catch (err) {
      showErrors(els.soundingBox, err);
    }
  });
  upload.addEventListener("click", async () => {
    clearErrors(els.soundingBox);
    if (!file.files.length) {
      showErrors(els.soundingBox, { problems: [{ field: "file", message: "Choose a sounding file." }] });
      return;
    }
    const form = new FormData();
    form.append("file", file.files[0]);
    if (elevation.value.trim()) form.append("launcher_elevation_m", elevation.value.trim());
    if (format.value) form.append("format", format.value);
    if (time.value.trim()) form.append("time", time.value.trim());
    upload.disabled = true;
    try {
      state.sounding = await api("POST", "/api/soundings", { form });
      renderSoundingInfo(info);
    } catch (err) {
      state.sounding = null;
      fill(info);
      showErrors(els.soundingBox, err);
    } finally {
      upload.disabled = false;
    }
  });
  fill(els.soundingBox, 
    h("div", { class: "row" },
      field("Sounding file", file, { name: "file", hint: "Wyoming text or CSV, IGRA2, SHARPpy, generic CSV" }),
      field("Launcher elevation", elevation, { name: "launcher_elevation_m", unit: "m above MSL",
        hint: "blank: the station's elevation (with a warning)" }),
      field("Format", format, { name: "format" }),
      field("Release time", time, { name: "time", hint: "for files holding several soundings" }),
      upload),
    h("div", { class: "row" }, field("or a stored sounding", stored, { name: "sounding_id" })),
    h("div", { class: "form-errors", hidden: true }),
    info);
}

function renderSoundingInfo(info) {
  const s = state.sounding;
  const speedChart = h("div", { id: "chart-sounding-speed" });
  const directionChart = h("div", { id: "chart-sounding-direction" });
  const p = s.profile ?? {};
  const warnings = s.warnings ?? [];
  fill(info, 
    h("p", { id: "sounding-summary" }, h("strong", {}, `Sounding #${s.id}`),
      ` ${s.filename} · ${s.format} · ${p.station ?? "station not stated"} ${p.time ?? ""}`,
      ` · ${p.wind_level_count ?? "?"} wind levels of ${p.level_count ?? "?"}`,
      p.top_m !== undefined && p.top_m !== null ? ` · top ${num(p.top_m, 0)} m above the launcher` : "",
      p.launcher_elevation_m !== undefined && p.launcher_elevation_m !== null
        ? ` · launcher at ${num(p.launcher_elevation_m, 0)} m above MSL` : ""),
    warnings.length
      ? h("ul", { class: "warnings", id: "sounding-warnings" }, warnings.map((w) => h("li", {}, warningText(w))))
      : h("p", { class: "muted" }, "No warnings."),
    h("div", { class: "charts" }, speedChart, directionChart));
  // the levels as the service parsed them, for the operator to look at before computing
  const heightUnit = heightUnitFor(state.unit);
  const levels = (p.levels ?? []).filter((l) => l.speed_m_s !== null && l.from_deg !== null && l.altitude_m !== null);
  const y = levels.map((l) => heightIn(l.altitude_m, heightUnit));
  lineChart(speedChart, [{ label: "speed", x: levels.map((l) => inUnit(l.speed_m_s)), y, mode: "lines+markers" }],
    { title: "Sounding: wind speed", x: `speed (${state.unit})`, y: `height above the launcher (${heightUnit})` });
  lineChart(directionChart, [{ label: "from", x: levels.map((l) => l.from_deg), y, mode: "markers" }],
    { title: "Sounding: wind direction", x: "from (deg true)", y: `height above the launcher (${heightUnit})` });
}

function warningText(w) {
  if (typeof w === "string") return w;
  return `${w.line ? `line ${w.line}: ` : ""}${w.message ?? JSON.stringify(w)}`;
}

// -- computing -----------------------------------------------------------------------------
function requestBody(els) {
  const body = { table_id: Number(state.table?.id), direct: els.direct.checked };
  if (els.firing.value.trim()) body.firing_azimuth_deg = asNumber(els.firing.value.trim());
  if (state.source === "sounding") {
    body.sounding_id = state.sounding?.id ?? null;
    return body;
  }
  // the speed goes in the unit the operator typed (speed_ft_s, speed_m_s or speed_kt); values go
  // as typed: what is not a number is refused by the service, at its field
  const key = `speed_${suffix(state.unit)}`;
  body.layers = state.grid.values().map((v, i) => ({ layer: i + 1, [key]: asNumber(v.speed), from_deg: asNumber(v.from) }));
  return body;
}

function asNumber(text) {
  if (text === "") return null;
  const value = Number(text.replace(",", "."));
  return Number.isFinite(value) ? value : text;
}

async function compute(els) {
  clearErrors(els.root);
  banner("");
  if (!state.table) {
    showErrors(els.form, { problems: [{ field: "", message: "Choose a table first." }] }, { box: els.formErrors });
    return;
  }
  if (state.source === "sounding" && !state.sounding) {
    showErrors(els.soundingBox, { problems: [{ field: "file", message: "Upload a sounding first." }] });
    return;
  }
  els.compute.disabled = true;
  renderAnswer(els, "Computing…");
  try {
    state.result = await api("POST", "/api/compensations", { json: requestBody(els) });
    renderAnswer(els);
    const direct = state.result.outputs?.direct;
    if (direct?.job_id && !["succeeded", "failed", "cancelled"].includes(direct.status)) {
      // the direct solve outlasted the request: follow its job and show it when it lands
      renderAnswer(els, "The direct solve is still running…");
      const job = await followJob(direct.job_id, (j) => renderAnswer(els,
        `Direct solve: ${Math.round((j.progress ?? 0) * 100)} % ${j.message ?? ""}`)).promise;
      state.result.outputs.direct = { ...direct, status: job.status, solution: job.result, late: true };
      renderAnswer(els);
    }
  } catch (err) {
    if (!state.result || err.status) state.result = null;
    renderAnswer(els);
    const root = els.root;
    const placed = showErrors(root, err instanceof ApiError ? err : { message: err.message },
      { aliases: { sounding_id: "file" }, box: state.source === "sounding" ? null : els.formErrors });
    if (!placed && !(err.problems?.length)) banner(err.message);
  } finally {
    els.compute.disabled = false;
  }
}

// -- showing the answer ----------------------------------------------------------------------
function markOutdated(els, why = "the entries were changed after this computation") {
  if (!state.result || els.answer.querySelector("#outdated")) return;
  els.answer.classList.add("outdated");
  const text = `NOT FOR THE CURRENT ENTRIES: ${why}. Compute again.`;
  els.answer.querySelector(".answer")?.before(h("p", { class: "flag bad", id: "outdated" }, text));
  els.card.prepend(h("p", { class: "big" }, text)); // a printed card says so too
}

// The service answers in SI (m/s); speeds are shown in the operator's unit.
function inUnit(valueMS) {
  return valueMS === undefined || valueMS === null ? undefined : speedIn(valueMS, state.unit);
}

function readout(id, label, value, unit, sub) {
  return h("div", { class: `readout${value === "–" ? " pending" : ""}`, id },
    h("div", { class: "label" }, label),
    h("div", { class: "value" }, h("span", { class: "v" }, value), h("span", { class: "u" }, unit)),
    sub ? h("div", { class: "sub" }, sub) : null);
}

function renderAnswer(els, pending) {
  const r = state.result;
  const out = r?.outputs;
  const s = out?.setting;
  const weighted = out?.weighted_wind;
  const children = [
    h("h2", {}, "Launcher setting"),
    h("div", { class: "answer" },
      readout("weighted-wind", "Weighted wind", num(inUnit(weighted?.weighted_wind_speed_m_s), 1), state.unit,
        `from ${num(weighted?.weighted_wind_from_deg, 0)} deg true`),
      readout("elevation", "Elevation", num(s?.launcher_elevation_deg, 2), "deg"),
      readout("azimuth", "Azimuth (true)", num(s?.launcher_azimuth_deg, 2), "deg",
        s ? `offset ${num(s.azimuth_offset_deg, 2)} deg from the firing azimuth ${num(out.firing_azimuth_deg, 1)} deg` : "from true north")),
  ];
  if (pending) children.push(h("p", { class: "muted", id: "answer-status" }, pending));
  children.push(flagList(out));
  if (out) children.push(directComparison(out));
  if (r) {
    children.push(h("div", { class: "row", style: "margin-top:0.75rem" },
      h("button", { type: "button", id: "print-card", onclick: () => window.print() }, "Print launch card"),
      can("check_setting") ? h("button", { type: "button", id: "check-setting", onclick: () => handOverCheck(r) },
        r.sounding_id ? "Check this setting through the sounding" : "Check this setting through the weighted wind") : null,
      h("span", { class: "muted", id: "logged" }, `Logged as entry #${r.id} at ${when(r.created_at)} by ${r.created_by}.`)));
  }
  els.answer.classList.remove("outdated");
  fill(els.answer, ...children);
  renderLaunchCard(els);
  drawCharts(els);
}

// The check flies the setting through the measured sounding, or through the design profile of
// the weighted wind (which is what the table's answer was made for).
function handOverCheck(r) {
  const out = r.outputs;
  const handed = { vehicle: out.vehicle.name, elevation_deg: out.setting.launcher_elevation_deg,
    azimuth_deg: out.setting.launcher_azimuth_deg };
  if (r.sounding_id) handed.sounding_id = r.sounding_id;
  else Object.assign(handed, { units: state.unit, wind_speed: inUnit(out.weighted_wind.weighted_wind_speed_m_s),
    wind_from_deg: out.weighted_wind.weighted_wind_from_deg });
  sessionStorage.setItem("windcomp.check", JSON.stringify(handed));
  location.hash = "#/analysis";
}

// what the operator must not miss, in words
const FLAG_WORDS = {
  wind_above_table: "OUTSIDE THE TABLE",
  elevation_outside_limits: "ELEVATION OUTSIDE THE LAUNCHER LIMITS",
  azimuth_outside_limits: "AZIMUTH OUTSIDE THE LAUNCHER LIMITS",
  near_unsolved_point: "NEAR AN UNSOLVED TABLE POINT",
  stale_table: "STALE TABLE",
  direct_not_finished: "DIRECT SOLVE NOT FINISHED",
  direct_not_converged: "DIRECT SOLVE NOT CONVERGED",
};

function flagList(out) {
  const items = [];
  const flags = out?.flags ?? (state.table?.stale ? ["stale_table"] : []);
  for (const flag of flags) items.push(["bad", FLAG_WORDS[flag] ?? flag.toUpperCase().replaceAll("_", " ")]);
  const soundingWarnings = new Set(state.source === "sounding" ? state.sounding?.warnings ?? [] : []);
  for (const w of out?.warnings ?? []) {
    items.push(["warn", soundingWarnings.has(w) ? `SOUNDING: ${w}` : w]);
  }
  if (out && !items.length) items.push(["ok", "No flags: inside the table and the launcher's limits"]);
  return h("ul", { class: "flags", id: "flags" }, items.map(([kind, text]) => h("li", { class: `flag ${kind}` }, text)));
}

function directComparison(out) {
  const direct = out.direct;
  if (!direct) return h("p", { class: "muted", id: "direct" }, "No direct solve for this computation.");
  const s = out.setting;
  const solution = direct.solution;
  if (direct.status !== "succeeded" || !solution) {
    return h("p", { class: "flag warn", id: "direct" }, `Direct solve ${direct.status}${direct.error ? `: ${direct.error}` : ""}.`);
  }
  const rows = [
    ["Elevation (deg)", s.launcher_elevation_deg, solution.launcher_elevation_deg, direct.difference_elevation_deg],
    ["Azimuth (deg true)", s.launcher_azimuth_deg, solution.launcher_azimuth_deg, direct.difference_azimuth_deg],
  ];
  return h("div", { id: "direct" },
    h("h3", {}, "Table answer and direct solve against the measured wind"),
    h("table", { class: "data compare" },
      h("thead", {}, h("tr", {}, h("th", {}, ""), h("th", { class: "num" }, "table"), h("th", { class: "num" }, "direct"),
        h("th", { class: "num" }, "direct − table"))),
      h("tbody", {}, rows.map(([label, a, b, d]) => h("tr", {}, h("th", {}, label), h("td", { class: "num" }, num(a, 2)),
        h("td", { class: "num" }, num(b, 2)), h("td", { class: "num diff" }, num(d, 2)))))),
    solution.converged
      ? h("p", { class: "muted" }, `Converged in ${solution.iterations} Newton iterations (${solution.trajectories} trajectories); ` +
        `residuals at t_e ${num(solution.residual_gamma_p_deg, 3)} deg in pitch, ${num(solution.residual_azimuth_deg, 3)} deg in azimuth.` +
        (direct.late ? " (finished after the request: the difference is not part of the log entry)" : ""))
      : h("p", { class: "flag bad" }, `The direct solve did not converge after ${solution.iterations} iterations.`),
    (solution.flags ?? []).length ? h("ul", { class: "warnings" }, solution.flags.map((f) => h("li", {}, f))) : null);
}

function drawCharts(els) {
  const data = state.table?.data;
  const out = state.result?.outputs;
  if (data?.rows) {
    const curves = data.rows.map((row, i) => ({
      label: `${num(speedIn(data.speeds_m_s[i], state.unit), 0)} ${state.unit}`,
      direction_deg: row.relative_direction_deg, elevation_deg: row.elevation_deg, azimuth_deg: row.azimuth_offset_deg,
    }));
    const s = out?.setting;
    const point = s ? { direction_deg: s.relative_wind_direction_deg, elevation_deg: s.launcher_elevation_deg,
      azimuth_deg: s.azimuth_offset_deg, label: "this wind" } : null;
    compensationChart(els.fig12, curves, point, {
      title: "",
      xTitle: "wind direction relative to the firing azimuth, Λ − θw (deg)",
      y2Title: "azimuth offset (deg)",
      firingAzimuthDeg: out?.firing_azimuth_deg ?? data.nominal?.azimuth_deg ?? null,
    });
  } else {
    placeholder(els.fig12, "No table chosen.");
  }
  const layers = out?.weighted_wind?.layers;
  if (layers?.length) {
    const heightUnit = heightUnitFor(state.unit);
    const levels = state.source === "sounding" && state.result?.sounding_id === state.sounding?.id
      ? (state.sounding?.profile?.levels ?? []).filter((l) => l.speed_m_s !== null && l.altitude_m > 0
        && l.altitude_m <= 1.2 * layers[layers.length - 1].top_m) : [];
    weightingChart(els.weighting, layers.map((l) => ({
      bottom: heightIn(l.bottom_m, heightUnit), top: heightIn(l.top_m, heightUnit), speed: inUnit(l.speed_m_s), from_deg: l.from_deg,
      equivalent_speed: inUnit(l.surface_equivalent_m_s),
      contribution_east: inUnit(l.contribution_east_m_s), contribution_north: inUnit(l.contribution_north_m_s),
    })), { heightUnit, speedUnit: state.unit,
      profile: levels.length ? { altitude: levels.map((l) => heightIn(l.altitude_m, heightUnit)), speed: levels.map((l) => inUnit(l.speed_m_s)) } : null });
  } else {
    placeholder(els.weighting, "The wind-weighting chart appears after a computation.");
  }
}

function renderLaunchCard(els) {
  const r = state.result;
  if (!r) { fill(els.card); return; }
  const out = r.outputs;
  const s = out.setting;
  const weighted = out.weighted_wind;
  const t = state.table;
  const wind = r.sounding_id
    ? `sounding #${r.sounding_id}${state.sounding?.id === r.sounding_id ? ` (${state.sounding.filename}, ${state.sounding.format})` : ""}`
    : `${r.inputs.layers?.length ?? 0} layer winds typed by the operator`;
  const rows = [
    ["Vehicle", `${out.vehicle.name} version ${out.vehicle.version}${out.stale_table ? ` (STALE: newest is ${out.vehicle.latest_version})` : ""}`],
    ["Table", `#${r.table_id} (${t?.mode ?? ""} mode)`],
    ["Wind", wind],
    ["Weighted wind", `${num(inUnit(weighted.weighted_wind_speed_m_s), 1)} ${state.unit} from ${num(weighted.weighted_wind_from_deg, 0)} deg true`],
    ["Launcher elevation", `${num(s.launcher_elevation_deg, 2)} deg`],
    ["Launcher azimuth", `${num(s.launcher_azimuth_deg, 2)} deg true (firing azimuth ${num(out.firing_azimuth_deg, 1)} deg)`],
    ["Direct solve", out.direct?.solution ? `${num(out.direct.solution.launcher_elevation_deg, 2)} deg / ${num(out.direct.solution.launcher_azimuth_deg, 2)} deg` : "–"],
    ["Flags", out.flags.length ? out.flags.map((f) => FLAG_WORDS[f] ?? f).join("; ") : "none"],
    ["Operator", r.created_by],
    ["Time", when(r.created_at)],
    ["Log entry", `#${r.id}`],
  ];
  fill(els.card, h("h1", {}, "Launch card"),
    h("p", { class: "big" }, `EL ${num(s.launcher_elevation_deg, 2)} deg   AZ ${num(s.launcher_azimuth_deg, 2)} deg true`),
    h("table", {}, h("tbody", {}, rows.map(([k, v]) => h("tr", {}, h("th", {}, k), h("td", {}, v))))));
}
