"""Evaluations on a Dask cluster: :class:`DaskExecutor`, with the interface of
:class:`~polelocus.runtime.executor.Executor` (``map`` in order, ``as_completed`` as they
finish), and :func:`executor_for`, which picks one of the two.

dask is an optional dependency, imported inside the functions that need it: without it,
``import polelocus`` works and only :class:`DaskExecutor` raises an ImportError saying
what to install.

Failures, and which knob covers each:

- a problem that **raises** is run again up to ``retries`` times (Dask's ``retries``);
  then its exception reaches the caller (a :class:`~polelocus.errors.ParameterError` as
  itself). A problem that expects some evaluations to fail should catch those itself.
- a **worker that dies** (killed, out of memory) costs no retry: the scheduler runs its
  tasks again elsewhere, up to ``distributed.scheduler.allowed-failures`` deaths per task
  (default 3), then the task fails with ``distributed.KilledWorker``.
- every task has its own key (``pure=False``), so a value given twice is computed twice
  and a failed task is never handed back for a new submission.

The workers unpickle the problem, so they must be able to import polelocus (and whatever
the problem's module imports), at the same version. numba's on-disk cache
(``polelocus.fe._kernel``, ``njit(cache=True)``) is shared by the workers of one machine, as
it is by the local process pool; it is not given a per-worker ``NUMBA_CACHE_DIR``: the
crash of parallel cache writes (numba #4807, #10128) concerns ``guvectorize`` functions,
while ``njit`` writes each cache file to a temporary name and renames it, and a private
cache per worker would make every new worker compile the kernel again.
"""

import functools
import math
import operator
import uuid

from polelocus.errors import ParameterError
from polelocus.runtime.executor import Executor, _WorkerParameterError

__all__ = ["DaskExecutor", "executor_for"]

DASK_MISSING = ("running on a Dask scheduler needs the 'distributed' package: "
                "pip install 'distributed'")


def _distributed():
    """The ``distributed`` module, or ImportError with the one-line installation hint."""
    try:
        import distributed
    except ImportError:
        raise ImportError(DASK_MISSING) from None
    return distributed


def _call(problem, value):
    """Run on a worker: ``problem(value)``, with a ParameterError in a form that pickles."""
    try:
        return problem(value)
    except ParameterError as err:           # its (field, message) __init__ does not unpickle
        raise _WorkerParameterError(err.field, err.detail) from None


def _result(future):
    try:
        return future.result()
    except _WorkerParameterError as err:
        raise ParameterError(err.field, err.detail) from None


def _integer(value):
    """``value`` as an int if it is an integer (not a bool), else None."""
    if isinstance(value, bool):
        return None
    try:
        return operator.index(value)
    except TypeError:
        return None


def _check_address(address):
    """The scheduler address, normalised (``tcp://host:port``); ParameterError if malformed."""
    from distributed.comm import get_address_host_port, normalize_address
    allowed = "allowed: a Dask scheduler address such as tcp://127.0.0.1:8786"
    if not isinstance(address, str) or not address.strip():
        raise ParameterError("execution.scheduler", f"{address!r}; {allowed}")
    try:
        normal = normalize_address(address.strip())
        host, port = get_address_host_port(normal)
    except (ValueError, TypeError) as err:
        raise ParameterError("execution.scheduler", f"{address!r} ({err}); {allowed}") \
            from None
    if not host or not 0 < port < 65536:
        raise ParameterError("execution.scheduler",
                             f"{address!r} (host {host!r}, port {port}); {allowed}")
    return normal


