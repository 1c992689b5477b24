"""What every experiment returns, and the status vocabulary shared with the sweep runner."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

import pandas as pd


class Status(str, Enum):
    """Outcome of one simulation (also the ``status`` column of every sweep table)."""

    ok = "ok"                    # the protocol reached its measurement
    not_reached = "not_reached"  # protocol ran to its limit (max pressure/force/time) without the event
    diverged = "diverged"        # non-finite values or runaway speeds; stopped early
    timeout = "timeout"          # wall-clock limit hit
    failed = "failed"            # the point raised an exception (recorded by the runner)
    crashed = "crashed"          # the worker process died (recorded by the runner)


@dataclass
class ExperimentResult:
    """One experiment's outcome.

    ``values``: scalar outputs in canonical units (e.g. ``P_c`` kPa, ``F_s`` nN, ``steps``,
    ``wall_s``). ``tables``: curves and histories (e.g. the L_p(ΔP) curve) as DataFrames;
    ``units``: the unit of every value and table column (canonical system).
    """

    status: Status
    values: dict[str, Any] = field(default_factory=dict)
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    message: str = ""

    def summary(self) -> dict[str, Any]:
        """JSON-ready dict: status, message and the scalar values (NaN/inf become null)."""
        out: dict[str, Any] = {"status": self.status.value}
        if self.message:
            out["message"] = self.message
        for k, v in self.values.items():
            if isinstance(v, float) and not math.isfinite(v):
                v = None
            elif hasattr(v, "item"):
                v = v.item()
            out[k] = v
        return out

