// One assessment: headline cards coloured by class, the server's SVG plots, per-axis tables; its kind
// (measured or a what-if scenario), whether a newer assessment supersedes it, where the subject values came
// from, and a delete button with a confirmation.

import { assessmentPdf, deleteAssessment, fetchPlot, getRecording } from "./api.js";
import { CHANNEL_PLOTS, renderChannelParts, scenarioTitle } from "./channels.js";
import { wireDeleteConfirm } from "./confirm.js";
import { $, h, saveBlob, showProblem } from "./dom.js";
import { dateTime, explainProblem, fileNamePart, int, num, progressFraction, riskClass, sentence, shortId, sourceLabel, statusLabel } from "./format.js";
import { explainPanel, reportVerdicts } from "./explain.js";
import { followAssessment } from "./follow.js";
import { insertSvg } from "./svg.js";

export const PLOTS = [
  { name: "seat_acceleration", caption: "Seat acceleration" },
  { name: "l5s1_force", caption: "L5/S1 compressive force (spine model)" },
  { name: "seat_force", caption: "Seat contact force (spine model)" },
  { name: "r_by_year", caption: "Risk factor R by year of exposure (ISO 2631-5:2004)" },
  { name: "r_by_year_2018", caption: "Risk factor R by year of exposure, with injury probability levels (ISO 2631-5:2018)" },
  { name: "irf_curve", caption: "Injury risk factor (Ayari)" },
];

const AXES = [
  ["x", "fore-aft"],
  ["y", "lateral"],
  ["z", "vertical"],
];

/** The report inside an assessment response (or the response itself when it is the report). */
export function reportOf(assessment) {
  if (assessment && assessment.report) return assessment.report;
  if (assessment && (assessment.iso2631_1 !== undefined || assessment.input)) return assessment;
  return null;
}

/** The threshold profile the classes were judged by, in a few words. */
function limitsName(iso1) {
  if (iso1.profile === "de") return "German limits (de)";
  if (iso1.profile === "eu" || !iso1.profile) return "EU 2002/44/EC";
  return `${iso1.profile} limits`;
}

/** The headline figures: what a card shows, where it comes from in the report, and its class. */
export function headline(report) {
  const iso1 = report.iso2631_1;
  const iso5 = report.iso2631_5;
  const iso18 = report.iso2631_5_2018;
  const spine = report.spine;
  const irf = report.irf;
  const sex = iso18 ? `reference ${iso18.sex}` : "";
  return [
    {
      key: "s_ed",
      title: ["Daily compressive dose ", h("i", {}, "S"), h("sub", {}, "ed")],
      value: iso5?.s_ed_mpa,
      unit: "MPa",
      class: iso5 ? iso5.s_ed_risk : null,
      note: "ISO 2631-5:2004 Annex B",
    },
    {
      key: "r",
      title: "Risk factor R (2004)",
      value: iso5?.r,
      unit: "",
      class: iso5 ? iso5.r_risk : null,
      note: "ISO 2631-5:2004, at the end of the exposure years",
    },
    {
      key: "s_d_2018",
      title: ["Daily compressive stress ", h("i", {}, "S"), h("sub", {}, "d"), " (2018)"],
      value: iso18?.s_d_mpa,
      unit: "MPa",
      class: undefined,
      note: iso18 ? `ISO 2631-5:2018 Annex C, ${sex}; ${iso18.regime === "severe" ? "severe regime" : "less severe regime (clause 5 as an approximation)"}` : "ISO 2631-5:2018",
    },
    {
      key: "r_2018",
      title: "Risk factor R (2018)",
      value: iso18?.r,
      unit: "",
      class: iso18 ? iso18.r_risk : null,
      note: iso18 ? `ISO 2631-5:2018, ${sex}, at the end of the exposure years` : "ISO 2631-5:2018",
    },
    {
      key: "p_2018",
      title: "Injury probability P (2018)",
      value: iso18 ? iso18.p_injury * 100 : undefined,
      unit: "%",
      class: iso18 ? iso18.r_risk : null,
      note: iso18 ? `ISO 2631-5:2018 Annex C Weibull, ${sex}` : "ISO 2631-5:2018",
    },
    {
      key: "a8",
      title: "Daily exposure A(8)",
      value: iso1?.a8_ms2,
      unit: "m/s²",
      class: iso1?.eu_2002_44?.a8 ?? null,
      note: iso1 ? `dominant axis ${iso1.a8_axis}; ${limitsName(iso1)}` : "",
    },
    {
      key: "vdv",
      title: "Daily VDV",
      value: iso1?.vdv_daily_ms175,
      unit: "m/s¹·⁷⁵",
      class: iso1?.eu_2002_44?.vdv ?? null,
      note: iso1 ? `dominant axis ${iso1.vdv_axis}; ${limitsName(iso1)}` : "",
    },
    {
      key: "l5s1_max",
      title: "Max L5/S1 force",
      value: spine?.l5s1_force_n?.max,
      unit: "N",
      class: undefined,
      note: spine ? `static ${num(spine.l5s1_force_n.static)} N, at t = ${num(spine.l5s1_force_n.t_max_s)} s` : "",
    },
    {
      key: "irf_max",
      title: "Max injury risk factor",
      value: irf?.model?.max_percent,
      unit: "%",
      class: undefined,
      note: irf ? `${int(irf.model.peaks_above_30)} peaks above 30 %; ultimate strength ${num(irf.sigma_u_mpa)} MPa` : "",
    },
  ];
}

