// The spinedose HTTP API as the dashboard uses it: Bearer auth, problem+json errors,
// an XMLHttpRequest upload (for upload progress events) and plain fetch for the rest.

const KEY_STORAGE = "spinedose.api_key";
const BASE = "/api/v1";

/** The API key for this tab (sessionStorage: gone when the tab closes). */
export const apiKey = {
  get: () => sessionStorage.getItem(KEY_STORAGE),
  set: (key) => sessionStorage.setItem(KEY_STORAGE, key),
  clear: () => sessionStorage.removeItem(KEY_STORAGE),
};

/**
 * A failed request. `problem` is the RFC 9457 problem document when the server sent one
 * (title, detail, status and, for bad recordings, line / column / field), else a stand-in.
 */
export class ApiError extends Error {
  constructor(status, problem) {
    super(problem.detail || problem.title || `HTTP ${status}`);
    this.name = "ApiError";
    this.status = status;
    this.problem = problem;
  }
}

function authHeaders(extra = {}) {
  const key = apiKey.get();
  return key ? { ...extra, Authorization: `Bearer ${key}` } : extra;
}

async function problemFrom(response) {
  const type = response.headers.get("content-type") || "";
  if (type.includes("json")) {
    try {
      return await response.json();
    } catch {
      /* fall through to the stand-in */
    }
  }
  let text = "";
  try {
    text = (await response.text()).trim();
  } catch {
    /* no body */
  }
  return { title: response.statusText || `HTTP ${response.status}`, status: response.status, detail: text.slice(0, 300) };
}

async function request(method, path, { json, accept = "application/json", signal } = {}) {
  const headers = authHeaders({ Accept: accept });
  let body;
  if (json !== undefined) {
    headers["Content-Type"] = "application/json";
    body = JSON.stringify(json);
  }
  let response;
  try {
    response = await fetch(path, { method, headers, body, signal });
  } catch (err) {
    if (err.name === "AbortError") throw err;
    throw new ApiError(0, { title: "The server could not be reached", detail: String(err.message || err) });
  }
  if (!response.ok) throw new ApiError(response.status, await problemFrom(response));
  return response;
}

/** Checks a key by making one authenticated call with it; resolves when the server accepts it. */
export async function checkKey(key) {
  const response = await fetch(`${BASE}/recordings?limit=1`, {
    headers: { Accept: "application/json", Authorization: `Bearer ${key}` },
  }).catch((err) => {
    throw new ApiError(0, { title: "The server could not be reached", detail: String(err.message || err) });
  });
  if (!response.ok) throw new ApiError(response.status, await problemFrom(response));
}

/**
 * Uploads a recording as multipart (`metadata` JSON with the labels, then `file`) with XMLHttpRequest
 * so that `onProgress(loaded, total)` sees upload progress. Decoding options (`units`,
 * `sample_rate_hz`) go in the query string, as the service reads them. Resolves with the summary.
 */
export function uploadRecording(file, { labels = {}, options = {} }, onProgress) {
  return new Promise((resolve, reject) => {
    const form = new FormData();
    form.append("metadata", new Blob([JSON.stringify(labels)], { type: "application/json" }), "metadata.json");
    form.append("file", file, file.name);
    const query = new URLSearchParams();
    for (const [name, value] of Object.entries(options)) {
      if (value !== undefined && value !== null && value !== "") query.set(name, String(value));
    }
    const search = query.toString();
    const xhr = new XMLHttpRequest();
    xhr.open("POST", `${BASE}/recordings${search ? `?${search}` : ""}`);
    for (const [name, value] of Object.entries(authHeaders({ Accept: "application/json" }))) {
      xhr.setRequestHeader(name, value);
    }
    xhr.upload.addEventListener("progress", (event) => {
      if (event.lengthComputable) onProgress(event.loaded, event.total);
    });
    xhr.addEventListener("load", () => {
      let parsed = null;
      try {
        parsed = JSON.parse(xhr.responseText);
      } catch {
        /* not JSON */
      }
      if (xhr.status >= 200 && xhr.status < 300 && parsed) {
        resolve(parsed);
      } else {
        const problem = parsed && typeof parsed === "object"
          ? parsed
          : { title: xhr.statusText || `HTTP ${xhr.status}`, detail: (xhr.responseText || "").slice(0, 300) };
        reject(new ApiError(xhr.status, problem));
      }
    });
    xhr.addEventListener("error", () =>
      reject(new ApiError(0, { title: "The upload did not reach the server", detail: "The connection failed." })),
    );
    xhr.addEventListener("abort", () =>
      reject(new ApiError(0, { title: "The upload was cancelled", detail: "" })),
    );
    xhr.send(form);
  });
}

