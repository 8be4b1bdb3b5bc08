// Real-browser test of the dashboard: Debian's headless Chromium driven by playwright-core.
//
//   node tests/browser/dashboard.mjs BASE_URL API_KEY EXAMPLE_FILE [ARTIFACT_DIR] [CHANNELS_FILE]
//
// Signs in (a wrong key first, which must be refused in words), uploads EXAMPLE_FILE, waits for the
// result, checks that every headline card shows the figure and class of the API's own report, that the
// per-axis tables match it, that the five server plots are inline SVG with content, that a broken file
// gets a readable problem (with its code), that a second assessment with non-default Advanced options
// sends exactly those options, which the API's `request.options` echoes and the result page shows, that
// the subject and exposure fields the operator's profile can give start empty and are sent only when typed
// (the API's `report.subject.source` then says "request", else "operator" or "default"), that
// the result page shows the assessment's kind and where each subject value came from (the API's
// `report.subject.source`), and that the list shows the assessments from the API's summaries. On the
// operator page it dates an undated recording and re-assesses an assessment the profile no longer
// matches; then it opens a superseded assessment (the notice links to the newer one) and deletes it
// through the confirmation. axe-core runs on every view it visits (sign-in, form with the Advanced part
// open, upload problem, result, result problem, list, operator, superseded result, delete confirmation;
// light and dark scheme, and at phone width where the layout changes), and any violation fails the test. Screenshots (desktop and 390 px
// phone width) go to ARTIFACT_DIR (default tests/artifacts/). With CHANNELS_FILE (a CSV with floor and
// head channels) it also checks the seat-isolation and model-against-the-head figures and plots of its
// result, runs a what-if from the result page's form and checks the comparison shown against the API's.
// Then (issue 29) it checks that the upload form starts fresh for each upload (nothing of the previous one
// carried over), follows the kind of file (a WAV: channels and scale, no sample rate; .wav in the picker) and
// shows a refusal beside the field it names (a PCM WAV without its scale, a sample rate the file
// contradicts); that each result shows a verdict per regulation (the API's classes) and a "What this means"
// panel per figure, and the footer both ISO 2631-5 editions; it creates, edits and deletes operators from
// the fleet and operator pages (a refusal beside its field, the cascade choice), saves the operator PDF for
// a period, the days and the fleet as CSV and an assessment's PDF (fetched with the key, named after the
// operator and the period); runs a duration scenario on a recording without floor_z (the seat scenario
// disabled with its reason; the scenario's page says so at the top and leads with the comparison); and
// lists the recordings (operator filter), one recording's assessments by standing, assesses it again with
// other parameters and deletes a recording (refused while assessments refer to it, then with them).
// Exit code 0 only when everything held.

import { mkdir, readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = path.dirname(fileURLToPath(import.meta.url));
const [baseUrl, apiKey, examplePath, artifactArg, channelsPath] = process.argv.slice(2);
if (!baseUrl || !apiKey || !examplePath) {
  console.error("usage: node dashboard.mjs BASE_URL API_KEY EXAMPLE_FILE [ARTIFACT_DIR]");
  process.exit(2);
}
const artifacts = path.resolve(artifactArg || path.join(here, "..", "artifacts"));
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const RESULT_TIMEOUT_MS = 180_000;

// The flags this machine needs (.library/env/machines/rust.md): no sandbox as root, and no
// background networking, which the closed network refuses many times a second.
const CHROMIUM_ARGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];

let failures = 0;
function check(condition, message) {
  if (condition) {
    console.log(`ok   ${message}`);
  } else {
    failures += 1;
    console.error(`FAIL ${message}`);
  }
}

/** The displayed text agrees with `expected` to the three significant figures the page shows. */
function sameToThreeFigures(shown, expected) {
  const value = Number(shown.replace(/[\u2212]/g, "-"));
  if (!Number.isFinite(value)) return false;
  if (expected === 0) return value === 0;
  const halfUlp = 0.5 * 10 ** (Math.floor(Math.log10(Math.abs(expected))) - 2);
  return Math.abs(value - expected) <= halfUlp * (1 + 1e-9);
}

// axe-core's own build, read from node_modules (pinned in package-lock.json) and evaluated in the page.
const AXE_SOURCE = await readFile(createRequire(import.meta.url).resolve("axe-core/axe.min.js"), "utf8");
const axeViews = [];

/**
 * Runs axe-core with its default rules (WCAG 2 A and AA, and its best practices) on the page as it is
 * now, in the light and the dark colour scheme; one failed check per scheme with violations, each
 * violation printed with its id, impact, help and target selectors. Rules axe cannot decide ("needs
 * review", e.g. contrast over a gradient) are printed too, without failing.
 */
async function axeCheck(page, view) {
  for (const scheme of ["light", "dark"]) {
    await page.emulateMedia({ colorScheme: scheme });
    if (!(await page.evaluate(() => typeof window.axe?.run === "function"))) await page.evaluate(AXE_SOURCE);
    const result = await page.evaluate(async () => {
      const outcome = await window.axe.run(document, { resultTypes: ["violations"] });
      const shape = (rule) => ({
        id: rule.id,
        impact: rule.impact,
        help: rule.help,
        targets: rule.nodes.map((node) => node.target.join(" ")),
        summary: rule.nodes[0]?.failureSummary?.replace(/\s+/g, " ") ?? "",
      });
      return { version: window.axe.version, violations: outcome.violations.map(shape), incomplete: outcome.incomplete.map(shape) };
    });
    for (const v of result.violations) {
      console.error(`     axe violation on ${view} (${scheme}): ${v.id} [${v.impact}] ${v.help}`);
      for (const target of v.targets) console.error(`       at ${target}`);
      if (v.summary) console.error(`       ${v.summary}`);
    }
    for (const v of result.incomplete) {
      // With resultTypes ["violations"], axe lists one element per undecided rule.
      console.log(`     (axe cannot decide ${v.id} on ${view} (${scheme}), e.g. for ${v.targets[0]})`);
    }
    check(
      result.violations.length === 0,
      `axe-core ${result.version}: no violations on ${view} (${scheme} scheme)${result.violations.length ? `: ${result.violations.map((v) => v.id).join(", ")}` : ""}`,
    );
  }
  await page.emulateMedia({ colorScheme: "light" });
  axeViews.push(view);
}

async function api(pathname) {
  const response = await fetch(new URL(pathname, baseUrl), { headers: { Authorization: `Bearer ${apiKey}` } });
  if (!response.ok) throw new Error(`GET ${pathname}: HTTP ${response.status} ${await response.text()}`);
  return response;
}

// Where each card's figure and class live in the report (DESIGN.md's contract), read independently
// of the page's own code.
const CARDS = {
  s_ed: { value: (r) => r.iso2631_5?.s_ed_mpa, class: (r) => r.iso2631_5?.s_ed_risk },
  r: { value: (r) => r.iso2631_5?.r, class: (r) => r.iso2631_5?.r_risk },
  s_d_2018: { value: (r) => r.iso2631_5_2018?.s_d_mpa },
  r_2018: { value: (r) => r.iso2631_5_2018?.r, class: (r) => r.iso2631_5_2018?.r_risk },
  p_2018: { value: (r) => (r.iso2631_5_2018 ? r.iso2631_5_2018.p_injury * 100 : undefined), class: (r) => r.iso2631_5_2018?.r_risk },
  a8: { value: (r) => r.iso2631_1?.a8_ms2, class: (r) => r.iso2631_1?.eu_2002_44?.a8 },
  vdv: { value: (r) => r.iso2631_1?.vdv_daily_ms175, class: (r) => r.iso2631_1?.eu_2002_44?.vdv },
  l5s1_max: { value: (r) => r.spine?.l5s1_force_n?.max },
  irf_max: { value: (r) => r.irf?.model?.max_percent },
};
const PLOTS = ["seat_acceleration", "l5s1_force", "seat_force", "r_by_year", "r_by_year_2018", "irf_curve"];
// The body's `options` and the server's defaults (the API's `request.options` fills each one in).
const DEFAULT_OPTIONS = { gravity_removal: "mean", integrator: "rk4", seat_contact: "linear", mass_scaling: "proportional", limits: "eu" };
// The Advanced choices of the second assessment: every one but gravity removal off its default.
const CHOSEN_OPTIONS = { integrator: "exact", seat_contact: "compression-only", mass_scaling: "masses-only", limits: "de" };
// Where each subject and exposure value of a report came from (`report.subject.source`), and the page's words.
const SOURCE_FIELDS = ["sex", "body_mass_kg", "age_years", "age_start_years", "exposure_years", "days_per_year"];
const SOURCE_WORDS = { request: "given", operator: "operator's profile", default: "default" };
// The form's fields for those values: the body part each goes in, and what the server takes when the field is
// left empty and the operator's profile lacks it (DESIGN's defaults; age is age at start + years of exposure).
const PROFILE_FIELDS = {
  days_per_year: { part: "exposure", fallback: "240", value: () => 240 },
  age_start_years: { part: "exposure", fallback: "20", value: () => 20 },
  exposure_years: { part: "exposure", fallback: "45", value: () => 45 },
  age_years: { part: "subject", fallback: "age at start + years of exposure", value: (e) => e.age_start_years + e.exposure_years },
  body_mass_kg: { part: "subject", fallback: "75", value: () => 75 },
  sex: { part: "subject", fallback: "male", value: () => "male" },
};
const OPTION_LABELS = {
  gravity_removal: "Gravity removal",
  integrator: "Spine model integrator",
  seat_contact: "Seat contact",
  mass_scaling: "Mass scaling",
  limits: "Exposure limits",
};

/** Keys in a fixed order, so two objects compare by JSON text. */
const sorted = (object) => (object && typeof object === "object" ? Object.fromEntries(Object.entries(object).sort(([a], [b]) => a.localeCompare(b))) : object);
const sameObject = (a, b) => JSON.stringify(sorted(a)) === JSON.stringify(sorted(b));

const DIRECTIVE_ORDER = { below_action: 0, above_action: 1, above_limit: 2 };
const DIRECTIVE_WORDS = { below_action: /below the exposure action value/, above_action: /above the action value: the employer must act/, above_limit: /above the limit value: the operator must not be exposed/ };

/** A verdict per regulation at the top (the worse Directive class, the R classes of both editions) and a panel per figure. */
async function checkVerdictsShown(page, report, label) {
  const eu = report.iso2631_1?.eu_2002_44;
  const worse = eu ? (DIRECTIVE_ORDER[eu.vdv] > DIRECTIVE_ORDER[eu.a8] ? eu.vdv : eu.a8) : null;
  const verdict = async (key) => {
    const item = page.locator(`#verdicts [data-verdict="${key}"]`);
    return (await item.count()) === 1 ? { code: await item.getAttribute("data-class"), text: (await item.innerText()).trim() } : null;
  };
  const directive = await verdict("directive");
  check(Boolean(directive) && directive.code === worse && DIRECTIVE_WORDS[worse].test(directive.text), `${label}: the Directive verdict is the API's worse class ${worse}: "${directive?.text}"`);
  const v2004 = await verdict("iso2631_5_2004");
  check(Boolean(v2004) && v2004.code === report.iso2631_5?.r_risk && v2004.text.startsWith("ISO 2631-5:2004"), `${label}: the ISO 2631-5:2004 verdict carries the API's R class ${report.iso2631_5?.r_risk}: "${v2004?.text}"`);
  const v2018 = await verdict("iso2631_5_2018");
  check(Boolean(v2018) && v2018.code === report.iso2631_5_2018?.r_risk && v2018.text.startsWith("ISO 2631-5:2018"), `${label}: the ISO 2631-5:2018 verdict carries the API's class ${report.iso2631_5_2018?.r_risk}: "${v2018?.text}"`);
  const panels = await page.locator("#cards [data-card]").evaluateAll((cards) => cards.filter((c) => c.dataset.value !== "").map((c) => [c.dataset.card, Boolean(c.querySelector("details.explain summary")) && /Measures:[\s\S]*Threshold:[\s\S]*Usually lowered by:/.test(c.querySelector("details.explain").textContent)]));
  check(panels.length > 0 && panels.every(([, has]) => has), `${label}: every figure shown has a “What this means” panel (measures, threshold, what lowers it): ${panels.filter(([, has]) => !has).map(([k]) => k).join(", ") || "all"}`);
  const footer = (await page.locator(".site-footer").innerText()).trim();
  check(footer.includes("ISO 2631-5:2004") && footer.includes("ISO 2631-5:2018"), `the footer names both ISO 2631-5 editions: "${footer}"`);
  const spellings = await page.locator("#view-result").evaluate((el) => (el.innerText.match(/m\/s\^?1\.75|m\/s<sup>|m\/s2\b/g) || []).length);
  check(spellings === 0, `${label}: one spelling per unit (m/s¹·⁷⁵, m/s²): ${spellings} other spelling(s)`);
}

