#!/usr/bin/env bash
# examples/remote_sweep.sh: a dp_nratio sweep on a (possibly remote) demcal-server, from a script.
#
#   DEMCAL_SERVER=http://host:8080 [DEMCAL_TOKEN=...] examples/remote_sweep.sh [beta values...]
#
# 1. submit the sweep: `demcal submit` prints the job id and exits 0 (2 if the server refused the
#    inputs, 3 if it cannot be reached);
# 2. wait for it: `demcal wait` shows a progress bar on a terminal (plain lines in a log) and exits
#    0 when the job succeeded, 1 when it failed or was dismissed;
# 3. print the eta(beta_n) table with the CLI's own formatting (`result --get rows --table`); no jq.
# While it runs, `demcal result <id> --partial --get rows --table` shows the rows done so far and
# `demcal jobs --parent <id>` lists its child runs.
set -euo pipefail

cli=${DEMCAL_CLI:-demcal}
if [ $# -gt 0 ]; then
  values="[$(IFS=,; echo "$*")]"
else
  values="[0.05,0.1,0.2,0.4,0.7]"
fi

id=$("$cli" submit sweep --set fidelity=fast --set "dp_nratio_values=$values")
echo "sweep $id submitted on ${DEMCAL_SERVER:-http://127.0.0.1:8080} (dp_nratio = $values)" >&2

if ! "$cli" wait "$id" >&2; then
  echo "sweep $id did not succeed:" >&2
  "$cli" status "$id" >&2
  exit 1
fi

"$cli" result "$id" --get rows --table
