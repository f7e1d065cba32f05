"""Running a study on dask.distributed: a LocalCluster of worker processes, or a cluster given.

Tasks already in the store are skipped, so the same command resumes a study.  Each task runs
in a worker process with one thread (and HiGHS on one thread); its row is written to the store
as soon as it arrives.  A worker that dies has its task retried by Dask (up to its allowed
failures, then the row records the error).  The stop flag — set by Ctrl-C — cancels what is
left within a few seconds; what finished stays.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from recon_opt.models import ReconInputError
from recon_opt.studies.spec import Task
from recon_opt.studies.store import ResultStore
from recon_opt.studies.tasks import run_task

__all__ = ["ProgressLine", "StudyOutcome", "run_study"]

_POLL_S = 0.2
"""How often the runner looks at the stop flag while it waits for tasks."""


@dataclass
class StudyOutcome:
    """What a run of a study did."""

    total: int
    skipped: int
    finished: int
    failed: int
    interrupted: bool
    wall_s: float


class ProgressLine:
    """A one-line progress bar on standard error: count, rate and the time left."""

    def __init__(self, total: int, stream: Any = None):
        stream = sys.stderr if stream is None else stream
        self.total, self.stream, self.began, self.done = total, stream, time.perf_counter(), 0
        self.tty = bool(getattr(stream, "isatty", lambda: False)())
        self.last = 0.0

    def step(self, failed: bool = False) -> None:
        """One more task done."""
        self.done += 1
        now = time.perf_counter()
        if not self.tty and now - self.last < 5 and self.done < self.total:
            return
        self.last = now
        rate = self.done / max(now - self.began, 1e-9)
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        width = 30
        filled = int(width * self.done / max(self.total, 1))
        bar = "#" * filled + "." * (width - filled)
        mark = " (a task failed)" if failed else ""
        line = f"[{bar}] {self.done}/{self.total}  {rate:.2f} tasks/s  {_clock(left)} left{mark}"
        print(("\r" if self.tty else "") + line, end="" if self.tty else "\n", file=self.stream)
        if self.tty and self.done == self.total:
            print(file=self.stream)


def _clock(seconds: float) -> str:
    if seconds == float("inf"):
        return "--:--"
    m, s = divmod(int(seconds + 0.5), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


def _client(workers: int, scheduler: str | None) -> Any:
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            return Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise ReconInputError(
                f"cannot reach the scheduler at {scheduler!r}: {reason}"
            ) from None
    _workers_ignore_sigint()
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=50,
        env={"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"},
    )
    return Client(cluster)


def _workers_ignore_sigint() -> None:
    """Local workers are forked from a fork server started with SIGINT ignored, so that they
    ignore it too: Ctrl-C in a terminal (or ``timeout -s INT``) signals the whole process
    group, and a worker that took it would die with a traceback mid-task instead of being
    stopped by the runner.  The window in which this process ignores SIGINT is the fork
    server's start alone, a few milliseconds; a fork server already running is kept."""
    import multiprocessing.forkserver

    import dask

    dask.config.set({"distributed.worker.multiprocessing-method": "forkserver"})
    if threading.current_thread() is not threading.main_thread():
        multiprocessing.forkserver.ensure_running()
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        multiprocessing.forkserver.ensure_running()
    finally:
        signal.signal(signal.SIGINT, previous)


def run_study(
    tasks: list[Task],
    store: ResultStore,
    workers: int = 2,
    scheduler: str | None = None,
    stop: threading.Event | None = None,
    on_row: Callable[[dict[str, Any]], None] | None = None,
    progress: ProgressLine | None = None,
) -> StudyOutcome:
    """Run the tasks not yet in ``store`` on ``workers`` local worker processes (or on the
    cluster at ``scheduler``), writing each row as it arrives; compact the store at the end."""
    from distributed import as_completed

    began = time.perf_counter()
    stop = stop or threading.Event()
    done = store.done_keys()
    todo = [t for t in tasks if t.key not in done]
    finished = failed = 0
    interrupted = False
    if todo and not stop.is_set():
        client = _client(workers, scheduler)
        try:
            futures = [client.submit(run_task, t, key=f"task-{t.key}", pure=False) for t in todo]
            pending = as_completed(futures, with_results=False)
            while not pending.is_empty():
                if stop.is_set():
                    interrupted = True
                    client.cancel(futures)
                    break
                for future in pending.next_batch(block=False) or []:
                    row = _row_of(future, todo)
                    store.add(row)
                    finished += 1
                    failed += row.get("error") is not None
                    if on_row is not None:
                        on_row(row)
                    if progress is not None:
                        progress.step(row.get("error") is not None)
                time.sleep(_POLL_S)
        finally:
            _close(client, scheduler is None, interrupted or stop.is_set())
            store.compact()
    else:
        store.compact()
    return StudyOutcome(
        len(tasks),
        len(tasks) - len(todo),
        finished,
        failed,
        interrupted or stop.is_set(),
        time.perf_counter() - began,
    )


def _row_of(future: Any, todo: list[Task]) -> dict[str, Any]:
    """A finished future's row; a task whose workers kept dying is a row with the error."""
    try:
        row: dict[str, Any] = future.result()
        return row
    except Exception as exc:  # KilledWorker and the like: the row records it
        key = future.key.removeprefix("task-")
        task = next(t for t in todo if t.key == key)
        return {
            "key": key,
            "kind": task.kind,
            **dict(task.options),
            "error": f"{type(exc).__name__}: {exc}",
        }


def _close(client: Any, local: bool, interrupted: bool) -> None:
    """Close the client, and a local cluster.  After an interrupt the local workers are still
    inside their tasks (HiGHS does not return to Python to hear of a cancel), so they are
    killed rather than waited for (a worker shutting down prints the connections it loses):
    a study stops within about two seconds.  A close that times out once the workers are gone
    is not an error of the study."""
    cluster = client.cluster if local else None
    if cluster is not None and interrupted:
        for nanny in list(cluster.workers.values()):
            process = getattr(getattr(nanny, "process", None), "process", None)
            if process is not None and process.is_alive():
                nanny.close_gracefully(reason="study interrupted")  # do not restart it
                process.kill()
    with contextlib.suppress(TimeoutError, OSError):
        client.close(timeout=5)
    if cluster is not None:
        with contextlib.suppress(TimeoutError, OSError):
            cluster.close(timeout=5)
