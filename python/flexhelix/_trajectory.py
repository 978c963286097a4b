"""flexhelix.run: the overdamped motion of a case's rod (its ``[dynamics]`` table)."""

from __future__ import annotations

import json
from typing import Any, Dict, List, Optional

import pandas as pd

from . import _core


class Trajectory:
    """The result of :func:`run`: ``flexhelix run``'s trajectory.csv and summary.json.

    ``frame`` is a pandas DataFrame with the columns of trajectory.csv (``t``, ``tip_x``,
    ``tip_y``, ``tip_z``, ``dz``, ``tip_rotation_angle``, ``elastic_energy``,
    ``dissipation_rate``; SI: s, m, rad, J, W), one row per output time, the same float64 values
    as the CLI's CSV. ``summary`` is the summary.json document; its main fields are attributes.
    """

    def __init__(self, summary: Dict[str, Any], frame: "pd.DataFrame") -> None:
        self.summary: Dict[str, Any] = summary
        self.frame: pd.DataFrame = frame

    @property
    def steps(self) -> int:
        """Accepted time steps."""
        return int(self.summary["steps"])

    @property
    def rejected(self) -> int:
        """Steps rejected by the error estimate."""
        return int(self.summary["rejected"])

    @property
    def newton_iterations(self) -> int:
        return int(self.summary["newton_iterations"])

    @property
    def completed(self) -> bool:
        """Whether the run reached ``dynamics.duration``."""
        return bool(self.summary["completed"])

    @property
    def wall_time(self) -> float:
        """Wall-clock time of the integration, s."""
        return float(self.summary["wall_time"])

    @property
    def bending_time(self) -> float:
        """zeta_perp L^4 / A, s."""
        return float(self.summary["bending_time"])

    @property
    def explicit_limit(self) -> float:
        """The explicit stability limit zeta_perp ds^4 / A, s (for comparison only)."""
        return float(self.summary["explicit_limit"])

    @property
    def final(self) -> Optional[Dict[str, Any]]:
        """The state at the last output (t, dz, dz_over_length, tip, elastic_energy, dissipation_rate)."""
        f: Optional[Dict[str, Any]] = self.summary["final"]
        return f

    @property
    def warnings(self) -> List[str]:
        return list(self.summary["warnings"])

    def __repr__(self) -> str:
        return (
            f"Trajectory({len(self.frame)} outputs to t = {self.frame['t'].iloc[-1]:.4g} s, "
            f"{self.steps} steps, {self.rejected} rejected)"
        )


def _trajectory(summary_json: str, rows: Any) -> Trajectory:
    summary: Dict[str, Any] = json.loads(summary_json)
    frame = pd.DataFrame(rows, columns=_core.trajectory_columns())
    return Trajectory(summary, frame)
