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

.PHONY: all deps configure build test demo bench format check clean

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
