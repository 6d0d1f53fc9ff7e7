# The two commands of the README. Both install what is missing (as root), build,
# then run: `make demo` the main job, `make test` every test.
BUILD ?= build
BUILD_TYPE ?= RelWithDebInfo
CTEST_JOBS ?= 2

.PHONY: all deps configure build test demo bench format clean

all: build

deps:
	@./deploy/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DSENSORNET_WERROR=ON > $(BUILD).configure.log 2>&1 \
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
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
