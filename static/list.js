// Recent assessments, newest first, with cursor paging (a stack of cursors for "Newer"). The list's items
// are summaries (labels, kind, status and the headline figures, no report), which is all a row needs.

import { getRecording, listAssessments } from "./api.js";
import { classBadge } from "./badge.js";
import { $, h } from "./dom.js";
import { dateTime, statusLabel } from "./format.js";
import { cursorPages, loadTable, showPaging, wirePaging } from "./pager.js";

const PAGE_SIZE = 10;

/**
 * A row from a list item: the summary's flat fields (`operator_id`, `measured_at`, `s_ed_mpa`, `a8_ms2`,
 * …), falling back to `labels`, `recording` or a `report` where an item carries those instead.
 */
export function listRow(item) {
  const nested = { ...(item.recording || {}), ...(item.labels || {}), ...(item.summary || {}) };
  const pick = (name) => item[name] ?? nested[name];
  const report = item.report || {};
  const measured = pick("measured_at");
  return {
    id: item.id ?? item.assessment_id,
    recordingId: item.recording_id ?? item.recording?.id,
    status: item.status,
    kind: item.kind ?? (item.baseline_assessment_id ? "scenario" : "measured"),
    supersededBy: item.superseded_by ?? null,
    // A summary names the labels (null when the recording has none); only an item without them needs the recording.
    hasLabels: "operator_id" in item || "vehicle_id" in item || "operator_id" in nested || "vehicle_id" in nested,
    operator: pick("operator_id"),
    vehicle: pick("vehicle_id"),
    activity: pick("activity") ?? null,
    date: measured ?? item.created_at,
    dated: Boolean(measured),
    sEd: pick("s_ed_mpa") ?? report.iso2631_5?.s_ed_mpa,
    sEdRisk: pick("s_ed_risk") ?? report.iso2631_5?.s_ed_risk,
    a8: pick("a8_ms2") ?? report.iso2631_1?.a8_ms2,
    a8Class: pick("eu_a8") ?? pick("a8_class") ?? report.iso2631_1?.eu_2002_44?.a8,
  };
}

// Recording labels by recording id, for list items that carry only the recording's id (an older server).
const recordingLabels = new Map();

async function withLabels(row) {
  if (row.hasLabels || !row.recordingId) return row;
  if (!recordingLabels.has(row.recordingId)) {
    recordingLabels.set(row.recordingId, getRecording(row.recordingId).catch(() => ({})));
  }
  const recording = await recordingLabels.get(row.recordingId);
  const measured = recording.measured_at ?? recording.labels?.measured_at;
  return {
    ...row,
    operator: recording.operator_id ?? recording.labels?.operator_id,
    vehicle: recording.vehicle_id ?? recording.labels?.vehicle_id,
    date: measured ?? row.date,
    dated: row.dated || Boolean(measured),
  };
}

/** The date cell: the link to the assessment, and tags for a scenario and for a superseded assessment. */
function dateCell(row) {
  const tags = [
    row.kind === "scenario" ? h("span", { class: "tag tag-scenario", dataset: { tag: "scenario" } }, "scenario") : null,
    row.supersededBy ? h("span", { class: "tag tag-superseded", dataset: { tag: "superseded" } }, "superseded") : null,
  ].filter(Boolean);
  // One child, so that the phone layout (label | value) keeps the tags beside the date.
  return h(
    "td",
    { dataset: { label: "Date" } },
    h(
      "div",
      {},
      h("a", { href: `#/assessments/${encodeURIComponent(row.id)}` }, dateTime(row.date)),
      // An undated recording: the date is the assessment's.
      row.dated ? null : h("span", { class: "date-note" }, " (assessed)"),
      tags.length ? h("span", { class: "tags" }, tags) : null,
    ),
  );
}

export function setupList({ onUnauthorized }) {
  const tbody = $("#list-table tbody");
  const empty = $("#list-empty");
  const problemBox = $("#list-problem");
  const notice = $("#list-notice");
  const newer = $("#list-newer");
  const older = $("#list-older");
  const pageLabel = $("#list-page");
  const pages = cursorPages();
  // What the next show() says once (e.g. "The assessment was deleted.").
  let pendingNotice = "";

  function load() {
    return loadTable(tbody, problemBox, onUnauthorized, async () => {
      const result = await listAssessments({ limit: PAGE_SIZE, cursor: pages.cursor });
      const items = Array.isArray(result) ? result : result.items || result.data || [];
      pages.nextCursor = Array.isArray(result) ? null : result.next_cursor ?? result.next ?? null;
      const rows = await Promise.all(items.map((item) => withLabels(listRow(item))));
      tbody.replaceChildren(
        ...rows.map((row) => {
          return h(
            "tr",
            { dataset: { id: row.id, kind: row.kind } },
            dateCell(row),
            h("td", { dataset: { label: "Operator" } }, row.operator ?? "—"),
            h("td", { dataset: { label: "Vehicle" } }, row.vehicle ?? "—"),
            h("td", { class: "num", dataset: { label: "S_ed (MPa)" } }, classBadge(row.sEd, row.sEdRisk)),
            h("td", { class: "num", dataset: { label: "A(8) (m/s²)" } }, classBadge(row.a8, row.a8Class)),
            h("td", { dataset: { label: "Status" } }, h("span", { class: `status status-${row.status}` }, statusLabel(row.status))),
          );
        }),
      );
      showPaging({ empty, prev: newer, next: older, pageLabel }, items.length, pages);
    });
  }

  wirePaging(newer, older, pages, () => {
    notice.textContent = "";
    load();
  });

  return {
    /** Reloads from the first page (the newest assessments). */
    show() {
      pages.reset();
      notice.textContent = pendingNotice;
      pendingNotice = "";
      return load();
    },
    /** A sentence the next show() puts above the list, once. */
    notice(text) {
      pendingNotice = text;
    },
  };
}
