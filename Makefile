# libviv — one plain GNU make file.
#
#   make               library (shared + static) and build/bin/viv
#   make check         every test: unit, CLI, README/tutorial, examples, install, ABI, docs,
#                      sanitizers, valgrind
#   make demo          the seed study into out/study/
#   make bench         benchmarks against GSL
#   make docs          API reference (Doxygen) into build/docs/; fails on a warning
#   make install PREFIX=/usr/local DESTDIR=
#   make uninstall
#   make OPENMP=0      build without OpenMP

VERSION_MAJOR := $(shell sed -n 's/^\#define VIV_VERSION_MAJOR //p' include/viv/common.h)
VERSION_MINOR := $(shell sed -n 's/^\#define VIV_VERSION_MINOR //p' include/viv/common.h)
VERSION_PATCH := $(shell sed -n 's/^\#define VIV_VERSION_PATCH //p' include/viv/common.h)
VERSION := $(VERSION_MAJOR).$(VERSION_MINOR).$(VERSION_PATCH)

CC ?= cc
PREFIX ?= /usr/local
DESTDIR ?=
OPENMP ?= 1
B ?= build

WARN := -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes
OPT ?= -O2 -g
CFLAGS_ALL := -std=c99 $(OPT) $(WARN) -D_POSIX_C_SOURCE=200809L -Iinclude $(EXTRA_CFLAGS)
LDLIBS_LIB := -lgsl -lgslcblas -lm
ifeq ($(OPENMP),1)
OMPFLAGS := -fopenmp
# The OpenMP runtime a static link needs (pkg-config --static): gcc's or clang's.
OMPLIB := $(if $(findstring clang,$(shell $(CC) --version 2>/dev/null)),-lomp,-lgomp)
else
OMPFLAGS := -Wno-unknown-pragmas
endif