/** `POST /api/v1/assessments` → the queued assessment (202). */
export async function createAssessment(body) {
  return (await request("POST", `${BASE}/assessments`, { json: body })).json();
}

/** `POST /api/v1/assessments/{id}/what-if` with one scenario → the queued what-if assessment (202). */
export async function createWhatIf(id, scenario) {
  return (await request("POST", `${BASE}/assessments/${encodeURIComponent(id)}/what-if`, { json: scenario })).json();
}

/** `GET /api/v1/assessments/{id}` → status, progress and, when done, the report. */
export async function getAssessment(id, signal) {
  return (await request("GET", `${BASE}/assessments/${encodeURIComponent(id)}`, { signal })).json();
}

/** `DELETE /api/v1/assessments/{id}` → 204; a 409 `assessment_busy` (queued or running) rejects with its problem. */
export async function deleteAssessment(id) {
  await request("DELETE", `${BASE}/assessments/${encodeURIComponent(id)}`);
}

/**
 * `GET /api/v1/assessments?limit=&cursor=&kind=` → `{ items, next_cursor }`. The items are summaries (figures,
 * labels, kind, status; no `report`, which only `include: "report"` adds).
 */
export async function listAssessments({ limit = 10, cursor, kind, include } = {}) {
  const query = new URLSearchParams({ limit: String(limit) });
  if (cursor) query.set("cursor", cursor);
  if (kind) query.set("kind", kind);
  if (include) query.set("include", include);
  return (await request("GET", `${BASE}/assessments?${query}`)).json();
}

/** `GET /api/v1/recordings/{id}` → the recording summary (labels, rate, duration). */
export async function getRecording(id) {
  return (await request("GET", `${BASE}/recordings/${encodeURIComponent(id)}`)).json();
}

/** `PATCH /api/v1/recordings/{id}` with `{ measured_at }` (RFC 3339) → the recording summary. */
export async function updateRecording(id, changes) {
  return (await request("PATCH", `${BASE}/recordings/${encodeURIComponent(id)}`, { json: changes })).json();
}

/** The SVG text of one server-rendered plot (needs the Bearer header, hence not an <img src>). */
export async function fetchPlot(id, name, signal) {
  const path = `${BASE}/assessments/${encodeURIComponent(id)}/plots/${encodeURIComponent(name)}.svg`;
  return (await request("GET", path, { accept: "image/svg+xml", signal })).text();
}

/** `GET /api/v1/operators?sort=&limit=&cursor=&vehicle_id=` → `{ items, next_cursor }`. */
export async function listOperators({ sort = "risk", limit = 20, cursor, vehicleId } = {}) {
  const query = new URLSearchParams({ sort, limit: String(limit) });
  if (cursor) query.set("cursor", cursor);
  if (vehicleId) query.set("vehicle_id", vehicleId);
  return (await request("GET", `${BASE}/operators?${query}`)).json();
}

/**
 * `GET /api/v1/operators/{id}` → the operator with its last-30-day figures, its `undated_recordings`,
 * `profile_mismatches` and `warnings`.
 */
export async function getOperator(id, signal) {
  return (await request("GET", `${BASE}/operators/${encodeURIComponent(id)}`, { signal })).json();
}

/** `GET /api/v1/operators/{id}/days` → the days, oldest first. */
export async function operatorDays(id, signal) {
  return (await request("GET", `${BASE}/operators/${encodeURIComponent(id)}/days`, { signal })).json();
}

