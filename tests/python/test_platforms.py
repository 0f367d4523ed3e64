"""The binaries of every packaged FMU load where FMI users work.

- ``binaries/linux64/*.so``: read with pyelftools, it requires no glibc symbol version above
  the manylinux2014 baseline 2.17, links only libc, libm, libgcc_s, libpthread, libdl (and the
  loader), and exports exactly the 44 ``fmi2*`` functions of FMI 2.0.
- The old-baseline build computes what a native build computes: a lane-change steer of
  Vehicle4WS run by fmpy through the packaged library and through ``target/release``'s
  native library (same sources, this machine's toolchain and glibc symbol versions) agrees
  to rounding. A stored reference would go stale with every physics change; the native
  build of the same commit isolates what this test is about, the toolchain.
- ``binaries/darwin64/*.dylib`` (when packaged): a universal library with x86_64 and arm64,
  each slice a Mach-O dylib exporting the 44 functions and linking only libSystem. Built,
  not run here. (zig's Mach-O linker ignores the export list rustc hands it, so the dylib
  also exports the crate's Rust-mangled symbols; macOS's two-level namespace keeps them from
  clashing with another library's.)
- ``binaries/win64/*.dll`` (when packaged): imports only Windows system DLLs.
"""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO_ROOT
from elftools.elf.dynamic import DynamicSection
from elftools.elf.elffile import ELFFile
from elftools.elf.gnuversions import GNUVerNeedSection
from elftools.elf.sections import SymbolTableSection
from fmpy import simulate_fmu

