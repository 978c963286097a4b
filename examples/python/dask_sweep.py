"""A sweep on a Dask cluster (here a LocalCluster of two worker processes): the same table as
the local sweep, computed by the workers in chunks.

    pip install '.[dask]'
    python examples/python/dask_sweep.py
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict

import numpy as np
from distributed import Client, LocalCluster

import flexhelix

BASE = Path(__file__).resolve().parents[2] / "cases" / "open-coil-rotation-sbt.toml"


def main() -> None:
    grid: Dict[str, Any] = {
        "filament.filament_radius": np.geomspace(5e-9, 40e-9, 4),
        "hydrodynamics.model": ["sbt", "rft"],
        "hydrodynamics.segments": [80],
    }
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        remote = flexhelix.sweep(BASE, grid, client=client, progress=False)
    local = flexhelix.sweep(BASE, grid, progress=False)
    assert remote.equals(local), "the cluster's table differs from the local one"
    print(remote[["filament.filament_radius", "hydrodynamics.model", "extension.dz"]].to_string(index=False))


if __name__ == "__main__":
    main()
