#!/usr/bin/env bash
# deploy/demo.sh <build_dir>: the paper's workflow end to end, through the CLI, against a
# demcal-server started here on a free loopback port with its database under ./var/:
#   genesis (a bonded specimen) -> ucs (UCS, E, nu) -> sweep over dp_nratio (the eta(beta_n)
#   table) -> calibrate dp_nratio to a target eta.
# Everything runs at fast fidelity (minutes on 2 cores). The server is stopped on exit.
set -euo pipefail

build=${1:?usage: deploy/demo.sh <build_dir>}
build=$(cd "$build" && pwd)
server_bin="$build/server/demcal-server"
cli="$build/client/demcal"
for b in "$server_bin" "$cli" "$build/runner/demcal-run"; do
  [ -x "$b" ] || { echo "demo: $b not built (run: make build)" >&2; exit 2; }
done

mkdir -p var
rm -f var/demo.port
"$server_bin" --port 0 --port-file var/demo.port --db var/demo.db \
  --runner "$build/runner/demcal-run" >var/demo-server.log 2>&1 &
server_pid=$!
cleanup() {
  kill "$server_pid" 2>/dev/null || true
  wait "$server_pid" 2>/dev/null || true
}
trap cleanup EXIT

for _ in $(seq 1 100); do
  [ -s var/demo.port ] && break
  kill -0 "$server_pid" 2>/dev/null || { echo "demo: the server did not start; see var/demo-server.log" >&2; exit 1; }
  sleep 0.1
done
port=$(cat var/demo.port)
export DEMCAL_SERVER="http://127.0.0.1:$port"
until curl -fsS "$DEMCAL_SERVER/healthz" >/dev/null 2>&1; do sleep 0.1; done
echo "demo: demcal-server on $DEMCAL_SERVER (log: var/demo-server.log, db: var/demo.db)"
echo "demo: the web view — open $DEMCAL_SERVER/ in a browser to watch the jobs and their figures"

# Submits a job, follows it (progress on stderr), and prints its id on stdout.
run() {
  local id
  id=$("$cli" submit "$@")
  "$cli" wait "$id" >&2
  echo "$id"
}

echo
echo "== 1. genesis: a bonded specimen (fast: 20 mm x 50 mm; the paper's is 50 mm x 125 mm)"
genesis=$(run genesis --set fidelity=fast)
"$cli" result "$genesis" --get specimen

echo
echo "== 2. ucs: uniaxial compression (the paper's Table 3.2: 68.6 MPa, 67.8 GPa, 0.25)"
ucs=$(run ucs --set fidelity=fast)
for key in ucs_pa youngs_pa poisson peak_strain; do
  printf '%-12s %s\n' "$key" "$("$cli" result "$ucs" --get "$key")"
done

echo
echo "== 2b. exports: the UCS curve as CSV, its specimen at the peak and the end for ParaView"
"$cli" result "$ucs" --csv --part curve >var/demo-ucs-curve.csv
echo "var/demo-ucs-curve.csv ($(wc -l <var/demo-ucs-curve.csv) lines)"
"$cli" export "$ucs" --vtk var/demo-vtk/ucs

echo
echo "== 2c. wave: gauge histories L1..L7, S1..S6 (the paper's Figs. 3.4-3.5), snapshots for ParaView"
wave=$(run wave --set fidelity=fast --set 'snapshot_times=[0.002,0.004,0.006,0.008]')
for key in cp_m_s eta_peak_mean eta_energy_mean; do
  printf '%-16s %s\n' "$key" "$("$cli" result "$wave" --get "$key")"
done
"$cli" export "$wave" --vtk var/demo-vtk/wave
echo "web view: $DEMCAL_SERVER/jobs/$wave/view"

echo
echo "== 3. sweep: eta(beta_n) on the fast strip (8 m x 0.6 m, periodic sides; beta_s = 0.5)"
# Seed 5: over seeds the fast strip's eta at small beta_n scatters around 0 (README "eta over
# seeds": -0.01 +- 0.15 % peak on genesis version 4); at seeds 1-4 it is negative at every
# beta_n (seed 3 was the positive one on version 3), and a calibration target must be > 0.
# Step 4 fails the demo (exit 1) if a seed gives no positive target or does not converge.
seed=5
# (`demcal wait` prints the sweep's table when the job ends.)
sweep=$(run sweep --set fidelity=fast --set seed=$seed --set dp_sratio=0.5 --set 'dp_nratio_values=[0.2,0.4,0.6,0.8,1.0]')

echo
echo "== 4. calibrate: dp_nratio for a target eta (a 'field' value between two sweep rows)"
target=$("$cli" --json result "$sweep" --get rows | python3 -c '
import json, sys
rows = json.load(sys.stdin)
print((rows[2]["eta_peak"] + rows[3]["eta_peak"]) / 2)')
if python3 -c "import sys; sys.exit(0 if float('$target') > 0 else 1)"; then
  cal=$(run calibrate --set fidelity=fast --set seed=$seed --set dp_sratio=0.5 --set "eta_target=$target")
  for key in status beta_n best_beta_n eta_target eta_achieved eta0 first_guess_paper_eq_3_6 first_guess_kelvin_voigt iterations; do
    printf '%-26s %s\n' "$key" "$("$cli" result "$cal" --get "$key")"
  done
  status=$("$cli" result "$cal" --get status)
  # The calibration is what the demo is for: a run that did not converge fails it.
  if [ "$status" != "converged" ]; then
    echo "demo: step 4's calibration ended '$status', not 'converged' (job $cal)" >&2
    exit 1
  fi
else
  echo "demo: eta between those rows is $target <= 0 at seed $seed (incident and reflected waves superpose" >&2
  echo "      at a wavelength of eight model lengths; README 'eta over seeds'): no target to calibrate to;" >&2
  echo "      pick another seed in deploy/demo.sh" >&2
  exit 1
fi

echo
echo "== 5. calibrate to the paper's 6 % (its Fig. 3.6 range): reachable?"
paper=$(run calibrate --set fidelity=fast --set seed=$seed --set dp_sratio=0.5 --set eta_target=0.06)
for key in status reason beta_n eta_achieved iterations; do
  printf '%-13s %s\n' "$key" "$("$cli" result "$paper" --get "$key")"
done

echo
echo "demo: done (jobs: $("$cli" jobs --limit 1000 | wc -l) in var/demo.db)"
if [ -t 0 ]; then
  echo "demo: every figure is in the web view at $DEMCAL_SERVER/ — press Enter to stop the server"
  read -r _
fi
