"""A revolution's tangent carried by several processes, each along its share of the columns.

Carrying m changes along a revolution costs about 2 m of Exudyn's residuals a step
(``multibody.tangent``), against one Jacobian for the march itself: for the rotor on the plate's
30 unknowns ten times an ordinary revolution. The columns are independent of each other (each
step's linearised equations are solved column by column with the same factorisation), so copies
of the process forked at the revolution's start, each marching the same revolution and carrying
its own columns, give each column as one process would. Not bit for bit: the factorisation's solve
and the dampers' products group the columns, and the last bits follow the grouping (the rotor's
loads 1e-10 apart, measured). This process carries the first share; each copy runs ``finish`` on
its share at the revolution's end and sends the (picklable) result back through a pipe, then exits.

A copy prints nothing (its output goes to the null device), ignores Ctrl-C (this process handles
it and ends the copies) and never returns into the caller: whatever it raises is sent back as a
failure. Forking needs ``os.fork`` (not on Windows: one process there) and a process without
running threads: Exudyn must be on one thread (``FlightSettings.threads``).
"""
from __future__ import annotations

import os
import pickle
import signal
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from rotor_exudyn.multibody.tangent import StateChanges


@dataclass(frozen=True)
class TangentShare:
    """How a tangent is shared: ``processes`` in all (this one and forked copies); ``finish(end)``
    runs in each copy on its share at the revolution's end and returns what this process needs."""

    processes: int
    finish: Callable[[StateChanges], Any]


class TangentCopyFailure(RuntimeError):
    """A forked copy could not carry its share of the tangent."""


def can_share() -> bool:
    """Whether this platform forks (``os.fork``)."""
    return hasattr(os, "fork")


def column_shares(columns: int, processes: int) -> list[np.ndarray]:
    """The column indices of each process, contiguous and in order, this process first."""
    return [share for share in np.array_split(np.arange(columns), min(processes, columns)) if share.size]


def select_columns(changes: StateChanges, columns: np.ndarray) -> StateChanges:
    return StateChanges(changes.q[:, columns], changes.v[:, columns], changes.a[:, columns], changes.a_alg[:, columns])


def carry_shared(changes: StateChanges, share: TangentShare, march: Callable[[StateChanges], StateChanges | None]
                 ) -> tuple[StateChanges | None, list[Any]]:
    """(this process's share at the revolution's end, or None if its march failed; each copy's
    ``finish`` result, in column order). ``march(part)`` runs the revolution carrying ``part``
    and returns it at the end, or None when the solver fails."""
    shares = column_shares(changes.q.shape[1], share.processes)
    copies: list[_Copy] = []
    try:
        for columns in shares[1:]:
            copies.append(_Copy.fork(select_columns(changes, columns), share.finish, march))
        own = march(select_columns(changes, shares[0]))
        if own is None:
            return None, []
        return own, [copy.result() for copy in copies]
    finally:
        for copy in copies:
            copy.end()


class _Copy:
    """A forked copy of this process carrying a share of the tangent, and the pipe it answers on."""

    def __init__(self, pid: int, read_end: int):
        self.pid, self._pipe, self._reaped = pid, os.fdopen(read_end, "rb"), False

    @classmethod
    def fork(cls, part: StateChanges, finish, march) -> _Copy:
        read_end, write_end = os.pipe()
        pid = os.fork()
        if pid == 0:
            os.close(read_end)
            _run_copy(part, finish, march, write_end)   # never returns
        os.close(write_end)
        return cls(pid, read_end)

    def result(self) -> Any:
        """The copy's ``finish`` result, once it has sent it and exited."""
        data = self._pipe.read()
        os.waitpid(self.pid, 0)
        self._reaped = True
        if not data:
            raise TangentCopyFailure(f"the tangent's forked copy (process {self.pid}) ended without a result")
        ok, value = pickle.loads(data)
        if not ok:
            raise TangentCopyFailure(f"the tangent's forked copy (process {self.pid}) failed: {value}")
        return value

    def end(self) -> None:
        """Close the pipe; a copy not reaped yet (this process failed first) is killed and reaped."""
        self._pipe.close()
        if not self._reaped:
            try:
                os.kill(self.pid, signal.SIGKILL)
                os.waitpid(self.pid, 0)
            except (ProcessLookupError, ChildProcessError):
                pass
            self._reaped = True


def _run_copy(part: StateChanges, finish, march, write_end: int) -> None:
    """In the copy: march the revolution with ``part``, send ``finish``'s result or the failure, exit."""
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        quiet = os.open(os.devnull, os.O_WRONLY)
        os.dup2(quiet, 1)
        os.dup2(quiet, 2)
        end = march(part)
        payload = (True, finish(end)) if end is not None else (False, "its march failed")
    except BaseException as error:                   # noqa: BLE001 - every failure goes back to this process
        payload = (False, f"{type(error).__name__}: {error}")
    try:
        with os.fdopen(write_end, "wb") as pipe:
            pickle.dump(payload, pipe)
    finally:
        os._exit(0)