export function card(item) {
  const risk = item.class === undefined ? null : riskClass(item.class);
  const available = typeof item.value === "number";
  return h(
    "li",
    { class: `card stat tone-${risk ? risk.tone : "neutral"}`, dataset: { card: item.key, value: available ? String(item.value) : "" } },
    h("h3", { class: "stat-title" }, item.title),
    h(
      "p",
      { class: "stat-value" },
      h("span", { class: "figure" }, available ? num(item.value) : "—"),
      item.unit && available ? h("span", { class: "unit" }, ` ${item.unit}`) : null,
    ),
    risk ? h("p", { class: "stat-class", dataset: { class: item.class ?? "" } }, risk.label) : null,
    available ? null : h("p", { class: "stat-class" }, "Not computed for this recording"),
    item.note && available ? h("p", { class: "stat-note" }, item.note) : null,
    available ? explainPanel(item.key) : null,
  );
}

function axisTable(table, caption, rows, axes) {
  table.replaceChildren(
    h("caption", { class: "visually-hidden" }, caption),
    h("thead", {}, h("tr", {}, h("th", { scope: "col" }, "Quantity"), AXES.map(([axis, label]) => h("th", { scope: "col", class: "num" }, axis, h("span", { class: "axis-desc" }, ` (${label})`))))),
    h(
      "tbody",
      {},
      rows.map(([label, unit, field, format]) =>
        h(
          "tr",
          {},
          h("th", { scope: "row" }, label, unit ? h("span", { class: "unit-line" }, unit) : null),
          AXES.map(([axis]) => {
            const value = axes?.[axis]?.[field];
            return h("td", { class: "num", dataset: { axis, field } }, format(value));
          }),
        ),
      ),
    ),
  );
}

const text = (value) => (value === null || value === undefined ? "—" : String(value));

function renderTables(report) {
  const iso1 = report.iso2631_1;
  const iso5 = report.iso2631_5;
  const iso1Table = $("#iso1-table");
  const iso5Table = $("#iso5-table");
  if (iso1) {
    axisTable(iso1Table, "ISO 2631-1 per axis", [
      ["Weighting", "", "weighting", text],
      ["Multiplying factor k", "health", "k", num],
      [["Weighted r.m.s. ", h("i", {}, "a"), h("sub", {}, "w")], "m/s², without k", "a_w_ms2", num],
      ["Crest factor", "", "crest_factor", num],
      ["MTVV", "m/s²", "mtvv_ms2", num],
      ["VDV", "m/s¹·⁷⁵, without k", "vdv_ms175", num],
      ["A(8)", "m/s², with k", "a8_ms2", num],
      ["Daily VDV", "m/s¹·⁷⁵, with k", "vdv_daily_ms175", num],
    ], iso1.axes);
    $("#iso1-summary").textContent =
      `Vector sum ${num(iso1.vector_sum_ms2)} m/s² · HSE exposure points ${num(iso1.hse_points)}`;
  } else {
    iso1Table.replaceChildren(h("caption", {}, "Not computed for this recording (see the warnings)."));
    $("#iso1-summary").textContent = "";
  }
  if (iso5) {
    axisTable(iso5Table, "ISO 2631-5 per axis", [
      ["Peaks counted", "", "peaks", int],
      [["Acceleration dose ", h("i", {}, "D"), h("sub", {}, "k")], "m/s²", "dose_ms2", num],
      [["Daily dose ", h("i", {}, "D"), h("sub", {}, "kd")], "m/s²", "daily_dose_ms2", num],
    ], iso5.axes);
  } else {
    iso5Table.replaceChildren(h("caption", {}, "Not computed for this recording (see the warnings)."));
  }
}

