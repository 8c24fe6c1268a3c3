// Countdown: the operator's screen. Choose the vehicle and the table, type the layer winds (or
// upload a sounding), compute: the service weighs the wind, reads the table, optionally solves
// directly against the measured wind, and logs the computation. This page shows its answer.

import { ApiError, api, get } from "../api.js";
import { compensationChart, purge, weightingChart } from "../charts.js";
import { banner, clearErrors, field, h, num, pick, put, showErrors, when } from "../dom.js";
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
  els.weighting = h("div", { id: "chart-weighting", class: "chart tall" });
  els.card = h("section", { class: "launch-card", id: "launch-card" });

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

  put(main,
    h("div", { class: "row", style: "justify-content:space-between" }, h("h1", {}, "Countdown")),
    h("section", { class: "panel", id: "setup" }, h("div", { class: "row" },
      field("Vehicle", els.vehicle, { name: "vehicle" }),
      field("Compensation table", els.table, { name: "table_id" }),
      h("div", { class: "field" }, h("label", {}, "Speed units"), els.units)), els.tableInfo),
    h("div", { class: "cols" }, els.form, h("div", {}, els.answer,
      h("section", { class: "panel" }, els.fig12))),
    h("section", { class: "panel" }, els.weighting),
    els.card);

  els.vehicle.addEventListener("change", () => loadTables(els));
  els.table.addEventListener("change", () => loadTable(els));
  renderAnswer(els);
  renderSoundingBox(els);

  state.vehicles = listOf(await get("/api/vehicles"), "vehicles");
  els.vehicle.replaceChildren(...state.vehicles.map((v) => h("option", { value: v.name },
    `${v.name} (v${pick(v, "version", "latest_version") ?? "?"})`)));
  if (!state.vehicles.length) {
    els.tableInfo.textContent = "No vehicles stored yet.";
    return () => {};
  }
  await loadTables(els);

  function setUnit(unit) {
    state.unit = unit;
    els.units.querySelectorAll("button").forEach((b) => b.setAttribute("aria-pressed", String(b.dataset.unit === unit)));
    state.grid?.setSpeedUnit(unit);
    renderGrid(els, { keepValues: true });
    if (state.result) renderAnswer(els);
  }

  function setSource(source) {
    state.source = source;
    els.source.querySelectorAll("button").forEach((b) => b.setAttribute("aria-pressed", String(b.dataset.source === source)));
    els.gridBox.hidden = source !== "layers";
    els.soundingBox.hidden = source !== "sounding";
    clearErrors(els.form);
  }
  return () => {};
}

async function loadTables(els) {
  const vehicle = els.vehicle.value;
  try {
    state.tables = listOf(await get("/api/tables", { vehicle }), "tables");
  } catch (err) {
    state.tables = [];
    els.tableInfo.replaceChildren(h("span", { class: "tag bad" }, "Tables unavailable"), ` ${err.message}`);
    return;
  }
  els.table.replaceChildren(...state.tables.map((t) => h("option", { value: t.id },
    `#${t.id} ${t.mode} · v${pick(t, "vehicle_version", "version") ?? "?"}${t.stale ? " · STALE" : ""} · ${when(t.created_at)}`)));
  if (!state.tables.length) {
    els.table.append(h("option", { value: "" }, "no table for this vehicle"));
    state.table = null;
    els.tableInfo.replaceChildren(h("span", { class: "tag warn" }, "No table"),
      " Build one on the Analysis page (engineer).");
    renderGrid(els);
    return;
  }
  await loadTable(els);
}

async function loadTable(els) {
  const id = els.table.value;
  if (!id) return;
  state.table = await get(`/api/tables/${encodeURIComponent(id)}`);
  state.result = null;
  const t = state.table;
  const data = t.data ?? t.table ?? {};
  const nominal = data.nominal ?? {};
  els.tableInfo.replaceChildren(
    t.stale ? h("span", { class: "tag bad", id: "stale-tag" }, "STALE TABLE") : h("span", { class: "tag" }, "current"),
    ` ${data.mode ?? t.mode} mode, built for ${pick(t, "vehicle") ?? ""} version ${pick(t, "vehicle_version", "version") ?? "?"};`,
    ` nominal elevation ${num(nominal.elevation_deg, 1)} deg, firing azimuth ${num(nominal.azimuth_deg, 1)} deg,`,
    ` t_e ${num(nominal.t_e_s, 1)} s.`,
    t.stale ? h("strong", {}, " The vehicle has a newer version than this table was built for.") : null);
  renderGrid(els);
  renderAnswer(els);
}

