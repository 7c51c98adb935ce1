// A job's page (/jobs/{id}/view): the paper's figures drawn from the job's own result, live
// while a sweep or a calibration runs (partial results every few seconds).
import { api, download, duration, el, fmt, isFinal, pageHref, showError, token } from "./common.js";
import { color, drawSpecimen, figure, lineChart, sortedBy } from "./figures.js";

const jobId = window.location.pathname.split("/")[2];
const MPA = 1e-6;

function clearFigures() { document.getElementById("figures").replaceChildren(); }

// ---- per process ------------------------------------------------------------------------------

function curveFigures(r) {
  const c = r.curve;
  if (!c) return false;
  if (c.axial_strain && c.axial_stress_pa) {
    const stress = c.axial_stress_pa.map((v) => v * MPA);
    let peak = 0;
    for (let k = 1; k < stress.length; k += 1) if (stress[k] > stress[peak]) peak = k;
    const marker = stress.map((v, k) => (k === peak ? v : null));
    lineChart(figure("stress-strain", "Axial stress against axial strain",
      `peak ${fmt(stress[peak])} MPa at strain ${fmt(c.axial_strain[peak])}`), {
      x: c.axial_strain, xLabel: "axial strain [-]", yLabel: "axial stress [MPa]",
      series: [{ label: "axial stress", values: stress }, { label: "peak", values: marker, points: true, color: "#d1495b" }],
    });
    const lateral = [];
    for (const [key, label] of [["lateral_strain", "lateral strain (used for ν)"],
      ["lateral_strain_gauges", "lateral, gauge particles"], ["lateral_strain_circle", "lateral, measurement circle"]])
      if (c[key]) lateral.push({ label, values: c[key], dash: key === "lateral_strain" ? undefined : [5, 3] });
    if (c.cracks) lateral.push({ label: "cracks", values: c.cracks, scale: "y2", color: "#444" });
    lineChart(figure("lateral", "Lateral strain and cracks against axial strain"), {
      x: c.axial_strain, xLabel: "axial strain [-]", yLabel: "lateral strain [-] (extension +)", y2Label: "broken bonds",
      series: lateral,
    });
    return true;
  }
  // Another static test's curve: every column against the first.
  const keys = Object.keys(c);
  if (keys.length < 2) return false;
  lineChart(figure("curve", `${r.scene || "result"} curve`), {
    x: c[keys[0]], xLabel: keys[0], yLabel: "",
    series: keys.slice(1).map((k) => ({ label: k, values: c[k] })),
  });
  return true;
}

// The index of the largest finite value (the peak), or -1.
function peakIndex(values) {
  let k = -1;
  values.forEach((v, i) => { if (v !== null && Number.isFinite(v) && (k < 0 || v > values[k])) k = i; });
  return k;
}
// A points series that marks values[k] alone.
function peakMarker(values, label, colour) {
  const k = peakIndex(values);
  return { label, values: values.map((v, i) => (i === k ? v : null)), points: true, color: colour };
}

// A biaxial run: one curve per confining stress, on one axis (uPlot.join aligns their x), each
// peak marked; the cracks of every test against the same strain axis.
function testsFigure(r) {
  const tests = (r.tests || []).filter((t) => t.curve && t.curve.axial_strain);
  if (tests.length === 0) return false;
  const y = (t) => t.curve.deviator_pa || t.curve[Object.keys(t.curve)[1]];
  const data = window.uPlot.join(tests.map((t) => [t.curve.axial_strain, y(t).map((v) => v * MPA)]));
  const label = (t) => `σ3 = ${fmt((t.confining_pa ?? t.sigma3_pa ?? 0) * MPA)} MPa`;
  const curves = tests.map((t, k) => ({ label: label(t), values: data[k + 1], color: color(k) }));
  lineChart(figure("tests", "Deviator stress against axial strain, one curve per confining stress",
    tests.map((t) => `${label(t)}: peak ${fmt(t.peak_deviator_pa * MPA)} MPa`).join("; ")), {
    x: data[0], xLabel: "axial strain [-]", yLabel: "σ1 − σ3 [MPa]",
    series: curves.concat(curves.map((c, k) => peakMarker(c.values, `peak, ${c.label}`, color(k)))),
  });
  const cracked = tests.filter((t) => t.curve.cracks);
  if (cracked.length) {
    const cd = window.uPlot.join(cracked.map((t) => [t.curve.axial_strain, t.curve.cracks]));
    lineChart(figure("cracks", "Broken bonds against axial strain"), {
      x: cd[0], xLabel: "axial strain [-]", yLabel: "broken bonds",
      series: cracked.map((t, k) => ({ label: label(t), values: cd[k + 1], color: color(k) })),
    });
  }
  return true;
}

