// Unit tests of the dashboard's formatting helpers (static/format.js), run with `node --test`.
// Expected strings are written out by hand from the rules the page promises (three significant
// figures, class words, problem+json in words), not produced by the code under test.

import assert from "node:assert/strict";
import test from "node:test";
import { explainProblem, fileNamePart, num, operatorReportFileName, pageWords, progressFraction, riskClass, shortId, sourceLabel, subjectFieldLabel, utcFromLocalInput } from "../../static/format.js";

test("figures are shown to three significant figures", () => {
  assert.equal(num(0.123456), "0.123");
  assert.equal(num(512.33), "512");
  assert.equal(num(11.33), "11.3");
  assert.equal(num(0.5645), "0.565");
  assert.equal(num(1234.5), "1230");
  assert.equal(num(-0.0421), "-0.0421");
  assert.equal(num(0), "0");
  assert.equal(num(null), "—");
  assert.equal(num(undefined), "—");
  assert.equal(num(2.5e-7), "2.50e-7");
});

test("risk classes map to words and a colour tone", () => {
  assert.deepEqual([riskClass("low").tone, riskClass("moderate").tone, riskClass("high").tone], ["ok", "warn", "bad"]);
  assert.deepEqual(
    [riskClass("below_action").tone, riskClass("above_action").tone, riskClass("above_limit").tone],
    ["ok", "warn", "bad"],
  );
  assert.equal(riskClass("above_limit").label, "Above the exposure limit value");
  assert.equal(riskClass(null).tone, "none");
  assert.equal(riskClass("new_class").label, "new class");
});

test("job progress is a fraction whether sent as 0…1 or as a percentage", () => {
  assert.equal(progressFraction(0.25), 0.25);
  assert.equal(progressFraction(50), 0.5);
  assert.equal(progressFraction(100), 1);
  assert.equal(progressFraction(-3), 0);
  assert.equal(progressFraction(undefined), null);
});

test("a bad recording's problem names the line, column and field", () => {
  const explained = explainProblem({
    status: 422,
    problem: {
      type: "/problems/invalid-recording",
      title: "Unprocessable Entity",
      status: 422,
      detail: "expected a number, found \"abc\"",
      line: 3,
      column: 3,
      field: "ay_m_s2",
    },
  });
  assert.equal(explained.title, "The recording could not be read");
  assert.deepEqual(explained.lines, ["Expected a number, found \"abc\"", "In the file at line 3, column 3, field “ay_m_s2”."]);
});

test("a refused key and an oversized file are said plainly", () => {
  assert.equal(explainProblem({ status: 401, problem: { title: "Unauthorized" } }).title, "The API key was not accepted");
  assert.equal(explainProblem({ status: 413, problem: { title: "Payload Too Large" } }).title, "The file is too large for the server");
  const unreachable = explainProblem(new Error("Failed to fetch"));
  assert.equal(unreachable.title, "Failed to fetch");
});

test("the service's problem types get titles a person understands", () => {
  const queueFull = explainProblem({ status: 503, problem: { type: "/problems/queue-full", title: "Service Unavailable", detail: "the job queue is full; retry later" } });
  assert.equal(queueFull.title, "The server is busy");
  assert.equal(queueFull.lines[0], "The job queue is full; retry later");
  const validation = explainProblem({ status: 422, problem: { type: "/problems/validation", title: "Unprocessable Entity", detail: "body mass must be positive", field: "subject.body_mass_kg" } });
  assert.equal(validation.title, "Some values were not accepted");
  assert.deepEqual(validation.lines, ["Body mass must be positive", "About the field “subject.body_mass_kg”."]);
});

test("a location the detail already names is not repeated", () => {
  const explained = explainProblem({
    status: 422,
    problem: { type: "/problems/invalid-recording", title: "Unprocessable Entity", detail: "line 3, column 3 (ay_m_s2): not a number: \"abc\"", line: 3, column: 3, field: "ay_m_s2" },
  });
  assert.deepEqual(explained, { title: "The recording could not be read", lines: ["Line 3, column 3 (ay_m_s2): not a number: \"abc\""], code: null });
});

