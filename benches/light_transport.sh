#!/usr/bin/env bash
# Speed of the light transport of virtual sources, prisms, antimatter,
# mist and BSDF files: ours against real Radiance 6 in the same run, on the same octrees
# (real oconv's), best of REPS runs (default 1). Writes
# docs/light-transport-benchmark.md.
#
#   benches/light_transport.sh            (RADIANCE_ORACLE_BIN=dir, REPS=n)
#
# rtrace rows (real rtrace -n 2 against ours at its default threads):
#   lightshelf  radiance-scenes/lightshelf, -I -ab 2 at rtrace's defaults on
#               tests/data/renders/lightshelf/points.rays; error: median and
#               mean relative error against that folder's converged
#               reference (points.ref), as tests/shared_renders.rs measures.
#   fog         radiance-scenes/fog, view rays tests/data/mist/room_view.rays
#               at -ab 1 -aa 0 -ad 512 -as 0 -av .1 .1 .1 (tests/mist.rs's
#               Monte Carlo case with more divisions); the ratio of the means.
#   bsdf_klems, bsdf_ttree  radiance-scenes' offices behind a Klems and a
#               tensor-tree window, -I -ab 2 at rtrace's defaults on their
#               irradiance.rays (four times over); the ratio of the means.
# rpict rows (real rpict, one process, against ours), Radiance's rifs in
# ../shared/radiance-tests/renders at the options rad gives their views
# (tests/data/pictures/views.txt) at SIZE x SIZE (64; mist.rif 24: real
# rpict takes minutes there), no overture, no ambient file; difference:
# the median over 8x8-pixel blocks of the relative luminance difference
# between our picture and real's (tests/shared_pictures.rs checks, at 96
# pixels, that it is within real rpict's own noise).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
. "$repo/tests/oracle/oracle-bin.sh"
lib="$(cd "$bin/../lib" && pwd)"
renders="$repo/../shared/radiance-tests/renders"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$repo" && cargo build --release --quiet --bin rtrace --bin rpict --bin oconv)
target="${CARGO_TARGET_DIR:-$repo/target}/release"
reps="${REPS:-1}"

timed() { # OUT command... : best wall seconds of REPS runs, stdout to OUT
  local out="$1" t0 t1 t best=""
  shift
  for _ in $(seq "$reps"); do
    t0=$(date +%s.%N)
    "$@" > "$out"
    t1=$(date +%s.%N)
    t=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.2f", b-a}')
    if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN{exit !(a < b)}'; then best=$t; fi
  done
  echo "$best"
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }

