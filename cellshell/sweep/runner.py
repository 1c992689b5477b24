"""Run a sweep's points in parallel, one Parquet part per point, resumable.

Backends
--------
``local``  a joblib/loky process pool on this machine (``jobs`` workers, default one per core).
``dask``   dask.distributed futures: a ``LocalCluster(n_workers=jobs, threads_per_worker=1,
           host="127.0.0.1")`` when no scheduler address is given, or an existing cluster.
           On SLURM/PBS start the cluster with dask-jobqueue and pass its address::

               # cluster.py (runs on the login node for the duration of the sweep)
               from dask_jobqueue import SLURMCluster      # or PBSCluster
               cluster = SLURMCluster(cores=1, processes=1, memory="2GB", walltime="04:00:00",
                                      job_script_prologue=["export NUMBA_NUM_THREADS=1"])
               cluster.scale(jobs=64)                       # 64 single-core workers
               print(cluster.scheduler_address)             # tcp://10.0.0.1:8786
               input("press enter to stop")

               cellshell sweep ma configs/sweep_ma_paper.yaml --out results/sweep_paper \\
                   --backend dask --scheduler tcp://10.0.0.1:8786

           The parent (the ``cellshell sweep`` process) writes the parts, so workers need no
           shared file system; the package must be importable on the workers.
``serial`` in this process, one point after the other (debugging).

Without dask, a job array works too: ``--shard K/N`` runs the points with
``index % N == K - 1`` (K = 1..N, e.g. ``--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT``);
all shards write into the same folder, then ``cellshell collect DIR``.

Fault handling
--------------
Every point runs in a *guarded child*: the worker forks, the child runs the experiment and
sends its result back through a pipe; the worker waits for it. An exception becomes status
``failed`` (message = the error, traceback in ``DIR/logs/<key>.log``); a child that dies (signal,
``os._exit``, segfault, out-of-memory kill) becomes ``crashed`` with its exit code, and the worker
lives on, so nothing else is lost. ``point_timeout`` kills a child that runs longer (status
``timeout``). Should a worker process itself die anyway (``guard=False``, or it was killed), the
loky pool breaks: the points that were in flight are rerun one at a time in guarded children, so
that only the one that dies again is recorded ``crashed``; queued points are unaffected. With dask,
the scheduler's ``allowed-failures`` is set to 0 for a local cluster; a point whose future ends in
``KilledWorker`` is rerun alone in a guarded child and becomes ``crashed`` only if it dies again
(a dying worker also fails the points it was holding).

Resume: a point whose part exists is skipped (``retry`` lists statuses to run again, e.g.
``("crashed", "failed")``). Parts are written atomically, so a sweep killed at any moment
resumes without losing finished points or leaving half-written files.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import pickle
import select
import signal
import socket
import sys
import time
import traceback
import warnings
from collections import Counter, deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cellshell
from cellshell.experiments import resolve
from cellshell.experiments.base import Status
from cellshell.sweep.config import SweepConfig, SweepError, dump_sweep
from cellshell.sweep.grid import (
    KEY_PARAMS, Grid, Point, config_api, expand, get_dotted, select_shard,
)
from cellshell.sweep.store import PartStore, collect, git_commit, utc_now

#: thread caps for every worker (one process per core; no nested parallelism)
THREAD_ENV = {
    "NUMBA_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
}
BACKENDS = ("local", "dask", "serial")


# ----------------------------------------------------------------------------- worker side
@dataclass(frozen=True)
class Task:
    """What a worker needs for one point (small and picklable)."""

    key: str
    index: int
    experiment: str
    target: Any  # callable, or "module:function"
    config: dict[str, Any]
    guard: bool = True
    timeout: float | None = None
    log: str | None = None  # the guarded child's stdout/stderr go to this file (None: inherited)
    owner: tuple[str, int] = field(default_factory=lambda: (socket.gethostname(), os.getpid()))


def _owner_gone(owner: tuple[str, int]) -> bool:
    """The sweep process that made the task has died (checked on its own host only)."""
    host, pid = owner
    if host != socket.gethostname():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    return False


def _outcome(status: str, message: str = "", **kw: Any) -> dict[str, Any]:
    return {"status": status, "message": message, "values": {}, "units": {}, "tables": {},
            "traceback": "", "wall_s": None, "host": socket.gethostname(), **kw}


def _compute(task: Task) -> dict[str, Any]:
    """Run one experiment; exceptions become a ``failed`` outcome."""
    t0 = time.perf_counter()
    try:
        cfg = config_api().from_dict(task.config)
        res = resolve(task.target)(cfg, out=None, vtk=False)
        status = Status(res.status).value
        return _outcome(status, str(res.message or ""), values=dict(res.values), units=dict(res.units),
                        tables=dict(res.tables or {}), wall_s=time.perf_counter() - t0)
    except Exception as e:  # noqa: BLE001 - every error of a point is recorded, not raised
        tb = traceback.format_exc()
        frame = traceback.extract_tb(e.__traceback__)[-1] if e.__traceback__ else None
        where = f" ({Path(frame.filename).name}:{frame.lineno} in {frame.name})" if frame else ""
        msg = (f"{type(e).__name__}: {e}".strip().splitlines() or [type(e).__name__])[0]
        return _outcome(Status.failed.value, msg + where, traceback=tb, wall_s=time.perf_counter() - t0)


def _describe_exit(status: int) -> str:
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        try:
            name = signal.Signals(sig).name
        except ValueError:
            name = f"signal {sig}"
        return f"killed by {name}"
    if os.WIFEXITED(status):
        return f"exited with code {os.WEXITSTATUS(status)}"
    return f"wait status {status}"


SCHEDULER_TIMEOUT = 10.0   # s to reach a dask scheduler given by --scheduler
OWNER_POLL = 1.0   # s between checks that the sweep process is alive (orphaned points stop)


def run_guarded(task: Task) -> dict[str, Any]:
    """Run ``task`` in a forked child; the child's death or hang is turned into an outcome.

    Uses ``os.fork`` directly (works inside daemonic dask workers, where multiprocessing may
    not start children); on platforms without fork the point runs in this process.
    """
    if not hasattr(os, "fork"):
        return _compute(task)
    t0 = time.perf_counter()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (AttributeError, OSError, ValueError):
            pass
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # child: compute, send, leave without running the parent's atexit handlers
        code = 0
        try:
            os.close(r)
            _redirect_output(task.log)
            out = _compute(task)
            try:
                data = pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL)
            except Exception as e:  # noqa: BLE001
                out = _outcome(Status.failed.value, f"result not picklable: {e}", wall_s=out["wall_s"])
                data = pickle.dumps(out)
            view = memoryview(data)
            while view:
                n = os.write(w, view)
                view = view[n:]
            os.close(w)
        except BaseException:  # noqa: BLE001
            code = 3
        finally:
            os._exit(code)
    os.close(w)
    chunks: list[bytes] = []
    deadline = None if not task.timeout else t0 + task.timeout
    timed_out = orphaned = False
    try:
        while True:
            wait = OWNER_POLL if deadline is None else min(OWNER_POLL, max(0.0, deadline - time.perf_counter()))
            ready, _, _ = select.select([r], [], [], wait)
            if not ready:
                if deadline is not None and time.perf_counter() >= deadline:
                    timed_out = True
                elif _owner_gone(task.owner):          # the sweep was killed: stop its points
                    orphaned = True
                else:
                    continue
                os.kill(pid, signal.SIGKILL)
                break
            chunk = os.read(r, 1 << 20)
            if not chunk:
                break
            chunks.append(chunk)
    finally:
        os.close(r)
        _, status = os.waitpid(pid, 0)
    wall = time.perf_counter() - t0
    if orphaned:
        return _outcome(Status.crashed.value, "the sweep process died; point stopped", wall_s=wall)
    if timed_out:
        return _outcome(Status.timeout.value, f"point killed after {task.timeout:g} s (point timeout)",
                        wall_s=wall)
    try:
        return pickle.loads(b"".join(chunks))
    except Exception:  # noqa: BLE001 - empty or truncated: the child died
        return _outcome(Status.crashed.value, f"worker process {_describe_exit(status)}", wall_s=wall)


def _redirect_output(path: str | None) -> None:
    """Point fds 1 and 2 of this (child) process at ``path``; keep them if it cannot be opened
    (e.g. a dask worker on a machine without the sweep folder)."""
    if not path:
        return
    try:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    except OSError:
        return
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    os.close(fd)
    # Python-level streams may not write to fds 1/2 (e.g. under pytest's capture): rebind them
    sys.stdout = open(1, "w", buffering=1, encoding="utf-8", errors="replace", closefd=False)  # noqa: SIM115
    sys.stderr = open(2, "w", buffering=1, encoding="utf-8", errors="replace", closefd=False)  # noqa: SIM115
    import logging

    for h in logging.getLogger().handlers + [h for lg in logging.Logger.manager.loggerDict.values()
                                             for h in getattr(lg, "handlers", [])]:
        if isinstance(h, logging.StreamHandler) and not isinstance(h, logging.FileHandler):
            h.setStream(sys.stderr)


def execute(task: Task) -> dict[str, Any]:
    """Worker entry point: one point, guarded or not; never raises for the point's own errors."""
    _limit_threads()
    _prepare(task)
    return run_guarded(task) if task.guard else _compute(task)


