#!/bin/sh
# The README's C example is examples/readme_example.c, byte for byte, and runs.
# Usage: readme.sh README.md examples/readme_example.c build/bin/readme_example
set -u
README=${1:?usage: readme.sh README EXAMPLE BINARY}
EXAMPLE=${2:?}
BIN=${3:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# The first ```c block of the README.
awk '/^```c$/ && !done { inside = 1; next } /^```$/ && inside { inside = 0; done = 1 } inside' \
    "$README" >"$T/block.c"
if ! cmp -s "$T/block.c" "$EXAMPLE"; then
    echo "readme: FAIL: the C example in $README differs from $EXAMPLE:"
    diff "$EXAMPLE" "$T/block.c"
    exit 1
fi
out=$("$BIN") || { echo "readme: FAIL: $BIN exited $?"; exit 1; }
# The cross-flow lock-in band of model.md: at U_r = 6.4, ay/D of order 0.2, f/f_n in 0.95..1.3.
echo "$out" | awk '{ for (i = 1; i <= NF; i++) { if ($i == "ay/D") ay = $(i + 2); if ($i == "f/f_n") f = $(i + 2) } }
    END { sub(",", "", ay); exit !(ay > 0.1 && ay < 0.4 && f > 0.95 && f < 1.3) }' ||
    { echo "readme: FAIL: unexpected output: $out"; exit 1; }
echo "readme: ok ($out)"
