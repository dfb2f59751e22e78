# libviv — one plain GNU make file.
#
#   make               library (shared + static) and build/bin/viv
#   make check         the tests of every change (its measured time: docs/report-check-times.md;
#                      it runs its targets in parallel itself, with -Werror): unit, CLI,
#                      study --quick, README/tutorial, examples, install, ABI, C++, citations,
#                      Fortran, Python, riser, docs, clang, the fast tier under ASan+UBSan and
#                      TSan, the allocation-failure runs, the fuzz corpus, a smoke run of
#                      valgrind
#   make check-slow    the heavy tiers in full: the slow tier natively, under ASan+UBSan and
#                      TSan, every test program under valgrind, the riser's convergence
#                      (.ci/run runs check, check-slow, demo, demo-riser and docs)
#   make fuzz          each libFuzzer harness of test/fuzz/ for FUZZ_SECONDS (60)
#   make demo          the seed study into out/study/
#   make demo-screen   the same with figure 8 screened too (--screen) into out/study-screen/
#   make demo-riser    the Delta Flume riser's nine cases into out/riser/
#   make demo-riser-calibration   the wake model calibrated on five Delta Flume cases, all nine
#                      predicted, into out/riser-calibration/ (RCAL_NP=2: under mpirun)
#   make demo-validation  the line host's blind runs (NDP, SJTU catenary, Delta Flume) into
#                      out/validation/ (VALIDATION_NP=2: under mpirun, line-mpi --batch)
#   make demo-line-calibration  the Delta Flume calibration carried to the NDP riser, NDP
#                      calibrated with a model-error term, one wake or two, every speed and
#                      the catenary predicted, into out/line-calibration/ (LCAL_NP=2: mpirun)
#   make bench         benchmarks: the integrator against GSL, the strips against one
#                      integrator per strip, the Python binding against C callers
#                      (bench-python); with MPI, libviv_mpi at 1 and 2 ranks (bench-mpi)
#   make scaling       the scaling evidence (docs/scaling.md): measured task costs through
#                      a schedule simulator at 1 ... 1024 ranks
#   make docs          API reference (Doxygen) into build/docs/; fails on a warning (an
#                      undocumented public symbol is one); docs/index.md maps the pages
#   make install PREFIX=/usr/local DESTDIR= [LIBDIR= BINDIR= INCDIR= MANDIR= PYDIR=]
#   make uninstall
#   make OPENMP=0      build without OpenMP
#
# The user's CC, CPPFLAGS, CFLAGS, LDFLAGS and LDLIBS are honoured (GNU conventions): the
# flags the build needs live in VIV_* variables and come first, the user's last, so that
# `make CFLAGS=-O0` replaces the default -O2 -g and overrides anything before it.  A change of
# compiler or flags rebuilds everything ($(B)/flags).  Warnings are errors under WERROR=1,
# which make check and CI set; a plain make leaves them warnings, so that a newer compiler's
# new warning cannot break a user's build.

VERSION_MAJOR := $(shell sed -n 's/^\#define VIV_VERSION_MAJOR //p' include/viv/common.h)
VERSION_MINOR := $(shell sed -n 's/^\#define VIV_VERSION_MINOR //p' include/viv/common.h)
VERSION_PATCH := $(shell sed -n 's/^\#define VIV_VERSION_PATCH //p' include/viv/common.h)
VERSION := $(VERSION_MAJOR).$(VERSION_MINOR).$(VERSION_PATCH)

CC ?= cc
CFLAGS ?= -O2 -g
PREFIX ?= /usr/local
DESTDIR ?=
OPENMP ?= 1
WERROR ?= 0
B ?= build
# The MPI compiler wrapper (mk/mpi.mk), in the flags stamp with the compiler.
MPICC ?= mpicc

VIV_WARN = -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
    $(if $(filter 1,$(WERROR)),-Werror)
ifeq ($(OPENMP),1)
OMPFLAGS := -fopenmp
# The OpenMP runtime a static link needs (pkg-config --static): gcc's or clang's.
OMPLIB := $(if $(findstring clang,$(shell $(CC) --version 2>/dev/null)),-lomp,-lgomp)
else
OMPFLAGS := -Wno-unknown-pragmas
endif
# Ours first: -Iinclude before a user's -I/usr/local/include, where an older viv.h may be.
VIV_CPPFLAGS := -D_POSIX_C_SOURCE=200809L -Iinclude
VIV_CFLAGS = -std=c99 $(VIV_WARN) $(OMPFLAGS)
# -MMD -MP: each compile writes the headers it read into a .d file beside its output
# (included at the end), so an object is rebuilt exactly when one of its headers changes.
DEPFLAGS := -MMD -MP
COMPILE = $(CC) $(VIV_CPPFLAGS) $(CPPFLAGS) $(VIV_CFLAGS) $(DEPFLAGS)
# Linking takes CFLAGS too (-flto, -fsanitize=... must reach the link).
LINK = $(CC) $(OMPFLAGS) $(CFLAGS) $(LDFLAGS)
LDLIBS_LIB := -lgsl -lgslcblas -lm

# $(B)/flags holds the compiler and the user's flags of the last build; it is rewritten
# only when they change, and everything built depends on it, so `make CFLAGS=-O0` after a
# plain make recompiles.  WERROR is not in it: it changes no output.
BUILD_FLAGS := $(CC) | $(MPICC) | $(CPPFLAGS) | $(CFLAGS) | $(LDFLAGS) | $(LDLIBS) | OPENMP=$(OPENMP)
# (Not under make clean, nor make -n, which must change nothing.)
ifeq ($(filter clean,$(MAKECMDGOALS))$(findstring n,$(firstword -$(MAKEFLAGS))),)
QUOTED_FLAGS := '$(subst ','\'',$(BUILD_FLAGS))'
$(shell mkdir -p $(B) && [ "$$(cat $(B)/flags 2>/dev/null)" = $(QUOTED_FLAGS) ] || \
    printf '%s\n' $(QUOTED_FLAGS) >$(B)/flags)
