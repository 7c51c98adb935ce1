#!/usr/bin/python3
"""The web view and the exports end to end, on a live demcal-server with a token.

Runs the smallest real jobs (fast fidelity, shrunk models: a 10 x 25 mm UCS, a 2 m wave strip,
a sweep of dp_nratio 0 and 0.3, a two-run calibration, a 10 x 20 mm genesis, a 10 x 25 mm biaxial
at 1 and 10 MPa, the fast Brazilian disk, and a three-point sweep the browser watches while it
runs) and then checks
  - CSV: every part of each result (from the API with ?f=csv and Accept: text/csv, gzip and not,
    and from `demcal result ID --csv --part P`) parses with Python's csv module and its columns
    and row counts match the result JSON;
  - VTK: `demcal export ID --vtk DIR` and GET /jobs/{id}/particles.vtp read back with VTK
    (Debian's python3-vtk9): points = disks, lines = bonds, the arrays present; the .pvd lists
    the files;
  - 401 without the token on the pages, the jobs table and the exports;
  - the browser test (tests/web/browser_test.mjs: headless chromium via playwright-core).
Figures printed: result sizes with and without gzip, page load times.

Usage: web_live.py <source dir> <build dir>
"""
import csv
import gzip
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
import xml.etree.ElementTree as ET

import vtk  # python3-vtk9

SRC, BUILD = sys.argv[1], sys.argv[2]
TOKEN = "web-test-token"
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def http(path, token=TOKEN, accept="application/json", gz=False):
    req = urllib.request.Request(BASE + path)
    if token:
        req.add_header("Authorization", f"Bearer {token}")
    req.add_header("Accept", accept)
    if gz:
        req.add_header("Accept-Encoding", "gzip")
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, dict(r.headers), r.read()
    except urllib.error.HTTPError as e:
        return e.code, dict(e.headers), e.read()


def cli(*args):
    cmd = [f"{BUILD}/client/demcal", "--server", BASE, "--token", TOKEN, *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300)


def rows_of(text):
    return list(csv.reader(io.StringIO(text)))


def expected_table(result, part):
    """Columns and row count the CSV of a part must have, read from the JSON directly."""
    if part == "summary":
        return [k for k, v in sorted(result.items()) if not isinstance(v, (dict, list))], 1
    for k, s in enumerate(result.get("snapshots", [])):
        if part == f"particles_{s['label']}":
            return None, s["disks"]
        if part == f"bonds_{s['label']}":
            return ["i", "j", "state"], len(s["bonds"]["i"])
    m = re.fullmatch(r"([a-z_]+)_(\d+)_([a-z_]+)", part)
    if m and isinstance(result.get(m.group(1)), list):  # a column object inside an entry (a biaxial test's curve)
        v = result[m.group(1)][int(m.group(2)) - 1][m.group(3)]
        return sorted(v), len(next(iter(v.values())))
    if part == "pairs":
        return None, len(result["eta_peak_pairs"])
    if part.endswith("_summary"):
        return None, len(result[part[:-8]])
    v = result[part]
    if isinstance(v, dict):  # columns object
        return sorted(v), len(next(iter(v.values())))
    if part == "gauges":
        cols = ["time_s"] + [f"{g['name']}.{k}" for g in v for k in sorted(g) if isinstance(g[k], list)]
        return cols, len(result["history_time_s"])
    return None, len(v)  # rows of objects


