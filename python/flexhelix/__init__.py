"""flexhelix: how a flexible helical filament deforms under viscous flow, fields and end loads
(linear Kirchhoff rod theory with resistive-force or slender-body hydrodynamics, after Kim &
Powers, Phys. Rev. E 71, 021914, 2005).

The Python front of the ``flexhelix`` command line, with the same answers bit for bit::

    import flexhelix
    sol = flexhelix.solve("cases/open-coil-rotation.toml")
    print(sol.dz, sol.f)

Functions: :func:`load_case`, :func:`solve` (-> :class:`Solution`), :func:`resistance`,
:func:`resistance_matrix`, :func:`sweep`, :func:`reproduce`. Errors: :class:`FlexhelixError`
and its subclasses :class:`CaseError` (a ``ValueError``), :class:`OutputError`,
:class:`InternalError`, :class:`MissingDependencyError`. Every computation releases the GIL and
keeps no global state, so threads may call any function at once. See docs/python.md.
"""

from ._core import __version__
from ._errors import CaseError, FlexhelixError, InternalError, MissingDependencyError, OutputError
from ._api import load_case, reproduce, resistance, resistance_matrix, solve
from ._solution import Solution
from ._sweep import sweep

__all__ = [
    "__version__",
    "load_case",
    "solve",
    "Solution",
    "resistance",
    "resistance_matrix",
    "sweep",
    "reproduce",
    "FlexhelixError",
    "CaseError",
    "OutputError",
    "InternalError",
    "MissingDependencyError",
]
