#!/usr/bin/env bash
# Big scenes, real Radiance against ours in the same run: a displaced grid
# of N triangles (benches/big_scene_gen.py) for N = 10k, 100k, 1M (and 10M
# with --10m), as plain polygons (a .rad file) and as an OBJ file. Per N,
# alternating real and ours (each run of each tool on its own files):
#   polygons  oconv scene.rad             wall time, peak RSS
#             rtrace -h -ab 0 < 100k rays  wall time, peak RSS, rays/s
#   obj       obj2mesh grid.obj grid.rtm   wall time, peak RSS
#             oconv mesh.rad (one `mesh`), rtrace as above
# A tool that is missing or refuses (our obj2mesh before it exists, our
# oconv on a mesh today) is reported as such, never given a figure. Rows
# where both rtraces ran also give the share of rays whose values differ by
# more than 1e-3 (relative) between real and ours.
#
# Prints a markdown table and writes a CSV (N,kind,step,tool,seconds,
# peak_mb,rays_per_s,status); benches/plot_big_scenes.py draws it.
#
#   benches/big_scenes.sh [--10m] [--max N] [--reps R] [--csv FILE]
#                         [--real-n P] [--threads T] [--keep DIR]
#     --max N      largest N to run (default 1000000; 10000000 with --10m)
#     --reps R     runs of each step per tool, alternating; the fastest is
#                  kept, with its peak RSS (default 1)
#     --real-n P   real rtrace's -n (default 1, its own default)
#     --threads T  our rtrace's --threads (default: its default, all cores)
#     --csv FILE   default big_scenes.csv in the current folder
#     --keep DIR   make the scenes in DIR and keep them (default: a
#                  temporary folder, removed at the end)
#
# Needs GNU time (/usr/bin/time; Debian package `time`) and python3. Our
# tools are built in release (cargo build --release, CARGO_TARGET_DIR
# honoured); the oracle is called by full path (RADIANCE_ORACLE_BIN or
# ../shared/tools). Needs the machine to itself for honest times.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
max=1000000
reps=1
real_n=1
threads=""
csv="$PWD/big_scenes.csv"
keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --10m) max=10000000 ;;
    --max) max="$2"; shift ;;
    --reps) reps="$2"; shift ;;
    --real-n) real_n="$2"; shift ;;
    --threads) threads="$2"; shift ;;
    --csv) csv="$2"; shift ;;
    --keep) keep="$2"; shift ;;
    *) echo "big_scenes.sh: unknown argument $1 (see the head of the script)" >&2; exit 2 ;;
  esac
  shift
done
if [ ! -x /usr/bin/time ] || ! /usr/bin/time -f %M true >/dev/null 2>&1; then
  echo "big_scenes.sh: GNU time is needed at /usr/bin/time (apt-get install time)" >&2
  exit 1
fi
. "$repo/tests/oracle/oracle-bin.sh"
lib="$(cd "$bin/../lib" && pwd)"
export RAYPATH=".:$lib"
if [ -n "$keep" ]; then
  work="$(mkdir -p "$keep" && cd "$keep" && pwd)"
else
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
fi
gen="$repo/benches/big_scene_gen.py"

# Our tools: each built on its own, so that one missing (obj2mesh) does
# not stop the others.
target="${CARGO_TARGET_DIR:-$repo/target}/release"
declare -A ours
for t in oconv rtrace obj2mesh; do
  if (cd "$repo" && cargo build --release --quiet --bin "$t") 2>"$work/build-$t.log"; then
    ours[$t]="$target/$t"
  else
    ours[$t]=""
    echo "ours: $t not built ($(grep -m1 -E 'error|no bin target' "$work/build-$t.log" || echo 'see the build log'))" >&2
  fi
done

echo "N,kind,step,tool,seconds,peak_mb,rays_per_s,status" > "$csv"
table=()