rows=""
# --- rtrace: the light shelf
dir="$repo/radiance-scenes/lightshelf"
data="$repo/tests/data/renders/lightshelf"
(cd "$dir" && PATH="$bin:$PATH" RAYPATH=".:$lib" "$bin/oconv" -f lightshelf.rad > "$work/shelf.oct")
export RAYPATH=".:$lib"
t_real=$(cd "$dir" && timed "$work/real.out" sh -c "'$bin/rtrace' -n 2 -h -I -ab 2 '$work/shelf.oct' < '$data/points.rays'")
t_ours=$(cd "$dir" && timed "$work/ours.out" sh -c "'$target/rtrace' -h -I -ab 2 '$work/shelf.oct' < '$data/points.rays'")
errs=$(python3 - "$data/points.ref" "$work/real.out" "$work/ours.out" <<'PY'
import sys, statistics as st
def load(f): return [sum(map(float, l.split()[:3])) / 3 for l in open(f) if l.strip()]
ref = load(sys.argv[1])
floor = 1e-3 * sum(map(abs, ref)) / len(ref)
out = []
for f in sys.argv[2:]:
    e = [abs(a - b) / max(abs(b), floor) for a, b in zip(load(f), ref)]
    out.append("%.4f / %.4f" % (st.median(e), st.mean(e)))
print(" | ".join(out))
PY
)
rows+="| lightshelf, rtrace -I -ab 2 | $(wc -l < "$data/points.rays") points | $t_real | $t_ours | $(ratio "$t_real" "$t_ours") | real / ours error (median / mean): $errs |"$'\n'
# --- rtrace rows without a converged reference: the mean of ours over real's
mean_ratio() {
  python3 - "$1" "$2" <<'PY'
import sys
m = [sum(sum(map(float, l.split()[:3])) for l in open(f) if l.strip()) for f in sys.argv[1:]]
print("%.4f" % (m[1] / m[0]))
PY
}
rt_row() { # label dir radfile raysfile repeat opts...
  local label="$1" dir="$2" rad="$3" rays="$4" repeat="$5"
  shift 5
  (cd "$dir" && PATH="$bin:$PATH" RAYPATH=".:$lib" "$bin/oconv" -f "$rad" > "$work/row.oct")
  for _ in $(seq "$repeat"); do cat "$rays"; done > "$work/row.rays"
  local t_real t_ours
  t_real=$(cd "$dir" && RAYPATH=".:$lib" timed "$work/real.out" sh -c "'$bin/rtrace' -n 2 -h $* '$work/row.oct' < '$work/row.rays'")
  t_ours=$(cd "$dir" && RAYPATH=".:$lib" timed "$work/ours.out" sh -c "'$target/rtrace' -h $* '$work/row.oct' < '$work/row.rays'")
  rows+="| $label, rtrace $* | $(wc -l < "$work/row.rays") rays | $t_real | $t_ours | $(ratio "$t_real" "$t_ours") | mean ours / real $(mean_ratio "$work/real.out" "$work/ours.out") |"$'\n'
}
rt_row fog "$repo/radiance-scenes/fog" fog.rad "$repo/tests/data/mist/room_view.rays" 1 -ab 1 -aa 0 -ad 512 -as 0 -av .1 .1 .1
rt_row bsdf_klems "$repo/radiance-scenes/bsdf_klems" bsdf_klems.rad "$repo/radiance-scenes/bsdf_klems/irradiance.rays" 4 -I -ab 2
rt_row bsdf_ttree "$repo/radiance-scenes/bsdf_ttree" bsdf_ttree.rad "$repo/radiance-scenes/bsdf_ttree/irradiance.rays" 4 -I -ab 2
# --- rpict: Radiance's rifs
blocks() { # A.hdr B.hdr: median block difference
  python3 - "$1" "$2" <<'PY'
import sys, struct, statistics as st
def read(f):
    data = open(f, 'rb').read()
    head, _, rest = data.partition(b'\n\n')
    line, _, px = rest.partition(b'\n')
    w = h = 0
    parts = line.split()
    h, w = int(parts[1]), int(parts[3])
    out, i = [], 0
    for y in range(h):
        row = [[0] * 4 for _ in range(w)]
        if px[i] == 2 and px[i + 1] == 2:
            i += 4
            for c in range(4):
                x = 0
                while x < w:
                    n = px[i]; i += 1
                    if n > 128:
                        n -= 128; v = px[i]; i += 1
                        for k in range(n): row[x + k][c] = v
                    else:
                        for k in range(n): row[x + k][c] = px[i + k]
                        i += n
                    x += n
        else:
            for x in range(w):
                row[x] = list(px[i:i + 4]); i += 4
        out.append([(0.265 * r + 0.670 * g + 0.065 * b) * 2.0 ** (e - 136) if e else 0.0 for r, g, b, e in row])
    return out, w, h
a, w, h = read(sys.argv[1]); b, _, _ = read(sys.argv[2])
d = []
for by in range(0, h, 8):
    for bx in range(0, w, 8):
        sa = sum(a[y][x] for y in range(by, min(by + 8, h)) for x in range(bx, min(bx + 8, w)))
        sb = sum(b[y][x] for y in range(by, min(by + 8, h)) for x in range(bx, min(bx + 8, w)))
        d.append(abs(sa - sb) / max(sb, 1e-9))
print("%.4f" % st.median(d))
PY
}
if [ -d "$renders" ]; then
  export RAYPATH="$renders:$lib"
  for rv in mirror:fish prism1:fish prism2:fish mist:def; do
    rif="${rv%%:*}" view="${rv##*:}"
    size=64
    [ "$rif" = mist ] && size=24
    inputs="$(grep "^$rif " "$repo/tests/data/pictures/scenes.txt" | cut -d' ' -f2-)"
    (cd "$renders" && eval "PATH=\"$bin:\$PATH\" \"$bin/oconv\" -f $inputs" > "$work/$rif.oct")
    opts="$(grep "^$rif $view " "$repo/tests/data/pictures/views.txt" | cut -d' ' -f3-)"
    # shellcheck disable=SC2086
    t_real=$(cd "$renders" && timed "$work/real.hdr" "$bin/rpict" $opts -x $size -y $size "$work/$rif.oct")
    # shellcheck disable=SC2086
    t_ours=$(cd "$renders" && timed "$work/ours.hdr" "$target/rpict" $opts -x $size -y $size "$work/$rif.oct")
    rows+="| $rif.rif $view, rpict | ${size}x$size | $t_real | $t_ours | $(ratio "$t_real" "$t_ours") | block median difference $(blocks "$work/ours.hdr" "$work/real.hdr") |"$'\n'
  done
else
  echo "notice: $renders is absent; the rpict rows are left out"
fi

cat > "$repo/docs/light-transport-benchmark.md" <<DOC
# Virtual sources, prisms, antimatter, mist and BSDFs: ours against real Radiance

Made by \`benches/light_transport.sh\` on $(date +%Y-%m-%d) (2 cores), best of
$reps run(s); load average when the run ended: $(cut -d' ' -f1-3 /proc/loadavg).
Real rtrace runs with \`-n 2\`, real rpict as one process; ours at its
default thread count (both cores). The script's header says what each row
runs and what its last column measures.

| case | size | real (s) | ours (s) | speed-up | results |
|---|---|---|---|---|---|
${rows}
DOC
echo "wrote docs/light-transport-benchmark.md"
cat "$repo/docs/light-transport-benchmark.md"