/** The cards and the per-axis tables on the page agree with `report` (the API's own). */
async function checkReportShown(page, report, label) {
  await checkVerdictsShown(page, report, label);
  for (const [key, source] of Object.entries(CARDS)) {
    const card = page.locator(`#cards [data-card="${key}"]`);
    check((await card.count()) === 1, `${label}: card ${key} is present`);
    const expected = source.value(report);
    const dataValue = await card.getAttribute("data-value");
    const shown = (await card.locator(".figure").textContent()).trim();
    if (typeof expected === "number") {
      check(Number(dataValue) === expected, `${label}: card ${key} holds the report's value ${expected} (page: ${dataValue})`);
      check(sameToThreeFigures(shown, expected), `${label}: card ${key} shows ${shown} for ${expected}`);
    } else {
      check(dataValue === "" && shown === "—", `${label}: card ${key} shows "—" for a section the report leaves null`);
    }
    if (source.class) {
      const expectedClass = source.class(report);
      if (expectedClass) {
        const shownClass = await card.locator(".stat-class").getAttribute("data-class");
        check(shownClass === expectedClass, `${label}: card ${key} carries the report's class ${expectedClass} (page: ${shownClass})`);
        const tone = { low: "ok", below_action: "ok", moderate: "warn", above_action: "warn", high: "bad", above_limit: "bad" }[expectedClass];
        check((await card.getAttribute("class")).includes(`tone-${tone}`), `${label}: card ${key} is coloured ${tone} for ${expectedClass}`);
      }
    }
  }
  for (const axis of ["x", "y", "z"]) {
    const aw = report.iso2631_1?.axes?.[axis]?.a_w_ms2;
    if (typeof aw === "number") {
      const cell = (await page.locator(`#iso1-table td[data-axis="${axis}"][data-field="a_w_ms2"]`).textContent()).trim();
      check(sameToThreeFigures(cell, aw), `${label}: ISO 2631-1 table: a_w ${axis} shows ${cell} for ${aw}`);
    }
    const peaks = report.iso2631_5?.axes?.[axis]?.peaks;
    if (typeof peaks === "number") {
      const cell = (await page.locator(`#iso5-table td[data-axis="${axis}"][data-field="peaks"]`).textContent()).trim();
      check(Number(cell.replace(/,/g, "")) === peaks, `${label}: ISO 2631-5 table: peaks ${axis} shows ${cell} for ${peaks}`);
    }
  }
}

/** The "Options used" list on the result page shows `options` (the API's `request.options`), one row each. */
async function checkOptionsShown(page, options, label) {
  for (const [name, value] of Object.entries(DEFAULT_OPTIONS)) {
    const expected = options?.[name];
    const row = page.locator(`#options-used dd[data-option="${name}"]`);
    const shown = (await row.count()) === 1 ? await row.getAttribute("data-value") : null;
    const text = shown === null ? "" : (await row.innerText()).trim();
    check(
      shown === expected && text.startsWith(expected) && text.includes("(default)") === (expected === value),
      `${label}: the result shows ${OPTION_LABELS[name]} ${expected}${expected === value ? " (default)" : ""} (page: "${text}")`,
    );
  }
}

/** The result page shows the API's `kind` (a scenario linking to its baseline) and its `superseded_by` notice. */
async function checkStandingShown(page, assessment, label) {
  const line = page.locator("#result-kind");
  const shownKind = await line.getAttribute("data-kind");
  const lineText = (await line.innerText()).trim().replace(/\s+/g, " ");
  check(
    (assessment.kind === "measured" || assessment.kind === "scenario") && shownKind === assessment.kind && (await line.isVisible()),
    `${label}: the result shows the API's kind ${assessment.kind} (page: ${shownKind}, "${lineText}")`,
  );
  if (assessment.kind === "scenario") {
    const href = await line.locator("a").first().getAttribute("href").catch(() => null);
    check(href === `#/assessments/${encodeURIComponent(assessment.baseline_assessment_id)}`, `${label}: the scenario links to its baseline ${assessment.baseline_assessment_id} (page: ${href})`);
  }
  const notice = page.locator("#result-superseded");
  if (assessment.superseded_by) {
    const href = (await notice.isVisible()) ? await notice.locator("a").getAttribute("href") : null;
    const text = (await notice.innerText()).trim().replace(/\s+/g, " ");
    check(
      href === `#/assessments/${encodeURIComponent(assessment.superseded_by)}` && /^Superseded by/.test(text),
      `${label}: the result says it is superseded, linking to the API's superseded_by ${assessment.superseded_by}: "${text}" (${href})`,
    );
  } else {
    check(await notice.isHidden(), `${label}: no "superseded" notice, as the API's superseded_by is null`);
  }
}

/** Beside each subject and exposure value, the page says where the API's `report.subject.source` says it came from. */
async function checkSourcesShown(page, report, label) {
  const sources = report.subject?.source || {};
  check(SOURCE_FIELDS.every((field) => sources[field] in SOURCE_WORDS), `${label}: the API's report.subject.source names a source for each value: ${JSON.stringify(report.subject?.source)}`);
  for (const field of SOURCE_FIELDS) {
    const dd = page.locator(`#inputs dd[data-source-field="${field}"]`);
    const present = (await dd.count()) === 1;
    const shown = present ? await dd.getAttribute("data-source") : null;
    const text = present ? (await dd.innerText()).trim() : "";
    const words = SOURCE_WORDS[sources[field]];
    check(present && shown === sources[field] && text.endsWith(`(${words})`), `${label}: ${field} is marked “${words}” as the API's ${sources[field]} (page: "${text}")`);
  }
}

/**
 * The form sent exactly the profile fields `typed` names (field → value), and the API took those as given
 * (`report.subject.source` "request", the value used in `report.exposure`); every field left empty is absent
 * from the body, and the API filled it from the operator's profile or its default ("operator"/"default";
 * a default one with the default value).
 */
function checkProfileFieldsSent(body, assessment, typed, label) {
  const report = assessment.report || {};
  const sources = report.subject?.source || {};
  const used = report.exposure || {};
  check(sameObject(assessment.request?.source, sources), `${label}: the API's request.source is its report.subject.source: ${JSON.stringify(assessment.request?.source)}`);
  for (const [field, { part, value }] of Object.entries(PROFILE_FIELDS)) {
    const sentPart = body?.[part] || {};
    if (field in typed) {
      check(
        sentPart[field] === typed[field] && sources[field] === "request" && used[field] === typed[field],
        `${label}: the typed ${field} ${typed[field]} is sent (${part}.${field}: ${JSON.stringify(sentPart[field])}) and used as given (source ${sources[field]}, value ${JSON.stringify(used[field])})`,
      );
    } else {
      const filled = sources[field] === "operator" || (sources[field] === "default" && used[field] === value(used));
      check(
        !(field in sentPart) && filled,
        `${label}: ${field} left empty is not sent (${part}: ${JSON.stringify(body?.[part])}) and the API filled it in (source ${sources[field]}, value ${JSON.stringify(used[field])})`,
      );
    }
  }
}

/** The upload form as a fresh one: every field at its HTML default, Advanced closed, nothing kept. */
async function checkFreshUploadForm(page, label) {
  const state = await page.evaluate(() => {
    const form = document.querySelector("#upload-form");
    const off = [];
    for (const el of form.elements) {
      if (!el.name || el.type === "submit") continue;
      if (el.type === "checkbox" || el.type === "radio") {
        if (el.checked !== el.defaultChecked) off.push(el.name);
      } else if (el.tagName === "SELECT") {
        const def = [...el.options].find((o) => o.defaultSelected)?.value ?? el.options[0]?.value ?? "";
        if (el.value !== def) off.push(`${el.name}=${el.value}`);
      } else if (el.type === "file") {
        if (el.files.length) off.push("file");
      } else if (el.value !== el.defaultValue) off.push(`${el.name}=${el.value}`);
    }
    return { off, advanced: document.querySelector("#advanced").open, kept: !document.querySelector("#upload-kept").hidden, chosen: document.querySelector("#file-chosen").textContent };
  });
  check(state.off.length === 0 && !state.advanced && !state.kept && state.chosen === "", `${label}: every field of the upload form is back at its default (changed: ${state.off.join(", ") || "none"}; Advanced ${state.advanced ? "open" : "closed"})`);
}

/** A 16-bit PCM WAV: `channels` interleaved channels of `seconds` at `rate` Hz, a 2 Hz sine on each. */
function pcmWav(channels, rate, seconds) {
  const frames = Math.round(rate * seconds);
  const data = Buffer.alloc(frames * channels * 2);
  for (let i = 0; i < frames; i += 1) {
    for (let c = 0; c < channels; c += 1) data.writeInt16LE(Math.round(8000 * Math.sin((2 * Math.PI * 2 * i) / rate + c)), (i * channels + c) * 2);
  }
  const header = Buffer.alloc(44);
  header.write("RIFF", 0);
  header.writeUInt32LE(36 + data.length, 4);
  header.write("WAVE", 8);
  header.write("fmt ", 12);
  header.writeUInt32LE(16, 16);
  header.writeUInt16LE(1, 20);
  header.writeUInt16LE(channels, 22);
  header.writeUInt32LE(rate, 24);
  header.writeUInt32LE(rate * channels * 2, 28);
  header.writeUInt16LE(channels * 2, 32);
  header.writeUInt16LE(16, 34);
  header.write("data", 36);
  header.writeUInt32LE(data.length, 40);
  return Buffer.concat([header, data]);
}

/**
 * The fields follow the kind of file (WAV: channels and scale, no sample rate; CSV: the sample rate), the
 * picker offers .wav, and a refusal that names a field is shown beside it: a PCM WAV without its scale
 * (`scale_ms2_per_unit`), then a CSV whose time column contradicts the sample rate typed.
 */
async function checkFileKinds(page) {
  const accept = await page.locator("#file").getAttribute("accept");
  check(/\.wav/.test(accept), `the file picker offers .wav: ${accept}`);
  const visible = async () => Object.fromEntries(await Promise.all(["sample_rate_hz", "channels", "scale_ms2_per_unit", "axis_map"].map(async (name) => [name, await page.locator(`#upload-form [name="${name}"]`).isVisible()])));
  await page.getByLabel("Seat acceleration file").setInputFiles({ name: "seat.wav", mimeType: "audio/wav", buffer: pcmWav(3, 200, 20) });
  const wav = await visible();
  check(!wav.sample_rate_hz && wav.channels && wav.scale_ms2_per_unit && wav.axis_map, `a WAV shows the channel list, the scale and the axis map, not the sample rate: ${JSON.stringify(wav)}`);
  await axeCheck(page, "the new-assessment form for a WAV file");
  await page.getByRole("button", { name: "Upload and assess" }).click();
  const scaleError = page.locator('[data-error-for="scale_ms2_per_unit"]');
  await page.waitForFunction(() => document.querySelector('[data-error-for="scale_ms2_per_unit"]')?.textContent.trim(), null, { timeout: 30_000 });
  const scaleText = (await scaleError.innerText()).trim();
  check(/scale/i.test(scaleText) && (await page.getByLabel("Scale (m/s² per sample unit)").getAttribute("aria-invalid")) === "true", `a PCM WAV without its scale: the refusal is shown beside the scale field: "${scaleText}"`);
  await axeCheck(page, "the new-assessment form with a refusal beside a field");
  await page.screenshot({ path: path.join(artifacts, "dashboard-form-wav-refusal-desktop.png"), fullPage: true });
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(200);
  await axeCheck(page, "the new-assessment form with a refusal beside a field, 390 px wide");
  await page.screenshot({ path: path.join(artifacts, "dashboard-form-wav-refusal-phone.png"), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 900 });
  // With its scale and channel list, the WAV is taken (201): its summary names the rate from the file.
  const wavUploads = [];
  const onRequest = (req) => {
    if (req.method() === "POST" && new URL(req.url()).pathname === "/api/v1/recordings") wavUploads.push(new URL(req.url()).searchParams);
  };
  page.on("request", onRequest);
  await page.getByLabel("Scale (m/s² per sample unit)").fill("0.001");
  await page.getByLabel("WAV channels").fill("x,y,z");
  await page.getByRole("button", { name: "Upload and assess" }).click();
  await page.waitForFunction(() => /Starting the assessment|Assessment|Done/.test(document.querySelector("#job-status")?.textContent || ""), null, { timeout: 30_000 });
  page.off("request", onRequest);
  const sent = wavUploads[wavUploads.length - 1];
  check(sent && sent.get("scale_ms2_per_unit") === "0.001" && sent.get("channels") === "x,y,z" && sent.get("format") === "wav" && !sent.has("sample_rate_hz"), `the WAV upload sent its scale and channels, no sample rate: ${sent?.toString()}`);
  await page.waitForFunction(() => document.body.dataset.resultReady, null, { timeout: RESULT_TIMEOUT_MS });
  await page.locator("#account").getByRole("link", { name: "New assessment" }).click();
  await page.locator("#view-new").waitFor({ state: "visible" });
  await checkFreshUploadForm(page, "after the WAV upload");

  // A CSV with a time column and a sample rate that contradicts it: refused beside the sample rate.
  await page.getByLabel("Seat acceleration file").setInputFiles(examplePath);
  const csv = await visible();
  check(csv.sample_rate_hz && !csv.channels && !csv.scale_ms2_per_unit && csv.axis_map, `a CSV shows the sample rate and the axis map, not the WAV fields: ${JSON.stringify(csv)}`);
  await page.getByLabel("Sample rate (Hz)").fill("123");
  await page.getByRole("button", { name: "Upload and assess" }).click();
  await page.waitForFunction(() => document.querySelector('[data-error-for="sample_rate_hz"]')?.textContent.trim(), null, { timeout: 30_000 });
  const rateText = (await page.locator('[data-error-for="sample_rate_hz"]').innerText()).trim();
  const code = (await page.locator("#job-problem").innerText()).match(/Reason code: (\S+)/)?.[1];
  check(code === "sample_rate_mismatch" && /sample rate/i.test(rateText), `a sample rate the file contradicts is refused beside its field (${code}): "${rateText}"`);
  await page.getByLabel("Sample rate (Hz)").fill("");
}

