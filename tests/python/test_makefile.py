"""The Makefile's promises (issue 20 section 4): `make` and `make test` build nothing that only
the benchmarks need, and a build without a toolchain says exactly what is missing."""

from __future__ import annotations

import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def dry_run(*arguments: str) -> str:
    """The commands `make -n ARGUMENTS` would run (nothing is built)."""
    done = subprocess.run(["make", "-n", "-C", str(REPO), *arguments], capture_output=True, text=True, check=True)
    return done.stdout


def test_only_the_benchmarks_build_the_native_whole_car() -> None:
    assert "whole_car_native" not in dry_run("fmus")
    assert "whole_car_native" not in dry_run("test")
    assert "cargo build --profile fmu --example whole_car_native" in dry_run("bench")


def test_the_notes_name_exactly_what_is_missing() -> None:
    text = dry_run("fmus", "HAVE_WIN_TARGET=", "HAVE_MINGW=yes", "MISSING_MAC_TARGETS=aarch64-apple-darwin")
    notes = [line for line in text.splitlines() if "note:" in line]
    assert any("no win64 binaries: missing the rustup target x86_64-pc-windows-gnu (rustup target add x86_64-pc-windows-gnu)\"" in n
               for n in notes), notes
    assert any("no darwin64 binaries: missing the rustup target aarch64-apple-darwin (rustup target add aarch64-apple-darwin)\"" in n
               for n in notes), notes
    assert not any("zig" in n for n in notes), "zig is there: the notes must not say it is missing"
    text = dry_run("fmus", "HAVE_WIN_TARGET=yes", "HAVE_MINGW=")
    (win,) = [line for line in text.splitlines() if "no win64" in line]
    assert "MinGW's x86_64-w64-mingw32-gcc (Debian package gcc-mingw-w64-x86-64)" in win and "rustup target" not in win
