// Recordings: the list (operator and machine filters, cursor paging) and one recording's page: its facts,
// its assessments (current, superseded, scenarios), "assess again" with other parameters, and deletion.

import { createAssessment, deleteRecording, getRecording, listRecordings, recordingAssessments } from "./api.js";
import { classBadge } from "./badge.js";
import { deleteConfirmParts, wireDeleteConfirm } from "./confirm.js";
import { $, h, showProblem } from "./dom.js";
import { followAssessment } from "./follow.js";
import { dateTime, explainProblem, num, progressFraction, shortId, statusLabel } from "./format.js";
import { cursorPages, loadTable, showPaging, wirePaging } from "./pager.js";

const PAGE_SIZE = 20;

/** The API's unit names (`m/s^2`, `m/s2`, `g`, `mg`) as the page spells them. */
const unitWords = (units) => ({ "m/s^2": "m/s²", "m/s2": "m/s²", g: "g", mg: "mg" })[units] ?? String(units ?? "—");

const recordingLink = (rec) => h("a", { href: `#/recordings/${encodeURIComponent(rec.id)}` }, rec.measured_at ? dateTime(rec.measured_at) : `undated (uploaded ${dateTime(rec.created_at)})`);

export function setupRecordings({ onUnauthorized }) {
  const tbody = $("#recordings-table tbody");
  const problemBox = $("#recordings-problem");
  const prev = $("#recordings-prev");
  const next = $("#recordings-next");
  const filter = $("#recordings-filter");
  const noticeLine = $("#recordings-notice");
  const pages = cursorPages();
  let filters = {};
  let pendingNotice = "";

  function load() {
    return loadTable(tbody, problemBox, onUnauthorized, async () => {
      delete document.body.dataset.recordingsReady;
      const result = await listRecordings({ ...filters, limit: PAGE_SIZE, cursor: pages.cursor });
      pages.nextCursor = result.next_cursor ?? null;
      tbody.replaceChildren(
        ...result.items.map((rec) =>
          h(
            "tr",
            { dataset: { id: rec.id } },
            h("td", { dataset: { label: "Measured" } }, recordingLink(rec)),
            h("td", { dataset: { label: "File" } }, rec.file_name || "—"),
            h("td", { dataset: { label: "Operator" } }, rec.operator_id || "—"),
            h("td", { dataset: { label: "Machine" } }, rec.vehicle_id || "—"),
            h("td", { class: "num", dataset: { label: "Duration (s)" } }, num(rec.duration_s)),
            h("td", { dataset: { label: "Channels" } }, (rec.channels || []).join(", ") || "—"),
          ),
        ),
      );
      showPaging({ empty: $("#recordings-empty"), prev, next, pageLabel: $("#recordings-page") }, result.items.length, pages);
      document.body.dataset.recordingsReady = "true";
    });
  }

  wirePaging(prev, next, pages, load);
  filter.addEventListener("submit", (event) => {
    event.preventDefault();
    filters = {
      operatorId: filter.elements.operator_id.value.trim() || undefined,
      vehicleId: filter.elements.vehicle_id.value.trim() || undefined,
    };
    pages.reset();
    noticeLine.textContent = "";
    load();
  });

  return {
    /** Shows the first page; `preset` (from the address: operator_id, vehicle_id) fills the filters. */
    show(preset = {}) {
      pages.reset();
      filter.elements.operator_id.value = preset.operator_id || "";
      filter.elements.vehicle_id.value = preset.vehicle_id || "";
      filters = { operatorId: preset.operator_id || undefined, vehicleId: preset.vehicle_id || undefined };
      noticeLine.textContent = pendingNotice;
      pendingNotice = "";
      return load();
    },
    notice(text) {
      pendingNotice = text;
    },
  };
}

/** An assessment's standing among its recording's: `current`, `superseded`, `scenario` or its status. */
export function standingOf(item) {
  if (item.kind === "scenario") return "scenario";
  if (item.status !== "done") return item.status;
  return item.superseded_by ? "superseded" : "current";
}

