#!/bin/sh
# The public headers as C++ (library.md: "compile cleanly as C++ too") and as strict C99,
# each on its own (self-contained), then a C++ program using the API, linked and run.
# Usage: cxx.sh [BUILD_DIR]
set -u
B=${1:-build}
CXX=${CXX:-g++}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
status=0
bad() { echo "cxx: FAIL: $*"; status=1; }

for h in viv.h $(cd include && ls viv/*.h); do
    printf '#include <%s>\n#include <%s>\n' "$h" "$h" >"$T/one.c" # twice: include guards
    cc -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude -fsyntax-only "$T/one.c" ||
        bad "$h is not self-contained C99"
    cp "$T/one.c" "$T/one.cpp"
    $CXX -std=c++11 -pedantic -Wall -Wextra -Werror -Iinclude -fsyntax-only "$T/one.cpp" ||
        bad "$h does not compile as C++11"
done

cat >"$T/prog.cpp" <<'CXX'
// A C++ host of libviv: the extern "C" guards must give C linkage.
#include <viv.h>

#include <cmath>
#include <cstdio>
#include <cstring>

int main()
{
    // Headers and library from the same release.
    if (viv_version_number() != VIV_VERSION_NUMBER) {
        std::printf("version %d, headers %d\n", viv_version_number(), VIV_VERSION_NUMBER);
        return 1;
    }
    viv_model *model = 0;
    if (viv_model_new(&model) != VIV_OK)
        return 1;
    double d = 0;
    // model.md: D = 0.0381 m by default; f_n = sqrt(h/m)/(2 pi), m = ms + ma = 7.86 kg/m.
    int ok = viv_model_get(model, "D", &d) == VIV_OK && d == 0.0381;
    double fn = 0, expect = std::sqrt(1076.0 / 7.86) / (2 * 3.14159265358979323846);
    ok = ok && viv_model_derived(model, "fn", &fn) == VIV_OK && std::fabs(fn - expect) < 1e-12;
    // An unknown name is an error that names it.
    ok = ok && viv_model_set(model, "nope", 1.0) == VIV_EINVAL &&
         std::strstr(viv_model_errmsg(model), "nope") != 0;
    viv_model_free(model);
    std::printf("cxx: libviv %s from C++: %s\n", viv_version_string(), ok ? "ok" : "FAILED");
    return ok ? 0 : 1;
}
CXX
if $CXX -std=c++11 -pedantic -Wall -Wextra -Werror -Iinclude -o "$T/prog" "$T/prog.cpp" \
    -L"$B/lib" -Wl,-rpath,"$(cd "$B/lib" && pwd)" -lviv; then
    "$T/prog" || bad "the C++ program failed"
else
    bad "the C++ program does not build"
fi
[ $status = 0 ] && echo "cxx: ok"
exit $status