function fact(label, value) {
  return [h("dt", {}, label), h("dd", {}, value)];
}

/** Where each subject and exposure value came from: the report's `subject.source`, else the request's. */
export function sourcesOf(assessment, report) {
  return report?.subject?.source || assessment?.request?.source || null;
}

/** A subject or exposure value with where it came from ("given", "operator's profile", "default"). */
function sourcedFact(label, value, field, sources) {
  const source = sources?.[field];
  const words = sourceLabel(source);
  return [
    h("dt", {}, label),
    h("dd", { dataset: { sourceField: field, source: source ?? "" } }, value, words ? h("span", { class: "source" }, ` (${words})`) : null),
  ];
}

const withUnit = (value, unit) => (typeof value === "number" ? `${num(value)} ${unit}` : "—");

function renderInputs(assessment, report) {
  const input = report.input || {};
  const exposure = report.exposure || {};
  const offsets = input.offsets_removed_ms2;
  const spine = report.spine;
  const sources = sourcesOf(assessment, report);
  const sex = exposure.sex ?? report.iso2631_5_2018?.sex ?? assessment.request?.subject?.sex;
  $("#inputs-sources").hidden = !sources;
  $("#inputs").replaceChildren(
    ...fact("Sample rate", `${num(input.sample_rate_hz)} Hz`),
    ...fact("Samples", int(input.samples)),
    ...fact("Duration", `${num(input.duration_s)} s`),
    ...fact("Offsets removed", offsets ? `x ${num(offsets.x)}, y ${num(offsets.y)}, z ${num(offsets.z)} m/s²` : "—"),
    ...fact("Daily exposure", `${num(exposure.daily_exposure_h)} h`),
    ...sourcedFact("Days per year", num(exposure.days_per_year), "days_per_year", sources),
    ...sourcedFact("Age at start", withUnit(exposure.age_start_years, "years"), "age_start_years", sources),
    ...sourcedFact("Years of exposure", num(exposure.exposure_years), "exposure_years", sources),
    ...sourcedFact("Age", withUnit(exposure.age_years, "years"), "age_years", sources),
    ...sourcedFact("Body mass", withUnit(exposure.body_mass_kg, "kg"), "body_mass_kg", sources),
    ...sourcedFact("Sex", sex ? String(sex) : "—", "sex", sources),
    ...(report.software ? fact("Software", text(report.software)) : []),
    ...(spine
      ? fact("Spine model", `${text(spine.model)}; ${text(spine.integrator)}, step ${num(spine.step_s)} s; ${text(spine.contact)} seat contact, ${text(spine.mass_scaling)} mass scaling; natural frequencies ${(spine.natural_frequencies_hz || []).map((f) => num(f)).join(", ")} Hz`)
      : []),
  );
}

// The body's `options`, as the assessment view's `request.options` echoes them (every default filled in),
// with the server's defaults to mark them.
export const OPTIONS = [
  { name: "gravity_removal", label: "Gravity removal", default: "mean" },
  { name: "integrator", label: "Spine model integrator", default: "rk4" },
  { name: "seat_contact", label: "Seat contact", default: "linear" },
  { name: "mass_scaling", label: "Mass scaling", default: "proportional" },
  { name: "limits", label: "Exposure limits", default: "eu" },
];