def _limit_threads() -> None:
    """The thread caps of THREAD_ENV in this process (those the user has not set). numba's by
    ``numba.set_num_threads``, not by its variable: numba was imported before (a dask worker, the
    serial backend) and refuses a changed NUMBA_NUM_THREADS once its threads have run."""
    import numba

    for k, v in THREAD_ENV.items():
        if k != "NUMBA_NUM_THREADS":
            os.environ.setdefault(k, v)
    n = int(os.environ.get("NUMBA_NUM_THREADS", THREAD_ENV["NUMBA_NUM_THREADS"]))
    numba.set_num_threads(max(1, min(n, numba.config.NUMBA_NUM_THREADS)))


def _prepare(task: Task) -> None:
    """Import the config machinery and the experiment's module in the worker, before forking,
    so that every guarded child inherits them instead of importing them again."""
    try:
        config_api()
        import pandas  # noqa: F401 - experiments return DataFrames

        resolve(task.target)
    except Exception:  # noqa: BLE001 - the child will report the error as the point's failure
        pass


# ----------------------------------------------------------------------------- parent side
@dataclass
class SweepSummary:
    """What a run did: counts per status of the points it ran, and of the whole selection."""

    experiment: str
    out: Path
    total: int                      # points in the sweep
    selected: int                   # points of this shard
    skipped: int                    # already had a part
    ran: Counter = field(default_factory=Counter)       # status -> count, this run
    table: Counter = field(default_factory=Counter)     # status -> count, all parts of the selection
    wall_s: float = 0.0
    results: Path | None = None

    @property
    def missing(self) -> int:
        return self.selected - sum(self.table.values())


