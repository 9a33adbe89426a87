# wavetex build. `make` builds the shared and static library and the CLI;
# `make check` runs every test; `make V=1` shows the commands; `WERROR=1` adds
# -Werror (CI sets it); `make sanitize` runs the C-path tests under ASan+UBSan.

BUILD   ?= build
PREFIX  ?= /usr/local
DESTDIR ?=
CC      ?= cc
CXX     ?= c++
PYTHON  ?= /usr/bin/python3

# The version is set in one place, include/wavetex.h (WT_VERSION_MAJOR,
# _MINOR, _PATCH): wt_version_string() and `wavetex --version` compile it in,
# the soname's number and the pkg-config file's Version are read from it here
# (make examples-check checks that all four agree).
wt_header_version = $(shell sed -n 's/^.define WT_VERSION_$(1)  *\([0-9][0-9]*\)[[:space:]]*$$/\1/p' include/wavetex.h)
VERSION_MAJOR := $(call wt_header_version,MAJOR)
VERSION_MINOR := $(call wt_header_version,MINOR)
VERSION_PATCH := $(call wt_header_version,PATCH)
ifneq ($(words $(VERSION_MAJOR) $(VERSION_MINOR) $(VERSION_PATCH)),3)
$(error cannot read WT_VERSION_MAJOR/MINOR/PATCH from include/wavetex.h)
endif
VERSION       := $(VERSION_MAJOR).$(VERSION_MINOR).$(VERSION_PATCH)
SONAME        := libwavetex.so.$(VERSION_MAJOR)

ifeq ($(V),1)
Q :=
else
Q := @
endif

PKGS_C   := OpenCL
CL_CFLAGS  := $(shell pkg-config --cflags $(PKGS_C))
CL_LIBS    := $(shell pkg-config --libs $(PKGS_C))
OIIO_CFLAGS := $(shell pkg-config --cflags OpenImageIO)
OIIO_LIBS   := $(shell pkg-config --libs OpenImageIO)
CHECK_CFLAGS := $(shell pkg-config --cflags check)
CHECK_LIBS   := $(shell pkg-config --libs check)

WARN    := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
           -Wpointer-arith -Wcast-qual -Wformat=2
ifeq ($(WERROR),1)
WARN    += -Werror
endif
OPT     ?= -O2 -g
CFLAGS_ALL   = -std=c99 -D_POSIX_C_SOURCE=200809L -pthread $(OPT) $(WARN) -Iinclude -Ilib \
               -DCL_TARGET_OPENCL_VERSION=120 $(CL_CFLAGS) $(EXTRA_CFLAGS)
CXXFLAGS_ALL = -std=c++17 $(OPT) -Wall -Wextra -Iinclude $(OIIO_CFLAGS) $(EXTRA_CFLAGS)
LDFLAGS_ALL  = -pthread $(EXTRA_LDFLAGS)
ifeq ($(SANITIZE),1)
EXTRA_CFLAGS  += -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
EXTRA_LDFLAGS += -fsanitize=address,undefined
endif

