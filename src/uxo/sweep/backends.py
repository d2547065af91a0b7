"""Where the runs of a sweep run: here, in local processes, or on a Ray cluster.

Each back end takes an iterator of :class:`~uxo.sweep.runner.Job` and yields each result
record as its run finishes (in the order they finish, not the order of the jobs); only a
bounded number of jobs is in flight at once, so a sweep of a million worlds holds a few
of them in memory, not all. Breaking off the iteration (Ctrl-C) stops the rest: what
has been yielded is kept by the caller, runs still going are dropped.

- :func:`local_results` with ``workers == 1``: in this process, one run after the other;
- :func:`local_results` with more: a pool of that many processes
  (:mod:`concurrent.futures`; each ignores Ctrl-C, which the sweep's own process handles),
  living for the whole sweep. They are forked from a ``forkserver`` that has loaded, once,
  what every run needs (:mod:`uxo.sweep.preload`): a worker starts at once, with the
  modules, the lexicon and its English parser loaded, instead of paying some seconds of CPU
  for them. The forkserver is a fresh process of one thread, not the sweep's own (whose
  progress bar runs a thread), so forking it is safe; where there is no forkserver
  (Windows), the workers are spawned and each loads what it needs;
- :func:`ray_results`: Ray tasks (``pip install 'sneps-uxo[ray]'``), a batch of jobs each,
  on the cluster at ``address`` (``"auto"``: the one this machine belongs to; ``"local"``:
  a Ray instance of its own started here). A Ray already initialised by the caller
  (``ray.init(...)`` before) is used as it is.

Every back end calls :func:`uxo.sweep.runner.run_job`, so a job's record (its ``cpu``
aside) is the same whichever ran it.
"""

from __future__ import annotations

import concurrent.futures as cf
import importlib
import multiprocessing
import signal
from collections.abc import Iterator
from itertools import islice
from typing import Any

from uxo.sweep.runner import Job, run_batch, run_job

__all__ = ["RayUnavailable", "local_results", "ray_results", "worker_context"]


class RayUnavailable(Exception):
    """Ray is not installed, or its cluster cannot be reached; the message says which."""


def _quiet_worker() -> None:
    """A worker process leaves Ctrl-C to the sweep's own process."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


PRELOAD = "uxo.sweep.preload"


def worker_context() -> multiprocessing.context.BaseContext:
    """How the local workers are started: forked from a preloaded forkserver, else spawned.

    The forkserver has imported :data:`PRELOAD` (the runs' modules and data, loaded once).
    """
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload([PRELOAD])  # read when the forkserver starts
    return ctx


def local_results(jobs: Iterator[Job], workers: int = 1) -> Iterator[dict[str, Any]]:
    """Each job's record as it finishes, run here or in a pool of ``workers`` processes.

    ``workers == 1``.
    """
    if workers <= 1:
        for job in jobs:
            yield run_job(job)
        return
    pool = cf.ProcessPoolExecutor(max_workers=workers, mp_context=worker_context(),
                                  initializer=_quiet_worker)
    pending: set[cf.Future[dict[str, Any]]] = set()
    window = 4 * workers
    try:
        for job in islice(jobs, window):
            pending.add(pool.submit(run_job, job))
        while pending:
            done, pending = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
            for fut in done:
                yield fut.result()
                nxt = next(jobs, None)
                if nxt is not None:
                    pending.add(pool.submit(run_job, nxt))
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _batches(jobs: Iterator[Job], size: int) -> Iterator[list[Job]]:
    while batch := list(islice(jobs, size)):
        yield batch


def ray_results(jobs: Iterator[Job], address: str = "auto",
                batch: int = 8) -> Iterator[dict[str, Any]]:
    """Each job's record as its batch finishes, run as Ray tasks on the cluster at ``address``.

    :class:`RayUnavailable` when Ray is not installed or not reachable.
    """
    try:
        ray: Any = importlib.import_module("ray")  # an optional extra: typed loosely
    except ImportError:
        raise RayUnavailable("Ray is not installed: pip install 'sneps-uxo[ray]'") from None
    started = False
    if not ray.is_initialized():
        try:
            ray.init(address=None if address == "local" else address, include_dashboard=False,
                     log_to_driver=False, configure_logging=False)
        except (ConnectionError, RuntimeError, ValueError) as err:
            raise RayUnavailable(f"cannot reach the Ray cluster at {address!r}: {err}") from None
        started = True
    task = ray.remote(run_batch)
    cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
    batches = _batches(jobs, max(1, batch))
    pending: list[Any] = [task.remote(b) for b in islice(batches, 2 * cpus)]
    try:
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                nxt = next(batches, None)
                if nxt is not None:
                    pending.append(task.remote(nxt))
                yield from ray.get(ref)
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()