def warmup(experiment: str) -> None:
    """:func:`cellshell.experiments.warmup` before workers start; a failure only warns (the
    points then report it)."""
    try:
        import cellshell.experiments as ex

        ex.warmup(experiment)
    except Exception as e:  # noqa: BLE001
        warnings.warn(f"warm-up of experiment {experiment!r} failed: {e}", stacklevel=2)


def _worker_env() -> dict[str, str]:
    root = str(Path(cellshell.__file__).resolve().parent.parent)
    path = os.environ.get("PYTHONPATH", "")
    parts = [p for p in path.split(os.pathsep) if p]
    if root not in parts:
        parts.insert(0, root)
    return {**THREAD_ENV, "PYTHONPATH": os.pathsep.join(parts)}


def _crash(message: str) -> dict[str, Any]:
    return _outcome(Status.crashed.value, message)


def _run_serial(tasks: Sequence[Task], jobs: int, on_done, **_: Any) -> None:
    for t in tasks:
        on_done(t, execute(t))


def _run_local(tasks: Sequence[Task], jobs: int, on_done, **_: Any) -> None:
    """loky pool with at most ``jobs`` points in flight, so that a broken pool implicates only
    the points that were running (see module docstring)."""
    from concurrent.futures import FIRST_COMPLETED, wait

    from joblib.externals.loky import ProcessPoolExecutor
    from joblib.externals.loky.process_executor import BrokenProcessPool, TerminatedWorkerError

    broken_errors = (TerminatedWorkerError, BrokenProcessPool)
    env = _worker_env()
    queue = deque(tasks)
    while queue:
        # a pool of our own, not loky's process-wide reusable one: joblib.Parallel in the same
        # process would take that one over and fail on it (AttributeError _temp_folder_manager)
        executor = ProcessPoolExecutor(max_workers=jobs, env=env, timeout=60)
        inflight: dict[Any, Task] = {}
        suspects: list[Task] = []
        broken_msg = ""
        while queue or inflight:
            while queue and len(inflight) < jobs and not suspects:
                t = queue.popleft()
                try:
                    inflight[executor.submit(execute, t)] = t
                except broken_errors as e:  # pool broke between two submissions
                    queue.appendleft(t)
                    broken_msg = str(e)
                    suspects.extend(inflight.values())
                    inflight.clear()
                    break
            if not inflight:
                break
            done, _ = wait(list(inflight), return_when=FIRST_COMPLETED)
            for f in done:
                t = inflight.pop(f)
                try:
                    outcome = f.result()
                except broken_errors as e:
                    suspects.append(t)
                    broken_msg = str(e).splitlines()[0] if str(e) else type(e).__name__
                    continue
                except Exception as e:  # noqa: BLE001 - e.g. the task could not be pickled
                    outcome = _outcome(Status.failed.value, f"{type(e).__name__}: {e}")
                on_done(t, outcome)
            if suspects:
                # the pool is broken: every future still in flight fails the same way
                for f, t in list(inflight.items()):
                    try:
                        on_done(t, f.result(timeout=30))
                    except Exception:  # noqa: BLE001
                        suspects.append(t)
                inflight.clear()
                break
        executor.shutdown(wait=not suspects, kill_workers=bool(suspects))
        if suspects:
            if len(suspects) == 1:
                on_done(suspects[0], _crash(f"worker process died ({broken_msg})"))
            else:  # rerun each alone in a guarded child of this process
                for t in suspects:
                    outcome = run_guarded(Task(**{**t.__dict__, "guard": True}))
                    on_done(t, outcome)