const STANDING_WORDS = {
  current: "Current",
  superseded: "Superseded",
  scenario: "What-if scenario",
  queued: "Measured, queued",
  running: "Measured, running",
  failed: "Measured, failed",
};

function assessmentRow(item) {
  const standing = standingOf(item);
  return h(
    "tr",
    { dataset: { id: item.id, standing } },
    h("td", { dataset: { label: "Assessed" } }, h("a", { href: `#/assessments/${encodeURIComponent(item.id)}` }, dateTime(item.created_at))),
    h(
      "td",
      { dataset: { label: "Standing" } },
      h("span", { class: `tag tag-${standing}` }, STANDING_WORDS[standing] || standing),
      item.kind === "scenario" && item.baseline_assessment_id ? h("span", { class: "date-note" }, ` of ${shortId(item.baseline_assessment_id)}`) : null,
    ),
    h("td", { dataset: { label: "Status" } }, h("span", { class: `status status-${item.status}` }, statusLabel(item.status))),
    h("td", { class: "num", dataset: { label: "A(8) (m/s²)" } }, classBadge(item.a8_ms2, null)),
    h("td", { class: "num", dataset: { label: "S_ed (MPa)" } }, classBadge(item.s_ed_mpa, null)),
  );
}

// The "assess again" fields: body part, name, label, input attributes, hint.
const AGAIN_FIELDS = [
  { part: "exposure", name: "daily_exposure_h", label: "Hours of this activity a day", attrs: { type: "number", min: "0", max: "24", step: "any", value: "8" }, hint: "0 to 24 h (default 8)." },
  { part: "exposure", name: "activity", label: "Activity label", attrs: { type: "text", maxlength: "100" }, hint: "Optional, e.g. “wheel loader”." },
  { part: "exposure", name: "days_per_year", label: "Exposed days a year", attrs: { type: "number", min: "1", max: "366", step: "any", placeholder: "profile, else 240" }, hint: "1 to 366." },
  { part: "exposure", name: "age_start_years", label: "Age when exposure started (years)", attrs: { type: "number", min: "0", max: "120", step: "any", placeholder: "profile, else 20" }, hint: "0 to 120 years." },
  { part: "exposure", name: "exposure_years", label: "Exposure years", attrs: { type: "number", min: "1", max: "100", step: "1", placeholder: "profile, else 45" }, hint: "A whole number of years, 1 to 100." },
  { part: "subject", name: "age_years", label: "Age at this measurement (years)", attrs: { type: "number", min: "0", max: "120", step: "any", placeholder: "profile, else start + years" }, hint: "0 to 120 years." },
  { part: "subject", name: "body_mass_kg", label: "Body mass for this assessment (kg)", attrs: { type: "number", min: "20", max: "300", step: "any", placeholder: "profile, else 75" }, hint: "20 to 300 kg." },
  { part: "subject", name: "sex", label: "Reference sex (ISO 2631-5:2018)", select: [["", "from the profile (else male)"], ["male", "male"], ["female", "female"]], hint: "The 2018 edition’s reference male or female." },
  { part: "options", name: "gravity_removal", label: "Gravity to remove", select: [["", "default (mean)"], ["mean", "mean"], ["none", "none"]], hint: "mean subtracts each axis’ mean; none uses the signal as recorded." },
  { part: "options", name: "integrator", label: "Integrator of the spine model", select: [["", "default (rk4)"], ["rk4", "rk4"], ["exact", "exact"]], hint: "exact: for linear seat contact only." },
  { part: "options", name: "mass_scaling", label: "How the model follows the body mass", select: [["", "default (proportional)"], ["proportional", "proportional"], ["masses-only", "masses-only"]], hint: "proportional scales masses, stiffness and damping; masses-only the masses alone." },
  { part: "options", name: "seat_contact", label: "Seat contact model", select: [["", "default (linear)"], ["linear", "linear"], ["compression-only", "compression-only"]], hint: "Compression-only lets the body lift off the seat." },
  { part: "options", name: "limits", label: "Exposure limits to judge by", select: [["", "default (eu)"], ["eu", "eu"], ["de", "de"]], hint: "eu: Directive 2002/44/EC; de: German A(8) limit 0.8 m/s²." },
];

