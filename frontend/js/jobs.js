// Following a job of the service: poll GET /api/jobs/{id} and feed a progress bar with the
// progress (0..1) and message the job stores, until it succeeds, fails or is cancelled.

import { ApiError, api, get } from "./api.js";
import { h } from "./dom.js";

export const FINISHED = ["succeeded", "failed", "cancelled"];

/** A job's progress (0..1, may be missing) as a whole percentage, 0..100. */
export function percent(fraction) {
  return Math.round(Math.max(0, Math.min(1, Number(fraction) || 0)) * 100);
}

/** A progress bar element with set(fraction, message); shows the percentage in words too. */
export function progressBar(id) {
  const bar = h("div", { class: "bar" });
  const pct = h("div", { class: "pct" }, "0 %");
  const message = h("div", { class: "muted", id: `${id}-message`, "aria-live": "polite" }, "");
  const track = h("div", { class: "progress", id, role: "progressbar", "aria-valuemin": "0",
    "aria-valuemax": "100", "aria-valuenow": "0" }, bar, pct);
  const element = h("div", { class: "progress-box" }, track, message);
  return {
    element,
    set(fraction, text, status) {
      const share = percent(fraction);
      bar.style.width = `${share}%`;
      pct.textContent = `${share} %`;
      track.setAttribute("aria-valuenow", String(share));
      track.dataset.status = status || "";
      message.textContent = text || "";
    },
  };
}

/**
 * Poll a job until it finishes. onUpdate(job) is called on every answer. Resolves with the
 * finished job; a failed job rejects with an ApiError carrying its problems; stop() ends polling.
 */
export function followJob(jobId, onUpdate, { intervalMs = 300 } = {}) {
  let stopped = false;
  const promise = new Promise((resolve, reject) => {
    const tick = async () => {
      if (stopped) return;
      let job;
      try {
        job = await get(`/api/jobs/${encodeURIComponent(jobId)}`);
      } catch (err) {
        reject(err);
        return;
      }
      onUpdate?.(job);
      if (FINISHED.includes(job.status)) {
        if (job.status === "succeeded") resolve(job);
        else reject(new ApiError(422, job.error ?? { detail: job.message || `The job ${job.status}.` },
          job.message || `The job ${job.status}.`));
        return;
      }
      setTimeout(tick, intervalMs);
    };
    tick();
  });
  return { promise, stop() { stopped = true; } };
}

export function cancelJob(jobId) {
  return api("DELETE", `/api/jobs/${encodeURIComponent(jobId)}`);
}