def _run_dask(tasks: Sequence[Task], jobs: int, on_done, scheduler: str | None = None, **_: Any) -> None:
    import logging

    import dask
    from distributed import Client, LocalCluster, as_completed

    try:
        from distributed import KilledWorker
    except ImportError:  # older distributed
        from distributed.scheduler import KilledWorker

    cluster = None
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        if scheduler is None:
            cluster = LocalCluster(
                n_workers=jobs, threads_per_worker=1, processes=True, host="127.0.0.1",
                dashboard_address=None, scheduler_kwargs={"dashboard": False}, silence_logs=logging.ERROR, env=_worker_env(),
            )
            client = Client(cluster)
        else:
            try:
                client = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
            except (OSError, ValueError, TypeError) as e:
                raise SweepError(f"--scheduler {scheduler}: cannot connect ({str(e).splitlines()[0]})") from None
        try:
            futures = {client.submit(execute, t, key=f"cellshell-point-{t.key}", pure=False): t for t in tasks}
            for f in as_completed(list(futures)):
                t = futures[f]
                try:
                    outcome = f.result()
                except KilledWorker as e:
                    # a dying worker takes the other points it held down with it: rerun this one
                    # alone in a guarded child, so only a point that dies again is blamed
                    again = run_guarded(Task(**{**t.__dict__, "guard": True}))
                    if again["status"] == Status.crashed.value:
                        outcome = _crash(f"dask worker died ({e}); run alone: {again['message']}")
                    else:
                        outcome = again
                except Exception as e:  # noqa: BLE001
                    outcome = _outcome(Status.failed.value, f"{type(e).__name__}: {e}")
                on_done(t, outcome)
                f.release()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


