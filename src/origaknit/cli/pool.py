"""Worker processes for batches: each runs one job at a time, a job that runs past its time
limit is stopped, and a worker that dies (killed, out of memory, a crash) costs only the job
it held: it is reported as failed, with the signal, and a new worker takes the next job.

Workers ignore Ctrl-C (the terminal sends it to every process of the run): the parent
decides, and stops them with SIGTERM, which a worker turns into an exception so that a
write in progress completes or is undone (see :mod:`origaknit.io.atomic`). A worker whose
parent dies (SIGKILL leaves it no time to stop them) terminates itself the same way.
"""

from __future__ import annotations

import collections
import gc
import multiprocessing
import os
import signal
import threading
import time
import traceback
from collections.abc import Iterator
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from typing import Any, Protocol

from ..errors import OrigaknitError, Terminated

#: Seconds a stopped worker gets to clean up (finish or undo a write) before SIGKILL.
GRACE = 5.0


class Work(Protocol):
    """A picklable job runner: the result of a job, and the result of one that failed."""

    def __call__(self, job: Any) -> Any: ...

    def failed(self, job: Any, reason: str) -> Any: ...

    def prepare(self, jobs: list[Any]) -> None:
        """Import what the jobs need, once, before workers start: forked workers then
        share the modules instead of each importing them."""


def _terminate(signum: int, frame: Any) -> None:
    raise Terminated


#: Seconds between a worker's checks that its parent is still there.
PARENT_CHECK = 0.25


def _watch_parent(parent: int) -> None:
    """Terminate this worker once its parent is gone (killed outright, it cannot stop its
    workers): SIGTERM, so that a write in progress completes or is undone as when the
    parent stops it. Runs in a thread of the worker."""
    while os.getppid() == parent:
        time.sleep(PARENT_CHECK)
    os.kill(os.getpid(), signal.SIGTERM)


def _serve(conn: Connection, work: Work, parent: int | None = None) -> None:
    """A worker's loop: jobs in, results out, until told to stop (None), terminated, or its
    parent ``parent`` is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _terminate)
    if parent is not None:
        threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    try:
        while True:
            message = conn.recv()
            if message is None:
                return
            index, job = message
            try:
                result = work(job)
            except Terminated:
                raise
            except BaseException as exc:  # noqa: BLE001 - a bug: report it, keep serving
                if os.environ.get("ORIGAKNIT_DEBUG"):
                    traceback.print_exc()
                result = work.failed(job, f"internal error ({type(exc).__name__}: {exc}); "
                                     "please report it (set ORIGAKNIT_DEBUG=1 for a traceback)")
            try:
                conn.send((index, result))
            except (TypeError, ValueError, AttributeError, RecursionError) as exc:  # pickling
                conn.send((index, work.failed(job, f"internal error (the result could not be "
                                                   f"returned: {type(exc).__name__})")))
    except (Terminated, EOFError, OSError):
        return
    finally:
        conn.close()


@dataclass
class _Worker:
    process: Any
    conn: Connection
    job: int | None = None
    started: float = field(default=0.0)

    def give(self, index: int, job: Any) -> bool:
        """Hand the worker a job; False if it is gone (killed while it waited)."""
        try:
            self.conn.send((index, job))
        except OSError:
            return False
        self.job, self.started = index, time.monotonic()
        return True


def _start(context: Any, work: Work) -> _Worker:
    parent, child = context.Pipe()
    process = context.Process(target=_serve, args=(child, work, os.getpid()), daemon=True)
    # a forked worker shares the parent's memory until it writes to it; keeping the
    # parent's objects out of the worker's garbage collection keeps it from copying them all
    gc.freeze()
    try:
        process.start()
    finally:
        gc.unfreeze()
    child.close()
    return _Worker(process, parent)


def _stop(worker: _Worker, *, now: bool) -> None:
    """End a worker: ask it to stop (``now`` False, between jobs) or terminate it, and kill
    it if it does not end within :data:`GRACE`."""
    process = worker.process
    if not now:
        try:
            worker.conn.send(None)
        except OSError:
            pass
        process.join(GRACE)
    if process.is_alive():
        process.terminate()
        process.join(GRACE)
    if process.is_alive():
        process.kill()
        process.join()
    worker.conn.close()


def death(exitcode: int | None) -> str:
    """Why a worker ended without answering, for the job it held."""
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        hint = " (out of memory, or stopped from outside)" if name == "SIGKILL" else ""
        return f"the worker compiling it was killed by {name}{hint}"
    return f"the worker compiling it exited unexpectedly (status {exitcode})"


def run_pool(jobs: list[Any], work: Work, *, workers: int,
             timeout: float | None) -> Iterator[Any]:
    """Results in job order, from up to ``workers`` processes; ``timeout`` seconds per job
    (None: no limit)."""
    context = multiprocessing.get_context()
    size = max(1, min(workers, len(jobs)))
    if size > 1 and context.get_start_method() == "fork":
        work.prepare(jobs)  # one import here instead of one per worker
    waiting = collections.deque(range(len(jobs)))
    finished: dict[int, Any] = {}
    pool: list[_Worker] = []
    emitted = 0
    try:
        while emitted < len(jobs):
            while emitted in finished:
                yield finished.pop(emitted)
                emitted += 1
            if emitted >= len(jobs):
                break
            for worker in list(pool):
                if worker.job is None and waiting:
                    index = waiting.popleft()
                    if not worker.give(index, jobs[index]):
                        waiting.appendleft(index)  # its worker died idle: another takes it
                        _stop(worker, now=True)
                        pool.remove(worker)
            while len(pool) < size and waiting:
                try:
                    worker = _start(context, work)
                except OSError as exc:  # out of processes or memory
                    if pool:
                        size = len(pool)  # go on with the workers there are
                        break
                    raise OrigaknitError(f"cannot start a worker process "
                                         f"({exc.strerror or exc})") from None
                pool.append(worker)
                index = waiting.popleft()
                if not worker.give(index, jobs[index]):
                    waiting.appendleft(index)
                    _stop(worker, now=True)
                    pool.remove(worker)
                    if not pool:
                        raise OrigaknitError("a new worker process ended at once")
                    size = len(pool)
            busy = [w for w in pool if w.job is not None]
            limit = None
            if timeout is not None:
                limit = max(0.0, min(w.started + timeout for w in busy) - time.monotonic())
            wait([w.conn for w in busy] + [w.process.sentinel for w in busy], timeout=limit)
            for worker in busy:
                job = worker.job
                assert job is not None
                index = job
                if worker.conn.poll():
                    try:
                        answered, result = worker.conn.recv()
                    except (EOFError, OSError):
                        answered, result = index, None
                    if result is not None:
                        finished[answered] = result
                        worker.job = None
                        continue
                if not worker.process.is_alive():
                    worker.process.join()
                    finished[index] = work.failed(jobs[index], death(worker.process.exitcode))
                elif timeout is not None and time.monotonic() - worker.started >= timeout:
                    finished[index] = work.failed(
                        jobs[index], f"stopped after {timeout:g} s (--timeout); the pattern "
                        "may be too large, or hit a bug: compile it alone to see")
                else:
                    continue
                _stop(worker, now=True)
                pool.remove(worker)
    finally:
        for worker in pool:
            _stop(worker, now=worker.job is not None)
