#!/bin/bash
# Record what real Radiance prints for every line of cases.txt into
# expected/NNN.{cmd,out,err,rc}. Runs the oracle by its full path (its bin
# folder first on PATH, so scenes' "!xform"/"!genbox"/"!genprism" lines run
# real ones too) from this folder, as tests/generators.rs runs ours.
set -u
here=$(cd "$(dirname "$0")" && pwd)
oracle=${RADIANCE_ORACLE_BIN:-/root/.cache/radiance-oracle/1.3.1/pyradiance/bin}
if [ ! -x "$oracle/xform" ]; then
    echo "regenerate.sh: no real Radiance in $oracle" >&2
    exit 1
fi
cd "$here"
rm -rf expected
mkdir expected
n=0
while IFS= read -r line; do
    case "$line" in ''|'#'*) continue ;; esac
    id=$(printf '%03d' "$n")
    printf '%s\n' "$line" > "expected/$id.cmd"
    # The tool is called by its name so it prints that name (argv[0]).
    (
        export PATH="$oracle:$PATH" RAYPATH=.
        eval "$line" > "expected/$id.out" 2> "expected/$id.err" < /dev/null
        echo $? > "expected/$id.rc"
    )
    # A redirection in the line itself replaces /dev/null above.
    n=$((n + 1))
done < cases.txt
echo "regenerate.sh: $n cases recorded in $here/expected"
