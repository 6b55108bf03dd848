#!/bin/bash
# Regenerate the goldens of tests/checkbsdf.rs from real checkBSDF: for
# each case of cases.txt, NAME.out (standard output) and NAME.err
# (standard error, then "exit N"), run in the case's directory with
# RAYPATH=. . Needs $RADIANCE_BIN (eval "$(bash ../../../../shared/tools/radiance-oracle --env)");
# the blinds20c case needs ../shared/radiance-tests (beside the worktree).
set -e
here=$(cd "$(dirname "$0")" && pwd)
: "${RADIANCE_BIN:?set RADIANCE_BIN}"
renders=$here/../../../../shared/radiance-tests/renders
broken=$(mktemp -d)
trap 'rm -rf "$broken"' EXIT
sed 's/<IncidentDataStructure>Columns</<IncidentDataStructure></' "$here/../bsdf/glaze_q.xml" > "$broken/no_structure.xml"
grep -v '^#' "$here/cases.txt" | while IFS=$'\t' read -r name dir args; do
	case $dir in
	bsdf) d=$here/../bsdf ;;
	renders) d=$renders ;;
	broken) d=$broken ;;
	esac
	if [ ! -d "$d" ]; then echo "skip $name: no $d" >&2; continue; fi
	# shellcheck disable=SC2086
	(cd "$d" && RAYPATH=. "$RADIANCE_BIN/checkBSDF" $args > "$here/$name.out" 2> "$here/$name.err"; echo "exit $?" >> "$here/$name.err") || true
	# The program's name in the usage message is the one it was run by.
	sed -i "s|$RADIANCE_BIN/checkBSDF|checkBSDF|" "$here/$name.err"
done