def check_csv(job_id, process, result):
    status, headers, body = http(f"/jobs/{job_id}/results/parts")
    check(status == 200, f"{process}: CSV parts listed")
    parts = json.loads(body)["parts"]
    for part in parts:
        status, headers, body = http(f"/jobs/{job_id}/results?f=csv&part={part}", accept="*/*", gz=True)
        if headers.get("Content-Encoding") == "gzip":
            body = gzip.decompress(body)
        check(status == 200 and headers.get("Content-Type", "").startswith("text/csv"), f"{process}/{part}: text/csv")
        rows = rows_of(body.decode())
        cols, n = expected_table(result, part)
        check(len(rows) - 1 == n, f"{process}/{part}: {len(rows) - 1} rows (JSON: {n})")
        if cols is not None:
            check(rows[0] == cols, f"{process}/{part}: columns match the JSON")
        check(all(len(r) == len(rows[0]) for r in rows), f"{process}/{part}: every row has {len(rows[0])} fields")
    # The same default part by Accept: text/csv, and from the CLI.
    status, headers, body = http(f"/jobs/{job_id}/results", accept="text/csv")
    check(status == 200 and rows_of(body.decode())[0] == rows_of(cli("result", job_id, "--csv").stdout)[0],
          f"{process}: Accept: text/csv gives the default part, as `demcal result --csv` does")
    last = parts[-2] if len(parts) > 1 else parts[0]
    r = cli("result", job_id, "--csv", "--part", last)
    check(r.returncode == 0 and len(rows_of(r.stdout)) - 1 == expected_table(result, last)[1],
          f"{process}: `demcal result --csv --part {last}`")
    r = cli("result", job_id, "--csv", "--part", "no_such_part")
    check(r.returncode == 2 and "parts:" in r.stderr, f"{process}: an unknown part is exit 2 naming the parts")


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def check_vtk(job_id, process, result, workdir):
    snaps = result["snapshots"]
    out = os.path.join(workdir, f"vtk-{process}")
    r = cli("export", job_id, "--vtk", out)
    check(r.returncode == 0, f"{process}: demcal export --vtk ({r.stderr.strip()})")
    pvd = ET.parse(os.path.join(out, "particles.pvd")).getroot()
    files = [d.get("file") for d in pvd.iter("DataSet")]
    check(len(files) == len(snaps), f"{process}: the .pvd lists {len(files)} files for {len(snaps)} snapshots")
    for s, f in zip(snaps, files):
        p = read_vtp(os.path.join(out, f))
        check(p.GetNumberOfPoints() == s["disks"], f"{process}/{f}: {p.GetNumberOfPoints()} points = {s['disks']} disks")
        check(p.GetNumberOfLines() == len(s["bonds"]["i"]),
              f"{process}/{f}: {p.GetNumberOfLines()} lines = {len(s['bonds']['i'])} bonds")
        names = {p.GetPointData().GetArrayName(i) for i in range(p.GetPointData().GetNumberOfArrays())}
        check({"radius", "velocity", "displacement", "contact_force"} <= names, f"{process}/{f}: point arrays {sorted(names)}")
        cells = p.GetCellData().GetArray("bond_state")
        broken = sum(1 for k in range(s["disks"], cells.GetNumberOfTuples()) if cells.GetValue(k) != 3)
        check(broken == sum(1 for x in s["bonds"]["state"] if x != 3), f"{process}/{f}: {broken} broken bonds")
        radius = p.GetPointData().GetArray("radius")
        check(abs(radius.GetValue(0) - s["radius_m"][0]) <= 1e-15 * s["radius_m"][0], f"{process}/{f}: radius exact")
    # The API's own .vtp (gzip on the wire) is the same document.
    status, headers, body = http(f"/jobs/{job_id}/particles.vtp?snapshot={snaps[0]['label']}", gz=True)
    if headers.get("Content-Encoding") == "gzip":
        body = gzip.decompress(body)
    with open(os.path.join(out, files[0]), "rb") as f:
        check(status == 200 and body == f.read(), f"{process}: GET particles.vtp = the exported file")


def modes(snap):
    st = snap["bonds"]["state"]
    return {"tension": st.count(1), "shear": st.count(2)}


