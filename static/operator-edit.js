// Operators: the create form (fleet page), the profile form and the delete choices (operator page).
// Every profile field names its unit and range (the API's NewOperator / OperatorPatch); a refusal of the
// API (`field` names the field) is shown beside that field.

import { createOperator, deleteOperator, patchOperator } from "./api.js";
import { deleteConfirmParts, wireDeleteConfirm } from "./confirm.js";
import { h, showProblem } from "./dom.js";
import { explainProblem } from "./format.js";

const YEAR = new Date().getUTCFullYear();

/** The profile fields: body name, label, input kind, range, hint. */
export const PROFILE = [
  { name: "display_name", label: "Display name", type: "text", maxlength: 200, hint: "Optional, as people know the operator; at most 200 characters." },
  { name: "birth_year", label: "Birth year", type: "int", min: 1900, max: YEAR, hint: `1900 to ${YEAR}. Needed for the age and the working-life risk R.` },
  { name: "exposure_start_year", label: "Exposed since (year)", type: "int", min: 1900, max: YEAR, hint: `The year the operator started driving, 1900 to ${YEAR}, not before the birth year. Empty: age 20.` },
  { name: "retirement_age", label: "Retirement age (years)", type: "int", min: 1, max: 98, placeholder: "65", hint: "1 to 98 years. Empty: 65." },
  { name: "days_per_year", label: "Days exposed per year", type: "int", min: 1, max: 366, placeholder: "240", hint: "1 to 366 days. Empty: 240." },
  { name: "body_mass_kg", label: "Operator’s body mass (kg)", type: "number", min: 30, max: 250, hint: "30 to 250 kg. Empty: 75 kg in each assessment." },
  { name: "sex", label: "Operator’s sex", type: "sex", hint: "ISO 2631-5:2018's reference male or female. Empty: male in each assessment." },
];

class FieldError extends Error {
  constructor(name, message) {
    super(message);
    this.field = name;
  }
}

/**
 * The labelled fields of a profile form, ids prefixed with `prefix`: `{ element, inputs, errors }`, each
 * field with its hint and an error line (`aria-describedby` names both). `withExternalId` adds the
 * operator id (create only: it does not change).
 */
export function profileFields(prefix, { withExternalId = false } = {}) {
  const inputs = {};
  const errors = {};
  const specs = withExternalId
    ? [{ name: "external_id", label: "Operator ID", type: "text", maxlength: 200, required: true, hint: "As uploads name the operator (operator_id), 1 to 200 characters; it cannot be changed later." }, ...PROFILE]
    : PROFILE;
  const fields = specs.map((spec) => {
    const id = `${prefix}-${spec.name.replaceAll("_", "-")}`;
    const hintId = `${id}-hint`;
    const errorId = `${id}-error`;
    let input;
    if (spec.type === "sex") {
      input = h(
        "select",
        { id, name: spec.name, "aria-describedby": `${hintId} ${errorId}` },
        h("option", { value: "" }, "not given"),
        h("option", { value: "male" }, "male"),
        h("option", { value: "female" }, "female"),
      );
    } else {
      const numeric = spec.type !== "text";
      input = h("input", {
        id,
        name: spec.name,
        type: numeric ? "number" : "text",
        min: spec.min,
        max: spec.max,
        step: spec.type === "int" ? "1" : numeric ? "any" : null,
        inputmode: spec.type === "int" ? "numeric" : numeric ? "decimal" : null,
        maxlength: spec.maxlength,
        placeholder: spec.placeholder,
        required: spec.required,
        autocomplete: "off",
        "aria-describedby": `${hintId} ${errorId}`,
      });
    }
    inputs[spec.name] = input;
    const error = h("p", { id: errorId, class: "field-error", dataset: { errorFor: spec.name } });
    errors[spec.name] = error;
    return h("div", { class: "field" }, h("label", { for: id }, spec.label), input, h("p", { id: hintId, class: "hint" }, spec.hint), error);
  });
  return { element: h("div", { class: "grid" }, fields), inputs, errors, specs };
}

