// The two-step delete shared by the operator, recording and assessment pages: a "Delete…" button opens a
// confirmation; "Yes" calls the API, and a failure is shown (and focused) in the part's problem box.

import { h, showProblem } from "./dom.js";
import { explainProblem } from "./format.js";

/**
 * The elements of a delete part built in script: `<idPrefix>-confirm` (the group) labelled by
 * `<idPrefix>-question`, the start button, "Yes"/"Cancel", a status line and a problem box.
 */
export function deleteConfirmParts(idPrefix, { startLabel, yesLabel }) {
  const start = h("button", { type: "button", class: "danger", "aria-expanded": "false", "aria-controls": `${idPrefix}-confirm` }, startLabel);
  const question = h("p", { id: `${idPrefix}-question`, tabindex: "-1" });
  const yes = h("button", { type: "button", class: "danger-solid" }, yesLabel);
  const no = h("button", { type: "button" }, "Cancel");
  const confirm = h("div", { id: `${idPrefix}-confirm`, class: "card confirm", role: "group", "aria-labelledby": `${idPrefix}-question`, hidden: true }, question, h("p", { class: "actions" }, yes, no));
  const status = h("p", { role: "status", "aria-live": "polite" });
  const problemBox = h("div", { class: "problem", role: "alert", tabindex: "-1", hidden: true });
  return { start, question, yes, no, confirm, status, problemBox };
}

/**
 * Wires a delete confirmation: `start` clears the problem, calls `onOpen()` (which may fill the question),
 * opens `confirm` and focuses `question`; `no` closes it. `yes` disables both buttons, says "Deleting…" and
 * awaits `action()`: on 401 `onUnauthorized()`; on another failure the confirmation closes, the buttons come
 * back and the problem is shown and focused; on success `onDone()`. Returns `close`.
 */
export function wireDeleteConfirm({ start, confirm, question, yes, no, status, problemBox }, { onOpen, action, onDone, onUnauthorized }) {
  const close = () => {
    confirm.hidden = true;
    start.setAttribute("aria-expanded", "false");
  };
  start.onclick = () => {
    showProblem(problemBox, null);
    onOpen?.();
    confirm.hidden = false;
    start.setAttribute("aria-expanded", "true");
    question.focus();
  };
  no.onclick = () => {
    close();
    start.focus();
  };
  yes.onclick = async () => {
    yes.disabled = true;
    start.disabled = true;
    status.textContent = "Deleting…";
    try {
      await action();
    } catch (err) {
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      status.textContent = "";
      close();
      yes.disabled = false;
      start.disabled = false;
      showProblem(problemBox, explainProblem(err));
      problemBox.focus();
      return;
    }
    onDone();
  };
  return close;
}
