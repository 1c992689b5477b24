"""Shared fixtures: repository paths and a physics-free toy experiment for CLI/sweep tests."""

from __future__ import annotations

from pathlib import Path

import numba
import numpy as np
import pandas as pd
import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]

# one numba thread per test process: pytest runs two of them on the two cores (pyproject addopts);
# tests of the threaded kernels raise it themselves
numba.set_num_threads(1)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO_ROOT


@pytest.fixture(scope="session")
def configs_dir() -> Path:
    return REPO_ROOT / "configs"


def toy_run(config, out=None, vtk=False):
    """A stand-in experiment: status from ``cell.gamma`` (0 -> not_reached), a small table, VTK.

    ``values``: ``P_c = E_c/100`` kPa, ``steps`` and a NaN (becomes null in the summary).
    """
    from cellshell.experiments import ExperimentResult, Status

    print("toy: this stray print must not reach stdout with --json")
    status = Status.ok if config.cell.gamma > 0 else Status.not_reached
    t = np.linspace(0.0, 1.0, 5)
    table = pd.DataFrame({"t": t, "dP": config.ma.rate * t, "L_p": 0.1 * t})
    if vtk and out is not None:
        from cellshell.io import VTKSeries

        x = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
        faces = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]])
        with VTKSeries(Path(out) / "vtk", "cell") as series:
            for ti in (0.0, 0.5):
                series.write(ti, x * (1 + ti), faces)
    return ExperimentResult(
        status=status,
        values={"P_c": config.cell.E_c / 100, "steps": 5, "missing": float("nan"),
                "mode": config.dpa.mode, "n_forces": len(config.dpa.forces)},
        tables={"curve": table},
        units={"P_c": "kPa", "t": "s", "dP": "kPa", "L_p": "um", "curve.L_p": "um"},
        message="" if status == Status.ok else "toy: gamma is zero",
    )


def toy_crash(config, out=None, vtk=False):
    raise RuntimeError("toy experiment blew up")


@pytest.fixture
def toy_experiment():
    """Register ``toy``, ``toy_crash`` (and a toy ``dpa``) for one test; restore the registry after."""
    from cellshell import experiments

    saved = dict(experiments.REGISTRY)
    experiments.register("toy", toy_run)
    experiments.register("toy_crash", toy_crash)
    experiments.register("dpa", toy_run)
    try:
        yield "toy"
    finally:
        experiments.REGISTRY.clear()
        experiments.REGISTRY.update(saved)
