"""The output folder of a command: checked before any run, written all or nothing.

Each file is first written under a hidden temporary name in the folder; :meth:`commit`
renames them all once every run has completed. Leaving the ``with`` block without a commit
(an error, Ctrl-C) removes the temporary files, so the folder never holds a partial set
that looks complete.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from ..car.results import Result
from ..errors import InputError


class OutputFolder:
    """``folder``, created if needed and checked to be writable at construction."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        #: the folders this command created (removed again if nothing is committed)
        self.created = created_folders(folder)
        try:
            folder.mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile(dir=folder, prefix=".sbw4ws-check-"):
                pass
        except OSError as error:
            remove_created(self.created)
            raise InputError(f"--out {folder}: cannot write there ({error.strerror or error})") from None
        self.staged: list[tuple[Path, Path]] = []
        self.committed: list[str] = []

    def stage(self, name: str, write: Callable[[Path], None]) -> None:
        """Calls ``write(path)`` with the temporary path of ``name``."""
        handle, temporary = tempfile.mkstemp(dir=self.folder, prefix=f".{name}.", suffix=".partial")
        os.close(handle)
        self.staged.append((Path(temporary), self.folder / name))
        try:
            write(Path(temporary))
        except OSError as error:
            raise InputError(f"--out {self.folder}: writing {name} failed ({error.strerror or error})") from None

    def stage_csv(self, result: Result, name: str) -> None:
        self.stage(name, result.write_csv)

    def commit(self) -> None:
        """Renames every staged file to its name."""
        mask = os.umask(0)
        os.umask(mask)
        for temporary, final in self.staged:
            os.chmod(temporary, 0o666 & ~mask)
            os.replace(temporary, final)
            self.committed.append(final.name)
        self.staged.clear()

    def __enter__(self) -> OutputFolder:
        return self

    def __exit__(self, *exc: object) -> None:
        for temporary, _ in self.staged:
            temporary.unlink(missing_ok=True)
        self.staged.clear()
        if not self.committed:
            remove_created(self.created)


def created_folders(folder: Path) -> list[Path]:
    """``folder`` and those of its parents that do not exist yet, deepest first: what
    ``folder.mkdir(parents=True)`` would create."""
    missing = []
    for path in (folder, *folder.parents):
        if path.exists():
            break
        missing.append(path)
    return missing


def remove_created(folders: list[Path]) -> None:
    """Removes the ``folders`` (deepest first) that are still there and empty: a command that
    wrote nothing leaves no trace of its output folder."""
    for path in folders:
        try:
            path.rmdir()
        except OSError:
            break
