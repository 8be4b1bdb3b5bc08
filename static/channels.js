// The result page's floor and head parts: the seat's isolation, the model against the measured head, the
// fitted model, a what-if's comparison with its baseline, and the form that runs a scenario.

import { createWhatIf } from "./api.js";
import { $, h, showProblem } from "./dom.js";
import { explainProblem, num } from "./format.js";

/** The plots a recording with floor or head channels adds (server names and captions). */
export const CHANNEL_PLOTS = [
  { name: "seat_transmissibility", caption: "Floor-to-seat transmissibility and coherence (seat isolation)", needs: "seat_isolation" },
  { name: "head_transmissibility", caption: "Seat-to-head transmissibility: measured and the spine model", needs: "validation" },
  { name: "head_overlay", caption: "Head acceleration around the largest shock: measured and predicted", needs: "validation" },
];

const COMPARED = [
  ["a8_ms2", "Daily exposure A(8)", "m/s²"],
  ["vdv_ms175", "Daily VDV", "m/s¹·⁷⁵"],
  ["s_ed_mpa", "Daily compressive dose S_ed", "MPa"],
  ["r", "Risk factor R (2004)", ""],
  ["l5s1_force_max_n", "Max L5/S1 force", "N"],
  ["irf_max_percent", "Max injury risk factor", "%"],
];

const fmt = (v) => (typeof v === "number" ? num(v) : "—");
const pct = (v) => (typeof v === "number" ? `${v > 0 ? "+" : ""}${num(v)} %` : "—");

function fact(label, value) {
  return [h("dt", {}, label), h("dd", {}, value)];
}

function renderComparison(report, assessment) {
  const section = $("#comparison");
  const c = report.comparison;
  section.hidden = !c;
  if (!c) return;
  const baseline = assessment.baseline_assessment_id;
  $("#comparison-scenario").replaceChildren(
    `Scenario: ${c.scenario}. `,
    baseline ? h("a", { href: `#/assessments/${encodeURIComponent(baseline)}` }, "The baseline assessment") : null,
  );
  $("#comparison-table").replaceChildren(
    h("caption", { class: "visually-hidden" }, "Baseline and scenario"),
    h("thead", {}, h("tr", {}, h("th", { scope: "col" }, "Figure"), h("th", { scope: "col", class: "num" }, "Baseline"), h("th", { scope: "col", class: "num" }, "Scenario"), h("th", { scope: "col", class: "num" }, "Change"))),
    h(
      "tbody",
      {},
      COMPARED.map(([key, label, unit]) => {
        const row = c[key] || {};
        return h(
          "tr",
          { dataset: { figure: key } },
          h("th", { scope: "row" }, label, unit ? h("span", { class: "unit-line" }, unit) : null),
          h("td", { class: "num", dataset: { part: "baseline" } }, fmt(row.baseline)),
          h("td", { class: "num", dataset: { part: "scenario" } }, fmt(row.scenario)),
          h("td", { class: "num", dataset: { part: "change" } }, pct(row.change_percent)),
        );
      }),
    ),
  );
}

