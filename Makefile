# The two commands of the README. Both install what is missing (as root), build,
# then run: `make demo` the main job, `make test` every test.
BUILD ?= build
BUILD_TYPE ?= RelWithDebInfo
CTEST_JOBS ?= 2
# ccache (deploy/install-deps.sh installs it) for rebuilds: paths relative to the clone and
# no build-folder hash, so clones at other paths and other build folders share the cache.
ifneq ($(shell command -v ccache 2>/dev/null),)
LAUNCHER := -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
export CCACHE_BASEDIR := $(CURDIR)
export CCACHE_NOHASHDIR := 1
endif

.PHONY: all deps configure build test sanitize fuzz demo bench format check clean

all: build

deps:
	@./deploy/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DSENSORNET_WERROR=ON $(LAUNCHER) > $(BUILD).configure.log 2>&1 \
	  || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD)

test: build
	cd $(BUILD) && ctest -j$(CTEST_JOBS) --output-on-failure --timeout 600

# The whole suite under ASan + UBSan (docs/reliability.md), in its own build folder. The DDS
# vendors' libraries are not instrumented: LeakSanitizer's reports inside them alone are
# suppressed (tests/support/lsan.supp), never ours. verify_asan_link_order=0: the tests'
# LD_PRELOAD shims come before the ASan runtime. new_delete_type_mismatch=0: Debian's Fast DDS
# 2.9 (built with statistics) frees every reader's and writer's StatisticsReaderImpl /
# StatisticsWriterImpl with a sized delete 8 bytes short, inside libfastrtps, on every
# delete_datareader/delete_datawriter; our own code's form of that bug (delete through a base
# without a virtual destructor) is an error at compile time (-Wdelete-non-virtual-dtor, -Werror).
ASAN_BUILD ?= build-asan
SANITIZE_ENV := ASAN_OPTIONS=detect_leaks=1:verify_asan_link_order=0:new_delete_type_mismatch=0 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/support/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
sanitize: deps
	@cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DSENSORNET_WERROR=ON \
	  -DSENSORNET_SANITIZE=ON $(LAUNCHER) > $(ASAN_BUILD).configure.log 2>&1 \
	  || (cat $(ASAN_BUILD).configure.log; exit 1)
	@cmake --build $(ASAN_BUILD)
	cd $(ASAN_BUILD) && $(SANITIZE_ENV) ctest -j$(CTEST_JOBS) --output-on-failure --timeout 1800

# The libFuzzer targets (clang), each for FUZZ_SECONDS, in build-fuzz (bench/fuzz/run-fuzz.sh).
FUZZ_SECONDS ?= 60
fuzz:
	@./bench/fuzz/run-fuzz.sh $(FUZZ_SECONDS) build-fuzz

demo: build
	@./deploy/demo.sh $(BUILD)

bench: build
	@./bench/run-all.sh $(BUILD)

format:
	@git ls-files -z '*.cpp' '*.hpp' | xargs -0 clang-format -i

# The repository checks CI runs before building (also ctests repo.*): no tracked file names
# a path outside the repository; every C++ source is formatted.
check: deps
	@./tests/repo/check_paths.sh
	@./tests/repo/check_format.sh

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