# measure OUT-FILE IN-FILE command... : runs it under GNU time, $reps
# times, stdin from IN-FILE; sets m_sec, m_mb (of the fastest run) and
# m_status (ok, or the first line of its error output).
measure() {
  local out="$1" in="$2" s kb best="" bestkb="" st=ok
  shift 2
  for _ in $(seq "$reps"); do
    if /usr/bin/time -f "%e %M" -o "$work/time" "$@" < "$in" > "$out" 2> "$work/err"; then
      read -r s kb < <(tail -1 "$work/time")
      if [ -z "$best" ] || awk -v a="$s" -v b="$best" 'BEGIN{exit !(a<b)}'; then best="$s"; bestkb="$kb"; fi
    else
      st="failed: $(grep -v -m1 '^Command exited' "$work/err" | tr ',' ';' | cut -c1-100)"
      best=""
      break
    fi
  done
  m_status="$st"
  if [ -n "$best" ]; then
    m_sec="$best"
    m_mb=$(awk -v k="$bestkb" 'BEGIN{printf "%.1f", k/1024}')
  else
    m_sec=""; m_mb=""
  fi
}

# record N KIND STEP TOOL [RAYS]: one CSV line from the last measure.
record() {
  local rate=""
  if [ -n "${5:-}" ] && [ -n "$m_sec" ]; then
    rate=$(awk -v n="$5" -v s="$m_sec" 'BEGIN{ if (s > 0) printf "%.0f", n/s; else print "" }')
  fi
  echo "$1,$2,$3,$4,$m_sec,$m_mb,$rate,$m_status" >> "$csv"
  r_sec["$4"]="${m_sec:--}"; r_mb["$4"]="${m_mb:--}"; r_rate["$4"]="${rate:--}"; r_status["$4"]="$m_status"
}

declare -A r_sec r_mb r_rate r_status
# row N KIND STEP [NOTE]: one markdown row from the two last records.
row() {
  local ratio="-" note="${4:-}" t
  if [ "${r_sec[real]}" != "-" ] && [ "${r_sec[ours]}" != "-" ]; then
    ratio=$(awk -v a="${r_sec[real]}" -v b="${r_sec[ours]}" 'BEGIN{ if (b > 0) printf "%.2f", a/b; else print "-" }')
  fi
  for t in real ours; do
    if [ "${r_status[$t]}" != ok ]; then note="$note $t: ${r_status[$t]};"; fi
  done
  table+=("| $1 | $2 | $3 | ${r_sec[real]} | ${r_sec[ours]} | $ratio | ${r_mb[real]} | ${r_mb[ours]} | ${r_rate[real]} | ${r_rate[ours]} | ${note# } |")
}

# total N KIND: a row of oconv + rtrace times (the obj kind adds obj2mesh),
# from the CSV, where both tools have all of them.
total() {
  local t real ours
  for t in real ours; do
    local s
    s=$(awk -F, -v n="$1" -v k="$2" -v t="$t" '$1 == n && $2 == k && $4 == t { if ($5 == "") bad = 1; sum += $5 }
      END { if (!bad) printf "%.2f", sum }' "$csv")
    if [ "$t" = real ]; then real="$s"; else ours="$s"; fi
  done
  local ratio="-"
  [ -n "$real" ] && [ -n "$ours" ] && ratio=$(awk -v a="$real" -v b="$ours" 'BEGIN{ if (b > 0) printf "%.2f", a/b; else print "-" }')
  local what="oconv + rtrace"
  [ "$2" = obj ] && what="obj2mesh + oconv + rtrace"
  table+=("| $1 | $2 | **$what** | ${real:--} | ${ours:--} | $ratio | | | | | |")
}

# skip TOOL MESSAGE: a tool that cannot run this step.
skip() {
  m_sec=""; m_mb=""; m_status="$2"
}

# rays_differ A B: the share (%) of rays whose values differ by more than
# 1e-3 relative (to at least 1e-3) between two rtrace outputs.
rays_differ() {
  paste "$1" "$2" | awk '{ n++; bad = 0
      for (i = 1; i <= 3; i++) { a = $i; b = $(i + 3); d = a - b; if (d < 0) d = -d
        m = a < 0 ? -a : a; if (m < 1e-3) m = 1e-3; if (d > 1e-3 * m) bad = 1 }
      nb += bad }
    END { if (n) printf "%.2f%% of rays differ", 100 * nb / n }'
}

