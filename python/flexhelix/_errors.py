"""The exceptions of flexhelix.

Every error that flexhelix raises on purpose is a :class:`FlexhelixError`:

- :class:`CaseError` (also a :class:`ValueError`): bad input -- a case file or dict, a sweep
  grid, an argument. The message is the command line's (it names the key, the value and what
  is allowed); :attr:`CaseError.key` is the key it names, when there is one.
- :class:`OutputError`: an output directory that cannot be used (``reproduce``).
- :class:`InternalError`: a result that should not happen (a non-finite number, a panic):
  please report the case.
- :class:`MissingDependencyError` (also an :class:`ImportError`): an optional extra
  (matplotlib for ``Solution.plot``, dask for ``sweep(client=...)``) is not installed.
"""

from __future__ import annotations

from typing import Optional

__all__ = ["FlexhelixError", "CaseError", "OutputError", "InternalError", "MissingDependencyError"]


class FlexhelixError(Exception):
    """Base class of every flexhelix error."""


class CaseError(FlexhelixError, ValueError):
    """Bad input: the message names the key, the value and what is allowed.

    ``key`` is the dotted case-file key (``"filament.pitch"``) or argument the message is
    about, or ``None``.
    """

    def __init__(self, message: str, key: Optional[str] = None) -> None:
        super().__init__(message)
        self.key = key

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (type(self), (str(self), self.key))


class OutputError(FlexhelixError):
    """An output directory that cannot be created, is not empty (without ``force``), or cannot be written."""


class InternalError(FlexhelixError):
    """A failure that should not happen; please report the case."""


class MissingDependencyError(FlexhelixError, ImportError):
    """An optional dependency is not installed (``pip install 'flexhelix[plot]'`` or ``[dask]``)."""
