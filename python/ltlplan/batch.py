"""Batch planning: many (map, task, planner, seed) problems in parallel, resumable.

A problems file is JSON Lines; each line is one problem::

    {"id": "p1", "map": "examples/paper.json", "ltl": "F(g1 & F g2)", "planner": "rrt", "seed": 3}

``map`` is a path (relative to the problems file) or an inline map object; the task is one of
``ltl`` (formula text), ``task`` (English, translated offline) or ``dfa`` (a DFA table or a path
to one); every other key is a :func:`ltlplan.plan` keyword (``planner``, ``high_level``,
``seed``, ``merge``, ``step_size``, ...). ``id`` defaults to ``line-<n>``.

Results are appended to the output file, one JSON line per problem, as each finishes. A rerun
skips the ids already there (a line cut short by a crash is dropped and redone), so an
interrupted batch loses nothing and never duplicates a line. A problem whose result is
``"status": "error"`` (a bad problem, a missing map) is not done: a rerun drops its line and
solves it again, so a fixed problems file needs no hand editing of the results.

With ``"verify": true`` a problem's solved path is driven by the PID tracker and verified; its
line then has ``"verified": true | false`` and ``"verification"`` (``passed``, ``reason``, the
failures, the cross-track errors and the minimum obstacle distance). Without it, ``"verified"``
is ``null``.

Executors: ``process`` (a local process pool), ``ray`` (``ray.init()``: a local Ray instance,
or the cluster in ``RAY_ADDRESS``) and ``dask`` (a ``dask.distributed`` local cluster, or the
scheduler in ``DASK_SCHEDULER_ADDRESS``). Ray and Dask are optional extras.
"""

from __future__ import annotations

import concurrent.futures as cf
import functools
import json
import os
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._io import read_jsonl

EXECUTORS = ("process", "ray", "dask")
_TASK_KEYS = ("ltl", "task", "dfa")


@dataclass
class BatchSummary:
    """What :func:`run_batch` did."""

    total: int
    skipped: int
    solved: int = 0
    failed: int = 0
    errors: int = 0
    verified: int = 0
    verification_failed: int = 0
    retried: int = 0
    seconds: float = 0.0
    statuses: dict[str, int] = field(default_factory=dict)

    @property
    def done(self) -> int:
        return self.solved + self.failed + self.errors

    def __str__(self) -> str:
        parts = ", ".join(f"{k} {v}" for k, v in sorted(self.statuses.items()))
        checked = self.verified + self.verification_failed
        verification = (
            f"; verification passed {self.verified}, failed {self.verification_failed}" if checked else ""
        )
        retried = f", {self.retried} errored before and retried" if self.retried else ""
        return (
            f"{self.done} problems in {self.seconds:.1f} s ({parts or 'none'}){verification}; "
            f"{self.skipped} already done{retried}, {self.total} in the file"
        )


