// Vehicles: the list, one vehicle (any version) with its aerodynamic and mass tables plotted, and
// (engineers) a new version: edited field by field, or uploaded as a YAML / JSON file. The service
// validates; its problems are shown at the fields they name.

import { ApiError, api, get } from "../api.js";
import { lineChart } from "../charts.js";
import { clearErrors, field, fill, h, num, put, showErrors, when } from "../dom.js";
import { buildForm, readForm } from "../jsonform.js";
import { can } from "../session.js";
import { listOf } from "../units.js";

export async function render(main, rest) {
  if (rest.length) return renderVehicle(main, rest[0], rest[1] ? Number(rest[1]) : null);
  return renderList(main);
}

async function renderList(main) {
  const vehicles = listOf(await get("/api/vehicles"), "vehicles");
  put(main, h("h1", {}, "Vehicles"),
    h("section", { class: "panel" }, h("table", { class: "data", id: "vehicle-list" },
      h("thead", {}, h("tr", {}, ["Name", "Version", "Description", "Source", "Stored", "By"].map((t) => h("th", {}, t)))),
      h("tbody", {}, vehicles.map((v) => h("tr", { class: "clickable", dataset: { name: v.name },
        onclick: () => { location.hash = `#/vehicles/${encodeURIComponent(v.name)}`; } },
        h("td", {}, h("a", { href: `#/vehicles/${encodeURIComponent(v.name)}` }, v.name)),
        h("td", { class: "num" }, `${v.version} of ${v.versions}`),
        h("td", {}, v.description), h("td", {}, v.source), h("td", {}, when(v.created_at)), h("td", {}, v.created_by)))))),
    can("upload_vehicle") ? uploadPanel(null, null) : h("p", { class: "muted" }, "Storing vehicles needs the role engineer."));
}

async function renderVehicle(main, name, version) {
  const path = `/api/vehicles/${encodeURIComponent(name)}${version ? `/versions/${version}` : ""}`;
  const v = await get(path);
  const d = v.definition;
  const versionSelect = h("select", { id: "version" }, Array.from({ length: v.versions }, (_, i) => i + 1)
    .map((n) => h("option", { value: n, selected: n === v.version }, `version ${n}${n === v.latest_version ? " (newest)" : ""}`)));
  versionSelect.addEventListener("change", () => { location.hash = `#/vehicles/${encodeURIComponent(name)}/${versionSelect.value}`; });
  const charts = {
    cn: h("div", { id: "chart-cn" }), ca: h("div", { id: "chart-ca" }), xcp: h("div", { id: "chart-xcp" }),
    cmq: h("div", { id: "chart-cmq" }), mass: h("div", { id: "chart-mass" }), thrust: h("div", { id: "chart-thrust" }),
    cg: h("div", { id: "chart-cg" }), inertia: h("div", { id: "chart-inertia" }),
    shape: h("div", { id: "chart-design-shape" }),
  };
  put(main,
    h("div", { class: "row" }, h("h1", { style: "flex:1" }, h("a", { href: "#/vehicles" }, "Vehicles"), ` / ${v.name}`), versionSelect),
    h("section", { class: "panel", id: "vehicle-facts" }, facts(v)),
    h("section", { class: "panel" }, h("h2", {}, "Aerodynamic tables against Mach"), h("div", { class: "charts" },
      charts.cn, charts.ca, charts.xcp, charts.cmq)),
    h("section", { class: "panel" }, h("h2", {}, "Mass and thrust against time"), h("div", { class: "charts" },
      charts.mass, charts.thrust, charts.cg, charts.inertia)),
    h("section", { class: "panel" }, h("h2", {}, "Design wind profiles"), h("div", { class: "charts" }, charts.shape,
      h("p", {}, "The design profiles are this shape times their surface speed: ",
        d.wind_analysis.design_profile.speeds.map((v) => `${num(v, 2)} m/s`).join(", "),
        d.wind_analysis.design_profile.cut_altitude ? `; zero above ${num(d.wind_analysis.design_profile.cut_altitude, 0)} m.`
          : "; cut at h_e from the sensitivity analysis."))),
    ...(can("upload_vehicle") ? [uploadPanel(v, d)] : []));
  drawAero(charts, d.aerodynamics, d.reference_length);
  drawMass(charts, d.stages);
  const dp = d.wind_analysis.design_profile;
  lineChart(charts.shape, [{ label: "s(h)", x: dp.factor, y: dp.altitude, mode: "lines+markers" }],
    { title: "Shape of the design profiles s(h) (s = 1 at the surface)", x: "s (–)", y: "height above the launcher (m)" });
}