// A Brazilian run: the platen force against the platens' strain, the peak marked (it gives
// sigma_t = 2 F / (pi D t)), and the cracks on the second axis.
function forceFigure(r) {
  const c = r.curve;
  if (!c || !c.force_n_per_m || !c.axial_strain) return false;
  const force = c.force_n_per_m.map((v) => v * 1e-3);
  const series = [{ label: "platen force", values: force }, peakMarker(force, "peak", "#d1495b")];
  if (c.cracks) series.push({ label: "cracks", values: c.cracks, scale: "y2", color: "#444" });
  lineChart(figure("force", "Platen force against platen strain",
    `peak ${fmt(r.peak_force_n_per_m * 1e-3)} kN/m: σt = ${fmt(r.tensile_strength_pa * MPA)} MPa`), {
    x: c.axial_strain, xLabel: "platen strain [-]", yLabel: "force [kN per m of thickness]", y2Label: "broken bonds",
    series,
  });
  return true;
}

function snapshotFigure(r, { caption, colorBy, intact }) {
  const snaps = r.snapshots || [];
  if (snaps.length === 0) return;
  const fig = figure("specimen", caption,
    "bonds broken in tension red, in shear blue" + (intact ? "; intact bonds white" : ""));
  const pick = el("select", { "aria-label": "snapshot" });
  snaps.forEach((s, k) => pick.append(el("option", { value: String(k), text: `${s.label} (t = ${fmt(s.time_s)} s)` })));
  pick.value = String(snaps.length - 1);
  const by = el("select", { "aria-label": "colour by" });
  for (const [v, t] of [["radius_m", "radius"], ["contact_force_n", "contact force"], ["vy_m_s", "velocity y"],
    ["dy_m", "displacement y"]]) by.append(el("option", { value: v, text: t }));
  by.value = colorBy;
  const range = el("span", { class: "muted" });
  const canvas = el("canvas", { class: "specimen" });
  fig.append(el("div", { class: "controls" }, "snapshot ", pick, "  colour by ", by, "  ", range), canvas);
  const draw = () => {
    const s = snaps[Number(pick.value)];
    const { lo, hi } = drawSpecimen(fig, canvas, s, { colorBy: by.value, intact });
    range.textContent = `${fmt(lo)} … ${fmt(hi)}`;
    fig.dataset.snapshot = s.label;
  };
  pick.addEventListener("change", draw);
  by.addEventListener("change", draw);
  draw();
}

