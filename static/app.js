// spinedose dashboard: a hash router over six views (sign in, new assessment, list, result, fleet, operator).
// ES modules, no build step, nothing fetched from outside this server.

import { apiKey } from "./api.js";
import { setupWhatIf } from "./channels.js";
import { $ } from "./dom.js";
import { setupFleet } from "./fleet.js";
import { setupList } from "./list.js";
import { loadOperatorChoices, setupNewAssessment } from "./new-assessment.js";
import { leaveOperator, showOperator } from "./operator.js";
import { leaveRecording, setupRecordings, showRecording } from "./recordings.js";
import { leaveResult, showResult } from "./result.js";
import { setupSignIn, signInMessage } from "./signin.js";

const VIEWS = ["signin", "new", "list", "result", "fleet", "operator", "recordings", "recording"];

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

function openAssessment(id) {
  location.hash = `#/assessments/${encodeURIComponent(id)}`;
}

const list = setupList({ onUnauthorized: unauthorized });
const recordings = setupRecordings({ onUnauthorized: unauthorized });
const fleet = setupFleet({
  onUnauthorized: unauthorized,
  onCreated: (operator) => {
    location.hash = `#/operators/${encodeURIComponent(operator.id)}`;
  },
});

function route() {
  const path = location.hash.replace(/^#/, "") || "/";
  if (!apiKey.get()) {
    leaveResult();
    leaveOperator();
    leaveRecording();
    showView("signin");
    document.title = "Sign in — spinedose";
    return;
  }
  const recording = path.match(/^\/recordings\/([^/]+)$/);
  if (recording) {
    leaveResult();
    leaveOperator();
    showView("recording");
    document.title = "Recording — spinedose";
    showRecording(decodeURIComponent(recording[1]), {
      onUnauthorized: unauthorized,
      onAssessment: openAssessment,
      onDeleted: (rec) => {
        recordings.notice(`The recording ${rec.file_name ? `“${rec.file_name}” ` : ""}was deleted.`);
        location.hash = "#/recordings";
      },
    });
    return;
  }
  leaveRecording();
  const recordingsPath = path.match(/^\/recordings(?:\?(.*))?$/);
  if (recordingsPath) {
    leaveResult();
    leaveOperator();
    showView("recordings");
    document.title = "Recordings — spinedose";
    const query = new URLSearchParams(recordingsPath[1] || "");
    recordings.show({ operator_id: query.get("operator_id") || "", vehicle_id: query.get("vehicle_id") || "" });
    return;
  }
  const result = path.match(/^\/assessments\/([^/]+)$/);
  if (result) {
    leaveOperator();
    showView("result");
    document.title = "Assessment — spinedose";
    showResult(decodeURIComponent(result[1]), {
      onUnauthorized: unauthorized,
      onDeleted: () => {
        list.notice("The assessment was deleted.");
        location.hash = "#/assessments";
      },
    });
    return;
  }
  leaveResult();
  const operator = path.match(/^\/operators\/([^/]+)$/);
  if (operator) {
    showView("operator");
    document.title = "Operator — spinedose";
    showOperator(decodeURIComponent(operator[1]), {
      onUnauthorized: unauthorized,
      onAssessment: openAssessment,
      onDeleted: (mode, name) => {
        fleet.notice(mode === "erase" ? `${name} was erased, with everything stored of it.` : mode === "cascade" ? `${name} was deleted, with its recordings and their assessments.` : `${name} was deleted.`);
        location.hash = "#/operators";
      },
    });
    return;
  }
  leaveOperator();
  if (path === "/operators") {
    showView("fleet");
    document.title = "Operators by risk — spinedose";
    fleet.show();
    return;
  }
  if (path === "/assessments") {
    showView("list");
    document.title = "Recent assessments — spinedose";
    list.show();
    return;
  }
  showView("new");
  document.title = "New assessment — spinedose";
  newAssessment?.enter();
  loadOperatorChoices();
}

setupSignIn(() => {
  signInMessage("");
  route();
});
setupWhatIf({ onQueued: openAssessment, onUnauthorized: unauthorized });
const newAssessment = setupNewAssessment({ onDone: openAssessment, onUnauthorized: unauthorized });
$("#sign-out").addEventListener("click", () => {
  apiKey.clear();
  signInMessage("");
  location.hash = "#/";
  route();
});
window.addEventListener("hashchange", route);
route();
