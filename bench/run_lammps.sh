#!/usr/bin/env bash
# Time LAMMPS (gran/hooke/history) on an incline data file; print one JSON object.
#
#   bench/run_lammps.sh DATAFILE STEPS [NPROCS]
#
# Runs bench/lammps/in.incline: 200 warm-up steps, then STEPS timed steps, and
# reads LAMMPS's "Loop time of T on P procs for N steps with M atoms" line of
# the timed run. NPROCS > 1 runs under mpirun with the domain split along x
# (processors NPROCS 1 1): the default split of a thin incline is along z and
# leaves the ranks unbalanced. Environment: LMP (binary, default lmp),
# MPIRUN (default mpirun), LAMMPS_VARS (extra "-var NAME VALUE" arguments).
set -euo pipefail

die() { echo "run_lammps.sh: $*" >&2; exit 1; }

[[ $# -ge 2 && $# -le 3 ]] || die "usage: bench/run_lammps.sh DATAFILE STEPS [NPROCS]"
data=$1 steps=$2 nprocs=${3:-1}
[[ -r "$data" ]] || die "cannot read data file '$data'"
[[ "$steps" =~ ^[1-9][0-9]*$ ]] || die "STEPS must be a positive integer, got '$steps'"
[[ "$nprocs" =~ ^[1-9][0-9]*$ ]] || die "NPROCS must be a positive integer, got '$nprocs'"

lmp=${LMP:-lmp}
command -v "$lmp" >/dev/null 2>&1 ||
  die "LAMMPS binary '$lmp' not found; install it with: scripts/install-deps.sh --with-peers (Debian package lammps)"

input="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lammps/in.incline"
log=$(mktemp "${TMPDIR:-/tmp}/granseg-lammps.XXXXXX")
trap 'rm -f "$log"' EXIT

# shellcheck disable=SC2206  # LAMMPS_VARS is meant to split into words
cmd=("$lmp" -nocite -screen none -log "$log" -in "$input"
     -var data "$data" -var steps "$steps" ${LAMMPS_VARS:-})
if [[ $nprocs -gt 1 ]]; then
  mpirun=${MPIRUN:-mpirun}
  command -v "$mpirun" >/dev/null 2>&1 ||
    die "NPROCS=$nprocs needs '$mpirun' (Debian package openmpi-bin); run with NPROCS=1 for serial"
  mpi=("$mpirun" -np "$nprocs")
  [[ $(id -u) -eq 0 ]] && mpi+=(--allow-run-as-root)
  cmd=("${mpi[@]}" "${cmd[@]}" -var px "$nprocs" -var py 1 -var pz 1)
fi

# GNU time reports the peak resident memory of the largest process (KiB).
rss_file=$(mktemp "${TMPDIR:-/tmp}/granseg-lammps-rss.XXXXXX")
trap 'rm -f "$log" "$rss_file"' EXIT
if [[ -x /usr/bin/time ]]; then cmd=(/usr/bin/time -f %M -o "$rss_file" "${cmd[@]}"); fi
if ! "${cmd[@]}" </dev/null >/dev/null 2>&1; then
  echo "run_lammps.sh: LAMMPS failed: ${cmd[*]}" >&2
  tail -n 20 "$log" >&2
  exit 1
fi

# Last "Loop time" line = the timed run (the first one is the warm-up).
read -r loop procs nsteps atoms < <(awk '/^Loop time of/ {t=$4; p=$6; n=$9; m=$12}
  END {print t, p, n, m}' "$log")
[[ -n "${atoms:-}" && "$nsteps" == "$steps" ]] || {
  tail -n 20 "$log" >&2; die "no 'Loop time' line for the $steps-step run in the LAMMPS log"; }
version=$(sed -n '1s/^LAMMPS (\(.*\)).*/\1/p' "$log")
rss=$(tail -n 1 "$rss_file" 2>/dev/null | tr -dc 0-9)

awk -v m="$atoms" -v n="$nsteps" -v t="$loop" -v p="$procs" -v v="$version" -v d="$data" -v rss="${rss:-0}" '
  function js(s) { gsub(/\\/, "\\\\", s); gsub(/"/, "\\\"", s); return "\"" s "\"" }
  BEGIN {
    printf "{\"code\":\"lammps\",\"atoms\":%d,\"steps\":%d,\"loop_seconds\":%s,", m, n, t
    printf "\"particle_steps_per_second\":%.6g,\"procs\":%d,", m * n / t, p
    if (rss > 0) printf "\"peak_rss_kb\":%d,", rss
    printf "\"lammps_version\":%s,\"pair_style\":\"gran/hooke/history\",\"data_file\":%s}\n", js(v), js(d)
  }'
