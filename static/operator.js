// One operator: the last 30 days and R as cards, the daily A(8)/VDV bars and the working-life R curve
// (server SVG), the table of days with each activity linking to its assessment, the days as CSV; the
// recordings without a date (each dated here with a PATCH), and the assessments the profile no longer
// matches (each re-assessed here, then followed to its result).

import {
  createAssessment,
  fetchOperatorPlot,
  getAssessment,
  getOperator,
  operatorDays,
  operatorDaysCsv,
  operatorPdf,
  operatorWorkingLife,
  updateRecording,
} from "./api.js";
import { classBadge } from "./badge.js";
import { $, h, saveBlob, showProblem } from "./dom.js";
import { followAssessment } from "./follow.js";
import {
  dateTime,
  explainProblem,
  fileNamePart,
  num,
  operatorReportFileName,
  pageWords,
  progressFraction,
  sentence,
  shortId,
  statusLabel,
  subjectFieldLabel,
  utcFromLocalInput,
} from "./format.js";
import { dayVerdicts } from "./explain.js";
import { renderDeleteOperator, renderEditOperator } from "./operator-edit.js";
import { card } from "./result.js";
import { insertSvg } from "./svg.js";

let controller = null;

/** The documents part: the operator PDF for a period and the days as CSV, fetched with the key and saved. */
function setupDocuments(operator, onUnauthorized) {
  const form = $("#operator-pdf-form");
  const status = $("#operator-doc-status");
  const problemBox = $("#operator-doc-problem");
  const from = $("#operator-pdf-from");
  const to = $("#operator-pdf-to");
  status.textContent = "";
  showProblem(problemBox, null);
  const fetchAndSave = async (button, what, get, fileName) => {
    showProblem(problemBox, null);
    for (const input of [from, to]) input.removeAttribute("aria-invalid");
    button.disabled = true;
    status.textContent = `Preparing ${what}…`;
    try {
      const blob = await get();
      saveBlob(blob, fileName);
      status.textContent = `${sentence(what)} saved as ${fileName}.`;
      form.dataset.saved = fileName;
    } catch (err) {
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      status.textContent = "";
      const field = err.problem?.field;
      if (field === "from") from.setAttribute("aria-invalid", "true");
      if (field === "to") to.setAttribute("aria-invalid", "true");
      showProblem(problemBox, explainProblem(err));
      problemBox.focus();
    } finally {
      button.disabled = false;
    }
  };
  form.onsubmit = (event) => {
    event.preventDefault();
    if (from.value && to.value && from.value > to.value) {
      to.setAttribute("aria-invalid", "true");
      showProblem(problemBox, { title: "The period ends before it starts", lines: ["Choose a last day on or after the first day."], code: null });
      to.focus();
      return;
    }
    const period = { from: from.value || undefined, to: to.value || undefined };
    fetchAndSave($("#operator-pdf"), "the operator report", () => operatorPdf(operator.id, period), operatorReportFileName(operator.external_id, period.from, period.to));
  };
  const csv = $("#operator-csv");
  csv.onclick = () =>
    fetchAndSave(csv, "the days as CSV", async () => new Blob([await operatorDaysCsv(operator.id)], { type: "text/csv" }), `${fileNamePart(operator.external_id)}-days.csv`);
}

function cards(operator, life) {
  const last = operator.last_30_days || {};
  return [
    { key: "days_30", title: "Days recorded (last 30)", value: last.days, unit: "", class: undefined, note: last.from ? `${last.from} – ${last.to}` : "" },
    { key: "a8_30", title: "Highest A(8), last 30 days", value: last.max_a8_ms2, unit: "m/s²", class: last.max_a8_class ?? null, note: "Directive 2002/44/EC" },
    { key: "vdv_30", title: "Highest VDV, last 30 days", value: last.max_vdv_ms175, unit: "m/s¹·⁷⁵", class: last.max_vdv_class ?? null, note: "Directive 2002/44/EC" },
    { key: "s_ed_30", title: "S_ed, last 30 days", value: last.s_ed_mpa, unit: "MPa", class: undefined, note: "sixth-power mean of the days (ISO 2631-5:2004)" },
    { key: "r_retirement", title: "R at retirement", value: operator.r_at_retirement, unit: "", class: operator.r_risk ?? null, note: life ? `retiring in ${life.retirement_year}` : "" },
    { key: "r_to_date", title: "R to date", value: life?.r_to_date, unit: "", class: undefined, note: "ISO 2631-5:2004, from the recorded days" },
  ];
}