/** What the report adds to an option: what was actually done where it can differ from what was asked. */
function optionNote(name, value, report) {
  const input = report.input || {};
  const spine = report.spine;
  if (name === "gravity_removal" && input.gravity_detected) return `gravity found on ${input.gravity_detected}`;
  if (name === "integrator" && spine?.integrator && spine.integrator !== value) {
    return `the spine model used ${spine.integrator}${spine.contact === "compression-only" ? ", as compression-only contact always does" : ""}`;
  }
  if (name === "limits" && report.iso2631_1?.thresholds?.source) return report.iso2631_1.thresholds.source;
  return null;
}

function renderOptions(assessment, report) {
  const options = assessment.request?.options || {};
  $("#options-used").replaceChildren(
    ...OPTIONS.flatMap(({ name, label, default: fallback }) => {
      const value = options[name];
      if (value === undefined || value === null) return fact(label, "—");
      const note = optionNote(name, value, report);
      const dd = h(
        "dd",
        { dataset: { option: name, value: String(value) } },
        h("code", {}, String(value)),
        value === fallback ? " (default)" : null,
        note ? ` — ${note}` : null,
      );
      return [h("dt", {}, label), dd];
    }),
  );
}

function renderWarnings(report) {
  const list = $("#warnings");
  const warnings = report.input?.warnings || [];
  list.replaceChildren(...warnings.map((w) => h("li", { class: "notice warn", dataset: { code: w.code } }, sentence(String(w.message || w.code)))));
  list.hidden = warnings.length === 0;
}

// Object URLs of the current plots, released when the next assessment is shown.
const plotUrls = [];

async function renderPlots(id, report, signal, onUnauthorized) {
  const container = $("#plots");
  container.replaceChildren();
  for (const url of plotUrls.splice(0)) URL.revokeObjectURL(url);
  const plots = [...PLOTS, ...CHANNEL_PLOTS.filter((p) => report[p.needs])];
  await Promise.all(
    plots.map(async (plot) => {
      const body = h("div", { class: "plot-body", "aria-busy": "true" }, h("p", { class: "hint" }, "Loading…"));
      const caption = h("figcaption", {}, h("span", {}, plot.caption));
      const figure = h("figure", { class: "card plot", dataset: { plot: plot.name } }, body, caption);
      container.append(figure);
      try {
        const svg = await fetchPlot(id, plot.name, signal);
        insertSvg(body, svg, plot.caption);
        // The full-size image on its own (handy on a phone, where the plot is scaled down).
        const url = URL.createObjectURL(new Blob([svg], { type: "image/svg+xml" }));
        plotUrls.push(url);
        caption.append(h("a", { href: url, target: "_blank", rel: "noopener" }, "Full size", h("span", { class: "visually-hidden" }, `: ${plot.caption}`)));
      } catch (err) {
        if (err.name === "AbortError") return;
        if (err.status === 401) onUnauthorized();
        const explained = explainProblem(err);
        body.replaceChildren(h("p", { class: "hint" }, `No plot: ${explained.lines[0] || explained.title}`));
      } finally {
        body.removeAttribute("aria-busy");
      }
    }),
  );
}

async function renderMeta(assessment) {
  const meta = $("#result-meta");
  const labels = { ...(assessment.labels || {}), ...(assessment.recording || {}) };
  let { operator_id: operator, vehicle_id: vehicle, measured_at: measured } = { ...labels, ...assessment };
  if (!operator && !vehicle && assessment.recording_id) {
    try {
      const recording = await getRecording(assessment.recording_id);
      const recLabels = { ...(recording.labels || {}), ...recording };
      operator = recLabels.operator_id;
      vehicle = recLabels.vehicle_id;
      measured = measured || recLabels.measured_at;
    } catch {
      /* labels are a nicety */
    }
  }
  const parts = [
    operator ? `Operator ${operator}` : null,
    vehicle ? `vehicle ${vehicle}` : null,
    measured ? `measured ${dateTime(measured)}` : null,
    assessment.created_at ? `assessed ${dateTime(assessment.created_at)}` : null,
  ].filter(Boolean);
  meta.replaceChildren(
    parts.join(" · "),
    assessment.recording_id ? h("span", {}, parts.length ? " · " : "", h("a", { href: `#/recordings/${encodeURIComponent(assessment.recording_id)}`, id: "result-recording-link" }, "the recording and all its assessments")) : null,
  );
}