test("a problem's code picks the words, before its type, and is handed on to quote", () => {
  const cell = explainProblem({
    status: 422,
    problem: { type: "/problems/invalid-recording", code: "non_numeric_cell", title: "Unprocessable Entity", status: 422, detail: "not a number: \"abc\"", line: 3, column: 3, field: "ay_m_s2" },
  });
  assert.deepEqual(cell, {
    title: "A value in the recording is not a number",
    lines: [
      "Not a number: \"abc\"",
      "In the file at line 3, column 3, field “ay_m_s2”.",
      "Each cell must be a plain number such as 0.25 (with a decimal point, without units).",
    ],
    code: "non_numeric_cell",
  });
  const truncated = explainProblem({ status: 422, problem: { type: "/problems/invalid-recording", code: "truncated_row", detail: "line 7: 3 of 4 columns", line: 7 } });
  assert.equal(truncated.title, "A row of the recording is incomplete");
  assert.deepEqual(truncated.lines, ["Line 7: 3 of 4 columns", "Every row needs a value in each column; the file may have been cut short."]);
  const range = explainProblem({ status: 422, problem: { type: "/problems/validation", code: "invalid_input", detail: "body mass must be positive", field: "subject.body_mass_kg" } });
  assert.equal(range.title, "A value is out of range");
  assert.deepEqual(range.lines, ["Body mass must be positive", "About the field “subject.body_mass_kg”.", "Correct the marked field and try again."]);
  const body = explainProblem({ status: 422, problem: { type: "/problems/validation", code: "invalid_body", detail: "unknown variant `fast`", field: "options.integrator" } });
  assert.equal(body.title, "Some values were not accepted");
  assert.equal(body.code, "invalid_body");
  const gone = explainProblem({ status: 404, problem: { type: "/problems/not-found", code: "unknown_recording", title: "Not Found", detail: "no recording with this id" } });
  assert.deepEqual(gone, { title: "The recording was not found", lines: ["No recording with this id", "It may have been deleted: upload it again."], code: "unknown_recording" });
  const big = explainProblem({ status: 413, problem: { type: "/problems/payload-too-large", code: "payload_too_large", title: "Payload Too Large", detail: "" } });
  assert.deepEqual(big, { title: "The file is too large for the server", lines: ["Split the recording, or ask the administrator to raise the upload limit."], code: "payload_too_large" });
});

test("an unknown code falls back to the type's words, and shows the code all the same", () => {
  const explained = explainProblem({ status: 422, problem: { type: "/problems/invalid-recording", code: "some_new_reason", title: "Unprocessable Entity", detail: "odd file" } });
  assert.deepEqual(explained, { title: "The recording could not be read", lines: ["Odd file"], code: "some_new_reason" });
  const busy = explainProblem({ status: 503, problem: { type: "/problems/queue-full", code: "not_yet_known", title: "Service Unavailable", detail: "" } });
  assert.equal(busy.title, "The server is busy");
});

test("a delete refused while the assessment runs says so, with what to do", () => {
  const busy = explainProblem({
    status: 409,
    problem: { type: "/problems/conflict", code: "assessment_busy", title: "Conflict", status: 409, detail: "the assessment is queued" },
  });
  assert.deepEqual(busy, {
    title: "The assessment is still being computed",
    lines: ["The assessment is queued", "It, or a what-if scenario of it, is queued or running: wait until that is done or has failed, then delete it."],
    code: "assessment_busy",
  });
});

test("where a subject value came from, in words", () => {
  assert.equal(sourceLabel("request"), "given");
  assert.equal(sourceLabel("operator"), "operator's profile");
  assert.equal(sourceLabel("default"), "default");
  assert.equal(sourceLabel(undefined), null);
  assert.equal(sourceLabel("some_new_source"), "some new source");
  assert.equal(subjectFieldLabel("body_mass_kg"), "body mass");
  assert.equal(subjectFieldLabel("subject.age_years"), "age");
  assert.equal(subjectFieldLabel("exposure.age_start_years"), "age at start");
  assert.equal(subjectFieldLabel("exposure_years"), "years of exposure");
  assert.equal(subjectFieldLabel("days_per_year"), "days per year");
  assert.equal(subjectFieldLabel("sex"), "sex");
});

