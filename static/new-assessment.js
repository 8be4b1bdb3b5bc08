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
function readForm(form, kind) {
  const measured = textField(form, "measured_at");
  // Only the decoding fields of this kind of file are sent (a WAV takes no sample rate, a CSV no channels).
  const shown = (name) => !form.elements[name].closest("[data-kinds]")?.hidden;
  const upload = {
    options: withoutUndefined({
      format: kind === "wav" ? "wav" : undefined,
      units: textField(form, "units"),
      sample_rate_hz: shown("sample_rate_hz") ? numberField(form, "sample_rate_hz") : undefined,
      channels: shown("channels") ? textField(form, "channels") : undefined,
      scale_ms2_per_unit: shown("scale_ms2_per_unit") ? textField(form, "scale_ms2_per_unit") : undefined,
      axis_map: textField(form, "axis_map"),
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

// The kinds of file, by extension (else by the type the browser gives), and the words for each.
const KINDS = {
  csv: { words: "CSV", extensions: ["csv", "txt"] },
  json: { words: "JSON", extensions: ["json"] },
  wav: { words: "WAV", extensions: ["wav", "wave"] },
  raw: { words: "raw f32 binary", extensions: ["bin", "raw", "f32"] },
};

/** `csv`, `json`, `wav` or `raw` for a file (by its name, then its type); null without a file. */
export function fileKind(file) {
  if (!file) return null;
  const extension = String(file.name || "").toLowerCase().split(".").pop();
  for (const [kind, { extensions }] of Object.entries(KINDS)) if (extensions.includes(extension)) return kind;
  const type = String(file.type || "");
  if (type.includes("wav")) return "wav";
  if (type.includes("json")) return "json";
  if (type.includes("octet-stream")) return "raw";
  return "csv";
}

/**
 * Where a problem's `field` shows on the form: the input of that name (`subject.body_mass_kg` →
 * `body_mass_kg`), else null (a place in the file: `line`, or a CSV column).
 */
export function fieldOfProblem(problem) {
  if (!problem) return null;
  const code = problem.code;
  if (code === "sample_rate_mismatch" || code === "sample_rate_required" || code === "invalid_sample_rate") return "sample_rate_hz";
  if (code === "units_conflict" || code === "unknown_units") return "units";
  if (problem.line !== undefined && problem.line !== null) return null;
  const field = String(problem.field ?? "").split(".").pop();
  return field || null;
}

// What a fresh form holds (the HTML's defaults), to say what a kept value is.
const FIELD_WORDS = {
  units: "units",
  sample_rate_hz: "sample rate",
  channels: "WAV channels",
  scale_ms2_per_unit: "scale",
  axis_map: "axis map",
  operator_id: "operator",
  vehicle_id: "vehicle",
  measured_at: "measured at",
  daily_exposure_h: "daily exposure",
  activity: "activity",
  days_per_year: "days per year",
  age_start_years: "age at start",
  exposure_years: "years of exposure",
  age_years: "age",
  body_mass_kg: "body mass",
  sex: "sex",
  gravity_removal: "gravity removal",
  integrator: "integrator",
  seat_contact: "seat contact",
  mass_scaling: "mass scaling",
  limits: "exposure limits",
};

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
  // Whether the form's values went into an upload: the next visit then starts a new one.
  let uploaded = false;

  const currentFile = () => droppedFile || fileInput.files[0] || null;
  const keep = $("#keep-values");
  const keptNote = $("#upload-kept");
  // The fields follow the kind of file: a sample rate for CSV, JSON and raw; channels and scale for WAV.
  const applyKind = (kind) => {
    for (const el of form.querySelectorAll("[data-kinds]")) {
      const kinds = el.dataset.kinds.split(" ");
      el.hidden = kind ? !kinds.includes(kind) : !kinds.includes("csv");
    }
    const rate = $("#sample-rate-hint");
    rate.textContent = kind === "raw"
      ? "Needed: a raw binary file has no time column."
      : "Only for files without a time column (raw binary, or CSV without time); empty: from the file.";
    form.dataset.kind = kind || "";
  };
  const showChosen = () => {
    const file = currentFile();
    const kind = fileKind(file);
    chosen.textContent = file ? `Chosen: ${file.name} (${fileSize(file.size)}), read as ${KINDS[kind].words}` : "";
    applyKind(kind);
  };
  const clearFieldErrors = () => {
    for (const line of form.querySelectorAll("[data-error-for]")) line.textContent = "";
    for (const el of form.querySelectorAll("[aria-invalid]")) el.removeAttribute("aria-invalid");
  };
  /** Marks the field `name` and writes `message` beside it; false when the form has no such field. */
  const markField = (name, message) => {
    const input = name ? form.elements[name] : null;
    const line = name ? form.querySelector(`[data-error-for="${name}"]`) : null;
    if (!(input instanceof HTMLElement) || !line) return false;
    // A field of the other kind of file, or in the closed Advanced part: show it.
    const wrapper = input.closest("[data-kinds]");
    if (wrapper) wrapper.hidden = false;
    const details = input.closest("details");
    if (details) details.open = true;
    input.setAttribute("aria-invalid", "true");
    line.textContent = message;
    return true;
  };
  /** The values that differ from a fresh form, in words. */
  const changedValues = () => {
    const fresh = {};
    for (const el of form.elements) {
      if (!el.name || !(el.name in FIELD_WORDS)) continue;
      fresh[el.name] = el.tagName === "SELECT" ? ([...el.options].find((o) => o.defaultSelected)?.value ?? el.options[0]?.value ?? "") : el.defaultValue;
    }
    return Object.entries(fresh)
      .filter(([name, value]) => form.elements[name].value !== value)
      .map(([name]) => `${FIELD_WORDS[name]} ${form.elements[name].value}`);
  };
  /** A fresh form for a new upload: every field at its default, or (kept) the last values, listed. */
  const startNewUpload = () => {
    droppedFile = null;
    clearFieldErrors();
    formError.textContent = "";
    const keepIt = keep.checked;
    const kept = keepIt ? changedValues() : [];
    if (!keepIt) {
      form.reset();
      $("#advanced").open = false;
    } else {
      fileInput.value = "";
    }
    keptNote.textContent = kept.length ? `Kept from your last upload (“Keep these values” is ticked): ${kept.join("; ")}.` : "";
    keptNote.hidden = kept.length === 0;
    job.hidden = true;
    showProblem(problemBox, null);
    showChosen();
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
    clearFieldErrors();
    const file = currentFile();
    if (!file) {
      formError.textContent = "Choose a recording file first.";
      markField("file", "Choose a recording file first.");
      fileInput.focus();
      return;
    }
    let parts;
    try {
      parts = readForm(form, fileKind(file));
    } catch (err) {
      if (!(err instanceof FieldError)) throw err;
      const input = form.elements[err.field];
      const label = form.querySelector(`label[for="${input.id}"]`)?.textContent || err.field;
      formError.textContent = `${label} ${err.message}.`;
      markField(err.field, `${label} ${err.message}.`);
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
        uploaded = true;
        return;
      }
      setJob(1, "Done");
      status.textContent = "Done. Opening the result…";
      uploaded = true;
      onDone(id);
    } catch (err) {
      if (err.status === 401) {
        onUnauthorized();
        return;
      }
      status.textContent = stage;
      showProblem(problemBox, explainProblem(err));
      // A refusal that names a field of the form (`field`: `sample_rate_hz`, `subject.body_mass_kg`,
      // `options.integrator`) is shown beside it too, the Advanced part opened where it sits.
      const explained = explainProblem(err);
      // Beside the field: what is wrong and what to do (the last line, the hint); the details are below.
      const todo = explained.lines[explained.lines.length - 1];
      markField(fieldOfProblem(err.problem), [explained.title, todo].filter(Boolean).map((t) => String(t).replace(/\.?$/, ".")).join(" "));
      problemBox.focus();
    } finally {
      start.disabled = false;
    }
  });
  startNewUpload();

  return {
    /** The form is shown: after an upload, every field back to its default (or kept and listed). */
    enter() {
      if (uploaded) {
        uploaded = false;
        startNewUpload();
      }
    },
  };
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