function facts(v) {
  const d = v.definition;
  const rows = [
    ["Description", v.description || "–"],
    ["Version", `${v.version} of ${v.versions} (stored ${when(v.created_at)} by ${v.created_by}, ${v.source})`],
    ["Content hash", h("code", {}, v.content_hash.slice(0, 16) + "…")],
    ["Body", `${num(d.body_length, 3)} m long, ${num(d.body_diameter, 3)} m diameter`],
    ["Reference", `area ${num(d.reference_area, 4)} m², length ${num(d.reference_length, 3)} m`],
    ["Stages", d.stages.map((s) => `${s.name} (ignition at ${num(s.ignition_time_s, 1)} s)`).join(", ")],
    ["Launcher", `rail ${num(d.launcher.rail_length, 2)} m, c.g. ${num(d.launcher.cg_height, 2)} m above ground, ` +
      `elevation ${d.launcher.elevation_limits_deg.join("–")} deg, azimuth ${d.launcher.azimuth_limits_deg.join("–")} deg`],
    ["Nominal launch", `elevation ${num(d.nominal.elevation_deg, 2)} deg toward azimuth ${num(d.nominal.azimuth_deg, 1)} deg`],
    ["Wind analysis", `t_e rule ${d.wind_analysis.t_e_rule}${d.wind_analysis.t_e_s ? ` (${num(d.wind_analysis.t_e_s, 1)} s)` : ""}, ` +
      `${d.wind_analysis.layers} layers, design speeds ${d.wind_analysis.design_profile.speeds.map((s) => num(s, 2)).join(", ")} m/s`],
  ];
  return h("dl", { class: "facts" }, rows.flatMap(([k, val]) => [h("dt", {}, k), h("dd", {}, val)]));
}

function pickIncidences(incidence) {
  // at most 7 curves: the small incidences matter most, and a few large ones show the trend
  if (incidence.length <= 7) return incidence.map((_, i) => i);
  const chosen = new Set([0, 1, 2, 3]);
  const step = Math.max(1, Math.floor((incidence.length - 4) / 3));
  for (let i = 4; i < incidence.length && chosen.size < 7; i += step) chosen.add(i);
  chosen.add(incidence.length - 1);
  return [...chosen].sort((a, b) => a - b);
}

function drawAero(charts, aero) {
  const pick = pickIncidences(aero.incidence_deg);
  const perIncidence = (table) => pick.map((j) => ({
    label: `η ${aero.incidence_deg[j]} deg`, x: aero.mach, y: table.map((row) => row[j]), mode: "lines+markers" }));
  lineChart(charts.cn, perIncidence(aero.normal_force), { title: "Normal force coefficient C_N", x: "Mach", y: "C_N (–)" });
  lineChart(charts.ca, perIncidence(aero.axial_force), { title: "Axial force coefficient C_A", x: "Mach", y: "C_A (–)" });
  lineChart(charts.xcp, perIncidence(aero.center_of_pressure), { title: "Centre of pressure", x: "Mach", y: "x_cp from the nose (m)" });
  const damping = [{ label: "C_mq", x: aero.mach, y: aero.pitch_damping, mode: "lines+markers" }];
  if (aero.pitch_damping_etadot) damping.push({ label: "C_m_etadot", x: aero.mach, y: aero.pitch_damping_etadot, mode: "lines+markers" });
  lineChart(charts.cmq, damping, { title: "Pitch damping derivatives", x: "Mach", y: "per rad (–)" });
}

