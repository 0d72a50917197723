#!/usr/bin/env bash
# Every benchmark, side by side with LAMMPS where it runs the same scene.
#
#   bench/run_all.sh            (make bench: builds and installs LAMMPS first)
#
# (a) granseg bench CASE for each DEM case of experiments/bench/, edmd-hs (and -rough), fill-incline3d and fill-tumbler2d:
#     results/bench/CASE-granseg.json (the incline cases also keep their
#     settled bed as results/bench/CASE.data, prepared once; incline3d-scale's
#     is incline3d-thin's repeated 3 x 3 by `granseg tile`, incline3d-thick-scale's
#     incline3d-thick's repeated 2 x 2, and a CASE-none's
#     is CASE's without its tracer);
# (b) the ratios the performance targets are stated in, each the median of
#     BENCH_PAIRS pairs of runs made in turn (tracer case over its -none twin,
#     two threads over one, the 70,416-bead bed and the 40d x 40d x 37d one
#     over the thin one (granseg, then LAMMPS on the same beds), the latter
#     also over its own tile source (the same shape), granseg
#     over LAMMPS gran/hooke/history on the same data file);
# (c) the thin incline with 2 threads: CASE-granseg-2threads.json, with each
#     thread's time in the parts of the step; and how long a cache line
#     takes from one core to the other (core-latency-granseg-2threads.json);
#     one core's memory bandwidth by array size around the 70k-over-8k
#     pairs of (b) (memory-before-granseg.json, memory-after-granseg.json);
# (d) LAMMPS on the constant-stiffness inclines (thin, ~7,800 beads;
#     scale, ~70,000; thick-scale, issue 8's 40d x 40d x 37d, ~62,000):
#     CASE-lammps.json, and CASE.json with both and the
#     ratio of these single runs (the target is (b)'s);
# (e) results/bench/summary.json: the targets' ratios with their pairs'
#     least and greatest (every paired run's rate in results/bench/paired-runs.txt), the machine (processor family, model, SIMD
#     extensions: the contact law has an AVX-512F clone; the core-to-core
#     latency) and the revision,
#     and the projected wall time of the paper's thin 3D incline curve
#     (nath3d) on this machine.
# Peak memory: granseg reports its own (getrusage); LAMMPS's is read with GNU
# time. Memory is compared per bead as the slope between the two incline
# sizes, so that fixed costs (libraries, MPI) cancel; the granseg figures are
# from a run that read its bed from the data file, not one that prepared it.
# Environment: BUILD_DIR (default build), BENCH_OUT (default results/bench),
# BENCH_STEPS (timed steps of each DEM case, default 5000), LAMMPS_NPROCS
# (default 1), BENCH_CASES (DEM cases to run, default all of experiments/bench/),
# BENCH_PAIRS (pairs of runs behind each target's ratio, default 5).
# Plain bash/awk on purpose: no jq or python on CI machines.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build=${BUILD_DIR:-build}
out=${BENCH_OUT:-results/bench}
steps=${BENCH_STEPS:-5000}
nprocs=${LAMMPS_NPROCS:-1}
# incline3d-thin first: incline3d-scale is its bed repeated 3 x 3; a tracer
# case before its -none twin, which is its bed without the tracer, and
# incline3d-thick before incline3d-thick-scale, its tile (C-locale order).
cases=${BENCH_CASES:-incline3d-thin $(cd experiments/bench && ls *.toml | sed 's/\.toml$//' | grep -vx incline3d-thin | LC_ALL=C sort | tr '\n' ' ')}
lammps_cases="incline3d-thin incline3d-scale incline3d-thick-scale"
# Beds made by repeating another case's settled bed (`granseg tile`):
# settling 60,000-70,000 beads from random placement takes hours here.
declare -A tiled_from=([incline3d-scale]="incline3d-thin 3 3" [incline3d-thick-scale]="incline3d-thick 2 2")
mkdir -p "$out"