def check_snapshots(results):
    """The scenes' hooks: what each result's snapshots must hold."""
    g = results["genesis"]
    s = g["snapshots"]
    check(len(s) == 1 and s[0]["label"] == "specimen", "genesis: one snapshot, the specimen")
    check(s[0]["disks"] == g["specimen"]["particles"] and len(s[0]["bonds"]["i"]) == g["specimen"]["bonds"],
          f"genesis: {s[0]['disks']} disks and {len(s[0]['bonds']['i'])} bonds = the specimen's statistics")
    u = results["ucs"]
    labels = [x["label"] for x in u["snapshots"]]
    check(labels == ["peak", "end"], f"ucs: snapshots {labels}")
    peak, end = u["snapshots"]
    check(modes(peak) == u["cracks_at_peak"], f"ucs: peak snapshot's broken bonds {modes(peak)} = cracks_at_peak")
    check(modes(end) == u["cracks"], f"ucs: end snapshot's broken bonds {modes(end)} = cracks")
    check(abs(end["time_s"] - u["time_s"]) <= 1e-12 and peak["time_s"] < end["time_s"], "ucs: peak before the end")
    check(max(abs(d) for d in end["dy_m"]) > 0, "ucs: the end snapshot shows the platens' displacement")
    for process in ["biaxial", "brazilian"]:
        r = results[process]
        labels = [x["label"] for x in r["snapshots"]]
        if process == "biaxial":
            n = len(r["tests"])
            want = [f"{p}_{k + 1}" for k in range(n) for p in ("peak", "end")]
            ends = [(r["snapshots"][2 * k + 1], r["tests"][k]["cracks"]) for k in range(n)]
        else:
            want = ["peak", "end"]
            ends = [(r["snapshots"][1], r["cracks"])]
        check(labels == want, f"{process}: snapshots {labels}")
        check(all(modes(s) == c for s, c in ends), f"{process}: each end snapshot's broken bonds = its cracks")
        check(all(max(abs(d) for d in s["dy_m"]) > 0 for s, _ in ends), f"{process}: the end snapshots show the loading")
    w = results["wave"]
    times = [x["time_s"] for x in w["snapshots"]]
    want = [0.002, 0.004]
    dt = w["timestep_s"]
    check(len(times) == 2 and all(t0 <= t < t0 + 1.5 * dt for t, t0 in zip(times, want)),
          f"wave: snapshots at {times} s (asked {want}, within a step of {dt:.3g} s)")
    check(all(x["disks"] == w["particles"] for x in w["snapshots"]), "wave: every snapshot holds every disk")
    check(len(w["history_time_s"]) == len(w["gauges"][0]["v_long_m_s"]) and w["history_time_s"][0] == 0.0,
          "wave: history_time_s is the gauges' time axis")


def submit(process, *sets):
    args = ["submit", process]
    for s in sets:
        args += ["--set", s]
    r = cli(*args)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


