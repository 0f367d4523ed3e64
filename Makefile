# sbw4ws: build, package, run and test the FMUs.
#   make          build the library, package dist/*.fmu, run the main job (the whole car, sbw4ws-sim)
#   make test     formatting, lints (rustfmt, clippy, ruff, mypy), Rust tests and the Python/fmpy suite
#   make bench    criterion benchmarks and the Python benchmark script

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
LIB := target/release/libsbw4ws.so
# The win64 binaries are built when the cross toolchain is there (rustup target
# x86_64-pc-windows-gnu and gcc-mingw-w64-x86-64; .ci/run installs both).
WIN_TARGET := x86_64-pc-windows-gnu
WIN_DLL := target/$(WIN_TARGET)/release/sbw4ws.dll
HAVE_WIN := $(shell rustup target list --installed 2>/dev/null | grep -q $(WIN_TARGET) && command -v x86_64-w64-mingw32-gcc >/dev/null && echo yes)

.PHONY: all run fmus test lint rust-test py-test bench clean

all: run

$(VENV)/.installed: requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps -e .
	touch $@

fmus:
	cargo build --release --lib --bin package --examples
ifeq ($(HAVE_WIN),yes)
	cargo build --release --lib --target $(WIN_TARGET)
	./target/release/package --lib $(LIB) --win64 $(WIN_DLL) --out dist
else
	@echo "note: no Windows cross toolchain: packaging linux64 binaries only"
	./target/release/package --lib $(LIB) --out dist
endif

run: fmus $(VENV)/.installed
	$(PY) -m sbw4ws_sim --out out

lint: $(VENV)/.installed
	cargo fmt --check
	cargo clippy --all-targets -- -D warnings
	$(VENV)/bin/ruff check sbw4ws_sim tests/python examples
	$(VENV)/bin/mypy

rust-test: fmus
	cargo test --release

py-test: fmus $(VENV)/.installed
	$(PY) -m pytest -q tests/python

test: lint rust-test py-test

bench: fmus $(VENV)/.installed
	cargo bench --bench fmi_calls
	$(PY) examples/benchmark.py
	$(PY) examples/benchmark_system.py
	$(PY) examples/benchmark_sweep.py

clean:
	cargo clean
	rm -rf dist out $(VENV)
