// The jobs page: every job, top-level jobs newest first with their children under them, live
// while anything runs. One request per refresh: GET /dem/job-table (status, inputs, key results).
import { api, duration, el, fmt, isFinal, pageHref, showError, token } from "./common.js";

// The few results that say what a run found, per process (the rest is on the job's page).
const KEY_RESULTS = {
  ucs: ["ucs_pa", "youngs_pa", "poisson", "peak_strain"],
  biaxial: ["peak_deviator_pa", "peak_pa", "youngs_pa", "poisson"],
  brazilian: ["tensile_strength_pa", "peak_force_n"],
  wave: ["cp_m_s", "eta_peak_mean", "eta_energy_mean", "particles"],
  sweep: ["points_done", "points_total", "eta0_peak", "cp_m_s"],
  calibrate: ["status", "beta_n", "eta_achieved", "best_beta_n", "best_eta", "iterations"],
  genesis: ["specimen.particles", "specimen.porosity", "specimen.bonds", "specimen.coordination"],
  custom: ["steps", "time_s", "contacts_touching"],
};

function keyResults(job) {
  const r = job["dem:keyResults"] || {};
  let keys = (KEY_RESULTS[job.processID] || []).filter((k) => k in r);
  if (keys.length === 0) keys = Object.keys(r).filter((k) => typeof r[k] === "number").slice(0, 4);
  return keys.map((k) => `${k}=${fmt(r[k])}`).join("  ");
}

// only: the keys to show (a child's full resolved inputs are long: its siblings tell which matter).
function keyInputs(job, only) {
  const inputs = job["dem:inputs"] || {};
  return Object.entries(inputs)
    .filter(([k]) => !only || only.includes(k))
    .filter(([, v]) => v === null || typeof v !== "object" || (Array.isArray(v) && v.length <= 4))
    .map(([k, v]) => `${k}=${Array.isArray(v) ? `[${v.map(fmt).join(",")}]` : fmt(v)}`)
    .join("  ");
}

function labels(job) {
  const out = [];
  const inputs = job["dem:inputs"] || {};
  if (inputs.fidelity) out.push(inputs.fidelity);
  if (job["dem:children"]) out.push(`${job["dem:children"].done}/${job["dem:children"].total} children`);
  if (job["dem:parent"]) out.push(`child ${job["dem:childIndex"] + 1}`);
  if (job["dem:attempt"] > 1) out.push(`attempt ${job["dem:attempt"]}`);
  const w = (job["dem:keyResults"] || {})["dem:warnings"];
  if (w) out.push(`${w} warning${w > 1 ? "s" : ""}`);
  return out.map((t) => el("span", { class: "label", text: t }));
}

function statusCell(job) {
  const td = el("td", {}, el("span", { class: `status ${job.status}`, text: job.status }));
  if (job.status === "running" || job.status === "accepted") {
    td.append(" ", el("progress", { max: "100", value: String(job.progress || 0) }), ` ${job.progress || 0} %`);
    if (job.message) td.append(el("div", { class: "muted", text: job.message }));
  } else if (job.status === "failed") {
    td.append(el("div", { class: "muted", text: job.message }));
  }
  return td;
}

// The inputs whose values differ between the children of one parent (e.g. dp_nratio).
function varyingKeys(kids) {
  if (kids.length < 2) return ["dp_nratio"];
  const keys = Object.keys(kids[0]["dem:inputs"] || {});
  return keys.filter((k) => kids.some((j) => JSON.stringify((j["dem:inputs"] || {})[k]) !==
    JSON.stringify((kids[0]["dem:inputs"] || {})[k])));
}

function row(job, child, only) {
  const link = el("a", { href: pageHref(`/jobs/${job.jobID}/view`), text: job.jobID.slice(0, 8) });
  return el("tr", { class: child ? "child" : "top", "data-job": job.jobID, "data-status": job.status },
    el("td", {}, link),
    el("td", { text: job.processID }),
    statusCell(job),
    el("td", { class: "kv", text: keyInputs(job, only) }),
    el("td", { class: "kv", text: keyResults(job) }),
    el("td", { text: duration(job) }),
    el("td", {}, ...labels(job)));
}

async function refresh() {
  const table = await api("/dem/job-table");
  const jobs = table.jobs;
  const children = new Map();
  for (const j of jobs) {
    const p = j["dem:parent"];
    if (p) {
      if (!children.has(p)) children.set(p, []);
      children.get(p).push(j);
    }
  }
  const ids = new Set(jobs.map((j) => j.jobID));
  const body = document.querySelector("#jobs tbody");
  const rows = [];
  for (const j of jobs) {
    // A child whose parent is not in the list (an older page) is shown at the top level.
    if (j["dem:parent"] && ids.has(j["dem:parent"])) continue;
    rows.push(row(j, false));
    const kids = (children.get(j.jobID) || []).sort((a, b) => a["dem:childIndex"] - b["dem:childIndex"]);
    const only = varyingKeys(kids);
    for (const k of kids) rows.push(row(k, true, only));
  }
  body.replaceChildren(...rows);
  document.getElementById("empty").hidden = jobs.length > 0;
  document.body.dataset.jobs = String(jobs.length);
  document.body.dataset.ready = "1";
  return jobs.some((j) => !isFinal(j.status));
}

async function loop() {
  try {
    const live = await refresh();
    setTimeout(loop, live ? 2000 : 10000);
  } catch (e) {
    showError(`Cannot load the jobs: ${e.message}`);
    document.body.dataset.ready = "1";
  }
}

token();
loop();
