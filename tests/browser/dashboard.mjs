// Real-browser test of the dashboard: Debian's headless Chromium driven by playwright-core.
//
//   node tests/browser/dashboard.mjs BASE_URL API_KEY EXAMPLE_FILE [ARTIFACT_DIR] [CHANNELS_FILE]
//
// Signs in (a wrong key first, which must be refused in words), uploads EXAMPLE_FILE, waits for the
// result, checks that every headline card shows the figure and class of the API's own report, that the
// per-axis tables match it, that the five server plots are inline SVG with content, that a broken file
// gets a readable problem (with its code), that a second assessment with non-default Advanced options
// sends exactly those options, which the API's `request.options` echoes and the result page shows, and
// that the list shows the assessments. axe-core runs on every view it visits (sign-in, form with the
// Advanced part open, upload problem, result, result problem, list; light and dark scheme, and at phone
// width where the layout changes), and any violation fails the test. Screenshots (desktop and 390 px
// phone width) go to ARTIFACT_DIR (default tests/artifacts/). With CHANNELS_FILE (a CSV with floor and
// head channels) it also checks the seat-isolation and model-against-the-head figures and plots of its
// result, runs a what-if from the result page's form and checks the comparison shown against the API's.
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

/** The cards and the per-axis tables on the page agree with `report` (the API's own). */
async function checkReportShown(page, report, label) {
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
  await axeCheck(page, "the what-if comparison");
  await page.screenshot({ path: path.join(artifacts, "dashboard-what-if-desktop.png"), fullPage: true });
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
    // The bodies of the page's `POST /api/v1/assessments`, in order.
    const sentBodies = [];
    page.on("request", (req) => {
      const url = req.url();
      if (!url.startsWith(origin) && !url.startsWith("blob:") && !url.startsWith("data:")) outsideRequests.push(url);
      if (req.method() === "POST" && url.startsWith(origin) && new URL(url).pathname === "/api/v1/assessments") {
        sentBodies.push(JSON.parse(req.postData() || "null"));
      }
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
    await page.getByLabel("Seat acceleration file").setInputFiles(examplePath);
    await page.locator("#view-new #operator").fill("op-options-test");
    await page.getByLabel("Vehicle").fill("wheel-loader-7");
    // Off the parameter set's nominal 75 kg, so that masses-only scaling changes the spine figures.
    await page.getByLabel("Body mass (kg)").fill("90");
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
    check(optionedBody.subject?.body_mass_kg === 90, `and the body mass of 90 kg (${optionedBody.subject?.body_mass_kg})`);
    const optioned = await (await api(`/api/v1/assessments/${encodeURIComponent(optionedId)}`)).json();
    check(optioned.status === "done" && optioned.report, `the API reports the assessment with options done (status ${optioned.status})`);
    const expectedOptions = { ...DEFAULT_OPTIONS, ...CHOSEN_OPTIONS };
    check(sameObject(optioned.request?.options, expectedOptions), `the API's request.options holds exactly ${JSON.stringify(expectedOptions)} (API: ${JSON.stringify(optioned.request?.options)})`);
    const optionedReport = optioned.report;
    check(
      optionedReport.spine?.contact === "compression-only" && optionedReport.spine?.mass_scaling === "masses-only" && optionedReport.iso2631_1?.profile === "de",
      `the API's report followed them: contact ${optionedReport.spine?.contact}, mass scaling ${optionedReport.spine?.mass_scaling}, limits ${optionedReport.iso2631_1?.profile}`,
    );
    const changed = Object.entries(CARDS).filter(([, source]) => source.value(optionedReport) !== source.value(report)).map(([key]) => key);
    check(changed.length > 0, `the options changed figures the page shows (${changed.join(", ") || "none"}), so the checks below cannot pass on the first result's`);
    await checkReportShown(page, optionedReport, "options");
    await checkOptionsShown(page, optioned.request?.options, "options");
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
    await axeCheck(page, "the list");

    // 11. Paging: ten more assessments of the same recording push ours to the second page (10 a page).
    for (let i = 0; i < 10; i += 1) {
      const response = await fetch(new URL("/api/v1/assessments", baseUrl), {
        method: "POST",
        headers: { Authorization: `Bearer ${apiKey}`, "Content-Type": "application/json" },
        body: JSON.stringify({ recording_id: assessment.recording_id }),
      });
      if (response.status !== 202) throw new Error(`POST /api/v1/assessments: HTTP ${response.status} ${await response.text()}`);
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
    const operators = (await (await api("/api/v1/operators?sort=risk&limit=20")).json()).items;
    const me = operators.find((o) => o.external_id === "op-browser-test");
    const patched = await fetch(new URL(`/api/v1/operators/${me.id}`, baseUrl), {
      method: "PATCH",
      headers: { Authorization: `Bearer ${apiKey}`, "Content-Type": "application/json" },
      body: JSON.stringify({ birth_year: 1980, exposure_start_year: 2005, display_name: "Browser Test" }),
    });
    check(patched.status === 200, `the operator takes a birth year (HTTP ${patched.status})`);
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
    await axeCheck(page, "the operator page");
    await page.screenshot({ path: path.join(artifacts, "dashboard-operator-desktop.png"), fullPage: true });
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(200);
    const operatorOverflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    check(operatorOverflow <= 0, `at 390 px the operator page does not scroll sideways (overflow ${operatorOverflow} px)`);
    await axeCheck(page, "the operator page, 390 px wide");
    await page.setViewportSize({ width: 1280, height: 900 });

    if (channelsPath) await checkChannels(page);

    check(axeViews.length >= 17, `axe-core ran on ${axeViews.length} views: ${axeViews.join("; ")}`);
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
