#!/usr/bin/env bash
# granseg vs LAMMPS on the thin 3D incline (20d x 20d x 18.7d, 23 degrees).
#
#   bench/run_all.sh            (make bench: builds and installs LAMMPS first)
#
# (a) build/app/granseg bench incline3d-thin writes the settled scene as a
#     LAMMPS data file and its own timing (results/bench/incline3d-thin-granseg.json);
# (b) LAMMPS runs the same data file for the same number of steps
#     (results/bench/incline3d-thin-lammps.json);
# (c) results/bench/incline3d-thin.json combines both with the ratio
#     granseg/lammps of particle-steps per second, the machine, revision, date.
# Environment: BUILD_DIR (build dir, default build), BENCH_OUT (default results/bench),
# LAMMPS_NPROCS (MPI ranks for LAMMPS, default 1), BENCH_STEPS (step count when
# the granseg JSON has no "steps" field, default 2000).
# Plain bash/awk on purpose: no jq or python on CI machines.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build=${BUILD_DIR:-build}
out=${BENCH_OUT:-results/bench}
case_name=incline3d-thin
nprocs=${LAMMPS_NPROCS:-1}
mkdir -p "$out"

# First number stored under "KEY" in a JSON file (flat keys, as our files are).
json_num() {
  grep -o "\"$2\"[[:space:]]*:[[:space:]]*[-+0-9.eE]*" "$1" | head -n 1 | sed 's/.*:[[:space:]]*//'
}
json_str() { printf '"%s"' "$(printf '%s' "$1" | sed 's/\\/\\\\/g; s/"/\\"/g' | tr -d '\n\r\t')"; }

echo "== (a) granseg bench $case_name"
"$build/app/granseg" bench "$case_name" --out "$out"
gs_json="$out/$case_name-granseg.json"
data="$out/$case_name.data"
[[ -r "$gs_json" && -r "$data" ]] || { echo "run_all.sh: granseg did not write $gs_json and $data" >&2; exit 1; }
gs_rate=$(json_num "$gs_json" particle_steps_per_second)
[[ -n "$gs_rate" ]] || { echo "run_all.sh: no particle_steps_per_second in $gs_json" >&2; exit 1; }
steps=$(json_num "$gs_json" steps)
steps=${steps:-${BENCH_STEPS:-2000}}

echo "== (b) LAMMPS on $data, $steps steps, $nprocs proc(s)"
lmp_json="$out/$case_name-lammps.json"
bash bench/run_lammps.sh "$data" "$steps" "$nprocs" >"$lmp_json"
cat "$lmp_json"
lmp_rate=$(json_num "$lmp_json" particle_steps_per_second)

echo "== (c) $out/$case_name.json"
revision=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
if [[ $revision != unknown && -n $(git status --porcelain --untracked-files=no 2>/dev/null) ]]; then
  revision+="-dirty"
fi
cpu=$(awk -F': *' '/^model name/ {print $2; exit}' /proc/cpuinfo 2>/dev/null || true)
ratio=$(awk -v a="$gs_rate" -v b="$lmp_rate" 'BEGIN {printf "%.4g", a / b}')
{
  printf '{\n  "case": "%s",\n  "date": "%s",\n  "git_revision": %s,\n' \
    "$case_name" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(json_str "$revision")"
  printf '  "machine": {"uname": %s, "nproc": %s, "cpu_model": %s},\n' \
    "$(json_str "$(uname -a)")" "$(nproc)" "$(json_str "${cpu:-unknown}")"
  printf '  "steps": %s,\n' "$steps"
  printf '  "ratio_granseg_over_lammps": %s,\n' "$ratio"
  printf '  "granseg": %s,\n' "$(cat "$gs_json")"
  printf '  "lammps": %s\n}\n' "$(cat "$lmp_json")"
} >"$out/$case_name.json"
printf 'granseg %s, lammps %s particle-steps/s: ratio granseg/lammps = %s\n' "$gs_rate" "$lmp_rate" "$ratio"
