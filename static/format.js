// Numbers, risk classes and error messages in words a person reads at a glance.

/** Three significant figures, without exponent notation for everyday magnitudes. */
export function num(value, digits = 3) {
  if (value === null || value === undefined || Number.isNaN(value)) return "—";
  if (typeof value !== "number") return String(value);
  if (value === 0) return "0";
  const abs = Math.abs(value);
  if (abs >= 1e6 || abs < 1e-4) return value.toExponential(digits - 1);
  return String(Number(value.toPrecision(digits)));
}

/** Whole numbers with thousands separators (sample counts, peaks). */
export function int(value) {
  if (value === null || value === undefined) return "—";
  return Math.round(value).toLocaleString("en-GB");
}

/** A date/time as the reader's locale shows it; the raw text when it does not parse. */
export function dateTime(text) {
  if (!text) return "—";
  const date = new Date(text);
  if (Number.isNaN(date.getTime())) return String(text);
  return date.toLocaleString(undefined, { dateStyle: "medium", timeStyle: "short" });
}

/**
 * A `datetime-local` input's value (the reader's local time, "2026-03-04T09:00") as RFC 3339 UTC
 * ("2026-03-04T08:00:00Z" in Central Europe in winter); null when it is empty or not a date-time.
 */
export function utcFromLocalInput(value) {
  const text = String(value ?? "").trim();
  if (!/^\d{4}-\d{2}-\d{2}T\d{2}:\d{2}(:\d{2}(\.\d+)?)?$/.test(text)) return null;
  const date = new Date(text);
  if (Number.isNaN(date.getTime())) return null;
  return date.toISOString().replace(/\.000Z$/, "Z");
}

/** The first eight characters of an id: enough to tell assessments apart on a page. */
export function shortId(id) {
  const text = String(id ?? "");
  return text.length > 12 ? `${text.slice(0, 8)}…` : text;
}

// Where a subject or exposure value of an assessment came from (`report.subject.source.{field}`).
const SOURCES = {
  request: "given",
  operator: "operator's profile",
  default: "default",
};

/** `"request"` → "given", `"operator"` → "operator's profile", `"default"` → "default"; null when absent. */
export function sourceLabel(source) {
  if (source === null || source === undefined || source === "") return null;
  return SOURCES[source] || String(source).replaceAll("_", " ");
}

// The subject and exposure fields an operator's profile can fill, in words.
const SUBJECT_FIELDS = {
  sex: "sex",
  body_mass_kg: "body mass",
  age_years: "age",
  age_start_years: "age at start",
  exposure_years: "years of exposure",
  days_per_year: "days per year",
};

/** A subject field's name (`body_mass_kg`, or with its part, `subject.body_mass_kg`) in words. */
export function subjectFieldLabel(field) {
  const name = String(field ?? "").split(".").pop();
  return SUBJECT_FIELDS[name] || name.replaceAll("_", " ");
}

// Each class: the label the reader sees and the tone the CSS colours it with.
const CLASSES = {
  // ISO 2631-5:2004 Annex B (S_ed, R)
  low: { label: "Low probability of adverse effects", short: "Low", tone: "ok" },
  moderate: { label: "Moderate probability of adverse effects", short: "Moderate", tone: "warn" },
  high: { label: "High probability of adverse effects", short: "High", tone: "bad" },
  // EU Directive 2002/44/EC Art. 3 (A(8), VDV)
  below_action: { label: "Below the exposure action value", short: "Below action value", tone: "ok" },
  above_action: { label: "Above the exposure action value", short: "Above action value", tone: "warn" },
  above_limit: { label: "Above the exposure limit value", short: "Above limit value", tone: "bad" },
};

/** `{label, short, tone}` for a contract class string; unknown classes are shown as given. */
export function riskClass(code) {
  if (code === null || code === undefined) return { label: "Not assessed", short: "Not assessed", tone: "none" };
  return CLASSES[code] || { label: String(code).replaceAll("_", " "), short: String(code).replaceAll("_", " "), tone: "none" };
}

