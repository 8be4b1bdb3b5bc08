// One operator: the last 30 days and R as cards, the daily A(8)/VDV bars and the working-life R curve
// (server SVG), the table of days with each activity linking to its assessment, the days as CSV.

import { fetchOperatorPlot, getOperator, operatorDays, operatorDaysCsv, operatorWorkingLife } from "./api.js";
import { classBadge } from "./badge.js";
import { $, h, showProblem } from "./dom.js";
import { explainProblem, num } from "./format.js";
import { card } from "./result.js";
import { insertSvg } from "./svg.js";

let controller = null;
let csvUrl = null;

function cards(operator, life) {
  const last = operator.last_30_days || {};
  return [
    { key: "days_30", title: "Days recorded (last 30)", value: last.days, unit: "", class: undefined, note: last.from ? `${last.from} – ${last.to}` : "" },
    { key: "a8_30", title: "Highest A(8), last 30 days", value: last.max_a8_ms2, unit: "m/s²", class: last.max_a8_class ?? null, note: "Directive 2002/44/EC" },
    { key: "vdv_30", title: "Highest VDV, last 30 days", value: last.max_vdv_ms175, unit: "m/s^1.75", class: last.max_vdv_class ?? null, note: "Directive 2002/44/EC" },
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

/** Shows operator `id`. */
export async function showOperator(id, { onUnauthorized }) {
  controller?.abort();
  controller = new AbortController();
  const { signal } = controller;
  const body = $("#operator-body");
  const problemBox = $("#operator-problem");
  body.hidden = true;
  showProblem(problemBox, null);
  $("#operator-title").textContent = "Operator";
  $("#operator-meta").textContent = "Loading…";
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
    $("#operator-meta").textContent = "";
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
  const newestFirst = [...days].reverse();
  $("#operator-days-table tbody").replaceChildren(...newestFirst.map(dayRow));
  $("#operator-days-empty").hidden = days.length > 0;
  $("#operator-life-note").textContent = life
    ? `Assumptions: ${life.assumptions.join("; ")}`
    : `No working life: ${lifeProblem?.lines[0] || lifeProblem?.title || "not available"}`;
  const csvLink = $("#operator-csv");
  csvLink.onclick = async (event) => {
    event.preventDefault();
    try {
      if (csvUrl) URL.revokeObjectURL(csvUrl);
      csvUrl = URL.createObjectURL(new Blob([await operatorDaysCsv(id)], { type: "text/csv" }));
      const a = h("a", { href: csvUrl, download: `operator-${operator.external_id}-days.csv` });
      a.click();
    } catch (err) {
      showProblem(problemBox, explainProblem(err));
    }
  };
  body.hidden = false;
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
