// The fleet: operators ranked by risk (R at retirement, then the last 30 days' highest A(8)), with a machine
// filter and cursor paging.

import { listOperators } from "./api.js";
import { classBadge } from "./badge.js";
import { $, h, showProblem } from "./dom.js";
import { explainProblem, num } from "./format.js";

const PAGE_SIZE = 20;

export function setupFleet({ onUnauthorized }) {
  const tbody = $("#fleet-table tbody");
  const empty = $("#fleet-empty");
  const problemBox = $("#fleet-problem");
  const prev = $("#fleet-prev");
  const next = $("#fleet-next");
  const pageLabel = $("#fleet-page");
  const filter = $("#fleet-filter");
  let cursors = [undefined];
  let page = 0;
  let nextCursor = null;
  let vehicleId = "";

  async function load() {
    showProblem(problemBox, null);
    tbody.setAttribute("aria-busy", "true");
    try {
      const result = await listOperators({ sort: "risk", limit: PAGE_SIZE, cursor: cursors[page], vehicleId });
      nextCursor = result.next_cursor ?? null;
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
      empty.hidden = result.items.length > 0 || page > 0;
      prev.disabled = page === 0;
      next.disabled = !nextCursor;
      pageLabel.textContent = `Page ${page + 1}`;
    } catch (err) {
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      showProblem(problemBox, explainProblem(err));
    } finally {
      tbody.removeAttribute("aria-busy");
    }
  }

  prev.addEventListener("click", () => {
    if (page === 0) return;
    page -= 1;
    load();
  });
  next.addEventListener("click", () => {
    if (!nextCursor) return;
    page += 1;
    cursors = cursors.slice(0, page);
    cursors[page] = nextCursor;
    load();
  });
  filter.addEventListener("submit", (event) => {
    event.preventDefault();
    vehicleId = filter.elements.vehicle_id.value.trim();
    cursors = [undefined];
    page = 0;
    load();
  });

  return {
    show() {
      cursors = [undefined];
      page = 0;
      return load();
    },
  };
}
