#!/bin/bash
# Regenerates the golden files of tests/rtrace_cli.rs with real Radiance 6 rtrace.
# Run from anywhere: bash tests/data/rtrace/regenerate.sh
# Needs the oracle at $ORACLE (default below); the tests themselves run offline.
set -u
cd "$(dirname "$0")"
ORACLE=${ORACLE:-/root/.cache/radiance-oracle/1.3.1/pyradiance}
export RAYPATH=.:$ORACLE/lib
RT=$ORACLE/bin/rtrace
export RTCLI_VAR="-ab 4 -lr 2" RTCLI_EMPTY="" RTCLI_NUM=7
unset RTCLI_NOPE

# One record per case: "### words", stdout, "--- stderr", stderr, "--- rc=N".
run_cases() { # file, extra word appended (or empty), stdin
    local f=$1 extra=$2
    while IFS= read -r line; do
        read -ra w <<< "$line"
        [ -n "$extra" ] && w+=("$extra")
        echo "### $line"
        "$RT" "${w[@]}" </dev/null >out.tmp 2>err.tmp; rc=$?
        grep -v '^CAPDATE=\|^GMT=' out.tmp
        echo "--- stderr"; cat err.tmp
        echo "--- rc=$rc"
    done < "$f"
    rm -f out.tmp err.tmp
}
run_cases cases.txt -defaults > cases.golden
run_cases octree_cases.txt "" > octree_cases.golden

# A scene that every test ray misses: the test double answers RayRecord::missed.
printf 'void plastic red 0 0 5 .7 .2 .1 0 0\nred sphere ball 0 0 4 0 0 100 1\n' > miss.rad
"$ORACLE/bin/oconv" miss.rad > miss.oct
"$ORACLE/bin/getinfo" < miss.oct | grep -v '^$' > miss_header.txt

# Streams: name|options|input (printf format, \n for newlines)
cat > streams.txt <<'EOS'
all_letters|-ovodVwWlLcpnNsmMrRxX~|1 2 3 0 0 -2\n0 0 0 0 0 0\n-1 .5 0 1 1 -1\n
bogus_first|-h- -oodpLwWsmMv|0 0 0 0 0 0\n1 2 3 0 0 -2\n0 0 0 0 0 0\n
trace|-ovtodw|1 2 3 0 0 -1\n
trace_only|-h- -otodw|1 2 3 0 0 -1\n
ot_alone|-ot|1 2 3 0 0 -1\n
resolution|-x 2 -y 3 -ood|0 0 0 0 0 -1\n0 0 0 0 1 -1\n1 1 1 0 0 -1\n0 0 0 0 0 0\n1 1 1 1 0 -1\n2 2 2 0 0 -1\n9 9 9 0 0 -1\n
resolution_noheader|-h- -x 2 -y 1|0 0 0 0 0 -1\n0 0 0 0 1 -1\n
y_only|-y 2 -oo|1 0 0 0 0 -1\n2 0 0 0 0 -1\n3 0 0 0 0 -1\n
early_eof|-x 2 -y 3 -h- -oo|1 0 0 0 0 -1\n2 0 0 0 0 -1\n
float_out|-faf -ovods~|1 2 3 0 0 -2\n0.1 0.2 0.3 0.3 0.4 0\n
double_out|-fad -ood|1 2 3 0 0 -2\n0.1 0.2 0.3 0.3 0.4 0\n
color_out|-fac -x 2 -y 1|1 2 3 0 0 -2\n0.1 0.2 0.3 0.3 0.4 0\n
color_out_or|-h- -fac -or|1 2 3 0 0 -2\n
quoting|-te it's -ti a"b -oo|1 2 3 0 0 -1\n
ld|-ld -ood|1 2 3 0 0 -3\n
spread|-ood|1\n2 3\n0 0 -1 4 5 6 0\n0 1\n
quotes_words|-ood|"1" '2' 3 0 0 -1\n
bad_word|-ood|1 2 3 0 0 -1\n4 5 6 0 1 0 7 8 foo 1 1 1\n
bad_word_1e|-oo|1 2 3 0 0 -1 1e 2 3 4 5 6\n
EOS
mkdir -p streams
while IFS='|' read -r name opts input; do
    read -ra w <<< "$opts"
    printf "$input" > "streams/$name.in"
    "$RT" "${w[@]}" miss.oct < "streams/$name.in" > "streams/$name.out" 2> "streams/$name.err"
    echo $? > "streams/$name.rc"
done < streams.txt
# Binary inputs
python3 - <<'EOP'
import struct
open('streams/float_in.bin','wb').write(struct.pack('<12f', 1,2,3,0,0,-2, .5,.25,0,1,0,0))
open('streams/double_in.bin','wb').write(struct.pack('<13d', 1,2,3,0,0,-2, .1,.2,.3,1,0,0, 7))
EOP
for spec in "float_in|-ffa -ood|float_in.bin" "double_in|-fda -ood|double_in.bin" "float_in_d|-ffd -ood|float_in.bin"; do
    IFS='|' read -r name opts file <<< "$spec"
    read -ra w <<< "$opts"
    "$RT" "${w[@]}" miss.oct < "streams/$file" > "streams/$name.out" 2> "streams/$name.err"
    echo $? > "streams/$name.rc"
    echo "$name|$opts|@$file" >> streams.txt.bin
done
mv streams.txt.bin streams_binary.txt

# C printf %e for a table of values (strtod then printf, compiled from C here).
cat > printf_e.c <<'EOC'
#include <stdio.h>
#include <stdlib.h>
int main(void) { char w[128]; while (scanf("%127s", w) == 1) printf("%s %e %.2e\n", w, strtod(w, 0), strtod(w, 0)); return 0; }
EOC
cc -o printf_e.tmp printf_e.c && ./printf_e.tmp < printf_e.txt > printf_e.golden; rm -f printf_e.tmp printf_e.c
echo done
