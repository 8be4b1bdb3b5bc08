// spinedose dashboard: a hash router over four views (sign in, new assessment, list, result).
// ES modules, no build step, nothing fetched from outside this server.

import { apiKey } from "./api.js";
import { $ } from "./dom.js";
import { setupList } from "./list.js";
import { setupNewAssessment } from "./new-assessment.js";
import { leaveResult, showResult } from "./result.js";
import { setupSignIn, signInMessage } from "./signin.js";

const VIEWS = ["signin", "new", "list", "result"];

function showView(name) {
  for (const view of VIEWS) $(`#view-${view}`).hidden = view !== name;
  $("#account").hidden = name === "signin";
  document.body.dataset.view = name;
  // Move focus to the view's heading so keyboard and screen-reader users land on the new content.
  const heading = $(`#view-${name} h1`);
  heading.setAttribute("tabindex", "-1");
  heading.focus({ preventScroll: true });
  window.scrollTo(0, 0);
}

function unauthorized() {
  apiKey.clear();
  signInMessage("Your API key is no longer accepted. Sign in again.");
  route();
}

const list = setupList({ onUnauthorized: unauthorized });

function route() {
  const path = location.hash.replace(/^#/, "") || "/";
  if (!apiKey.get()) {
    leaveResult();
    showView("signin");
    document.title = "Sign in — spinedose";
    return;
  }
  const result = path.match(/^\/assessments\/([^/]+)$/);
  if (result) {
    showView("result");
    document.title = "Assessment — spinedose";
    showResult(decodeURIComponent(result[1]), { onUnauthorized: unauthorized });
    return;
  }
  leaveResult();
  if (path === "/assessments") {
    showView("list");
    document.title = "Recent assessments — spinedose";
    list.show();
    return;
  }
  showView("new");
  document.title = "New assessment — spinedose";
}

setupSignIn(() => {
  signInMessage("");
  route();
});
setupNewAssessment({
  onDone: (id) => {
    location.hash = `#/assessments/${encodeURIComponent(id)}`;
  },
  onUnauthorized: unauthorized,
});
$("#sign-out").addEventListener("click", () => {
  apiKey.clear();
  signInMessage("");
  location.hash = "#/";
  route();
});
window.addEventListener("hashchange", route);
route();
