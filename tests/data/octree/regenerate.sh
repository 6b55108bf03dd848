#!/bin/sh
# Regenerate the golden octrees of tests/octree.rs with real Radiance oconv.
# Run from anywhere; writes next to this script. Each line of cases.txt is
# "output.oct oconv-arguments...", the arguments relative to this directory.
set -e
ORACLE=${ORACLE:-/root/.cache/radiance-oracle/1.3.1/pyradiance/bin}
cd "$(dirname "$0")"
# Inputs of the instance and mesh cases: the mesh of our wave.obj, that
# mesh placed many times by real xform, a truncated octree.
"$ORACLE/obj2mesh" -a wave.mat wave.obj wave.rtm
{
    echo "# Made by regenerate.sh with real xform from vol_mesh_one.rad."
    echo "void plastic w 0 0 5 .5 .5 .5 0 0"
    "$ORACLE/xform" -n ring -rx 90 -s .8 -t 1 0 0 -a 7 -rz 51.4 -i 1 -a 3 -t 0 0 1.2 vol_mesh_one.rad
    "$ORACLE/xform" -n flip -mx -rz 15 -t -3 -3 0 -a 4 -s 1.3 vol_mesh_one.rad
    echo "w sphere ball 0 0 4 .5 .5 .6 .3"
    echo "void mesh solo 7 wave.rtm -s 4 -t -8 -8 -1"
    echo "0"
    echo "0"
} | grep -v '^# /' > vol_mesh.rad
head -c 70 spheres_f.oct > vol_trunc.oct
while read -r out args; do
    [ -z "$out" ] && continue
    case "$out" in \#*) continue ;; esac
    # shellcheck disable=SC2086
    "$ORACLE/oconv" $args > "$out" 2> "$out.err" || true
done < cases.txt

# Radiance's own instance and mesh scenes (not copied here): the SHA-256 of
# real oconv's octree of each case of shared_cases.txt, with real Radiance's
# generators first on PATH for the scenes' ! commands.
SHARED=../../../../shared/radiance-tests/renders
if [ -d "$SHARED" ]; then
    tab=$(printf '\t')
    grep -v '^#' shared_cases.txt | while IFS= read -r line; do
        name=${line%%"$tab"*}
        rest=${line#*"$tab"}
        sum=$(cd "$SHARED" && IFS=$tab && set -f && set -- $rest &&
            PATH="$ORACLE:$PATH" "$ORACLE/oconv" "$@" | sha256sum)
        echo "${sum%% *} $name"
    done > shared_hashes.txt
fi