/** Fills the fields from an operator (empty where it has nothing; the defaults show as placeholders). */
export function fillProfile(fields, operator) {
  for (const spec of fields.specs) {
    const value = operator?.[spec.name];
    // A default the API filled in (retirement 65, 240 days) shows as the value: it is what the profile holds.
    fields.inputs[spec.name].value = value === null || value === undefined ? "" : String(value);
  }
}

/**
 * The body from the fields: for a create, the non-empty ones; for a patch (`patch`), every field, an empty
 * one as `null` (which clears it, or restores the default of retirement age and days per year).
 */
export function readProfile(fields, { patch = false } = {}) {
  const body = {};
  for (const spec of fields.specs) {
    const text = fields.inputs[spec.name].value.trim();
    if (text === "") {
      if (spec.name === "external_id") throw new FieldError(spec.name, "Enter the operator ID.");
      if (patch) body[spec.name] = null;
      continue;
    }
    if (spec.type === "int" || spec.type === "number") {
      const value = Number(text.replace(",", "."));
      if (!Number.isFinite(value)) throw new FieldError(spec.name, `${spec.label}: enter a number.`);
      if (spec.type === "int" && !Number.isInteger(value)) throw new FieldError(spec.name, `${spec.label}: enter a whole number.`);
      if (value < spec.min || value > spec.max) throw new FieldError(spec.name, `${spec.label}: ${spec.min} to ${spec.max}.`);
      body[spec.name] = value;
    } else {
      body[spec.name] = text;
    }
  }
  if (typeof body.birth_year === "number" && typeof body.exposure_start_year === "number" && body.exposure_start_year < body.birth_year) {
    throw new FieldError("exposure_start_year", "Exposed since: not before the birth year.");
  }
  return body;
}

function clearErrors(fields) {
  for (const [name, error] of Object.entries(fields.errors)) {
    error.textContent = "";
    fields.inputs[name].removeAttribute("aria-invalid");
  }
}

/** Marks the field a problem names (`field`, maybe with a part: `body.birth_year`); true when one was. */
export function markField(fields, name, message) {
  const key = String(name ?? "").split(/[./]/).pop();
  const input = fields.inputs[key];
  if (!input) return false;
  input.setAttribute("aria-invalid", "true");
  fields.errors[key].textContent = message;
  input.focus();
  return true;
}

/**
 * Submits a profile form: reads the fields, calls `send(body)`; a refusal is shown beside its field (and in
 * `problemBox`). Resolves with what `send` returned, or null.
 */
async function submitProfile(fields, { patch, send, problemBox, button, onUnauthorized }) {
  clearErrors(fields);
  showProblem(problemBox, null);
  let body;
  try {
    body = readProfile(fields, { patch });
  } catch (err) {
    if (!(err instanceof FieldError)) throw err;
    markField(fields, err.field, err.message);
    return null;
  }
  button.disabled = true;
  try {
    return await send(body);
  } catch (err) {
    if (err.status === 401) {
      onUnauthorized();
      return null;
    }
    const explained = explainProblem(err);
    const field = err.problem?.field ?? (err.problem?.code === "operator_exists" || err.status === 409 ? "external_id" : null);
    const first = String(explained.lines[0] || explained.title).replace(/\.?$/, ".");
    const beside = [first, ...(err.status === 409 && field === "external_id" ? ["Open that operator from the list instead."] : [])].join(" ");
    if (!markField(fields, field, beside)) problemBox.focus();
    showProblem(problemBox, explained);
    return null;
  } finally {
    button.disabled = false;
  }
}