# lib/ has a folder per pipeline stage (docs/architecture.md).
LIB_SRC   := $(sort $(wildcard lib/*/*.c))
LIB_HDR   := $(wildcard lib/*/*.h lib/*/*.inc)
KERNELS   := $(sort $(wildcard kernels/*/*.cl))
CLI_SRC   := $(sort $(wildcard cli/*.c))
CLI_CXX   := $(sort $(wildcard cli/*.cpp))
TEST_SRC  := $(sort $(wildcard tests/*.c))

LIB_OBJ   := $(patsubst %.c,$(BUILD)/obj/%.o,$(LIB_SRC)) $(BUILD)/obj/gen/kernels_embedded.o
CLI_OBJ   := $(patsubst %.c,$(BUILD)/obj/%.o,$(CLI_SRC))
OIIO_OBJ  := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(CLI_CXX))
TEST_OBJ  := $(patsubst %.c,$(BUILD)/obj/%.o,$(TEST_SRC))

SHLIB     := $(BUILD)/libwavetex.so
STLIB     := $(BUILD)/libwavetex.a
CLI       := $(BUILD)/wavetex
# The CLI's OpenImageIO module, loaded on first use (cli/image_io.c).
OIIO_MOD  := $(BUILD)/wavetex-oiio.so
TESTBIN   := $(BUILD)/check_wavetex
MERGEBENCH := $(BUILD)/merge_bench
PCFILE    := $(BUILD)/wavetex.pc

.PHONY: all check check-unit check-cli check-pywt check-oclgrind sanitize tsan bench bench-sizes trade recipes demo install clean
all: $(SHLIB) $(STLIB) $(CLI) $(OIIO_MOD) $(PCFILE) $(MERGEBENCH)

$(BUILD)/obj/lib/%.o: lib/%.c include/wavetex.h $(LIB_HDR)
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC      $<")
	$(Q)$(CC) $(CFLAGS_ALL) -fPIC -fvisibility=hidden -DWT_BUILDING_LIBRARY -c $< -o $@

# Kernel sources become C arrays with an explicit length (scripts/embed-kernels.sh).
$(BUILD)/gen/kernels_embedded.c: $(KERNELS) scripts/embed-kernels.sh
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  EMBED   $(KERNELS)")
	$(Q)sh scripts/embed-kernels.sh $@ $(KERNELS)

$(BUILD)/obj/gen/kernels_embedded.o: $(BUILD)/gen/kernels_embedded.c lib/opencl/kernel_sources.h
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(CFLAGS_ALL) -fPIC -fvisibility=hidden -c $< -o $@

$(BUILD)/obj/cli/%.o: cli/%.c include/wavetex.h $(wildcard cli/*.h)
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC      $<")
	$(Q)$(CC) $(CFLAGS_ALL) -Icli -c $< -o $@

$(BUILD)/obj/cli/%.o: cli/%.cpp $(wildcard cli/*.h)
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CXX     $<")
	$(Q)$(CXX) $(CXXFLAGS_ALL) -fPIC -Icli -c $< -o $@

$(BUILD)/obj/tests/%.o: tests/%.c include/wavetex.h $(LIB_HDR) $(wildcard tests/*.h)
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC      $<")
	$(Q)$(CC) $(CFLAGS_ALL) $(CHECK_CFLAGS) -Itests -c $< -o $@

$(SHLIB): $(LIB_OBJ)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) -shared -Wl,-soname,$(SONAME) -o $(BUILD)/$(SONAME) $^ $(LDFLAGS_ALL) $(CL_LIBS) -lm
	$(Q)ln -sf $(SONAME) $@

$(STLIB): $(LIB_OBJ)
	@$(if $(Q),echo "  AR      $@")
	$(Q)rm -f $@ && ar rcs $@ $^

# The CLI links the shared library, so it can use only the public ABI. It
# does not link OpenImageIO: the module below is loaded when a file needs it.
$(CLI): $(CLI_OBJ) $(SHLIB)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) -o $@ $(CLI_OBJ) -L$(BUILD) -lwavetex -Wl,-rpath,'$$ORIGIN:$$ORIGIN/../lib' $(LDFLAGS_ALL) -ldl -lm

$(OIIO_MOD): $(OIIO_OBJ)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CXX) -shared -o $@ $(OIIO_OBJ) $(LDFLAGS_ALL) $(OIIO_LIBS)

# Tests link the static library, so they may reach internal functions.
$(TESTBIN): $(TEST_OBJ) $(STLIB)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) -o $@ $(TEST_OBJ) $(STLIB) $(LDFLAGS_ALL) $(CHECK_LIBS) $(CL_LIBS) -lm

# The merge benchmark links the static library (internal functions).
$(MERGEBENCH): bench/merge_bench.c $(STLIB) include/wavetex.h $(LIB_HDR)
	@$(if $(Q),echo "  CCLD    $@")
	$(Q)$(CC) $(CFLAGS_ALL) -o $@ bench/merge_bench.c $(STLIB) $(LDFLAGS_ALL) $(CL_LIBS) -lm

# The portability program links the static library too (internal functions).
PORT_SRC  := $(sort $(wildcard tests/portability/*.c))
PORTBIN   := $(BUILD)/portability
$(PORTBIN): $(PORT_SRC) $(STLIB) include/wavetex.h $(LIB_HDR) $(wildcard tests/*.h tests/portability/*.h)
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CCLD    $@")
	$(Q)$(CC) $(CFLAGS_ALL) -Itests -o $@ $(PORT_SRC) $(STLIB) $(LDFLAGS_ALL) $(CL_LIBS) -lm

$(PCFILE): Makefile include/wavetex.h
	@mkdir -p $(BUILD)
	$(Q)printf 'prefix=%s\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n\nName: wavetex\nDescription: Wavelet based space-variant texture resampling\nVersion: %s\nRequires.private: OpenCL\nLibs: -L$${libdir} -lwavetex\nLibs.private: -lm\nCflags: -I$${includedir}\n' '$(PREFIX)' '$(VERSION)' > $@

# ---- tests
# Check suites (OpenCL ones on every device found; cold kernel builds need a
# raised timeout), then the CLI golden tests, the PyWavelets comparison and
# the kernels under Oclgrind.
# (fuzz-regress: the fuzzing corpora and saved crashes replayed, where clang
# is installed: scripts/setup.sh installs it.)
check: check-layers check-unit check-cli check-extremes check-pywt check-oclgrind check-portability \
       $(if $(shell command -v clang 2>/dev/null),fuzz-regress)

# lib/'s stages (docs/architecture.md): no include or call reaches a later
# stage, and no files include or call each other in a circle.
.PHONY: check-layers
check-layers: $(SHLIB)
	$(PYTHON) scripts/lib_layers.py -v $(BUILD)/obj/lib

check-unit: $(TESTBIN)
	CK_DEFAULT_TIMEOUT=300 CK_FORK=no $(TESTBIN)

check-cli: $(CLI) $(OIIO_MOD)
	sh tests/cli/run.sh $(CLI)
	sh tests/cli/examples.sh $(CLI)

# docs/cli.md's option reference, rewritten from the option table through
# every command's --help (check-cli fails while it is stale).
.PHONY: cli-doc
cli-doc: $(CLI)
	sh scripts/cli_options_doc.sh $(CLI)

# The OpenCL runtime aborting as out of memory, at a call it names
# (tests/faults/cl_abort.c), preloaded by the catalogue's opencl-abort cases.
CL_ABORT_SHIM := $(BUILD)/cl_abort.so
$(CL_ABORT_SHIM): tests/faults/cl_abort.c
	@mkdir -p $(@D)
	$(CC) -std=c99 -O1 -Wall -Wextra -shared -fPIC $(CL_CFLAGS) $< -o $@ -ldl

# The catalogue of extreme and bad input (docs/reliability.md), on the C
# path and on OpenCL where a device exists.
.PHONY: check-extremes
check-extremes: $(CLI) $(OIIO_MOD) $(CL_ABORT_SHIM)
	sh tests/extremes/run.sh $(CLI)

check-pywt: $(SHLIB) $(CLI) $(OIIO_MOD)
	$(PYTHON) tests/pywt_compare.py --lib $(SHLIB) --cli $(CLI)

check-oclgrind: $(TESTBIN) $(PORTBIN)
	sh tests/oclgrind.sh $(TESTBIN) $(PORTBIN)

# Every kernel on every OpenCL device against the C reference (prints the
# devices it ran on; tests/portability/portability.c).
.PHONY: check-portability
check-portability: $(PORTBIN)
	$(PORTBIN)

# Fuzzing (tests/fuzz/, docs/reliability.md): libFuzzer harnesses built with
# clang, ASan and UBSan into $(BUILD)/fuzz; `make fuzz` runs each for
# FUZZ_SECONDS (default 60) from its corpus in tests/fuzz/corpus/NAME, to
# which it adds what it finds; a crash is saved under tests/fuzz/crashes/ and
# fails the run. `make fuzz-regress` replays the corpora and saved crashes
# once (in make check when clang is present). `make fuzz-long` runs each
# until FUZZ_LONG_RUNS executions (default 10^6), at most FUZZ_LONG_CAP
# seconds each (default 3600); falling short fails it. Not in CI.
# The library is built without libFuzzer's comparison tracing (trace-cmp):
# most of its traced comparisons are UBSan's own checks (a pointer's
# alignment, its arithmetic), which always pass and guide nothing, and
# the tracing took 60 % of the warp harness's time (perf, docs/
# reliability.md); its edge coverage and every sanitizer check stay. The CLI objects keep the tracing
# (the options and read harnesses' parsers compare characters), and so does
# each harness itself.
FUZZ_BUILD   := $(BUILD)/fuzz
FUZZ_LIB     := $(FUZZ_BUILD)/lib/libwavetex.a
FUZZERS      := texture mapping warp options read
FUZZ_SECONDS ?= 60
FUZZ_LONG_RUNS ?= 1000000
FUZZ_LONG_CAP  ?= 3600
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_BINS    := $(patsubst %,$(FUZZ_BUILD)/fuzz_%,$(FUZZERS))
FUZZ_CLI_OBJ := $(patsubst %,$(FUZZ_BUILD)/obj/cli/%.o,options progress transform image_io image_size out_file)
.PHONY: fuzz fuzz-build fuzz-regress fuzz-long
fuzz-build:
	$(MAKE) BUILD=$(FUZZ_BUILD)/lib CC=clang CXX=clang++ OPT="-O1 -g" \
	    EXTRA_CFLAGS="-fsanitize=fuzzer-no-link -fno-sanitize-coverage=trace-cmp $(FUZZ_SAN)" \
	    EXTRA_LDFLAGS="$(FUZZ_SAN)" $(FUZZ_LIB)
	$(MAKE) BUILD=$(FUZZ_BUILD) CC=clang CXX=clang++ OPT="-O1 -g" \
	    EXTRA_CFLAGS="-fsanitize=fuzzer-no-link $(FUZZ_SAN)" EXTRA_LDFLAGS="$(FUZZ_SAN)" \
	    $(FUZZ_BUILD)/wavetex-oiio.so $(FUZZ_CLI_OBJ)
	$(MAKE) $(FUZZ_BINS)
$(FUZZ_BUILD)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_util.h $(FUZZ_LIB) $(FUZZ_CLI_OBJ)
	@$(if $(Q),echo "  FUZZ    $@")
	$(Q)clang -std=c99 -D_POSIX_C_SOURCE=200809L -O1 -g -fsanitize=fuzzer $(FUZZ_SAN) -Iinclude \
	    -Ilib -Icli -DCL_TARGET_OPENCL_VERSION=120 $< $(FUZZ_CLI_OBJ) $(FUZZ_LIB) \
	    -o $@ -pthread $(CL_LIBS) -ldl -lm
fuzz: fuzz-build
	sh scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZERS)
fuzz-regress: fuzz-build
	sh scripts/fuzz.sh $(FUZZ_BUILD) 0 $(FUZZERS)
fuzz-long: fuzz-build
	FUZZ_RUNS=$(FUZZ_LONG_RUNS) sh scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_LONG_CAP) $(FUZZERS)

# The worker threads of the warp under ThreadSanitizer (C path, OpenCL
# suites excluded as for sanitize, and the interp suite's numerics, which
# take over ten minutes there): any data race fails the run.
tsan:
	$(MAKE) BUILD=$(BUILD)/tsan OPT="-O1 -g" EXTRA_CFLAGS=-fsanitize=thread \
	    EXTRA_LDFLAGS=-fsanitize=thread $(BUILD)/tsan/check_wavetex
	TSAN_OPTIONS=halt_on_error=1 CK_EXCLUDE_TAGS="opencl numerics" CK_FORK=no CK_DEFAULT_TIMEOUT=600 \
	    $(BUILD)/tsan/check_wavetex

# C path under AddressSanitizer + UndefinedBehaviorSanitizer (OpenCL suites
# excluded: the ICD and PoCL are not instrumented).
sanitize:
	$(MAKE) BUILD=$(BUILD)/asan SANITIZE=1 OPT="-O1 -g" $(BUILD)/asan/check_wavetex
	ASAN_OPTIONS=detect_leaks=1 CK_EXCLUDE_TAGS=opencl CK_FORK=no CK_DEFAULT_TIMEOUT=300 $(BUILD)/asan/check_wavetex

# Every allocation along a small scene failed in turn (tests/alloc/,
# docs/reliability.md): clean statuses, no leak, under ASan and UBSan; then
# every allocation of six CLI commands, the whole process's (an LD_PRELOAD
# shim): exit 0 with the right image or 1 with OUT untouched.
.PHONY: alloc-sweep
alloc-sweep:
	$(MAKE) BUILD=$(BUILD)/asan SANITIZE=1 OPT="-O1 -g" $(BUILD)/asan/libwavetex.a
	$(CC) -std=c99 -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -Iinclude \
	    tests/alloc/alloc_sweep.c $(BUILD)/asan/libwavetex.a -o $(BUILD)/asan/alloc_sweep \
	    -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -pthread $(CL_LIBS) -lm
	ASAN_OPTIONS=detect_leaks=1 $(BUILD)/asan/alloc_sweep
	$(MAKE) $(CLI)
	$(CC) -std=c99 -O1 -g -Wall -Wextra -shared -fPIC tests/alloc/fail_alloc.c \
	    -o $(BUILD)/fail_alloc.so
	sh tests/alloc/cli_sweep.sh $(CLI) $(BUILD)/fail_alloc.so

# Every OpenCL call a device can fail along a small device scene failed in
# turn, as an exhausted device, a buffer too large and a lost queue
# (tests/faults/, docs/reliability.md), under ASan and UBSan; exit 77 (a
# skip) where there is no OpenCL device.
CL_FAULT_WRAPS := clCreateBuffer clReleaseMemObject clCreateKernel clReleaseKernel \
                  clBuildProgram clCreateProgramWithSource clReleaseProgram clReleaseEvent \
                  clEnqueueWriteBuffer clEnqueueReadBuffer clEnqueueNDRangeKernel clFinish \
                  clFlush clWaitForEvents
.PHONY: opencl-faults
opencl-faults:
	$(MAKE) BUILD=$(BUILD)/asan SANITIZE=1 OPT="-O1 -g" $(BUILD)/asan/libwavetex.a
	$(CC) -std=c99 -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -Iinclude \
	    -DCL_TARGET_OPENCL_VERSION=120 $(CL_CFLAGS) tests/faults/opencl_faults.c \
	    $(BUILD)/asan/libwavetex.a -o $(BUILD)/asan/opencl_faults \
	    $(foreach f,$(CL_FAULT_WRAPS),-Wl,--wrap=$(f)) -pthread $(CL_LIBS) -lm
	ASAN_OPTIONS=detect_leaks=0 $(BUILD)/asan/opencl_faults; rc=$$?; \
	    if [ $$rc = 77 ]; then echo "opencl-faults: skipped (no OpenCL device)"; else exit $$rc; fi

# BENCH_QUICK=1 makes scripts/bench_interp.sh small (a check of the script).
bench: $(CLI) $(OIIO_MOD) $(MERGEBENCH)
	sh scripts/bench.sh $(CLI)
	$(MERGEBENCH)
	sh scripts/bench_interp.sh $(CLI)
	sh scripts/bench_sizes.sh $(CLI)

# Cost per pixel against the texture's size (odd and prime sides; about 1 minute).
bench-sizes: $(CLI) $(OIIO_MOD)
	sh scripts/bench_sizes.sh $(CLI)

# docs/trade.md and docs/trade/: `wavetex bench trade` on every built-in
# scene and a photograph (about 15 minutes; TRADE_QUICK=1 checks the script
# into /tmp).
trade: $(CLI)
	sh scripts/trade.sh $(CLI)

# docs/recipes/: the pictures of docs/cli.md's recipes (about a minute).
recipes: $(CLI) $(OIIO_MOD)
	sh scripts/recipes.sh $(CLI)

demo: $(CLI) $(OIIO_MOD)
	$(CLI) demo --out demo-out

install: all
	install -d $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 include/wavetex.h $(DESTDIR)$(PREFIX)/include/
	install -m 755 $(BUILD)/$(SONAME) $(DESTDIR)$(PREFIX)/lib/
	ln -sf $(SONAME) $(DESTDIR)$(PREFIX)/lib/libwavetex.so
	install -m 644 $(STLIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 $(PCFILE) $(DESTDIR)$(PREFIX)/lib/pkgconfig/
	install -m 755 $(CLI) $(DESTDIR)$(PREFIX)/bin/
	install -d $(DESTDIR)$(PREFIX)/lib/wavetex
	install -m 755 $(OIIO_MOD) $(DESTDIR)$(PREFIX)/lib/wavetex/

# ---- The library as a product (examples/README.md, docs/abi.md)
# examples/ built with `pkg-config wavetex` against a staged `make install`
# and run (the C program, and the Python one through ctypes with its struct
# layouts checked against the header); the version numbers must agree.
EX_STAGE  := $(abspath $(BUILD)/stage)
EX_PREFIX := /usr/local
.PHONY: examples-check
examples-check: all
	rm -rf $(EX_STAGE)
	$(MAKE) --no-print-directory install DESTDIR=$(EX_STAGE) PREFIX=$(EX_PREFIX)
	CC='$(CC)' PYTHON='$(PYTHON)' sh scripts/examples_check.sh $(EX_STAGE) $(EX_PREFIX) \
	    $(BUILD)/examples

# The exported ABI against abi/libwavetex.abi (libabigail's abidiff); it needs
# DWARF: the library of this build when OPT has -g (the default), else one
# built with -g in $(BUILD)/abi.
ABI_BASELINE := abi/libwavetex.abi
ifneq ($(filter -g%,$(OPT)),)
ABI_LIB := $(SHLIB)
ABI_DEP := $(SHLIB)
else
ABI_LIB := $(BUILD)/abi/libwavetex.so
ABI_DEP := abi-lib
endif
.PHONY: abi-check abi-baseline abi-lib
abi-lib:
	$(MAKE) BUILD=$(BUILD)/abi OPT="-O2 -g" $(BUILD)/abi/libwavetex.so

abi-check: $(ABI_DEP)
	sh scripts/abi_check.sh check $(ABI_BASELINE) $(ABI_LIB)

abi-baseline: $(ABI_DEP)
	sh scripts/abi_check.sh baseline $(ABI_BASELINE) $(ABI_LIB)

clean:
	rm -rf $(BUILD) demo-out