function waveFigures(r) {
  const t = (r.history_time_s || []).map((v) => v * 1e3);
  const gauges = r.gauges || [];
  const withHistory = gauges.filter((g) => Array.isArray(g.v_long_m_s));
  if (withHistory.length && t.length) {
    const along = withHistory.filter((g) => g.name.startsWith("L"));
    const across = withHistory.filter((g) => g.name.startsWith("S"));
    lineChart(figure("gauges-L", "Gauge velocity histories L1…L7 along the propagation line (paper Fig. 3.4)",
      "dashed lines: arrival picks (10 % of the source amplitude)"), {
      x: t, xLabel: "time since the pulse started [ms]", yLabel: "particle velocity [m/s]",
      series: along.map((g) => ({ label: g.name, values: g.v_long_m_s })),
      markers: along.filter((g) => g.arrival_s !== null).map((g) => ({ x: g.arrival_s * 1e3, label: g.name })),
    });
    if (across.length)
      lineChart(figure("gauges-S", "Gauge velocity histories S1…S6 across the propagation line (paper Fig. 3.5)"), {
        x: t, xLabel: "time since the pulse started [ms]", yLabel: "particle velocity [m/s]",
        series: across.map((g) => ({ label: g.name, values: g.v_long_m_s })),
      });
  } else {
    figure("gauges-none", "Gauge histories", "this run was submitted with histories=false: no histories stored");
  }
  const pairs = r.eta_peak_pairs || [];
  if (pairs.length) {
    const names = gauges.filter((g) => g.name.startsWith("L")).map((g) => g.name);
    const series = [{ label: "η peak (Eq. 3.5)", values: pairs, points: true },
      { label: "η energy (Eq. 2.12)", values: r.eta_energy_pairs || [], points: true }];
    const kv = (r.theory || {}).kv_eta_energy_pairs || [];
    if (kv.length === pairs.length) series.push({ label: "Kelvin-Voigt theory", values: kv, dash: [5, 3] });
    lineChart(figure("eta-pairs", "Attenuation η per adjacent gauge pair",
      names.length === pairs.length + 1 ? `pairs ${names.slice(0, -1).map((n, k) => `${k + 1}: ${n}-${names[k + 1]}`).join(", ")}` : ""), {
      x: pairs.map((_, k) => k + 1), xLabel: "gauge pair", yLabel: "η [-]", series,
    });
  }
  snapshotFigure(r, { caption: "Model at the chosen times", colorBy: "vy_m_s", intact: false });
}

function sweepFigures(r) {
  const rows = sortedBy(r.rows || [], "dp_nratio");
  const x = rows.map((w) => w.dp_nratio);
  const col = (k) => rows.map((w) => (Number.isFinite(w[k]) ? w[k] : null));
  lineChart(figure("eta-beta", "Attenuation η against dp_nratio β_n (paper Figs. 3.6, 3.8)",
    `${r.points_done} of ${r.points_total} runs done`), {
    x, xLabel: "dp_nratio β_n [-]", yLabel: "η [-]",
    series: [
      { label: "simulated η, peak (Eq. 3.5)", values: col("eta_peak"), points: true, color: color(0) },
      { label: "simulated η, energy (Eq. 2.12)", values: col("eta_energy"), points: true, color: color(1) },
      { label: "paper Eq. 2.13", values: col("paper_eq_2_13"), color: color(2) },
      { label: "paper Eq. 3.6", values: col("paper_eq_3_6"), color: color(3) },
      { label: "Kelvin-Voigt estimator", values: col("kv_eta_energy"), dash: [5, 3], color: color(4) },
    ],
  });
  lineChart(figure("consistency", "Consistency: theory / simulated (paper Figs. 3.7, 3.9)"), {
    x, xLabel: "dp_nratio β_n [-]", yLabel: "theory / simulated [-]",
    series: [
      { label: "Eq. 2.13 / simulated (peak)", values: col("consistency_2_13"), color: color(2) },
      { label: "Eq. 3.6 / simulated (peak)", values: col("consistency_3_6"), color: color(3) },
      { label: "Kelvin-Voigt / simulated (energy)", values: col("kv_consistency"), dash: [5, 3], color: color(4) },
    ],
  });
}

function calibrateFigures(r) {
  const h = r.history || [];
  const x = h.map((_, k) => k + 1);
  lineChart(figure("iterations", "Calibration: simulated η per run, converging on the target",
    `status ${r.status}${r.beta_n !== null && r.beta_n !== undefined ? `, β_n = ${fmt(r.beta_n)}` : ""}`), {
    x, xLabel: "wave run", yLabel: "η [-]", y2Label: "dp_nratio β_n [-]",
    series: [
      { label: "simulated η", values: h.map((s) => s.eta), points: true },
      { label: "target (model spacing)", values: h.map(() => r.eta_target_model), dash: [6, 3], color: "#444" },
      { label: "dp_nratio tried", values: h.map((s) => s.dp_nratio), scale: "y2", color: color(3) },
    ],
  });
}

