// New assessment: pick or drop a file, set labels, exposure, subject and (Advanced) computation options,
// upload with progress, then follow the job. The subject and exposure fields the operator's profile can
// give (days per year, age at start, years of exposure, age, body mass, sex) start empty and are sent only
// when typed or chosen: left out, the server fills each from the profile of the recording's operator, else
// its default, and the report says which (`report.subject.source`).

import { createAssessment, listOperators, uploadRecording } from "./api.js";
import { $, h, showProblem } from "./dom.js";
import { explainProblem, progressFraction, statusLabel } from "./format.js";
import { followAssessment } from "./follow.js";

const KIB = 1024;

function fileSize(bytes) {
  if (bytes < KIB) return `${bytes} B`;
  if (bytes < KIB * KIB) return `${(bytes / KIB).toFixed(1)} KiB`;
  return `${(bytes / KIB / KIB).toFixed(1)} MiB`;
}

/** A number field's value, or undefined when empty (left out of the body: the server fills it in). */
function numberField(form, name) {
  const text = form.elements[name].value.trim();
  if (text === "") return undefined;
  const value = Number(text.replace(",", "."));
  if (!Number.isFinite(value)) throw new FieldError(name, "is not a number");
  return value;
}

function textField(form, name) {
  const text = form.elements[name].value.trim();
  return text === "" ? undefined : text;
}

class FieldError extends Error {
  constructor(name, message) {
    super(message);
    this.field = name;
  }
}

function withoutUndefined(object) {
  return Object.fromEntries(Object.entries(object).filter(([, value]) => value !== undefined));
}

/** The upload metadata and the assessment body from the form; throws FieldError on a bad field. */
function readForm(form) {
  const measured = textField(form, "measured_at");
  const upload = {
    options: withoutUndefined({
      units: textField(form, "units"),
      sample_rate_hz: numberField(form, "sample_rate_hz"),
    }),
    labels: withoutUndefined({
      operator_id: textField(form, "operator_id"),
      vehicle_id: textField(form, "vehicle_id"),
      measured_at: measured ? new Date(measured).toISOString() : undefined,
    }),
  };
  const exposureYears = numberField(form, "exposure_years");
  if (exposureYears !== undefined && !Number.isInteger(exposureYears)) {
    throw new FieldError("exposure_years", "must be a whole number of years");
  }
  const exposure = withoutUndefined({
    daily_exposure_h: numberField(form, "daily_exposure_h"),
    activity: textField(form, "activity"),
    days_per_year: numberField(form, "days_per_year"),
    age_start_years: numberField(form, "age_start_years"),
    exposure_years: exposureYears,
  });
  // Empty profile fields (and the first, empty choice of sex, "from the profile") are left out.
  const subject = withoutUndefined({
    age_years: numberField(form, "age_years"),
    body_mass_kg: numberField(form, "body_mass_kg"),
    sex: textField(form, "sex"),
  });
  // Advanced: an empty choice ("default (…)") is left out, so the server's default applies.
  const options = withoutUndefined(Object.fromEntries(OPTION_FIELDS.map((name) => [name, textField(form, name)])));
  return { upload, exposure, subject, options };
}

/** The Advanced selects, named as the body's `options` fields. */
export const OPTION_FIELDS = ["gravity_removal", "integrator", "seat_contact", "mass_scaling", "limits"];