function dayRow(day) {
  const eu = day.eu_2002_44 || {};
  const activities = h(
    "ul",
    { class: "activities" },
    ...day.activities.map((a) =>
      h(
        "li",
        {},
        h("a", { href: `#/assessments/${encodeURIComponent(a.assessment_id)}` }, a.activity || "unlabelled activity"),
        ` · ${num(a.duration_h)} h`,
      ),
    ),
  );
  return h(
    "tr",
    { dataset: { date: day.date } },
    h("td", { dataset: { label: "Date" } }, day.date),
    h("td", { dataset: { label: "Activities" } }, activities),
    h("td", { class: "num", dataset: { label: "Hours" } }, num(day.duration_h)),
    h("td", { class: "num", dataset: { label: "A(8)" } }, classBadge(day.a8_ms2, eu.a8)),
    h("td", { class: "num", dataset: { label: "VDV" } }, classBadge(day.vdv_ms175, eu.vdv)),
    h("td", { class: "num", dataset: { label: "S_ed" } }, num(day.s_ed_mpa)),
  );
}

const SUBJECT_FIELDS = ["sex", "body_mass_kg", "age_years"];
const EXPOSURE_FIELDS = ["days_per_year", "age_start_years", "exposure_years"];

/**
 * The body that re-assesses `previous`'s recording: what its request was given (daily exposure, activity,
 * options, and each subject or exposure value whose source is `request`), without the values that came
 * from the profile or the defaults, which the service then fills from the profile as it is now.
 */
export function reassessmentBody(previous, recordingId) {
  const request = previous?.request || {};
  const sources = request.source || previous?.report?.subject?.source || {};
  const given = (part, field) => sources[field] === "request" && request[part]?.[field] !== undefined && request[part]?.[field] !== null;
  const exposure = {};
  if (typeof request.exposure?.daily_exposure_h === "number") exposure.daily_exposure_h = request.exposure.daily_exposure_h;
  if (request.exposure?.activity) exposure.activity = request.exposure.activity;
  for (const field of EXPOSURE_FIELDS) if (given("exposure", field)) exposure[field] = request.exposure[field];
  const subject = {};
  for (const field of SUBJECT_FIELDS) if (given("subject", field)) subject[field] = request.subject[field];
  const options = Object.fromEntries(Object.entries(request.options || {}).filter(([, value]) => value !== null && value !== undefined));
  return {
    recording_id: recordingId ?? previous?.recording_id,
    ...(Object.keys(exposure).length ? { exposure } : {}),
    ...(Object.keys(subject).length ? { subject } : {}),
    ...(Object.keys(options).length ? { options } : {}),
  };
}

/** "a", "a and b", "a, b and c". */
const inWords = (items) => (items.length < 2 ? items.join("") : `${items.slice(0, -1).join(", ")} and ${items[items.length - 1]}`);

const recordingName = (rec) => rec.file_name || `recording ${shortId(rec.recording_id)}`;

/** One undated recording: a date-time field and a button that PATCHes `measured_at`, then reloads the page. */
function undatedItem(rec, index, reload, onUnauthorized) {
  const name = recordingName(rec);
  const inputId = `undated-at-${index}`;
  const hintId = `undated-hint-${index}`;
  const input = h("input", { id: inputId, name: "measured_at", type: "datetime-local", required: true, "aria-describedby": hintId });
  const button = h("button", { type: "submit" }, "Set the date", h("span", { class: "visually-hidden" }, ` of ${name}`));
  const problemBox = h("div", { class: "problem", role: "alert", tabindex: "-1", hidden: true });
  const said = rec.measured_at ? `; its measured_at “${rec.measured_at}” is not a date and time` : "; neither the upload nor the file gave a time";
  const form = h(
    "form",
    { class: "undated-form", novalidate: true },
    h("label", { for: inputId }, `When ${name} was measured`),
    h("div", { class: "inline-field" }, input, button),
    h("p", { id: hintId, class: "hint" }, `Uploaded ${dateTime(rec.created_at)}${said}.`),
    problemBox,
  );
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    showProblem(problemBox, null);
    input.removeAttribute("aria-invalid");
    const measuredAt = utcFromLocalInput(input.value);
    if (!measuredAt) {
      input.setAttribute("aria-invalid", "true");
      showProblem(problemBox, { title: "Enter the date and time it was measured", lines: ["Day, month, year, hours and minutes, in your local time."], code: null });
      input.focus();
      return;
    }
    button.disabled = true;
    try {
      await updateRecording(rec.recording_id, { measured_at: measuredAt });
    } catch (err) {
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      button.disabled = false;
      if (err.problem?.field) input.setAttribute("aria-invalid", "true");
      showProblem(problemBox, explainProblem(err));
      problemBox.focus();
      return;
    }
    const named = rec.file_name ? `“${rec.file_name}”` : sentence(name);
    await reload(`${named} is dated ${dateTime(measuredAt)}. The days below are up to date.`);
  });
  return h("li", { class: "card", dataset: { recordingId: rec.recording_id } }, form);
}