function againForm(recordingId, { onDone, onUnauthorized, signal }) {
  const fields = AGAIN_FIELDS.map((f) => {
    const id = `again-${f.name.replaceAll("_", "-")}`;
    const control = f.select
      ? h("select", { id, name: f.name, "aria-describedby": `${id}-hint ${id}-error` }, f.select.map(([value, text]) => h("option", { value }, text)))
      : h("input", { id, name: f.name, autocomplete: "off", ...f.attrs, "aria-describedby": `${id}-hint ${id}-error` });
    return h(
      "div",
      { class: "field" },
      h("label", { for: id }, f.label),
      control,
      h("p", { id: `${id}-hint`, class: "hint" }, f.hint),
      h("p", { id: `${id}-error`, class: "field-error", dataset: { errorFor: f.name } }),
    );
  });
  const button = h("button", { type: "submit", class: "primary" }, "Assess again");
  const bar = h("progress", { max: "1", value: "0", "aria-label": "Progress of the new assessment" });
  const status = h("p", { class: "job-status", role: "status", "aria-live": "polite" });
  const progress = h("div", { class: "item-progress", hidden: true }, bar, status);
  const problemBox = h("div", { class: "problem", role: "alert", tabindex: "-1", hidden: true });
  const form = h("form", { id: "assess-again-form", class: "card", novalidate: true }, h("fieldset", {}, h("legend", {}, "Parameters"), h("div", { class: "grid" }, fields)), button, progress, problemBox);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    showProblem(problemBox, null);
    for (const line of form.querySelectorAll("[data-error-for]")) line.textContent = "";
    for (const el of form.querySelectorAll("[aria-invalid]")) el.removeAttribute("aria-invalid");
    const body = { recording_id: recordingId };
    for (const f of AGAIN_FIELDS) {
      const text = form.elements[f.name].value.trim();
      if (text === "") continue;
      let value = text;
      if (f.attrs?.type === "number") {
        value = Number(text.replace(",", "."));
        if (!Number.isFinite(value)) {
          form.elements[f.name].setAttribute("aria-invalid", "true");
          form.querySelector(`[data-error-for="${f.name}"]`).textContent = `${f.label}: enter a number.`;
          form.elements[f.name].focus();
          return;
        }
      }
      body[f.part] = { ...(body[f.part] || {}), [f.name]: value };
    }
    button.disabled = true;
    progress.hidden = false;
    status.textContent = "Starting the assessment…";
    try {
      const queued = await createAssessment(body);
      const final = await followAssessment(queued.id, (update) => {
        const fraction = progressFraction(update.progress);
        if (fraction === null) bar.removeAttribute("value");
        else bar.value = fraction;
        status.textContent = `Assessment ${statusLabel(update.status).toLowerCase()}…`;
      }, signal);
      if (final.status === "failed") {
        status.textContent = "The assessment failed.";
        showProblem(problemBox, explainProblem({ problem: final.problem || final.error || { title: "The assessment failed" } }));
        problemBox.focus();
        return;
      }
      status.textContent = "Done. Opening the result…";
      onDone(queued.id);
    } catch (err) {
      if (err.name === "AbortError") return;
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      status.textContent = "The assessment could not be started.";
      const name = String(err.problem?.field ?? "").split(".").pop();
      const input = name ? form.elements[name] : null;
      if (input instanceof HTMLElement) {
        input.setAttribute("aria-invalid", "true");
        const explained = explainProblem(err);
        form.querySelector(`[data-error-for="${name}"]`).textContent = [explained.title, explained.lines[0]].filter(Boolean).join(": ");
      }
      showProblem(problemBox, explainProblem(err));
      problemBox.focus();
    } finally {
      button.disabled = false;
    }
  });
  return form;
}