_BACKEND_FUNCS = {"local": _run_local, "dask": _run_dask, "serial": _run_serial}


def make_row(point: Point, experiment: str, outcome: dict[str, Any],
             param_units: dict[str, str]) -> tuple[dict[str, Any], dict[str, str]]:
    """Result row and column units for one point (see :mod:`cellshell.sweep.store`)."""
    import json

    values = dict(outcome.get("values") or {})
    steps = values.pop("steps", None)
    wall = values.pop("wall_s", None)
    if wall is None:
        wall = outcome.get("wall_s")
    params = dict(point.coords)
    for k in KEY_PARAMS:
        v = get_dotted(point.config, k)
        if k not in params and isinstance(v, (int, float)) and not isinstance(v, bool):
            params[k] = v                      # an int (mesh.vertices) stays an int
    row = {
        "key": point.key, "index": point.index, "repeat": point.repeat, "experiment": experiment,
        "status": Status(outcome["status"]).value, "message": outcome.get("message") or "",
        "steps": None if steps is None else int(steps), "wall_s": None if wall is None else float(wall),
        "params": params, "values": values,
        "config_json": json.dumps(point.config, sort_keys=True, separators=(",", ":")),
        "version": cellshell.__version__, "git_commit": git_commit(),
        "host": outcome.get("host") or "", "finished_at": utc_now(),
    }
    units = {k: param_units.get(k, "") for k in params}
    units.update({k: u for k, u in (outcome.get("units") or {}).items() if k in values})
    return row, units


def run_points(grid: Grid, experiment: str, out: str | Path, *, jobs: int | None = None,
               backend: str = "local", scheduler: str | None = None,
               shard: tuple[int, int] | None = None, retry: Iterable[str] = (),
               point_timeout: float | None = None, guard: bool = True, do_warmup: bool = True,
               progress: bool = True, collect_results: bool | None = None,
               point_logs: bool = True, console: Any = None) -> SweepSummary:
    """Run the missing points of ``grid`` (this shard) and write their parts under ``out``.

    ``point_logs``: with the guard, each point's stdout/stderr go to ``out/logs/<key>.out``
    (keeps the progress bar readable); tracebacks of failed points to ``out/logs/<key>.log``.
    """
    if backend not in _BACKEND_FUNCS:
        raise SweepError(f"unknown backend {backend!r}; expected one of {', '.join(BACKENDS)}")
    import cellshell.experiments as ex

    if experiment not in ex.REGISTRY:
        raise SweepError(f"unknown experiment {experiment!r}; known: {', '.join(sorted(ex.REGISTRY))}")
    retry = {Status(s).value for s in retry}
    jobs = max(1, int(jobs or os.cpu_count() or 1))
    out = Path(out)
    store = PartStore(out)
    t_start = time.perf_counter()
    selected = select_shard(grid.points, shard)
    if shard is None:  # the exclusive lock is held: no other writer (shards share the folder)
        store.clear_temps()
    existing = store.keys()
    for path in store.quarantine([p.key for p in selected if p.key in existing]):
        print(f"warning: unreadable part moved to {path}; its point is recomputed", file=sys.stderr)
        existing.discard(path.name.split(".")[0])
    todo = [p for p in selected
            if p.key not in existing or (retry and store.status(p.key) in retry)]
    summary = SweepSummary(experiment, out, len(grid.points), len(selected), len(selected) - len(todo))
    by_key = {p.key: p for p in todo}
    target = ex.REGISTRY[experiment]
    if todo:
        try:  # fail fast (exit 2) instead of recording every point as failed
            resolve(target)
        except Exception as e:  # noqa: BLE001
            raise SweepError(f"cannot load experiment {experiment!r} ({target}): {type(e).__name__}: {e}") from None
    logs = (out / "logs").resolve()
    tasks = [Task(p.key, p.index, experiment, target, p.config, guard, point_timeout,
                  str(logs / f"{p.key}.out") if point_logs else None) for p in todo]

    if tasks:
        _limit_threads()
        if do_warmup:
            warmup(experiment)
        bar = _Progress(len(tasks), experiment, enabled=progress, console=console)
        meta = {"experiment": experiment, "axes": grid.names}

        def on_done(task: Task, outcome: dict[str, Any]) -> None:
            point = by_key[task.key]
            row, units = make_row(point, experiment, outcome, grid.units)
            if outcome.get("traceback"):
                log = out / "logs" / f"{task.key}.log"
                log.parent.mkdir(parents=True, exist_ok=True)
                log.write_text(outcome["traceback"])
            store.write(row, units, {**meta, "grid_index": list(point.grid_index)},
                        tables=outcome.get("tables"))
            summary.ran[row["status"]] += 1
            bar.advance(row["status"])

        with bar:
            _BACKEND_FUNCS[backend](tasks, jobs, on_done, scheduler=scheduler)

    keys = {p.key for p in selected}
    for t in store.read_tables([k for k in keys if store.exists(k)]):
        summary.table[t.column("status")[0].as_py()] += 1
    if collect_results is None:
        collect_results = shard is None
    if collect_results:
        summary.results = collect(out)
    summary.wall_s = time.perf_counter() - t_start
    return summary


