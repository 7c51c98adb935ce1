// Browser test of the web view: headless Debian chromium (driven by playwright-core) loads the
// jobs page and each job's page from a live demcal-server, and checks that every figure drew the
// series and points the job's own result holds (read from the figures' data attributes, the
// expectations computed here from the API's JSON), that no console error, page error, failed
// or refused request happened, and that the pages need the token. Screenshots go to --out.
//
// With --live INPUTS (a sweep's inputs as JSON), that sweep is submitted once the browser is up and
// its page watched while it runs: the eta(beta_n) figure must redraw with more points as runs
// finish, without a reload.
//
// Usage: node browser_test.mjs --url http://127.0.0.1:PORT --token T --out DIR --jobs ID=process,...
//        [--live '{"fidelity": "fast", ...}']
import { chromium } from "playwright-core";
import fs from "node:fs";
import path from "node:path";

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, k, all) => {
  if (a.startsWith("--")) acc.push([a.slice(2), all[k + 1]]);
  return acc;
}, []));
const base = args.url, token = args.token, out = args.out;
const jobs = args.jobs.split(",").map((s) => s.split("="));
fs.mkdirSync(out, { recursive: true });

let failures = 0;
function check(cond, what) {
  if (!cond) { failures += 1; console.log(`FAIL ${what}`); } else console.log(`ok   ${what}`);
}

async function apiJson(p) {
  const res = await fetch(base + p, { headers: { Authorization: `Bearer ${token}` } });
  if (!res.ok) throw new Error(`${p}: ${res.status}`);
  return res.json();
}

const finite = (a) => (a || []).filter((v) => v !== null && Number.isFinite(v)).length;
function fig(series, points, extra = {}) { return { series, points, ...extra }; }
function seriesOf(cols) {
  const counts = cols.map(finite);
  return fig(counts.filter((n) => n > 0).length, counts.reduce((a, b) => a + b, 0));
}

// What each figure of a job's page must show, from its result.
function expected(processId, r) {
  const e = {};
  const snap = (r.snapshots || []).at(-1);
  if (processId === "ucs") {
    const c = r.curve;
    e["stress-strain"] = fig(2, c.axial_strain.length + 1);
    e.lateral = seriesOf([c.lateral_strain, c.lateral_strain_gauges, c.lateral_strain_circle, c.cracks]);
    e.specimen = { disks: snap.disks, bonds: 0, cracks: snap.bonds.state.filter((s) => s !== 3).length };
  } else if (processId === "biaxial") {
    // uPlot.join puts every test's curve on the union of their strains: a test's drawn points are
    // its distinct strains; one peak marker per test.
    const tests = r.tests.filter((t) => t.curve);
    const distinct = (t) => new Set(t.curve.axial_strain).size;
    const n = tests.reduce((a, t) => a + distinct(t), 0);
    e.tests = fig(2 * tests.length, n + tests.length);
    e.cracks = fig(tests.length, n);
    e.specimen = { disks: snap.disks, bonds: 0, cracks: snap.bonds.state.filter((s) => s !== 3).length };
  } else if (processId === "brazilian") {
    const c = r.curve;
    e.force = fig(3, 2 * c.axial_strain.length + 1);
    e.specimen = { disks: snap.disks, bonds: 0, cracks: snap.bonds.state.filter((s) => s !== 3).length };
  } else if (processId === "wave") {
    const L = r.gauges.filter((g) => g.name.startsWith("L")), S = r.gauges.filter((g) => g.name.startsWith("S"));
    e["gauges-L"] = { ...seriesOf(L.map((g) => g.v_long_m_s)), markers: L.filter((g) => g.arrival_s !== null).length };
    if (S.length) e["gauges-S"] = seriesOf(S.map((g) => g.v_long_m_s));
    e["eta-pairs"] = seriesOf([r.eta_peak_pairs, r.eta_energy_pairs, r.theory.kv_eta_energy_pairs]);
    if (snap) e.specimen = { disks: snap.disks, bonds: 0, cracks: snap.bonds.state.filter((s) => s !== 3).length };
  } else if (processId === "sweep") {
    const col = (k) => r.rows.map((w) => w[k]);
    e["eta-beta"] = seriesOf(["eta_peak", "eta_energy", "paper_eq_2_13", "paper_eq_3_6", "kv_eta_energy"].map(col));
    e.consistency = seriesOf(["consistency_2_13", "consistency_3_6", "kv_consistency"].map(col));
  } else if (processId === "calibrate") {
    e.iterations = seriesOf([r.history.map((s) => s.eta), r.history.map(() => r.eta_target_model),
      r.history.map((s) => s.dp_nratio)]);
  } else if (processId === "genesis") {
    e.specimen = { disks: snap.disks, bonds: snap.bonds.state.filter((s) => s === 3).length, cracks: 0 };
  }
  return e;
}

// A fresh profile each run (playwright passes it as --user-data-dir).
const context = await chromium.launchPersistentContext(fs.mkdtempSync(path.join(out, "profile-")), {
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  viewport: { width: 1320, height: 900 },
  deviceScaleFactor: 1,
});