function deletePart(rec, count, { onDeleted, onUnauthorized }) {
  const cascadeBox = h("input", { type: "checkbox", id: "recording-delete-cascade", name: "cascade", checked: count > 0, "aria-describedby": "recording-delete-cascade-hint" });
  const parts = deleteConfirmParts("recording-delete", { startLabel: "Delete recording…", yesLabel: "Yes, delete the recording" });
  const { start, question, confirm, status, problemBox } = parts;
  wireDeleteConfirm(parts, {
    onOpen() {
      question.replaceChildren(
        h("strong", {}, cascadeBox.checked ? `Delete the recording and its ${count} assessment(s)?` : "Delete the recording?"),
        " Its samples go; it cannot be undone.",
      );
    },
    action: () => deleteRecording(rec.id, { cascade: cascadeBox.checked }),
    onDone: () => onDeleted(rec),
    onUnauthorized,
  });
  return [
    h(
      "div",
      { class: "choice" },
      cascadeBox,
      h("label", { for: "recording-delete-cascade" }, "Delete its assessments too"),
      h("p", { id: "recording-delete-cascade-hint", class: "hint" }, `${count} assessment(s), with their reports, plots and scenarios. Without this, a recording that has assessments is not deleted.`),
    ),
    h("p", { class: "actions" }, start),
    confirm,
    status,
    problemBox,
  ];
}

let controller = null;

/** Shows recording `id`: facts, assessments by standing, assess again, delete. */
export async function showRecording(id, { onUnauthorized, onAssessment, onDeleted }) {
  controller?.abort();
  controller = new AbortController();
  const { signal } = controller;
  const body = $("#recording-body");
  const problemBox = $("#recording-problem");
  body.hidden = true;
  showProblem(problemBox, null);
  $("#recording-title").textContent = "Recording";
  $("#recording-meta").textContent = "Loading…";
  delete document.body.dataset.recordingReady;
  let rec;
  let items;
  try {
    [rec, items] = await Promise.all([getRecording(id), recordingAssessments(id)]);
  } catch (err) {
    if (err.name === "AbortError") return;
    if (err.status === 401) {
      onUnauthorized();
      return;
    }
    $("#recording-meta").textContent = "";
    showProblem(problemBox, explainProblem(err));
    return;
  }
  if (signal.aborted) return;
  $("#recording-title").textContent = `Recording ${rec.file_name || shortId(rec.id)}`;
  $("#recording-meta").textContent = [
    rec.operator_id ? `Operator ${rec.operator_id}` : "no operator",
    rec.vehicle_id ? `machine ${rec.vehicle_id}` : null,
    rec.measured_at ? `measured ${dateTime(rec.measured_at)}` : "undated",
  ].filter(Boolean).join(" · ");
  const fact = (label, value) => [h("dt", {}, label), h("dd", {}, value)];
  $("#recording-facts").replaceChildren(
    ...fact("Format", `${rec.format}, ${unitWords(rec.units)}`),
    ...fact("Sample rate", `${num(rec.sample_rate_hz)} Hz`),
    ...fact("Duration", `${num(rec.duration_s)} s (${rec.samples} samples)`),
    ...fact("Channels", (rec.channels || []).join(", ")),
    ...fact("Uploaded", dateTime(rec.created_at)),
    ...(rec.content_sha256 ? fact("SHA-256 of the file", h("code", { class: "hash" }, rec.content_sha256)) : []),
  );
  $("#recording-assessments tbody").replaceChildren(...items.map(assessmentRow));
  $("#recording-assessments-empty").hidden = items.length > 0;
  $("#recording-again").replaceChildren(againForm(rec.id, { onDone: onAssessment, onUnauthorized, signal }));
  $("#recording-delete-body").replaceChildren(...deletePart(rec, items.length, { onDeleted, onUnauthorized }));
  body.hidden = false;
  document.body.dataset.recordingReady = id;
}

/** Leaving the page: stop following, and drop its forms (their labels stay unique on the page). */
export function leaveRecording() {
  controller?.abort();
  controller = null;
  delete document.body.dataset.recordingReady;
  $("#recording-again").replaceChildren();
  $("#recording-delete-body").replaceChildren();
}
