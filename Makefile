# sbw4ws: build, package, run and test the FMUs.
#   make          build the library, package dist/*.fmu, run the main job (the whole car, sbw4ws-sim)
#   make test     formatting, lints (rustfmt, clippy, ruff, mypy), Rust tests and the Python/fmpy suite
#   make bench    criterion benchmarks and the Python benchmark script

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
LIB := target/release/libsbw4ws.so
# The shipped binaries are built with Cargo.toml's profile `fmu` (release with fat LTO, one
# codegen unit, no symbol tables); the tests use `release`.
# The win64 binaries are built when the cross toolchain is there (rustup target
# x86_64-pc-windows-gnu and gcc-mingw-w64-x86-64; .ci/run installs both).
WIN_TARGET := x86_64-pc-windows-gnu
WIN_DLL := target/$(WIN_TARGET)/fmu/sbw4ws.dll
HAVE_WIN_TARGET := $(shell rustup target list --installed 2>/dev/null | grep -qx $(WIN_TARGET) && echo yes)
HAVE_MINGW := $(shell command -v x86_64-w64-mingw32-gcc >/dev/null && echo yes)
HAVE_WIN := $(and $(HAVE_WIN_TARGET),$(HAVE_MINGW))
# What is missing for the win64 binaries, said exactly in the build's note.
WIN_MISSING = $(strip $(if $(HAVE_WIN_TARGET),,the rustup target $(WIN_TARGET) (rustup target add $(WIN_TARGET))) $(if $(HAVE_MINGW),,$(if $(HAVE_WIN_TARGET),,and )MinGW's x86_64-w64-mingw32-gcc (Debian package gcc-mingw-w64-x86-64)))
# linux64 is linked against glibc $(GLIBC) (the manylinux2014 baseline) and darwin64 is one
# universal x86_64 + arm64 library, both with cargo-zigbuild and zig (the pip packages
# cargo-zigbuild and ziglang of requirements.txt, in the venv) and, for darwin64, the rustup
# targets x86_64-apple-darwin and aarch64-apple-darwin (.ci/run adds them). Without zig the
# packaged linux64 library is the native build (it then needs this machine's glibc).
# The tests are looked for when the recipe runs, after the venv exists (hence `=`).
GLIBC := 2.17
LINUX_TARGET := x86_64-unknown-linux-gnu
LINUX_LIB := target/$(LINUX_TARGET)/fmu/libsbw4ws.so
MAC_LIB := target/universal2-apple-darwin/fmu/libsbw4ws.dylib
ZIGBUILD = PATH="$(CURDIR)/$(VENV)/bin:$$PATH" cargo zigbuild --profile fmu --lib
# The shipped binaries name no path of this machine, so any checkout builds the same bytes.
SHIPPED_RUSTFLAGS := --remap-path-prefix=$(CURDIR)=/sbw4ws --remap-path-prefix=$(or $(CARGO_HOME),$(HOME)/.cargo)=/cargo
MAC_RUSTFLAGS := $(SHIPPED_RUSTFLAGS) -C link-arg=-Wl,-install_name,@rpath/libsbw4ws.dylib
HAVE_ZIG = $(shell test -x $(VENV)/bin/cargo-zigbuild && $(PY) -m ziglang version >/dev/null 2>&1 && echo yes)
MAC_TARGETS := x86_64-apple-darwin aarch64-apple-darwin
MISSING_MAC_TARGETS := $(strip $(shell installed="$$(rustup target list --installed 2>/dev/null)"; for t in $(MAC_TARGETS); do echo "$$installed" | grep -qx $$t || echo $$t; done))
HAVE_MAC = $(if $(MISSING_MAC_TARGETS),,yes)
# What is missing for the darwin64 binaries, said exactly in the build's note.
MAC_MISSING = $(strip $(if $(HAVE_ZIG),,cargo-zigbuild and zig in $(VENV) (pip packages cargo-zigbuild and ziglang of requirements.txt)) $(if $(MISSING_MAC_TARGETS),$(if $(HAVE_ZIG),,and )the rustup target$(if $(word 2,$(MISSING_MAC_TARGETS)),s) $(MISSING_MAC_TARGETS) (rustup target add $(MISSING_MAC_TARGETS))))
RUSTC_VERSION = $(shell rustc --version)
ZIG_TOOLS = $(shell $(VENV)/bin/cargo-zigbuild --version) with zig $(shell $(PY) -m ziglang version)
LINUX_ZIG_ARGS = --linux64 $(LINUX_LIB) --built-with "linux64=$(ZIG_TOOLS), target $(LINUX_TARGET).$(GLIBC) (glibc $(GLIBC) symbols), Cargo profile fmu; $(RUSTC_VERSION)" --needs "linux64=x86_64 Linux with glibc $(GLIBC) or newer (libc, libm, libpthread, libdl)"
LINUX_NATIVE_ARGS = --linux64 $(LIB) --built-with "linux64=cargo build (native, this machine's glibc); $(RUSTC_VERSION)"
WIN_ARGS = --win64 $(WIN_DLL) --built-with "win64=cargo build --profile fmu --target $(WIN_TARGET) with MinGW gcc $(shell x86_64-w64-mingw32-gcc -dumpversion 2>/dev/null); $(RUSTC_VERSION)" --needs "win64=x86_64 Windows; system DLLs only"
MAC_ARGS = --darwin64 $(MAC_LIB) --built-with "darwin64=$(ZIG_TOOLS), target universal2-apple-darwin (x86_64 + arm64, without Apple's SDK), Cargo profile fmu; $(RUSTC_VERSION)" --needs "darwin64=macOS 10.12 or newer on x86_64, macOS 11 or newer on arm64"
PACKAGE_ARGS = $(if $(HAVE_ZIG),$(LINUX_ZIG_ARGS),$(LINUX_NATIVE_ARGS)) $(if $(HAVE_WIN),$(WIN_ARGS)) $(if $(and $(HAVE_ZIG),$(HAVE_MAC)),$(MAC_ARGS))

.PHONY: all run fmus test lint rust-test py-test bench clean

all: run

$(VENV)/.installed: requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps -e .
	touch $@

fmus: $(VENV)/.installed
	cargo build --release --lib --bin package --examples
	$(if $(HAVE_WIN),RUSTFLAGS="$(SHIPPED_RUSTFLAGS)" cargo build --profile fmu --lib --target $(WIN_TARGET),@echo "note: no win64 binaries: missing $(WIN_MISSING)")
	$(if $(HAVE_ZIG),RUSTFLAGS="$(SHIPPED_RUSTFLAGS)" $(ZIGBUILD) --target $(LINUX_TARGET).$(GLIBC),@echo "note: linux64 is the native build and needs this machine's glibc: missing cargo-zigbuild and zig in $(VENV) (pip packages cargo-zigbuild and ziglang of requirements.txt)")
	$(if $(and $(HAVE_ZIG),$(HAVE_MAC)),RUSTFLAGS="$(MAC_RUSTFLAGS)" $(ZIGBUILD) --target universal2-apple-darwin,@echo "note: no darwin64 binaries: missing $(MAC_MISSING)")
	./target/release/package $(PACKAGE_ARGS) --out dist

run: fmus $(VENV)/.installed
	$(PY) -m sbw4ws_sim --out out

lint: $(VENV)/.installed
	cargo fmt --check
	cargo clippy --all-targets -- -D warnings
	$(VENV)/bin/ruff check sbw4ws_sim tests/python examples tools
	$(VENV)/bin/mypy

rust-test: fmus
	cargo test --release

py-test: fmus $(VENV)/.installed
	$(PY) -m pytest -q tests/python

test: lint rust-test py-test

bench: fmus $(VENV)/.installed
	cargo build --profile fmu --example whole_car_native
	cargo bench --bench fmi_calls
	$(PY) examples/benchmark.py
	$(PY) examples/benchmark_system.py
	$(PY) examples/benchmark_sweep.py

clean:
	cargo clean
	rm -rf dist out $(VENV)
