// Tokens (admins): who may use the service and in which role. A new token is shown once.

import { ApiError, api, get } from "../api.js";
import { clearErrors, field, fill, h, put, showErrors, when } from "../dom.js";
import { can, session } from "../session.js";

const ROLES = ["viewer", "operator", "engineer", "admin"];

export async function render(main) {
  if (!can("manage_tokens")) {
    put(main, h("h1", {}, "Tokens"), h("p", { class: "muted" }, `Managing tokens needs the role admin (you are ${session.role}).`));
    return;
  }
  const list = h("section", { class: "panel", id: "token-list" });
  const name = h("input", { type: "text", id: "token-name", size: 24 });
  const role = h("select", { id: "token-role" }, ROLES.map((r) => h("option", { value: r }, r)));
  const created = h("div", { id: "token-created", "aria-live": "polite" });
  const form = h("form", { class: "panel", id: "token-form", novalidate: true },
    h("h2", {}, "New token"),
    h("div", { class: "row" }, field("Name", name, { name: "name", hint: "who uses it; shown in the launch log" }),
      field("Role", role, { name: "role" }), h("button", { type: "submit", class: "primary" }, "Create token")),
    h("div", { class: "form-errors", hidden: true }), created);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    clearErrors(form);
    fill(created);
    try {
      const answer = await api("POST", "/api/tokens", { json: { name: name.value.trim(), role: role.value } });
      fill(created, h("p", { class: "flag ok" }, `Token for ${answer.name} (${answer.role}); it is shown only now:`),
        h("p", {}, h("code", { id: "new-token", class: "mono" }, answer.token)));
      await load();
    } catch (err) {
      if (!(err instanceof ApiError)) throw err;
      showErrors(form, err);
    }
  });
  put(main, h("h1", {}, "Tokens"), form, list);

  async function load() {
    const tokens = await get("/api/tokens");
    fill(list, h("h2", {}, "Tokens"), h("table", { class: "data" },
      h("thead", {}, h("tr", {}, ["Name", "Role", "Created", "Revoked", ""].map((x) => h("th", {}, x)))),
      h("tbody", {}, tokens.map((t) => h("tr", { dataset: { name: t.name } },
        h("td", {}, t.name), h("td", {}, t.role), h("td", {}, when(t.created_at)),
        h("td", {}, t.revoked_at ? when(t.revoked_at) : "–"),
        h("td", {}, t.revoked_at || t.name === session.name ? null : h("button", { type: "button", class: "revoke",
          onclick: async () => {
            if (!window.confirm(`Revoke the token of ${t.name}? It stops working at once.`)) return;
            await api("DELETE", `/api/tokens/${t.id}`);
            await load();
          } }, "Revoke")))))));
  }
  await load();
}
