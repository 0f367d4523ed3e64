# sbw4ws: build, package, run and test the FMUs.
#   make          build the library, package dist/*.fmu, run the first example
#   make test     formatting, lints, Rust tests and the Python/fmpy suite
#   make bench    criterion benchmarks and the Python benchmark script

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
LIB := target/release/libsbw4ws.so

.PHONY: all run fmus test lint rust-test py-test bench clean

all: run

$(VENV)/.installed: requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	touch $@

fmus:
	cargo build --release --lib --bin package
	./target/release/package --lib $(LIB) --out dist

run: fmus $(VENV)/.installed
	$(PY) examples/steer_by_wire_step.py

lint:
	cargo fmt --check
	cargo clippy --all-targets -- -D warnings

rust-test: fmus
	cargo test --release

py-test: fmus $(VENV)/.installed
	$(PY) -m pytest -q tests/python

test: lint rust-test py-test

bench: fmus $(VENV)/.installed
	cargo bench --bench fmi_calls
	$(PY) examples/benchmark.py

clean:
	cargo clean
	rm -rf dist out $(VENV)