function tableLayers() {
  const data = state.table?.data ?? state.table?.table ?? {};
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
    els.gridBox.replaceChildren(h("p", { class: "muted" }, "The table defines no wind layers."));
    return;
  }
  state.grid = new LayerGrid(layers, { speedUnit: state.unit, heightUnit });
  els.gridBox.replaceChildren(state.grid.element);
  if (before) state.grid.fill(before.map((v) => [v.speed, v.from]));
}

function renderSoundingBox(els) {
  if (!can("upload_sounding")) {
    els.soundingBox.replaceChildren(h("p", { class: "muted" }, "Your role may not upload soundings."));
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
      info.replaceChildren();
      showErrors(els.soundingBox, err);
    } finally {
      upload.disabled = false;
    }
  });
  els.soundingBox.replaceChildren(
    h("div", { class: "row" },
      field("Sounding file", file, { name: "file", hint: "Wyoming text or CSV, IGRA2, SHARPpy, generic CSV" }),
      field("Launcher elevation", elevation, { name: "launcher_elevation_m", unit: "m above MSL",
        hint: "blank: the station's elevation (with a warning)" }),
      field("Format", format, { name: "format" }),
      field("Release time", time, { name: "time", hint: "for files holding several soundings" }),
      upload),
    h("div", { class: "form-errors", hidden: true }),
    info);
}

function renderSoundingInfo(info) {
  const s = state.sounding;
  const p = s.profile ?? {};
  const warnings = s.warnings ?? [];
  info.replaceChildren(
    h("p", { id: "sounding-summary" }, h("strong", {}, `Sounding #${s.id}`),
      ` ${s.filename} · ${s.format} · ${p.station ?? "station not stated"} ${p.time ?? ""}`,
      ` · ${p.wind_level_count ?? "?"} wind levels of ${p.level_count ?? "?"}`,
      p.top_m !== undefined && p.top_m !== null ? ` · top ${num(p.top_m, 0)} m above the launcher` : "",
      p.launcher_elevation_m !== undefined && p.launcher_elevation_m !== null
        ? ` · launcher at ${num(p.launcher_elevation_m, 0)} m above MSL` : ""),
    warnings.length
      ? h("ul", { class: "warnings", id: "sounding-warnings" }, warnings.map((w) => h("li", {}, warningText(w))))
      : h("p", { class: "muted" }, "No warnings."));
}

function warningText(w) {
  if (typeof w === "string") return w;
  return `${w.line ? `line ${w.line}: ` : ""}${w.message ?? JSON.stringify(w)}`;
}

// -- computing -----------------------------------------------------------------------------
function requestBody(els) {
  const body = { table_id: Number(state.table?.id), units: state.unit, direct: els.direct.checked };
  if (session.name) body.operator = session.name;
  if (state.source === "sounding") {
    body.sounding_id = state.sounding?.id ?? null;
    return body;
  }
  // values go as typed: what is not a number is refused by the service, by field
  body.layers = state.grid.values().map((v, i) => ({ layer: i + 1, speed: asNumber(v.speed), from_deg: asNumber(v.from) }));
  return body;
}

function asNumber(text) {
  if (text === "") return null;
  const value = Number(text.replace(",", "."));
  return Number.isFinite(value) ? value : text;
}

async function compute(els) {
  clearErrors(els.form);
  clearErrors(els.soundingBox);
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
  els.answer.classList.add("busy");
  renderAnswer(els, "Computing…");
  try {
    let result = await api("POST", "/api/compensations", { json: requestBody(els) });
    if (result?.job_id && !result.launcher_elevation_deg && !result.table_setting) {
      const job = await followJob(result.job_id, (j) => renderAnswer(els, `Direct solve: ${Math.round((j.progress ?? 0) * 100)} % ${j.message ?? ""}`)).promise;
      result = job.result;
    }
    state.result = result;
    renderAnswer(els);
  } catch (err) {
    state.result = null;
    renderAnswer(els);
    const root = state.source === "sounding" ? els.soundingBox : els.form;
    const placed = showErrors(root, err instanceof ApiError ? err : { message: err.message },
      { aliases: { sounding_id: "file" }, box: state.source === "sounding" ? null : els.formErrors });
    if (!placed && !(err.problems?.length)) banner(err.message);
  } finally {
    els.compute.disabled = false;
    els.answer.classList.remove("busy");
  }
}

// -- showing the answer ----------------------------------------------------------------------
function speedKey(obj, stem) {
  return pick(obj, `${stem}_${suffix(state.unit)}`);
}