function customFigures(r) {
  const h = r.history || {};
  if (!h.time_s) return;
  const keys = Object.keys(h).filter((k) => k.startsWith("energy."));
  if (keys.length)
    lineChart(figure("energy", "Energy ledger"), {
      x: h.time_s, xLabel: "time [s]", yLabel: "energy [J]", series: keys.map((k) => ({ label: k.slice(7), values: h[k] })),
    });
}

function drawResult(process, r) {
  clearFigures();
  if (process === "wave") waveFigures(r);
  else if (process === "sweep") sweepFigures(r);
  else if (process === "calibrate") calibrateFigures(r);
  else if (process === "genesis") snapshotFigure(r, { caption: "Specimen: disks and their bonds", colorBy: "radius_m", intact: true });
  else if (process === "custom") customFigures(r);
  else {
    if (!testsFigure(r) && !forceFigure(r)) curveFigures(r);
    snapshotFigure(r, { caption: "Specimen with cracks", colorBy: "contact_force_n", intact: false });
  }
}

// ---- page frame ---------------------------------------------------------------------------------

function summary(job, r) {
  const dl = el("dl");
  const add = (k, v) => dl.append(el("dt", { text: k }), el("dd", { text: v }));
  add("process", job.processID);
  add("status", `${job.status}${isFinal(job.status) ? "" : ` (${job.progress} %)`}${job.message ? ` — ${job.message}` : ""}`);
  add("duration", duration(job));
  if (job["dem:parent"]) {
    const a = el("a", { href: pageHref(`/jobs/${job["dem:parent"]}/view`), text: job["dem:parent"] });
    dl.append(el("dt", { text: "parent" }), el("dd", {}, a));
  }
  if (r)
    for (const [k, v] of Object.entries(r))
      if (k !== "scene" && (v === null || typeof v !== "object")) add(k, fmt(v));
  document.getElementById("summary").replaceChildren(dl);
}

async function downloads(job, r) {
  const box = document.getElementById("downloads");
  box.replaceChildren();
  if (!r || job.status !== "successful") return;
  const base = `/jobs/${jobId}`;
  const button = (text, path, file, accept) => box.append(el("button", {
    text, onclick: () => download(path, file, accept).catch((e) => showError(e.message)),
  }));
  button("result JSON", `${base}/results`, `${jobId}.json`, "application/json");
  let parts = [];
  try { parts = (await api(`${base}/results/parts`)).parts; } catch (e) { parts = []; }
  for (const p of parts) button(`${p}.csv`, `${base}/results?f=csv&part=${encodeURIComponent(p)}`, `${jobId}-${p}.csv`, "text/csv");
  const snaps = r.snapshots || [];
  for (const s of snaps)
    button(`${s.label}.vtp`, `${base}/particles.vtp?snapshot=${encodeURIComponent(s.label)}`, `${s.label}.vtp`, "application/xml");
  if (snaps.length > 1) button("particles.pvd", `${base}/particles.pvd`, "particles.pvd", "application/xml");
}

async function load() {
  const job = await api(`/jobs/${jobId}`);
  document.getElementById("title").textContent = `${job.processID} ${jobId}`;
  document.title = `demcal ${job.processID} ${jobId.slice(0, 8)}`;
  let r = null;
  if (job.status === "successful") r = await api(`/jobs/${jobId}/results`);
  else if (!isFinal(job.status) && job["dem:children"]) {
    try { r = await api(`/jobs/${jobId}/results?partial=true`); } catch (e) { r = null; }
  }
  summary(job, r);
  await downloads(job, r);
  if (r) drawResult(job.processID, r);
  else if (job.status === "failed") figure("failed", "The job failed", job.message);
  else clearFigures();
  document.body.dataset.status = job.status;
  document.body.dataset.ready = "1";
  if (!isFinal(job.status)) setTimeout(() => load().catch((e) => showError(e.message)), 3000);
}

token();
document.getElementById("home").setAttribute("href", pageHref("/"));
load().catch((e) => {
  showError(`Cannot load job ${jobId}: ${e.message}`);
  document.body.dataset.ready = "1";
});