# First number stored under "KEY" in a JSON file (flat keys, as our files are).
json_num() {
  grep -o "\"$2\"[[:space:]]*:[[:space:]]*[-+0-9.eE]*" "$1" | head -n 1 | sed 's/.*:[[:space:]]*//'
}
# Sum of every number stored under "KEY" in a JSON file (one per thread in
# thread_phase_seconds).
json_sum() {
  grep -o "\"$2\"[[:space:]]*:[[:space:]]*[-+0-9.eE]*" "$1" | sed 's/.*:[[:space:]]*//' |
    awk '{ s += $1; n++ } END { if (n) printf "%.6g", s }'
}
json_str() { printf '"%s"' "$(printf '%s' "$1" | sed 's/\\/\\\\/g; s/"/\\"/g' | tr -d '\n\r\t')"; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "" || b == "" || b == 0) print "null"; else printf "%.4g", a / b }'; }
granseg() { "$build/app/granseg" "$@"; }
# A LAMMPS data file without its tracers (atom type 3), the atom count fixed:
# the "-none" twin of a tracer benchmark is the very same bed with the tracer
# taken out, so the two differ only by the large bead.
drop_tracers() {
  awk 'FNR == NR { if ($1 == "Atoms" || $1 == "Velocities") sec = $1
                   else if (sec == "Atoms" && NF >= 7 && $2 == 3) { drop[$1] = 1; n++ }
                   next }
       $2 == "atoms" && NF == 2 { print $1 - n, "atoms"; next }
       $1 == "Atoms" || $1 == "Velocities" || $1 == "Masses" { sec = $1 }
       (sec == "Atoms" || sec == "Velocities") && ($1 in drop) { next }
       { print }' "$1" "$1" >"$2.tmp" && mv "$2.tmp" "$2"
}

echo "== (a) granseg, one thread, $steps steps per DEM case"
for c in $cases; do
  echo "-- $c"
  if [[ -n ${tiled_from[$c]:-} && ! -e "$out/$c.data" ]]; then
    read -r base nx ny <<<"${tiled_from[$c]}"
    [[ -e "$out/$base.data" ]] && granseg tile "$out/$base.data" --times "$nx" "$ny" --out "$out/$c.data"
  fi
  if [[ $c == *-none && -e "$out/${c%-none}.data" ]]; then
    drop_tracers "$out/${c%-none}.data" "$out/$c.data"
  fi
  granseg bench "$c" --out "$out" --steps "$steps"
  # A bed prepared in this run counts its preparation in the peak memory: time it again.
  if grep -q '"prepared_in_this_run":[[:space:]]*true' "$out/$c-granseg.json" 2>/dev/null; then
    granseg bench "$c" --out "$out" --steps "$steps"
  fi
done
echo "-- edmd-hs"
granseg bench edmd-hs --out "$out" --steps 5000000
granseg bench edmd-hs-rough --out "$out" --steps 5000000
echo "-- fill-incline3d (hybrid fill against DEM alone, about 2 minutes)"
granseg bench fill-incline3d --out "$out"
echo "-- fill-tumbler2d (the 2D tumbler's hybrid fill against DEM alone, about a minute)"
granseg bench fill-tumbler2d --out "$out"