function setting(result) {
  return result?.table_setting ?? result?.setting ?? result;
}

function readout(id, label, value, unit, sub) {
  return h("div", { class: `readout${value === "–" ? " pending" : ""}`, id },
    h("div", { class: "label" }, label),
    h("div", { class: "value" }, h("span", { class: "v" }, value), h("span", { class: "u" }, unit)),
    sub ? h("div", { class: "sub" }, sub) : null);
}

function renderAnswer(els, pending) {
  const r = state.result;
  const s = setting(r);
  const weighted = r?.weighted_wind ?? r;
  const speed = weighted ? speedKey(weighted, "weighted_wind_speed") : undefined;
  const children = [
    h("h2", {}, "Launcher setting"),
    h("div", { class: "answer" },
      readout("weighted-wind", "Weighted wind", num(speed, 1), state.unit,
        weighted?.weighted_wind_from_deg !== undefined ? `from ${num(weighted.weighted_wind_from_deg, 0)} deg true` : "from – deg"),
      readout("elevation", "Elevation", num(s?.launcher_elevation_deg, 2), "deg"),
      readout("azimuth", "Azimuth", num(s?.launcher_azimuth_deg, 2), "deg true",
        s?.azimuth_offset_deg !== undefined ? `offset ${num(s.azimuth_offset_deg, 2)} deg from the firing azimuth` : null)),
  ];
  if (pending) children.push(h("p", { class: "muted", id: "answer-status" }, pending));
  children.push(flagList(r));
  if (r) children.push(directComparison(r));
  if (r) {
    children.push(h("div", { class: "row", style: "margin-top:0.75rem" },
      h("button", { type: "button", id: "print-card", onclick: () => window.print() }, "Print launch card"),
      pick(r, "id", "compensation_id") !== undefined
        ? h("span", { class: "muted", id: "logged" }, `Logged as entry #${pick(r, "id", "compensation_id")} at ${when(pick(r, "created_at"))}.`)
        : null));
  }
  els.answer.replaceChildren(...children);
  renderLaunchCard(els);
  drawCharts(els);
}

function flagList(r) {
  const items = [];
  if (state.table?.stale) items.push(["bad", "STALE TABLE: the vehicle has a newer version"]);
  const s = setting(r);
  const flags = s?.flags ?? [];
  const messages = s?.flag_messages ?? [];
  flags.forEach((flag, i) => {
    const text = messages[i] || flag.replaceAll("_", " ");
    items.push(["bad", `${flag === "wind_above_table" ? "OUTSIDE THE TABLE" : flag.includes("limits") ? "OUTSIDE LAUNCHER LIMITS" : flag.toUpperCase().replaceAll("_", " ")}: ${text}`]);
  });
  for (const flag of [...(r?.weighted_wind?.flags ?? (r?.weighted_wind ? [] : r?.weighting_flags ?? [])), ...(r?.flags_extra ?? [])]) {
    items.push(["warn", typeof flag === "string" ? flag : flag.message]);
  }
  for (const w of r?.sounding_warnings ?? (state.source === "sounding" ? state.sounding?.warnings ?? [] : [])) {
    items.push(["warn", `SOUNDING: ${warningText(w)}`]);
  }
  if (r && !items.length) items.push(["ok", "No flags: inside the table and the launcher's limits"]);
  return h("ul", { class: "flags", id: "flags" }, items.map(([kind, text]) => h("li", { class: `flag ${kind}` }, text)));
}

function directComparison(r) {
  const direct = r.direct ?? r.direct_solve;
  if (!direct) return h("p", { class: "muted", id: "direct" }, "No direct solve for this computation.");
  const s = setting(r);
  const diff = r.difference ?? direct.difference ?? {};
  const rows = [
    ["Elevation (deg)", s.launcher_elevation_deg, direct.launcher_elevation_deg, pick(diff, "elevation_deg", "launcher_elevation_deg")],
    ["Azimuth (deg true)", s.launcher_azimuth_deg, direct.launcher_azimuth_deg, pick(diff, "azimuth_deg", "launcher_azimuth_deg")],
  ];
  return h("div", { id: "direct" },
    h("h3", {}, "Table answer and direct solve against the measured wind"),
    h("table", { class: "data compare" },
      h("thead", {}, h("tr", {}, h("th", {}, ""), h("th", { class: "num" }, "table"), h("th", { class: "num" }, "direct"),
        h("th", { class: "num" }, "direct − table"))),
      h("tbody", {}, rows.map(([label, a, b, d]) => h("tr", {}, h("th", {}, label), h("td", { class: "num" }, num(a, 2)),
        h("td", { class: "num" }, num(b, 2)), h("td", { class: "num diff" }, num(d, 2)))))),
    direct.converged === false || direct.status && direct.status !== "ok"
      ? h("p", { class: "flag bad" }, `Direct solve did not converge: ${direct.message ?? direct.status}`)
      : h("p", { class: "muted" }, `${direct.iterations !== undefined ? `${direct.iterations} Newton iterations; ` : ""}` +
        `${direct.residual_gamma_p_deg !== undefined ? `residuals ${num(direct.residual_gamma_p_deg, 3)} deg in pitch, ${num(direct.residual_azimuth_deg, 3)} deg in azimuth` : ""}`));
}