export function setupNewAssessment({ onDone, onUnauthorized }) {
  const form = $("#upload-form");
  const fileInput = $("#file");
  const dropZone = $("#drop-zone");
  const chosen = $("#file-chosen");
  const formError = $("#form-error");
  const start = $("#start");
  const job = $("#job");
  const uploadBar = $("#upload-progress");
  const uploadText = $("#upload-progress-text");
  const jobBar = $("#job-progress");
  const jobText = $("#job-progress-text");
  const status = $("#job-status");
  const problemBox = $("#job-problem");
  let droppedFile = null;

  const currentFile = () => droppedFile || fileInput.files[0] || null;
  const showChosen = () => {
    const file = currentFile();
    chosen.textContent = file ? `Chosen: ${file.name} (${fileSize(file.size)})` : "";
  };

  fileInput.addEventListener("change", () => {
    droppedFile = null;
    showChosen();
  });
  for (const type of ["dragenter", "dragover"]) {
    dropZone.addEventListener(type, (event) => {
      event.preventDefault();
      dropZone.classList.add("dragging");
    });
  }
  for (const type of ["dragleave", "dragend"]) {
    dropZone.addEventListener(type, () => dropZone.classList.remove("dragging"));
  }
  dropZone.addEventListener("drop", (event) => {
    event.preventDefault();
    dropZone.classList.remove("dragging");
    const file = event.dataTransfer?.files?.[0];
    if (!file) return;
    droppedFile = file;
    // Keep the input in step where the browser allows it, so the form shows the name too.
    try {
      fileInput.files = event.dataTransfer.files;
      droppedFile = null;
    } catch {
      /* older browsers: keep droppedFile */
    }
    showChosen();
  });

  const setUpload = (fraction, text) => {
    uploadBar.value = fraction;
    uploadText.textContent = text;
  };
  const setJob = (fraction, text) => {
    if (fraction === null) jobBar.removeAttribute("value");
    else jobBar.value = fraction;
    jobText.textContent = text;
  };

  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    formError.textContent = "";
    for (const el of form.querySelectorAll("[aria-invalid]")) el.removeAttribute("aria-invalid");
    const file = currentFile();
    if (!file) {
      formError.textContent = "Choose a recording file first.";
      fileInput.setAttribute("aria-invalid", "true");
      fileInput.focus();
      return;
    }
    let parts;
    try {
      parts = readForm(form);
    } catch (err) {
      if (!(err instanceof FieldError)) throw err;
      const input = form.elements[err.field];
      const label = form.querySelector(`label[for="${input.id}"]`)?.textContent || err.field;
      formError.textContent = `${label} ${err.message}.`;
      input.setAttribute("aria-invalid", "true");
      input.focus();
      return;
    }

    start.disabled = true;
    job.hidden = false;
    showProblem(problemBox, null);
    setUpload(0, "0 %");
    setJob(0, "");
    status.textContent = `Uploading ${file.name}…`;
    // What failed, in words, if something does.
    let stage = "The upload was refused.";
    try {
      const recording = await uploadRecording(file, parts.upload, (loaded, total) => {
        setUpload(loaded / total, `${Math.round((100 * loaded) / total)} %`);
      });
      setUpload(1, "Done");
      status.textContent = "Uploaded. Starting the assessment…";
      stage = "The assessment could not be started.";
      const recordingId = recording.id ?? recording.recording_id;
      // Empty parts are left out, like their empty fields.
      const queued = await createAssessment({
        recording_id: recordingId,
        ...(Object.keys(parts.exposure).length ? { exposure: parts.exposure } : {}),
        ...(Object.keys(parts.subject).length ? { subject: parts.subject } : {}),
        ...(Object.keys(parts.options).length ? { options: parts.options } : {}),
      });
      const id = queued.id ?? queued.assessment_id;
      stage = "The assessment's progress could not be read.";
      const final = await followAssessment(id, (update) => {
        const fraction = progressFraction(update.progress);
        setJob(fraction, fraction === null ? "" : `${Math.round(fraction * 100)} %`);
        status.textContent = `Assessment ${statusLabel(update.status).toLowerCase()}…`;
      });
      if (final.status === "failed") {
        setJob(jobBar.value, "Failed");
        status.textContent = "The assessment failed.";
        showProblem(problemBox, explainProblem({ problem: final.problem || final.error || { title: "The assessment failed" } }));
        return;
      }
      setJob(1, "Done");
      status.textContent = "Done. Opening the result…";
      onDone(id);
    } catch (err) {
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      status.textContent = stage;
      showProblem(problemBox, explainProblem(err));
      // A refused exposure or subject value names its field (`subject.body_mass_kg`): point at it.
      const field = String(err.problem?.field ?? "").split(".").pop();
      const input = field && err.problem?.line === undefined ? form.elements[field] : null;
      if (input instanceof HTMLElement) {
        input.setAttribute("aria-invalid", "true");
        // A refused option (`options.integrator`) sits in the Advanced part: open it so the field shows.
        const details = input.closest("details");
        if (details) details.open = true;
      }
      problemBox.focus();
    } finally {
      start.disabled = false;
    }
  });
}

/** Fills the operator field's suggestions with the tenant's operators (a failure leaves it free text). */
export async function loadOperatorChoices() {
  const list = $("#operator-options");
  try {
    const page = await listOperators({ sort: "newest", limit: 500 });
    list.replaceChildren(
      ...(page.items || []).map((o) => h("option", { value: o.external_id }, o.display_name || o.external_id)),
    );
  } catch {
    /* suggestions only */
  }
}
