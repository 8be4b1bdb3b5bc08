// Polls `GET /api/v1/assessments/{id}` until the job is done or failed.

import { getAssessment } from "./api.js";
import { sleep } from "./dom.js";

const FIRST_DELAY_MS = 250;
const MAX_DELAY_MS = 2000;

/** Calls `onUpdate(assessment)` on every poll; resolves with the final (done or failed) assessment. */
export async function followAssessment(id, onUpdate, signal) {
  let delay = FIRST_DELAY_MS;
  for (;;) {
    const assessment = await getAssessment(id, signal);
    onUpdate(assessment);
    if (assessment.status === "done" || assessment.status === "failed") return assessment;
    await sleep(delay, signal);
    delay = Math.min(MAX_DELAY_MS, Math.round(delay * 1.5));
  }
}
