#!/bin/sh
# The public headers as C++ (docs/conventions.md: "compile as C++ too") and as strict C99,
# each on its own (self-contained), then examples/cxx_example.cpp built into BUILD_DIR/bin and run.
# Usage: cxx.sh [BUILD_DIR]
set -u
B=${1:-build}
CXX=${CXX:-g++}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
status=0
bad() { echo "cxx: FAIL: $*"; status=1; }

# viv/mpi.h (libviv_mpi) needs MPI's own header: it is checked below, through the MPI wrappers.
for h in viv.h $(cd include && ls viv/*.h | grep -v '^viv/mpi\.h$'); do
    printf '#include <%s>\n#include <%s>\n' "$h" "$h" >"$T/one.c" # twice: include guards
    cc -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude -fsyntax-only "$T/one.c" ||
        bad "$h is not self-contained C99"
    cp "$T/one.c" "$T/one.cpp"
    $CXX -std=c++11 -pedantic -Wall -Wextra -Werror -Iinclude -fsyntax-only "$T/one.cpp" ||
        bad "$h does not compile as C++11"
done

if command -v mpicc >/dev/null 2>&1; then
    printf '#include <viv/mpi.h>\n#include <viv/mpi.h>\n' >"$T/mpi.c"
    cp "$T/mpi.c" "$T/mpi.cpp"
    mpicc -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude -fsyntax-only "$T/mpi.c" ||
        bad "viv/mpi.h is not self-contained C99"
    # (without the deprecated MPI C++ bindings, which Open MPI's mpi.h pulls in by default)
    OMPI_CXX=$CXX MPICH_CXX=$CXX mpicxx -std=c++11 -pedantic -Wall -Wextra -Werror -Iinclude \
        -DOMPI_SKIP_MPICXX -DMPICH_SKIP_MPICXX \
        -fsyntax-only "$T/mpi.cpp" || bad "viv/mpi.h does not compile as C++11"
else
    echo "cxx: no mpicc: viv/mpi.h not checked"
fi

mkdir -p "$B/bin"
if $CXX -std=c++11 -pedantic -Wall -Wextra -Werror -Iinclude -o "$B/bin/cxx_example" examples/cxx_example.cpp \
    -L"$B/lib" -Wl,-rpath,"$(cd "$B/lib" && pwd)" -lviv; then
    "$B/bin/cxx_example" || bad "examples/cxx_example.cpp failed"
else
    bad "examples/cxx_example.cpp does not build"
fi
[ $status = 0 ] && echo "cxx: ok"
exit $status