/** One assessment the profile no longer matches: the fields, and a button that re-assesses the recording. */
function mismatchItem(m, index, signal, onAssessment, onUnauthorized) {
  const fields = (m.fields || []).map(subjectFieldLabel);
  const descId = `mismatch-desc-${index}`;
  const button = h("button", { type: "button", "aria-describedby": descId }, "Re-assess", h("span", { class: "visually-hidden" }, ` the recording of assessment ${shortId(m.assessment_id)}`));
  const bar = h("progress", { max: "1", value: "0", "aria-label": `Progress of the re-assessment of assessment ${shortId(m.assessment_id)}` });
  const status = h("p", { class: "job-status", role: "status", "aria-live": "polite" });
  const progress = h("div", { class: "item-progress", hidden: true }, bar, status);
  const problemBox = h("div", { class: "problem", role: "alert", tabindex: "-1", hidden: true });
  button.addEventListener("click", async () => {
    showProblem(problemBox, null);
    button.disabled = true;
    progress.hidden = false;
    bar.value = 0;
    status.textContent = "Starting the assessment…";
    let stage = "The assessment could not be started.";
    try {
      // What the old assessment was given stays; the rest comes from the profile as it is now.
      const previous = await getAssessment(m.assessment_id, signal);
      const queued = await createAssessment(reassessmentBody(previous, m.recording_id));
      const id = queued.id ?? queued.assessment_id;
      stage = "The assessment's progress could not be read.";
      const final = await followAssessment(id, (update) => {
        const fraction = progressFraction(update.progress);
        if (fraction === null) bar.removeAttribute("value");
        else bar.value = fraction;
        status.textContent = `Assessment ${statusLabel(update.status).toLowerCase()}…`;
      }, signal);
      if (final.status === "failed") {
        status.textContent = "The assessment failed.";
        showProblem(problemBox, explainProblem({ problem: final.problem || final.error || { title: "The assessment failed" } }));
        button.disabled = false;
        problemBox.focus();
        return;
      }
      bar.value = 1;
      status.textContent = "Done. Opening the result…";
      onAssessment(id);
    } catch (err) {
      if (err.name === "AbortError") return;
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      status.textContent = stage;
      button.disabled = false;
      showProblem(problemBox, explainProblem(err));
      problemBox.focus();
    }
  });
  return h(
    "li",
    { class: "card", dataset: { assessmentId: m.assessment_id, recordingId: m.recording_id } },
    h(
      "p",
      { id: descId },
      h("a", { href: `#/assessments/${encodeURIComponent(m.assessment_id)}` }, `Assessment ${shortId(m.assessment_id)}`),
      fields.length
        ? `: ${inWords(fields)} ${fields.length === 1 ? "differs" : "differ"} from what the profile gives now.`
        : ": its subject values differ from what the profile gives now.",
    ),
    button,
    progress,
    problemBox,
  );
}

function renderUndated(operator, reload, onUnauthorized) {
  const undated = Array.isArray(operator.undated_recordings) ? operator.undated_recordings : [];
  const warning = (operator.warnings || []).find((w) => w.code === "undated_recordings");
  $("#operator-undated-warning").textContent = sentence(pageWords(warning?.message || `${undated.length} recording(s) have no date, so they count on no day; date each below.`));
  $("#operator-undated-list").replaceChildren(...undated.map((rec, i) => undatedItem(rec, i, reload, onUnauthorized)));
  $("#operator-undated").hidden = undated.length === 0;
}

function renderMismatches(operator, signal, onAssessment, onUnauthorized) {
  const mismatches = Array.isArray(operator.profile_mismatches) ? operator.profile_mismatches : [];
  $("#operator-mismatch-list").replaceChildren(...mismatches.map((m, i) => mismatchItem(m, i, signal, onAssessment, onUnauthorized)));
  $("#operator-mismatches").hidden = mismatches.length === 0;
}

/** Warnings other than the undated recordings' (which have their own section). */
function renderWarnings(operator) {
  const list = $("#operator-warnings");
  const others = (operator.warnings || []).filter((w) => w.code !== "undated_recordings");
  list.replaceChildren(...others.map((w) => h("li", { class: "notice warn", dataset: { code: w.code } }, sentence(String(w.message || w.code)))));
  list.hidden = others.length === 0;
}

