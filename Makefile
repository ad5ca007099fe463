# sodnf build. Everything is overridable: make CC=aarch64-linux-gnu-gcc
# CFLAGS=-O2 PREFIX=/opt/sodnf. No host-specific flags by default: the hot
# loops dispatch at run time (src/kernels.c).

CC       ?= cc
CXX      ?= g++
PREFIX   ?= /usr/local
DESTDIR  ?=
CFLAGS   ?= -O3 -g
CXXFLAGS ?= -O2 -g
BUILD    ?= build
SAN      ?=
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
CPPFLAGS += -Iinclude -I$(BUILD)/lcmgen -D_POSIX_C_SOURCE=200809L
# ISO C mode already forbids fma contraction; say so, since the kernels'
# bit-identical dispatch depends on it.
ALLCFLAGS = $(WARN) $(CFLAGS) -ffp-contract=off $(SAN)
LDLIBS_CORE = -lfftw3 -lm
LDLIBS_LCM  = -llcm
# OpenCV 4 has no C API: only the picture tool and the k-means baseline
# (C++, tools/cv/) use it, never the daemon or the library.
CV_CFLAGS   = -I/usr/include/opencv4
CV_LIBS     = -lopencv_imgcodecs -lopencv_imgproc -lopencv_core
CV_TOOLS    = sodnf-group

ifneq ($(SAN),)
LDFLAGS += $(SAN)
endif

