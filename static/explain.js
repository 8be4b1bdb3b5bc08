// Numbers that explain themselves: a verdict per regulation (what the class means for the employer), and
// per headline figure a short panel: what it measures, its threshold, what usually lowers it.

import { h } from "./dom.js";
import { num, riskClass } from "./format.js";

const ORDER = { below_action: 0, above_action: 1, above_limit: 2 };

/** The worse of two Directive classes (null when neither is known). */
export function worseClass(a, b) {
  if (!a) return b ?? null;
  if (!b) return a;
  return (ORDER[b] ?? -1) > (ORDER[a] ?? -1) ? b : a;
}

// What a Directive class obliges the employer to do (Directive 2002/44/EC Art. 5 and 8).
const DIRECTIVE_ACTS = {
  below_action: "below the exposure action value: the Directive asks for nothing specific; keep the exposure as low as is reasonably practicable.",
  above_action: "above the action value: the employer must act — a programme of technical and organisational measures to reduce the exposure, information and training for the operator, and health surveillance.",
  above_limit: "above the limit value: the operator must not be exposed like this — the employer must bring the exposure below the limit at once, find out why it was exceeded, and prevent it happening again.",
};

// What an ISO 2631-5 class means for the lumbar spine.
const ISO5_MEANS = {
  low: "low probability of an adverse health effect on the lumbar spine over the working life.",
  moderate: "moderate probability of an adverse health effect on the lumbar spine: reduce the shocks (speed, route, seat, cab suspension).",
  high: "high probability of an adverse health effect on the lumbar spine: reducing the shocks is a priority.",
};

function verdictItem(key, regulation, code, text) {
  const risk = riskClass(code);
  return h(
    "li",
    { class: `verdict tone-${risk.tone}`, dataset: { verdict: key, class: code ?? "" } },
    h("strong", {}, `${regulation}: `),
    text,
  );
}

/** The thresholds of the dominant axis, in words ("0.5 m/s² and 1.15 m/s²"). */
function a8Limits(iso1) {
  const t = iso1?.thresholds;
  const axis = iso1?.a8_axis || "z";
  if (!t?.a8_action_ms2) return "";
  return ` (action value ${num(t.a8_action_ms2[axis])} m/s², limit ${num(t.a8_limit_ms2[axis])} m/s² on ${axis})`;
}

/** One verdict per regulation for a report: the Directive (A(8), VDV), ISO 2631-5:2004 and :2018. */
export function reportVerdicts(report) {
  const items = [];
  const iso1 = report.iso2631_1;
  if (iso1?.eu_2002_44) {
    const code = worseClass(iso1.eu_2002_44.a8, iso1.eu_2002_44.vdv);
    const which = iso1.eu_2002_44.a8 === code ? `A(8) ${num(iso1.a8_ms2)} m/s²${a8Limits(iso1)}` : `VDV ${num(iso1.vdv_daily_ms175)} m/s¹·⁷⁵`;
    const name = iso1.profile === "de" ? "German limits (Directive 2002/44/EC as in Germany)" : "EU Directive 2002/44/EC";
    items.push(verdictItem("directive", name, code, `${which} is ${DIRECTIVE_ACTS[code] || riskClass(code).label}`));
  }
  const iso5 = report.iso2631_5;
  if (iso5) {
    items.push(verdictItem("iso2631_5_2004", "ISO 2631-5:2004", iso5.r_risk, `R ${num(iso5.r)} at the end of the exposure years (S_ed ${num(iso5.s_ed_mpa)} MPa a day): ${ISO5_MEANS[iso5.r_risk] || riskClass(iso5.r_risk).label}`));
  }
  const iso18 = report.iso2631_5_2018;
  if (iso18) {
    items.push(verdictItem("iso2631_5_2018", "ISO 2631-5:2018", iso18.r_risk, `R ${num(iso18.r)}, an injury probability of ${num(iso18.p_injury * 100)} % (reference ${iso18.sex}): ${ISO5_MEANS[iso18.r_risk] || riskClass(iso18.r_risk).label}`));
  }
  return items;
}