const STATUS = {
  queued: "Queued",
  running: "Running",
  done: "Done",
  failed: "Failed",
};

export function statusLabel(status) {
  return STATUS[status] || (status ? String(status) : "—");
}

/** Job progress as a fraction 0…1, whether the server sends a fraction or a percentage. */
export function progressFraction(progress) {
  if (typeof progress !== "number" || Number.isNaN(progress)) return null;
  const fraction = progress > 1 ? progress / 100 : progress;
  return Math.min(1, Math.max(0, fraction));
}

// Titles for the service's problem types (`/problems/<kind>`): the HTTP reason phrase it sends as
// `title` ("Unprocessable Entity") says little to a person. The fallback when a problem has no known `code`.
const PROBLEM_TITLES = {
  "invalid-recording": "The recording could not be read",
  validation: "Some values were not accepted",
  "bad-request": "The request was not understood",
  "unsupported-media-type": "This kind of file is not supported",
  "idempotency-key-reused": "This upload clashes with an earlier one",
  "queue-full": "The server is busy",
  conflict: "That cannot be done now",
  internal: "The server failed",
  "assessment-failed": "The assessment failed",
  "attempts-exhausted": "The assessment kept failing",
};

const EVEN_TIMES = "The time column must rise by the same step on every row.";

// The service's stable problem codes (`code`): a title in words and, where the reader can act on it, a
// sentence saying how. The server's `detail` (shown first) says what exactly was wrong.
const PROBLEM_CODES = {
  // The request
  unauthorized: { title: "The API key was not accepted", hint: "Sign in again with a valid key. Keys are created with `spinedose keys create`." },
  invalid_query: { title: "A decoding option was not accepted", hint: "Check the units and the sample rate under Recording." },
  malformed_body: { title: "The request was not understood" },
  invalid_body: { title: "Some values were not accepted" },
  invalid_input: { title: "A value is out of range", hint: "Correct the marked field and try again." },
  payload_too_large: { title: "The file is too large for the server", hint: "Split the recording, or ask the administrator to raise the upload limit." },
  unsupported_media_type: { title: "This kind of file is not supported", hint: "Upload CSV, JSON, WAV or raw f32 binary." },
  unsupported_encoding: { title: "This compression is not supported", hint: "Send the file as it is, or compressed with gzip or zstd." },
  invalid_encoding: { title: "The compressed file is damaged", hint: "It did not decompress: compress it again, or send it uncompressed." },
  idempotency_key_reused: { title: "This upload clashes with an earlier one" },
  queue_full: { title: "The server is busy", hint: "Too many requests at once: wait a moment and try again." },
  // Rows that do not exist (for this key's tenant)
  unknown_recording: { title: "The recording was not found", hint: "It may have been deleted: upload it again." },
  unknown_assessment: { title: "The assessment was not found", hint: "It may have been deleted, or belong to another tenant." },
  unknown_plot: { title: "The plot was not found" },
  section_unavailable: { title: "Not computed for this recording" },
  recording_in_use: { title: "The recording is still in use", hint: "Assessments refer to it." },
  assessment_not_done: { title: "The assessment is not finished yet", hint: "Wait until it is done." },
  assessment_busy: { title: "The assessment is still being computed", hint: "It, or a what-if scenario of it, is queued or running: wait until that is done or has failed, then delete it." },
  unknown_parameter: { title: "The request had an option the server does not know" },
  operator_exists: { title: "An operator with this ID exists already", hint: "Operator IDs are unique: open that operator from the list, or choose another ID." },
  operator_has_recordings: { title: "Recordings carry this operator's ID", hint: "Choose to delete its recordings and their assessments too, or relabel the recordings first." },
  invalid_operator: { title: "A profile value is out of range", hint: "Correct the marked field and try again." },
  scenario_needs_floor: { title: "This scenario needs the floor under the seat", hint: "The recording has no floor_z channel: choose a duration or body-mass scenario." },
  invalid_scenario: { title: "The scenario does not apply to this assessment" },
  units_conflict: { title: "The units contradict the file", hint: "Choose the units the file names (or “Detect from the file”)." },
  // A recording that does not decode
  upload_interrupted: { title: "The upload was interrupted", hint: "The connection dropped before the whole file arrived: try again." },
  empty: { title: "The recording is empty", hint: "The file holds no samples." },
  truncated_row: { title: "A row of the recording is incomplete", hint: "Every row needs a value in each column; the file may have been cut short." },
  non_numeric_cell: { title: "A value in the recording is not a number", hint: "Each cell must be a plain number such as 0.25 (with a decimal point, without units)." },
  non_finite: { title: "The recording holds an infinite or undefined value", hint: "Remove or repair the samples that are NaN or infinite." },
  bad_timestamp: { title: "A time in the recording could not be read" },
  duplicate_timestamp: { title: "A time in the recording repeats", hint: EVEN_TIMES },
  non_monotonic_time: { title: "The recording’s times go backwards", hint: EVEN_TIMES },
  timestamp_gap: { title: "The recording has a gap", hint: "Samples must be evenly spaced: split the recording at the gap." },
  timestamp_jitter: { title: "The recording’s times are unevenly spaced", hint: EVEN_TIMES },
  sample_rate_required: { title: "The sample rate is needed", hint: "This file has no time column: enter the sample rate under Recording." },
  sample_rate_mismatch: { title: "The sample rate does not match the file", hint: "Leave the sample rate empty to take it from the file’s time column." },
  invalid_sample_rate: { title: "The sample rate is not valid", hint: "Enter a positive number of samples per second." },
  missing_columns: { title: "The recording lacks columns", hint: "The file needs three acceleration columns (x, y, z), optionally after a time column." },
  unknown_units: { title: "The units are not known", hint: "Choose the units under Recording." },
  invalid_json: { title: "The JSON recording could not be read" },
  partial_sample: { title: "The binary recording ends in the middle of a sample", hint: "A raw binary file holds x, y and z as f32 per sample: its size is a multiple of 12 bytes." },
  line_too_long: { title: "A line of the recording is too long" },
  invalid_wav: { title: "The WAV file could not be read", hint: "It may be cut short, or use an encoding other than PCM or float." },
  invalid_scale: { title: "The WAV scale is missing or does not fit", hint: "Integer PCM WAV needs the scale in m/s² per sample unit: one value, or one per channel." },
  invalid_channels: { title: "The WAV channel list does not fit the file", hint: "Name each channel of the file once, in its order (x, y, z, floor_z, head_z …, or - for an unused one)." },
  unknown_format: { title: "The file’s format was not recognised", hint: "Upload CSV, JSON, WAV or raw f32 binary." },
  // A failed assessment
  invalid_stored_request: { title: "The assessment failed", hint: "Its stored request is no longer valid: start a new assessment of the recording." },
  computation_panicked: { title: "The computation failed", hint: "This is a defect in the server, not caused by your file: tell the administrator, with the reason code." },
  attempts_exhausted: { title: "The assessment kept failing", hint: "The server tried several times and gave up. Try again; if it keeps failing, tell the administrator." },
  internal: { title: "The server failed", hint: "This is not caused by your file. Try again; if it keeps failing, tell the administrator." },
};

