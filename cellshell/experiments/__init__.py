"""Experiment registry: name -> ``run(config, out=None, vtk=False) -> ExperimentResult``.

Entries are import paths so that importing the package stays cheap; tests may :func:`register`
extra experiments (callables or ``"module:function"`` strings).
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cellshell.experiments.base import ExperimentResult, Status

REGISTRY: dict[str, str | Callable[..., ExperimentResult]] = {
    "relax": "cellshell.experiments.relax:run",
    "ma": "cellshell.experiments.ma:run",
    "adhere": "cellshell.experiments.adhere:run",
    "dpa": "cellshell.experiments.dpa:run",
    "compress": "cellshell.experiments.compress:run",
    "spread": "cellshell.experiments.spread:run",
    "tweezers": "cellshell.experiments.tweezers:run",
}


def register(name: str, target: str | Callable[..., ExperimentResult]) -> None:
    """Add or replace an experiment (``target``: callable or ``"module:function"``)."""
    REGISTRY[name] = target


def resolve(target: str | Callable[..., ExperimentResult]) -> Callable[..., ExperimentResult]:
    """The run function of a registry entry (a callable, or ``"module:function"`` imported)."""
    if callable(target):
        return target
    module, _, func = str(target).partition(":")
    return getattr(importlib.import_module(module), func)


def get_experiment(name: str) -> Callable[..., ExperimentResult]:
    try:
        target = REGISTRY[name]
    except KeyError:
        raise KeyError(f"unknown experiment {name!r}; known: {', '.join(sorted(REGISTRY))}") from None
    return resolve(target)


def warmup(name: str) -> None:
    """Compile (or load from numba's on-disk cache) the kernels of experiment ``name`` by a tiny
    run, so that sweep workers start warm: the ``warmup()`` of the module that holds its run
    function, if it has one."""
    target = REGISTRY.get(name)
    if target is None:
        return
    if isinstance(target, str):
        module = importlib.import_module(target.partition(":")[0])
    else:
        module = inspect.getmodule(getattr(target, "func", target))   # functools.partial too
    fn = getattr(module, "warmup", None)
    if callable(fn):
        fn()


def run_experiment(name: str, config: Any, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    """Run experiment ``name`` on a validated :class:`cellshell.config.Config`."""
    return get_experiment(name)(config, out=out, vtk=vtk)


__all__ = ["ExperimentResult", "Status", "REGISTRY", "register", "get_experiment", "resolve", "run_experiment",
           "warmup"]
