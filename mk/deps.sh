#!/bin/sh
# Make sure the Debian packages libviv needs are there: install what is
# missing with apt-get (as root, or through sudo), or print the one command
# that would and stop.  Usage: deps.sh lib|test|demo
#   lib   what the build needs (GSL)
#   test  what make check needs besides (cmocka, abigail-tools, valgrind, clang, gfortran, ...)
#   demo  gnuplot for the study's plots: optional, never fails
set -u
mode=${1:-lib}
need=""
have_header() { printf '#include <%s>\n' "$1" | ${CC:-cc} -E -x c - >/dev/null 2>&1; }
need_cmd() { command -v "$1" >/dev/null 2>&1 || need="$need $2"; }
case $mode in
lib)
    need_cmd "${CC:-cc}" build-essential
    have_header gsl/gsl_rng.h || need="$need libgsl-dev"
    ;;
test)
    printf '#include <stdarg.h>\n#include <stddef.h>\n#include <setjmp.h>\n#include <stdint.h>\n#include <cmocka.h>\n' |
        ${CC:-cc} -E -x c - >/dev/null 2>&1 || need="$need libcmocka-dev"
    need_cmd abidiff abigail-tools
    need_cmd valgrind valgrind
    need_cmd clang clang
    # clang's OpenMP runtime is a separate package.
    command -v clang >/dev/null 2>&1 && ! printf 'int main(void) { return 0; }\n' |
        clang -fopenmp -x c - -o /dev/null 2>/dev/null && need="$need libomp-dev"
    need_cmd g++ g++
    need_cmd gfortran gfortran
    need_cmd cmake cmake
    need_cmd pkg-config pkg-config
    need_cmd groff groff-base
    need_cmd readelf binutils
    need_cmd doxygen doxygen
    ;;
demo)
    need_cmd gnuplot gnuplot-nox
    ;;
esac
[ -z "$need" ] && exit 0
cmd="apt-get update && apt-get install -y --no-install-recommends$need"
if [ "$(id -u)" = 0 ]; then
    echo "deps: installing$need"
    sh -c "DEBIAN_FRONTEND=noninteractive $cmd" >/dev/null && exit 0
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    echo "deps: installing$need (sudo)"
    sudo sh -c "DEBIAN_FRONTEND=noninteractive $cmd" >/dev/null && exit 0
fi
if [ "$mode" = demo ]; then
    echo "deps: gnuplot is not installed and cannot be installed here: the plots will be skipped" >&2
    echo "      (to get them: sudo sh -c '$cmd')" >&2
    exit 0
fi
echo "libviv needs:$need. Install them with:  sudo sh -c '$cmd'" >&2
exit 1
