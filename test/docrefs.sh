#!/bin/sh
# Every *.md file that the code cites exists in the repository (docs/conventions.md).
# Usage: docrefs.sh [SOURCE_ROOT]   (default: the current directory)
#
# Scans lib/, include/, test/ and examples/ for words ending in ".md".  A cited path
# with a directory (docs/sgc.md) must exist as written, from the root; a bare name
# (README.md, sgc.md) must exist in docs/ or the root.  Fails, listing each missing
# name with the file and line that cites it.
ROOT=${1:-.}
cd "$ROOT" || exit 2

# Files the programs write, not files of the repository: cited as output, never
# looked up.  One name per line.
#   index.md   the report `viv study` writes into its output directory
OUTPUT_NAMES='index.md'

T=$(mktemp -d "${TMPDIR:-/tmp}/docrefs.XXXXXX") || exit 2
trap 'rm -rf "$T"' EXIT

# FILE:LINE:NAME for every cited name (this script's own list aside).
grep -rnoE '[A-Za-z0-9_./-]*[A-Za-z0-9_-]\.md\b' lib include test examples |
    grep -v '^test/docrefs\.sh:' >"$T/cited"

missing=0
checked=0
while IFS= read -r hit; do
    where=${hit%:*}
    name=${hit##*:}
    name=${name#./}
    # an output name, in whatever directory it is written ($S/index.md, DIR/index.md)
    if printf '%s\n' "$OUTPUT_NAMES" | grep -qxF "${name##*/}"; then
        continue
    fi
    checked=$((checked + 1))
    case $name in
    */*) [ -f "$name" ] && continue ;;
    *) [ -f "docs/$name" ] || [ -f "$name" ] && continue ;;
    esac
    echo "docrefs: $where cites $name, which is not in the repository" >&2
    missing=$((missing + 1))
done <"$T/cited"

if [ "$missing" -gt 0 ]; then
    echo "docrefs: $missing of $checked citations name a missing file" >&2
    exit 1
fi
echo "docrefs: all $checked citations of .md files name files of the repository"
