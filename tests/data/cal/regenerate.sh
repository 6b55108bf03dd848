#!/bin/sh
# Regenerate expressions.txt from expressions.in with the real Radiance 6
# (the oracle), called by full path.  Output: mode<TAB>expression<TAB>value,
# value "error" when the oracle exits with an error.
set -u
ORACLE=${ORACLE:-/root/.cache/radiance-oracle/1.3.1/pyradiance}
B=$ORACLE/bin
export RAYPATH=.:$ORACLE/lib
cd "$(dirname "$0")"
out=expressions.txt
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: > "$out.new"
grep -v '^#' expressions.in | grep -v '^t	' | while IFS='	' read -r mode expr; do
	case "$expr" in
		*'$1'*) e="$expr" ;;
		*) e="\$1=$expr" ;;
	esac
	case "$mode" in
		n) v=$("$B/rcalc" -n -e "$e" 2>/dev/null) ;;
		f) v=$("$B/rcalc" -e "$e" -n 2>/dev/null) ;;
		r) v=$("$B/rcalc" -n -f rayinit.cal -e "$e" 2>/dev/null) ;;
	esac
	[ $? -eq 0 ] || v=error
	printf '%s\t%s\t%s\n' "$mode" "$expr" "$v" >> "$out.new"
done
# Renderer library (erf, noise, arg): one glow polygon whose brightfunc
# selects expression k at x = k - 0.5; one ray per expression.
grep '^t	' expressions.in | cut -f2 > "$tmp/t.txt"
{
	printf 'v = select(floor(Px)+1'
	while IFS= read -r expr; do printf ',\n\t%s' "$expr"; done < "$tmp/t.txt"
	printf ');\n'
} > "$tmp/t.cal"
n=$(wc -l < "$tmp/t.txt")
cat > "$tmp/t.rad" <<RAD
void brightfunc p 2 v t.cal 0 2 0.25 7
p glow g 0 0 4 1 1 1 0
g polygon floor 0 0 12 0 0 0  $n 0 0  $n 1 0  0 1 0
RAD
(cd "$tmp" && "$B/oconv" t.rad > t.oct) || exit 1
awk '{ printf "%.3f 0.5 1 0 0 -1\n", NR - 0.5 }' "$tmp/t.txt" |
	(cd "$tmp" && RAYPATH=.:$ORACLE/lib "$B/rtrace" -h -w -ab 0 t.oct) |
	cut -f1 > "$tmp/t.val"
paste "$tmp/t.txt" "$tmp/t.val" | sed 's/^/t\t/' >> "$out.new"
mv "$out.new" "$out"
wc -l "$out"