async function open(name, url) {
  const page = await context.newPage();
  const problems = [];
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console: ${m.text()}`); });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on("response", (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  page.on("request", (r) => { if (!r.url().startsWith(base) && !r.url().startsWith("blob:")) problems.push(`off-site request: ${r.url()}`); });
  const t0 = Date.now();
  await page.goto(`${base}${url}${url.includes("?") ? "&" : "?"}token=${encodeURIComponent(token)}`);
  await page.waitForSelector("body[data-ready='1']", { timeout: 30000 });
  await page.waitForFunction(() => [...document.querySelectorAll("figure.fig")].every((f) => f.dataset.drawn === "1"),
    null, { timeout: 30000 }).catch(() => problems.push("some figure never drew"));
  const ms = Date.now() - t0;
  check(!page.url().includes("token="), `${name}: the token left the address bar`);
  await page.screenshot({ path: path.join(out, `${name}.png`), fullPage: true });
  // A small view of the top of the page (the README's pictures come from these).
  await page.setViewportSize({ width: 1320, height: 740 });
  await page.evaluate(() => document.getElementById("figures")?.scrollIntoView());
  await page.screenshot({ path: path.join(out, `${name}-small.png`) });
  check(problems.length === 0, `${name}: no console error or failed request${problems.length ? ` (${problems.join("; ")})` : ""}`);
  console.log(`     ${name}: loaded and drawn in ${ms} ms`);
  return { page, ms };
}

// A running sweep's page redraws from its partial results (watched first: it is running now).
if (args.live) {
  const sub = await fetch(`${base}/processes/sweep/execution`, {
    method: "POST",
    headers: { Authorization: `Bearer ${token}`, "Content-Type": "application/json" },
    body: JSON.stringify({ inputs: JSON.parse(args.live) }),
  });
  const liveId = (await sub.json()).jobID;
  const { page } = await open("sweep-live", `/jobs/${liveId}/view`);
  const seen = [];
  const deadline = Date.now() + 120000;
  for (;;) {
    const s = await page.evaluate(() => ({
      status: document.body.dataset.status,
      points: Number(document.querySelector("figure[data-figure='eta-beta']")?.dataset.points || 0),
    }));
    if (seen.length === 0 || seen.at(-1).points !== s.points || seen.at(-1).status !== s.status) seen.push(s);
    if (s.status === "successful" || Date.now() > deadline) break;
    await page.waitForTimeout(300);
  }
  const final = await apiJson(`/jobs/${liveId}/results`);
  const want = expected("sweep", final)["eta-beta"].points;
  const running = seen.filter((s) => s.status !== "successful" && s.points > 0);
  check(running.length > 0 && running.every((s) => s.points < want),
    `live sweep: drew partial results while running (${JSON.stringify(seen)})`);
  check(seen.at(-1).status === "successful" && seen.at(-1).points === want,
    `live sweep: ended with all ${want} points without a reload`);
  await page.close();
}

// The pages need the token like the API.
for (const p of ["/", `/jobs/${jobs[0][0]}/view`]) {
  const res = await fetch(base + p, { headers: { Accept: "text/html" } });
  check(res.status === 401, `${p} without the token: 401 (got ${res.status})`);
}

// The jobs page: one row per job, children right under their parent.
const table = await apiJson("/dem/job-table");
{
  const { page } = await open("jobs", "/");
  const rows = await page.$$eval("#jobs tbody tr", (trs) => trs.map((t) => ({ id: t.dataset.job, child: t.className === "child" })));
  check(rows.length === table.jobs.length, `jobs page: ${rows.length} rows for ${table.jobs.length} jobs`);
  const parentOf = new Map(table.jobs.map((j) => [j.jobID, j["dem:parent"]]));
  let ok = true, current = null;
  for (const r of rows) {
    if (!r.child) current = r.id;
    else if (parentOf.get(r.id) !== current) ok = false;
  }
  check(ok, "jobs page: every child row sits under its parent");
  await page.close();
}

const times = {};
for (const [id, processId] of jobs) {
  const r = await apiJson(`/jobs/${id}/results`);
  const want = expected(processId, r);
  const { page, ms } = await open(processId, `/jobs/${id}/view`);
  times[processId] = ms;
  const got = await page.$$eval("figure.fig", (fs) => Object.fromEntries(fs.map((f) => [f.dataset.figure, { ...f.dataset }])));
  for (const [name, w] of Object.entries(want)) {
    const g = got[name];
    check(g !== undefined, `${processId}: figure ${name} present`);
    if (!g) continue;
    for (const [k, v] of Object.entries(w)) check(Number(g[k]) === v, `${processId}/${name}: ${k} = ${g[k]} (want ${v})`);
    if ("points" in w) check(Number(g.points) > 0, `${processId}/${name}: not empty`);
    if ("disks" in w) check(Number(g.disks) > 0, `${processId}/${name}: disks drawn`);
  }
  await page.close();
}
await context.close();
fs.writeFileSync(path.join(out, "timings.json"), JSON.stringify(times, null, 1));
console.log(failures ? `${failures} check(s) failed` : "all browser checks passed");
process.exit(failures ? 1 : 0);