function problemKind(problem) {
  const type = typeof problem.type === "string" ? problem.type : "";
  const match = type.match(/problems\/([\w-]+)\/?$/);
  return match ? match[1] : null;
}

/** A message as a sentence: capital first letter (the service writes details in lower case). */
export function sentence(text) {
  return text.charAt(0).toUpperCase() + text.slice(1);
}

/**
 * The service's messages tell an API client what to send ("PATCH the operator", "date each with PATCH
 * /api/v1/recordings/{id} {…}"); on the page, the reader does that with a form instead.
 */
export function pageWords(text) {
  return String(text ?? "")
    .replace(/;?\s*date each with PATCH \/api\/v1\/recordings\/\{id\}[\s\S]*$/, "; date each below.")
    .replace(/PATCH the operator/g, "correct the operator’s profile on its page, under “Edit the profile”");
}

/**
 * Human words for what went wrong, from an ApiError (or any Error). Returns `{title, lines[], code}`:
 * keyed on the problem's `code` where the service sent a known one, else on its `type`, then its HTTP
 * status; `code` is the service's code (or null) for the reader to quote.
 */
export function explainProblem(error) {
  const problem = error && error.problem ? error.problem : { title: error ? String(error.message || error) : "Unknown error" };
  const status = error && typeof error.status === "number" ? error.status : problem.status;
  const lines = [];
  const code = typeof problem.code === "string" && problem.code !== "" ? problem.code : null;
  const known = code ? PROBLEM_CODES[code] : undefined;
  const kind = problemKind(problem);
  let title = (kind && PROBLEM_TITLES[kind]) || problem.title || "Something went wrong";
  if (!PROBLEM_TITLES[kind] && status === 422 && problem.line !== undefined) title = PROBLEM_TITLES["invalid-recording"];
  if (known) {
    title = known.title;
    if (known.hint) lines.push(known.hint);
  } else if (status === 401) {
    title = "The API key was not accepted";
    lines.push("Sign in again with a valid key. Keys are created with `spinedose keys create`.");
  } else if (status === 403) {
    title = "This key may not do that";
  } else if (status === 404) {
    title = problem.title && problem.title !== "Not Found" ? problem.title : "Not found";
    if (!problem.detail) lines.push("It may have been deleted, or belong to another tenant.");
  } else if (status === 413) {
    title = "The file is too large for the server";
    lines.push("Split the recording, or ask the administrator to raise the upload limit.");
  } else if (status === 429 || kind === "queue-full") {
    title = "The server is busy";
    lines.push("Too many requests at once: wait a moment and try again.");
  } else if (status >= 500) {
    if (!problem.title && !kind) title = "The server failed";
    lines.push("This is not caused by your file. Try again; if it keeps failing, tell the administrator.");
  }
  const where = [];
  if (problem.line !== undefined && problem.line !== null) where.push(`line ${problem.line}`);
  if (problem.column !== undefined && problem.column !== null) where.push(`column ${problem.column}`);
  if (problem.field !== undefined && problem.field !== null && problem.field !== "") where.push(`field “${problem.field}”`);
  const inFile = problem.line !== undefined && problem.line !== null;
  // The service's detail often names the place already ("line 3, column 3 (ay_m_s2): …"): say it once.
  const alreadySaid = inFile && String(problem.detail || "").includes(`line ${problem.line}`);
  // What was wrong (detail), where (line, column, field), then what to do (the hint above).
  const first = [];
  if (problem.detail) first.push(sentence(pageWords(problem.detail)));
  if (where.length && !alreadySaid) first.push(inFile ? `In the file at ${where.join(", ")}.` : `About the ${where.join(", ")}.`);
  lines.unshift(...first);
  if (Array.isArray(problem.errors)) {
    for (const item of problem.errors.slice(0, 5)) {
      lines.push(typeof item === "string" ? item : [item.field || item.pointer, item.detail || item.message].filter(Boolean).join(": "));
    }
  }
  return { title, lines: lines.filter(Boolean), code };
}

/** A piece of a file name: letters, digits, dot, dash and underscore; anything else becomes "-". */
export function fileNamePart(text) {
  const cleaned = String(text ?? "").trim().replace(/[^A-Za-z0-9._-]+/g, "-").replace(/-+/g, "-").replace(/^[-.]+|[-.]+$/g, "");
  return cleaned || "unnamed";
}

/** `<operator>-<from>-<to>.pdf`, an open bound named "start" / "today"'s date. */
export function operatorReportFileName(externalId, from, to) {
  return `${fileNamePart(externalId)}-${from || "start"}-${to || "end"}.pdf`;
}