test("a local date-time field becomes RFC 3339 UTC, whole seconds without a fraction", () => {
  const sent = utcFromLocalInput("2026-03-04T09:00");
  assert.match(sent, /^\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:00Z$/);
  // The same instant as the reader's local 4 March 2026, 09:00.
  const back = new Date(sent);
  assert.deepEqual([back.getFullYear(), back.getMonth(), back.getDate(), back.getHours(), back.getMinutes()], [2026, 2, 4, 9, 0]);
  assert.match(utcFromLocalInput("2026-03-04T09:00:30.5"), /^2026-03-0[345]T\d{2}:\d{2}:30\.500Z$/);
  assert.equal(utcFromLocalInput(""), null);
  assert.equal(utcFromLocalInput("4 March"), null);
  assert.equal(utcFromLocalInput("2026-13-40T09:00"), null);
});

test("ids are shortened to eight characters, short ones kept whole", () => {
  assert.equal(shortId("0192f0a3-1234-7abc-8def-000000000000"), "0192f0a3…");
  assert.equal(shortId("abc"), "abc");
});

test("downloaded files get names from the operator and the period", () => {
  assert.equal(operatorReportFileName("op-7", "2026-03-01", "2026-03-31"), "op-7-2026-03-01-2026-03-31.pdf");
  assert.equal(operatorReportFileName("Jane Doe / night", "", "2026-03-31"), "Jane-Doe-night-start-2026-03-31.pdf");
  assert.equal(operatorReportFileName("op-7"), "op-7-start-end.pdf");
  assert.equal(fileNamePart("../etc"), "etc");
  assert.equal(fileNamePart(""), "unnamed");
});

test("the service's API instructions become the page's words", () => {
  assert.equal(
    pageWords("1 recording(s) name no day, so they count in no day and no working life; date each with PATCH /api/v1/recordings/{id} {\"measured_at\": \"2026-03-04T08:00:00Z\"}"),
    "1 recording(s) name no day, so they count in no day and no working life; date each below.",
  );
  assert.equal(pageWords("a working life needs it (PATCH the operator)"), "a working life needs it (correct the operator’s profile on its page, under “Edit the profile”)");
  const explained = explainProblem({ status: 422, problem: { code: "invalid_operator", detail: "birth_year: the operator has none; a working life needs it (PATCH the operator)" } });
  assert.ok(!explained.lines.join(" ").includes("PATCH"));
});

test("the upload form follows the kind of file, and a refusal finds its field", async () => {
  const { fileKind, fieldOfProblem } = await import("../../static/new-assessment.js");
  assert.equal(fileKind({ name: "seat.WAV", type: "" }), "wav");
  assert.equal(fileKind({ name: "seat.csv", type: "text/csv" }), "csv");
  assert.equal(fileKind({ name: "seat.bin", type: "" }), "raw");
  assert.equal(fileKind({ name: "seat", type: "application/json" }), "json");
  assert.equal(fileKind(null), null);
  assert.equal(fieldOfProblem({ code: "sample_rate_mismatch", line: 2, field: "time_s" }), "sample_rate_hz");
  assert.equal(fieldOfProblem({ code: "invalid_scale", field: "scale_ms2_per_unit" }), "scale_ms2_per_unit");
  assert.equal(fieldOfProblem({ code: "invalid_input", field: "subject.body_mass_kg" }), "body_mass_kg");
  assert.equal(fieldOfProblem({ code: "non_numeric_cell", line: 3, field: "ay_m_s2" }), null);
});

test("the Directive verdict takes the worse of the A(8) and VDV classes", async () => {
  const { worseClass } = await import("../../static/explain.js");
  assert.equal(worseClass("below_action", "above_action"), "above_action");
  assert.equal(worseClass("above_limit", "above_action"), "above_limit");
  assert.equal(worseClass(null, "below_action"), "below_action");
  assert.equal(worseClass(undefined, undefined), null);
});
