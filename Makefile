# sodnf build. Everything is overridable: make CC=aarch64-linux-gnu-gcc
# CFLAGS=-O2 PREFIX=/opt/sodnf. No host-specific flags by default: the hot
# loops dispatch at run time (src/core/kernels.c).
#
# The tree (docs/architecture.md): a folder is decided by what it links
# against, and includes point only downward.
#   src/core     libsodnf          libc, libm, FFTW: the runtime a robot links
#   src/offline  libsodnf-offline  + libsodnf: simulator, kinematics, analysis, tables
#   src/lcm      libsodnf-lcm      + libsodnf, liblcm: codecs, the daemon's node, logs
#   tools/cli    (private)         the command line every program shares
#   tools/*.c    the programs: main and arguments only

CC       ?= cc
CXX      ?= g++
AR       ?= ar
PREFIX   ?= /usr/local
DESTDIR  ?=
CFLAGS   ?= -O3 -g
CXXFLAGS ?= -O2 -g
BUILD    ?= build
SAN      ?=
VERSION  := $(shell sed -n 's/^#define SODNF_VERSION "\(.*\)"/\1/p' include/sodnf/version.h)
SOMAJOR  := 0
# make V=1 shows every command
V ?= 0
ifeq ($(V),1)
Q =
SAY = @true
else
Q = @
SAY = @printf '  %-4s %s\n'
endif

WARN      = -std=c11 -Wall -Wextra -Wpedantic -Werror
# large files on 32-bit targets too (armhf's off_t is 32 bits without it)
CPPFLAGS += -Iinclude -I$(BUILD)/lcmgen -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64 $(CROSS_CPPFLAGS)
# ISO C mode already forbids fma contraction; say so, since the kernels'
# bit-identical dispatch depends on it.
ALLCFLAGS = $(WARN) $(CFLAGS) -ffp-contract=off $(SAN)
DEPFLAGS  = -MMD -MP
LDLIBS_CORE = -lfftw3 -lm
LDLIBS_LCM  = -llcm
# OpenCV 4 has no C API: only the picture tool and the k-means baseline
# (C++, tools/cv/) use it, never the daemon or the libraries.
CV_CFLAGS   = -I/usr/include/opencv4
CV_LIBS     = -lopencv_imgcodecs -lopencv_imgproc -lopencv_core
CXXWARN     = -Wall -Wextra -Werror

ifneq ($(SAN),)
LDFLAGS += $(SAN)
endif

