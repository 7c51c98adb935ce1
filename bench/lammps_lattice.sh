#!/usr/bin/env bash
# Optional (never part of make test): scene (a) of bench_engine run in LAMMPS on one core, and the
# ratio of demcal's 1-thread figure to LAMMPS's. The same hex lattice of equal disks (2 mm pitch,
# 2500 kg/m^3, t = 1 m), every touching pair bonded (bond_style harmonic, the bond's normal
# stiffness), the linear contact acting in parallel (pair gran/hooke/history, friction 0.5,
# normal damping at beta = 0.05), a velocity given to the left column, fixed timestep.
# Best of `repeats` runs, as bench_engine (the VM's speed drifts by up to a third within minutes).
# Usage: bench/lammps_lattice.sh [disks (default 100000)] [steps (default 2000)] [engine.txt]
#                                [repeats (default 3)]
set -euo pipefail
command -v lmp >/dev/null || { echo "lmp not installed (Debian package lammps): skipped"; exit 0; }
n=${1:-100000}
steps=${2:-2000}
engine_txt=${3:-$(dirname "$0")/results/engine.txt}
repeats=${4:-3}
side=$(awk -v n="$n" 'BEGIN { s = int(sqrt(n)); if (s * s < n) s++; print s }')
rows=$(( (n + side - 1) / side ))
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
# k_n = E* t = 55e9 N/m (demcal's k_n = A E*/L with A = 2R t, L = 2R); the bond's kbar_n Abar is
# the same; harmonic E = K (r - r0)^2 gives K = k/2. gamma_n = 2 beta sqrt(k/m_eff) [1/s].
cat > "$work/in.lattice" <<LMP
units si
dimension 2
boundary f f p
atom_style hybrid sphere bond
atom_modify map array
comm_modify vel yes
lattice custom 2e-3 a1 1 0 0 a2 0 1.7320508075688772 0 a3 0 0 1 basis 0 0 0 basis 0.5 0.5 0
region box block -1 $(( side + 1 )) -1 $(( rows / 2 + 1 )) -0.5 0.5
create_box 1 box bond/types 1 extra/bond/per/atom 6 extra/special/per/atom 12
region fill block 0 $side 0 $(( rows / 2 )) -0.5 0.5
create_atoms 1 region fill
set type 1 diameter 2e-3
set type 1 density/disc 2500
pair_style gran/hooke/history 5.5e10 5.5e10 3.7e5 0 0.5 1
pair_coeff * *
bond_style harmonic
bond_coeff 1 2.75e10 2e-3
special_bonds lj/coul 0 1 1
neighbor 2e-4 bin
neigh_modify delay 0
create_bonds many all all 1 1.99e-3 2.01e-3
# the linear contact acts in parallel with the bond: bonded pairs keep their pair force
special_bonds lj/coul 1 1 1
region left block INF 0.4 INF INF INF INF
group left region left
velocity left set 0.05 0 0
fix nve all nve/sphere disc
fix 2d all enforce2d
timestep 5e-8
thermo $steps
run $steps
LMP
secs=""
all=""
for _ in $(seq "$repeats"); do
  (cd "$work" && OMP_NUM_THREADS=1 lmp -in in.lattice -log none -screen "$work/out.txt" >/dev/null)
  atoms=$(grep -m1 -oE 'Created [0-9]+ atoms' "$work/out.txt" | grep -oE '[0-9]+')
  t=$(grep -m1 'Loop time of' "$work/out.txt" | awk '{print $4}')
  all="$all $t"
  if [ -z "$secs" ] || awk -v a="$t" -v b="$secs" 'BEGIN { exit !(a < b) }'; then secs=$t; fi
done
lps=$(awk -v a="$atoms" -v s="$steps" -v t="$secs" 'BEGIN { printf "%.3e", a * s / t }')
echo "lammps scene (a): $atoms disks, $steps steps, best of $repeats runs ($all s) $secs s on 1 core: $lps particle-steps/s"
demcal=$(grep -oE "\"scene\":\"bonded_lattice\",\"disks\":$n,\"threads\":1,\"busy_core\":false,[^}]*" "$engine_txt" 2>/dev/null \
  | grep -oE '"particle_steps_per_s":[0-9.e+-]+' | cut -d: -f2 || true)
if [ -n "$demcal" ]; then
  awk -v d="$demcal" -v l="$lps" 'BEGIN { printf "demcal (bench_engine, 1 thread) %.3e p-steps/s: %.2f x LAMMPS\n", d, d / l }'
  echo "{\"bench\":\"lammps_lattice\",\"disks\":$atoms,\"steps\":$steps,\"lammps_particle_steps_per_s\":$lps,\"demcal_particle_steps_per_s\":$demcal}"
fi