function renderChannels(report) {
  const iso = report.seat_isolation;
  const head = report.validation?.head_z;
  const fit = report.model_fit;
  const section = $("#channels");
  section.hidden = !iso && !head && !fit;
  const facts = [];
  if (iso) {
    facts.push(...fact("SEAT value (ISO 10326-1, Wk)", h("span", { dataset: { figure: "seat_value_percent" } }, `${fmt(iso.seat_value_percent)} %`)));
    facts.push(...fact("SEAT value (VDV)", `${fmt(iso.seat_value_vdv_percent)} %`));
    facts.push(...fact("Suspension resonance", iso.resonance_hz == null ? "none in 0.5–20 Hz (a flat curve, or too little coherence)" : `${fmt(iso.resonance_hz)} Hz`));
  }
  if (head) {
    facts.push(...fact("Head r.m.s., measured / predicted", `${fmt(head.rms_measured_ms2)} / ${fmt(head.rms_predicted_ms2)} m/s²`));
    facts.push(...fact("Prediction error (r.m.s.)", `${fmt(head.rms_error_ms2)} m/s²`));
    facts.push(...fact("Correlation", h("span", { dataset: { figure: "correlation" } }, fmt(head.correlation))));
    facts.push(...fact("Head peak, measured / predicted", `${fmt(head.peak_measured_ms2)} / ${fmt(head.peak_predicted_ms2)} m/s²`));
  }
  if (fit) {
    facts.push(...fact("Fitted stiffness × damping scale", `${fmt(fit.fit.stiffness_scale)} × ${fmt(fit.fit.damping_scale)}`));
    facts.push(...fact("Fit residual, before → after", `${fmt(fit.fit.residual_before)} → ${fmt(fit.fit.residual_after)}`));
    facts.push(...fact("Max L5/S1 force, default / fitted", `${fmt(fit.l5s1_force_max_n.default)} / ${fmt(fit.l5s1_force_max_n.fitted)} N`));
  }
  $("#channel-facts").replaceChildren(...facts);
}

let current = null;

function scenarioFromForm(form) {
  const data = new FormData(form);
  const value = (name) => Number(data.get(name));
  switch (data.get("scenario")) {
    case "daily_exposure_h":
      return { daily_exposure_h: value("daily_exposure_h") };
    case "body_mass_kg":
      return { body_mass_kg: value("body_mass_kg") };
    default:
      return { seat: { suspension: { natural_frequency_hz: value("natural_frequency_hz"), damping_ratio: value("damping_ratio") } } };
  }
}

/** Wires the what-if form once; `onQueued(id)` opens the new assessment. */
export function setupWhatIf({ onQueued, onUnauthorized }) {
  const form = $("#what-if-form");
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const problem = $("#what-if-problem");
    showProblem(problem, null);
    if (!current) return;
    try {
      const queued = await createWhatIf(current, scenarioFromForm(form));
      onQueued(queued.id);
    } catch (err) {
      if (err.status === 401) onUnauthorized();
      showProblem(problem, explainProblem(err));
      problem.focus();
    }
  });
}

/** Fills the floor/head parts of the result page for a done assessment. */
export function renderChannelParts(assessment, report, recording = null) {
  current = assessment.id;
  renderComparison(report, assessment);
  renderChannels(report);
  // A what-if varies the measured assessment, not another what-if.
  $("#what-if").hidden = assessment.kind === "scenario" || Boolean(assessment.baseline_assessment_id);
  // The seat scenario drives a suspension with the floor under the seat: without a floor_z channel it
  // cannot run, so it is disabled (with the reason) and a scenario that can run is chosen instead.
  const channels = Array.isArray(recording?.channels) ? recording.channels : null;
  const hasFloor = channels ? channels.includes("floor_z") : Boolean(report.seat_isolation);
  const seat = $("#wi-seat");
  // Each result page starts from the form's defaults (the seat scenario where it can run).
  $("#what-if-form").reset();
  showProblem($("#what-if-problem"), null);
  seat.disabled = !hasFloor;
  for (const id of ["#wi-hz", "#wi-zeta"]) $(id).disabled = !hasFloor;
  if (!hasFloor && seat.checked) $("#wi-duration").checked = true;
  $("#what-if-form").dataset.seatScenario = hasFloor ? "available" : "unavailable";
  $("#what-if-floor-hint").textContent = hasFloor
    ? "Runs the measured floor signal through the suspension you give."
    : `Not available: it needs a floor_z channel under the seat, and this recording has ${channels ? `only ${channels.join(", ")}` : "none"}. The other two scenarios apply.`;
}

/** What a scenario's page says at the top: "Scenario of assessment 1a2b3c4d…: <what it changed>". */
export function scenarioTitle(assessment, report) {
  const baseline = assessment.baseline_assessment_id;
  const what = report?.comparison?.scenario;
  return `Scenario of ${baseline ? `assessment ${baseline.slice(0, 8)}` : "a measured assessment"}${what ? `: ${what}` : ""}`;
}