def main():
    global BASE
    workdir = tempfile.mkdtemp(prefix="demcal-web-")
    port_file = os.path.join(workdir, "port")
    server = subprocess.Popen([f"{BUILD}/server/demcal-server", "--port", "0", "--port-file", port_file,
                               "--db", os.path.join(workdir, "db.sqlite"), "--workers", "2", "--token", TOKEN,
                               "--log-level", "warn"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(200):
            if os.path.exists(port_file) and open(port_file).read().strip():
                break
            time.sleep(0.05)
        BASE = f"http://127.0.0.1:{open(port_file).read().strip()}"
        strip = ["fidelity=fast", "length=2.0", "width=0.4"]
        jobs = {
            "ucs": submit("ucs", "fidelity=fast", "width=0.01", "height=0.025"),
            "wave": submit("wave", *strip, "snapshot_times=[0.002,0.004]"),
            "sweep": submit("sweep", *strip, "dp_nratio_values=[0.3]"),
            "calibrate": submit("calibrate", *strip, "eta_target=0.01", "max_runs=2"),
            "genesis": submit("genesis", "fidelity=fast", "width=0.01", "height=0.02"),
            "biaxial": submit("biaxial", "fidelity=fast", "width=0.01", "height=0.025", "confining_pa=[1e6,1e7]"),
            "brazilian": submit("brazilian", "fidelity=fast"),
        }
        t0 = time.time()
        for process, job_id in jobs.items():
            r = cli("wait", job_id, "--timeout", "240")
            # A calibration that ends without an answer (max_runs=2: `exhausted` or `unreachable`)
            # is a successful job whose `demcal wait` exits 4 (the CLI's documented code).
            ok_codes = (0, 4) if process == "calibrate" else (0,)
            check(r.returncode in ok_codes, f"{process} job {job_id} successful ({r.stderr.strip()[-200:]})")
        print(f"     jobs ran in {time.time() - t0:.1f} s", flush=True)

        # The token protects the view and the exports like the API.
        for path, accept in [("/", "text/html"), (f"/jobs/{jobs['ucs']}/view", "text/html"), ("/dem/job-table", "*/*"),
                             (f"/jobs/{jobs['ucs']}/results?f=csv", "*/*"), (f"/jobs/{jobs['ucs']}/particles.vtp", "*/*")]:
            status, headers, body = http(path, token=None, accept=accept)
            check(status == 401, f"{path} without the token: {status}")
        status, headers, body = http(f"/jobs/{jobs['ucs']}/view?token={TOKEN}", token=None, accept="text/html")
        check(status == 200 and "script-src 'self'" in headers.get("Content-Security-Policy", ""),
              "a page with ?token= is served, with a strict CSP")
        status, headers, body = http(f"/jobs/{jobs['ucs']}/view?token=wrong", token=None, accept="text/html")
        check(status == 401 and b"<form" in body, "a wrong ?token= gets the login form")

        results = {p: json.loads(http(f"/jobs/{j}/results")[2]) for p, j in jobs.items()}
        check_snapshots(results)
        for process, job_id in jobs.items():
            check_csv(job_id, process, results[process])
        for process in ["ucs", "wave", "genesis", "brazilian"]:
            check_vtk(jobs[process], process, results[process], workdir)

        # Sizes on the wire with and without gzip.
        for process, job_id in jobs.items():
            for path in [f"/jobs/{job_id}/results", f"/jobs/{job_id}/results?f=csv"]:
                _, _, plain = http(path)
                _, headers, packed = http(path, gz=True)
                if len(plain) >= 1024:  # smaller bodies go out as they are
                    check(headers.get("Content-Encoding") == "gzip" and gzip.decompress(packed) == plain,
                          f"{path}: gzip round trip")
                else:
                    check(packed == plain, f"{path}: small, not compressed")
                print(f"     size {process} {path.split('/')[-1]}: {len(plain)} B, gzip {len(packed)} B "
                      f"({len(plain) / max(1, len(packed)):.1f}x)", flush=True)

        # The browser test.
        npm_dir = os.path.join(BUILD, "tests", "web", "npm")
        if not os.path.exists(os.path.join(npm_dir, "node_modules", "playwright-core", "package.json")):
            os.makedirs(npm_dir, exist_ok=True)
            for f in ["package.json", "package-lock.json"]:
                shutil.copy(os.path.join(SRC, "tests", "web", f), npm_dir)
            subprocess.run(["npm", "ci", "--prefix", npm_dir, "--no-audit", "--no-fund", "--loglevel=error"],
                           check=True, stdout=subprocess.DEVNULL)
        order = ["ucs", "wave", "sweep", "calibrate", "genesis", "biaxial", "brazilian"]
        # Long enough (about 10-20 s on 2 idle cores: 0.3 s of simulated time per run) that the page,
        # which redraws every 3 s, must catch it running; the short runs above end in about 1 s.
        live = {"fidelity": "fast", "length": 2.0, "width": 0.4, "duration": 0.3,
                "dp_nratio_values": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}
        env = dict(os.environ, NODE_PATH=os.path.join(npm_dir, "node_modules"))
        shutil.copy(os.path.join(SRC, "tests", "web", "browser_test.mjs"), npm_dir)  # resolves playwright-core there
        r = subprocess.run(["node", os.path.join(npm_dir, "browser_test.mjs"), "--url", BASE, "--token", TOKEN,
                            "--out", os.path.join(BUILD, "tests", "web", "screens"),
                            "--jobs", ",".join(f"{jobs[p]}={p}" for p in order), "--live", json.dumps(live)],
                           capture_output=True, text=True, timeout=300, env=env)
        print(r.stdout, r.stderr, flush=True)
        check(r.returncode == 0, "browser test")
    finally:
        server.terminate()
        server.wait(timeout=30)
        shutil.rmtree(workdir, ignore_errors=True)
    print(f"{len(failures)} failure(s)" if failures else "all web checks passed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
