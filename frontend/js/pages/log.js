// The launch log: every computation of a weighted wind and a setting, newest first, searchable.
// The search goes to the service (q=...); the page shows what it returns.

import { get } from "../api.js";
import { field, h, num, put, when } from "../dom.js";
import { listOf } from "../units.js";

export async function render(main) {
  const search = h("input", { type: "search", id: "log-search", size: 40,
    placeholder: "operator, vehicle, table, sounding, flag…" });
  const count = h("span", { class: "muted", id: "log-count" });
  const body = h("tbody", {});
  const table = h("table", { class: "data", id: "log-table" },
    h("thead", {}, h("tr", {}, ["#", "Time (UTC)", "Operator", "Vehicle", "Table", "Wind source", "Weighted wind",
      "Elevation (deg)", "Azimuth (deg true)", "Direct − table (deg)", "Flags"].map((t) => h("th", {}, t)))),
    body);
  put(main, h("h1", {}, "Launch log"),
    h("section", { class: "panel" },
      h("form", { class: "row", id: "log-form", onsubmit: (e) => { e.preventDefault(); load(); } },
        field("Search", search, { name: "q", hint: "matches any text of an entry" }),
        h("button", { type: "submit", class: "primary" }, "Search"), count),
      h("div", { style: "overflow-x:auto; margin-top:0.75rem" }, table)));

  let timer = null;
  search.addEventListener("input", () => { clearTimeout(timer); timer = setTimeout(load, 250); });

  async function load() {
    const q = search.value.trim();
    const entries = listOf(await get("/api/compensations", { q, limit: 200 }), "compensations");
    body.replaceChildren(...entries.map(row));
    count.textContent = `${entries.length} entr${entries.length === 1 ? "y" : "ies"}${q ? ` matching “${q}”` : ""}`;
    main.dataset.loaded = String(Date.now());
  }
  await load();
  return () => clearTimeout(timer);
}

function speedText(out) {
  // the outputs carry their unit in the key: weighted_wind_speed_ft_s, _m_s or _kt
  const key = Object.keys(out ?? {}).find((k) => k.startsWith("weighted_wind_speed_"));
  if (!key) return "–";
  const unit = key.slice("weighted_wind_speed_".length).replace("_", "/");
  return `${num(out[key], 1)} ${unit} from ${num(out.weighted_wind_from_deg, 0)} deg`;
}

function row(entry) {
  const out = entry.outputs ?? entry;
  const inp = entry.inputs ?? {};
  const weighted = out.weighted_wind ?? out;
  const s = out.table_setting ?? out.setting ?? out;
  const direct = out.direct ?? out.direct_solve;
  const diff = out.difference ?? direct?.difference;
  const flags = [...(s.flags ?? []), ...(weighted.flags ?? [])];
  return h("tr", { dataset: { id: entry.id } },
    h("td", { class: "num" }, String(entry.id)),
    h("td", {}, when(entry.created_at)),
    h("td", {}, entry.created_by ?? "–"),
    h("td", {}, entry.vehicle ?? inp.vehicle ?? "–", entry.vehicle_version ?? inp.vehicle_version ? ` v${entry.vehicle_version ?? inp.vehicle_version}` : ""),
    h("td", {}, entry.table_id ? `#${entry.table_id}` : "–"),
    h("td", {}, entry.sounding_id ? `sounding #${entry.sounding_id}` : inp.layers ? `${inp.layers.length} layer winds` : "–"),
    h("td", { class: "num" }, speedText(weighted)),
    h("td", { class: "num" }, num(s.launcher_elevation_deg, 2)),
    h("td", { class: "num" }, num(s.launcher_azimuth_deg, 2)),
    h("td", { class: "num" }, diff ? `${num(diff.elevation_deg ?? diff.launcher_elevation_deg, 2)} / ${num(diff.azimuth_deg ?? diff.launcher_azimuth_deg, 2)}` : "–"),
    h("td", {}, flags.length ? flags.map((f) => h("span", { class: "tag warn" }, String(f).replaceAll("_", " "))) : "none"));
}