# trace_step N KIND REAL-OCTREE OUR-OCTREE OURS-OK: both rtraces on the
# rays (ours only when OURS-OK is yes: our octree was made), their row with
# how many rays differ, and the kind's total row.
trace_step() {
  local n="$1" kind="$2" note=""
  if [ -s "$3" ]; then
    measure "$kind.real.out" rays.txt "$bin/rtrace" -n "$real_n" "${rtrace_args[@]}" "$3"
  else
    skip real "no octree"
  fi
  record "$n" "$kind" rtrace real "$nrays"
  if [ -n "${ours[rtrace]}" ] && [ "$5" = yes ]; then
    measure "$kind.ours.out" rays.txt "${ours[rtrace]}" "${our_rtrace_args[@]}" "$4"
  else
    skip ours "no rtrace or no octree of ours"
  fi
  record "$n" "$kind" rtrace ours "$nrays"
  if [ "${r_status[real]}" = ok ] && [ "${r_status[ours]}" = ok ]; then
    note="$(rays_differ "$kind.real.out" "$kind.ours.out")"
  fi
  row "$n" "$kind" "rtrace ${nrays} rays" "$note"
  total "$n" "$kind"
}

rtrace_args=(-h -ab 0)
our_rtrace_args=("${rtrace_args[@]}")
[ -n "$threads" ] && our_rtrace_args=(--threads "$threads" "${rtrace_args[@]}")

sizes=(10000 100000 1000000 10000000)
for n in "${sizes[@]}"; do
  [ "$n" -le "$max" ] || continue
  d="$work/n$n"
  mkdir -p "$d"
  cd "$d"
  echo "N = $n: generating" >&2
  python3 "$gen" "$n" --rad grid.rad --obj grid.obj --rays rays.txt
  nrays=$(wc -l < rays.txt)

  # plain polygons
  echo "N = $n: polygons" >&2
  measure real.oct /dev/null "$bin/oconv" grid.rad; record "$n" polygons oconv real
  if [ -n "${ours[oconv]}" ]; then measure ours.oct /dev/null "${ours[oconv]}" grid.rad; else skip ours "oconv not built"; fi
  record "$n" polygons oconv ours
  ours_ok=$([ "$m_status" = ok ] && echo yes || echo no)
  row "$n" polygons oconv
  trace_step "$n" polygons real.oct ours.oct "$ours_ok"

  # OBJ through obj2mesh
  echo "N = $n: obj2mesh" >&2
  measure real.log /dev/null "$bin/obj2mesh" grid.obj real.rtm; record "$n" obj obj2mesh real
  if [ -n "${ours[obj2mesh]}" ]; then
    measure ours.log /dev/null "${ours[obj2mesh]}" grid.obj ours.rtm
  else
    echo "ours: obj2mesh not built" >&2
    skip ours "obj2mesh not built"
  fi
  record "$n" obj obj2mesh ours
  row "$n" obj obj2mesh
  python3 "$gen" "$n" --mesh-rad real_mesh.rad real.rtm
  python3 "$gen" "$n" --mesh-rad ours_mesh.rad ours.rtm
  measure real_mesh.oct /dev/null "$bin/oconv" real_mesh.rad; record "$n" obj oconv real
  if [ -n "${ours[oconv]}" ] && [ -s ours.rtm ]; then
    measure ours_mesh.oct /dev/null "${ours[oconv]}" ours_mesh.rad
  elif [ -n "${ours[oconv]}" ]; then
    # No mesh of ours: our oconv on real obj2mesh's mesh.
    measure ours_mesh.oct /dev/null "${ours[oconv]}" real_mesh.rad
  else
    skip ours "oconv not built"
  fi
  record "$n" obj oconv ours
  ours_ok=$([ "$m_status" = ok ] && echo yes || echo no)
  row "$n" obj "oconv mesh"
  trace_step "$n" obj real_mesh.oct ours_mesh.oct "$ours_ok"
  cd "$work"
  [ -n "$keep" ] || rm -rf "$d"
done

echo "| N | scene | step | real s | ours s | real/ours | real MB | ours MB | real rays/s | ours rays/s | notes |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
printf '%s\n' "${table[@]}"
echo
echo "CSV: $csv; real rtrace -n $real_n; ours ${threads:+--threads $threads}${threads:-with its default threads}; $(nproc) cores; best of $reps run(s)."
