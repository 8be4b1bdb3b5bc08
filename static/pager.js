// Cursor paging and table loading shared by the lists (assessments, recordings, fleet).

import { showProblem } from "./dom.js";
import { explainProblem } from "./format.js";

/** Paging state: `page` (0-based), `cursor` (of that page, undefined for the first) and `nextCursor`. */
export function cursorPages() {
  // cursors[i] is the cursor of page i (undefined for the first page).
  let cursors = [undefined];
  return {
    page: 0,
    nextCursor: null,
    get cursor() {
      return cursors[this.page];
    },
    /** Back to the first page. */
    reset() {
      cursors = [undefined];
      this.page = 0;
    },
    /** One page back; false on the first page. */
    back() {
      if (this.page === 0) return false;
      this.page -= 1;
      return true;
    },
    /** One page on; false on the last page. */
    forward() {
      if (!this.nextCursor) return false;
      this.page += 1;
      cursors = cursors.slice(0, this.page);
      cursors[this.page] = this.nextCursor;
      return true;
    },
  };
}

/** Wires the "previous" and "next" buttons to `pages`; `onMove` runs (reloads) after a move. */
export function wirePaging(prevButton, nextButton, pages, onMove) {
  prevButton.addEventListener("click", () => {
    if (pages.back()) onMove();
  });
  nextButton.addEventListener("click", () => {
    if (pages.forward()) onMove();
  });
}

/** After a page loaded: the empty line, the buttons' states and the "Page n" label. */
export function showPaging({ empty, prev, next, pageLabel }, itemCount, pages) {
  empty.hidden = itemCount > 0 || pages.page > 0;
  prev.disabled = pages.page === 0;
  next.disabled = !pages.nextCursor;
  pageLabel.textContent = `Page ${pages.page + 1}`;
}

/**
 * Runs `render` (which fetches and fills `tbody`) with the body marked busy: clears `problemBox` first, shows
 * an API problem there on failure, or calls `onUnauthorized` on 401.
 */
export async function loadTable(tbody, problemBox, onUnauthorized, render) {
  showProblem(problemBox, null);
  tbody.setAttribute("aria-busy", "true");
  try {
    await render();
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