/** The fleet page's "New operator" form; `onCreated(operator)` opens it. */
export function setupCreateOperator(container, { onCreated, onUnauthorized }) {
  const fields = profileFields("new-op", { withExternalId: true });
  const problemBox = h("div", { class: "problem", role: "alert", tabindex: "-1", hidden: true });
  const button = h("button", { type: "submit", class: "primary" }, "Create the operator");
  const form = h(
    "form",
    { id: "operator-create-form", novalidate: true },
    h("fieldset", {}, h("legend", {}, "Profile"), fields.element),
    problemBox,
    button,
  );
  container.replaceChildren(form);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const created = await submitProfile(fields, { patch: false, send: createOperator, problemBox, button, onUnauthorized });
    if (created) {
      form.reset();
      onCreated(created);
    }
  });
  return { reset: () => { form.reset(); clearErrors(fields); showProblem(problemBox, null); } };
}

/** The operator page's profile form, filled from `operator`; `onSaved(operator)` after a PATCH. */
export function renderEditOperator(container, operator, { onSaved, onUnauthorized }) {
  const fields = profileFields("edit-op");
  fillProfile(fields, operator);
  const problemBox = h("div", { class: "problem", role: "alert", tabindex: "-1", hidden: true });
  const button = h("button", { type: "submit", class: "primary" }, "Save the profile");
  const form = h(
    "form",
    { id: "operator-edit-form", novalidate: true },
    h("p", { class: "hint" }, `Operator ID ${operator.external_id} (as uploads name it; it does not change). An emptied field is cleared; assessments that took a changed value from the profile are then listed for re-assessment.`),
    h("fieldset", {}, h("legend", {}, "Profile"), fields.element),
    problemBox,
    button,
  );
  container.replaceChildren(form);
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const saved = await submitProfile(fields, { patch: true, send: (body) => patchOperator(operator.id, body), problemBox, button, onUnauthorized });
    if (saved) onSaved(saved);
  });
}

// The three ways to delete an operator, as the API offers them.
const DELETE_CHOICES = [
  { value: "plain", label: "Only the operator", hint: "Refused while recordings carry its operator ID: nothing else is touched." },
  { value: "cascade", label: "The operator, its recordings and their assessments", hint: "Every recording labelled with its ID goes, with all their assessments and scenarios." },
  { value: "erase", label: "Erase everything stored of the operator", hint: "For a data-protection erasure: the operator, its recordings, samples, results and series, from the database and the blob store; the audit log records an erasure." },
];

/** The operator page's delete part: a choice, a confirmation, then `DELETE` and `onDeleted(choice)`. */
export function renderDeleteOperator(container, operator, { onDeleted, onUnauthorized }) {
  const name = operator.display_name ? `${operator.display_name} (${operator.external_id})` : operator.external_id;
  const choices = DELETE_CHOICES.map((c, i) =>
    h(
      "div",
      { class: "choice" },
      h("input", { type: "radio", name: "delete_mode", id: `op-delete-${c.value}`, value: c.value, checked: i === 0, "aria-describedby": `op-delete-${c.value}-hint` }),
      h("label", { for: `op-delete-${c.value}` }, c.label),
      h("p", { id: `op-delete-${c.value}-hint`, class: "hint" }, c.hint),
    ),
  );
  const parts = deleteConfirmParts("op-delete", { startLabel: "Delete operator…", yesLabel: "Yes, delete" });
  const { start, question, confirm, status, problemBox } = parts;
  const fieldset = h("fieldset", {}, h("legend", {}, "What to delete"), choices);
  container.replaceChildren(fieldset, h("p", { class: "actions" }, start), confirm, status, problemBox);
  const chosen = () => fieldset.querySelector("input[name=delete_mode]:checked")?.value || "plain";
  let mode;
  wireDeleteConfirm(parts, {
    onOpen() {
      const choice = DELETE_CHOICES.find((c) => c.value === chosen());
      question.replaceChildren(h("strong", {}, `Delete ${name}: ${choice.label.toLowerCase()}?`), " It cannot be undone.");
    },
    action() {
      mode = chosen();
      return deleteOperator(operator.id, { cascade: mode === "cascade", erase: mode === "erase" });
    },
    onDone() {
      status.textContent = "Deleted.";
      onDeleted(mode, name);
    },
    onUnauthorized,
  });
}