/** Measured or scenario: a scenario names (and links to) its baseline. */
export function kindOf(assessment) {
  if (assessment.kind === "measured" || assessment.kind === "scenario") return assessment.kind;
  return assessment.baseline_assessment_id ? "scenario" : "measured";
}

function renderKind(assessment) {
  const line = $("#result-kind");
  const kind = kindOf(assessment);
  line.dataset.kind = kind;
  const baseline = assessment.baseline_assessment_id;
  line.replaceChildren(
    ...(kind === "scenario"
      ? [
        h("span", { class: "tag tag-scenario" }, "Scenario"),
        h(
          "span",
          {},
          "A what-if of ",
          baseline ? h("a", { href: `#/assessments/${encodeURIComponent(baseline)}`, dataset: { baseline } }, "the baseline assessment") : "a measured assessment",
          ". Scenarios never count toward the operator's days.",
        ),
      ]
      : [h("span", { class: "tag" }, "Measured"), h("span", {}, "Assessed from the recording as it was measured.")]),
  );
  line.hidden = false;

  const notice = $("#result-superseded");
  const newer = assessment.superseded_by;
  if (newer) {
    notice.dataset.supersededBy = newer;
    notice.replaceChildren(
      "Superseded by ",
      h("a", { href: `#/assessments/${encodeURIComponent(newer)}` }, `assessment ${shortId(newer)}`),
      ", a newer assessment of the same recording: the operator's days and working life count that one, not this.",
    );
  } else {
    delete notice.dataset.supersededBy;
    notice.replaceChildren();
  }
  notice.hidden = !newer;
}

/** The delete part: a button, a confirmation, then `DELETE` and back to the list (or the problem, in words). */
function setupDelete(assessment, { onDeleted, onUnauthorized }) {
  const section = $("#result-delete");
  const start = $("#delete-start");
  const confirm = $("#delete-confirm");
  const yes = $("#delete-yes");
  const no = $("#delete-no");
  const status = $("#delete-status");
  const problemBox = $("#delete-problem");
  const kind = kindOf(assessment);
  $("#delete-what").textContent = kind === "scenario"
    ? "Its report and plots are deleted; the baseline assessment stays."
    : "Its report and plots are deleted, and so are its what-if scenarios. When it is the recording's current assessment, the previous one of the recording counts again for the operator's days.";
  const close = wireDeleteConfirm({ start, confirm, question: $("#delete-question"), yes, no, status, problemBox }, {
    action: () => deleteAssessment(assessment.id),
    onDone() {
      status.textContent = "Deleted.";
      onDeleted?.(assessment.id);
    },
    onUnauthorized,
  });
  close();
  status.textContent = "";
  showProblem(problemBox, null);
  start.disabled = false;
  yes.disabled = false;
  section.hidden = false;
}

let controller = null;
let rawUrl = null;

/** `<operator>-<measured day>-<kind>-<id>.pdf`, from what the assessment's recording is labelled with. */
export function assessmentPdfName(assessment, recording = {}) {
  const operator = assessment.operator_id ?? recording.operator_id ?? recording.labels?.operator_id;
  const measured = assessment.measured_at ?? recording.measured_at ?? recording.labels?.measured_at;
  const day = typeof measured === "string" && /^\d{4}-\d{2}-\d{2}/.test(measured) ? measured.slice(0, 10) : "undated";
  const kind = kindOf(assessment) === "scenario" ? "scenario" : "assessment";
  return `${fileNamePart(operator || "no-operator")}-${day}-${kind}-${String(assessment.id).slice(0, 8)}.pdf`;
}

function setupPdf(assessment, onUnauthorized) {
  const button = $("#result-pdf");
  const status = $("#result-pdf-status");
  const problemBox = $("#result-pdf-problem");
  status.textContent = "";
  showProblem(problemBox, null);
  button.onclick = async () => {
    showProblem(problemBox, null);
    button.disabled = true;
    status.textContent = "Preparing the PDF report…";
    try {
      const recording = assessment.recording_id && !assessment.operator_id ? await getRecording(assessment.recording_id).catch(() => ({})) : {};
      const blob = await assessmentPdf(assessment.id);
      const name = assessmentPdfName(assessment, recording);
      saveBlob(blob, name);
      status.textContent = `The PDF report is saved as ${name}.`;
      button.dataset.saved = name;
    } catch (err) {
      status.textContent = "";
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      showProblem(problemBox, explainProblem(err));
      problemBox.focus();
    } finally {
      button.disabled = false;
    }
  };
}