/** Waits for an assessment to finish through the API (the page's own polling is not relied on). */
async function finished(id) {
  for (let i = 0; i < 1200; i += 1) {
    const a = await (await api(`/api/v1/assessments/${encodeURIComponent(id)}`)).json();
    if (a.status === "done" || a.status === "failed") return a;
    await new Promise((resolve) => setTimeout(resolve, 100));
  }
  throw new Error(`assessment ${id} did not finish`);
}

/** 12. A recording with floor and head channels: its figures, plots and a what-if from the form. */
async function checkChannels(page) {
  const upload = await fetch(new URL("/api/v1/recordings", baseUrl), {
    method: "POST",
    headers: { Authorization: `Bearer ${apiKey}`, "Content-Type": "text/csv" },
    body: await readFile(channelsPath),
  });
  check(upload.status === 201, `the channels recording is stored (HTTP ${upload.status})`);
  const recording = await upload.json();
  const queued = await fetch(new URL("/api/v1/assessments", baseUrl), {
    method: "POST",
    headers: { Authorization: `Bearer ${apiKey}`, "Content-Type": "application/json" },
    body: JSON.stringify({ recording_id: recording.id }),
  });
  const baseline = await finished((await queued.json()).id);
  check(baseline.status === "done" && baseline.report?.seat_isolation && baseline.report?.validation, "the API's report has seat_isolation and validation");
  await page.goto(`${baseUrl}#/assessments/${encodeURIComponent(baseline.id)}`);
  await page.waitForFunction((want) => document.body.dataset.resultReady === want, baseline.id, { timeout: RESULT_TIMEOUT_MS });
  const seatShown = (await page.locator('#channel-facts [data-figure="seat_value_percent"]').innerText()).replace("%", "").trim();
  check(sameToThreeFigures(seatShown, baseline.report.seat_isolation.seat_value_percent), `the page shows the SEAT value ${seatShown} % (API ${baseline.report.seat_isolation.seat_value_percent})`);
  const corrShown = (await page.locator('#channel-facts [data-figure="correlation"]').innerText()).trim();
  check(sameToThreeFigures(corrShown, baseline.report.validation.head_z.correlation), `and the head correlation ${corrShown}`);
  for (const name of ["seat_transmissibility", "head_transmissibility", "head_overlay"]) {
    const svg = page.locator(`#plots [data-plot="${name}"] svg`);
    await svg.first().waitFor({ state: "attached", timeout: 30_000 });
    check((await svg.count()) > 0, `the ${name} plot is inline SVG`);
  }
  check(await page.locator("#what-if").isVisible(), "the result page offers what-if scenarios");
  check(!(await page.locator("#wi-seat").isDisabled()) && (await page.locator("#wi-seat").isChecked()), "with a floor_z channel the seat scenario is offered and chosen");
  await axeCheck(page, "the result page of a recording with floor and head channels");
  await page.screenshot({ path: path.join(artifacts, "dashboard-channels-desktop.png"), fullPage: true });

  // The default scenario of the form: a suspension seat of 1.5 Hz, ζ 0.3.
  await page.getByRole("button", { name: "Run the scenario" }).click();
  await page.waitForFunction((first) => document.body.dataset.resultReady && document.body.dataset.resultReady !== first, baseline.id, { timeout: RESULT_TIMEOUT_MS });
  const whatIfId = await page.evaluate(() => document.body.dataset.resultReady);
  const whatIf = await finished(whatIfId);
  check(whatIf.baseline_assessment_id === baseline.id, `the what-if names its baseline (${whatIf.baseline_assessment_id})`);
  const comparison = whatIf.report?.comparison;
  check(Boolean(comparison) && (await page.locator("#comparison").isVisible()), "the what-if's page shows the comparison");
  for (const figure of ["a8_ms2", "s_ed_mpa", "l5s1_force_max_n"]) {
    const row = page.locator(`#comparison-table tr[data-figure="${figure}"]`);
    const baselineShown = (await row.locator('[data-part="baseline"]').innerText()).trim();
    const scenarioShown = (await row.locator('[data-part="scenario"]').innerText()).trim();
    check(
      sameToThreeFigures(baselineShown, comparison[figure].baseline) && sameToThreeFigures(scenarioShown, comparison[figure].scenario),
      `${figure}: the page shows ${baselineShown} → ${scenarioShown} (API ${comparison[figure].baseline} → ${comparison[figure].scenario})`,
    );
  }
  check(await page.locator("#what-if").isHidden(), "a what-if's page offers no what-if of itself");
  const seatHeading = (await page.locator("#result-title").innerText()).trim();
  check(seatHeading.startsWith(`Scenario of assessment ${baseline.id.slice(0, 8)}: `), `the seat scenario's page says so at the top: "${seatHeading}"`);
  await checkStandingShown(page, whatIf, "what-if");
  await axeCheck(page, "the what-if comparison");
  await page.screenshot({ path: path.join(artifacts, "dashboard-what-if-desktop.png"), fullPage: true });

  // The list tags the what-if a scenario (its summary's kind), and not its baseline.
  await page.locator("#account").getByRole("link", { name: "Recent" }).click();
  const scenarioRow = page.locator(`#list-table tbody tr[data-id="${whatIf.id}"]`);
  await scenarioRow.waitFor({ state: "visible", timeout: 10_000 });
  const tag = scenarioRow.locator('[data-tag="scenario"]');
  check((await tag.count()) === 1 && (await tag.innerText()).trim() === "scenario", "the list tags the what-if “scenario”");
  const baselineRow = page.locator(`#list-table tbody tr[data-id="${baseline.id}"]`);
  check((await baselineRow.count()) === 1 && (await baselineRow.locator('[data-tag="scenario"]').count()) === 0, "and not its baseline");
  await axeCheck(page, "the list with a scenario");
}


/** Clicks `trigger` (a locator) and returns the download it starts: its suggested name and its bytes. */
async function download(page, trigger) {
  const [file] = await Promise.all([page.waitForEvent("download", { timeout: 30_000 }), trigger.click()]);
  const stream = await file.createReadStream();
  const chunks = [];
  for await (const chunk of stream) chunks.push(chunk);
  return { name: file.suggestedFilename(), bytes: Buffer.concat(chunks) };
}