LIB_SRC  = $(filter-out src/sodnfd.c,$(wildcard src/*.c))
LIB_OBJ  = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
LCM_DEFS = $(wildcard lcmtypes/*.lcm)
LCM_SRC  = $(LCM_DEFS:lcmtypes/%.lcm=$(BUILD)/lcmgen/%.c)
LCM_OBJ  = $(LCM_SRC:$(BUILD)/lcmgen/%.c=$(BUILD)/obj/lcm_%.o)

TOOLS_C  = $(wildcard tools/*.c)
TOOLS_CXX = $(wildcard tools/*.cpp)
TOOLS    = $(TOOLS_C:tools/%.c=$(BUILD)/bin/%) $(TOOLS_CXX:tools/%.cpp=$(BUILD)/bin/%)
# LCM glue shared by the programs (the library itself has no LCM)
COMMON_SRC = $(wildcard tools/common/*.c)
COMMON_OBJ = $(COMMON_SRC:tools/common/%.c=$(BUILD)/obj/common_%.o)
TEST_SRC = $(wildcard tests/test_*.c)
TEST_CXX = $(wildcard tests/test_*.cpp)
TESTS    = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%) $(TEST_CXX:tests/%.cpp=$(BUILD)/tests/%)
# The allocation-counting test interposes malloc itself, which the
# sanitizers also do: it runs in the plain build only.
SAN_TESTS = $(filter-out $(BUILD)/tests/test_alloc,$(TESTS))

.PHONY: all deps test test-plain test-san bench demo regimes eval-sim eval-real eval-seg fuzz reliability install clean
.SUFFIXES:
# keep lcm-gen output: it is an input of the build, not a temporary
.SECONDARY:

all: $(BUILD)/libsodnf.a $(BUILD)/liblcmtypes.a $(BUILD)/libtools.a $(TOOLS) $(BUILD)/bin/sodnfd

deps:
	@sh tools/deps.sh

# lcm-gen names its output after the package and struct; our .lcm files are
# named the same way, so one .lcm maps to one .c/.h pair.
$(BUILD)/lcmgen/%.c $(BUILD)/lcmgen/%.h: lcmtypes/%.lcm
	@mkdir -p $(BUILD)/lcmgen
	$(SAY) GEN $<
	$(Q)lcm-gen -c --c-cpath $(BUILD)/lcmgen --c-hpath $(BUILD)/lcmgen $<

$(BUILD)/obj/%.o: src/%.c $(wildcard include/sodnf/*.h) $(wildcard src/*.h) | $(LCM_SRC)
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) $(ALLCFLAGS) -c $< -o $@

# Generated code is LCM's, not ours: build it without -Werror/-Wpedantic.
$(BUILD)/obj/lcm_%.o: $(BUILD)/lcmgen/%.c
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) -std=gnu11 $(CFLAGS) $(SAN) -w -c $< -o $@

# The kernels may contract into FMA (see src/kernels.h).
$(BUILD)/obj/kernels.o: ALLCFLAGS += -ffp-contract=fast

$(BUILD)/libsodnf.a: $(LIB_OBJ)
	@rm -f $@
	$(SAY) AR $@
	$(Q)ar rcs $@ $^

$(BUILD)/liblcmtypes.a: $(LCM_OBJ)
	@rm -f $@
	$(SAY) AR $@
	$(Q)ar rcs $@ $^

$(BUILD)/obj/common_%.o: tools/common/%.c $(wildcard tools/common/*.h) $(wildcard include/sodnf/*.h) | $(LCM_SRC)
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) $(ALLCFLAGS) -c $< -o $@

$(BUILD)/libtools.a: $(COMMON_OBJ)
	@rm -f $@
	$(SAY) AR $@
	$(Q)ar rcs $@ $^

LINK_ALL = $(BUILD)/libtools.a $(BUILD)/libsodnf.a $(BUILD)/liblcmtypes.a
DEPS_ALL = $(LINK_ALL) $(wildcard include/sodnf/*.h) $(wildcard tools/common/*.h)

$(BUILD)/bin/%: tools/%.c $(DEPS_ALL)
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) -Itools/common -Isrc $(ALLCFLAGS) $< -o $@ $(LDFLAGS) $(LINK_ALL) $(LDLIBS_LCM) $(LDLIBS_CORE)

$(BUILD)/obj/cv_%.o: tools/cv/%.cpp tools/cv/%.h
	@mkdir -p $(dir $@)
	$(SAY) CXX $@
	$(Q)$(CXX) $(CV_CFLAGS) -Itools/cv $(CXXFLAGS) $(SAN) -Wall -Wextra -Werror -c $< -o $@

# C tools that use the OpenCV baseline: linked by the C++ driver
$(BUILD)/bin/sodnf-group: tools/sodnf-group.c $(BUILD)/obj/cv_kmeans_cv.o $(DEPS_ALL)
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) -Itools/common -Itools/cv $(ALLCFLAGS) -c $< -o $(BUILD)/obj/sodnf-group.o
	$(Q)$(CXX) $(SAN) -o $@ $(BUILD)/obj/sodnf-group.o $(BUILD)/obj/cv_kmeans_cv.o $(LDFLAGS) $(LINK_ALL) $(CV_LIBS) $(LDLIBS_LCM) $(LDLIBS_CORE)

$(BUILD)/bin/%: tools/%.cpp $(DEPS_ALL) $(wildcard tools/cv/*.h)
	@mkdir -p $(dir $@)
	$(SAY) CXX $@
	$(Q)$(CXX) $(CPPFLAGS) $(CV_CFLAGS) -Itools/common -Itools/cv $(CXXFLAGS) $(SAN) -std=c++17 -Wall -Wextra -Werror $< -o $@ $(LDFLAGS) $(LINK_ALL) $(CV_LIBS) $(LDLIBS_LCM) $(LDLIBS_CORE)

$(BUILD)/bin/sodnfd: src/sodnfd.c $(DEPS_ALL)
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) -Itools/common $(ALLCFLAGS) $< -o $@ $(LDFLAGS) $(LINK_ALL) $(LDLIBS_LCM) $(LDLIBS_CORE)

$(BUILD)/tests/%: tests/%.c $(DEPS_ALL) $(wildcard tests/*.h)
	@mkdir -p $(dir $@)
	$(SAY) CC $@
	$(Q)$(CC) $(CPPFLAGS) -Isrc -Itests -Itools/common $(ALLCFLAGS) $< -o $@ $(LDFLAGS) $(LINK_ALL) -lcmocka $(LDLIBS_LCM) $(LDLIBS_CORE)

$(BUILD)/tests/%: tests/%.cpp $(DEPS_ALL) $(wildcard tests/*.h)
	@mkdir -p $(dir $@)
	$(SAY) CXX $@
	$(Q)$(CXX) $(CPPFLAGS) $(CV_CFLAGS) -Isrc -Itests -Itools/common $(CXXFLAGS) $(SAN) -std=c++17 -Wall -Wextra -Werror $< -o $@ $(LDFLAGS) $(LINK_ALL) -lcmocka $(CV_LIBS) $(LDLIBS_LCM) $(LDLIBS_CORE)

# make test: the plain build, then the same tests under ASan + UBSan.
test: deps
	@$(MAKE) --no-print-directory test-plain
	@$(MAKE) --no-print-directory test-san BUILD=build/san \
	    SAN="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" CFLAGS="-O1 -g"
	@sh tests/summary.sh build/test-plain.log build/san/test-san.log

test-plain: all $(TESTS)
	@sh tests/run.sh $(BUILD) $(BUILD)/test-plain.log $(TESTS)

test-san: all $(SAN_TESTS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	    sh tests/run.sh $(BUILD) $(BUILD)/test-san.log $(SAN_TESTS)

bench: deps all
	$(BUILD)/bin/sodnf-bench
	sh tools/bench-scale.sh $(BUILD)

regimes: deps all
	sh tools/regimes.sh $(BUILD)

eval-sim: deps all
	sh tools/eval-sim.sh $(BUILD)

eval-real: deps all
	sh tools/eval-real.sh $(BUILD)

eval-seg: deps all
	sh tools/eval-seg.sh $(BUILD)

fuzz: deps all
	@sh tools/deps.sh clang libclang-rt-14-dev
	sh tools/fuzz.sh $(BUILD)

reliability: deps all
	sh tools/reliability.sh $(BUILD)

demo: deps all
	sh tools/demo.sh $(BUILD)

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include/sodnf
	install -m 755 $(TOOLS) $(BUILD)/bin/sodnfd $(DESTDIR)$(PREFIX)/bin/
	install -m 644 $(BUILD)/libsodnf.a $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/sodnf/*.h $(DESTDIR)$(PREFIX)/include/sodnf/
	install -d $(DESTDIR)$(PREFIX)/lib/systemd/system $(DESTDIR)$(PREFIX)/share/sodnf
	sed 's|/usr/local/bin/|$(PREFIX)/bin/|' dist/sodnfd.service > $(DESTDIR)$(PREFIX)/lib/systemd/system/sodnfd.service
	install -m 644 dist/sodnfd.conf $(DESTDIR)$(PREFIX)/share/sodnf/sodnfd.conf.example

clean:
	rm -rf build
