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
// `title` ("Unprocessable Entity") says little to a person.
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

/** Human words for what went wrong, from an ApiError (or any Error). Returns `{title, lines[]}`. */
export function explainProblem(error) {
  const problem = error && error.problem ? error.problem : { title: error ? String(error.message || error) : "Unknown error" };
  const status = error && typeof error.status === "number" ? error.status : problem.status;
  const lines = [];
  const kind = problemKind(problem);
  let title = (kind && PROBLEM_TITLES[kind]) || problem.title || "Something went wrong";
  if (!PROBLEM_TITLES[kind] && status === 422 && problem.line !== undefined) title = PROBLEM_TITLES["invalid-recording"];
  if (status === 401) {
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
  if (problem.detail) lines.unshift(sentence(String(problem.detail)));
  const where = [];
  if (problem.line !== undefined && problem.line !== null) where.push(`line ${problem.line}`);
  if (problem.column !== undefined && problem.column !== null) where.push(`column ${problem.column}`);
  if (problem.field !== undefined && problem.field !== null && problem.field !== "") where.push(`field “${problem.field}”`);
  const inFile = problem.line !== undefined && problem.line !== null;
  // The service's detail often names the place already ("line 3, column 3 (ay_m_s2): …"): say it once.
  const alreadySaid = inFile && String(problem.detail || "").includes(`line ${problem.line}`);
  if (where.length && !alreadySaid) lines.push(inFile ? `In the file at ${where.join(", ")}.` : `About the ${where.join(", ")}.`);
  if (Array.isArray(problem.errors)) {
    for (const item of problem.errors.slice(0, 5)) {
      lines.push(typeof item === "string" ? item : [item.field || item.pointer, item.detail || item.message].filter(Boolean).join(": "));
    }
  }
  return { title, lines: lines.filter(Boolean) };
}