LIB_SRC := $(sort $(wildcard lib/*/*.c))
LIB_OBJ := $(LIB_SRC:%.c=$(B)/obj/%.o)
HEADERS := include/viv.h $(wildcard include/viv/*.h)
SONAME := libviv.so.$(VERSION_MAJOR)
SHLIB := $(B)/lib/libviv.so.$(VERSION)
STLIB := $(B)/lib/libviv.a

TEST_SRC := $(sort $(wildcard test/test_*.c))
TEST_BIN := $(TEST_SRC:test/%.c=$(B)/test/%)
BENCH_SRC := $(sort $(wildcard test/bench/bench_*.c))
BENCH_BIN := $(BENCH_SRC:test/bench/%.c=$(B)/bench/%)
# examples/<name>.c, each one program over the public API (run by make check-examples).
EXAMPLE_PROGS := readme_example sweep forward_uq calibrate consumer
EXAMPLES := $(B)/bin/viv $(addprefix $(B)/bin/,$(EXAMPLE_PROGS))

.PHONY: all tests deps-lib deps-test check check-docrefs check-unit check-fast check-cli check-study check-abi check-install check-cxx \
        check-readme check-examples check-sanitize check-valgrind check-clang demo bench docs install uninstall \
        abi-baseline clean deps deps-demo

all: deps-lib $(SHLIB) $(STLIB) $(EXAMPLES) $(B)/bin/riser

# ---------------------------------------------------------------- library
$(B)/obj/lib/%.o: lib/%.c $(HEADERS) $(wildcard lib/*/*.h) | deps-lib
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(OMPFLAGS) -fPIC -fvisibility=hidden -DVIV_BUILDING_LIBRARY -Ilib -c $< -o $@

$(SHLIB): $(LIB_OBJ) lib/libviv.map
	@mkdir -p $(dir $@)
	$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=lib/libviv.map -Wl,--no-undefined \
	    $(OMPFLAGS) $(LDFLAGS_EXTRA) -o $@ $(LIB_OBJ) $(LDLIBS_LIB)
	ln -sf libviv.so.$(VERSION) $(B)/lib/$(SONAME)
	ln -sf $(SONAME) $(B)/lib/libviv.so

$(STLIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $(LIB_OBJ)

# Programs link the shared library with an rpath into build/lib.
LINK_VIV := -L$(B)/lib -Wl,-rpath,$(abspath $(B)/lib) -lviv $(OMPFLAGS) $(LDLIBS_LIB)

# The viv tool: examples/viv/ (commands) and examples/viv/study/ (the seed study).
VIV_SRC := $(sort $(wildcard examples/viv/*.c examples/viv/study/*.c))
# The tool compiles the library's atomic file writer in too (examples/viv/cli.h says why).
VIV_OBJ := $(VIV_SRC:%.c=$(B)/obj/%.o) $(B)/obj/lib/common/atomic_write.o

$(B)/obj/examples/viv/%.o: examples/viv/%.c $(HEADERS) $(wildcard examples/viv/*.h examples/viv/study/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(OMPFLAGS) -Iexamples/viv -Iexamples/viv/study -c $< -o $@

$(B)/bin/viv: $(VIV_OBJ) $(SHLIB)
	@mkdir -p $(dir $@)
	$(CC) $(OMPFLAGS) $(LDFLAGS_EXTRA) -o $@ $(VIV_OBJ) $(LINK_VIV)

# The examples (the README's among them), each from its one source file.
$(addprefix $(B)/bin/,$(EXAMPLE_PROGS)): $(B)/bin/%: examples/%.c $(SHLIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -o $@ $< $(LINK_VIV)

# ------------------------------------------------------------------ tests
# Each test/test_<module>.c is one cmocka program.  VIV_TEST_TIER=fast
# skips the heavy model-in-the-loop cases (used under sanitizers/valgrind).
$(B)/test/%: test/%.c $(wildcard test/*.h) $(SHLIB) | deps-test
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Itest -o $@ $< $(LINK_VIV) -lcmocka

$(B)/bench/%: test/bench/%.c $(wildcard test/*.h test/bench/*.h) $(SHLIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Itest/bench -o $@ $< $(LINK_VIV)

check: all deps-test check-riser check-docrefs check-unit check-cli check-study check-readme check-examples check-abi check-cxx check-install docs \
       check-clang check-sanitize check-valgrind
	@echo "make check: all passed"

tests: $(TEST_BIN)

check-unit: $(TEST_BIN)
	@for t in $(TEST_BIN); do echo "== $$t"; $$t || exit 1; done

check-cli: $(B)/bin/viv
	sh test/cli.sh $(B)/bin/viv

# viv study --quick end to end (the sanitizer build runs it too, in cli.sh).
check-study: $(B)/bin/viv
	sh test/study.sh $(B)/bin/viv

# Every .md file that lib, include, test and examples cite is in the repository.
check-docrefs:
	sh test/docrefs.sh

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
	$(MAKE) --no-print-directory B=$(B)/clang CC=clang all tests

# The fast tier again, built with ASan + UBSan (OPENMP=0: the OpenMP runtime
# is not instrumented), and the CLI tests on the instrumented viv; then the
# fast tier under valgrind.
check-sanitize:
	$(MAKE) --no-print-directory B=$(B)/asan OPENMP=0 OPT="-O1 -g -fno-omit-frame-pointer" \
	    EXTRA_CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all" \
	    LDFLAGS_EXTRA="-fsanitize=address,undefined" check-fast check-cli

check-valgrind: $(TEST_BIN)
	@for t in $(TEST_BIN); do echo "== valgrind $$t"; \
	    VIV_TEST_TIER=fast valgrind -q --error-exitcode=3 --leak-check=full \
	        --errors-for-leak-kinds=definite,indirect $$t || exit 1; done

check-fast: $(TEST_BIN)
	@for t in $(TEST_BIN); do echo "== fast $$t"; VIV_TEST_TIER=fast $$t || exit 1; done

# ================================================= riser (issue 9: the tensioned-riser FE host)
# examples/riser/ is the Delta Flume riser, an FE host over the public API (docs/riser.md).
#   build/bin/riser      the host;  make check-riser (in make check): FE eigenfrequencies
#   against the closed form and Chaplin et al. (2005) Table 2, a short VIV smoke run;
#   make check-riser-slow: the mesh/dt/run-length convergence of one case;
#   make demo-riser: the nine cases into out/riser/.
RISER_SRC := $(sort $(wildcard examples/riser/*.c))
RISER_OBJ := $(RISER_SRC:%.c=$(B)/obj/%.o)

$(B)/obj/examples/riser/%.o: examples/riser/%.c $(HEADERS) $(wildcard examples/riser/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Iexamples/riser -c $< -o $@

$(B)/bin/riser: $(RISER_OBJ) $(SHLIB)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS_EXTRA) -o $@ $(RISER_OBJ) $(LINK_VIV)

# The FE part alone (fe.c, eigen.c) under cmocka: the eigenfrequency tests.
$(B)/test/riser_fe: test/riser_fe.c $(B)/obj/examples/riser/fe.o $(B)/obj/examples/riser/eigen.o | deps-test
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Iexamples/riser -Itest -o $@ $^ -lgsl -lgslcblas -lm -lcmocka

check-riser: $(B)/bin/riser $(B)/test/riser_fe
	$(B)/test/riser_fe
	sh test/riser.sh $(B)/bin/riser

check-riser-slow: $(B)/bin/riser
	sh test/riser.sh --slow $(B)/bin/riser

check-slow: check-riser-slow

demo-riser: $(B)/bin/riser deps-demo
	sh examples/riser/demo.sh $(B)/bin/riser out/riser

.PHONY: check-riser check-riser-slow check-slow demo-riser
# ============================================================================ end of riser

# ------------------------------------------------------------- demo, bench
demo: all deps-demo
	$(B)/bin/viv study --out out/study

bench: $(BENCH_BIN)
	@for b in $(BENCH_BIN); do $$b || exit 1; done

# Doxygen writes into build/docs (docs/Doxyfile); any warning fails the target.
docs:
	@mkdir -p build/docs
	doxygen docs/Doxyfile
	@if [ -s build/docs/warnings.log ]; then cat build/docs/warnings.log; exit 1; fi

# ---------------------------------------------------------------- install
LIBDIR := $(PREFIX)/lib
INCDIR := $(PREFIX)/include
BINDIR := $(PREFIX)/bin
MANDIR := $(PREFIX)/share/man

# The package files are written at install time, for the PREFIX given then.
SUBST := sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' \
    -e 's|@VERSION_MAJOR@|$(VERSION_MAJOR)|g' -e 's|@VERSION_MINOR@|$(VERSION_MINOR)|g' \
    -e 's|@SONAME@|$(SONAME)|g' -e 's|@LIBS_PRIVATE@|$(strip $(OMPLIB) -lm)|g'
INSTALLED := $(LIBDIR)/libviv.so.$(VERSION) $(LIBDIR)/$(SONAME) $(LIBDIR)/libviv.so \
    $(LIBDIR)/libviv.a $(LIBDIR)/pkgconfig/viv.pc $(LIBDIR)/cmake/viv/vivConfig.cmake \
    $(LIBDIR)/cmake/viv/vivConfigVersion.cmake $(INCDIR)/viv.h \
    $(addprefix $(INCDIR)/viv/,$(notdir $(wildcard include/viv/*.h))) $(BINDIR)/viv \
    $(MANDIR)/man1/viv.1 $(MANDIR)/man3/libviv.3

install: all
	install -d $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(LIBDIR)/cmake/viv \
	    $(DESTDIR)$(INCDIR)/viv $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man3
	install -m 755 $(SHLIB) $(DESTDIR)$(LIBDIR)/
	ln -sf libviv.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libviv.so
	install -m 644 $(STLIB) $(DESTDIR)$(LIBDIR)/
	install -m 644 include/viv.h $(DESTDIR)$(INCDIR)/
	install -m 644 include/viv/*.h $(DESTDIR)$(INCDIR)/viv/
	$(SUBST) pkgconfig/viv.pc.in > $(DESTDIR)$(LIBDIR)/pkgconfig/viv.pc
	$(SUBST) pkgconfig/vivConfig.cmake.in > $(DESTDIR)$(LIBDIR)/cmake/viv/vivConfig.cmake
	$(SUBST) pkgconfig/vivConfigVersion.cmake.in > $(DESTDIR)$(LIBDIR)/cmake/viv/vivConfigVersion.cmake
	@# viv again, with its rpath pointing at the installed library.
	$(CC) $(OMPFLAGS) -o $(DESTDIR)$(BINDIR)/viv $(VIV_OBJ) \
	    -L$(B)/lib -Wl,-rpath,$(LIBDIR) -lviv $(LDLIBS_LIB)
	install -m 644 docs/viv.1 $(DESTDIR)$(MANDIR)/man1/
	install -m 644 docs/libviv.3 $(DESTDIR)$(MANDIR)/man3/

uninstall:
	rm -f $(addprefix $(DESTDIR),$(INSTALLED))
	-rmdir $(DESTDIR)$(INCDIR)/viv $(DESTDIR)$(LIBDIR)/cmake/viv 2>/dev/null

# ------------------------------------------------------------ dependencies
# Installs what is missing (apt-get as root or via sudo) or names the command.
deps-lib:
	@sh mk/deps.sh lib
deps-test:
	@sh mk/deps.sh test
deps-demo:
	@sh mk/deps.sh demo

clean:
	rm -rf $(B)