async function plot(container, id, name, label, signal) {
  container.replaceChildren(h("p", { class: "hint" }, "Loading…"));
  try {
    insertSvg(container, await fetchOperatorPlot(id, name, signal), label);
    container.dataset.plot = name;
  } catch (err) {
    if (err.name === "AbortError") return;
    container.replaceChildren(h("p", { class: "hint" }, `No plot: ${explainProblem(err).lines[0] || explainProblem(err).title}`));
  }
}

/**
 * Shows operator `id`. With `refresh` (after dating a recording) the page stays as it is while it reloads,
 * and `notice` says what changed.
 */
export async function showOperator(id, { onUnauthorized, onAssessment = () => {}, onDeleted = () => {}, refresh = false, notice = "" }) {
  controller?.abort();
  controller = new AbortController();
  const { signal } = controller;
  const body = $("#operator-body");
  const problemBox = $("#operator-problem");
  const noticeLine = $("#operator-notice");
  noticeLine.textContent = "";
  showProblem(problemBox, null);
  if (!refresh) {
    body.hidden = true;
    $("#operator-title").textContent = "Operator";
    $("#operator-meta").textContent = "Loading…";
  }
  delete document.body.dataset.operatorReady;
  let operator;
  let days;
  try {
    [operator, days] = await Promise.all([getOperator(id, signal), operatorDays(id, signal)]);
  } catch (err) {
    if (err.name === "AbortError") return;
    if (err.status === 401) {
      onUnauthorized();
      return;
    }
    if (!refresh) $("#operator-meta").textContent = "";
    showProblem(problemBox, explainProblem(err));
    return;
  }
  // No birth year or no S_ed yet: the page shows the days and says why there is no working life.
  let life = null;
  let lifeProblem = null;
  try {
    life = await operatorWorkingLife(id, signal);
  } catch (err) {
    if (err.name === "AbortError") return;
    lifeProblem = explainProblem(err);
  }
  $("#operator-title").textContent = operator.display_name ? `${operator.display_name} (${operator.external_id})` : `Operator ${operator.external_id}`;
  $("#operator-meta").textContent = [
    operator.birth_year ? `born ${operator.birth_year}` : "birth year unknown",
    operator.exposure_start_year ? `exposed since ${operator.exposure_start_year}` : null,
    `retires at ${operator.retirement_age}`,
    `${operator.days_per_year} days a year`,
  ].filter(Boolean).join(" · ");
  $("#operator-cards").replaceChildren(...cards(operator, life).map(card));
  // The newest day's verdict, and the working life's.
  const verdicts = dayVerdicts(days[days.length - 1], days.length ? operator : null);
  $("#operator-verdicts").replaceChildren(...verdicts);
  $("#operator-verdicts").hidden = verdicts.length === 0;
  $("#operator-verdicts-empty").hidden = verdicts.length > 0;
  const reload = (text) => showOperator(id, { onUnauthorized, onAssessment, onDeleted, refresh: true, notice: text });
  renderWarnings(operator);
  renderUndated(operator, reload, onUnauthorized);
  renderMismatches(operator, signal, onAssessment, onUnauthorized);
  const newestFirst = [...days].reverse();
  $("#operator-days-table tbody").replaceChildren(...newestFirst.map(dayRow));
  $("#operator-days-empty").hidden = days.length > 0;
  $("#operator-life-note").textContent = life
    ? `Assumptions: ${life.assumptions.join("; ")}`
    : operator.birth_year
      ? `No working life: ${lifeProblem?.lines[0] || lifeProblem?.title || "not available"}`
      : "No working life yet: the profile has no birth year. Add it under “Edit the profile” below.";
  setupDocuments(operator, onUnauthorized);
  $("#operator-recordings").href = `#/recordings?${new URLSearchParams({ operator_id: operator.external_id })}`;
  renderEditOperator($("#operator-edit-body"), operator, {
    onUnauthorized,
    onSaved: () => reload("The profile is saved. Assessments that took a changed value from it are listed below for re-assessment."),
  });
  renderDeleteOperator($("#operator-delete-body"), operator, { onUnauthorized, onDeleted: (mode, name) => onDeleted(mode, name) });
  body.hidden = false;
  if (notice) {
    noticeLine.textContent = notice;
    // The form that was used is gone (the recording is dated): keep the keyboard where the news is.
    noticeLine.focus();
  }
  await Promise.all([
    plot($("#operator-days-plot"), id, "days", "Daily A(8) and VDV against the action and limit values", signal),
    life
      ? plot($("#operator-life-plot"), id, "working-life", "R over the working life: recorded, assumed and projected years", signal)
      : Promise.resolve($("#operator-life-plot").replaceChildren()),
  ]);
  document.body.dataset.operatorReady = id;
}

/** Stops loading when the reader leaves the page. */
export function leaveOperator() {
  controller?.abort();
  controller = null;
  delete document.body.dataset.operatorReady;
}
