// The fleet: operators ranked by risk (R at retirement, then the last 30 days' highest A(8)), with a machine
// filter and cursor paging.

import { listOperators } from "./api.js";
import { classBadge } from "./badge.js";
import { $, h, saveBlob, showProblem } from "./dom.js";
import { explainProblem, num } from "./format.js";
import { setupCreateOperator } from "./operator-edit.js";
import { cursorPages, loadTable, showPaging, wirePaging } from "./pager.js";

// The fleet as CSV: one row per operator, the columns of the table (SI units in the names).
const CSV_COLUMNS = [
  ["external_id", (o) => o.external_id],
  ["display_name", (o) => o.display_name],
  ["days_30", (o) => o.last_30_days?.days],
  ["max_a8_ms2", (o) => o.last_30_days?.max_a8_ms2],
  ["max_a8_class", (o) => o.last_30_days?.max_a8_class],
  ["max_vdv_ms175", (o) => o.last_30_days?.max_vdv_ms175],
  ["max_vdv_class", (o) => o.last_30_days?.max_vdv_class],
  ["s_ed_mpa", (o) => o.last_30_days?.s_ed_mpa],
  ["r_at_retirement", (o) => o.r_at_retirement],
  ["r_risk", (o) => o.r_risk],
  ["birth_year", (o) => o.birth_year],
  ["exposure_start_year", (o) => o.exposure_start_year],
  ["retirement_age", (o) => o.retirement_age],
  ["days_per_year", (o) => o.days_per_year],
  ["body_mass_kg", (o) => o.body_mass_kg],
  ["sex", (o) => o.sex],
];

const csvCell = (value) => {
  if (value === null || value === undefined) return "";
  const text = String(value);
  return /[",\r\n]/.test(text) ? `"${text.replaceAll('"', '""')}"` : text;
};

/** Operators (API items) as CSV text, in the order given. */
export function fleetCsv(operators) {
  return [CSV_COLUMNS.map(([name]) => name).join(","), ...operators.map((o) => CSV_COLUMNS.map(([, get]) => csvCell(get(o))).join(","))].join("\r\n") + "\r\n";
}

const PAGE_SIZE = 20;

export function setupFleet({ onUnauthorized, onCreated }) {
  const tbody = $("#fleet-table tbody");
  const empty = $("#fleet-empty");
  const problemBox = $("#fleet-problem");
  const prev = $("#fleet-prev");
  const next = $("#fleet-next");
  const pageLabel = $("#fleet-page");
  const filter = $("#fleet-filter");
  const pages = cursorPages();
  let vehicleId = "";

  function load() {
    return loadTable(tbody, problemBox, onUnauthorized, async () => {
      const result = await listOperators({ sort: "risk", limit: PAGE_SIZE, cursor: pages.cursor, vehicleId });
      pages.nextCursor = result.next_cursor ?? null;
      tbody.replaceChildren(
        ...result.items.map((o) => {
          const last = o.last_30_days || {};
          const name = o.display_name ? `${o.display_name} (${o.external_id})` : o.external_id;
          return h(
            "tr",
            { dataset: { id: o.id, externalId: o.external_id } },
            h("td", { dataset: { label: "Operator" } }, h("a", { href: `#/operators/${encodeURIComponent(o.id)}` }, name)),
            h("td", { class: "num", dataset: { label: "Days (30 d)" } }, last.days ?? "—"),
            h("td", { class: "num", dataset: { label: "Highest A(8)" } }, classBadge(last.max_a8_ms2, last.max_a8_class)),
            h("td", { class: "num", dataset: { label: "Highest VDV" } }, classBadge(last.max_vdv_ms175, last.max_vdv_class)),
            h("td", { class: "num", dataset: { label: "S_ed" } }, num(last.s_ed_mpa)),
            h("td", { class: "num", dataset: { label: "R at retirement" } }, classBadge(o.r_at_retirement, o.r_risk)),
          );
        }),
      );
      showPaging({ empty, prev, next, pageLabel }, result.items.length, pages);
    });
  }

  wirePaging(prev, next, pages, load);
  filter.addEventListener("submit", (event) => {
    event.preventDefault();
    vehicleId = filter.elements.vehicle_id.value.trim();
    pages.reset();
    load();
  });

  const noticeLine = $("#fleet-notice");
  let pendingNotice = "";
  const creator = setupCreateOperator($("#operator-create"), { onUnauthorized, onCreated });
  const csvButton = $("#fleet-csv");
  const csvStatus = $("#fleet-csv-status");
  csvButton.addEventListener("click", async () => {
    showProblem(problemBox, null);
    csvButton.disabled = true;
    csvStatus.textContent = "Preparing the operators as CSV…";
    try {
      // Every page, in the order of the list (the machine filter applies).
      const all = [];
      let cursor;
      do {
        const result = await listOperators({ sort: "risk", limit: 500, cursor, vehicleId });
        all.push(...result.items);
        cursor = result.next_cursor ?? null;
      } while (cursor);
      const name = `operators${vehicleId ? `-${vehicleId.replace(/[^A-Za-z0-9._-]+/g, "-")}` : ""}-${new Date().toISOString().slice(0, 10)}.csv`;
      saveBlob(new Blob([fleetCsv(all)], { type: "text/csv" }), name);
      csvStatus.textContent = `${all.length} operator(s) saved as ${name}.`;
    } catch (err) {
      csvStatus.textContent = "";
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      showProblem(problemBox, explainProblem(err));
    } finally {
      csvButton.disabled = false;
    }
  });

  return {
    show() {
      pages.reset();
      noticeLine.textContent = pendingNotice;
      pendingNotice = "";
      creator.reset();
      $("#operator-new").open = false;
      return load();
    },
    /** A sentence the next show() puts above the list, once. */
    notice(text) {
      pendingNotice = text;
    },
  };
}
