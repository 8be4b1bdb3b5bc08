// A figure with its class as a coloured badge (the class also in words for screen readers).

import { h } from "./dom.js";
import { num, riskClass } from "./format.js";

/** `value` with the badge of class `code` (S_ed/R classes, Directive classes); a dash when absent. */
export function classBadge(value, code) {
  if (value === undefined || value === null) return "—";
  if (!code) return num(value);
  const risk = riskClass(code);
  return h("span", { class: `badge tone-${risk.tone}`, title: risk.label }, num(value), h("span", { class: "visually-hidden" }, ` (${risk.short})`));
}
