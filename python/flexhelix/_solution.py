"""The result of :func:`flexhelix.solve`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, List, Optional

from . import _core
from ._errors import MissingDependencyError

if TYPE_CHECKING:
    import pandas
    from matplotlib.axes import Axes

__all__ = ["Solution"]


def _profile_frame(solved: _core.Solved, samples: int) -> "pandas.DataFrame":
    import pandas as pd

    return pd.DataFrame(solved.profile(samples), columns=_core.profile_columns())


class Solution:
    """A solved case.

    ``report`` is the ``flexhelix solve --json`` document as a dict (the same keys, floats equal
    to the last bit); ``dz`` and ``f`` are ``report["extension"]["dz"]`` and ``["f"]``;
    ``warnings`` the report's warnings (e.g. a deflection too large for linear theory).
    ``profile`` is a pandas DataFrame with exactly the columns of ``solve --profile`` (s and,
    in lab components, K, N, F, M, theta, dr, plus K in frame components) when solved with
    ``profile=True``, else ``None``.
    """

    report: Dict[str, Any]
    profile: Optional["pandas.DataFrame"]

    def __init__(self, solved: _core.Solved, report: Dict[str, Any], profile: Optional["pandas.DataFrame"], samples: int) -> None:
        self._solved = solved
        self._samples = samples
        self.report = report
        self.profile = profile

    @property
    def dz(self) -> float:
        """Extension dz(L) of the free end along the axis, m (negative = compression)."""
        return float(self.report["extension"]["dz"])

    @property
    def f(self) -> float:
        """The paper's dimensionless extension f (e.g. dz/L = zeta_par omega R^3 L f_r / A)."""
        return float(self.report["extension"]["f"])

    @property
    def warnings(self) -> List[str]:
        """The report's warnings (empty when none)."""
        return list(self.report["warnings"])

    def __repr__(self) -> str:
        w = f", {len(self.warnings)} warning(s)" if self.warnings else ""
        return f"Solution(load={self.report['load']!r}, model={self.report['model']!r}, dz={self.dz:.6g} m, f={self.f:.6g}{w})"

    def plot(self, ax: Optional["Axes"] = None) -> "Axes":
        """Draws the solution on ``ax`` (a new figure's axes if ``None``) and returns the axes.

        The linear theory: the axial displacement dz(s) along the filament (the ``drz_m``
        column of the profile, computed if the case was solved without ``profile=True``).
        A report that carries centrelines (``report["centreline"]["rest"]`` and
        ``["deformed"]``, lists of [x, y, z] in m, as the nonlinear theory will) is drawn as the
        rest and deformed centrelines in the x-z plane instead. Needs matplotlib
        (``pip install 'flexhelix[plot]'``).
        """
        try:
            import matplotlib.pyplot as plt
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise MissingDependencyError(
                "Solution.plot needs matplotlib: pip install 'flexhelix[plot]' (or pip install matplotlib)"
            ) from e
        if ax is None:
            _, ax = plt.subplots()
        lines = self.report.get("centreline")
        if isinstance(lines, dict) and "rest" in lines and "deformed" in lines:
            for name, style in (("rest", "--"), ("deformed", "-")):
                pts = lines[name]
                ax.plot([p[0] for p in pts], [p[2] for p in pts], style, label=name)
            ax.set_xlabel("x (m)")
            ax.set_ylabel("z (m)")
            ax.set_aspect("equal", adjustable="datalim")
            ax.legend()
        else:
            prof = self.profile if self.profile is not None else _profile_frame(self._solved, self._samples)
            ax.plot(prof["s_m"], prof["drz_m"], label=f"{self.report['load']}, {self.report['model']}")
            ax.set_xlabel("s (m)")
            ax.set_ylabel("dz(s) (m)")
            ax.axhline(0.0, color="0.8", linewidth=0.8)
            ax.legend()
        ax.set_title(f"dz(L) = {self.dz:.4g} m, f = {self.f:.4g}")
        return ax