function drawMass(charts, stages) {
  // each stage's table runs from its own ignition: shift to time after launch for the plot
  const series = (key) => stages.filter((s) => s[key]).map((s) => ({
    label: s.name, x: s.time_s.map((t) => t + s.ignition_time_s), y: s[key], mode: "lines+markers" }));
  lineChart(charts.mass, series("mass"), { title: "Mass", x: "time after launch (s)", y: "mass (kg)" });
  lineChart(charts.thrust, series("thrust"), { title: "Thrust", x: "time after launch (s)", y: "thrust (N)" });
  lineChart(charts.cg, series("cg_from_nose"), { title: "Centre of gravity", x: "time after launch (s)", y: "c.g. from the nose (m)" });
  const inertia = [
    ...series("pitch_inertia").map((s) => ({ ...s, label: `${s.label} pitch` })),
    ...series("roll_inertia").map((s) => ({ ...s, label: `${s.label} roll`, dash: "dot" })),
  ];
  lineChart(charts.inertia, inertia, { title: "Moments of inertia", x: "time after launch (s)", y: "inertia (kg m²)" });
}

// -- storing a new version ------------------------------------------------------------------
function uploadPanel(current, definition) {
  const status = h("div", { id: "upload-status", "aria-live": "polite" });
  const errors = h("div", { class: "form-errors", hidden: true, id: "vehicle-errors" });
  const file = h("input", { type: "file", id: "vehicle-file", accept: ".yaml,.yml,.json" });
  const formBox = h("div", { id: "vehicle-form-box" });
  // a YAML file's problems are listed by field under the file (the form below shows another
  // document); a JSON file is put into the form first, so its problems land at their fields
  const fileBox = h("div", { id: "vehicle-file-box" },
    h("div", { class: "row" }, field("Vehicle file", file, { name: "body", hint: "YAML or JSON" }),
      h("button", { type: "button", id: "upload-file", onclick: () => sendFile() }, "Upload file")),
    errors);
  let form = null;
  const panel = h("section", { class: "panel", id: "upload-panel" },
    h("h2", {}, current ? `New version of ${current.name}` : "Store a vehicle"),
    h("p", {}, current
      ? "Edit the fields (SI units, as stored) and store: the service keeps every version; tables built for an older version are flagged stale."
      : "Upload a vehicle file (YAML or JSON, units SI or US, as in vehicles/*.yaml)."),
    fileBox, status, formBox);
  if (definition) {
    form = buildForm(definition);
    fill(formBox, form, h("p", {}, h("button", { type: "button", class: "primary", id: "store-version",
      onclick: () => {
        const document = readForm(form);
        send(JSON.stringify(document), "application/json", document.name, panel);
      } }, "Store as new version")));
  }

  async function sendFile() {
    clearErrors(panel);
    if (!file.files.length) {
      showErrors(panel, { problems: [{ field: "body", message: "Choose a vehicle file." }] });
      return;
    }
    const text = await file.files[0].text();
    const isJson = /\.json$/i.test(file.files[0].name) || text.trim().startsWith("{");
    let document = null;
    if (isJson) {
      try {
        document = JSON.parse(text);
        form = buildForm(document);
        fill(formBox, form, h("p", {}, h("button", { type: "button", class: "primary", id: "store-version",
          onclick: () => { const d = readForm(form); send(JSON.stringify(d), "application/json", d.name, panel); } },
        "Store as new version")));
      } catch { /* not parseable here: the service says why */ }
    }
    await send(text, isJson ? "application/json" : "application/yaml", document?.name ?? null,
      document ? panel : fileBox);
  }

  async function send(body, type, name, errorRoot) {
    clearErrors(panel);
    fill(status);
    // an edit says which version it was made on (the service answers 409 if the vehicle moved
    // on meanwhile); a renamed copy is a new vehicle
    // (a YAML file's name is not read here: it goes without)
    let query = "";
    if (current && name) query = `?base_version=${name === current.name ? current.latest_version : 0}`;
    try {
      const stored = await api("POST", `/api/vehicles${query}`, { raw: body, type });
      fill(status, h("p", { class: "flag ok", id: "stored" },
        `Stored ${stored.name} version ${stored.version}.`, " ",
        h("a", { href: `#/vehicles/${encodeURIComponent(stored.name)}/${stored.version}` }, "view it")));
    } catch (err) {
      if (!(err instanceof ApiError)) throw err;
      const placed = showErrors(errorRoot, err, { box: errors });
      fill(status, h("p", { class: "flag bad", id: "not-stored" },
        `Not stored: ${err.problems.length || 1} problem(s)${placed ? ", marked at their fields" : ""}. Nothing was changed.`));
    }
  }
  return panel;
}