L = $(BUILD)/lib
CORE_SRC    = $(wildcard src/core/*.c)
OFFLINE_SRC = $(wildcard src/offline/*.c)
GLUE_SRC    = $(wildcard src/lcm/*.c)
CLI_SRC     = $(wildcard tools/cli/*.c)
CORE_OBJ    = $(CORE_SRC:src/%.c=$(BUILD)/obj/%.o)
OFFLINE_OBJ = $(OFFLINE_SRC:src/%.c=$(BUILD)/obj/%.o)
GLUE_OBJ    = $(GLUE_SRC:src/%.c=$(BUILD)/obj/%.o)
CLI_OBJ     = $(CLI_SRC:tools/%.c=$(BUILD)/obj/%.o)
LCM_DEFS    = $(wildcard lcmtypes/*.lcm)
LCM_SRC     = $(LCM_DEFS:lcmtypes/%.lcm=$(BUILD)/lcmgen/%.c)
LCM_HDR     = $(LCM_DEFS:lcmtypes/%.lcm=$(BUILD)/lcmgen/%.h)
LCM_OBJ     = $(LCM_SRC:$(BUILD)/lcmgen/%.c=$(BUILD)/obj/lcmgen/%.o)

PROGS_C   = $(wildcard tools/*.c)
PROGS_CXX = $(wildcard tools/*.cpp)
PROGS     = $(PROGS_C:tools/%.c=$(BUILD)/bin/%) $(PROGS_CXX:tools/%.cpp=$(BUILD)/bin/%)
# bench and the engine demo are development programs: built, not installed
INSTALL_PROGS = $(PROGS)
TEST_SRC  = $(wildcard tests/test_*.c)
TEST_CXX  = $(wildcard tests/test_*.cpp)
TESTS     = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%) $(TEST_CXX:tests/%.cpp=$(BUILD)/tests/%)
# The allocation-counting test interposes malloc itself, which the
# sanitizers also do; the install test checks the plain build's staged
# install: both run in the plain build only.
SAN_TESTS = $(filter-out $(BUILD)/tests/test_alloc $(BUILD)/tests/test_install,$(TESTS))

STATIC = $(L)/libsodnf.a $(L)/libsodnf-offline.a $(L)/libsodnf-lcm.a $(L)/libsodnf-cli.a
SHARED = $(L)/libsodnf.so $(L)/libsodnf-offline.so $(L)/libsodnf-lcm.so
# programs link the archives: they run from the build tree as they are
LINK_PROGS = $(L)/libsodnf-cli.a $(L)/libsodnf-lcm.a $(L)/libsodnf-offline.a $(L)/libsodnf.a

.PHONY: all deps test test-plain test-san bridge test-bridge install-bridge test-slurm cross-check deps-cross cross cross-all cross-test bench demo regimes eval-sim eval-real eval-seg eval-import eval-capacity eval-inputs eval-engines eval-places eval-novelty eval-reid eval-visibility eval-predict eval-openended fuzz fuzz-long java spy test-interop \
        reliability install install-stage man clean
.SUFFIXES:
# keep lcm-gen output: it is an input of the build, not a temporary
.SECONDARY:

# The message types for Python always (lcm-gen, no compiler needed); for
# Java when a JDK and LCM's jar are there (make test-interop installs them).
PY_TYPES = $(BUILD)/lcmgen/python/sodnf/__init__.py
LCM_JAR ?= /usr/share/java/lcm.jar
HAVE_JAVA := $(shell command -v javac >/dev/null 2>&1 && test -f $(LCM_JAR) && echo yes)
JAR = $(BUILD)/lib/sodnf-lcmtypes.jar

all: $(STATIC) $(if $(SAN),,$(SHARED)) $(PROGS) $(PY_TYPES) $(if $(HAVE_JAVA),$(JAR))

$(PY_TYPES): $(LCM_DEFS)
	@rm -rf $(BUILD)/lcmgen/python && mkdir -p $(BUILD)/lcmgen/python
	$(SAY) GEN $(BUILD)/lcmgen/python/sodnf
	$(Q)lcm-gen -p --ppath $(BUILD)/lcmgen/python $(LCM_DEFS)

java: $(JAR)
$(JAR): $(LCM_DEFS)
	@test -n "$(HAVE_JAVA)" || { echo "java: needs javac and $(LCM_JAR) (Debian: default-jdk-headless liblcm-java)" >&2; exit 1; }
	@rm -rf $(BUILD)/lcmgen/java $(BUILD)/obj/java && mkdir -p $(BUILD)/lcmgen/java $(BUILD)/obj/java $(dir $@)
	$(SAY) JAR $@
	$(Q)lcm-gen -j --jpath $(BUILD)/lcmgen/java $(LCM_DEFS)
	$(Q)javac -nowarn -d $(BUILD)/obj/java -cp $(LCM_JAR) $(BUILD)/lcmgen/java/sodnf/*.java
	$(Q)jar cf $@ -C $(BUILD)/obj/java sodnf

# lcm-spy with our types on its class path: every message decodes
spy: java
	CLASSPATH=$(abspath $(JAR)):$(LCM_JAR) lcm-spy

# Java and Python read everything the daemon writes (installs a JDK,
# liblcm-java and the lcm Python module; not part of make test)
test-interop: deps all
	sh tools/scripts/test-interop.sh $(BUILD)

# The camera bridge's Python packages, pinned, in a virtual environment
# (not part of make test: they are large and come from PyPI).
BRIDGE_VENV = $(BUILD)/venv-bridge
bridge: $(BRIDGE_VENV)/.done
$(BRIDGE_VENV)/.done: tools/bridge/requirements.txt
	@sh tools/scripts/deps.sh python3-venv
	python3 -m venv $(BRIDGE_VENV)
	$(BRIDGE_VENV)/bin/pip install -q -r tools/bridge/requirements.txt
	@touch $@

test-bridge: deps all
	sh tools/scripts/test-bridge.sh $(BUILD)

test-slurm: deps all
	sh tools/scripts/test-slurm.sh $(BUILD)

# The bridge under PREFIX with its own pinned environment
# (PREFIX/lib/sodnf/bridge-venv); make install puts the script there too.
install-bridge: install
	python3 -m venv $(DESTDIR)$(PREFIX)/lib/sodnf/bridge-venv
	$(DESTDIR)$(PREFIX)/lib/sodnf/bridge-venv/bin/pip install -q -r tools/bridge/requirements.txt
	sed '1s|.*|#!$(PREFIX)/lib/sodnf/bridge-venv/bin/python3|' tools/bridge/sodnf-bridge-mediapipe \
	    > $(DESTDIR)$(PREFIX)/bin/sodnf-bridge-mediapipe
	chmod 755 $(DESTDIR)$(PREFIX)/bin/sodnf-bridge-mediapipe

deps:
	@sh tools/scripts/deps.sh

# lcm-gen names its output after the package and struct; our .lcm files are
# named the same way, so one .lcm maps to one .c/.h pair.
$(BUILD)/lcmgen/%.c $(BUILD)/lcmgen/%.h: lcmtypes/%.lcm
	@mkdir -p $(BUILD)/lcmgen
	$(SAY) GEN $<
	$(Q)lcm-gen -c --c-cpath $(BUILD)/lcmgen --c-hpath $(BUILD)/lcmgen $<

# Library objects are position-independent: one object serves the archive
# and the shared library.
$(BUILD)/obj/%.o: src/%.c | $(LCM_HDR)
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) $(ALLCFLAGS) -fPIC $(DEPFLAGS) -c $< -o $@

$(BUILD)/obj/cli/%.o: tools/cli/%.c
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) $(ALLCFLAGS) $(DEPFLAGS) -c $< -o $@

# Generated code is LCM's, not ours: build it without -Werror/-Wpedantic.
$(BUILD)/obj/lcmgen/%.o: $(BUILD)/lcmgen/%.c
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) -std=gnu11 $(CFLAGS) $(SAN) -fPIC -w -c $< -o $@

# The kernels may contract into FMA (see src/core/kernels.h), except in a
# SODNF_NO_CLONES build, whose point is the same bits on every target: an
# FMA rounds once where a multiply and an add round twice, and whether the
# compiler fuses depends on the target (aarch64 always can).
$(BUILD)/obj/core/kernels.o: ALLCFLAGS += $(if $(findstring SODNF_NO_CLONES,$(CFLAGS) $(CPPFLAGS)),-ffp-contract=off,-ffp-contract=fast)

define archive
	@mkdir -p $(dir $@)
	@rm -f $@
	$(SAY) AR $@
	$(Q)$(AR) rcs $@ $^
endef
$(L)/libsodnf.a: $(CORE_OBJ) ; $(archive)
$(L)/libsodnf-offline.a: $(OFFLINE_OBJ) ; $(archive)
$(L)/libsodnf-lcm.a: $(GLUE_OBJ) $(LCM_OBJ) ; $(archive)
$(L)/libsodnf-cli.a: $(CLI_OBJ) ; $(archive)

# Shared libraries: libNAME.so.MAJOR (the soname) -> libNAME.so.VERSION,
# and libNAME.so for the linker.
define shared
	@mkdir -p $(dir $@)
	$(SAY) LD $@
	$(Q)$(CC) -shared -Wl,-soname,$(notdir $@).$(SOMAJOR) -Wl,--no-undefined -o $@.$(VERSION) $(filter %.o,$^) $(LDFLAGS) -L$(L) $(1)
	$(Q)ln -sf $(notdir $@).$(VERSION) $@.$(SOMAJOR)
	$(Q)ln -sf $(notdir $@).$(SOMAJOR) $@
endef
$(L)/libsodnf.so: $(CORE_OBJ) ; $(call shared,$(LDLIBS_CORE))
$(L)/libsodnf-offline.so: $(OFFLINE_OBJ) $(L)/libsodnf.so ; $(call shared,-lsodnf -lm)
$(L)/libsodnf-lcm.so: $(GLUE_OBJ) $(LCM_OBJ) $(L)/libsodnf.so ; $(call shared,-lsodnf $(LDLIBS_LCM))

PROG_INC = -Itools/cli -Itools/cv
$(BUILD)/bin/%: tools/%.c $(LINK_PROGS)
	@mkdir -p $(dir $@) $(BUILD)/dep/bin
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) $(PROG_INC) $(ALLCFLAGS) -MMD -MP -MF $(BUILD)/dep/bin/$*.d $< -o $@ $(LDFLAGS) $(LINK_PROGS) $(LDLIBS_LCM) $(LDLIBS_CORE)

$(BUILD)/obj/cv/%.o: tools/cv/%.cpp
	@mkdir -p $(dir $@)
	$(SAY) CXX $@
	$(Q)$(CXX) $(CV_CFLAGS) -Itools/cv $(CXXFLAGS) $(SAN) $(CXXWARN) $(DEPFLAGS) -c $< -o $@

# sodnf-group is C but uses the OpenCV k-means baseline: linked by the C++ driver
$(BUILD)/bin/sodnf-group: tools/sodnf-group.c $(BUILD)/obj/cv/kmeans_cv.o $(LINK_PROGS)
	@mkdir -p $(dir $@) $(BUILD)/obj/prog
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) $(PROG_INC) $(ALLCFLAGS) $(DEPFLAGS) -c $< -o $(BUILD)/obj/prog/sodnf-group.o
	$(Q)$(CXX) $(SAN) -o $@ $(BUILD)/obj/prog/sodnf-group.o $(BUILD)/obj/cv/kmeans_cv.o $(LDFLAGS) $(LINK_PROGS) $(CV_LIBS) $(LDLIBS_LCM) $(LDLIBS_CORE)

# the live viewer opens a window
$(BUILD)/bin/sodnf-view: CV_LIBS += -lopencv_highgui -lopencv_videoio

$(BUILD)/bin/%: tools/%.cpp $(LINK_PROGS)
	@mkdir -p $(dir $@) $(BUILD)/dep/bin
	$(SAY) CXX $@
	$(Q)$(CXX) $(CPPFLAGS) $(CV_CFLAGS) $(PROG_INC) $(CXXFLAGS) $(SAN) -std=c++17 $(CXXWARN) -MMD -MP -MF $(BUILD)/dep/bin/$*.d $< -o $@ $(LDFLAGS) $(LINK_PROGS) $(CV_LIBS) $(LDLIBS_LCM) $(LDLIBS_CORE)

# Tests are white-box: they may include a module's private header.
TEST_INC = -Isrc/core -Itests -Itools/cli
$(BUILD)/tests/%: tests/%.c $(LINK_PROGS)
	@mkdir -p $(dir $@) $(BUILD)/dep/tests
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) $(TEST_INC) $(ALLCFLAGS) -MMD -MP -MF $(BUILD)/dep/tests/$*.d $< -o $@ $(LDFLAGS) $(LINK_PROGS) -lcmocka $(LDLIBS_LCM) $(LDLIBS_CORE)

$(BUILD)/tests/%: tests/%.cpp $(LINK_PROGS)
	@mkdir -p $(dir $@) $(BUILD)/dep/tests
	$(SAY) CXX $@
	$(Q)$(CXX) $(CPPFLAGS) $(CV_CFLAGS) $(TEST_INC) $(CXXFLAGS) $(SAN) -std=c++17 $(CXXWARN) -MMD -MP -MF $(BUILD)/dep/tests/$*.d $< -o $@ $(LDFLAGS) $(LINK_PROGS) -lcmocka $(CV_LIBS) $(LDLIBS_LCM) $(LDLIBS_CORE)

-include $(shell find $(BUILD)/obj $(BUILD)/dep -name '*.d' 2>/dev/null)

# make test: the plain build (with a staged install for the install test),
# then the same tests under ASan + UBSan.
test: deps
	@$(MAKE) --no-print-directory test-plain
	@$(MAKE) --no-print-directory test-san BUILD=build/san \
	    SAN="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" CFLAGS="-O1 -g"
	@sh tests/summary.sh build/test-plain.log build/san/test-san.log

test-plain: all $(TESTS) install-stage
	@SODNF_STAGE=$(abspath $(BUILD)/stage) sh tests/run.sh $(BUILD) $(BUILD)/test-plain.log $(TESTS)

test-san: all $(SAN_TESTS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	    sh tests/run.sh $(BUILD) $(BUILD)/test-san.log $(SAN_TESTS)

# A throw-away install for tests/test_install.c: what a user's program sees.
install-stage: all
	@rm -rf $(BUILD)/stage
	@$(MAKE) --no-print-directory install PREFIX=$(abspath $(BUILD)/stage) > $(BUILD)/install-stage.log

bench: deps all
	$(BUILD)/bin/sodnf-bench
	sh tools/scripts/bench-scale.sh $(BUILD)

regimes: deps all
	sh tools/eval/regimes.sh $(BUILD)

# eval-sim simulates its data; eval-real and eval-seg read the public data
# sets from DATA (default ../shared/data, the MSR Action3D and UTKinect
# copies beside this checkout).
eval-sim: deps all
	sh tools/eval/eval-sim.sh $(BUILD)

eval-real: deps all
	sh tools/eval/eval-real.sh $(BUILD)

eval-seg: deps all
	sh tools/eval/eval-seg.sh $(BUILD)

# what a trunk frame made from shoulders and hips (MediaPipe) costs
# against a tracker's own spine joints (reads DATA too)
eval-import: deps all
	sh tools/eval/eval-import.sh $(BUILD)

# how many places the ring holds: field size and peak width, passes
# (reads DATA too)
eval-capacity: deps all
	sh tools/eval/eval-capacity.sh $(BUILD)

# other input representations, for the field and k-means alike (reads DATA)
eval-inputs: deps all
	sh tools/eval/eval-inputs.sh $(BUILD)

# the daemon's online places against labels for a grid of the places_*
# keys, on eval-real's trials (runs eval-real first if needed; reads DATA)
eval-places: deps all
	sh tools/eval/eval-places.sh $(BUILD)

# does novelty tell movement types the field never saw? MSR, UTKinect
# (reads DATA) and the simulator, three splits each, beside baselines
eval-novelty: deps all
	sh tools/eval/eval-novelty.sh $(BUILD)

eval-reid: deps all
	sh tools/eval/eval-reid.sh $(BUILD)

eval-visibility: deps all
	sh tools/eval/eval-visibility.sh $(BUILD)

eval-predict: deps all
	sh tools/eval/eval-predict.sh $(BUILD)

# Movement types that arrive after the annealing (docs/results.md; reads
# the public data sets from DATA like eval-real)
eval-openended: deps all
	sh tools/eval/eval-openended.sh $(BUILD)

# the Gram-space engine against the direct one (reads DATA too)
eval-engines: deps all
	sh tools/eval/eval-engines.sh $(BUILD)

fuzz: deps all
	@sh tools/scripts/deps.sh clang libclang-rt-14-dev
	sh tools/scripts/fuzz.sh $(BUILD)

# each target to 10^7 executions (or FUZZ_SECONDS, default 2 h, for the
# whole-program target that cannot get there), its finds merged into
# fuzz/corpus/ and its crashes into tests/fuzz-regress/
fuzz-long: deps all
	@sh tools/scripts/deps.sh clang libclang-rt-14-dev
	FUZZ_RUNS=$${FUZZ_RUNS:-10000000} FUZZ_SECONDS=$${FUZZ_SECONDS:-7200} FUZZ_KEEP=1 sh tools/scripts/fuzz.sh $(BUILD)

# ---- cross builds (docs/programs.md "Building elsewhere") ----
# make cross CROSS=aarch64-linux-gnu (or arm-linux-gnueabihf): the three
# libraries, sodnfd and the C programs and tests for the target, against a
# sysroot of the target's Debian libraries that make deps-cross fills
# without installing them on the host; make cross-test runs the tests and
# a replay under qemu-user and compares the centroids with the host's.
CROSS ?=
SYSROOT ?= $(abspath build/sysroot-$(CROSS))
CROSS_BUILD = build/cross-$(CROSS)
# sodnf-group links the OpenCV k-means baseline, sodnf-plot and sodnf-view
# are C++ with OpenCV: built on the target, not here
CROSS_PROGS = $(filter-out $(BUILD)/bin/sodnf-group,$(PROGS_C:tools/%.c=$(BUILD)/bin/%))
CROSS_TESTS = $(filter-out $(BUILD)/tests/test_sodnf_group $(BUILD)/tests/test_scripts $(BUILD)/tests/test_install,$(TEST_SRC:tests/%.c=$(BUILD)/tests/%))

cross-check:
	@case "$(CROSS)" in aarch64-linux-gnu|arm-linux-gnueabihf) ;; \
	  *) echo "make $(MAKECMDGOALS): give CROSS=aarch64-linux-gnu or CROSS=arm-linux-gnueabihf" >&2; exit 2 ;; esac

# lcm-gen runs on this machine: the host's liblcm-bin, whatever the target
deps-cross: cross-check
	@sh tools/scripts/deps.sh liblcm-bin
	sh tools/scripts/deps-cross.sh $(CROSS) $(SYSROOT)

cross: deps-cross
	@echo "cross: $(CROSS) into $(CROSS_BUILD): the libraries, sodnfd and the C programs and tests;" \
	      "not built: sodnf-group, sodnf-plot, sodnf-view (they link OpenCV: build them on the target)"
	@$(MAKE) --no-print-directory BUILD=$(CROSS_BUILD) CC=$(CROSS)-gcc AR=$(CROSS)-ar \
	    CROSS_CPPFLAGS="-isystem $(SYSROOT)/usr/include -isystem $(SYSROOT)/usr/include/$(CROSS)" \
	    LDFLAGS="-L$(SYSROOT)/usr/lib/$(CROSS) -L$(SYSROOT)/lib/$(CROSS) -Wl,-rpath-link,$(SYSROOT)/usr/lib/$(CROSS):$(SYSROOT)/lib/$(CROSS)" \
	    cross-all

cross-all: $(STATIC) $(SHARED) $(CROSS_PROGS) $(CROSS_TESTS)

cross-test: deps cross all
	sh tools/scripts/cross-test.sh $(CROSS) $(SYSROOT) $(CROSS_BUILD) $(BUILD)

reliability: deps all
	sh tools/scripts/reliability.sh $(BUILD)

demo: deps all
	sh tools/scripts/demo.sh $(BUILD)

# Man pages from each program's --help and --version (help2man).
# The bridge's --help needs only the Python the machine has (its argument
# parser comes before MediaPipe's import).
MANS = $(INSTALL_PROGS:$(BUILD)/bin/%=$(BUILD)/man/%.1) $(BUILD)/man/sodnf-bridge-mediapipe.1
man: deps $(MANS)
$(BUILD)/man/%.1: $(BUILD)/bin/%
	@mkdir -p $(dir $@)
	$(SAY) MAN $@
	$(Q)help2man --no-info --no-discard-stderr --name="$$(sed -n 's/^$*	//p' dist/programs.txt)" \
	    --output=$@ $< || { rm -f $@; echo "man: help2man failed for $* (make deps installs it)" >&2; exit 1; }
$(BUILD)/man/sodnf-bridge-mediapipe.1: tools/bridge/sodnf-bridge-mediapipe
	@mkdir -p $(dir $@)
	$(SAY) MAN $@
	$(Q)help2man --no-info --no-discard-stderr --name="$$(sed -n 's/^sodnf-bridge-mediapipe	//p' dist/programs.txt)" \
	    --output=$@ $< || { rm -f $@; echo "man: help2man failed for the bridge (make deps installs it)" >&2; exit 1; }

PCDIR = $(DESTDIR)$(PREFIX)/lib/pkgconfig
install: deps all man
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib $(PCDIR) \
	    $(DESTDIR)$(PREFIX)/include/sodnf/lcm $(DESTDIR)$(PREFIX)/include/sodnf/offline \
	    $(DESTDIR)$(PREFIX)/share/sodnf/lcmtypes $(DESTDIR)$(PREFIX)/share/man/man1 \
	    $(DESTDIR)$(PREFIX)/lib/systemd/system
	install -m 755 $(INSTALL_PROGS) $(DESTDIR)$(PREFIX)/bin/
	install -m 644 $(L)/libsodnf.a $(L)/libsodnf-offline.a $(L)/libsodnf-lcm.a $(DESTDIR)$(PREFIX)/lib/
	for l in libsodnf libsodnf-offline libsodnf-lcm; do \
	    install -m 755 $(L)/$$l.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/ && \
	    ln -sf $$l.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/$$l.so.$(SOMAJOR) && \
	    ln -sf $$l.so.$(SOMAJOR) $(DESTDIR)$(PREFIX)/lib/$$l.so || exit 1; done
	install -m 644 include/sodnf/*.h $(DESTDIR)$(PREFIX)/include/sodnf/
	install -m 644 include/sodnf/lcm/*.h $(LCM_HDR) $(DESTDIR)$(PREFIX)/include/sodnf/lcm/
	install -m 644 include/sodnf/offline/*.h $(DESTDIR)$(PREFIX)/include/sodnf/offline/
	install -m 644 $(LCM_DEFS) $(DESTDIR)$(PREFIX)/share/sodnf/lcmtypes/
	install -d $(DESTDIR)$(PREFIX)/share/sodnf/python/sodnf
	install -m 644 $(BUILD)/lcmgen/python/sodnf/*.py $(DESTDIR)$(PREFIX)/share/sodnf/python/sodnf/
	if [ -f $(JAR) ]; then install -d $(DESTDIR)$(PREFIX)/share/java && \
	    install -m 644 $(JAR) $(DESTDIR)$(PREFIX)/share/java/; fi
	install -m 644 $(MANS) $(DESTDIR)$(PREFIX)/share/man/man1/
	for p in sodnf sodnf-lcm sodnf-offline; do \
	    sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' dist/$$p.pc.in > $(PCDIR)/$$p.pc || exit 1; done
	sed 's|/usr/local/bin/|$(PREFIX)/bin/|' dist/sodnfd.service > $(DESTDIR)$(PREFIX)/lib/systemd/system/sodnfd.service
	install -m 644 dist/sodnfd.conf $(DESTDIR)$(PREFIX)/share/sodnf/sodnfd.conf.example
	install -m 755 tools/bridge/sodnf-bridge-mediapipe $(DESTDIR)$(PREFIX)/bin/
	install -d $(DESTDIR)$(PREFIX)/share/sodnf/bridge
	install -m 644 tools/bridge/requirements.txt $(DESTDIR)$(PREFIX)/share/sodnf/bridge/
	install -d $(DESTDIR)$(PREFIX)/share/doc/sodnf/examples
	install -m 644 docs/examples/*.c $(DESTDIR)$(PREFIX)/share/doc/sodnf/examples/

clean:
	rm -rf build
