// Sign in: check the key against the API before keeping it in sessionStorage.

import { apiKey, checkKey } from "./api.js";
import { $ } from "./dom.js";

export function setupSignIn(onSignedIn) {
  const form = $("#signin-form");
  const input = $("#api-key");
  const error = $("#signin-error");
  const button = form.querySelector("button[type=submit]");

  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const key = input.value.trim();
    error.textContent = "";
    input.removeAttribute("aria-invalid");
    if (!key) {
      error.textContent = "Enter an API key.";
      input.setAttribute("aria-invalid", "true");
      input.focus();
      return;
    }
    button.disabled = true;
    button.textContent = "Checking…";
    try {
      await checkKey(key);
      apiKey.set(key);
      input.value = "";
      onSignedIn();
    } catch (err) {
      error.textContent = err.status === 401
        ? "That API key was not accepted. Check that you copied all of it, and that it has not been revoked."
        : `Could not check the key: ${err.problem?.title || err.message}.`;
      input.setAttribute("aria-invalid", "true");
      input.focus();
    } finally {
      button.disabled = false;
      button.textContent = "Sign in";
    }
  });
}

/** Shows why the reader has to sign in again (e.g. a key revoked mid-session). */
export function signInMessage(text) {
  $("#signin-error").textContent = text || "";
}