function drawCharts(els) {
  const data = state.table?.data ?? state.table?.table;
  if (data?.rows) {
    const curves = data.rows.map((row, i) => ({
      label: `${num(speedIn(data.speeds_m_s[i], state.unit), 0)} ${state.unit}`,
      direction_deg: row.relative_direction_deg, elevation_deg: row.elevation_deg, azimuth_deg: row.azimuth_offset_deg,
    }));
    const s = setting(state.result);
    const point = s?.relative_wind_direction_deg !== undefined
      ? { direction_deg: s.relative_wind_direction_deg, elevation_deg: s.launcher_elevation_deg,
        azimuth_deg: s.azimuth_offset_deg, label: "this wind" }
      : null;
    compensationChart(els.fig12, curves, point, {
      title: "Compensation table (Figure 12): setting against the wind direction relative to the firing azimuth",
      xTitle: "wind direction relative to the firing azimuth, Λ − θw (deg)",
      y2Title: "azimuth offset α − Λ (deg)",
    });
  }
  const layers = state.result?.weighted_wind?.layers ?? state.result?.layers;
  if (layers?.length) {
    const heightUnit = heightUnitFor(state.unit);
    weightingChart(els.weighting, layers.map((l) => ({
      bottom: l[`bottom_${heightUnit}`], top: l[`top_${heightUnit}`], speed: speedKey(l, "speed"), from_deg: l.from_deg,
      equivalent_speed: speedKey(l, "surface_equivalent"),
      contribution_east: speedKey(l, "contribution_east"), contribution_north: speedKey(l, "contribution_north"),
    })), { heightUnit, speedUnit: state.unit });
  } else {
    purge(els.weighting);
    els.weighting.replaceChildren(h("p", { class: "muted" }, "The wind-weighting chart appears after a computation."));
  }
}

function renderLaunchCard(els) {
  const r = state.result;
  if (!r) { els.card.replaceChildren(); return; }
  const s = setting(r);
  const weighted = r.weighted_wind ?? r;
  const t = state.table;
  const rows = [
    ["Vehicle", `${pick(t, "vehicle") ?? els.vehicle.value} version ${pick(t, "vehicle_version", "version") ?? "?"}`],
    ["Table", `#${t.id} (${t.mode ?? t.data?.mode} mode)${t.stale ? " STALE" : ""}`],
    ["Wind", state.source === "sounding" ? `sounding #${state.sounding?.id} ${state.sounding?.filename ?? ""}` : "layer winds typed by the operator"],
    ["Weighted wind", `${num(speedKey(weighted, "weighted_wind_speed"), 1)} ${state.unit} from ${num(weighted.weighted_wind_from_deg, 0)} deg true`],
    ["Launcher elevation", `${num(s.launcher_elevation_deg, 2)} deg`],
    ["Launcher azimuth", `${num(s.launcher_azimuth_deg, 2)} deg true`],
    ["Flags", (s.flag_messages?.length ? s.flag_messages.join("; ") : "none") + (t.stale ? "; stale table" : "")],
    ["Operator", pick(r, "created_by", "operator") ?? session.name],
    ["Time", when(pick(r, "created_at")) !== "–" ? when(pick(r, "created_at")) : when(new Date().toISOString())],
    ["Log entry", pick(r, "id", "compensation_id") !== undefined ? `#${pick(r, "id", "compensation_id")}` : "–"],
  ];
  els.card.replaceChildren(h("h1", {}, "Launch card"),
    h("p", { class: "big" }, `EL ${num(s.launcher_elevation_deg, 2)} deg   AZ ${num(s.launcher_azimuth_deg, 2)} deg`),
    h("table", {}, h("tbody", {}, rows.map(([k, v]) => h("tr", {}, h("th", {}, k), h("td", {}, v))))));
}
