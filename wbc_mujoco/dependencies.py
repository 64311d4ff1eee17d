"""The versions of the packages this project supports, and a check of what is installed.

The supported ranges are the project's own requirements (``pyproject.toml``, read back from
the installed package's metadata), so they live in one place. A package outside its range
is reported in one line that names the package, the installed version and the range, e.g.

    rerun-sdk 0.47.0 is installed; wbc-mujoco supports rerun-sdk<0.47,>=0.46.1 (make lock, or pip -c constraints.txt)

Rerun's Python API and its ``.rrd`` format change between minor releases (0.45 removed the
blueprint arguments this project used with 0.43), so the recording sink checks before it
writes, and the test suite checks every bounded dependency.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from importlib import metadata
from typing import Final

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

from wbc_mujoco.errors import WbcError

__all__ = ["DependencyError", "Supported", "check_supported", "supported", "unsupported"]

DISTRIBUTION: Final = "wbc-mujoco"
FIX_HINT: Final = "install the tested set with: pip install -c constraints.txt -e ."


class DependencyError(WbcError):
    """An installed package is outside the range this project supports."""


@dataclass(frozen=True)
class Supported:
    """One requirement of the project and what is installed for it.

    Attributes:
        name: the distribution name, canonical (``rerun-sdk``).
        specifier: the supported range, e.g. ``<0.47,>=0.46.1``.
        installed: the installed version, or None if the package is not installed.
        extra: the extra the requirement belongs to ("" for a core dependency).
    """

    name: str
    specifier: str
    installed: str | None
    extra: str = ""

    @property
    def ok(self) -> bool:
        if self.installed is None:
            return bool(self.extra)  # a missing optional package is not an error here
        return Version(self.installed) in Requirement(f"{self.name}{self.specifier}").specifier

    def message(self) -> str:
        found = "is not installed" if self.installed is None else f"{self.installed} is installed"
        return f"{self.name} {found}; {DISTRIBUTION} supports {self.name}{self.specifier} ({FIX_HINT})"


def _installed(name: str) -> str | None:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


@cache
def supported() -> tuple[Supported, ...]:
    """Every requirement of the installed project, with the installed version of each."""
    out: dict[str, Supported] = {}
    for text in metadata.requires(DISTRIBUTION) or []:
        req = Requirement(text)
        extra = ""
        if req.marker is not None:
            extras = [e for e in ("dev", "cluster", "docs") if req.marker.evaluate({"extra": e})]
            if not extras:
                continue
            extra = extras[0]
        name = canonicalize_name(req.name)
        if name in out and not out[name].extra:
            continue  # the core requirement wins over an extra's copy
        out[name] = Supported(name, str(req.specifier), _installed(name), extra)
    return tuple(out.values())


def unsupported() -> list[Supported]:
    """The requirements whose installed version is outside the supported range."""
    return [s for s in supported() if not s.ok]


def check_supported(name: str) -> None:
    """Raise DependencyError (one line) if the installed ``name`` is outside its range."""
    key = canonicalize_name(name)
    for s in supported():
        if s.name == key and not s.ok:
            raise DependencyError(s.message())
