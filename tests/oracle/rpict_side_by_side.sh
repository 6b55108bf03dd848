#!/usr/bin/env bash
# Pictures for docs/rpict.md: each of our scenes with a view (and the Cornell
# box of ../shared) rendered at rpict's default settings with -ab 1 by real
# rpict (left) and ours (right), side by side, written as
# docs/pictures/NAME-ab1.png. Real pcompos joins them, real pcond maps one
# tone curve over both halves, real ra_ppm makes 8-bit pixels and a
# few lines of Python write the PNG.
#
#   tests/oracle/rpict_side_by_side.sh [RES]   (default 200)
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
. "$repo/tests/oracle/oracle-bin.sh"
res="${1:-200}"
(cd "$repo" && cargo build --release --quiet --bin rpict)
ours="${CARGO_TARGET_DIR:-$repo/target}/release/rpict"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
out="$repo/docs/pictures"
mkdir -p "$out"
render() { # name dir radfile viewfile
  local name=$1 dir=$2 rad=$3 vf=$4 extra=""
  [ -f "$dir/rtrace.opt" ] && extra="$(cat "$dir/rtrace.opt")"
  (cd "$dir" && PATH="$bin:$PATH" "$bin/oconv" -f "$rad") > "$work/$name.oct"
  (cd "$dir" && "$bin/rpict" -vf "$vf" -x "$res" -y "$res" -ab 1 $extra "$work/$name.oct") > "$work/real.hdr"
  (cd "$dir" && "$ours" -vf "$vf" -x "$res" -y "$res" -ab 1 $extra "$work/$name.oct") > "$work/ours.hdr"
  local w
  w=$("$bin/getinfo" -d < "$work/real.hdr" | awk '{print $4}')
  "$bin/pcompos" "$work/real.hdr" 0 0 "$work/ours.hdr" "$w" 0 > "$work/both.hdr"
  PATH="$bin:$PATH" "$bin/pcond" "$work/both.hdr" > "$work/both_e.hdr"
  "$bin/ra_ppm" "$work/both_e.hdr" > "$work/both.ppm"
  python3 - "$work/both.ppm" "$out/$name-ab1.png" <<'PY'
import struct, sys, zlib
data = open(sys.argv[1], 'rb').read()
fields, pos = [], 0
while len(fields) < 4:  # P6 width height maxval, with comments
    while data[pos:pos + 1].isspace():
        pos += 1
    if data[pos:pos + 1] == b'#':
        pos = data.index(b'\n', pos) + 1
        continue
    end = pos
    while not data[end:end + 1].isspace():
        end += 1
    fields.append(data[pos:end])
    pos = end
pos += 1
w, h = int(fields[1]), int(fields[2])
rows = b''.join(b'\0' + data[pos + y * w * 3: pos + (y + 1) * w * 3] for y in range(h))
def chunk(t, d):
    return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0)) \
    + chunk(b'IDAT', zlib.compress(rows, 9)) + chunk(b'IEND', b'')
open(sys.argv[2], 'wb').write(png)
PY
  echo "wrote docs/pictures/$name-ab1.png"
}
for dir in "$repo"/radiance-scenes/*/; do
  dir=${dir%/}
  [ -f "$dir/view.vf" ] || continue
  rad=scene.rad
  [ -f "$dir/$rad" ] || rad=$(cd "$dir" && ls *.rad | head -1)
  render "$(basename "$dir")" "$dir" "$rad" "$dir/view.vf"
done
cornell="$repo/../shared/radiance-tests/cornell_box"
if [ -f "$cornell/cornell.rad" ]; then
  render cornell "$cornell" cornell.rad "$cornell/cornell.vf"
else
  echo "notice: $cornell is absent; no Cornell box picture" >&2
fi
