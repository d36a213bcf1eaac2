"""A helper process for ``delaysusp reproduce``: spectra and half the figures beside the study.

The study and the report are single-threaded Python with numpy; on a machine
with a free core a second process takes work that does not depend on the
rest: the spectrograms of Figs. 5-7 (whose ``scipy.signal`` import alone
takes 0.5-1.1 s) while the root locus and the charts are computed, and half
of the figures while the other half are drawn
(:func:`~delaysusp.studies.paper.run_study` and
:func:`~delaysusp.report.writer.write_report` take it as ``executor``).

The helper is a fresh interpreter (``python -m delaysusp.report.worker``)
talking pickles over its stdin and stdout, not a fork, nor a
``multiprocessing`` child: a fork copies a parent's threads and locks
half-way (BLAS pools, a notebook's kernel threads), and a ``multiprocessing``
spawn re-imports the parent's main script, which runs an unguarded script a
second time. It starts at once and, while the parent computes, imports what
its tasks need and draws one small figure (font cache, mathtext parser), so
its first real figure is not its slowest. Results are the same with or
without it: the same functions run on the same inputs. If it dies, its
tasks fail with :class:`HelperDied` and the callers do the work themselves.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import struct
import subprocess
import sys
import threading
from collections import deque
from collections.abc import Iterator
from concurrent.futures import Executor, Future
from pathlib import Path

__all__ = ["HelperDied", "HelperProcess", "report_worker", "free_cores"]

_HEADER = struct.Struct("<Q")  # length of the pickle that follows [bytes]


class HelperDied(RuntimeError):
    """The helper process ended before it answered."""


def free_cores() -> float:
    """Cores of this process's affinity not busy by the 1-minute load average (>= 0)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):  # not on this platform
        load = 0.0
    return max(cores - load, 0.0)


def _send(stream, obj) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_HEADER.pack(len(data)))
    stream.write(data)
    stream.flush()


def _receive(stream):
    head = stream.read(_HEADER.size)
    if len(head) < _HEADER.size:
        raise EOFError
    (n,) = _HEADER.unpack(head)
    data = stream.read(n)
    if len(data) < n:
        raise EOFError
    return pickle.loads(data)


class HelperProcess(Executor):
    """An :class:`~concurrent.futures.Executor` of one helper interpreter; tasks run in order.

    ``submit(fn, *args)``: ``fn`` must be importable by name (a module-level
    function) and its arguments and result picklable.
    """

    def __init__(self) -> None:
        root = str(Path(__file__).resolve().parents[2])  # the directory holding delaysusp/
        path = os.environ.get("PYTHONPATH")
        env = {**os.environ, "PYTHONPATH": root + (os.pathsep + path if path else "")}
        env.setdefault("MPLBACKEND", "Agg")
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "delaysusp.report.worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=env,
        )
        self._pending: deque[Future] = deque()
        self._lock = threading.Lock()
        self._closed = False
        self._reader = threading.Thread(target=self._read, name="delaysusp-helper", daemon=True)
        self._reader.start()

    def _read(self) -> None:
        while True:
            try:
                ok, value = _receive(self._proc.stdout)
            except (EOFError, OSError, pickle.UnpicklingError):
                break
            with self._lock:
                fut = self._pending.popleft()
            if ok:
                fut.set_result(value)
            else:
                fut.set_exception(value)
        with self._lock:
            left, self._pending = list(self._pending), deque()
            self._closed = True
        for fut in left:
            fut.set_exception(HelperDied("the helper process ended before it answered"))

    def submit(self, fn, /, *args, **kwargs) -> Future:
        """Send ``fn(*args, **kwargs)`` to the helper; its result or error comes back in the future.

        A helper that has ended gives a future holding :class:`HelperDied`.
        """
        fut: Future = Future()
        with self._lock:
            if self._closed:
                fut.set_exception(HelperDied("the helper process has ended"))
                return fut
            self._pending.append(fut)
            try:
                _send(self._proc.stdin, (fn, args, kwargs))
            except OSError:  # it died: the reader fails what is pending
                pass
        return fut

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        with contextlib.suppress(OSError):
            self._proc.stdin.close()  # end of requests: the helper exits
        if wait:
            try:
                self._proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
            self._reader.join(timeout=5)


@contextlib.contextmanager
def report_worker(*, enabled: bool | None = None) -> Iterator[HelperProcess | None]:
    """A :class:`HelperProcess` for :func:`run_study` / :func:`write_report`, or ``None``.

    Parameters
    ----------
    enabled : bool, optional
        Force the helper on or off; by default it is used when a whole core is
        free (:func:`free_cores`): on a busy machine a second process only adds
        its start-up to the shared CPU time (measured with a 1-minute load of 3
        on 2 cores: 21.1 s with it against 17.8 s without).

    Yields
    ------
    HelperProcess or None
        Shut down on exit.
    """
    use = free_cores() >= 1.0 if enabled is None else enabled
    if not use:
        yield None
        return
    helper = HelperProcess()
    try:
        yield helper
    finally:
        helper.shutdown()


def _warm_up() -> None:
    """Import what the helper's tasks need, and draw once, before the first task arrives."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import scipy.signal  # noqa: F401  (the spectrograms)

    from . import figures  # noqa: F401  (and with it the study's result types)

    fig, ax = plt.subplots(figsize=(1, 1))
    ax.set_xscale("log")
    ax.set_xlim(1, 100)
    ax.set_title("τ Re s")
    fig.canvas.draw()
    plt.close(fig)


def _serve() -> int:
    """The helper's loop: answer each request on stdin with ``(ok, result or exception)``."""
    requests, answers = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # a stray print must not corrupt the answers
    _warm_up()
    while True:
        try:
            fn, args, kwargs = _receive(requests)
        except EOFError:
            return 0
        try:
            answer = (True, fn(*args, **kwargs))
        except Exception as exc:  # noqa: BLE001  (handed to the caller's Future)
            answer = (False, exc)
        _send(answers, answer)


if __name__ == "__main__":
    sys.exit(_serve())
