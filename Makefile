# granseg: top-level driver around CMake. `make help` lists the targets.
BUILD_DIR  ?= build
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
export BUILD_DIR
MAKEFLAGS += --no-print-directory

.PHONY: all build deps configure test test-all bench validate validate-paper clean help

all: build

# Install missing Debian packages (a fresh machine self-installs; quiet otherwise).
deps:
	@bash scripts/install-deps.sh --check >/dev/null || bash scripts/install-deps.sh

# Configure once, then re-run the (fast) configure step on every build so the
# git revision compiled into the binaries always matches HEAD.
configure: deps
	@if [ -f $(BUILD_DIR)/CMakeCache.txt ]; then \
	  cmake -S . -B $(BUILD_DIR) >$(BUILD_DIR)/configure.log 2>&1 || { cat $(BUILD_DIR)/configure.log; exit 1; }; \
	else \
	  cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE); \
	fi

build: configure
	cmake --build $(BUILD_DIR) -j$(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) -L fast --no-tests=error --output-on-failure -j2

test-all: build
	ctest --test-dir $(BUILD_DIR) --no-tests=error --output-on-failure -j2

bench: build
	bash scripts/install-deps.sh --with-peers
	bash bench/run_all.sh

validate: build
	$(BUILD_DIR)/validation/granseg-validate --tier default --out results/validation

validate-paper: build
	$(BUILD_DIR)/validation/granseg-validate --tier paper --out results/validation

clean:
	rm -rf $(BUILD_DIR)

help:
	@echo "granseg make targets (build directory: $(BUILD_DIR)/)"
	@echo "  make | make build    install missing packages, configure, build (Release)"
	@echo "  make test            build, run the fast tests (what CI runs)"
	@echo "  make test-all        build, run every test (fast and slow)"
	@echo "  make bench           build, install LAMMPS, run bench/run_all.sh -> results/bench/"
	@echo "  make validate        build, run the default validation tier -> results/validation/"
	@echo "  make validate-paper  build, run the paper tier: results/record/ against the paper (+ paper-scale compacity runs)"
	@echo "  make clean           remove $(BUILD_DIR)/"
	@echo "Variables: BUILD_DIR=$(BUILD_DIR) BUILD_TYPE=$(BUILD_TYPE) JOBS=$(JOBS)"
