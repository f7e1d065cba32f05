"""Output files: checked before any work starts, written whole or not at all, never over a
user's file.

Every output goes to a temporary name beside its target and is renamed when complete (atomic
on one file system), so no reader — nor a user who pressed Ctrl-C — sees half a log, figure
or PDDL file.  Before a command does any work, :func:`check_file` and
:func:`check_directory` make sure its outputs can be written there, and that nothing they
would replace is a user's own file: only files this package wrote (figures and GIFs carry
:data:`TAG`) may be refreshed without ``force``.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

from recon_opt.models import ReconInputError

__all__ = [
    "FIGURE_FORMATS",
    "MIN_FREE_BYTES",
    "TAG",
    "check_directory",
    "check_distinct",
    "check_file",
    "figure_path",
    "is_own_file",
    "replacing",
    "staging_directory",
    "write_text_atomically",
    "write_texts_together",
]

TAG = "recon_opt"
"""Written into the metadata of every figure and GIF this package saves."""

FIGURE_FORMATS = ("png", "svg", "pdf")
"""The figure formats the command line writes (the file's suffix chooses)."""

MIN_FREE_BYTES = 65_536
"""An output's file system with less free space than this is refused before any work (a
write that fails later still leaves no half-written file)."""

_OWN_SCAN_BYTES = 4_000_000
"""How much of a file :func:`is_own_file` reads to find the tag (PDFs keep it at the end)."""


def figure_path(path: str | Path) -> Path:
    """The file a figure given as ``path`` is written to: its suffix names the format, and a
    name without one gets ``.png``.

    Examples
    --------
    >>> figure_path("mission"), figure_path("m.PDF")
    (PosixPath('mission.png'), PosixPath('m.PDF'))
    """
    p = Path(path)
    if not p.suffix:
        return p.with_name(p.name + ".png")
    if p.suffix[1:].lower() not in FIGURE_FORMATS:
        raise ReconInputError(
            f"figure {str(p)!r}: the format {p.suffix!r} is not one of "
            f"{', '.join('.' + f for f in FIGURE_FORMATS)}"
        )
    return p


def is_own_file(path: str | Path) -> bool:
    """Whether ``path`` is a figure, frame or GIF this package wrote (it carries :data:`TAG`)."""
    p = Path(path)
    if not p.is_file():
        return False
    with p.open("rb") as fh:
        head = fh.read(8)
        fh.seek(0)
        body = fh.read(_OWN_SCAN_BYTES)
    magic = (b"\x89PNG", b"GIF8", b"%PDF", b"<?xml")
    return head.startswith(magic) and TAG.encode() in body


def _probe(directory: Path, what: str) -> None:
    """Make sure a file can be created in ``directory`` (by creating and removing one), and
    that its file system is not full."""
    try:
        fd, name = tempfile.mkstemp(prefix=".recon-opt-probe-", dir=directory)
        os.close(fd)
        os.unlink(name)
        free = shutil.disk_usage(directory).free
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ReconInputError(f"{what}: cannot write in {str(directory)!r} ({reason})") from None
    if free < MIN_FREE_BYTES:
        raise ReconInputError(
            f"{what}: the file system of {str(directory)!r} is full ({free} bytes free)"
        )


def check_file(
    path: Path | None,
    force: bool,
    what: str = "output",
    own: Callable[[Path], bool] | None = None,
    stdout: bool = False,
) -> None:
    """Refuse, before any work, an output file that cannot be written or would replace a file
    the user wrote (unless ``force``; files ``own(path)`` accepts may be refreshed).  With
    ``stdout``, ``-`` means standard output; otherwise it is a file of that name."""
    if path is None or (stdout and str(path) == "-"):
        return
    if path.is_dir():
        raise ReconInputError(f"{what} {str(path)!r} is a directory, not a file")
    _refuse_special(path, what)
    parent = path.parent
    if not parent.exists():
        raise ReconInputError(f"{what} {str(path)!r}: directory {str(parent)!r} does not exist")
    if not parent.is_dir():
        raise ReconInputError(f"{what} {str(path)!r}: {str(parent)!r} is not a directory")
    _probe(parent, f"{what} {str(path)!r}")
    if path.exists() and not force and not (own is not None and own(path)):
        raise ReconInputError(f"{what} {str(path)!r} exists; pass --force to overwrite it")


def _refuse_special(path: Path, what: str) -> None:
    """Refuse a target that exists and is not a regular file: a device such as ``/dev/full``,
    a pipe, or a link (``/dev/stdout`` is one): an output replaces its target by a rename,
    which would put a file where the device or the link was."""
    if path.is_symlink():
        raise ReconInputError(
            f"{what} {str(path)!r} is a link: give the file it points to (standard output: '-' "
            "where a command takes it)"
        )
    if path.exists() and not path.is_file():
        raise ReconInputError(
            f"{what} {str(path)!r} is not a regular file: outputs are written to files "
            "(standard output: '-' where a command takes it)"
        )


def check_directory(path: Path | None, force: bool, replaces: tuple[str, ...], what: str) -> None:
    """Refuse, before any work, an output directory that cannot be created or written, or
    in which files matching the ``replaces`` patterns exist that this package did not write
    (unless ``force``)."""
    if path is None:
        return
    if path.exists() and not path.is_dir():
        raise ReconInputError(f"{what} {str(path)!r} exists and is not a directory")
    existing = path
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise ReconInputError(f"{what} {str(path)!r}: {str(existing)!r} is not a directory")
    _probe(existing, f"{what} {str(path)!r}")
    if path.exists() and not force:
        for pattern in replaces:
            for f in sorted(path.glob(pattern)):
                if not is_own_file(f):
                    raise ReconInputError(
                        f"{what}: {str(f)!r} exists and was not written by recon-opt; "
                        "pass --force to overwrite it"
                    )


def check_distinct(outputs: dict[str, Path | None], stdout: str | None = None) -> None:
    """Refuse, before any work, two outputs (option name → path, None when not asked for)
    that name one path: the second would replace the first.  ``-`` of the option ``stdout``
    is standard output, not a path.

    Examples
    --------
    >>> check_distinct({"--log": Path("a.json"), "--figure": Path("a.png"), "--frames": None})
    >>> check_distinct({"--log": Path("x.svg"), "--figure": Path("./x.svg")})
    Traceback (most recent call last):
    ...
    recon_opt.models.errors.ReconInputError: --log and --figure both name 'x.svg': ...
    """
    seen: dict[Path, str] = {}
    for option, path in outputs.items():
        if path is None or (option == stdout and str(path) == "-"):
            continue
        key = path.resolve()
        if key in seen:
            raise ReconInputError(
                f"{seen[key]} and {option} both name {str(path)!r}: give each output a path "
                "of its own"
            )
        seen[key] = option


@contextlib.contextmanager
def replacing(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; it replaces ``path`` when the block
    ends without an exception, and is removed otherwise.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out.txt"
    >>> with replacing(target) as tmp:
    ...     _ = tmp.write_text("whole")
    >>> target.read_text()
    'whole'
    """
    target = Path(path)
    _refuse_special(target, "output")
    with _naming(target):
        fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        with _naming(target):
            yield tmp
            os.chmod(tmp, _mode_for(target))
            os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


@contextlib.contextmanager
def _naming(target: Path) -> Iterator[None]:
    """An OSError of the block (a full disk, say) names ``target``, the path the user asked
    for, not a temporary one; an exception without an errno passes as it is."""
    try:
        yield
    except OSError as exc:
        if exc.errno is None:
            raise
        raise OSError(exc.errno, exc.strerror, str(target)) from exc


def _read_umask() -> int:
    umask = os.umask(0o022)
    os.umask(umask)
    return umask


_UMASK = _read_umask()
"""The process's umask, read once on import, before any thread could create a file while it is
changed to be read."""


def _mode_for(target: Path) -> int:
    """The mode an output gets: a replaced file's own, or a new file's under the umask (the
    temporary files are created private)."""
    try:
        return target.stat().st_mode & 0o777
    except OSError:
        return 0o666 & ~_UMASK


def write_text_atomically(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` whole or not at all."""
    with replacing(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


@contextlib.contextmanager
def staging_directory(directory: str | Path) -> Iterator[Path]:
    """A temporary directory inside ``directory`` to write a set of files to; when the block
    ends without an exception they are moved into ``directory`` (each by a rename, once no
    target is a directory), and the temporary directory is removed either way."""
    out = Path(directory)
    with _naming(out):
        out.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix=".recon-opt-", dir=out))
    try:
        with _naming(out):
            yield stage
        staged = sorted(stage.iterdir())
        for f in staged:
            if (out / f.name).is_dir() and not (out / f.name).is_symlink():
                raise ReconInputError(f"{str(out / f.name)!r} is a directory, not a file")
            _refuse_special(out / f.name, "output")
        for f in staged:
            with _naming(out / f.name):
                os.chmod(f, _mode_for(out / f.name))
                os.replace(f, out / f.name)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def write_texts_together(directory: str | Path, texts: dict[str, str]) -> dict[str, Path]:
    """Write each of ``texts`` (file name → UTF-8 text) into ``directory``: all of them or,
    if one cannot be written, none.

    Examples
    --------
    >>> import tempfile
    >>> out = write_texts_together(tempfile.mkdtemp(), {"a.txt": "A", "b.txt": "B"})
    >>> sorted(p.read_text() for p in out.values())
    ['A', 'B']
    """
    with staging_directory(directory) as stage:
        for name, text in texts.items():
            (stage / name).write_text(text, encoding="utf-8")
    return {name: Path(directory) / name for name in texts}