/** Shows assessment `id`, following its job first when it is not finished yet. */
export async function showResult(id, { onUnauthorized, onDeleted }) {
  controller?.abort();
  controller = new AbortController();
  const { signal } = controller;
  const pending = $("#result-pending");
  const statusLine = $("#result-status");
  const bar = $("#result-progress");
  const problemBox = $("#result-problem");
  const body = $("#result-body");
  $("#result-title").textContent = "Assessment";
  $("#result-meta").textContent = "";
  $("#result-kind").hidden = true;
  $("#result-superseded").hidden = true;
  $("#result-delete").hidden = true;
  body.hidden = true;
  showProblem(problemBox, null);
  pending.hidden = false;
  statusLine.textContent = "Loading…";

  let assessment;
  try {
    assessment = await followAssessment(id, (update) => {
      statusLine.textContent = `Status: ${statusLabel(update.status)}`;
      const fraction = progressFraction(update.progress);
      if (fraction === null) bar.removeAttribute("value");
      else bar.value = fraction;
    }, signal);
  } catch (err) {
    if (err.name === "AbortError") return;
    if (err.status === 401) {
      onUnauthorized();
      return;
    }
    pending.hidden = true;
    showProblem(problemBox, explainProblem(err));
    return;
  }
  pending.hidden = true;
  renderMeta(assessment);
  renderKind(assessment);
  setupDelete({ ...assessment, id: assessment.id ?? id }, { onDeleted, onUnauthorized });
  if (assessment.status === "failed") {
    $("#result-title").textContent = "Assessment failed";
    showProblem(problemBox, explainProblem({ problem: assessment.problem || assessment.error || { title: "The assessment failed" } }));
    return;
  }
  const report = reportOf(assessment);
  if (!report) {
    showProblem(problemBox, { title: "The server sent no report", lines: ["The assessment is marked done but has no report."] });
    return;
  }
  const scenario = kindOf(assessment) === "scenario";
  // A scenario says so first, and leads with its comparison; its figures are computed, not measured.
  $("#result-title").textContent = scenario ? scenarioTitle(assessment, report) : "Assessment result";
  document.title = `${scenario ? "Scenario" : "Assessment"} — spinedose`;
  const cardsTitle = $("#cards-title");
  cardsTitle.textContent = scenario ? "The scenario’s figures (computed, not measured)" : "Headline figures";
  cardsTitle.classList.toggle("visually-hidden", !scenario);
  renderWarnings(report);
  const verdicts = reportVerdicts(report);
  $("#verdicts").replaceChildren(...verdicts);
  $("#verdicts").hidden = verdicts.length === 0;
  $("#verdicts-title").textContent = scenario ? "What the scenario’s figures would mean" : "What it means";
  $("#cards").replaceChildren(...headline(report).map(card));
  renderTables(report);
  renderInputs(assessment, report);
  renderOptions(assessment, report);
  const recording = assessment.recording_id ? await getRecording(assessment.recording_id).catch(() => null) : null;
  if (signal.aborted) return;
  renderChannelParts(assessment, report, recording);
  if (rawUrl) URL.revokeObjectURL(rawUrl);
  rawUrl = URL.createObjectURL(new Blob([JSON.stringify(assessment, null, 2)], { type: "application/json" }));
  const raw = $("#raw-json");
  raw.href = rawUrl;
  raw.download = `assessment-${id}.json`;
  setupPdf({ ...assessment, id: assessment.id ?? id }, onUnauthorized);
  body.hidden = false;
  await renderPlots(id, report, signal, onUnauthorized);
  document.body.dataset.resultReady = id;
}

/** Stops following a job when the reader leaves the page. */
export function leaveResult() {
  controller?.abort();
  controller = null;
  delete document.body.dataset.resultReady;
}