SWEEP_ID = "sweep.id"      # sha1 of the sweep's point keys, in index order


def sweep_identity(grid: Grid) -> str:
    """What makes a sweep the same sweep: its points (their config keys, in order)."""
    return hashlib.sha1("\n".join(p.key for p in grid.points).encode()).hexdigest()


def claim_folder(out: Path, grid: Grid) -> None:
    """Make ``out`` the folder of ``grid``'s sweep, or refuse: a folder holds one sweep.

    A new folder gets ``sweep.id``; a folder with another sweep's id, or (made before ids were
    written) with parts of points that are not in this grid, is a SweepError.
    """
    ident = sweep_identity(grid)
    id_file = out / SWEEP_ID
    if id_file.is_file():
        if id_file.read_text().strip() != ident:
            raise SweepError(f"{out} holds another sweep (its points differ from this one's): "
                             "choose another --out, or delete the folder to start over")
        return
    parts = out / "parts"
    if parts.is_dir():
        keys = {p.key for p in grid.points}
        foreign = [f.stem for f in parts.glob("*.parquet") if f.stem not in keys]
        if foreign:
            raise SweepError(f"{out} holds parts of another sweep ({len(foreign)} points not in this one, "
                             f"e.g. {foreign[0]}): choose another --out")
    out.mkdir(parents=True, exist_ok=True)
    tmp = id_file.with_suffix(".tmp")
    tmp.write_text(ident + "\n")
    os.replace(tmp, id_file)


@contextlib.contextmanager
def folder_lock(out: Path, shard: tuple[int, int] | None = None):
    """Hold ``out``'s lock while a sweep runs into it (flock: released if the process dies).

    An unsharded run takes ``DIR/.lock`` exclusively; a shard K/N takes it shared and
    ``DIR/.lock.K-N`` exclusively, so the shards of a job array run side by side while a second
    run of the same points stops with a SweepError instead of computing them twice.
    """
    import fcntl

    out.mkdir(parents=True, exist_ok=True)
    names = [(".lock", fcntl.LOCK_EX if shard is None else fcntl.LOCK_SH)]
    if shard is not None:
        names.append((f".lock.{shard[0]}-{shard[1]}", fcntl.LOCK_EX))
    handles = []
    try:
        for name, mode in names:
            fh = open(out / name, "a+")
            handles.append(fh)
            try:
                fcntl.flock(fh, mode | fcntl.LOCK_NB)
            except BlockingIOError:
                raise SweepError(f"another sweep is running into {out} (its lock {name} is held): "
                                 "wait for it, or use another --out") from None
        yield
    finally:
        for fh in handles:
            fh.close()


