#!/bin/sh
# Make sure the Debian packages libviv needs are there: install what is
# missing with apt-get (as root, or through sudo), or print the one command
# that would and stop.  Usage: deps.sh lib|test
set -u
need=""
have_header() { printf '#include <%s>\n' "$1" | ${CC:-cc} -E -x c - >/dev/null 2>&1; }
have_header gsl/gsl_rng.h || need="$need libgsl-dev"
if [ "${1:-lib}" = test ]; then
    printf '#include <stdarg.h>\n#include <stddef.h>\n#include <setjmp.h>\n#include <stdint.h>\n#include <cmocka.h>\n' |
        ${CC:-cc} -E -x c - >/dev/null 2>&1 || need="$need libcmocka-dev"
    command -v abidiff >/dev/null 2>&1 || need="$need abigail-tools"
    command -v valgrind >/dev/null 2>&1 || need="$need valgrind"
    command -v clang >/dev/null 2>&1 || need="$need clang"
    command -v c++ >/dev/null 2>&1 || need="$need g++"
    command -v cmake >/dev/null 2>&1 || need="$need cmake"
    command -v pkg-config >/dev/null 2>&1 || need="$need pkg-config"
fi
[ -z "$need" ] && exit 0
cmd="apt-get update && apt-get install -y$need"
if [ "$(id -u)" = 0 ]; then
    echo "deps: installing$need"
    sh -c "DEBIAN_FRONTEND=noninteractive $cmd" >/dev/null && exit 0
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    echo "deps: installing$need (sudo)"
    sudo sh -c "DEBIAN_FRONTEND=noninteractive $cmd" >/dev/null && exit 0
fi
echo "libviv needs:$need. Install them with:  sudo sh -c '$cmd'" >&2
exit 1
