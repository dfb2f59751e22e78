#!/bin/sh
# ABI checks (docs/conventions.md, "ABI").
# Usage: abi.sh SHLIB MAP BASELINE [HEADERS_DIR [HEADER...]]
# The headers (relative to HEADERS_DIR) are the library's public ones: by default libviv's,
# viv.h and viv/*.h but viv/mpi.h, which is libviv_mpi's (abi.sh ... include viv/mpi.h).
#  1. the exported functions (nm -D) and the names in the version script agree, both ways;
#  2. every function declared in the public headers is marked VIV_API and is in the map,
#     and each module's block of the map is in alphabetical order;
#  3. the SONAME is <library>.so.<MAJOR> (libviv.so.0 for the 0.x series);
#  4. abidiff against the committed baseline: incompatible changes or errors fail,
#     additions are reported and accepted.
set -u
SHLIB=${1:?usage: abi.sh SHLIB MAP BASELINE [HEADERS_DIR]}
MAP=${2:?}
BASELINE=${3:?}
HEADERS=${4:-include}
[ $# -gt 4 ] && shift 4 || set -- viv.h $(cd "$HEADERS" && ls viv/*.h | grep -v '^viv/mpi\.h$')
PUBLIC=$(for h; do printf '%s ' "$HEADERS/$h"; done)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
status=0
bad() { echo "abi: FAIL: $*"; status=1; }

# Function names in the global part of the version script (comments stripped).
sed -e 's,/\*.*\*/,,g' "$MAP" | awk '/global:/ { g = 1; next } /local:/ { g = 0 } g' |
    tr -d ' \t' | sed -n 's/^\([A-Za-z_][A-Za-z0-9_]*\);$/\1/p' | sort >"$T/map"
# Exported functions (T: text; W/i: weak or indirect functions), version suffix dropped.
nm -D --defined-only "$SHLIB" | awk '$2 ~ /^[TWi]$/ { sub(/@.*/, "", $3); print $3 }' |
    sort -u >"$T/nm"
comm -23 "$T/nm" "$T/map" >"$T/extra"
comm -13 "$T/nm" "$T/map" >"$T/missing"
[ -s "$T/extra" ] && bad "exported but not in $MAP: $(tr '\n' ' ' <"$T/extra")"
[ -s "$T/missing" ] && bad "in $MAP but not exported (missing VIV_API or definition?): $(tr '\n' ' ' <"$T/missing")"
echo "abi: $(wc -l <"$T/nm" | tr -d ' ') exported functions, $(wc -l <"$T/map" | tr -d ' ') in the map"

# Declarations in the headers: a line at column 0 naming viv_xxx( is a function declaration.
for h in $PUBLIC; do
    grep -E '^[A-Za-z_].*[ *]viv_[a-z0-9_]+\(' "$h" | grep -Ev '^(typedef|#)' |
        grep -Ev '^VIV_API ' | sed "s|^|$h: |"
done >"$T/noapi"
[ -s "$T/noapi" ] && bad "declared without VIV_API: $(cat "$T/noapi")"
cat $PUBLIC | grep -E '^VIV_API ' |
    sed -n 's/^[^(]*[ *]\(viv_[a-z0-9_]*\)(.*/\1/p' | sort -u >"$T/decl"
comm -23 "$T/decl" "$T/map" >"$T/undeclared"
[ -s "$T/undeclared" ] && bad "declared VIV_API but not in $MAP: $(tr '\n' ' ' <"$T/undeclared")"

# Each /* module */ block of the map sorted (LC_ALL=C: plain byte order).
# (A block is a module within one version node: a node opens with '{'.)
sed -e 's,^[ \t]*/\*[ \t]*\([a-z]*\)[ \t]*\*/,@\1,' "$MAP" | tr -d ' \t' |
    awk '/\{/ { node++ } /^@/ { block = "@" node ":" substr($0, 2); next }
         /^[A-Za-z_][A-Za-z0-9_]*;$/ { print block, $0 }' >"$T/blocks"
for b in $(cut -d' ' -f1 "$T/blocks" | uniq); do
    grep "^$b " "$T/blocks" | cut -d' ' -f2 >"$T/b"
    LC_ALL=C sort -c "$T/b" 2>/dev/null || bad "the ${b#@*:} block of $MAP is not in alphabetical order"
done

# SONAME from the major version in the header.
major=$(sed -n 's/^#define VIV_VERSION_MAJOR //p' "$HEADERS/viv/common.h")
soname=$(readelf -d "$SHLIB" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
lib=$(basename "$SHLIB" | sed 's/\.so.*//')
[ "$soname" = "$lib.so.$major" ] || bad "SONAME is '$soname', expected $lib.so.$major"

# abidiff exit status bits: 1 error, 2 usage error, 4 ABI change, 8 incompatible change.
if [ ! -f "$BASELINE" ]; then
    bad "no ABI baseline $BASELINE (make abi-baseline)"
else
    abidiff --headers-dir2 "$HEADERS" "$BASELINE" "$SHLIB" >"$T/diff" 2>&1
    rc=$?
    if [ $((rc & 11)) -ne 0 ]; then
        cat "$T/diff"
        bad "abidiff $BASELINE $SHLIB: exit $rc (incompatible change or error)"
    elif [ $((rc & 4)) -ne 0 ]; then
        cat "$T/diff"
        echo "abi: compatible changes (additions) against $BASELINE: accepted; make abi-baseline records them"
    else
        echo "abi: no change against $BASELINE"
    fi
fi
[ $status = 0 ] && echo "abi: ok"
exit $status