def read_problems(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """Parse and check a problems file. Raises ValueError naming the line."""
    p = Path(path)
    problems: list[dict[str, Any]] = []
    seen: set[str] = set()
    for n, prob in read_jsonl(p, "problems file"):
        if not isinstance(prob, dict):
            raise ValueError(f"{p}:{n}: a problem must be a JSON object")
        prob.setdefault("id", f"line-{n}")
        pid = str(prob["id"])
        if pid in seen:
            raise ValueError(f"{p}:{n}: duplicate problem id '{pid}'")
        seen.add(pid)
        if "map" not in prob:
            raise ValueError(f"{p}:{n}: problem '{pid}' has no \"map\"")
        given = [k for k in _TASK_KEYS if k in prob]
        if len(given) != 1:
            raise ValueError(f'{p}:{n}: problem \'{pid}\' needs exactly one of "ltl", "task", "dfa"')
        prob["id"] = pid
        problems.append(prob)
    return problems


def finished_ids(out: str | os.PathLike[str]) -> set[str]:
    """Ids already done in a results file: every id with a result other than ``"error"``. A
    trailing partial line (a crash mid-write) is cut off."""
    return _scan_results(out, drop_errors=False)[0]


def _scan_results(out: str | os.PathLike[str], drop_errors: bool) -> tuple[set[str], set[str]]:
    """(ids done, ids whose line said ``error``). Cuts a trailing partial line; with
    ``drop_errors`` rewrites the file without the error lines (atomically), so a retried
    problem ends with one line."""
    from ._io import write_bytes_atomic

    p = Path(out)
    if not p.exists():
        return set(), set()
    data = p.read_bytes()
    if data and not data.endswith(b"\n"):
        keep = data.rfind(b"\n") + 1
        with open(p, "r+b") as f:
            f.truncate(keep)
        data = data[:keep]
    done: set[str] = set()
    errored: set[str] = set()
    kept: list[bytes] = []
    for raw in data.splitlines(keepends=True):
        try:
            rec = json.loads(raw)
            pid = str(rec["id"])
        except (json.JSONDecodeError, KeyError, TypeError, UnicodeDecodeError):
            kept.append(raw)
            continue
        if isinstance(rec, dict) and rec.get("status") == "error":
            errored.add(pid)
            continue
        done.add(pid)
        kept.append(raw)
    errored -= done
    if drop_errors and len(kept) != len(data.splitlines()):
        write_bytes_atomic(p, b"".join(kept))
    return done, errored


@functools.lru_cache(maxsize=64)
def _load_map(path: str) -> Any:
    from .map import Map

    return Map.from_json(path)


def solve_problem(problem: dict[str, Any], base_dir: str = ".", include_path: bool = True) -> dict[str, Any]:
    """Plan one problem; never raises for bad problems (the result says ``error``)."""
    from .map import Map
    from .plan import plan

    t0 = time.perf_counter()
    out: dict[str, Any] = {"id": problem["id"]}
    try:
        opts = {k: v for k, v in problem.items() if k not in ("id", "map", *_TASK_KEYS)}
        m = problem["map"]
        if isinstance(m, str):
            mp = Path(m)
            m = _load_map(str(mp if mp.is_absolute() else Path(base_dir) / mp))
        elif isinstance(m, dict):
            m = Map.from_dict(m)  # validated once, for translation and planning alike
        if "ltl" in problem:
            task: Any = problem["ltl"]
        elif "task" in problem:
            from . import nl

            task = nl.translate(problem["task"], m, embeddings=False).ltl
            out["ltl"] = task
        else:
            task = problem["dfa"]
            if isinstance(task, str):
                dp = Path(task)
                task = json.loads((dp if dp.is_absolute() else Path(base_dir) / dp).read_text())
        res = plan(m, task, **opts)
        out.update(
            status=res.status.value,
            message=res.message,
            path_length=res.path_length,
            timings=res.timings,
            counts=res.counts,
            options=res.options,
            verified=None,
        )
        if res.tracking is not None:
            tr = res.tracking
            out["verified"] = bool(tr.passed)
            out["verification"] = {
                "passed": bool(tr.passed),
                "reason": tr.reason,
                "failures": list(tr.failures),
                "max_cross_track_error": tr.max_cross_track_error,
                "rms_cross_track_error": tr.rms_cross_track_error,
                "min_obstacle_distance": tr.min_obstacle_distance,
                "duration_s": tr.duration_s,
            }
        if include_path:
            out["path"] = res.path.tolist()
    except (ValueError, TypeError, KeyError, OSError) as e:
        out.update(status="error", message=str(e))
    out["wall_s"] = time.perf_counter() - t0
    return out


def _iter_process(
    problems: list[dict[str, Any]], workers: int, base_dir: str, include_path: bool
) -> Iterator[dict[str, Any]]:
    if workers <= 1:
        for p in problems:
            yield solve_problem(p, base_dir, include_path)
        return
    with cf.ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(solve_problem, p, base_dir, include_path) for p in problems]
        try:
            for f in cf.as_completed(futures):
                yield f.result()
        finally:
            for f in futures:
                f.cancel()