DIST = REPO_ROOT / "dist"
GLIBC_BASELINE = (2, 17)
ALLOWED_LIBRARIES = {
    "libc.so.6", "libm.so.6", "libgcc_s.so.1", "libpthread.so.0", "libdl.so.2",
    "ld-linux-x86-64.so.2",
}
#: The 44 functions of fmi2Functions.h (FMI 2.0): common, Model Exchange, Co-Simulation.
FMI2_FUNCTIONS = frozenset("""
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger
fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative
fmi2EnterEventMode fmi2NewDiscreteStates fmi2EnterContinuousTimeMode
fmi2CompletedIntegratorStep fmi2SetTime fmi2SetContinuousStates fmi2GetDerivatives
fmi2GetEventIndicators fmi2GetContinuousStates fmi2GetNominalsOfContinuousStates
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep
fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split())
#: DLLs every Windows installation has (the Rust standard library imports some of these on
#: windows-gnu); what must not appear are MinGW's runtime DLLs (libgcc_s_seh-1.dll,
#: libwinpthread-1.dll, libstdc++-6.dll), which a user's machine lacks.
WINDOWS_SYSTEM_DLLS = {
    "kernel32.dll", "kernelbase.dll", "ntdll.dll", "msvcrt.dll", "ucrtbase.dll", "advapi32.dll",
    "bcrypt.dll", "bcryptprimitives.dll", "userenv.dll", "ws2_32.dll", "user32.dll",
    "shell32.dll", "ole32.dll", "oleaut32.dll", "secur32.dll", "crypt32.dll",
}


def _fmus() -> list[Path]:
    found = sorted(DIST.glob("*.fmu"))
    if not found:
        pytest.fail(f"no .fmu in {DIST}: run `make fmus`", pytrace=False)
    return found


def _members(platform: str) -> list[tuple[Path, str]]:
    """(fmu, archive entry) of every binary of ``platform`` in dist/."""
    out = []
    for fmu in _fmus():
        with zipfile.ZipFile(fmu) as archive:
            out += [(fmu, n) for n in archive.namelist() if n.startswith(f"binaries/{platform}/")]
    return out


def _read(fmu: Path, member: str) -> bytes:
    with zipfile.ZipFile(fmu) as archive:
        return archive.read(member)


def _ids(members: list[tuple[Path, str]]) -> list[str]:
    return [f"{fmu.stem}:{Path(m).name}" for fmu, m in members]


LINUX = _members("linux64")
DARWIN = _members("darwin64")
WINDOWS = _members("win64")


def test_every_fmu_has_a_linux64_binary() -> None:
    assert {fmu for fmu, _ in LINUX} == set(_fmus())


def _elf(fmu: Path, member: str, tmp_path: Path) -> ELFFile:
    path = tmp_path / Path(member).name
    path.write_bytes(_read(fmu, member))
    return ELFFile(path.open("rb"))


def _version(name: str) -> tuple[int, ...]:
    return tuple(int(p) for p in name.removeprefix("GLIBC_").split("."))


def _glibc_versions(elf: ELFFile) -> dict[str, list[str]]:
    """Every undefined dynamic symbol that asks for a GLIBC_x.y version, by version: read
    from .dynsym and its version table .gnu.version through .gnu.version_r."""
    verneed = next(s for s in elf.iter_sections() if isinstance(s, GNUVerNeedSection))
    names = {aux["vna_other"]: aux.name for _, auxes in verneed.iter_versions() for aux in auxes}
    versym = elf.get_section_by_name(".gnu.version")
    dynsym = elf.get_section_by_name(".dynsym")
    by_version: dict[str, list[str]] = {}
    for i, symbol in enumerate(dynsym.iter_symbols()):
        index = versym.get_symbol(i)["ndx"]
        name = names.get(index) if isinstance(index, int) else None
        if symbol["st_shndx"] == "SHN_UNDEF" and name and name.startswith("GLIBC_"):
            by_version.setdefault(name, []).append(symbol.name)
    assert by_version, "no versioned glibc symbol at all: not a glibc-linked library?"
    return by_version


@pytest.mark.parametrize(("fmu", "member"), LINUX, ids=_ids(LINUX))
def test_linux64_needs_at_most_glibc_2_17(fmu: Path, member: str, tmp_path: Path) -> None:
    elf = _elf(fmu, member, tmp_path)
    assert elf.get_machine_arch() == "x64" and elf.elfclass == 64
    versions = _glibc_versions(elf)
    too_new = {v: s for v, s in versions.items() if _version(v) > GLIBC_BASELINE}
    assert not too_new, (
        f"{fmu.name}:{member} needs glibc newer than 2.17: {too_new} "
        f"(built without cargo-zigbuild? see documentation/build-info.txt)"
    )
    verneed = next(s for s in elf.iter_sections() if isinstance(s, GNUVerNeedSection))
    required = {aux.name for _, auxes in verneed.iter_versions() for aux in auxes}
    assert all(_version(v) <= GLIBC_BASELINE for v in required if v.startswith("GLIBC_2"))


@pytest.mark.parametrize(("fmu", "member"), LINUX, ids=_ids(LINUX))
def test_linux64_links_only_the_c_runtime(fmu: Path, member: str, tmp_path: Path) -> None:
    elf = _elf(fmu, member, tmp_path)
    dynamic = next(s for s in elf.iter_sections() if isinstance(s, DynamicSection))
    needed = {t.needed for t in dynamic.iter_tags() if t.entry.d_tag == "DT_NEEDED"}
    assert needed, "no DT_NEEDED entries"
    assert needed <= ALLOWED_LIBRARIES, f"links {sorted(needed - ALLOWED_LIBRARIES)}"


def _elf_exports(elf: ELFFile) -> set[str]:
    dynsym = elf.get_section_by_name(".dynsym")
    assert isinstance(dynsym, SymbolTableSection)
    return {
        s.name for s in dynsym.iter_symbols()
        if s.name and s["st_shndx"] != "SHN_UNDEF"
        and s["st_info"]["bind"] in ("STB_GLOBAL", "STB_WEAK")
    }


@pytest.mark.parametrize(("fmu", "member"), LINUX, ids=_ids(LINUX))
def test_linux64_exports_exactly_the_fmi2_functions(fmu: Path, member: str, tmp_path: Path) -> None:
    exports = _elf_exports(_elf(fmu, member, tmp_path))
    assert exports == FMI2_FUNCTIONS, (
        f"missing {sorted(FMI2_FUNCTIONS - exports)}, extra {sorted(exports - FMI2_FUNCTIONS)}"
    )


def test_build_info_says_how_linux64_was_built() -> None:
    for fmu in _fmus():
        info = _read(fmu, "documentation/build-info.txt").decode()
        assert f"binaries/linux64/{fmu.stem}.so" in info
        assert "x86_64-unknown-linux-gnu.2.17" in info and "cargo-zigbuild" in info, info


@pytest.mark.parametrize(("fmu", "member"), LINUX + DARWIN + WINDOWS, ids=_ids(LINUX + DARWIN + WINDOWS))
def test_binaries_name_no_path_of_the_build_machine(fmu: Path, member: str) -> None:
    """Any checkout builds the same bytes: the Makefile remaps the checkout and the cargo
    registry (``--remap-path-prefix``) and gives the dylib a relative install name."""
    data = _read(fmu, member)
    cargo_home = Path(os.environ.get("CARGO_HOME", Path.home() / ".cargo"))
    for path in (REPO_ROOT, cargo_home):
        assert str(path).encode() not in data, f"{member} contains the path {path}"


# --- the old-baseline build computes what the native build computes ----------------------


def _with_library(fmu: Path, library: Path, folder: Path) -> Path:
    """A copy of ``fmu`` whose linux64 binary is ``library``."""
    copy = folder / fmu.name
    member = f"binaries/linux64/{fmu.stem}.so"
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(copy, "w", zipfile.ZIP_DEFLATED) as out:
        for info in source.infolist():
            data = library.read_bytes() if info.filename == member else source.read(info)
            out.writestr(info, data)
    return copy


def _lane_change(fmu: Path) -> np.ndarray:
    """A single lane change at 60 km/h on dry asphalt, no wheel torque: one period of a 0.4 Hz
    sine on all four steer angles (front 2 deg, rear in phase 0.5 deg), 5 s, outputs every
    10 ms."""
    t = np.linspace(0.0, 5.0, 501)
    front = np.where((t >= 0.5) & (t <= 3.0), np.radians(2.0) * np.sin(2 * np.pi * 0.4 * (t - 0.5)), 0.0)
    rear = 0.25 * front
    zero, dry = np.zeros_like(t), np.full_like(t, 0.85)
    columns = {"delta_fl": front, "delta_fr": front, "delta_rl": rear, "delta_rr": rear,
               **{f"T_{w}": zero for w in ("fl", "fr", "rl", "rr")},
               **{f"mu_{w}": dry for w in ("fl", "fr", "rl", "rr")}}
    steer = np.array(list(zip(t, *columns.values())),
                     dtype=[("time", float)] + [(name, float) for name in columns])
    return simulate_fmu(str(fmu), start_values={"vx0": 60 / 3.6}, input=steer, stop_time=5.0,
                        output_interval=0.01,
                        output=["vx", "vy", "yaw_rate", "beta", "ay", "x", "y", "roll", "Fz_fl",
                                "T_kingpin_f"])


def test_lane_change_matches_the_native_build(release_library: Path, tmp_path: Path) -> None:
    packaged = DIST / "Vehicle4WS.fmu"
    native = _with_library(packaged, release_library, tmp_path)
    assert _read(native, "binaries/linux64/Vehicle4WS.so") != _read(packaged, "binaries/linux64/Vehicle4WS.so"), (
        "dist/ carries the native library itself: nothing to compare"
    )
    a, b = _lane_change(packaged), _lane_change(native)
    assert np.ptp(a["y"]) > 1.0 and np.max(np.abs(a["yaw_rate"])) > 0.05, "no lane change happened"
    for name in a.dtype.names:
        scale = max(float(np.max(np.abs(b[name]))), 1e-3)
        difference = float(np.max(np.abs(a[name] - b[name])))
        assert difference <= 1e-10 * scale, f"{name}: differs by {difference:g} (scale {scale:g})"


# --- darwin64: a universal Mach-O dylib ------------------------------------------------------

FAT_MAGIC = 0xCAFEBABE
MH_MAGIC_64 = 0xFEEDFACF
MH_DYLIB = 6
CPU_TYPES = {0x01000007: "x86_64", 0x0100000C: "arm64"}
LC_SYMTAB, LC_LOAD_DYLIB, LC_REEXPORT_DYLIB = 0x2, 0xC, 0x8000001F
N_EXT, N_TYPE, N_SECT, N_PEXT, N_STAB = 0x01, 0x0E, 0x0E, 0x10, 0xE0


def fat_slices(data: bytes) -> dict[str, bytes]:
    """The architectures of a fat (universal) Mach-O file and their slices (big-endian fat
    header, then ``nfat_arch`` records of cputype, cpusubtype, offset, size, align)."""
    magic, count = struct.unpack_from(">II", data, 0)
    assert magic == FAT_MAGIC, f"not a universal binary (magic {magic:#x})"
    slices = {}
    for k in range(count):
        cputype, _, offset, size, _ = struct.unpack_from(">iiIII", data, 8 + 20 * k)
        slices[CPU_TYPES.get(cputype & 0xFFFFFFFF, hex(cputype))] = data[offset:offset + size]
    return slices


def macho_dylib(data: bytes) -> tuple[set[str], list[str]]:
    """The exported symbols (external, defined in a section, not private) and the linked
    dylibs of one little-endian 64-bit Mach-O slice, from LC_SYMTAB and LC_LOAD_DYLIB."""
    magic, _, _, filetype, ncmds, _, _, _ = struct.unpack_from("<IiiIIIII", data, 0)
    assert magic == MH_MAGIC_64, f"not a 64-bit Mach-O slice (magic {magic:#x})"
    assert filetype == MH_DYLIB, f"file type {filetype}, not a dylib"
    offset, exports, dylibs = 32, set(), []
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", data, offset)
        if cmd == LC_SYMTAB:
            symoff, nsyms, stroff, _ = struct.unpack_from("<IIII", data, offset + 8)
            for k in range(nsyms):
                strx, ntype, _, _, _ = struct.unpack_from("<IBBHQ", data, symoff + 16 * k)
                if ntype & N_STAB or not ntype & N_EXT or ntype & N_PEXT or ntype & N_TYPE != N_SECT:
                    continue
                end = data.index(b"\0", stroff + strx)
                exports.add(data[stroff + strx:end].decode())
        elif cmd in (LC_LOAD_DYLIB, LC_REEXPORT_DYLIB):
            (name_offset,) = struct.unpack_from("<I", data, offset + 8)
            end = data.index(b"\0", offset + name_offset)
            dylibs.append(data[offset + name_offset:end].decode())
        offset += size
    return exports, dylibs


def test_darwin64_is_built_where_the_tools_are() -> None:
    """The darwin64 binaries are all there or all absent; absent only without zig or the
    macOS rustup targets (the build-info then has no darwin64 entry)."""
    with_darwin = {fmu for fmu, _ in DARWIN}
    assert with_darwin in (set(), set(_fmus())), "some FMUs lack darwin64"
    if not with_darwin and shutil.which("rustup"):
        installed = subprocess.run(["rustup", "target", "list", "--installed"],
                                   capture_output=True, text=True).stdout.split()
        assert not {"x86_64-apple-darwin", "aarch64-apple-darwin"} <= set(installed), (
            "the macOS targets are installed but dist/ has no darwin64: run `make fmus`"
        )


@pytest.mark.parametrize(("fmu", "member"), DARWIN, ids=_ids(DARWIN))
def test_darwin64_is_universal_and_exports_the_fmi2_functions(fmu: Path, member: str) -> None:
    assert member == f"binaries/darwin64/{fmu.stem}.dylib"
    slices = fat_slices(_read(fmu, member))
    assert set(slices) == {"x86_64", "arm64"}, f"architectures {sorted(slices)}"
    expected = {"_" + name for name in FMI2_FUNCTIONS}
    for arch, data in slices.items():
        exports, dylibs = macho_dylib(data)
        fmi2 = {e for e in exports if e.startswith("_fmi2")}
        assert fmi2 == expected, (
            f"{arch}: missing {sorted(expected - fmi2)}, extra {sorted(fmi2 - expected)}"
        )
        assert dylibs and all(d.startswith("/usr/lib/libSystem") for d in dylibs), f"{arch}: {dylibs}"


# --- win64: system DLLs only -----------------------------------------------------------------


def pe_imports(data: bytes) -> list[str]:
    """The DLL names of a PE32+ file's import directory (data directory 1)."""
    (pe,) = struct.unpack_from("<I", data, 0x3C)
    assert data[pe:pe + 4] == b"PE\0\0", "not a PE file"
    sections_count, = struct.unpack_from("<H", data, pe + 6)
    optional_size, = struct.unpack_from("<H", data, pe + 20)
    optional = pe + 24
    assert struct.unpack_from("<H", data, optional)[0] == 0x20B, "not PE32+"
    import_rva, _ = struct.unpack_from("<II", data, optional + 112 + 8)
    sections = [struct.unpack_from("<IIII", data, optional + optional_size + 40 * k + 8)
                for k in range(sections_count)]

    def offset(rva: int) -> int:
        for virtual_size, address, raw_size, raw in sections:
            if address <= rva < address + max(virtual_size, raw_size):
                return rva - address + raw
        raise AssertionError(f"RVA {rva:#x} is in no section")

    names, entry = [], offset(import_rva)
    while True:
        fields = struct.unpack_from("<IIIII", data, entry)
        if not any(fields):
            return names
        start = offset(fields[3])
        names.append(data[start:data.index(b"\0", start)].decode())
        entry += 20


@pytest.mark.parametrize(("fmu", "member"), WINDOWS, ids=_ids(WINDOWS))
def test_win64_imports_only_system_dlls(fmu: Path, member: str) -> None:
    imports = {name.lower() for name in pe_imports(_read(fmu, member))}
    assert "kernel32.dll" in imports
    other = {n for n in imports - WINDOWS_SYSTEM_DLLS if not n.startswith("api-ms-win-")}
    assert not other, f"imports non-system DLLs {sorted(other)}"