# Every ratio a target is stated in comes from runs made in turn, in pairs:
# this machine's speed drifts by tens of percent over minutes (a host shared
# with others), and two runs made minutes apart, as in (a) and (d), would
# carry that drift into their ratio. Each target is the median of $pairs
# pairs' ratios, with their least and greatest beside it in summary.json.
# The tracer cases' 2D bed has 1,684 beads, 0.2 s a run; the 70,416-bead
# bed is timed for scale_steps (a fifth of the steps) in its pairs, and the
# thin bed it is compared with for as many.
pairs=${BENCH_PAIRS:-5}
scale_steps=$(((steps + 4) / 5))
paired_dir=$(mktemp -d "${TMPDIR:-/tmp}/granseg-bench-pairs.XXXXXX")
trap 'rm -rf "$paired_dir"' EXIT
# Every paired run's rate in the order run, kept beside summary.json so that
# a ratio can be read back to its runs: "CASE STEPS THREADS RATE" (granseg)
# and "lammps:CASE STEPS NPROCS RATE".
rates="$out/paired-runs.txt"
: >"$rates"
gs_rate() {  # CASE STEPS THREADS: particle-steps a second of one granseg bench run
  [[ -r "$out/$1.data" ]] && ln -sf "$(cd "$out" && pwd)/$1.data" "$paired_dir/"
  granseg bench "$1" --out "$paired_dir" --steps "$2" --threads "$3" >/dev/null
  local suffix="" r
  (($3 > 1)) && suffix="-$3threads"
  r=$(json_num "$paired_dir/$1-granseg$suffix.json" particle_steps_per_second)
  echo "$1 $2 $3 $r" >>"$rates"
  echo "$r"
}
lmp_rate() {  # CASE STEPS: the same of one LAMMPS run
  bash bench/run_lammps.sh "$out/$1.data" "$2" "$nprocs" >"$paired_dir/lammps.json"
  local r
  r=$(json_num "$paired_dir/lammps.json" particle_steps_per_second)
  echo "lammps:$1 $2 $nprocs $r" >>"$rates"
  echo "$r"
}
paired_ratio() {  # 'RATE_A' 'RATE_B': "median least greatest" of A/B over $pairs pairs run in turn
  local k r=""
  for ((k = 0; k < pairs; ++k)); do
    local a b
    a=$(eval "$1") b=$(eval "$2")
    r+="$(ratio "$a" "$b") "
  done
  echo "$r" | tr ' ' '\n' | grep -v -e '^$' -e '^null$' | LC_ALL=C sort -g | awk '{ v[NR] = $1 } END {
    if (NR == 0) { print "null null null"; exit }
    m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
    printf "%.4g %.4g %.4g\n", m, v[1], v[NR] }'
}
have_data() { local c; for c; do [[ -r "$out/$c.data" ]] || return 1; done; }
median_of() { echo "${1%% *}"; }
range_of() { local rest=${1#* }; printf '[%s, %s]' "${rest%% *}" "${rest#* }"; }

echo "== (b) paired runs, $pairs pairs each"
echo "-- tracer cost: cost per particle-step of each tracer case over its -none twin"
none="null null null"
ratio20=$none ratio60=$none two_threads=$none size_cost=$none lammps_size_cost=$none thin_lammps=$none scale_lammps=$none
thick_size_cost=$none lammps_thick_size_cost=$none thick_tile_cost=$none lammps_thick_tile_cost=$none
have_data incline3d-ratio20 incline3d-ratio20-none &&
  ratio20=$(paired_ratio "gs_rate incline3d-ratio20-none $steps 1" "gs_rate incline3d-ratio20 $steps 1")
have_data incline2d-ratio60 incline2d-ratio60-none &&
  ratio60=$(paired_ratio "gs_rate incline2d-ratio60-none $steps 1" "gs_rate incline2d-ratio60 $steps 1")
echo "incline3d-ratio20: $ratio20, incline2d-ratio60: $ratio60 (median, least, greatest)"
echo "-- two threads over one, incline3d-thin"
have_data incline3d-thin &&
  two_threads=$(paired_ratio "gs_rate incline3d-thin $steps 2" "gs_rate incline3d-thin $steps 1")
echo "$two_threads"
echo "-- cost per particle-step, incline3d-scale over incline3d-thin ($scale_steps steps each)"
# The larger bed's arrays are about the size of the L3 the host shares with
# its other machines: one core's bandwidth by array size is measured just
# before and after its pairs (memory-before/-after-granseg.json), as the
# ratio follows it (bench/HISTORY.md, 2026-12-24).
memory_probe() {  # NAME: granseg bench memory into $out/NAME-granseg.json
  granseg bench memory --out "$paired_dir" >/dev/null && mv "$paired_dir/memory-granseg.json" "$out/$1-granseg.json"
}
# Cost per particle-step of bed BIG over bed SMALL, granseg's pairs and then
# LAMMPS's (in pairs of its own, right after: how much of the ratio the host
# takes from any code; its single runs in (d) are minutes apart), into the
# variables named GS_VAR and LMP_VAR.
size_cost_pairs() {  # GS_VAR LMP_VAR SMALL BIG
  have_data "$3" "$4" || return 0
  printf -v "$1" '%s' "$(paired_ratio "gs_rate $3 $scale_steps 1" "gs_rate $4 $scale_steps 1")"
  echo "granseg: ${!1}"
  if command -v "${LMP:-lmp}" >/dev/null 2>&1; then
    printf -v "$2" '%s' "$(paired_ratio "lmp_rate $3 $scale_steps" "lmp_rate $4 $scale_steps")"
    echo "LAMMPS: ${!2}"
  fi
}
memory_probe memory-before
size_cost_pairs size_cost lammps_size_cost incline3d-thin incline3d-scale
memory_probe memory-after
echo "-- the same, incline3d-thick-scale (issue 8's 40d x 40d x 37d) over incline3d-thin"
size_cost_pairs thick_size_cost lammps_thick_size_cost incline3d-thin incline3d-thick-scale
# The 40d x 40d x 37d bed is thicker than the thin one (37d against about
# 19d: more contacts a bead, fewer beads at the surface), so its ratio above
# holds the bed's shape as well as its size. Over its own 2 x 2 tile source
# (incline3d-thick, 15,577 beads) the shape is the same and only the size
# changes, for both codes.
echo "-- the same shape: incline3d-thick-scale over incline3d-thick (4x the beads)"
size_cost_pairs thick_tile_cost lammps_thick_tile_cost incline3d-thick incline3d-thick-scale
if command -v "${LMP:-lmp}" >/dev/null 2>&1; then
  echo "-- granseg over LAMMPS, one core: incline3d-thin, then incline3d-scale ($scale_steps steps)"
  have_data incline3d-thin &&
    thin_lammps=$(paired_ratio "gs_rate incline3d-thin $steps 1" "lmp_rate incline3d-thin $steps")
  have_data incline3d-scale &&
    scale_lammps=$(paired_ratio "gs_rate incline3d-scale $scale_steps 1" "lmp_rate incline3d-scale $scale_steps")
  echo "thin: $thin_lammps, scale: $scale_lammps"
fi

echo "== (c) granseg, two threads: incline3d-thin (its thread phases)"
granseg bench incline3d-thin --out "$out" --steps "$steps" --threads 2

# How long a cache line takes between the two cores: a two-thread step
# exchanges the lines of the beads on either side of its threads' cut and
# the forces spilled across it, so this bounds what a second thread gives.
core_latency=null
if (($(nproc) >= 2)); then
  echo "-- core-latency (a cache line between two cores, one way)"
  granseg bench core-latency --out "$out"
  core_latency=$(json_num "$out/core-latency-granseg-2threads.json" one_way_ns)
fi

echo "== (d) LAMMPS on the same beds, $nprocs proc(s) (its peak memory)"
revision=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
if [[ $revision != unknown && -n $(git status --porcelain --untracked-files=no 2>/dev/null) ]]; then
  revision+="-dirty"
fi
cpuinfo() { awk -F': *' -v k="$1" '$1 ~ "^" k "[ \t]*$" { print $2; exit }' /proc/cpuinfo 2>/dev/null || true; }
# A virtual machine's "model name" can hide the processor: its family and
# model say which it is, and the SIMD extensions which clone of the contact
# law ran (the same machine has been moved between hosts with and without
# AVX-512F).
simd=$(cpuinfo flags | tr ' ' '\n' | grep -x -e sse4_2 -e avx -e avx2 -e fma -e avx512f | tr '\n' ' ' | sed 's/ $//')
machine=$(printf '{"uname": %s, "nproc": %s, "cpu_model": %s, "cpu_family": %s, "cpu_model_number": %s, "simd": %s, "core_to_core_one_way_ns": %s}' \
  "$(json_str "$(uname -a)")" "$(nproc)" "$(json_str "$(cpuinfo 'model name')")" "$(json_str "$(cpuinfo 'cpu family')")" \
  "$(json_str "$(cpuinfo model)")" "$(json_str "$simd")" "${core_latency:-null}")
for c in $lammps_cases; do
  gs_json="$out/$c-granseg.json" data="$out/$c.data" lmp_json="$out/$c-lammps.json"
  [[ -r "$gs_json" && -r "$data" ]] || { echo "run_all.sh: no $gs_json or $data (is $c in BENCH_CASES?)" >&2; continue; }
  bash bench/run_lammps.sh "$data" "$steps" "$nprocs" >"$lmp_json"
  cat "$lmp_json"
  {
    printf '{\n  "case": "%s",\n  "date": "%s",\n  "git_revision": %s,\n' \
      "$c" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(json_str "$revision")"
    printf '  "machine": %s,\n  "steps": %s,\n' "$machine" "$steps"
    printf '  "ratio_granseg_over_lammps": %s,\n' \
      "$(ratio "$(json_num "$gs_json" particle_steps_per_second)" "$(json_num "$lmp_json" particle_steps_per_second)")"
    printf '  "granseg": %s,\n  "lammps": %s\n}\n' "$(cat "$gs_json")" "$(cat "$lmp_json")"
  } >"$out/$c.json"
done

echo "== (e) $out/summary.json"
rate() { [[ -r "$out/$1.json" ]] && json_num "$out/$1.json" "${2:-particle_steps_per_second}" || true; }
or_null() { local v; v=$(rate "$@"); echo "${v:-null}"; }
# NAME LABEL KEY VALUES...: "NAME": {"before": {...}, "after": {...}}, each
# VALUE's entry labelled LABEL and read from memory-before/-after-granseg.json
# under KEY (printf formats of the value).
memory_around() {
  local name=$1 label=$2 key=$3 when value sep="" sep2
  shift 3
  printf '  "%s": {' "$name"
  for when in before after; do
    printf '%s"%s": {' "$sep" "$when"
    sep2=""
    for value in "$@"; do
      # shellcheck disable=SC2059  # the formats are the caller's
      printf '%s"%s": %s' "$sep2" "$(printf "$label" "$value")" "$(or_null "memory-$when-granseg" "$(printf "$key" "$value")")"
      sep2=", "
    done
    printf '}'
    sep=", "
  done
  printf '},\n'
}
per_bead_kb() {  # peak-memory slope between the thin and the scale incline [KiB per bead]
  local a b
  a=$(rate "$1" peak_rss_kb) b=$(rate "$2" peak_rss_kb)
  local na nb
  na=$(rate "$1" atoms) nb=$(rate "$2" atoms)
  awk -v a="$a" -v b="$b" -v na="$na" -v nb="$nb" \
    'BEGIN { if (a == "" || b == "" || nb == na) print "null"; else printf "%.4g", (b - a) / (nb - na) }'
}
thin=$(rate incline3d-thin-granseg)
{
  printf '{\n  "date": "%s",\n  "git_revision": %s,\n  "machine": %s,\n' \
    "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(json_str "$revision")" "$machine"
  printf '  "particle_steps_per_second": {'
  sep=""
  for c in $cases; do printf '%s"%s": %s' "$sep" "$c" "$(or_null "$c-granseg")"; sep=", "; done
  printf '},\n'
  printf '  "edmd_hs_collisions_per_second": %s,\n' "$(or_null edmd-hs-granseg collisions_per_second)"
  printf '  "edmd_hs_rough_collisions_per_second": %s,\n' "$(or_null edmd-hs-rough-granseg collisions_per_second)"
  printf '  "targets": {\n'
  printf '    "thin_incline_granseg_over_lammps_one_core": %s,\n' "$(median_of "$thin_lammps")"
  printf '    "scale_incline_granseg_over_lammps_one_core": %s,\n' "$(median_of "$scale_lammps")"
  printf '    "two_threads_over_one": %s,\n' "$(median_of "$two_threads")"
  printf '    "ratio20_3d_cost_per_particle_step_over_no_tracer": %s,\n' "$(median_of "$ratio20")"
  printf '    "ratio60_2d_cost_per_particle_step_over_no_tracer": %s,\n' "$(median_of "$ratio60")"
  printf '    "cost_per_particle_step_70k_over_8k": %s,\n' "$(median_of "$size_cost")"
  printf '    "lammps_cost_per_particle_step_70k_over_8k": %s,\n' "$(median_of "$lammps_size_cost")"
  printf '    "memory_per_bead_kb": {"granseg": %s, "lammps": %s},\n' \
    "$(per_bead_kb incline3d-thin-granseg incline3d-scale-granseg)" \
    "$(per_bead_kb incline3d-thin-lammps incline3d-scale-lammps)"
  printf '    "cost_per_particle_step_40x40x37d_over_8k": %s,\n' "$(median_of "$thick_size_cost")"
  printf '    "lammps_cost_per_particle_step_40x40x37d_over_8k": %s,\n' "$(median_of "$lammps_thick_size_cost")"
  printf '    "memory_per_bead_kb_40x40x37d": {"granseg": %s, "lammps": %s},\n' \
    "$(per_bead_kb incline3d-thin-granseg incline3d-thick-scale-granseg)" \
    "$(per_bead_kb incline3d-thin-lammps incline3d-thick-scale-lammps)"
  printf '    "fill_incline3d_dem_over_hybrid_wall_time_target_5": %s,\n' "$(or_null fill-incline3d-granseg wall_ratio_dem_over_hybrid)"
  printf '    "fill_tumbler2d_dem_over_hybrid_wall_time_target_5": %s,\n' "$(or_null fill-tumbler2d-granseg wall_ratio_dem_over_hybrid)"
  printf '    "edmd_hs_over_smallenburg_1.1e6": %s\n  },\n' "$(ratio "$(rate edmd-hs-granseg collisions_per_second)" 1.1e6)"
  # The paired ratios behind the targets above: their least and greatest.
  printf '  "paired_runs": {"pairs": %s, "scale_steps": %s, "range": {' "$pairs" "$scale_steps"
  printf '"thin_incline_granseg_over_lammps_one_core": %s, ' "$(range_of "$thin_lammps")"
  printf '"scale_incline_granseg_over_lammps_one_core": %s, ' "$(range_of "$scale_lammps")"
  printf '"two_threads_over_one": %s, ' "$(range_of "$two_threads")"
  printf '"ratio20_3d_cost_per_particle_step_over_no_tracer": %s, ' "$(range_of "$ratio20")"
  printf '"ratio60_2d_cost_per_particle_step_over_no_tracer": %s, ' "$(range_of "$ratio60")"
  printf '"cost_per_particle_step_70k_over_8k": %s, ' "$(range_of "$size_cost")"
  printf '"lammps_cost_per_particle_step_70k_over_8k": %s, ' "$(range_of "$lammps_size_cost")"
  printf '"cost_per_particle_step_40x40x37d_over_8k": %s, ' "$(range_of "$thick_size_cost")"
  printf '"lammps_cost_per_particle_step_40x40x37d_over_8k": %s}},\n' "$(range_of "$lammps_thick_size_cost")"
  # Not a target: the size alone, at the 40d x 40d x 37d bed's shape (see (b)).
  printf '  "cost_per_particle_step_40x40x37d_over_its_2x2_tile_source": {"granseg": %s, "granseg_range": %s, "lammps": %s, "lammps_range": %s},\n' \
    "$(median_of "$thick_tile_cost")" "$(range_of "$thick_tile_cost")" \
    "$(median_of "$lammps_thick_tile_cost")" "$(range_of "$lammps_thick_tile_cost")"
  # One core's triad bandwidth [GB/s] by array size, just before and after
  # the 70k-over-8k pairs (granseg's, then LAMMPS's): the ratios are read
  # beside it. And a step of a chase through one line a page [ns], within
  # the TLB's reach (1,024 pages) and beyond it (8,192), in 4 KiB pages and
  # advised for huge ones: what a page the TLB does not hold costs
  # (app/memory_bandwidth.hpp).
  memory_around memory_triad_gb_per_s_around_size_cost '%s_mib' 'triad_%smib_gb_per_s' 3 24 96 768
  memory_around memory_page_chase_ns_around_size_cost '%s' 'page_chase_%s_ns' \
    1024_pages 8192_pages 8192_pages_huge_advised 8192_lines_packed
  # Where the two threads' time went (granseg bench's thread_phase_seconds,
  # summed over the threads): the share spent waiting at the step's two
  # barriers, and in the list rebuild (its pair search shared, the rest one thread's).
  two="$out/incline3d-thin-granseg-2threads.json"
  if [[ -r $two ]]; then
    waits=$(awk -v a="$(json_sum "$two" wait_positions)" -v b="$(json_sum "$two" wait_forces)" 'BEGIN { print a + b }')
    all=0
    for k in integrate wait_positions rebuild forces wait_forces finish; do
      all=$(awk -v a="$all" -v b="$(json_sum "$two" "$k")" 'BEGIN { print a + b }')
    done
    printf '  "two_threads_time_shares": {"barrier_waits": %s, "rebuild": %s},\n' \
      "$(ratio "$waits" "$all")" "$(ratio "$(json_sum "$two" rebuild)" "$all")"
  fi
  # Projection: the paper's thin 3D incline curve (experiments/sweeps/nath3d.toml,
  # one case per size ratio, each as long as experiments/incline3d/thin.toml),
  # at the one-thread speed of incline3d-thin, two cases at a time, time step
  # 2e-6 s (the default t_c = 1e-4 s over 50 steps per collision). The speed
  # is the median of every paired one-thread run of the thin bed at $steps
  # steps (ten with five pairs), not (a)'s single run, which carries the
  # host's state of its own minute (single runs moved the projection from
  # 9.65 to 16.5 h within an hour, bench/HISTORY.md 2026-12-24, late).
  n_cases=$(awk -F'[][]' '/^"scene.size_ratio"/ { print split($2, a, ",") }' experiments/sweeps/nath3d.toml)
  duration=$(awk -F'= *' '/^duration/ { print $2 + 0; exit }' experiments/incline3d/thin.toml)
  thin_median=$(awk -v s="$steps" '$1 == "incline3d-thin" && $2 == s && $3 == 1 && $4 != "" { print $4 }' \
    "$rates" 2>/dev/null | LC_ALL=C sort -g | awk '{ v[NR] = $1 } END {
      if (NR) printf "%.6g", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }')
  thin_runs=$(awk -v s="$steps" '$1 == "incline3d-thin" && $2 == s && $3 == 1 && $4 != ""' "$rates" 2>/dev/null | wc -l)
  [[ -n $thin_median ]] || thin_median=$thin thin_runs=$([[ -n $thin ]] && echo 1 || echo 0)
  awk -v n="$n_cases" -v t="$duration" -v beads="$(rate incline3d-thin-granseg atoms)" -v r="$thin_median" -v runs="$thin_runs" -v c="$(nproc)" '
    BEGIN {
      if (n == "" || t == "" || beads == "" || r == "") { print "  \"projection\": null"; exit }
      steps = t / 2e-6; hours = n * beads * steps / r / 3600 / (c < n ? c : n)
      printf "  \"projection\": {\"nath3d_cases\": %d, \"simulated_seconds_each\": %g, \"time_step\": 2e-6, ", n, t
      printf "\"beads_each\": %d, \"one_thread_particle_steps_per_second\": %.6g, \"runs_behind_it\": %d, ", beads, r, runs
      printf "\"wall_hours_on_this_machine\": %.3g, \"cases_at_a_time\": %d}\n", hours, (c < n ? c : n)
    }'
  printf '}\n'
} >"$out/summary.json"
cat "$out/summary.json"
