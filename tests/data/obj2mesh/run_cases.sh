# Sourced by obj2mesh/regenerate.sh and obj2rad/regenerate.sh:
# run_cases TOOL EXT WORK records, for each case of ./cases.txt
# (name | stdin or - | arguments), real TOOL's output (golden/NAME.EXT, or
# .EXT.gz when large), messages (NAME.err) and exit code (NAME.rc), running
# it as argv[0] TOOL in WORK with RAYPATH=.
run_cases() {
    tool=$1 ext=$2 work=$3
    mkdir -p golden
    grep -v '^#' cases.txt | while IFS='|' read -r name input args; do
        name=$(echo $name); input=$(echo $input)
        [ -n "$name" ] || continue
        if [ "$input" = "-" ]; then input=/dev/null; else input="$work/$input"; fi
        set +e
        (cd "$work" && RAYPATH=. bash -c "exec -a $tool \"$RADIANCE_BIN/$tool\" $args" < "$input" > out 2> err; echo $? > rc)
        set -e
        rm -f "golden/$name.$ext" "golden/$name.$ext.gz"
        if [ "$(wc -c < "$work/out")" -gt 100000 ]; then
            gzip -9nc "$work/out" > "golden/$name.$ext.gz"
        else
            cp "$work/out" "golden/$name.$ext"
        fi
        cp "$work/err" "golden/$name.err"
        cp "$work/rc" "golden/$name.rc"
    done
    ls golden | wc -l
}
