# The README's two commands: `make demo` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DSHEARLAB_WERROR=ON

.PHONY: demo test test-slow build deps deps-test configure format clean

deps:
	@scripts/install-deps.sh

deps-test:
	@scripts/install-deps.sh --test

configure:
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# 1. The main job: install, build, run the demo campaign end to end with its report.
demo: deps
	@$(MAKE) --no-print-directory build
	@scripts/demo.sh $(BUILD)

# 2. The tests: install, build, run every test but the slow ones; non-zero on failure.
test: deps-test
	@$(MAKE) --no-print-directory build
	@cd $(BUILD) && ctest --output-on-failure -LE slow -j$(JOBS)

# The long, paper-scale tests (label `slow`).
test-slow: deps-test
	@$(MAKE) --no-print-directory build
	@cd $(BUILD) && ctest --output-on-failure -L slow

format: configure
	@cmake --build $(BUILD) --target format

clean:
	rm -rf $(BUILD)