def run_sweep(sweep: SweepConfig, out: str | Path, *, experiment: str | None = None,
              overrides: Sequence[str] = (), **kwargs: Any) -> SweepSummary:
    """Expand ``sweep`` (with CLI ``overrides`` of the base), keep a copy ``out/sweep.yaml``,
    and run it (keyword arguments as :func:`run_points`)."""
    name = experiment or sweep.experiment
    if not name:
        raise SweepError("no experiment given (sweep file has no 'experiment:' and none was passed)")
    if experiment and sweep.experiment and experiment != sweep.experiment:
        raise SweepError(f"the sweep file is for experiment {sweep.experiment!r}, not {experiment!r}")
    backend = kwargs.get("backend", "local")
    if backend not in BACKENDS:                       # before the folder is made
        raise SweepError(f"unknown backend {backend!r}; expected one of {', '.join(BACKENDS)}")
    if backend == "dask" and kwargs.get("scheduler"):
        try:
            from distributed.comm import parse_address, parse_host_port

            parse_host_port(parse_address(kwargs["scheduler"])[1])
        except ImportError:
            pass
        except (ValueError, TypeError) as e:
            raise SweepError(f"--scheduler {kwargs['scheduler']}: cannot connect ({e})") from None
    grid = expand(sweep, overrides)
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise SweepError(f"--out {out}: is a file; expected a sweep folder (new or of this sweep)")
    with folder_lock(out, kwargs.get("shard")):
        return _claimed_run(sweep, grid, name, out, overrides, kwargs)


def _claimed_run(sweep, grid, name, out, overrides, kwargs) -> SweepSummary:
    claim_folder(out, grid)
    record = sweep.model_copy(deep=True)
    record.experiment = name
    if overrides:
        api = config_api()
        flat: dict[str, Any] = {}
        nested = api.apply({}, list(overrides))

        def walk(d: dict, prefix: str = "") -> None:
            for k, v in d.items():
                if isinstance(v, dict):
                    walk(v, f"{prefix}{k}.")
                else:
                    flat[f"{prefix}{k}"] = v

        walk(nested)
        record.set_ = {**record.set_, **flat}
    dump_sweep(record, out / "sweep.yaml")
    return run_points(grid, name, out, **kwargs)


class _Progress:
    """rich progress bar on stderr: done / not-ok / remaining, ETA."""

    def __init__(self, total: int, label: str, enabled: bool = True, console: Any = None):
        self.enabled = enabled
        self.total = total
        self.counts: Counter = Counter()
        if enabled:
            from rich.console import Console
            from rich.progress import (
                BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self.progress = Progress(
                TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                TextColumn("ok {task.fields[ok]}  [red]not ok {task.fields[bad]}[/]  left {task.fields[left]}"),
                TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
                console=console or Console(stderr=True), transient=False,
            )
            self.task = self.progress.add_task(label, total=total, ok=0, bad=0, left=total)

    def __enter__(self):
        if self.enabled:
            self.progress.start()
        return self

    def __exit__(self, *exc):
        if self.enabled:
            self.progress.stop()

    def advance(self, status: str) -> None:
        self.counts[status] += 1
        if self.enabled:
            done = sum(self.counts.values())
            self.progress.update(self.task, advance=1, ok=self.counts["ok"],
                                 bad=done - self.counts["ok"], left=self.total - done)


def summary_table(summary: SweepSummary):
    """rich Table: per status, points run now and parts in total; wall time."""
    from rich.table import Table

    tab = Table(title=f"sweep {summary.experiment} → {summary.out}")
    tab.add_column("status")
    tab.add_column("this run", justify="right")
    tab.add_column("all parts", justify="right")
    for s in [st.value for st in Status]:
        if summary.ran[s] or summary.table[s]:
            tab.add_row(s, str(summary.ran[s]), str(summary.table[s]))
    tab.add_row("skipped (had a part)", str(summary.skipped), "")
    if summary.missing:
        tab.add_row("[red]missing[/]", "", str(summary.missing))
    tab.add_row("total", str(sum(summary.ran.values())), f"{sum(summary.table.values())}/{summary.selected}")
    tab.caption = f"wall time {summary.wall_s:.1f} s"
    return tab


__all__ = ["Task", "SweepSummary", "execute", "run_guarded", "run_points", "run_sweep", "warmup",
           "summary_table", "make_row", "THREAD_ENV", "BACKENDS"]