def _iter_ray(
    problems: list[dict[str, Any]], workers: int, base_dir: str, include_path: bool
) -> Iterator[dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise ValueError("executor 'ray' needs Ray: pip install 'ray[default]'") from None
    started = False
    if not ray.is_initialized():
        address = os.environ.get("RAY_ADDRESS")
        if address:
            ray.init(address=address)
        else:
            ray.init(num_cpus=max(1, workers), include_dashboard=False, log_to_driver=False)
        started = True
    try:
        remote = ray.remote(num_cpus=1)(solve_problem)
        pending = [remote.remote(p, base_dir, include_path) for p in problems]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        if started:
            ray.shutdown()


_DASK_START_TIMEOUT_S = 120


def _iter_dask(
    problems: list[dict[str, Any]], workers: int, base_dir: str, include_path: bool
) -> Iterator[dict[str, Any]]:
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise ValueError("executor 'dask' needs Dask: pip install 'dask[distributed]'") from None
    import dask

    address = os.environ.get("DASK_SCHEDULER_ADDRESS")
    cluster = None
    if not address:
        # A local cluster whose workers fail to start, or all die, would leave the tasks waiting
        # without end: its scheduler fails tasks that stay without a worker for this long.
        with dask.config.set({"distributed.scheduler.no-workers-timeout": f"{_DASK_START_TIMEOUT_S}s"}):
            cluster = LocalCluster(
                n_workers=max(1, workers), threads_per_worker=1, processes=True, dashboard_address=None
            )
    client = Client(address or cluster)
    try:
        if cluster is not None:
            try:
                client.wait_for_workers(max(1, workers), timeout=_DASK_START_TIMEOUT_S)
            except TimeoutError:
                raise RuntimeError(
                    f"executor 'dask': the local cluster's {max(1, workers)} workers did not start "
                    f"within {_DASK_START_TIMEOUT_S} s"
                ) from None
        futures = [client.submit(solve_problem, p, base_dir, include_path, pure=False) for p in problems]
        for f in as_completed(futures):
            yield f.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_batch(
    problems_path: str | os.PathLike[str],
    out_path: str | os.PathLike[str],
    *,
    workers: int = 1,
    executor: str = "process",
    include_path: bool = True,
    progress: Callable[[int, int], None] | None = None,
) -> BatchSummary:
    """Solve every problem of ``problems_path`` not yet in ``out_path``, appending results.

    Raises
    ------
    ValueError
        Unreadable or malformed problems file, unknown executor, workers < 1.
    """
    if executor not in EXECUTORS:
        raise ValueError(f"executor: '{executor}' is not one of {', '.join(EXECUTORS)}")
    if workers < 1:
        raise ValueError("workers: must be >= 1")
    problems = read_problems(problems_path)
    done, errored = _scan_results(out_path, drop_errors=True)
    todo = [p for p in problems if p["id"] not in done]
    summary = BatchSummary(
        total=len(problems),
        skipped=len(problems) - len(todo),
        retried=sum(1 for p in todo if p["id"] in errored),
    )
    base_dir = str(Path(problems_path).resolve().parent)
    it = {"process": _iter_process, "ray": _iter_ray, "dask": _iter_dask}[executor]
    t0 = time.perf_counter()
    Path(out_path).parent.mkdir(parents=True, exist_ok=True)
    with open(out_path, "a", encoding="utf-8") as out:
        for k, result in enumerate(it(todo, workers, base_dir, include_path), start=1):
            # One write per line, flushed: a kill leaves at most one partial line.
            out.write(json.dumps(result) + "\n")
            out.flush()
            status = result["status"]
            summary.statuses[status] = summary.statuses.get(status, 0) + 1
            if status == "solved":
                summary.solved += 1
            elif status == "error":
                summary.errors += 1
            else:
                summary.failed += 1
            if result.get("verified") is True:
                summary.verified += 1
            elif result.get("verified") is False:
                summary.verification_failed += 1
            if progress is not None:
                progress(k, len(todo))
    summary.seconds = time.perf_counter() - t0
    return summary