endif
FLAGS_STAMP := $(B)/flags

# lib/mpi/ is libviv_mpi's (mk/mpi.mk): libviv has no MPI in it.
LIB_SRC := $(sort $(filter-out lib/mpi/%,$(wildcard lib/*/*.c)))
LIB_OBJ := $(LIB_SRC:%.c=$(B)/obj/%.o)
SONAME := libviv.so.$(VERSION_MAJOR)
SHLIB := $(B)/lib/libviv.so.$(VERSION)
STLIB := $(B)/lib/libviv.a

TEST_SRC := $(sort $(wildcard test/test_*.c))
TEST_BIN := $(TEST_SRC:test/%.c=$(B)/test/%)
# bench_mpi.c needs MPI: mk/mpi.mk builds it (make bench-mpi).
BENCH_SRC := $(sort $(filter-out test/bench/bench_mpi.c,$(wildcard test/bench/bench_*.c)))
BENCH_BIN := $(BENCH_SRC:test/bench/%.c=$(B)/bench/%)
# examples/<name>.c, each one program over the public API (run by make check-examples).
EXAMPLE_PROGS := readme_example sweep forward_uq calibrate consumer taut_string
EXAMPLES := $(B)/bin/viv $(addprefix $(B)/bin/,$(EXAMPLE_PROGS))

.PHONY: all tests deps-lib deps-test check check-slow check-docrefs check-fortran check-riser \
        fortran-module check-fortran-module \
        check-riser-slow demo-riser check-unit check-unit-slow check-fast \
        check-cli check-mpi-cli \
        check-study check-abi check-install check-cxx check-readme check-examples check-python \
        check-sanitize check-sanitize-slow check-sanitize-serial check-tsan check-tsan-slow \
        check-valgrind check-valgrind-smoke check-clang demo demo-screen \
        bench docs install uninstall abi-baseline clean deps deps-demo

# make all is the rule at the end of this file, after every section (mk/mpi.mk's too) has
# named its products: a rule's prerequisites are expanded where it is read.
.DEFAULT_GOAL := all

# ---------------------------------------------------------------- library
$(B)/obj/lib/%.o: lib/%.c $(FLAGS_STAMP) | deps-lib
	@mkdir -p $(dir $@)
	$(COMPILE) -fPIC -fvisibility=hidden -DVIV_BUILDING_LIBRARY -Ilib $(CFLAGS) -c $< -o $@

$(SHLIB): $(LIB_OBJ) lib/libviv.map
	@mkdir -p $(dir $@)
	$(LINK) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=lib/libviv.map -Wl,--no-undefined \
	    -o $@ $(LIB_OBJ) $(LDLIBS_LIB) $(LDLIBS)
	ln -sf libviv.so.$(VERSION) $(B)/lib/$(SONAME)
	ln -sf $(SONAME) $(B)/lib/libviv.so

$(STLIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $(LIB_OBJ)

# Examples, tests and benchmarks link the shared library with an absolute rpath into
# $(B)/lib: they are never installed.
LINK_VIV := -L$(B)/lib -Wl,-rpath,$(abspath $(B)/lib) -lviv $(OMPFLAGS) $(LDLIBS_LIB)

# The programs' support layer, examples/common/ (docs/conventions.md, "Programs"): messages
# and exit codes, the option parser, CSV numbers, gnuplot, the clocks, outputs through the
# library's atomic writer (viv_file_*) and the layer over MPI, one archive.  A program
# compiles with $(PROG_CPPFLAGS) (#include "common/msg.h") and links $(PC_LIB) before
# libviv; its MPI build links $(PC_MPI_LIB) (mk/mpi.mk), the same sources with -DPC_MPI.
PC_SRC := $(sort $(wildcard examples/common/*.c))
PC_OBJ := $(PC_SRC:%.c=$(B)/obj/%.o)
PC_LIB := $(B)/obj/examples/common/libpc.a
PROG_CPPFLAGS := -Iexamples

$(B)/obj/examples/common/%.o: examples/common/%.c $(FLAGS_STAMP) | deps-lib
	@mkdir -p $(dir $@)
	$(COMPILE) $(PROG_CPPFLAGS) $(CFLAGS) -c $< -o $@

$(PC_LIB): $(PC_OBJ)
	rm -f $@ && ar rcs $@ $(PC_OBJ)

# The viv tool: examples/viv/ (commands) and examples/viv/study/ (the seed study), one object
# per source file, over the support layer.
VIV_SRC := $(sort $(wildcard examples/viv/*.c examples/viv/study/*.c))
VIV_OBJ := $(VIV_SRC:%.c=$(B)/obj/%.o)

$(B)/obj/examples/viv/%.o: examples/viv/%.c $(FLAGS_STAMP) | deps-lib
	@mkdir -p $(dir $@)
	$(COMPILE) $(PROG_CPPFLAGS) -Iexamples/viv -Iexamples/viv/study $(CFLAGS) -c $< -o $@

# viv finds libviv through an rpath relative to itself: $(B)/bin -> $(B)/lib is ../lib, as is
# the default BINDIR -> LIBDIR ($(PREFIX)/bin -> $(PREFIX)/lib), so the one link serves both
# and make install copies it (see install for another LIBDIR).
VIV_RPATH = -Wl,-rpath,'$$ORIGIN/../lib'
$(B)/bin/viv: $(VIV_OBJ) $(PC_LIB) $(SHLIB)
	@mkdir -p $(dir $@)
	$(LINK) $(VIV_RPATH) -o $@ $(VIV_OBJ) $(PC_LIB) -L$(B)/lib -lviv $(LDLIBS_LIB) $(LDLIBS)

# The examples (the README's among them), each from its one source file.
$(addprefix $(B)/bin/,$(EXAMPLE_PROGS)): $(B)/bin/%: examples/%.c $(SHLIB) $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(COMPILE) $(CFLAGS) $(LDFLAGS) -o $@ $< $(LINK_VIV) $(LDLIBS)

# ------------------------------------------------------------------ tests
# Each test/test_<module>.c is one cmocka program, run by test/run.sh in a temporary
# directory of its own (its cwd and TMPDIR), so that tests writing files never meet under
# make -j.  VIV_TEST_TIER (test/testutil.h): fast skips the heavy model-in-the-loop cases
# (under sanitizers and valgrind), unset runs them (make check), slow adds the slow-only
# sizes (make check-slow).
$(B)/test/%: test/%.c $(SHLIB) $(FLAGS_STAMP) | deps-test
	@mkdir -p $(dir $@)
	$(COMPILE) -Itest $(CFLAGS) $(LDFLAGS) -o $@ $< $(LINK_VIV) -lcmocka $(LDLIBS)

# --------------------------------------------- tests linked against libviv.a
# A test that calls a hidden vivp_ internal (the allocation-failure hook
# vivp_alloc_fail_at, lib/common/internal.h) links the static library, where
# hidden symbols still resolve; it is otherwise a test program like the others
# (check-unit, check-fast, check-valgrind run it).
STATIC_TESTS := $(B)/test/test_response_faults $(B)/test/test_stats
$(STATIC_TESTS): $(B)/test/%: test/%.c $(STLIB) $(FLAGS_STAMP) | deps-test
	@mkdir -p $(dir $@)
	$(COMPILE) -Itest -Ilib $(CFLAGS) $(LDFLAGS) -o $@ $< $(STLIB) $(OMPFLAGS) $(LDLIBS_LIB) \
	    -lcmocka $(LDLIBS)

$(B)/bench/%: test/bench/%.c $(SHLIB) $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(COMPILE) -Itest/bench $(CFLAGS) $(LDFLAGS) -o $@ $< $(LINK_VIV) $(LDLIBS)

# test_oom (allocation failures, docs/conventions.md "Test tiers") links the static library, to
# reach the test-only hook vivp_alloc_fail_at, which the shared library does not export, and the
# programs' support layer (examples/common/msg.c), to check how a program maps an allocation
# failure to its exit status.
$(B)/test/test_oom: test/test_oom.c $(STLIB) $(PC_LIB) $(FLAGS_STAMP) | deps-test
	@mkdir -p $(dir $@)
	$(COMPILE) -Itest $(PROG_CPPFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $< $(PC_LIB) $(STLIB) \
	    $(OMPFLAGS) $(LDLIBS_LIB) -lcmocka $(LDLIBS)

tests: $(TEST_BIN)

# One make target per test program and tier, so that make -j runs them side by side:
# unit-test_sgc runs build/test/test_sgc, fast-..., slow-..., valgrind-... likewise.
TEST_NAMES := $(TEST_BIN:$(B)/test/%=%)
VALGRIND := valgrind -q --error-exitcode=3 --leak-check=full \
    --errors-for-leak-kinds=definite,indirect
.PHONY: $(foreach t,unit fast slow valgrind,$(addprefix $(t)-,$(TEST_NAMES)))
$(addprefix unit-,$(TEST_NAMES)): unit-%: $(B)/test/%
	@sh test/run.sh $<
$(addprefix fast-,$(TEST_NAMES)): fast-%: $(B)/test/%
	@VIV_TEST_TIER=fast sh test/run.sh $<
$(addprefix slow-,$(TEST_NAMES)): slow-%: $(B)/test/%
	@VIV_TEST_TIER=slow sh test/run.sh $<
$(addprefix valgrind-,$(TEST_NAMES)): valgrind-%: $(B)/test/%
	@VIV_TEST_TIER=fast sh test/run.sh $(VALGRIND) $<

check-unit: $(addprefix unit-,$(TEST_NAMES))
check-unit-slow: $(addprefix slow-,$(TEST_NAMES))
check-fast: $(addprefix fast-,$(TEST_NAMES))
check-valgrind: $(addprefix valgrind-,$(TEST_NAMES))
# The smoke run of valgrind: three programs that between them run the integrator, the
# response, the model, the statistics and the handles' error paths in a few seconds under
# valgrind.
VALGRIND_SMOKE := test_integrate test_model test_stats
check-valgrind-smoke: $(addprefix valgrind-,$(VALGRIND_SMOKE))

check-cli: $(B)/bin/viv
	sh test/cli.sh $(B)/bin/viv

# viv study --quick end to end (the sanitizer build runs it too, in cli.sh): the smoke run
# of make demo.
check-study: $(B)/bin/viv
	sh test/study.sh $(B)/bin/viv

# Every .md file that lib, include, test and examples cite is in the repository; docs/index.md
# maps every page of docs/, and no link of the README or a page is broken.
check-docrefs:
	sh test/docrefs.sh

# The Fortran binding (include/viv/viv.f90, docs/fortran.md), a few seconds: built with
# gfortran against a staged install, its interfaces checked against the C prototypes and
# by a C/Fortran round trip, and examples/fortran/taut_string.f90 run through pkg-config.
check-fortran: all deps-test
	sh test/fortran.sh $(B)

# The Fortran module is generated from the headers (mk/gen_fortran.py, docs/fortran.md):
# fortran-module rewrites it, check-fortran-module fails when the committed one is stale.
FORTRAN_GEN := /usr/bin/python3 mk/gen_fortran.py
fortran-module:
	$(FORTRAN_GEN) include/viv/viv.f90
check-fortran-module: deps-test
	@$(FORTRAN_GEN) | cmp -s - include/viv/viv.f90 || { echo "check-fortran-module:" \
	    "include/viv/viv.f90 is not what mk/gen_fortran.py makes of the headers: make" \
	    "fortran-module" >&2; exit 1; }
	@echo "fortran-module: include/viv/viv.f90 is the generator's output"

# The Python binding (lib/python/viv, docs/python.md): its pytest tests (test/python/) with
# Debian's interpreter, against this build's library and C tool (its time: docs/report-python.md).
PYTHON ?= /usr/bin/python3
PY_ENV = PYTHONPATH=$(abspath lib/python) VIV_LIBRARY=$(abspath $(B)/lib/$(SONAME)) \
    VIV_BUILD=$(abspath $(B)) PYTHONDONTWRITEBYTECODE=1
check-python: all deps-test
	$(PY_ENV) $(PYTHON) -m pytest -q -p no:cacheprovider test/python

# examples/line/calibration/ (docs/line-calibration.md): the Delta Flume calibration carried to
# the NDP riser, the calibration with a model-error term, one wake or two, the prediction of
# every NDP speed and of the catenary -- Python over the binding, the line host and the riser.
# demo-line-calibration writes out/line-calibration/ (LCAL_NP=2: the line host's runs under
# mpirun -n 2 line-mpi --batch); check-line-calibration runs --quick (a synthetic truth).
LCAL_NP ?=
.PHONY: demo-line-calibration check-line-calibration
demo-line-calibration: all deps-test deps-demo $(if $(LCAL_NP),$(B)/bin/line-mpi)
	$(PY_ENV) $(PYTHON) examples/line/calibration/lcal.py --bin $(B)/bin \
	    --out out/line-calibration $(if $(LCAL_NP),--np $(LCAL_NP))

check-line-calibration: all deps-test
	$(PY_ENV) sh test/line-calibration.sh $(B)/bin $(PYTHON)

check-readme: all
	sh test/readme.sh README.md examples/readme_example.c $(B)/bin/readme_example docs/tutorial.md $(B)

check-examples: $(EXAMPLES)
	sh test/examples.sh $(B)

check-abi: $(SHLIB)
	sh test/abi.sh $(SHLIB) lib/libviv.map abi/libviv.abi include

# The ABI baseline check-abi compares against (commit it after a deliberate change).
abi-baseline: $(SHLIB)
	@mkdir -p abi
	abidw --no-corpus-path --headers-dir include --out-file abi/libviv.abi $(SHLIB)

check-cxx: $(SHLIB)
	sh test/cxx.sh $(B)

check-install: all
	sh test/install.sh $(B)

# Everything (library, tools, tests) again with clang, warnings as errors.
check-clang:
	+$(MAKE) --no-print-directory B=$(B)/clang CC=clang WERROR=1 all tests

# ------------------------------------------------------------ sanitizers over threaded code
# check-sanitize (make check): the fast tier again, built with ASan + UBSan with OpenMP on
# (gcc's libgomp, which ASan handles), so the threaded paths -- parallel sweep, chains,
# collocation, strips -- are sanitized too, and the CLI tests on the instrumented viv.
# test_oom's allocation-failure runs are in the fast tier: LeakSanitizer checks that none
# of them leaks.  The user's flags come first, the sanitizer's after them.
# check-sanitize-slow (make check-slow): the same build, every test program in the slow
# tier; check-sanitize-serial: the fast tier of the OPENMP=0 build under ASan + UBSan.
SANITIZE := -fsanitize=address,undefined -fno-sanitize-recover=all
MAKE_ASAN = +$(MAKE) --no-print-directory B=$(B)/asan OPENMP=1 \
    CFLAGS="$(CFLAGS) -O1 -g -fno-omit-frame-pointer $(SANITIZE)" LDFLAGS="$(LDFLAGS) $(SANITIZE)"
check-sanitize:
	$(MAKE_ASAN) check-fast check-cli
check-sanitize-slow:
	$(MAKE_ASAN) check-unit-slow
check-sanitize-serial:
	+$(MAKE) --no-print-directory B=$(B)/asan-serial OPENMP=0 \
	    CFLAGS="$(CFLAGS) -O1 -g -fno-omit-frame-pointer $(SANITIZE)" \
	    LDFLAGS="$(LDFLAGS) $(SANITIZE)" check-fast

# ThreadSanitizer over the threaded code: clang -fsanitize=thread with libomp and its
# OpenMP race detector, libarcher (an OMPT tool shipped with libomp-dev, loaded through
# OMP_TOOL_LIBRARIES), which tells TSan about OpenMP's barriers and tasks; without it TSan
# reports races inside libomp itself.  The programs with parallel loops: test_response
# (parallel sweep), test_mcmc (parallel chains), test_sgc (parallel collocation),
# test_strips (the strips' parallel step), test_oom (allocation failures in threads).
# The shared library leaves the TSan symbols to the program (-z undefs after the build's
# --no-undefined): clang links the TSan runtime into executables only, and its shared
# runtime (-shared-libsan) crashes at start-up on this LLVM 14.  check-tsan (make check)
# runs their fast tier (about 35 CPU-seconds from scratch); check-tsan-slow (make
# check-slow) the default tier, heavy cases too (test_mcmc's alone is 2.5 minutes under
# TSan), except test_sgc's, whose heavy case is a serial Monte Carlo reference (over 8
# minutes under TSan): its threaded collocation runs in the fast tier.
TSAN := -fsanitize=thread
TSAN_TESTS := test_response test_mcmc test_sgc test_strips test_oom test_stats
# The libarcher of the installed clang, whatever its version: in the library directory of
# its LLVM, two levels above its resource directory (/usr/lib/llvm-14/lib/clang/14.0.6).
ARCHER = $(wildcard $(abspath $(shell clang -print-resource-dir 2>/dev/null)/../../libarcher.so))
TSAN_ENV = OMP_TOOL_LIBRARIES=$(ARCHER) \
    TSAN_OPTIONS="halt_on_error=1 exitcode=66 ignore_noninstrumented_modules=1"
MAKE_TSAN = +$(TSAN_ENV) $(MAKE) --no-print-directory B=$(B)/tsan CC=clang OPENMP=1 \
    CFLAGS="$(CFLAGS) -O1 -g $(TSAN)" LDFLAGS="$(LDFLAGS) $(TSAN)" LDLIBS="$(LDLIBS) -Wl,-z,undefs"
check-tsan: deps-test
	@[ -n "$(ARCHER)" ] || { echo "check-tsan: libarcher.so (libomp-dev) not found" >&2; exit 1; }
	$(MAKE_TSAN) $(addprefix fast-,$(TSAN_TESTS))
check-tsan-slow: deps-test
	@[ -n "$(ARCHER)" ] || { echo "check-tsan: libarcher.so (libomp-dev) not found" >&2; exit 1; }
	$(MAKE_TSAN) $(addprefix unit-,$(filter-out test_sgc,$(TSAN_TESTS))) fast-test_sgc

# ------------------------------------------------------------------ fuzzing
# test/fuzz/ (test/fuzz/README.md): libFuzzer harnesses for the four file readers, parameter
# files, data CSVs, surrogates and checkpoints, for the chain import (viv_mcmc_import_chain),
# for random call sequences of viv_strips (strips),
# and variants (_sum) that append the checksum
# the format defines, so that mutations reach the field checks behind it.  They are built
# with clang in their own tree, $(B)/fuzz, the library under ASan + UBSan with libFuzzer's
# coverage (OPENMP=0).  check-fuzz (in make check, about 20 s): every committed input
# (corpus/<t>, regress/<t>) once, then a deterministic run of FUZZ_RUNS mutations per harness
# (-seed=1).  make fuzz: each harness for FUZZ_SECONDS; a crash input lands in regress/<t>/.
FUZZ_TARGETS := params csv sgc sgc_sum ckpt ckpt_sum chain chain_sum strips stats
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?= 3000
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all
MAKE_FUZZ = +$(MAKE) --no-print-directory B=$(B)/fuzz CC=clang OPENMP=0 \
    CFLAGS="$(CFLAGS) -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link $(FUZZ_SAN)" \
    LDFLAGS="$(LDFLAGS) $(FUZZ_SAN)"
FUZZ_BINS := $(addprefix $(B)/bin/fuzz_,$(FUZZ_TARGETS))
# (Each harness's .d file names the headers it read, as for every other program, and the
# flags stamp of $(B)/fuzz rebuilds them after a change of flags.)
FUZZ_LINK = $(CC) $(VIV_CPPFLAGS) -Itest/fuzz -std=c99 $(VIV_WARN) $(DEPFLAGS) $(CFLAGS) \
    -fsanitize=fuzzer $(FUZZ_SAN) $(LDFLAGS)
.PHONY: fuzz fuzz-bins check-fuzz fuzz-seeds
fuzz-bins: $(FUZZ_BINS)
$(B)/bin/fuzz_%_sum: test/fuzz/fuzz_%.c $(STLIB) $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(FUZZ_LINK) -DFUZZ_SUM -o $@ $< $(STLIB) $(LDLIBS_LIB)
$(B)/bin/fuzz_%: test/fuzz/fuzz_%.c $(STLIB) $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(FUZZ_LINK) -o $@ $< $(STLIB) $(LDLIBS_LIB)
check-fuzz: deps-test
	$(MAKE_FUZZ) fuzz-bins
	sh test/fuzz/run.sh check $(B)/fuzz/bin $(FUZZ_TARGETS)
fuzz: deps-test
	$(MAKE_FUZZ) fuzz-bins
	sh test/fuzz/run.sh fuzz $(B)/fuzz/bin $(B)/fuzz/work $(FUZZ_TARGETS)
# The checkpoint and chain seeds again (after a change of a format): test/fuzz/mkseeds.c.
fuzz-seeds: $(STLIB)
	@mkdir -p $(B)/bin test/fuzz/corpus/ckpt test/fuzz/corpus/ckpt_sum test/fuzz/corpus/chain \
	    test/fuzz/corpus/chain_sum
	$(CC) -Iinclude -Itest/fuzz $(CFLAGS) $(LDFLAGS) -o $(B)/bin/fuzz_mkseeds \
	    test/fuzz/mkseeds.c $(STLIB) $(OMPFLAGS) $(LDLIBS_LIB)
	cd $(B) && bin/fuzz_mkseeds $(abspath test/fuzz/corpus/ckpt) \
	    $(abspath test/fuzz/corpus/ckpt_sum) $(abspath test/fuzz/corpus/chain) \
	    $(abspath test/fuzz/corpus/chain_sum)

# --------------------------------------------------------------- test tiers
# make check: what every change must pass, within its budget on 2 cores: the unit,
# CLI, docs and ABI tests, the fast sanitizer tier, and a smoke run of each heavier tier
# (valgrind on two programs, the study --quick for make demo).  make check-slow: the
# heavy tiers in full.  A new test target joins one of the two lists; keep make check's
# budget (docs/conventions.md, "Test tiers"; measured times: docs/report-check-times.md).
# The longest first, so that make -j starts them first (check-sanitize and check-clang
# build on their own, beside the main build).
CHECK := all tests check-sanitize check-clang check-tsan check-unit check-cli check-study \
    check-readme check-install check-examples check-cxx check-abi check-docrefs check-fortran \
    check-fortran-module check-riser check-riser-calibration docs check-valgrind-smoke check-fuzz \
    check-python check-line check-line-calibration
CHECK_SLOW := all tests check-sanitize-slow check-sanitize-serial check-tsan-slow check-unit-slow \
    check-valgrind check-riser-slow check-line-slow

# Both run their targets in parallel, one job per core (CHECK_JOBS), unless make was
# started with -j already, with output kept per target (-Otarget), and warnings as errors.
CHECK_JOBS = $(shell nproc 2>/dev/null || echo 2)
CHECK_MAKE = +$(MAKE) --no-print-directory $(if $(filter -j%,$(MAKEFLAGS)),,-j$(CHECK_JOBS)) \
    -Otarget WERROR=1
check: deps-test
	$(CHECK_MAKE) $(CHECK)
	@echo "make check: all passed"
check-slow: deps-test
	$(CHECK_MAKE) $(CHECK_SLOW)
	@echo "make check-slow: all passed"

# ------------------------------------------------------------------ riser
# examples/riser/: the Delta Flume riser, an FE host over the public API (docs/riser.md).
# check-riser (in make check, seconds): FE eigenfrequencies against the closed form and
# Chaplin et al. (2005) Table 2, the CLI, a short VIV run; check-riser-slow (in make
# check-slow): the mesh, dt and run-length convergence of one case; demo-riser: the nine
# cases into out/riser/.
RISER_SRC := $(sort $(wildcard examples/riser/*.c))
RISER_OBJ := $(RISER_SRC:%.c=$(B)/obj/%.o)

$(B)/obj/examples/riser/%.o: examples/riser/%.c $(FLAGS_STAMP) | deps-lib
	@mkdir -p $(dir $@)
	$(COMPILE) $(PROG_CPPFLAGS) -Iexamples/riser $(CFLAGS) -c $< -o $@

$(B)/bin/riser: $(RISER_OBJ) $(PC_LIB) $(SHLIB)
	@mkdir -p $(dir $@)
	$(LINK) -o $@ $(RISER_OBJ) $(PC_LIB) $(LINK_VIV) $(LDLIBS)

# The FE part alone (fe.c, eigen.c) under cmocka: the eigenfrequency tests.
$(B)/test/riser_fe: test/riser_fe.c $(B)/obj/examples/riser/fe.o $(B)/obj/examples/riser/eigen.o \
    $(FLAGS_STAMP) | deps-test
	@mkdir -p $(dir $@)
	$(COMPILE) -Iexamples/riser -Itest $(CFLAGS) $(LDFLAGS) -o $@ $(filter %.c %.o,$^) \
	    -lgsl -lgslcblas -lm -lcmocka $(LDLIBS)

check-riser: $(B)/bin/riser $(B)/test/riser_fe
	sh test/run.sh $(B)/test/riser_fe
	sh test/riser.sh $(B)/bin/riser

check-riser-slow: $(B)/bin/riser
	sh test/riser.sh --slow $(B)/bin/riser

demo-riser: $(B)/bin/riser deps-demo
	sh examples/riser/demo.sh $(B)/bin/riser out/riser

# ------------------------------------------------------------------ line
# examples/line/: the geometrically nonlinear line host over the public API, GSL and libm
# (docs/line.md).  check-line (in make check, about a minute): the verification's fast cases
# (test/line_verify.c: catenary, tensioned beam, elastica, the band solver) and reduced runs of
# the three experiments (test/line.sh); check-line-slow (in make check-slow): the full
# verification, convergence and Delta Flume against examples/riser; demo-validation: the blind
# runs into out/validation/ (docs/validation.md).
LINE_SRC := $(sort $(wildcard examples/line/*.c))
LINE_OBJ := $(LINE_SRC:%.c=$(B)/obj/%.o)
LINE_HOST_OBJ := $(filter-out $(B)/obj/examples/line/main.o $(B)/obj/examples/line/run.o,$(LINE_OBJ))

$(B)/obj/examples/line/%.o: examples/line/%.c $(FLAGS_STAMP) | deps-lib
	@mkdir -p $(dir $@)
	$(COMPILE) $(PROG_CPPFLAGS) -Iexamples/line $(CFLAGS) -c $< -o $@

$(B)/bin/line: $(LINE_OBJ) $(PC_LIB) $(SHLIB)
	@mkdir -p $(dir $@)
	$(LINK) -o $@ $(LINE_OBJ) $(PC_LIB) $(LINK_VIV) $(LDLIBS)

all: $(B)/bin/line

# The structure and statics alone under cmocka (test/line_verify.c), GSL as the reference.
$(B)/test/line_verify: test/line_verify.c $(LINE_HOST_OBJ) $(SHLIB) $(FLAGS_STAMP) | deps-test
	@mkdir -p $(dir $@)
	$(COMPILE) -Iexamples/line -Itest $(CFLAGS) $(LDFLAGS) -o $@ test/line_verify.c \
	    $(LINE_HOST_OBJ) $(LINK_VIV) -lcmocka $(LDLIBS)

.PHONY: check-line check-line-slow
check-line: $(B)/bin/line $(B)/test/line_verify
	sh test/run.sh $(B)/test/line_verify
	sh test/line.sh $(B)/bin/line examples/line/cases

check-line-slow: $(B)/bin/line $(B)/test/line_verify
	VIV_TEST_TIER=slow sh test/run.sh $(B)/test/line_verify
	sh test/line.sh --slow $(B)/bin/line examples/line/cases

# VALIDATION_NP=2: the line host's runs under mpirun -n 2 (line-mpi --batch).
.PHONY: demo-validation
demo-validation: $(B)/bin/line $(B)/bin/riser $(if $(VALIDATION_NP),$(B)/bin/line-mpi) deps-demo
	sh examples/line/validation.sh $(B)/bin out/validation $(VALIDATION_NP)

# ------------------------------------------------------- riser calibration
# examples/riser/calibration/ (docs/riser-calibration.md): the seed's method on the Delta Flume
# riser -- screening, calibration on the five measured cases, prediction of all nine -- over
# the riser host's march in-process (fe.c, eigen.c, march.c, measure.c), libviv and the support
# layer.  build/bin/riser-calibrate runs over OpenMP threads; build/bin/riser-calibrate-mpi
# (when mpicc exists, mk/mpi.mk) is the same objects linked with the support layer's MPI build
# and libviv_mpi.  demo-riser-calibration writes out/riser-calibration/ (RCAL_NP=2: through
# mpirun -n 2 and the MPI binary); check-riser-calibration runs --quick.
RCAL_SRC := $(sort $(wildcard examples/riser/calibration/*.c))
RCAL_OBJ := $(RCAL_SRC:%.c=$(B)/obj/%.o)
RCAL_HOST_OBJ := $(filter-out $(B)/obj/examples/riser/main.o,$(RISER_OBJ))
RCAL_DATA := --cases examples/riser/data/delta_flume_cases.csv \
    --data examples/riser/data/delta_flume_training.csv
RCAL_NP ?=

$(B)/obj/examples/riser/calibration/%.o: examples/riser/calibration/%.c $(FLAGS_STAMP) | deps-lib
	@mkdir -p $(dir $@)
	$(COMPILE) $(PROG_CPPFLAGS) -Iexamples/riser $(CFLAGS) -c $< -o $@

$(B)/bin/riser-calibrate: $(RCAL_OBJ) $(RCAL_HOST_OBJ) $(PC_LIB) $(SHLIB)
	@mkdir -p $(dir $@)
	$(LINK) -o $@ $(RCAL_OBJ) $(RCAL_HOST_OBJ) $(PC_LIB) $(LINK_VIV) $(LDLIBS)

.PHONY: demo-riser-calibration check-riser-calibration
# (With RCAL_NP, and with MPI for the check, the MPI binary too: mk/mpi.mk.)
demo-riser-calibration: $(B)/bin/riser-calibrate deps-demo
	sh examples/riser/calibration/demo.sh "$(RCAL_NP)" $(B)/bin out/riser-calibration

check-riser-calibration: $(B)/bin/riser-calibrate
	sh test/riser-calibration.sh $(B)/bin

# ------------------------------------------------------------------- MPI
# libviv_mpi and the MPI builds of the programs (viv-mpi, riser-calibrate-mpi), when an MPI
# compiler is found: every MPI rule is in mk/mpi.mk, which adds its checks to CHECK.
include mk/mpi.mk

# line-mpi (with MPI): the line host's same objects over the MPI support layer and libviv_mpi,
# for --batch under mpirun (docs/line.md, Interface).
$(B)/bin/line-mpi: $(LINE_OBJ) $(PC_MPI_LIB) $(SHLIB) $(MPI_SHLIB)
	@mkdir -p $(dir $@)
	$(MPI_LINK) $(OMPFLAGS) -o $@ $(LINE_OBJ) $(PC_MPI_LIB) -L$(B)/lib -lviv_mpi $(LINK_VIV) \
	    $(LDLIBS)

ifeq ($(HAVE_MPI),1)
all: $(B)/bin/line-mpi
check-line: $(B)/bin/line-mpi
endif

# ------------------------------------------------------------- demo, bench
demo: all deps-demo
	$(B)/bin/viv study --out out/study

# The study with figure 8 screened as well (viv study --screen, docs/study.md): about a minute
# more on 2 cores, so not part of make demo.
demo-screen: all deps-demo
	$(B)/bin/viv study --screen --out out/study-screen

# With MPI, bench-mpi (mk/mpi.mk) runs after the others, on a machine they leave idle.
bench: $(BENCH_BIN) $(B)/bench/libpyref.so $(B)/bin/line
	@for b in $(BENCH_BIN); do $$b || exit 1; done
	@sh test/bench/bench_line.sh $(B)/bin/line examples/line/cases
	@$(MAKE) --no-print-directory bench-python
	@$(if $(BENCH_MPI),$(MAKE) --no-print-directory $(BENCH_MPI))

# The Python binding against C callers of the same calls, in one process: test/bench/pyref.c
# is the C side, loaded by test/bench/bench_python.py (docs/python.md, "Performance").
$(B)/bench/libpyref.so: test/bench/pyref.c $(SHLIB) $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(COMPILE) -fPIC -shared $(CFLAGS) $(LDFLAGS) -o $@ $< $(LINK_VIV) $(LDLIBS)
.PHONY: bench-python
bench-python: $(B)/bench/libpyref.so
	$(PY_ENV) $(PYTHON) test/bench/bench_python.py $(B)/bench/libpyref.so

# Doxygen writes into build/docs (docs/Doxyfile); any warning fails the target.
docs:
	@mkdir -p build/docs
	doxygen docs/Doxyfile
	@if [ -s build/docs/warnings.log ]; then cat build/docs/warnings.log; exit 1; fi

# ---------------------------------------------------------------- install
LIBDIR ?= $(PREFIX)/lib
INCDIR ?= $(PREFIX)/include
BINDIR ?= $(PREFIX)/bin
MANDIR ?= $(PREFIX)/share/man
# The Python package goes where Debian's python3 looks for the prefix's packages: /usr has
# lib/python3/dist-packages, /usr/local lib/python3.X/dist-packages, any other prefix (such
# as ~/.local, the user's site) lib/python3.X/site-packages (docs/python.md, "Install").
PY_VER = $(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])')
PY_SITE = $(PREFIX)/lib/python$(PY_VER)/$(if $(filter /usr/local,$(PREFIX)),dist,site)-packages
PYDIR ?= $(if $(filter /usr,$(PREFIX)),$(PREFIX)/lib/python3/dist-packages,$(PY_SITE))
PY_SRC := $(sort $(wildcard lib/python/viv/*.py))

# Paths between the installed directories, for the rpath of viv and the relocatable CMake
# file (lexical: -s resolves no symlink of this machine, the paths are the target's).
relpath = $(shell realpath -m -s --relative-to='$(1)' '$(2)')
BIN_TO_LIB = $(call relpath,$(BINDIR),$(LIBDIR))
LIB_TO_INC = $(call relpath,$(LIBDIR),$(INCDIR))
# viv.pc names the directories through ${prefix} where they lie under PREFIX.
pc_dir = $(patsubst $(PREFIX)/%,$${prefix}/%,$(1))

# The package files are written at install time, for the directories given then.
SUBST = sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$(call pc_dir,$(LIBDIR))|g' \
    -e 's|@INCDIR@|$(call pc_dir,$(INCDIR))|g' -e 's|@LIB_TO_INC@|$(LIB_TO_INC)|g' \
    -e 's|@VERSION@|$(VERSION)|g' \
    -e 's|@VERSION_MAJOR@|$(VERSION_MAJOR)|g' -e 's|@VERSION_MINOR@|$(VERSION_MINOR)|g' \
    -e 's|@SONAME@|$(SONAME)|g' -e 's|@LIBS_PRIVATE@|$(strip $(OMPLIB) -lm)|g'
INSTALLED = $(LIBDIR)/libviv.so.$(VERSION) $(LIBDIR)/$(SONAME) $(LIBDIR)/libviv.so \
    $(LIBDIR)/libviv.a $(LIBDIR)/pkgconfig/viv.pc $(LIBDIR)/cmake/viv/vivConfig.cmake \
    $(LIBDIR)/cmake/viv/vivConfigVersion.cmake $(INCDIR)/viv.h \
    $(addprefix $(INCDIR)/viv/,$(notdir $(wildcard include/viv/*.h))) $(INCDIR)/viv/viv.f90 \
    $(BINDIR)/viv \
    $(MANDIR)/man1/viv.1 $(MANDIR)/man3/libviv.3 \
    $(addprefix $(PYDIR)/viv/,$(notdir $(PY_SRC)))

# viv is copied as built when BINDIR -> LIBDIR is ../lib, as in $(B).  Otherwise (say
# LIBDIR=$(PREFIX)/lib64) the same objects are linked once more, straight into BINDIR, with
# that path: nothing is recompiled, the build tree is not touched, and neither binary
# carries a path that is wrong where it lies (two rpaths in one binary would let the
# installed viv load a stray libviv from $(PREFIX)/lib).
VIV_COPY = install -m 755 $(B)/bin/viv $(DESTDIR)$(BINDIR)/viv
VIV_RELINK = $(LINK) -Wl,-rpath,'$$ORIGIN/$(BIN_TO_LIB)' -o $(DESTDIR)$(BINDIR)/viv $(VIV_OBJ) \
    $(PC_LIB) -L$(B)/lib -lviv $(LDLIBS_LIB) $(LDLIBS)
install: all
	install -d $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(LIBDIR)/cmake/viv \
	    $(DESTDIR)$(INCDIR)/viv $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man3
	install -m 755 $(SHLIB) $(DESTDIR)$(LIBDIR)/
	ln -sf libviv.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libviv.so
	install -m 644 $(STLIB) $(DESTDIR)$(LIBDIR)/
	install -m 644 include/viv.h $(DESTDIR)$(INCDIR)/
	install -m 644 include/viv/*.h $(DESTDIR)$(INCDIR)/viv/
	@# The Fortran binding as source (docs/fortran.md): .mod files are compiler-specific.
	install -m 644 include/viv/viv.f90 $(DESTDIR)$(INCDIR)/viv/
	$(SUBST) pkgconfig/viv.pc.in > $(DESTDIR)$(LIBDIR)/pkgconfig/viv.pc
	$(SUBST) pkgconfig/vivConfig.cmake.in > $(DESTDIR)$(LIBDIR)/cmake/viv/vivConfig.cmake
	$(SUBST) pkgconfig/vivConfigVersion.cmake.in > $(DESTDIR)$(LIBDIR)/cmake/viv/vivConfigVersion.cmake
	$(if $(filter ../lib,$(BIN_TO_LIB)),$(VIV_COPY),$(VIV_RELINK))
	install -m 644 docs/viv.1 $(DESTDIR)$(MANDIR)/man1/
	install -m 644 docs/libviv.3 $(DESTDIR)$(MANDIR)/man3/
	@# The Python package, bound to the library installed here (its _paths.py names it).
	install -d $(DESTDIR)$(PYDIR)/viv
	install -m 644 $(filter-out %/_paths.py,$(PY_SRC)) $(DESTDIR)$(PYDIR)/viv/
	sed 's|^LIBRARY = None$$|LIBRARY = "$(LIBDIR)/$(SONAME)"|' lib/python/viv/_paths.py \
	    > $(DESTDIR)$(PYDIR)/viv/_paths.py

uninstall:
	rm -f $(addprefix $(DESTDIR),$(INSTALLED))
	rm -rf $(DESTDIR)$(PYDIR)/viv/__pycache__
	-rmdir $(DESTDIR)$(INCDIR)/viv $(DESTDIR)$(LIBDIR)/cmake/viv $(DESTDIR)$(PYDIR)/viv 2>/dev/null

# ------------------------------------------------------------ dependencies
# Installs what is missing (apt-get as root or via sudo) or names the command; the
# packages are listed in mk/packages.txt, which .ci/run installs too.
# Everything the three sections need.
deps: deps-lib deps-test deps-demo
deps-lib:
	@sh mk/deps.sh lib
deps-test:
	@sh mk/deps.sh test
deps-demo:
	@sh mk/deps.sh demo

clean:
	rm -rf $(B)

# The header dependencies -MMD wrote (none before the first build).
-include $(LIB_OBJ:.o=.d) $(PC_OBJ:.o=.d) $(VIV_OBJ:.o=.d) \
    $(RISER_OBJ:.o=.d) $(B)/test/riser_fe.d $(TEST_BIN:=.d) \
    $(RCAL_OBJ:.o=.d) $(LINE_OBJ:.o=.d) $(B)/test/line_verify.d \
    $(BENCH_BIN:=.d) $(FUZZ_BINS:=.d) \
    $(addsuffix .d,$(addprefix $(B)/bin/,$(EXAMPLE_PROGS)))

# make all: the library, the tool and the examples, the riser host and its calibration, and
# with MPI libviv_mpi and the MPI programs (MPI_ALL, mk/mpi.mk).
all: deps-lib $(SHLIB) $(STLIB) $(EXAMPLES) $(B)/bin/riser $(B)/bin/riser-calibrate $(MPI_ALL)
