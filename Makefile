# Top-level wrapper. Every target bootstraps what it needs (Debian packages, Python venv).
#   make demo     build, replay the bundled capture, stream output, write a plot
#   make test     every test: native ctest (+ ASan/UBSan), ARM64/ARMHF under qemu-user,
#                 Cortex-M4 size, pytest
#   make bench    benchmarks (tables of numbers, callgrind instruction counts)
#   make eval     the evaluation study (seed ch. 2/3 tables and figures into docs/eval/)
#   make fuzz     libFuzzer (clang) on every adapter and the daemon's readers for FUZZ_SECONDS
#                 each (default 30): executions per target and a total
#   make coverage branch coverage of the native test suite per directory (gcovr)
#   make install  cmake --install into $(DESTDIR)$(PREFIX)
#   make deb      Debian packages (CPack): trackd, libtrack0, libtrack-dev in build-deb/;
#                 DEB_ARCH="aarch64 armhf" cross-builds arm64/armhf ones (build-deb-<arch>/)
# Variables: BUILD (native build dir), PREFIX (/usr/local), DESTDIR, JOBS, DEB_ARCH (native).
BUILD   ?= build
PREFIX  ?= /usr/local
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
DEB_ARCH ?= native

.PHONY: all bootstrap bootstrap-native build demo test bench eval fuzz coverage install deb clean

all: build

bootstrap:
	@bash scripts/bootstrap.sh

bootstrap-native:
	@bash scripts/bootstrap.sh --native

build: bootstrap-native
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_INSTALL_PREFIX=$(PREFIX) $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j$(JOBS)

demo: build
	@bash scripts/demo.sh $(BUILD)

test: bootstrap
	@bash scripts/test.sh $(BUILD)

bench: build
	@bash scripts/bench.sh $(BUILD)

eval: build
	@bash scripts/eval.sh $(BUILD)

fuzz: bootstrap-native
	@bash scripts/fuzz.sh

coverage: bootstrap-native
	@bash scripts/coverage.sh

install: build
	@DESTDIR=$(DESTDIR) cmake --install $(BUILD) --prefix $(PREFIX)

# Cross packages need the ARM toolchains of the full bootstrap.
deb: $(if $(filter-out native,$(DEB_ARCH)),bootstrap,bootstrap-native)
	@bash scripts/deb.sh $(DEB_ARCH)

clean:
	rm -rf $(BUILD) build-asan build-aarch64 build-armhf build-cortex-m4 build-coverage build-fuzz \
	  build-deb build-deb-aarch64 build-deb-armhf out
