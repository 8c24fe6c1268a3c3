// Sign-in with a bearer token. The token is kept for this browser tab only (sessionStorage).

import { ApiError } from "../api.js";
import { clearErrors, field, h, showErrors } from "../dom.js";
import { session, signIn } from "../session.js";

export function render(main) {
  const token = h("input", { type: "password", id: "token", autocomplete: "off", size: 48 });
  const errors = h("div", { class: "form-errors", hidden: true });
  const form = h("form", { class: "panel signin", id: "signin-form" },
    h("h1", {}, "Sign in"),
    h("p", {}, "Paste the access token you were given. Your role decides what the console offers."),
    field("Token", token, { name: "token" }),
    errors,
    h("p", {}, h("button", { type: "submit", class: "primary big" }, "Sign in")),
    session.signedIn ? h("p", { class: "muted" }, `Signed in as ${session.name} (${session.role}).`) : null);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    clearErrors(form);
    const value = token.value.trim();
    if (!value) {
      showErrors(form, { problems: [{ field: "token", message: "Enter a token." }] });
      return;
    }
    try {
      await signIn(value);
      if (location.hash === "#/countdown") window.dispatchEvent(new Event("hashchange"));
      else location.hash = "#/countdown";
    } catch (err) {
      const message = err instanceof ApiError && err.status === 401
        ? "This token is not valid (unknown or revoked)."
        : err.message;
      showErrors(form, { problems: [{ field: "token", message }] });
    }
  });
  main.append(form);
  token.focus();
}