class DaskExecutor:
    """Evaluate ``problem(value)`` for many values on the workers of a Dask scheduler.

    Parameters
    ----------
    address : str
        The scheduler, e.g. ``tcp://10.0.0.5:8786`` (``host:port`` means TCP).
    timeout : float, optional
        Seconds to wait for the scheduler to answer (default 5).
    retries : int, optional
        Extra runs of an evaluation that raises, before its error reaches the caller
        (default 2). Worker deaths do not count (see the module notes).

    Raises
    ------
    ImportError
        The ``distributed`` package is not installed (the message says how to install it).
    ParameterError
        (field ``execution.scheduler``) The address is malformed, or no scheduler answered
        within ``timeout``; nothing has been submitted. (``execution.timeout``,
        ``execution.retries``) Those values are out of range.

    Notes
    -----
    Close it with :meth:`close`, or use it as a context manager. The problem must be
    picklable and importable on the workers.
    """

    def __init__(self, address, *, timeout=5.0, retries=2):
        distributed = _distributed()
        if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) \
                or not math.isfinite(timeout) or timeout <= 0:
            raise ParameterError("execution.timeout", f"{timeout!r}; allowed: seconds > 0")
        if _integer(retries) is None or retries < 0:
            raise ParameterError("execution.retries", f"{retries!r}; allowed: an integer "
                                                      ">= 0")
        self.address = _check_address(address)
        self.timeout, self.retries = float(timeout), _integer(retries)
        try:
            self.client = distributed.Client(self.address, timeout=self.timeout,
                                             set_as_default=False)
        except (OSError, TimeoutError) as err:
            raise ParameterError(
                "execution.scheduler",
                f"{address}: no Dask scheduler answered within {self.timeout:g} s; start "
                f"one ('dask scheduler', then 'dask worker {self.address}') or check the "
                f"address ({err})") from None

    # ---- life cycle ------------------------------------------------------------------

    def close(self):
        """Disconnect from the scheduler (the cluster itself keeps running)."""
        self.client.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        return f"DaskExecutor({self.address!r}, retries={self.retries})"

    # ---- work ------------------------------------------------------------------------

    def _submit(self, problem, values):
        """One future per value (own keys), and ``{key: index}``."""
        prefix = f"polelocus-{uuid.uuid4().hex}"
        keys = [f"{prefix}-{i}" for i in range(len(values))]
        futures = self.client.map(functools.partial(_call, problem), values, key=keys,
                                  pure=False, retries=self.retries)
        return futures, {k: i for i, k in enumerate(keys)}

    def map(self, problem, values, chunksize=None):
        """Yield ``problem(v)`` for each of ``values`` in order.

        Parameters
        ----------
        problem : callable
            Picklable; run on the workers.
        values : sequence
        chunksize : int, optional
            Ignored (one task per value); accepted for the interface of
            :meth:`Executor.map <polelocus.runtime.executor.Executor.map>`.

        Yields
        ------
        object
            The results, in the order of ``values``.

        Notes
        -----
        Every value is submitted at once; stopping early (or an error) cancels the tasks
        whose results were not taken.
        """
        values = list(values)
        futures, _ = self._submit(problem, values)
        try:
            for fut in futures:
                yield _result(fut)
        finally:
            self.client.cancel(futures)

    def as_completed(self, problem, values):
        """Yield ``(index, problem(values[index]))`` as the evaluations finish.

        Parameters
        ----------
        problem : callable
            Picklable; run on the workers. An exception it raises (after the retries)
            propagates and stops the loop.
        values : sequence

        Yields
        ------
        tuple (int, object)
            The index of the value in ``values`` and its result, in the order the
            workers finish.

        Notes
        -----
        Stopping early (closing the generator, ``break``, or an error) cancels every task
        not yet reported.
        """
        distributed = _distributed()
        values = list(values)
        futures, index = self._submit(problem, values)
        try:
            for fut in distributed.as_completed(futures, loop=self.client.loop):
                yield index[fut.key], _result(fut)
        finally:
            self.client.cancel(futures)


def executor_for(workers=None, scheduler=None):
    """The executor of a run: a local one, or one on a Dask scheduler.

    Parameters
    ----------
    workers : int, optional
        Local worker processes (1: serial in this process; default
        :func:`~polelocus.runtime.executor.default_workers`).
    scheduler : str, optional
        A Dask scheduler address; when given, the work runs there (``workers`` must then
        be None: the cluster has its own).

    Returns
    -------
    Executor or DaskExecutor
        With ``map(problem, values)`` and ``as_completed(problem, values)``. Close a
        :class:`DaskExecutor` when done.

    Raises
    ------
    ParameterError
        ``execution.workers`` not an integer >= 1, or given together with a scheduler;
        a scheduler that is malformed or does not answer (see :class:`DaskExecutor`).
    """
    if workers is not None and (_integer(workers) is None or workers < 1):
        raise ParameterError("execution.workers", f"{workers!r}; allowed: an integer >= 1")
    if scheduler is None:
        return Executor(None if workers is None else _integer(workers))
    if workers is not None:
        raise ParameterError("execution.workers",
                             f"{workers} with scheduler {scheduler}; allowed: one of the "
                             "two (a Dask cluster has its own workers)")
    return DaskExecutor(scheduler)