/** The verdict for an operator's day (the API's day: `a8_ms2`, `vdv_ms175`, `eu_2002_44`). */
export function dayVerdicts(day, operator) {
  const items = [];
  const eu = day?.eu_2002_44;
  if (eu) {
    const code = worseClass(eu.a8, eu.vdv);
    const which = eu.a8 === code ? `A(8) ${num(day.a8_ms2)} m/s²` : `VDV ${num(day.vdv_ms175)} m/s¹·⁷⁵`;
    items.push(verdictItem("directive", `EU Directive 2002/44/EC, ${day.date}`, code, `the day's ${which} is ${DIRECTIVE_ACTS[code] || riskClass(code).label}`));
  }
  if (operator?.r_at_retirement !== undefined && operator?.r_at_retirement !== null) {
    items.push(verdictItem("iso2631_5_2004", "ISO 2631-5:2004, working life", operator.r_risk, `R ${num(operator.r_at_retirement)} at retirement: ${ISO5_MEANS[operator.r_risk] || riskClass(operator.r_risk).label}`));
  }
  return items;
}

// Per headline figure: what it measures, its threshold, what usually lowers it.
export const EXPLAIN = {
  s_ed: {
    measures: "The daily compressive stress on the lower spine from the seat’s shocks, after ISO 2631-5:2004’s spine model.",
    threshold: "Below 0.5 MPa a low, above 0.8 MPa a high probability of adverse effects (Annex B).",
    lowers: "Fewer and smaller shocks: lower speed over rough ground, smoother routes and yards, a seat and cab suspension that suit the machine, shorter exposure.",
  },
  r: {
    measures: "ISO 2631-5:2004’s risk factor: the dose of the working years set against the spine’s strength, which falls with age.",
    threshold: "Below 0.8 low, above 1.2 high probability of adverse effects.",
    lowers: "What lowers S_ed, and fewer years or days of exposure.",
  },
  s_d_2018: {
    measures: "ISO 2631-5:2018’s daily compressive stress on the lumbar spine (vertical axis), with the reference male or female.",
    threshold: "The 2018 edition sets no limit on it; its risk follows through R and the injury probability.",
    lowers: "Smaller vertical shocks: speed, ground, seat suspension, shorter exposure.",
  },
  r_2018: {
    measures: "ISO 2631-5:2018’s risk factor over the exposure years, with the reference sex’s spine strength.",
    threshold: "Judged by the injury probability: below 10 % low, above 50 % high (a spinedose convention; the standard sets none).",
    lowers: "What lowers S_d, and fewer years of exposure.",
  },
  p_2018: {
    measures: "The probability of a lumbar spine injury by the end of the exposure years (ISO 2631-5:2018 Annex C).",
    threshold: "Below 10 % low, above 50 % high (spinedose’s convention).",
    lowers: "What lowers S_d and R.",
  },
  a8: {
    measures: "The daily vibration exposure: the frequency-weighted r.m.s. acceleration of the worst axis, scaled to an 8-hour day (ISO 2631-1).",
    threshold: "EU action value 0.5 m/s², limit value 1.15 m/s² (Germany: 0.8 m/s² on z).",
    lowers: "A seat and cab suspension suited to the machine, tyre pressure, maintained ground, lower speed, shorter daily exposure or job rotation.",
  },
  vdv: {
    measures: "The daily vibration dose value: like A(8) but weighted to the fourth power, so shocks count more (ISO 2631-1).",
    threshold: "EU action value 9.1 m/s¹·⁷⁵, limit value 21 m/s¹·⁷⁵.",
    lowers: "Fewer shocks: speed over bumps, route and ground, a suspension seat that does not bottom out.",
  },
  l5s1_max: {
    measures: "The largest compressive force between the last lumbar vertebra and the sacrum, from the spine model.",
    threshold: "No legal limit; compare recordings with each other.",
    lowers: "Smaller shocks.",
  },
  irf_max: {
    measures: "The injury risk factor (Ayari): the largest spinal stress as a share of the vertebra’s ultimate strength.",
    threshold: "Peaks above 30 % are counted; no legal limit.",
    lowers: "Smaller shocks.",
  },
  a8_30: { ref: "a8" },
  vdv_30: { ref: "vdv" },
  s_ed_30: { ref: "s_ed" },
  r_retirement: { ref: "r" },
  r_to_date: { ref: "r" },
};

/** The "What this means" panel of a card, or null. */
export function explainPanel(key) {
  const found = EXPLAIN[key];
  const text = found?.ref ? EXPLAIN[found.ref] : found;
  if (!text) return null;
  return h(
    "details",
    { class: "explain", dataset: { explain: key } },
    h("summary", {}, "What this means"),
    h("p", {}, h("strong", {}, "Measures: "), text.measures),
    h("p", {}, h("strong", {}, "Threshold: "), text.threshold),
    h("p", {}, h("strong", {}, "Usually lowered by: "), text.lowers),
  );
}
