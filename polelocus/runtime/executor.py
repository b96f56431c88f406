"""One way to run many independent evaluations: serially or in a process pool.

Worker processes are set up in one place (:func:`_init_worker`): one BLAS thread each (two
workers on two cores, no oversubscription) and the problem object they evaluate, sent
once per worker instead of once per task. Progress is a callback of the caller; nothing
here prints.

Workers end with their parent, however it ends (even ``SIGKILL``, which runs no clean-up
in the parent): each worker watches, in a daemon thread, whether its parent is gone and
then exits at once; on Linux the kernel also kills a direct child when its parent dies
(``prctl(PR_SET_PDEATHSIG, SIGKILL)``), which works even while the worker is inside a long
compiled call that holds the GIL. A :class:`~polelocus.errors.ParameterError` raised in a
worker reaches the caller as the same error (it does not pickle by itself).
"""

import os
import signal
import sys
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

from polelocus.errors import ParameterError

__all__ = ["Executor", "default_workers"]

_WORKER = {}   # per worker process: the problem it evaluates (set by the pool initializer)


def default_workers():
    """Worker processes used when the caller gives none: the CPU count, at most 2."""
    return min(2, os.cpu_count() or 1)


def _limit_threads():
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:                      # pragma: no cover - declared dependency
        return
    threadpool_limits(1)


PARENT_POLL = 0.5
"""Seconds between two checks of a worker that its parent is still alive."""

_PR_SET_PDEATHSIG = 1      # from <linux/prctl.h>


def _set_pdeathsig():
    """Ask the Linux kernel to SIGKILL this process when its parent dies (no-op elsewhere).

    Returns
    -------
    bool
        Whether the request was accepted.
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError, ValueError):       # no libc or no prctl: the thread
        return False                                    # below is enough


def _alive(pid):
    """Whether process ``pid`` exists (a zombie counts as gone)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:                 # exists, owned by another user
        return True
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            return fh.read().rsplit(b")", 1)[1].split()[0] != b"Z"
    except (OSError, IndexError):
        return True


def _end_with_parent(parent_pid, pdeathsig):
    """Make this worker exit (``os._exit(1)``) as soon as its parent process is gone.

    ``parent_pid`` is the pid of the process that made the pool. A direct child (fork and
    spawn start methods) sees ``os.getppid()`` change when that process dies; a worker
    made by a fork server sees the server die after its parent, or checks the parent's pid.
    """
    ppid = os.getppid()
    direct = parent_pid is None or ppid == parent_pid
    if direct and pdeathsig:
        _set_pdeathsig()
        if os.getppid() != ppid:            # died before the request took effect
            os._exit(1)
    if parent_pid is not None and not direct and not _alive(parent_pid):
        os._exit(1)

    def watch():
        while True:
            time.sleep(PARENT_POLL)
            if os.getppid() != ppid or (not direct and not _alive(parent_pid)):
                os._exit(1)

    threading.Thread(target=watch, name="polelocus-parent-watch", daemon=True).start()


def _init_worker(problem, parent_pid=None, pdeathsig=False, workers=1):
    _end_with_parent(parent_pid, pdeathsig)
    _limit_threads()
    # the memory guard of the pole solve (polelocus.ritz.size) shares the machine between
    # the workers that solve at the same time
    os.environ["POLELOCUS_CONCURRENT_SOLVES"] = str(int(workers))
    _WORKER["problem"] = problem


class _WorkerParameterError(Exception):
    """A worker's :class:`ParameterError` in a form that pickles (field, detail)."""

    def __init__(self, field, detail):
        super().__init__(field, detail)
        self.field, self.detail = field, detail


def _work(value):
    try:
        return _WORKER["problem"](value)
    except ParameterError as err:           # its (field, message) __init__ does not unpickle
        raise _WorkerParameterError(err.field, err.detail) from None


class Executor:
    """Evaluate ``problem(value)`` for many values, in order or as they finish.

    Parameters
    ----------
    workers : int, optional
        1 for serial evaluation in this process; more for a process pool (default
        :func:`default_workers`).

    Notes
    -----
    ``problem`` must be picklable for a pool: it is sent to each worker once, by the pool
    initializer.
    """

    def __init__(self, workers=None):
        self.workers = default_workers() if workers is None else int(workers)

    def _pool(self, problem):
        # the kernel's parent-death signal follows the thread that forked the worker: ask for
        # it only when that is the main thread (the pool forks from the thread that submits)
        pdeathsig = threading.current_thread() is threading.main_thread()
        return ProcessPoolExecutor(self.workers, initializer=_init_worker,
                                   initargs=(problem, os.getpid(), pdeathsig, self.workers))

    def map(self, problem, values, chunksize=None):
        """Yield ``problem(v)`` for each of ``values`` in order.

        Parameters
        ----------
        problem : callable
        values : sequence
        chunksize : int, optional
            Values per pool task (default: a quarter of the values per worker).

        Yields
        ------
        object
            The results, in the order of ``values``.
        """
        values = list(values)
        if self.workers <= 1:
            yield from (problem(v) for v in values)
            return
        chunk = chunksize or max(1, len(values) // (4 * self.workers))
        ex = self._pool(problem)
        try:
            yield from ex.map(_work, values, chunksize=chunk)
        except _WorkerParameterError as err:
            raise ParameterError(err.field, err.detail) from None
        finally:          # an error or an early stop: drop the tasks not started yet
            ex.shutdown(wait=True, cancel_futures=True)

    def as_completed(self, problem, values):
        """Yield ``(index, problem(values[index]))`` as the evaluations finish.

        Parameters
        ----------
        problem : callable
            Picklable for a pool. An exception it raises propagates to the caller (and
            stops the loop): a problem that expects some evaluations to fail catches
            those itself and returns a failed result.
        values : sequence

        Yields
        ------
        tuple (int, object)
            The index of the value in ``values`` and its result; in the order of
            ``values`` when serial, in the order the workers finish otherwise.

        Notes
        -----
        One pool task per value (an evaluation takes seconds, so the per-task cost does
        not matter and a result is reported as soon as it exists). Stopping early (closing
        the generator, ``break`` in a ``for`` loop, or an error) cancels the evaluations
        not started yet and waits for the running ones to end, as :meth:`map` does.
        """
        values = list(values)
        if self.workers <= 1:
            for i, v in enumerate(values):
                yield i, problem(v)
            return
        ex = self._pool(problem)
        try:
            pending = {ex.submit(_work, v): i for i, v in enumerate(values)}
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in sorted(done, key=pending.get):   # ties: in order of values
                    i = pending.pop(fut)
                    try:
                        result = fut.result()
                    except _WorkerParameterError as err:
                        raise ParameterError(err.field, err.detail) from None
                    yield i, result
        finally:          # an error or an early stop: drop the tasks not started yet
            ex.shutdown(wait=True, cancel_futures=True)