async function apiSend(method, pathname, body) {
  const response = await fetch(new URL(pathname, baseUrl), {
    method,
    headers: { Authorization: `Bearer ${apiKey}`, ...(body === undefined ? {} : { "Content-Type": "application/json" }) },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  return response;
}

/**
 * 15. Operators from the page: create (a refusal beside its field), edit the profile (an emptied field is
 * cleared), delete (plain, refused while recordings carry the id; then with the recordings); the operator
 * PDF for a period, the days and the fleet as CSV, the assessment's PDF, each fetched with the key.
 */
async function checkOperatorsAndDocuments(page, { me, day, assessmentId, patches, deletes }) {
  await page.locator("#account").getByRole("link", { name: "Operators" }).click();
  await page.locator("#view-fleet").waitFor({ state: "visible" });
  await page.locator("#operator-new summary").click();
  const createForm = page.locator("#operator-create-form");
  await createForm.waitFor({ state: "visible" });
  const unlabelled = await createForm.evaluate((form) => [...form.querySelectorAll("input, select")].filter((el) => el.labels.length === 0).map((el) => el.name));
  check(unlabelled.length === 0, `every field of the new-operator form has a label${unlabelled.length ? ` (not: ${unlabelled.join(", ")})` : ""}`);
  const hints = await createForm.evaluate((form) => Object.fromEntries([...form.querySelectorAll("input, select")].map((el) => [el.name, (el.getAttribute("aria-describedby") || "").split(/\s+/).map((ref) => document.getElementById(ref)?.textContent ?? "").join(" ")])));
  check(/30 to 250 kg/.test(hints.body_mass_kg) && /1 to 98/.test(hints.retirement_age) && /1 to 366/.test(hints.days_per_year) && /1900/.test(hints.birth_year), `each profile field names its unit and range: ${JSON.stringify(hints)}`);
  await axeCheck(page, "the new-operator form");
  // Empty operator ID: refused beside the field, nothing sent.
  await createForm.getByRole("button", { name: "Create the operator" }).click();
  const idError = (await page.locator('#operator-create-form [data-error-for="external_id"]').innerText()).trim();
  check(/operator ID/i.test(idError) && (await page.getByLabel("Operator ID", { exact: true }).getAttribute("aria-invalid")) === "true", `an empty operator ID is refused beside its field: "${idError}"`);
  const profile = { external_id: "op-created-in-ui", display_name: "Created In UI", birth_year: 1975, exposure_start_year: 1999, retirement_age: 67, days_per_year: 220, body_mass_kg: 82.5, sex: "female" };
  const fill = async (form, values) => {
    for (const [name, value] of Object.entries(values)) {
      const el = form.locator(`[name="${name}"]`);
      if ((await el.evaluate((x) => x.tagName)) === "SELECT") await el.selectOption(String(value));
      else await el.fill(String(value));
    }
  };
  await fill(createForm, { ...profile, exposure_start_year: 1970 });
  await createForm.getByRole("button", { name: "Create the operator" }).click();
  const startError = (await page.locator('#operator-create-form [data-error-for="exposure_start_year"]').innerText()).trim();
  check(/not before the birth year/.test(startError), `an exposure start before the birth year is refused beside its field: "${startError}"`);
  await fill(createForm, { exposure_start_year: 1999 });
  await createForm.getByRole("button", { name: "Create the operator" }).click();
  await page.waitForFunction(() => /^#\/operators\/./.test(location.hash) && document.body.dataset.operatorReady, null, { timeout: 20_000 });
  const createdId = await page.evaluate(() => document.body.dataset.operatorReady);
  const created = await (await api(`/api/v1/operators/${createdId}`)).json();
  check(Object.entries(profile).every(([k, v]) => created[k] === v), `the form created the operator with its profile: ${JSON.stringify(Object.fromEntries(Object.keys(profile).map((k) => [k, created[k]])))}`);
  const title = (await page.locator("#operator-title").innerText()).trim();
  check(title.includes("Created In UI"), `and opened its page: "${title}"`);

  // The same id again: the API's 409, shown beside the operator ID.
  await page.locator("#account").getByRole("link", { name: "Operators" }).click();
  await page.locator("#view-fleet").waitFor({ state: "visible" });
  check(!(await page.locator("#operator-new").evaluate((d) => d.open)) && (await page.getByLabel("Operator ID", { exact: true }).inputValue()) === "", "the new-operator form is closed and empty when the fleet page opens again");
  await page.locator("#operator-new summary").click();
  await fill(createForm, { external_id: profile.external_id });
  await createForm.getByRole("button", { name: "Create the operator" }).click();
  await page.locator('#operator-create-form [data-error-for="external_id"]:not(:empty)').waitFor({ timeout: 10_000 });
  const dupText = (await page.locator('#operator-create-form [data-error-for="external_id"]').innerText()).trim();
  const dupProblem = (await page.locator("#operator-create-form .problem").innerText()).trim();
  check(/exists|already/i.test(dupText) && /operator_exists/.test(dupProblem), `a taken operator ID: the API's refusal beside the field ("${dupText}") and its code ("${dupProblem.replace(/\s+/g, " ")}")`);
  await axeCheck(page, "the new-operator form with a refusal");
  await page.screenshot({ path: path.join(artifacts, "dashboard-operator-create-desktop.png"), fullPage: true });
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(200);
  const createOverflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  check(createOverflow <= 0, `at 390 px the new-operator form does not scroll sideways (overflow ${createOverflow} px)`);
  await axeCheck(page, "the new-operator form, 390 px wide");
  await page.screenshot({ path: path.join(artifacts, "dashboard-operator-create-phone.png"), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 900 });

  // The fleet as CSV: every operator of the API's ranking, in its order.
  const ranked = (await (await api("/api/v1/operators?sort=risk&limit=500")).json()).items;
  const fleetFile = await download(page, page.getByRole("button", { name: "Download the operators as CSV" }));
  const fleetLines = fleetFile.bytes.toString("utf8").trim().split(/\r?\n/);
  check(/^operators-\d{4}-\d{2}-\d{2}\.csv$/.test(fleetFile.name) && fleetLines.length === ranked.length + 1 && fleetLines.slice(1).every((line, i) => line.startsWith(`${ranked[i].external_id},`)), `the fleet CSV (${fleetFile.name}) has the API's ${ranked.length} operators in its order: ${fleetLines[0]}`);

  // Editing the profile: body mass changed, days per year emptied (back to the default 240).
  await page.goto(`${baseUrl}#/operators/${createdId}`);
  await page.waitForFunction((want) => document.body.dataset.operatorReady === want, createdId, { timeout: 20_000 });
  await page.locator("#operator-edit summary").click();
  const editForm = page.locator("#operator-edit-form");
  const shownProfile = await editForm.evaluate((form) => Object.fromEntries([...form.querySelectorAll("input, select")].map((el) => [el.name, el.value])));
  check(Object.entries(profile).filter(([k]) => k !== "external_id").every(([k, v]) => shownProfile[k] === String(v)), `the profile form shows the API's values: ${JSON.stringify(shownProfile)}`);
  await axeCheck(page, "the operator page with the profile form open");
  await page.locator("#operator-edit").screenshot({ path: path.join(artifacts, "dashboard-operator-edit-desktop.png") });
  await fill(editForm, { body_mass_kg: 300 });
  await editForm.getByRole("button", { name: "Save the profile" }).click();
  const massError = (await page.locator('#operator-edit-form [data-error-for="body_mass_kg"]').innerText()).trim();
  check(/30 to 250/.test(massError), `a body mass of 300 kg is refused beside its field: "${massError}"`);
  await fill(editForm, { body_mass_kg: 70, days_per_year: "" });
  await editForm.getByRole("button", { name: "Save the profile" }).click();
  await page.waitForFunction(() => /profile is saved/.test(document.querySelector("#operator-notice")?.textContent || ""), null, { timeout: 20_000 });
  const edited = await (await api(`/api/v1/operators/${createdId}`)).json();
  const patch = patches.find((p) => p.pathname === `/api/v1/operators/${createdId}`)?.body || {};
  check(edited.body_mass_kg === 70 && edited.days_per_year === 240 && patch.days_per_year === null && edited.birth_year === 1975, `the PATCH (${JSON.stringify(patch)}) changed the body mass to ${edited.body_mass_kg} kg and cleared days per year to the default ${edited.days_per_year}`);
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(200);
  await axeCheck(page, "the operator page with the profile form, 390 px wide");
  await page.screenshot({ path: path.join(artifacts, "dashboard-operator-edit-phone.png"), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 900 });

  // Deleting it (no recordings carry its id): plain delete, through the confirmation, back to the fleet.
  const deleteChoices = await page.locator("#operator-delete input[name=delete_mode]").evaluateAll((els) => els.map((el) => `${el.value}: ${el.labels[0].textContent}`));
  check(deleteChoices.length === 3, `three delete choices, spelled out: ${deleteChoices.join(" | ")}`);
  await page.getByRole("button", { name: "Delete operator…" }).click();
  await axeCheck(page, "the operator delete confirmation");
  await page.locator("#operator-delete").screenshot({ path: path.join(artifacts, "dashboard-operator-delete-confirm.png") });
  await page.getByRole("button", { name: "Yes, delete" }).click();
  await page.locator("#view-fleet").waitFor({ state: "visible", timeout: 10_000 });
  await page.waitForFunction(() => /was deleted/.test(document.querySelector("#fleet-notice")?.textContent || ""), null, { timeout: 10_000 });
  const goneOp = await apiSend("GET", `/api/v1/operators/${createdId}`);
  check(goneOp.status === 404 && deletes.includes(`/api/v1/operators/${createdId}`), `the operator is deleted (DELETE sent, API: HTTP ${goneOp.status}) and the fleet says so`);

  // An operator with a recording: a plain delete is refused in words; with its recordings it goes.
  const withRec = await (await apiSend("POST", "/api/v1/operators", { external_id: "op-with-recording" })).json();
  const recForm = new FormData();
  recForm.append("metadata", new Blob([JSON.stringify({ operator_id: "op-with-recording" })], { type: "application/json" }));
  recForm.append("file", new Blob([await readFile(examplePath)], { type: "text/csv" }), "with-recording.csv");
  const rec = await (await fetch(new URL("/api/v1/recordings", baseUrl), { method: "POST", headers: { Authorization: `Bearer ${apiKey}` }, body: recForm })).json();
  await page.goto(`${baseUrl}#/operators/${withRec.id}`);
  await page.waitForFunction((want) => document.body.dataset.operatorReady === want, withRec.id, { timeout: 20_000 });
  await page.getByRole("button", { name: "Delete operator…" }).click();
  await page.getByRole("button", { name: "Yes, delete" }).click();
  const refusedBox = page.locator("#operator-delete .problem");
  await refusedBox.waitFor({ state: "visible", timeout: 10_000 });
  const refused = (await refusedBox.innerText()).trim().replace(/\s+/g, " ");
  check(/operator_has_recordings/.test(refused) && /recordings/.test(refused), `a plain delete of an operator with recordings is refused in words: "${refused}"`);
  await axeCheck(page, "the operator delete refusal");
  await page.getByLabel("The operator, its recordings and their assessments").check();
  await page.getByRole("button", { name: "Delete operator…" }).click();
  await page.getByRole("button", { name: "Yes, delete" }).click();
  await page.waitForFunction(() => /with its recordings/.test(document.querySelector("#fleet-notice")?.textContent || ""), null, { timeout: 10_000 });
  const recGone = await apiSend("GET", `/api/v1/recordings/${rec.id}`);
  check(deletes.includes(`/api/v1/operators/${withRec.id}`) && recGone.status === 404, `“with its recordings” sent ?cascade=true: the recording is gone too (HTTP ${recGone.status})`);
  await axeCheck(page, "the fleet page after a delete");

  // Erasing: the operator and its recordings, nothing of them left (audited as an erasure).
  const toErase = await (await apiSend("POST", "/api/v1/operators", { external_id: "op-to-erase" })).json();
  const eraseForm = new FormData();
  eraseForm.append("metadata", new Blob([JSON.stringify({ operator_id: "op-to-erase" })], { type: "application/json" }));
  eraseForm.append("file", new Blob([await readFile(examplePath)], { type: "text/csv" }), "erase.csv");
  const eraseRec = await (await fetch(new URL("/api/v1/recordings", baseUrl), { method: "POST", headers: { Authorization: `Bearer ${apiKey}` }, body: eraseForm })).json();
  const erasePath = `/api/v1/operators/${toErase.id}`;
  const eraseQueries = [];
  const onErase = (req) => {
    if (req.method() === "DELETE" && new URL(req.url()).pathname === erasePath) eraseQueries.push(new URL(req.url()).search);
  };
  page.on("request", onErase);
  await page.goto(`${baseUrl}#/operators/${toErase.id}`);
  await page.waitForFunction((want) => document.body.dataset.operatorReady === want, toErase.id, { timeout: 20_000 });
  await page.getByLabel("Erase everything stored of the operator").check();
  await page.getByRole("button", { name: "Delete operator…" }).click();
  await page.getByRole("button", { name: "Yes, delete" }).click();
  await page.waitForFunction(() => /was erased/.test(document.querySelector("#fleet-notice")?.textContent || ""), null, { timeout: 10_000 });
  page.off("request", onErase);
  const erasedOp = await apiSend("GET", erasePath);
  const erasedRec = await apiSend("GET", `/api/v1/recordings/${eraseRec.id}`);
  check(eraseQueries.join() === "?erase=true" && erasedOp.status === 404 && erasedRec.status === 404, `“Erase everything” sent DELETE ${erasePath}${eraseQueries.join()}: the operator and its recording are gone (HTTP ${erasedOp.status}, ${erasedRec.status})`);

  // The operator report for a period, and the days as CSV, from the operator page.
  await page.goto(`${baseUrl}#/operators/${me.id}`);
  await page.waitForFunction((want) => document.body.dataset.operatorReady === want, me.id, { timeout: 20_000 });
  await page.getByLabel("From (first day)").fill(day.date);
  await page.getByLabel("To (last day)").fill(day.date);
  const pdf = await download(page, page.getByRole("button", { name: "Operator report (PDF)" }));
  check(pdf.name === `op-browser-test-${day.date}-${day.date}.pdf` && pdf.bytes.subarray(0, 5).toString() === "%PDF-", `“Operator report (PDF)” saves a PDF (${pdf.bytes.length} bytes) as ${pdf.name}`);
  const served = await api(`/api/v1/operators/${me.id}/report.pdf?from=${day.date}&to=${day.date}`);
  check(served.headers.get("content-type")?.includes("application/pdf"), "the API serves that period's PDF too");
  const daysCsv = await download(page, page.getByRole("button", { name: "Download the days as CSV" }));
  const apiCsv = await (await fetch(new URL(`/api/v1/operators/${me.id}/days`, baseUrl), { headers: { Authorization: `Bearer ${apiKey}`, Accept: "text/csv" } })).text();
  check(daysCsv.name === "op-browser-test-days.csv" && daysCsv.bytes.toString("utf8") === apiCsv, `the days CSV (${daysCsv.name}) is the API's`);
  await axeCheck(page, "the operator page after the downloads");
  await page.getByRole("link", { name: "This operator’s recordings" }).click();
  await page.waitForFunction(() => document.body.dataset.recordingsReady && location.hash.startsWith("#/recordings?"), null, { timeout: 20_000 });
  const ofMe = (await (await api("/api/v1/recordings?limit=20&operator_id=op-browser-test")).json()).items.map((r) => r.id).join(",");
  const listed = await page.locator("#recordings-table tbody tr").evaluateAll((rows) => rows.map((r) => r.dataset.id).join(","));
  check(listed === ofMe && (await page.locator("#recordings-operator").inputValue()) === "op-browser-test", "“This operator’s recordings” lists the API's recordings of the operator, the filter filled in");

  // The assessment's PDF from its result page.
  await page.goto(`${baseUrl}#/assessments/${encodeURIComponent(assessmentId)}`);
  await page.waitForFunction((want) => document.body.dataset.resultReady === want, assessmentId, { timeout: RESULT_TIMEOUT_MS });
  const report = await download(page, page.getByRole("button", { name: "PDF report" }));
  check(/^op-browser-test-\d{4}-\d{2}-\d{2}-assessment-[0-9a-f]{8}\.pdf$/.test(report.name) && report.bytes.subarray(0, 5).toString() === "%PDF-", `“PDF report” saves the assessment's PDF (${report.bytes.length} bytes) as ${report.name}`);

  // 16. What-if on a recording without floor_z: the seat scenario is disabled with the reason, a duration
  // scenario is chosen instead; its result says it is a scenario at the top and leads with the comparison.
  const recording = await (await api(`/api/v1/recordings/${encodeURIComponent((await (await api(`/api/v1/assessments/${encodeURIComponent(assessmentId)}`)).json()).recording_id)}`)).json();
  check(!recording.channels.includes("floor_z"), `the API's recording has no floor_z channel: ${recording.channels.join(", ")}`);
  const seat = page.locator("#wi-seat");
  const reason = (await page.locator("#what-if-floor-hint").innerText()).trim();
  check((await seat.isDisabled()) && !(await seat.isChecked()) && (await page.locator("#wi-duration").isChecked()) && /floor_z/.test(reason), `the seat scenario is disabled with the reason ("${reason}"), the duration scenario chosen`);
  await axeCheck(page, "the result page with the seat scenario disabled");
  // A duration other than the baseline's own, so the comparison has a change to show.
  const baselineHours = (await (await api(`/api/v1/assessments/${encodeURIComponent(assessmentId)}`)).json()).report.exposure.daily_exposure_h;
  const scenarioHours = baselineHours === 2 ? 3 : 2;
  await page.locator("#wi-hours").fill(String(scenarioHours));
  await page.getByRole("button", { name: "Run the scenario" }).click();
  await page.waitForFunction((first) => document.body.dataset.resultReady && document.body.dataset.resultReady !== first, assessmentId, { timeout: RESULT_TIMEOUT_MS });
  const scenarioId = await page.evaluate(() => document.body.dataset.resultReady);
  const scenario = await (await api(`/api/v1/assessments/${encodeURIComponent(scenarioId)}`)).json();
  const heading = (await page.locator("#result-title").innerText()).trim();
  check(scenario.kind === "scenario" && heading === `Scenario of assessment ${assessmentId.slice(0, 8)}: ${scenario.report.comparison.scenario}`, `the scenario's page says so at the top: "${heading}"`);
  const order = await page.evaluate(() => {
    const comparison = document.querySelector("#comparison");
    const cards = document.querySelector("#cards");
    return { visible: !comparison.hidden, first: Boolean(comparison.compareDocumentPosition(cards) & Node.DOCUMENT_POSITION_FOLLOWING), cardsTitle: document.querySelector("#cards-title").textContent };
  });
  check(order.visible && order.first && /not measured/.test(order.cardsTitle), `it leads with the comparison, then “${order.cardsTitle}”`);
  const a8Row = page.locator('#comparison-table tr[data-figure="a8_ms2"]');
  const cmp = scenario.report.comparison.a8_ms2;
  check(sameToThreeFigures((await a8Row.locator('[data-part="scenario"]').innerText()).trim(), cmp.scenario), "its comparison shows the API's scenario A(8)");
  check(sameToThreeFigures((await a8Row.locator('[data-part="baseline"]').innerText()).trim(), cmp.baseline), "and the API's baseline A(8)");
  // A(8) scales as √(t_d / 8 h): the change is the square root of the durations' ratio, whatever the signal.
  const wantChange = 100 * (Math.sqrt(scenarioHours / baselineHours) - 1);
  check(Math.abs(cmp.change_percent - wantChange) < 1e-6 && /[−-]?\d/.test((await a8Row.locator('[data-part="change"]').innerText()).trim()), `the A(8) change is √(${scenarioHours} h / ${baselineHours} h) − 1 = ${wantChange.toFixed(2)} %`);
  await axeCheck(page, "a duration scenario's result");
  await page.screenshot({ path: path.join(artifacts, "dashboard-scenario-desktop.png"), fullPage: true });
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(200);
  await axeCheck(page, "a duration scenario's result, 390 px wide");
  await page.screenshot({ path: path.join(artifacts, "dashboard-scenario-phone.png"), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 900 });
}

/**
 * 17. Recordings: the list (with the operator filter) as the API's, one recording's assessments by standing
 * (exactly one current: the API's newest done measured one), "assess again" with other parameters (the new
 * one becomes current), and deletion (refused while assessments refer to it, then with them).
 */
async function checkRecordings(page, { recordingId }) {
  const all = (await (await api("/api/v1/recordings?limit=20")).json()).items;
  await page.locator("#account").getByRole("link", { name: "Recordings" }).click();
  await page.waitForFunction((want) => document.body.dataset.recordingsReady && location.hash === "#/recordings" && [...document.querySelectorAll("#recordings-table tbody tr")].map((r) => r.dataset.id).join(",") === want, all.map((r) => r.id).join(","), { timeout: 20_000 }).catch(() => {});
  const shown = () => page.locator("#recordings-table tbody tr").evaluateAll((rows) => rows.map((r) => r.dataset.id).join(","));
  check((await shown()) === all.map((r) => r.id).join(","), `the recordings list is the API's, newest first (${all.length})`);
  await axeCheck(page, "the recordings list");
  await page.getByLabel("Operator (ID)", { exact: true }).fill("op-browser-test");
  await page.locator("#recordings-filter").getByRole("button", { name: "Filter" }).click();
  const mine = (await (await api("/api/v1/recordings?limit=20&operator_id=op-browser-test")).json()).items;
  await page.waitForFunction((want) => [...document.querySelectorAll("#recordings-table tbody tr")].map((r) => r.dataset.id).join(",") === want, mine.map((r) => r.id).join(","), { timeout: 10_000 }).catch(() => {});
  check(mine.length > 0 && mine.length < all.length && (await shown()) === mine.map((r) => r.id).join(","), `the operator filter lists the API's ${mine.length} recording(s) of op-browser-test`);
  await page.locator("#recordings-operator").fill("");
  await page.locator("#recordings-vehicle").fill("haul-truck-2");
  await page.locator("#recordings-filter").getByRole("button", { name: "Filter" }).click();
  const hauls = (await (await api("/api/v1/recordings?limit=20&vehicle_id=haul-truck-2")).json()).items;
  await page.waitForFunction((want) => [...document.querySelectorAll("#recordings-table tbody tr")].map((r) => r.dataset.id).join(",") === want, hauls.map((r) => r.id).join(","), { timeout: 10_000 }).catch(() => {});
  check(hauls.length > 0 && (await shown()) === hauls.map((r) => r.id).join(","), `the machine filter lists the API's ${hauls.length} recording(s) of haul-truck-2`);
  await page.screenshot({ path: path.join(artifacts, "dashboard-recordings-desktop.png"), fullPage: true });
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(200);
  await axeCheck(page, "the recordings list, 390 px wide");
  await page.screenshot({ path: path.join(artifacts, "dashboard-recordings-phone.png"), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 900 });

  await page.locator("#recordings-vehicle").fill("");
  await page.locator("#recordings-filter").getByRole("button", { name: "Filter" }).click();
  await page.locator(`#recordings-table tbody tr[data-id="${recordingId}"] a`).click();
  await page.waitForFunction((want) => document.body.dataset.recordingReady === want, recordingId, { timeout: 20_000 });
  const items = (await (await api(`/api/v1/assessments?recording_id=${recordingId}&limit=100`)).json()).items;
  const standings = await page.locator("#recording-assessments tbody tr").evaluateAll((rows) => Object.fromEntries(rows.map((r) => [r.dataset.id, r.dataset.standing])));
  const current = items.filter((i) => i.kind === "measured" && i.status === "done" && !i.superseded_by);
  check(Object.keys(standings).length === items.length && items.every((i) => standings[i.id] === (i.kind === "scenario" ? "scenario" : i.status !== "done" ? i.status : i.superseded_by ? "superseded" : "current")), `the recording lists its ${items.length} assessments with their standing`);
  check(current.length === 1 && Object.values(standings).filter((v) => v === "current").length === 1 && standings[current[0].id] === "current", `exactly one is current, the API's ${current[0]?.id}`);
  await axeCheck(page, "the recording page");
  await page.screenshot({ path: path.join(artifacts, "dashboard-recording-desktop.png"), fullPage: true });
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(200);
  const recOverflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  check(recOverflow <= 0, `at 390 px the recording page does not scroll sideways (overflow ${recOverflow} px)`);
  await axeCheck(page, "the recording page, 390 px wide");
  await page.screenshot({ path: path.join(artifacts, "dashboard-recording-phone.png"), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 900 });

  // Assess again with another body mass and daily duration.
  await page.getByLabel("Body mass for this assessment (kg)").fill("95");
  await page.getByLabel("Hours of this activity a day").fill("2");
  await page.getByRole("button", { name: "Assess again" }).click();
  await page.waitForFunction(() => location.hash.startsWith("#/assessments/") && document.body.dataset.resultReady, null, { timeout: RESULT_TIMEOUT_MS });
  const againId = await page.evaluate(() => document.body.dataset.resultReady);
  const again = await (await api(`/api/v1/assessments/${encodeURIComponent(againId)}`)).json();
  check(again.recording_id === recordingId && again.kind === "measured" && again.request?.subject?.body_mass_kg === 95 && again.request?.exposure?.daily_exposure_h === 2 && again.superseded_by === null, `“Assess again” made a measured assessment of the recording with 95 kg and 2 h, now current (superseded_by ${again.superseded_by})`);
  const old = await (await api(`/api/v1/assessments/${encodeURIComponent(current[0].id)}`)).json();
  check(old.superseded_by === againId, `the previous current one is superseded by it (${old.superseded_by})`);

  // Deleting a recording: refused while an assessment refers to it, then with its assessments.
  const form = new FormData();
  form.append("metadata", new Blob([JSON.stringify({ operator_id: "op-delete-me" })], { type: "application/json" }));
  form.append("file", new Blob([await readFile(examplePath)], { type: "text/csv" }), "delete-me.csv");
  const rec = await (await fetch(new URL("/api/v1/recordings", baseUrl), { method: "POST", headers: { Authorization: `Bearer ${apiKey}` }, body: form })).json();
  const queued = await (await apiSend("POST", "/api/v1/assessments", { recording_id: rec.id })).json();
  await finished(queued.id);
  await page.goto(`${baseUrl}#/recordings/${rec.id}`);
  await page.waitForFunction((want) => document.body.dataset.recordingReady === want, rec.id, { timeout: 20_000 });
  await page.getByLabel("Delete its assessments too").uncheck();
  await page.getByRole("button", { name: "Delete recording…" }).click();
  await axeCheck(page, "the recording delete confirmation");
  await page.getByRole("button", { name: "Yes, delete the recording" }).click();
  const refusal = page.locator("#recording-delete-body .problem");
  await refusal.waitFor({ state: "visible", timeout: 10_000 });
  const refusalText = (await refusal.innerText()).replace(/\s+/g, " ").trim();
  check(/recording_in_use/.test(refusalText), `without its assessments the delete is refused in words: "${refusalText}"`);
  await page.getByLabel("Delete its assessments too").check();
  await page.getByRole("button", { name: "Delete recording…" }).click();
  await page.getByRole("button", { name: "Yes, delete the recording" }).click();
  await page.waitForFunction(() => /was deleted/.test(document.querySelector("#recordings-notice")?.textContent || ""), null, { timeout: 10_000 });
  const gone = await apiSend("GET", `/api/v1/recordings/${rec.id}`);
  const goneAssessment = await apiSend("GET", `/api/v1/assessments/${queued.id}`);
  check(gone.status === 404 && goneAssessment.status === 404, `with its assessments the recording is deleted (HTTP ${gone.status}, its assessment ${goneAssessment.status}) and the list says so`);
  await axeCheck(page, "the recordings list after a delete");
}

/** 18. "Keep these values for my next upload": the next form keeps them, and says which. */
async function checkKeptValues(page) {
  await page.locator("#account").getByRole("link", { name: "New assessment" }).click();
  await page.locator("#view-new").waitFor({ state: "visible" });
  await checkFreshUploadForm(page, "before a kept upload");
  await page.getByLabel("Seat acceleration file").setInputFiles(examplePath);
  await page.getByLabel("Vehicle").fill("kept-loader-3");
  await page.getByLabel("Daily exposure (hours)").fill("5");
  await page.getByLabel("Keep these values for my next upload").check();
  const before = await page.evaluate(() => document.body.dataset.resultReady || "");
  await page.getByRole("button", { name: "Upload and assess" }).click();
  await page.waitForFunction((old) => document.body.dataset.resultReady && document.body.dataset.resultReady !== old, before, { timeout: RESULT_TIMEOUT_MS });
  await page.locator("#account").getByRole("link", { name: "New assessment" }).click();
  await page.locator("#view-new").waitFor({ state: "visible" });
  const kept = await page.evaluate(() => ({
    vehicle: document.querySelector("#vehicle").value,
    hours: document.querySelector("#daily-exposure-h").value,
    keep: document.querySelector("#keep-values").checked,
    file: document.querySelector("#file").files.length,
    note: document.querySelector("#upload-kept").hidden ? "" : document.querySelector("#upload-kept").textContent,
  }));
  check(kept.vehicle === "kept-loader-3" && kept.hours === "5" && kept.keep && kept.file === 0 && /vehicle kept-loader-3/.test(kept.note) && /daily exposure 5/.test(kept.note), `with “Keep these values” ticked the next form keeps them and says so: "${kept.note}" (file cleared: ${kept.file === 0})`);
  await axeCheck(page, "the new-assessment form with kept values");
  await page.screenshot({ path: path.join(artifacts, "dashboard-form-kept-desktop.png"), fullPage: true });
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(200);
  await axeCheck(page, "the new-assessment form with kept values, 390 px wide");
  await page.screenshot({ path: path.join(artifacts, "dashboard-form-kept-phone.png"), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 900 });
}

async function main() {
  await mkdir(artifacts, { recursive: true });
  // playwright-core starts Chromium with a new empty profile of its own (the --user-data-dir rust.md asks for).
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  const pageErrors = [];
  const outsideRequests = [];
  try {
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await context.newPage();
    page.on("pageerror", (err) => pageErrors.push(String(err)));
    page.on("console", (msg) => {
      if (msg.type() === "error") console.log(`     (browser console error: ${msg.text()})`);
    });
    const origin = new URL(baseUrl).origin;
    // The bodies of the page's `POST /api/v1/assessments`, in order; its list queries; its PATCHes and DELETEs.
    const sentBodies = [];
    const listQueries = [];
    const patches = [];
    const deletes = [];
    page.on("request", (req) => {
      const url = req.url();
      if (!url.startsWith(origin) && !url.startsWith("blob:") && !url.startsWith("data:")) outsideRequests.push(url);
      if (!url.startsWith(origin)) return;
      const { pathname, searchParams } = new URL(url);
      if (req.method() === "POST" && pathname === "/api/v1/assessments") {
        sentBodies.push(JSON.parse(req.postData() || "null"));
      }
      if (req.method() === "GET" && pathname === "/api/v1/assessments") listQueries.push(searchParams);
      if (req.method() === "PATCH") patches.push({ pathname, body: JSON.parse(req.postData() || "null") });
      if (req.method() === "DELETE") deletes.push(pathname);
    });

    // 1. Sign in: a wrong key is refused with a message, the right one is accepted.
    await page.goto(baseUrl, { waitUntil: "load" });
    await page.locator("#view-signin").waitFor({ state: "visible" });
    check(true, "the sign-in form is shown to a visitor without a key");
    await axeCheck(page, "the sign-in form");
    await page.getByLabel("API key").fill("sd_wrong_key_for_the_test");
    await page.getByRole("button", { name: "Sign in" }).click();
    const refusal = page.locator("#signin-error");
    await page.waitForFunction(() => document.querySelector("#signin-error")?.textContent.trim().length > 0);
    check(/not accepted/i.test(await refusal.textContent()), `a wrong key is refused in words: "${(await refusal.textContent()).trim()}"`);
    await axeCheck(page, "the sign-in form with a refused key");
    await page.getByLabel("API key").fill(apiKey);
    await page.keyboard.press("Enter");
    await page.locator("#view-new").waitFor({ state: "visible" });
    check(true, "the right key (submitted with Enter) opens the new-assessment form");
    check(
      (await page.evaluate(() => sessionStorage.getItem("spinedose.api_key"))) === apiKey,
      "the key is kept in sessionStorage",
    );

    const unlabelled = await page.evaluate(() =>
      [...document.querySelectorAll("#upload-form input, #upload-form select")]
        .filter((el) => el.labels.length === 0)
        .map((el) => el.name || el.id),
    );
    check(unlabelled.length === 0, `every form control has a label${unlabelled.length ? ` (not: ${unlabelled.join(", ")})` : ""}`);
    // The fields the operator's profile can give start empty, saying (placeholder and hint) what an empty one
    // takes; sex's first choice, "from the profile", is the empty one.
    for (const [name, { fallback }] of Object.entries(PROFILE_FIELDS)) {
      const info = await page.locator(`#upload-form [name="${name}"]`).evaluate((el) => ({
        value: el.value,
        label: el.labels[0]?.textContent.trim() ?? "",
        placeholder: el.getAttribute("placeholder") || "",
        hint: (el.getAttribute("aria-describedby") || "").split(/\s+/).map((ref) => document.getElementById(ref)?.textContent.trim() ?? "").join(" "),
        first: el.tagName === "SELECT" ? [el.options[0]?.value, el.options[0]?.textContent.trim()] : null,
      }));
      const says = `${info.placeholder} ${info.hint} ${info.first?.[1] ?? ""}`;
      check(
        info.value === "" && /profile/i.test(says) && says.includes(fallback) && (!info.first || (info.first[0] === "" && /^from the profile/.test(info.first[1]))),
        `“${info.label}” (${name}) starts empty and says an empty one takes the profile, else ${fallback}: ${info.first ? `first choice "${info.first[1]}"; ` : ""}placeholder "${info.placeholder}", hint "${info.hint}"`,
      );
    }
    await axeCheck(page, "the new-assessment form");

    // The Advanced part: collapsed at first, one labelled select per option, a first "default (…)" choice
    // that sends nothing, then the value spellings of the API.
    const advanced = page.locator("#advanced");
    check(!(await advanced.evaluate((el) => el.open)), "the Advanced part is collapsed by default");
    check(!(await page.getByLabel("Spine model integrator", { exact: true }).isVisible()), "its controls are hidden while it is collapsed");
    await advanced.locator("summary").click();
    check(await advanced.evaluate((el) => el.open), "a click on “Advanced” opens it");
    const legend = (await advanced.locator("fieldset > legend").textContent()).trim();
    check(legend.length > 0, `the Advanced controls are a fieldset with a legend ("${legend}")`);
    for (const [name, label] of Object.entries(OPTION_LABELS)) {
      const select = page.getByLabel(label, { exact: true });
      const info = await select.evaluate((el) => ({
        name: el.name,
        tag: el.tagName,
        value: el.value,
        choices: [...el.options].map((o) => [o.value, o.textContent.trim()]),
      }));
      const [first, ...rest] = info.choices;
      const allowed = { gravity_removal: ["mean", "none"], integrator: ["rk4", "exact"], seat_contact: ["linear", "compression-only"], mass_scaling: ["proportional", "masses-only"], limits: ["eu", "de"] }[name];
      check(
        info.tag === "SELECT" && info.name === name && info.value === "" &&
          first[0] === "" && first[1] === `default (${DEFAULT_OPTIONS[name]})` &&
          JSON.stringify(rest.map(([v]) => v)) === JSON.stringify(allowed),
        `“${label}” selects ${name}: ${info.choices.map(([v, t]) => `${v || "∅"}=${t}`).join(", ")}`,
      );
    }
    await axeCheck(page, "the new-assessment form with Advanced open");
    await advanced.scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(artifacts, "dashboard-form-advanced-desktop.png"), fullPage: true });
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(200);
    const formOverflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    check(formOverflow <= 0, `at 390 px the form does not scroll sideways (overflow ${formOverflow} px)`);
    await axeCheck(page, "the new-assessment form with Advanced open, 390 px wide");
    await page.screenshot({ path: path.join(artifacts, "dashboard-form-advanced-phone.png"), fullPage: true });
    await page.setViewportSize({ width: 1280, height: 900 });
    await advanced.locator("summary").click();
    check(!(await advanced.evaluate((el) => el.open)), "a second click closes it again (its choices stay at default)");

    // 2. A broken recording, dropped on the drop zone, gets a problem in words.
    const broken = "time_s,ax_m_s2,ay_m_s2,az_m_s2\n0.000,0.1,0.2,0.3\n0.001,0.1,abc,0.3\n0.002,0.1,0.2,0.3\n";
    const dataTransfer = await page.evaluateHandle((text) => {
      const transfer = new DataTransfer();
      transfer.items.add(new File([text], "broken.csv", { type: "text/csv" }));
      return transfer;
    }, broken);
    await page.dispatchEvent("#drop-zone", "dragenter", { dataTransfer });
    await page.dispatchEvent("#drop-zone", "drop", { dataTransfer });
    const chosen = (await page.locator("#file-chosen").textContent()).trim();
    check(chosen.includes("broken.csv"), `a dropped file is taken: "${chosen}"`);
    await page.getByRole("button", { name: "Upload and assess" }).click();
    const problem = page.locator("#job-problem");
    await problem.waitFor({ state: "visible", timeout: 30_000 });
    const problemText = (await problem.innerText()).trim();
    check(problemText.length > 10, `a broken file is explained: "${problemText.replace(/\s+/g, " ")}"`);
    check(/line 3/i.test(problemText), "the explanation names the line of the bad value");
    // The code the API itself gives this file, read independently of the page.
    const brokenForm = new FormData();
    brokenForm.append("file", new Blob([broken], { type: "text/csv" }), "broken.csv");
    const brokenProblem = await (await fetch(new URL("/api/v1/recordings", baseUrl), {
      method: "POST",
      headers: { Authorization: `Bearer ${apiKey}` },
      body: brokenForm,
    })).json();
    check(
      typeof brokenProblem.code === "string" && problemText.includes(`Reason code: ${brokenProblem.code}`),
      `the explanation shows the problem's code ${brokenProblem.code}`,
    );
    check(!/Unprocessable Entity/.test(problemText), "the HTTP reason phrase is not the title");
    await axeCheck(page, "the upload problem");
    await problem.scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(artifacts, "dashboard-upload-problem.png") });

    // 3. The example recording: upload, follow the job, land on the result.
    await page.getByLabel("Seat acceleration file").setInputFiles(examplePath);
    await page.locator("#view-new #operator").fill("op-browser-test");
    await page.getByLabel("Vehicle").fill("wheel-loader-7");
    // Today 08:00 (local time): the operator's day, inside the fleet's last 30 days.
    const today = new Date();
    const localDay = `${today.getFullYear()}-${String(today.getMonth() + 1).padStart(2, "0")}-${String(today.getDate()).padStart(2, "0")}`;
    await page.getByLabel("Measured at").fill(`${localDay}T08:00`);
    await page.getByLabel("Daily exposure (hours)").fill("3");
    await page.getByLabel("Activity", { exact: true }).fill("wheel loader");
    await page.getByRole("button", { name: "Upload and assess" }).click();
    await page.waitForFunction(() => document.body.dataset.resultReady, null, { timeout: RESULT_TIMEOUT_MS });
    const id = await page.evaluate(() => document.body.dataset.resultReady);
    check(Boolean(id) && page.url().includes(`#/assessments/${encodeURIComponent(id)}`), `the result page opened for assessment ${id}`);
    check((await page.locator("#upload-progress").evaluate((el) => el.value)) === 1, "the upload progress bar reached 100 %");

    // 4. The cards and tables show the API's report.
    const assessment = await (await api(`/api/v1/assessments/${encodeURIComponent(id)}`)).json();
    check(assessment.status === "done", `the API reports the assessment done (status ${assessment.status})`);
    const report = assessment.report;
    check(report && typeof report === "object", "the API's assessment carries a report");
    await checkReportShown(page, report, "defaults");
    // Measured, and the newest of its recording. The profile fields were left empty, so none is sent; the
    // operator it names is new, with a bare profile (its days per year, else nothing): so each value comes from
    // the profile or the default, and the page says which, as the API does.
    await checkStandingShown(page, assessment, "defaults");
    checkProfileFieldsSent(sentBodies[0], assessment, {}, "defaults");
    await checkSourcesShown(page, report, "defaults");

    // 5. The first assessment sent no options (all at default); the API filled in every default.
    check(sentBodies.length === 1 && !("options" in (sentBodies[0] || {})) && !("gravity_removal" in (sentBodies[0] || {})), `the form sent no options when all are at default (body: ${JSON.stringify(sentBodies[0])})`);
    check(sameObject(assessment.request?.options, DEFAULT_OPTIONS), `the API's request.options holds the defaults: ${JSON.stringify(assessment.request?.options)}`);
    await checkOptionsShown(page, assessment.request?.options, "defaults");
    await axeCheck(page, "the result page");

    // 6. The plots are the server's SVGs, inline, with content.
    for (const name of PLOTS) {
      const info = await page.locator(`#plots [data-plot="${name}"]`).evaluate((figure) => {
        const svg = figure.querySelector("svg");
        if (!svg) return { present: false, text: figure.textContent.trim() };
        const box = svg.getBoundingClientRect();
        return {
          present: true,
          shapes: svg.querySelectorAll("path, polyline, polygon, line, rect, circle").length,
          texts: svg.querySelectorAll("text").length,
          width: box.width,
          height: box.height,
        };
      });
      const served = await (await api(`/api/v1/assessments/${encodeURIComponent(id)}/plots/${name}.svg`)).text();
      const servedShapes = (served.match(/<(path|polyline|polygon|line|rect|circle)\b/g) || []).length;
      check(info.present, `plot ${name} is an inline <svg>${info.present ? "" : ` (page says: ${info.text})`}`);
      if (info.present) {
        check(info.shapes > 0 && info.shapes === servedShapes, `plot ${name} has the server's ${servedShapes} shapes (page: ${info.shapes})`);
        check(info.width > 100 && info.height > 50, `plot ${name} is laid out at ${Math.round(info.width)}×${Math.round(info.height)} px`);
      }
    }

    // 7. The raw JSON link carries the same report.
    const rawHref = await page.locator("#raw-json").getAttribute("href");
    const raw = await page.evaluate(async (href) => (await fetch(href)).json(), rawHref);
    check(JSON.stringify(raw.report) === JSON.stringify(report), "the raw JSON link holds the API's report");

    await page.screenshot({ path: path.join(artifacts, "dashboard-result-desktop.png"), fullPage: true });
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(200);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    check(overflow <= 0, `at 390 px the page does not scroll sideways (overflow ${overflow} px)`);
    await axeCheck(page, "the result page, 390 px wide");
    await page.screenshot({ path: path.join(artifacts, "dashboard-result-phone.png"), fullPage: true });
    await page.setViewportSize({ width: 1280, height: 900 });

    // 8. Non-default Advanced options: sent as `options` (only those set), echoed by the API's
    // `request.options`, applied to its report, and shown on the result page with figures that match it.
    await page.locator("#account").getByRole("link", { name: "New assessment" }).click();
    await page.locator("#view-new").waitFor({ state: "visible" });
    await checkFreshUploadForm(page, "after the first upload");
    await checkFileKinds(page);
    await page.getByLabel("Seat acceleration file").setInputFiles(examplePath);
    await page.locator("#view-new #operator").fill("op-options-test");
    await page.getByLabel("Vehicle").fill("wheel-loader-7");
    // Off the parameter set's nominal 75 kg, so that masses-only scaling changes the spine figures; with a
    // days per year and a sex typed too (one exposure, one subject and the select), the others left empty.
    const typedProfile = { body_mass_kg: 90, days_per_year: 220, sex: "female" };
    await page.getByLabel("Body mass (kg)", { exact: true }).fill("90");
    await page.getByLabel("Days per year", { exact: true }).fill("220");
    await page.getByLabel("Sex", { exact: true }).selectOption("female");
    await page.locator("#advanced summary").click();
    for (const [name, value] of Object.entries(CHOSEN_OPTIONS)) {
      await page.getByLabel(OPTION_LABELS[name], { exact: true }).selectOption(value);
    }
    await page.getByRole("button", { name: "Upload and assess" }).click();
    await page.waitForFunction((first) => document.body.dataset.resultReady && document.body.dataset.resultReady !== first, id, { timeout: RESULT_TIMEOUT_MS });
    const optionedId = await page.evaluate(() => document.body.dataset.resultReady);
    check(page.url().includes(`#/assessments/${encodeURIComponent(optionedId)}`), `the result page opened for the assessment with options, ${optionedId}`);
    const optionedBody = sentBodies[sentBodies.length - 1] || {};
    check(sameObject(optionedBody.options, CHOSEN_OPTIONS) && !("gravity_removal" in optionedBody), `the form sent exactly the chosen options: ${JSON.stringify(optionedBody.options)}`);
    const optioned = await (await api(`/api/v1/assessments/${encodeURIComponent(optionedId)}`)).json();
    check(optioned.status === "done" && optioned.report, `the API reports the assessment with options done (status ${optioned.status})`);
    checkProfileFieldsSent(optionedBody, optioned, typedProfile, "options");
    const expectedOptions = { ...DEFAULT_OPTIONS, ...CHOSEN_OPTIONS };
    check(sameObject(optioned.request?.options, expectedOptions), `the API's request.options holds exactly ${JSON.stringify(expectedOptions)} (API: ${JSON.stringify(optioned.request?.options)})`);
    const optionedRecording = await (await api(`/api/v1/recordings/${encodeURIComponent(optioned.recording_id)}`)).json();
    check(
      optioned.request?.exposure?.daily_exposure_h === 8 && !optioned.request?.exposure?.activity && optionedRecording.measured_at_source !== "request" && optionedRecording.vehicle_id === "wheel-loader-7",
      `two uploads in a row: nothing of the first carried over (daily exposure ${optioned.request?.exposure?.daily_exposure_h} h, the default; activity ${JSON.stringify(optioned.request?.exposure?.activity)}; measured_at source ${optionedRecording.measured_at_source})`,
    );
    const optionedReport = optioned.report;
    check(
      optionedReport.spine?.contact === "compression-only" && optionedReport.spine?.mass_scaling === "masses-only" && optionedReport.iso2631_1?.profile === "de",
      `the API's report followed them: contact ${optionedReport.spine?.contact}, mass scaling ${optionedReport.spine?.mass_scaling}, limits ${optionedReport.iso2631_1?.profile}`,
    );
    const changed = Object.entries(CARDS).filter(([, source]) => source.value(optionedReport) !== source.value(report)).map(([key]) => key);
    check(changed.length > 0, `the options changed figures the page shows (${changed.join(", ") || "none"}), so the checks below cannot pass on the first result's`);
    await checkReportShown(page, optionedReport, "options");
    await checkOptionsShown(page, optioned.request?.options, "options");
    await checkSourcesShown(page, optionedReport, "options");
    const integratorText = (await page.locator('#options-used dd[data-option="integrator"]').innerText()).trim();
    const usedIntegrator = optionedReport.spine?.integrator;
    check(
      usedIntegrator === "exact" || integratorText.includes(`used ${usedIntegrator}`),
      `the result says which integrator the spine model actually used (${usedIntegrator}): "${integratorText}"`,
    );
    await axeCheck(page, "the result page of the assessment with options");
    await page.locator("#options-used").scrollIntoViewIfNeeded();
    await page.screenshot({ path: path.join(artifacts, "dashboard-result-options-desktop.png"), fullPage: true });
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(200);
    await page.screenshot({ path: path.join(artifacts, "dashboard-result-options-phone.png"), fullPage: true });
    await page.setViewportSize({ width: 1280, height: 900 });

    // 9. An assessment that does not exist: the result page explains the API's problem, with its code.
    const missingId = "00000000-0000-4000-8000-000000000000";
    const missing = await fetch(new URL(`/api/v1/assessments/${missingId}`, baseUrl), { headers: { Authorization: `Bearer ${apiKey}` } });
    const missingProblem = await missing.json();
    await page.goto(`${baseUrl}#/assessments/${missingId}`);
    const resultProblem = page.locator("#result-problem");
    await resultProblem.waitFor({ state: "visible", timeout: 10_000 });
    const resultProblemText = (await resultProblem.innerText()).trim();
    check(
      missing.status === 404 && resultProblemText.includes(`Reason code: ${missingProblem.code}`) && !/^Not Found/.test(resultProblemText),
      `an unknown assessment is explained with the API's code ${missingProblem.code}: "${resultProblemText.replace(/\s+/g, " ")}"`,
    );
    await axeCheck(page, "the result page's problem");

    // 10. The list shows the assessments with their labels.
    await page.setViewportSize({ width: 1280, height: 900 });
    await page.getByRole("link", { name: "Recent" }).click();
    const row = page.locator(`#list-table tbody tr[data-id="${id}"]`);
    await row.waitFor({ state: "visible", timeout: 10_000 });
    const rowText = await row.innerText();
    check(rowText.includes("op-browser-test") && rowText.includes("wheel-loader-7"), `the list shows the assessment with operator and vehicle: "${rowText.replace(/\s+/g, " ")}"`);
    const optionedRow = page.locator(`#list-table tbody tr[data-id="${optionedId}"]`);
    check((await optionedRow.count()) === 1 && (await optionedRow.innerText()).includes("op-options-test"), "the list shows the assessment with options too");
    // The rows come from the API's summaries (no report asked for), with their kind and figures.
    const summaries = (await (await api("/api/v1/assessments?limit=10")).json()).items;
    check(summaries.every((item) => !("report" in item) && typeof item.kind === "string"), "the API's list items are summaries: a kind, no report");
    check(listQueries.length > 0 && listQueries.every((query) => !query.has("include")), `the list asks for summaries only (${listQueries.map((q) => q.toString()).join(" | ")})`);
    const shownKinds = await page.locator("#list-table tbody tr").evaluateAll((rows) => Object.fromEntries(rows.map((r) => [r.dataset.id, r.dataset.kind])));
    check(summaries.every((item) => shownKinds[item.id] === item.kind), `each row carries the API's kind: ${summaries.map((item) => `${item.kind}/${shownKinds[item.id]}`).join(", ")}`);
    const mine = summaries.find((item) => item.id === id);
    const cells = await row.locator("td").allInnerTexts();
    check(
      Boolean(mine) && sameToThreeFigures(cells[3].split(/\s/)[0], mine.s_ed_mpa) && sameToThreeFigures(cells[4].split(/\s/)[0], mine.a8_ms2),
      `the row shows the summary's S_ed ${mine?.s_ed_mpa} and A(8) ${mine?.a8_ms2}: ${cells.slice(3, 5).join(" | ")}`,
    );
    check((await row.locator('[data-tag="scenario"]').count()) === 0, "a measured assessment has no “scenario” tag");
    await axeCheck(page, "the list");

    // 11. Paging: ten more assessments of the same recording push ours to the second page (10 a page).
    const moreIds = [];
    for (let i = 0; i < 10; i += 1) {
      const response = await fetch(new URL("/api/v1/assessments", baseUrl), {
        method: "POST",
        headers: { Authorization: `Bearer ${apiKey}`, "Content-Type": "application/json" },
        body: JSON.stringify({ recording_id: assessment.recording_id }),
      });
      if (response.status !== 202) throw new Error(`POST /api/v1/assessments: HTTP ${response.status} ${await response.text()}`);
      moreIds.push((await response.json()).id);
    }
    const apiPage1 = await (await api("/api/v1/assessments?limit=10")).json();
    const apiPage2 = await (await api(`/api/v1/assessments?limit=10&cursor=${encodeURIComponent(apiPage1.next_cursor)}`)).json();
    const idsOf = (items) => items.map((item) => item.id).join(",");
    const shownIds = () => page.locator("#list-table tbody tr").evaluateAll((rows) => rows.map((row) => row.dataset.id).join(","));
    const newest = apiPage1.items[0].id;
    await page.getByRole("link", { name: "New assessment" }).click();
    await page.getByRole("link", { name: "Recent" }).click();
    await page.locator(`#list-table tbody tr[data-id="${newest}"]`).waitFor({ state: "visible", timeout: 10_000 });
    check((await shownIds()) === idsOf(apiPage1.items), "the first page lists the API's first 10 assessments, newest first");
    check((await page.locator(`#list-table tbody tr[data-id="${id}"]`).count()) === 0, "our assessment is not on the first page any more");
    check(await page.locator("#list-newer").isDisabled(), "“Newer” is disabled on the first page");
    await page.screenshot({ path: path.join(artifacts, "dashboard-list-desktop.png"), fullPage: true });
    await axeCheck(page, "the list, first of two pages");
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(200);
    await axeCheck(page, "the list, 390 px wide");
    await page.screenshot({ path: path.join(artifacts, "dashboard-list-phone.png") });
    await page.setViewportSize({ width: 1280, height: 900 });
    await page.getByRole("button", { name: "Older →" }).click();
    await page.locator(`#list-table tbody tr[data-id="${id}"]`).waitFor({ state: "visible", timeout: 10_000 });
    check((await shownIds()) === idsOf(apiPage2.items), "“Older” shows the API's next page (by its cursor), which holds our assessment");
    check((await page.locator("#list-older").isDisabled()) === !apiPage2.next_cursor, "“Older” is enabled exactly when the API has a further page");
    await axeCheck(page, "the list, second page");
    await page.getByRole("button", { name: "← Newer" }).click();
    await page.locator(`#list-table tbody tr[data-id="${newest}"]`).waitFor({ state: "visible", timeout: 10_000 });
    check(true, "“Newer” goes back to the first page");

    // 12. The operator's day: a second activity of op-browser-test that day, sent over the API; the
    // fleet page ranks the operators as the API does, and the operator page shows the API's day.
    check(sentBodies[0]?.exposure?.activity === "wheel loader" && sentBodies[0]?.exposure?.daily_exposure_h === 3, `the form sent the activity and its duration: ${JSON.stringify(sentBodies[0]?.exposure)}`);
    const firstRecording = await (await api(`/api/v1/recordings/${encodeURIComponent(assessment.recording_id)}`)).json();
    const second = new FormData();
    second.append("metadata", new Blob([JSON.stringify({ operator_id: "op-browser-test", vehicle_id: "haul-truck-2", measured_at: firstRecording.measured_at })], { type: "application/json" }));
    second.append("file", new Blob([await readFile(examplePath)], { type: "text/csv" }), "second.csv");
    const secondRecording = await (await fetch(new URL("/api/v1/recordings", baseUrl), { method: "POST", headers: { Authorization: `Bearer ${apiKey}` }, body: second })).json();
    const secondQueued = await (await fetch(new URL("/api/v1/assessments", baseUrl), {
      method: "POST",
      headers: { Authorization: `Bearer ${apiKey}`, "Content-Type": "application/json" },
      body: JSON.stringify({ recording_id: secondRecording.id, exposure: { daily_exposure_h: 4, activity: "haul truck" } }),
    })).json();
    for (let waited = 0; ; waited += 250) {
      const state = await (await api(`/api/v1/assessments/${secondQueued.id}`)).json();
      if (state.status === "done") break;
      if (state.status === "failed" || waited > RESULT_TIMEOUT_MS) throw new Error(`the second activity's assessment: ${JSON.stringify(state)}`);
      await new Promise((resolve) => setTimeout(resolve, 250));
    }
    // The ten of step 11 done too, so that the recording's current assessment stays put while the page and
    // the API are compared.
    for (const more of moreIds) await finished(more);
    const operators = (await (await api("/api/v1/operators?sort=risk&limit=20")).json()).items;
    const me = operators.find((o) => o.external_id === "op-browser-test");
    const patched = await fetch(new URL(`/api/v1/operators/${me.id}`, baseUrl), {
      method: "PATCH",
      headers: { Authorization: `Bearer ${apiKey}`, "Content-Type": "application/json" },
      body: JSON.stringify({ birth_year: 1980, exposure_start_year: 2005, display_name: "Browser Test" }),
    });
    check(patched.status === 200, `the operator takes a birth year (HTTP ${patched.status})`);
    // A recording of the operator without a date: the upload names none and the file's times are relative.
    const undatedForm = new FormData();
    undatedForm.append("metadata", new Blob([JSON.stringify({ operator_id: "op-browser-test", vehicle_id: "haul-truck-2" })], { type: "application/json" }));
    undatedForm.append("file", new Blob([await readFile(examplePath)], { type: "text/csv" }), "undated.csv");
    const undatedUpload = await fetch(new URL("/api/v1/recordings", baseUrl), { method: "POST", headers: { Authorization: `Bearer ${apiKey}` }, body: undatedForm });
    const undated = await undatedUpload.json();
    check(undatedUpload.status === 201 && !undated.measured_at, `a recording without a date is stored (HTTP ${undatedUpload.status}, measured_at ${undated.measured_at})`);
    const ranked = (await (await api("/api/v1/operators?sort=risk&limit=20")).json()).items;
    await page.locator("#account").getByRole("link", { name: "Operators" }).click();
    await page.locator(`#fleet-table tbody tr[data-id="${me.id}"]`).waitFor({ state: "visible", timeout: 10_000 });
    const fleetIds = await page.locator("#fleet-table tbody tr").evaluateAll((rows) => rows.map((row) => row.dataset.id));
    check(JSON.stringify(fleetIds) === JSON.stringify(ranked.map((o) => o.id)), `the fleet page ranks the operators as the API's sort=risk: ${ranked.map((o) => o.external_id).join(", ")}`);
    const meRanked = ranked.find((o) => o.id === me.id);
    const fleetCells = await page.locator(`#fleet-table tbody tr[data-id="${me.id}"] td`).allInnerTexts();
    check(fleetCells[0].includes("Browser Test") && Number(fleetCells[1]) === meRanked.last_30_days.days, `the fleet row names the operator and its ${meRanked.last_30_days.days} day(s): ${fleetCells.join(" | ")}`);
    check(sameToThreeFigures(fleetCells[2].split(/\s/)[0], meRanked.last_30_days.max_a8_ms2), `the fleet row's highest A(8) ${fleetCells[2]} is the API's ${meRanked.last_30_days.max_a8_ms2}`);
    check(sameToThreeFigures(fleetCells[5].split(/\s/)[0], meRanked.r_at_retirement), `the fleet row's R at retirement ${fleetCells[5]} is the API's ${meRanked.r_at_retirement}`);
    await axeCheck(page, "the fleet page");
    await page.screenshot({ path: path.join(artifacts, "dashboard-fleet-desktop.png"), fullPage: true });

    await page.locator(`#fleet-table tbody tr[data-id="${me.id}"] a`).click();
    await page.waitForFunction((want) => document.body.dataset.operatorReady === want, me.id, { timeout: 20_000 });
    const days = await (await api(`/api/v1/operators/${me.id}/days`)).json();
    // The day's activities are each recording's latest done assessment (step 11 added more of the first).
    const day = days.find((d) => d.activities.some((a) => a.recording_id === assessment.recording_id));
    check(day && day.activities.length === 2, `the API combines the two activities into one day (${day?.date}: ${day?.activities.length})`);
    const dayRow = page.locator(`#operator-days-table tbody tr[data-date="${day.date}"]`);
    const dayCells = await dayRow.locator("td").allInnerTexts();
    const labels = day.activities.map((a) => a.activity || "unlabelled activity");
    check(labels.includes("haul truck") && labels.every((label) => dayCells[1].includes(label)), `the day lists its activities by the API's labels (${labels.join(", ")}): ${dayCells[1].replace(/\s+/g, " ")}`);
    check(sameToThreeFigures(dayCells[2], day.duration_h) && sameToThreeFigures(dayCells[3].split(/\s/)[0], day.a8_ms2) && sameToThreeFigures(dayCells[4].split(/\s/)[0], day.vdv_ms175) && sameToThreeFigures(dayCells[5], day.s_ed_mpa),
      `the day row shows the API's ${day.duration_h} h, A(8) ${day.a8_ms2}, VDV ${day.vdv_ms175}, S_ed ${day.s_ed_mpa}: ${dayCells.slice(2).join(" | ")}`);
    const links = await dayRow.locator("a").evaluateAll((as) => as.map((a) => a.getAttribute("href")));
    const expectedLinks = day.activities.map((a) => `#/assessments/${encodeURIComponent(a.assessment_id)}`);
    check(JSON.stringify(links) === JSON.stringify(expectedLinks) && links.includes(`#/assessments/${encodeURIComponent(secondQueued.id)}`), `each activity links to its assessment: ${links.join(", ")}`);
    const life = await (await api(`/api/v1/operators/${me.id}/working-life`)).json();
    const rCard = await page.locator('#operator-cards [data-card="r_retirement"]').getAttribute("data-value");
    check(Number(rCard) === life.r_at_retirement, `the R at retirement card holds the working life's ${life.r_at_retirement} (page: ${rCard})`);
    for (const [selector, name] of [["#operator-days-plot", "days"], ["#operator-life-plot", "working-life"]]) {
      const served = await (await api(`/api/v1/operators/${me.id}/plots/${name}.svg`)).text();
      const servedShapes = (served.match(/<(path|polyline|polygon|line|rect|circle)\b/g) || []).length;
      const shapes = await page.locator(selector).evaluate((el) => el.querySelectorAll("svg path, svg polyline, svg polygon, svg line, svg rect, svg circle").length);
      check(shapes > 0 && shapes === servedShapes, `the operator's ${name} plot is the server's SVG (${servedShapes} shapes; page: ${shapes})`);
    }
    const bars = (await (await api(`/api/v1/operators/${me.id}/plots/days.svg`)).text()).match(/<rect\b/g)?.length ?? 0;
    check(bars >= 2 * days.length, `the days plot has a bar per day for A(8) and for VDV (${bars} rects for ${days.length} day(s))`);
    const newestDay = days[days.length - 1];
    const dayVerdict = page.locator('#operator-verdicts [data-verdict="directive"]');
    const dayWorse = DIRECTIVE_ORDER[newestDay.eu_2002_44.vdv] > DIRECTIVE_ORDER[newestDay.eu_2002_44.a8] ? newestDay.eu_2002_44.vdv : newestDay.eu_2002_44.a8;
    const dayVerdictText = (await dayVerdict.innerText()).trim();
    check((await dayVerdict.getAttribute("data-class")) === dayWorse && DIRECTIVE_WORDS[dayWorse].test(dayVerdictText) && dayVerdictText.includes(newestDay.date), `the operator's newest day has the Directive verdict of the API's ${dayWorse}: "${dayVerdictText}"`);
    const workingLifeVerdict = page.locator('#operator-verdicts [data-verdict="iso2631_5_2004"]');
    check((await workingLifeVerdict.count()) === 1 && (await workingLifeVerdict.getAttribute("data-class")) === meRanked.r_risk, `and the working life's R verdict (${meRanked.r_risk})`);
    await axeCheck(page, "the operator page");
    await page.screenshot({ path: path.join(artifacts, "dashboard-operator-desktop.png"), fullPage: true });
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(200);
    const operatorOverflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    check(operatorOverflow <= 0, `at 390 px the operator page does not scroll sideways (overflow ${operatorOverflow} px)`);
    await axeCheck(page, "the operator page, 390 px wide");
    await page.setViewportSize({ width: 1280, height: 900 });

    // 13. The operator page lists the undated recording (with the API's warning) and the assessments the
    // profile no longer matches (the birth year above changes the age that was taken from the defaults).
    const meNow = await (await api(`/api/v1/operators/${me.id}`)).json();
    check((meNow.undated_recordings || []).some((r) => r.recording_id === undated.id), `the API lists the recording as undated: ${JSON.stringify(meNow.undated_recordings)}`);
    const undatedItem = page.locator(`#operator-undated-list li[data-recording-id="${undated.id}"]`);
    const undatedWarning = (meNow.warnings || []).find((w) => w.code === "undated_recordings");
    const warningShown = (await page.locator("#operator-undated-warning").innerText()).trim();
    check(
      (await undatedItem.count()) === 1 && Boolean(undatedWarning) && !/PATCH/.test(warningShown) && /date each below\.$/.test(warningShown) &&
        warningShown.toLowerCase().startsWith(String(undatedWarning.message).split("; date each with")[0].trim().toLowerCase()),
      `the page lists it under “Undated recordings” with the API's warning in the page's words (no PATCH: the form is below): "${warningShown}"`,
    );
    const shownMismatches = await page.locator("#operator-mismatch-list > li").evaluateAll((items) => items.map((li) => li.dataset.assessmentId));
    const mismatches = meNow.profile_mismatches || [];
    // The assessments of step 11 and the haul truck's took age at start, years of exposure and age from the
    // defaults; the profile now gives others (born 1980, exposed since 2005).
    check(mismatches.length > 0, `the API lists assessments that no longer match the profile (${mismatches.length})`);
    check(
      JSON.stringify(shownMismatches) === JSON.stringify(mismatches.map((m) => m.assessment_id)) && (await page.locator("#operator-mismatches").isVisible()) === mismatches.length > 0,
      `the page lists the API's ${mismatches.length} assessment(s) that no longer match the profile: ${mismatches.map((m) => `${m.assessment_id} (${(m.fields || []).join(", ")})`).join("; ")}`,
    );

    // Dating it from the page: a PATCH with RFC 3339 UTC, then the page reloads without it.
    await undatedItem.getByLabel(/was measured/).fill(`${localDay}T09:00`);
    await undatedItem.getByRole("button", { name: /^Set the date/ }).click();
    await page.waitForFunction(
      ([want, rec]) => document.body.dataset.operatorReady === want && !document.querySelector(`#operator-undated-list li[data-recording-id="${rec}"]`),
      [me.id, undated.id],
      { timeout: 20_000 },
    );
    const sentDate = patches.find((p) => p.pathname === `/api/v1/recordings/${undated.id}`)?.body?.measured_at;
    const localNine = await page.evaluate((text) => new Date(text).getTime(), `${localDay}T09:00`);
    check(typeof sentDate === "string" && /Z$/.test(sentDate) && Date.parse(sentDate) === localNine, `the page sent measured_at ${sentDate} (UTC) for the local ${localDay} 09:00`);
    const dated = await (await api(`/api/v1/recordings/${undated.id}`)).json();
    check(Date.parse(dated.measured_at) === localNine && dated.measured_at_source === "request", `the API's recording is dated ${dated.measured_at} (${dated.measured_at_source})`);
    const noticeShown = (await page.locator("#operator-notice").innerText()).trim();
    check(/is dated/.test(noticeShown), `the page says so: "${noticeShown}"`);

    // Re-assessing the first mismatch from the page: the new assessment of its recording opens, filled from the profile.
    if (mismatches.length > 0) {
      const target = mismatches[0];
      const before = await (await api(`/api/v1/assessments/${encodeURIComponent(target.assessment_id)}`)).json();
      await page.locator(`#operator-mismatch-list > li[data-assessment-id="${target.assessment_id}"]`).getByRole("button", { name: /^Re-assess/ }).click();
      await page.waitForFunction(
        (old) => location.hash.startsWith("#/assessments/") && document.body.dataset.resultReady && document.body.dataset.resultReady !== old,
        target.assessment_id,
        { timeout: RESULT_TIMEOUT_MS },
      );
      const reId = await page.evaluate(() => document.body.dataset.resultReady);
      const reBody = sentBodies[sentBodies.length - 1] || {};
      const re = await (await api(`/api/v1/assessments/${encodeURIComponent(reId)}`)).json();
      check(
        reBody.recording_id === target.recording_id && re.recording_id === target.recording_id && re.kind === "measured" && re.status === "done",
        `“Re-assess” started and opened a new measured assessment ${reId} of recording ${target.recording_id} (body: ${JSON.stringify(reBody)})`,
      );
      check(re.request?.exposure?.daily_exposure_h === before.request?.exposure?.daily_exposure_h, `it keeps the daily exposure the old one was given (${before.request?.exposure?.daily_exposure_h} h; new: ${re.request?.exposure?.daily_exposure_h} h)`);
      check(Object.values(re.report?.subject?.source || {}).includes("operator"), `it takes values from the operator's profile now: ${JSON.stringify(re.report?.subject?.source)}`);
      await checkSourcesShown(page, re.report, "re-assessed");
      const after = await (await api(`/api/v1/operators/${me.id}`)).json();
      check(!(after.profile_mismatches || []).some((m) => m.recording_id === target.recording_id), "the operator no longer lists that recording as not matching the profile");
    }

    // 14. A superseded assessment (step 11's assessments of the same recording came after it): the notice
    // links to the newer one; then it is deleted through the confirmation, and the page goes to the list.
    const old = await (await api(`/api/v1/assessments/${encodeURIComponent(id)}`)).json();
    check(Boolean(old.superseded_by) && old.superseded_by !== id, `the API says the first assessment is superseded (by ${old.superseded_by})`);
    await page.goto(`${baseUrl}#/assessments/${encodeURIComponent(id)}`);
    await page.waitForFunction((want) => document.body.dataset.resultReady === want, id, { timeout: RESULT_TIMEOUT_MS });
    await checkStandingShown(page, old, "superseded");
    await axeCheck(page, "the result page of a superseded assessment");
    await page.getByRole("button", { name: "Delete assessment" }).click();
    const confirmBox = page.locator("#delete-confirm");
    check(await confirmBox.isVisible(), "“Delete assessment” asks for a confirmation first");
    check(deletes.length === 0, "nothing is deleted before the confirmation");
    await axeCheck(page, "the delete confirmation");
    await page.locator("#result-delete").screenshot({ path: path.join(artifacts, "dashboard-delete-confirm.png") });
    await page.getByRole("button", { name: "Cancel" }).click();
    check((await confirmBox.isHidden()) && deletes.length === 0, "“Cancel” closes it, and nothing is deleted");
    await page.getByRole("button", { name: "Delete assessment" }).click();
    await page.getByRole("button", { name: "Yes, delete it" }).click();
    await page.locator("#view-list").waitFor({ state: "visible", timeout: 10_000 });
    await page.waitForFunction(() => /deleted/i.test(document.querySelector("#list-notice")?.textContent || ""), null, { timeout: 10_000 });
    const gone = await fetch(new URL(`/api/v1/assessments/${encodeURIComponent(id)}`, baseUrl), { headers: { Authorization: `Bearer ${apiKey}` } });
    check(
      JSON.stringify(deletes) === JSON.stringify([`/api/v1/assessments/${encodeURIComponent(id)}`]) && gone.status === 404 && page.url().endsWith("#/assessments"),
      `the confirmed delete sent DELETE ${deletes.join(", ")}, the API no longer has it (HTTP ${gone.status}), and the page is the list`,
    );

    await checkOperatorsAndDocuments(page, { me, day, assessmentId: secondQueued.id, patches, deletes });

    await checkRecordings(page, { recordingId: assessment.recording_id });
    await checkKeptValues(page);

    if (channelsPath) await checkChannels(page);

    check(axeViews.length >= 40, `axe-core ran on ${axeViews.length} views: ${axeViews.join("; ")}`);
    check(pageErrors.length === 0, `no script errors in the page${pageErrors.length ? `: ${pageErrors.join(" | ")}` : ""}`);
    check(outsideRequests.length === 0, `nothing fetched from outside the server${outsideRequests.length ? `: ${outsideRequests.join(", ")}` : ""}`);
    await context.close();
  } finally {
    await browser.close();
  }
}

main().then(
  () => {
    console.log(failures === 0 ? "dashboard: all checks passed" : `dashboard: ${failures} check(s) failed`);
    process.exit(failures === 0 ? 0 : 1);
  },
  (err) => {
    console.error(`dashboard: stopped: ${err.stack || err}`);
    process.exit(1);
  },
);