/** The days as CSV text (`Accept: text/csv`). */
export async function operatorDaysCsv(id) {
  return (await request("GET", `${BASE}/operators/${encodeURIComponent(id)}/days`, { accept: "text/csv" })).text();
}

/** `GET /api/v1/operators/{id}/working-life`; a 422 (no birth year, no S_ed yet) rejects with its problem. */
export async function operatorWorkingLife(id, signal) {
  return (await request("GET", `${BASE}/operators/${encodeURIComponent(id)}/working-life`, { signal })).json();
}

/** The SVG text of an operator plot (`days` or `working-life`). */
export async function fetchOperatorPlot(id, name, signal) {
  const path = `${BASE}/operators/${encodeURIComponent(id)}/plots/${encodeURIComponent(name)}.svg`;
  return (await request("GET", path, { accept: "image/svg+xml", signal })).text();
}

/** `POST /api/v1/operators` with `{ external_id, …profile }` → the operator (201); 409 when the id is taken. */
export async function createOperator(body) {
  return (await request("POST", `${BASE}/operators`, { json: body })).json();
}

/** `PATCH /api/v1/operators/{id}` (JSON merge patch: `null` clears a field) → the operator. */
export async function patchOperator(id, changes) {
  return (await request("PATCH", `${BASE}/operators/${encodeURIComponent(id)}`, { json: changes })).json();
}

/**
 * `DELETE /api/v1/operators/{id}`: plain (409 while recordings carry its id), `cascade` (with its recordings
 * and their assessments) or `erase` (everything stored of it, audited as an erasure).
 */
export async function deleteOperator(id, { cascade = false, erase = false } = {}) {
  const query = erase ? "?erase=true" : cascade ? "?cascade=true" : "";
  await request("DELETE", `${BASE}/operators/${encodeURIComponent(id)}${query}`);
}

/** Any API document as a Blob (the key goes in the header, which a plain link cannot send). */
export async function fetchBlob(path, accept) {
  return (await request("GET", `${BASE}${path}`, { accept })).blob();
}

/** `GET /api/v1/assessments/{id}/report.pdf` as a Blob. */
export const assessmentPdf = (id) => fetchBlob(`/assessments/${encodeURIComponent(id)}/report.pdf`, "application/pdf");

/** `GET /api/v1/operators/{id}/report.pdf?from&to` as a Blob (an empty bound is left open). */
export function operatorPdf(id, { from, to } = {}) {
  const query = new URLSearchParams();
  if (from) query.set("from", from);
  if (to) query.set("to", to);
  const search = query.toString();
  return fetchBlob(`/operators/${encodeURIComponent(id)}/report.pdf${search ? `?${search}` : ""}`, "application/pdf");
}

/** `GET /api/v1/recordings?operator_id=&vehicle_id=&limit=&cursor=` → `{ items, next_cursor }`, newest first. */
export async function listRecordings({ operatorId, vehicleId, limit = 20, cursor } = {}) {
  const query = new URLSearchParams({ limit: String(limit) });
  if (operatorId) query.set("operator_id", operatorId);
  if (vehicleId) query.set("vehicle_id", vehicleId);
  if (cursor) query.set("cursor", cursor);
  return (await request("GET", `${BASE}/recordings?${query}`)).json();
}

/** `GET /api/v1/assessments?recording_id=` → every assessment of a recording (measured and scenarios), newest first. */
export async function recordingAssessments(recordingId) {
  const items = [];
  let cursor;
  do {
    const query = new URLSearchParams({ recording_id: recordingId, limit: "100" });
    if (cursor) query.set("cursor", cursor);
    const page = await (await request("GET", `${BASE}/assessments?${query}`)).json();
    items.push(...page.items);
    cursor = page.next_cursor ?? null;
  } while (cursor);
  return items;
}

/** `DELETE /api/v1/recordings/{id}` (`cascade`: with its assessments); 409 `recording_in_use` without it. */
export async function deleteRecording(id, { cascade = false } = {}) {
  await request("DELETE", `${BASE}/recordings/${encodeURIComponent(id)}${cascade ? "?cascade=true" : ""}`);
}
