"""Fixed-step RK4 integrator for delay systems, with a compiled and a reference path.

Solves ``x'(t) = A x(t) + sum_k B_k x(t - tau_k) + E w(t) + sum_j b_force_j F_j(x(t), x(t - tau_j))``
for ``0 <= t <= T`` with a constant past ``x(t) = phi`` for ``t <= 0`` (zero by
default), and the outputs ``y = C x + sum_k C_k x(t - tau_k) + D w + sum_j d_force_j F_j``
(up to 8 force laws ``F_j``, each on its own delay ``tau_j``: a delay of the system or
one only the law reads).
The linear case is a :class:`~delaysusp.model.quarter_car.LinearDDE` (``F = 0``); a
:class:`ForceLaw` adds a nonlinear, clipped delayed force through the same
kernel (the semi-active control laws: skyhook, groundhook, damping bounds
``[c_min, c_max]`` and passivity, see :mod:`delaysusp.simulation._kernel` for the law
codes and their parameter arrays). With a linear unclipped law and ``B = 0``
the result equals the ``LinearDDE`` with ``B = b_force g_d^T``.

Method
------
* Classical 4th-order Runge-Kutta on a node grid: the uniform grid
  ``k h`` (``h = T / ceil(T / dt)``) plus the breakpoints of the input
  (discontinuities of ``w`` or its derivatives) and their delay-propagated
  copies ``b + k tau`` (``k = 1 .. PROPAGATION_LEVELS``, from ``b = 0`` too,
  where the constant past meets the solution); each propagation smooths the
  jump by one derivative, so after a few levels they no longer affect a
  4th-order method. A step therefore never straddles a discontinuity. With
  several delays the copies are ``b + sum_k j_k tau_k`` for every
  ``1 <= sum_k j_k <= PROPAGATION_LEVELS`` (each delay a path of propagation).
* Several delays: delays of equal value are one term (their matrices summed),
  zero delays join ``A`` and ``C``; the remaining ``K`` distinct positive
  delays each take their delayed value from the same interpolant. Every
  delay equal is exactly the single-delay system with ``B = sum_k B_k``.
* Delayed values ``x(s - tau)`` from the continuous extension: the cubic
  Hermite interpolant of the stored nodes and their derivatives (left and
  right limits kept separately, so jumps of ``w`` do not leak), error
  ``O(h^4)``, matching RK4.
* ``tau`` not a multiple of ``h`` needs nothing special (the interpolant
  is evaluated anywhere). ``tau < h`` (for any of the delays): the delayed
  argument falls inside the current step; the step is iterated with the interpolant of the step
  itself (predictor: Euler, 3 corrections). ``tau = 0``: ``x(t - 0) = x(t)``
  exactly.
* Indices on the fly: ``int y^2 dt`` by Simpson per step (midpoint from the
  interpolant, 4th order) and ``max |y|``, so batches need no series.
* Divergence: the integration stops at the first node where a state is
  non-finite or exceeds ``state_bound`` in magnitude (SI units); nothing
  overflows and no warning is raised.

The compiled kernels (numba, ``cache=True``, ``nogil=True``: one run,
straight-line code generated per operator pattern by
:mod:`delaysusp.simulation._codegen` and loaded by
:mod:`delaysusp.simulation._kernel_single`; many runs at once,
:mod:`delaysusp.simulation._kernel` through :func:`integrate_batch`) and the
uncompiled path (:mod:`delaysusp.simulation._pypath`, the same generated
source run in Python floats, for short runs without numba's import and compile
time) read one operator (:mod:`delaysusp.simulation._operator`) and one
force-law function (:mod:`delaysusp.simulation._laws`); the block path
(:mod:`delaysusp.simulation._blockpath`) evaluates linear runs a block of steps at a
time; :mod:`delaysusp.simulation._reference` (plain
numpy, one step at a time, delayed values by ``searchsorted``) implements
the same scheme independently; tests compare them all.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..model.dde import LinearDDE
from ..model.force_law import ForceLaw
from . import _operator
from .grid import (  # noqa: F401 - re-exported: the grid and step logic moved to grid.py
    MAX_STEP_PHASE,
    MAX_STEPS,
    MAX_SUBSET_DELAYS,
    PHASE_TOLERANCE,
    PROPAGATION_LEVELS,
    RK4_STABILITY_LIMIT,
    Forcing,
    _delay_offsets,
    _sample_forcing,
    check_step,
    default_step,
    fastest_mode,
    largest_modulus,
    law_stiffness,
    node_grid,
    prepare_grid,
    ring_rows,
    step_for_mode,
)

__all__ = [
    "Trajectory",
    "integrate_dde",
    "node_grid",
    "default_step",
    "DEFAULT_STATE_BOUND",
    "PROPAGATION_LEVELS",
    "PHASE_TOLERANCE",
    "RK4_STABILITY_LIMIT",
    "fastest_mode",
    "check_step",
    "step_for_mode",
    "largest_modulus",
    "ring_rows",
    "prepare_grid",
    "resolve_delays",
    "resolve_law_delays",
    "law_blocks",
    "law_stiffness",
    "Delays",
]

#: Largest ``|state|`` [SI] before a run counts as diverged (far from overflow, beyond any car).
DEFAULT_STATE_BOUND = 1.0e3
#: Largest allowed ``state_bound``: squares of outputs stay far from overflow.
MAX_STATE_BOUND = 1.0e100
#: Largest memory one run may allocate [bytes] (states, derivatives, outputs, input samples).
MAX_RUN_BYTES = 1_500_000_000

#: Delays [s]: one number (every delay equal), a sequence in ``dde.delay_names`` order,
#: or a mapping from delay name to value.
Delays = float | Sequence[float] | Mapping[str, float]
Method = Literal["auto", "compiled", "blocks", "python", "reference"]
#: Uncompiled work [s] a process does before :func:`_choose_path` switches to the kernel:
#: about what importing numba and loading the cached kernel costs (measured 0.3 s).
PYTHON_BUDGET = 0.3
_python_spent = [0.0]  # estimated seconds run on the uncompiled path in this process
#: Uncompiled work [s] allowed while a system's kernel is not in numba's cache: about what
#: compiling the generated one-run kernel of :mod:`delaysusp.simulation._codegen` costs a
#: process (measured 3-6 s on the shared 2-core machine, numba 0.68).
COMPILE_BUDGET = 3.0


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Raw integrator output on the node grid.

    Attributes
    ----------
    t : ndarray, shape (N+1,)
        Node times [s] (uniform grid plus breakpoints).
    uniform : ndarray of int
        Indices of the uniform grid ``k h`` in ``t``.
    x : ndarray, shape (N+1, n)
        States at the nodes; rows after a divergence are not valid.
    y : ndarray, shape (N+1, p) or None
        Outputs at the nodes (right limits; the last node the left limit).
    integral_y2 : ndarray, shape (p,)
        ``int_0^T_end y^2 dt``.
    peak : ndarray, shape (p,)
        ``max |y|`` over ``[0, T_end]``.
    steps : int
        Steps completed; ``T_end = t[steps]``.
    diverged : bool
    diverged_at : float or None
        Time of the first node beyond the bound [s].
    h : float
        Uniform step [s].
    """

    t: np.ndarray
    uniform: np.ndarray
    x: np.ndarray
    y: np.ndarray | None
    integral_y2: np.ndarray
    peak: np.ndarray
    steps: int
    diverged: bool
    diverged_at: float | None
    h: float

    @property
    def t_end(self) -> float:
        """End of the valid solution [s]."""
        return float(self.t[self.steps])

    @property
    def rms(self) -> np.ndarray:
        """``sqrt(int y^2 dt / T_end)`` per output."""
        te = self.t_end
        return np.sqrt(self.integral_y2 / te) if te > 0 else np.zeros_like(self.integral_y2)


def resolve_delays(dde: LinearDDE, tau: Delays) -> np.ndarray:
    """The delays [s] of ``dde`` in the order of ``dde.delay_names``, checked.

    Parameters
    ----------
    dde : LinearDDE
    tau : float, sequence of float or mapping of str to float
        One number (every delay equal; for a single-delay system its delay),
        one value per delay name in ``dde.delay_names`` order, or a mapping
        name -> value naming every delay.

    Raises
    ------
    ValueError
        A value is negative or not finite, the count is wrong, or a name is unknown or missing.
    """
    if isinstance(tau, Mapping):
        return dde.delays_vector(dict(tau))
    if np.ndim(tau) == 0:
        try:
            value = float(tau)
        except (TypeError, ValueError):
            raise ValueError(f"tau must be a number of seconds, got {tau!r}") from None
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"tau must be finite and >= 0, got {tau!r}")
    try:
        return dde.delays_vector(tau)
    except TypeError:
        raise ValueError(f"tau must be numbers of seconds, got {tau!r}") from None


def resolve_law_delays(
    dde: LinearDDE, tau: Delays, force_laws: Sequence[ForceLaw] = ()
) -> tuple[np.ndarray, np.ndarray]:
    """The delays of ``dde`` (:func:`resolve_delays`) and the delay [s] each force law reads.

    A law's ``delay`` names a delay of ``dde``, or a delay given only for the
    laws in ``tau`` as a mapping (``{"tau": 0.02, "tau_law": 0.03}``).

    Raises
    ------
    ValueError
        As :func:`resolve_delays`, or a law's delay name is neither.
    """
    names = dde.delay_names
    if isinstance(tau, Mapping):
        own = {k: v for k, v in tau.items() if k in names or k not in {f.delay for f in force_laws}}
        delays = resolve_delays(dde, own)
    else:
        delays = resolve_delays(dde, tau)
    out = []
    for j, law in enumerate(force_laws):
        if law.delay in names:
            out.append(float(delays[names.index(law.delay)]))
            continue
        if not isinstance(tau, Mapping) or law.delay not in tau:
            raise ValueError(
                f"force law {j} ({law.kind.name.lower()}) reads delay {law.delay!r}, which is "
                f"not a delay of the system ({', '.join(names)}); name one of those, or give "
                f"its value in the delays as a mapping {{{law.delay!r}: seconds}}"
            )
        try:
            value = float(tau[law.delay])
        except (TypeError, ValueError):
            raise ValueError(f"delay {law.delay!r} must be a number of seconds") from None
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"delay {law.delay!r} must be finite and >= 0 [s], got {value!r}")
        out.append(value)
    return delays, np.array(out, dtype=float)


def _choose_path(N: int, op: _operator.Operator, taus=(), blocks: bool = False) -> Method:
    """The cheapest path for this run, given what this process has run and what is cached.

    The uncompiled paths (``"blocks"`` where ``blocks`` says the block path
    takes the run, else ``"python"``) run until this process has spent about
    :data:`PYTHON_BUDGET` on them, what importing numba and loading a cached
    kernel costs; then, if numba's cache holds this system's kernel
    (:func:`delaysusp.simulation._codegen.is_cached`), the compiled one. A single
    short run never imports numba; a sweep switches after its first runs.

    While the cache holds no kernel for the pattern (first run after
    installation, a new system, a fresh ``NUMBA_CACHE_DIR``), passing the
    budget (:data:`COMPILE_BUDGET` of block-path work: measured, a background compile
    during the 7 s of a cold ``reproduce`` cost it 2.3 s) starts the compile in a
    background process
    (:mod:`delaysusp.simulation._background`) and the runs stay uncompiled until
    it is cached. Runs without the block path compile in the foreground when
    one alone, or all so far with no background compile under way (switched
    off, or it failed), would cost ``"python"`` more than :data:`COMPILE_BUDGET`
    (what compiling costs). No run waits for a compile that an uncompiled path
    would beat.
    """
    from . import _codegen

    cached = _codegen.is_cached(op)
    if cached and "numba" in sys.modules:
        return "compiled"
    if blocks:
        from ._blockpath import cost as block_cost

        cost, method = block_cost(op, N), "blocks"
    else:
        from ._pypath import COST_PER_TERM

        nnz = sum(int(np.count_nonzero(M)) for M in (op.state, op.output, op.law_rows))
        cost, method = N * nnz * COST_PER_TERM, "python"
    total = _python_spent[0] + cost
    if cached:
        if total > PYTHON_BUDGET:
            return "compiled"
    elif not blocks and cost > COMPILE_BUDGET:
        return "compiled"
    elif total > (COMPILE_BUDGET if blocks else PYTHON_BUDGET):
        # the block path is within ~10x of the kernel: a compile (15-100 s of a core,
        # competing with the runs) pays only after seconds of such work
        from ._background import compile_in_background, compiling

        compile_in_background(op, taus)
        if not blocks and total > COMPILE_BUDGET and not compiling(op):
            return "compiled"  # no compile under way (switched off, or it failed): here
    _python_spent[0] += cost
    return method


def _delay_blocks(dde: LinearDDE, delays: np.ndarray, law_delays=()):
    """Distinct delays and their stacked ``[B_1 ... B_K]``, ``[C_1 ... C_K]``; ``A``, ``C``.

    Every delay (and every force law's delay ``law_delays``) equal: the
    single-delay system ``(tau, B, C_delayed)`` itself, so that path is
    unchanged. Otherwise delays of equal value are summed, zero delays
    (``x(t - 0) = x(t)``) move into ``A`` and ``C``, and a delay that only a
    force law reads gets zero blocks.
    """
    law_delays = np.asarray(law_delays, dtype=float).reshape(-1)
    if np.all(delays == delays[0]) and np.all(law_delays == delays[0]):
        return delays[:1], dde.B, dde.C_delayed, dde.A, dde.C
    A, C = dde.A.copy(), dde.C.copy()
    every = np.concatenate([delays, law_delays])
    values = np.unique(every[every > 0])
    Bs = [np.zeros_like(A) for _ in values]
    Cs = [np.zeros_like(C) for _ in values]
    for name, d in zip(dde.delay_names, delays, strict=True):
        Bk, Ck = dde.delay_matrix(name), dde.delay_output_matrix(name)
        if d == 0:
            A, C = A + Bk, C + Ck
        else:
            g = int(np.searchsorted(values, d))
            Bs[g], Cs[g] = Bs[g] + Bk, Cs[g] + Ck
    if not values.size:  # pragma: no cover - all zero is "all equal" above
        values = np.zeros(1)
    return values, np.hstack(Bs), np.hstack(Cs), A, C


def law_blocks(taus: np.ndarray, law_delays) -> list[int]:
    """The delayed block of :func:`_delay_blocks`' ``taus`` each law reads; ``-1``: the current state."""
    out = []
    for d in np.asarray(law_delays, dtype=float).reshape(-1):
        if taus.size == 1 and taus[0] == d:
            out.append(0)
        elif d == 0:
            out.append(-1)
        else:
            out.append(int(np.searchsorted(taus, d)))
    return out


def integrate_dde(
    dde: LinearDDE,
    tau: Delays,
    forcing: Forcing | None,
    duration: float,
    dt: float,
    *,
    breakpoints: Sequence[float] = (),
    history: Sequence[float] | np.ndarray | None = None,
    force_law: ForceLaw | None = None,
    force_laws: Sequence[ForceLaw] = (),
    state_bound: float = DEFAULT_STATE_BOUND,
    store: bool = True,
    method: Method = "auto",
    grid=None,
) -> Trajectory:
    """Integrate a delay system on ``[0, duration]``.

    Parameters
    ----------
    dde : LinearDDE
        ``A``, the delayed terms ``B_k``, ``E`` and the outputs ``C``, ``C_k``, ``D``.
    tau : float, sequence of float or mapping of str to float
        Delays [s], >= 0 (:func:`resolve_delays`): one number for every delay
        (the single delay of a single-delay system), one per name in
        ``dde.delay_names`` order, or ``{name: value}``.
    forcing : callable or None
        ``w(t)``: array of times -> array ``(len(t),)`` or ``(len(t), m)``; None is zero input.
    duration : float
        End time ``T`` [s], > 0.
    dt : float
        Step [s], > 0 (rounded down so that it divides ``duration``).
    breakpoints : sequence of float
        Times where ``w`` or its low derivatives jump [s].
    history : array_like, shape (n,), optional
        Constant past ``x(t) = phi`` for ``t <= 0`` (also ``x(0)``); zero by default.
    force_law : ForceLaw, optional
        Nonlinear delayed force added to the linear right-hand side (the first
        of ``force_laws``).
    force_laws : sequence of ForceLaw
        Nonlinear delayed forces (at most 8), each on its own delay
        (``ForceLaw.delay``: a delay of ``dde`` or a name in ``tau`` given as a
        mapping): ``x' += sum_j b_force_j F_j``, ``y += sum_j d_force_j F_j``.
    state_bound : float
        Divergence threshold on ``|x_k|`` [SI], at most ``MAX_STATE_BOUND``.
    store : bool
        Keep outputs at every node (``Trajectory.y``); indices are always computed.
    method : {"auto", "compiled", "blocks", "python", "reference"}
        The one-run numba kernel; the uncompiled linear path
        (:mod:`delaysusp.simulation._blockpath`, a block of steps per numpy
        call: runs without force laws whose delays are all positive and at
        least a step long; other runs go to ``"python"``); the uncompiled path
        (:mod:`delaysusp.simulation._pypath`, plain Python floats, no numba
        import); the plain-numpy reference path; or ``"auto"``: uncompiled
        (``"blocks"`` where it applies, else ``"python"``) for short runs until
        the process has spent about the kernel's load time on them
        (:func:`_choose_path`), compiled after.
    grid : tuple, optional
        A precomputed :func:`prepare_grid` result (batch reuse), for the same delays.

    Returns
    -------
    Trajectory
    """
    laws = _operator.as_laws(force_law) + _operator.as_laws(force_laws)
    if len(laws) > _operator.MAX_FORCE_LAWS:
        raise ValueError(f"at most {_operator.MAX_FORCE_LAWS} force laws, got {len(laws)}")
    delays, law_delays = resolve_law_delays(dde, tau, laws)
    taus, B, Cd, A, C = _delay_blocks(dde, delays, law_delays)
    blocks = law_blocks(taus, law_delays)
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be finite and > 0, got {duration!r}")
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be finite and > 0, got {dt!r}")
    if not (0 < state_bound <= MAX_STATE_BOUND):
        raise ValueError(f"state_bound must be in (0, {MAX_STATE_BOUND:g}], got {state_bound!r}")
    n, m, p = dde.order, dde.E.shape[1], dde.C.shape[0]
    op = _operator.build(A, B, dde.E, C, Cd, dde.D, laws, blocks)  # checks the law vectors
    if grid is None:
        grid = prepare_grid(forcing, m, duration, dt, taus, breakpoints)
    t, uniform, h, ws, wm, we = grid
    phi = np.zeros(n) if history is None else np.array(history, dtype=float).ravel()
    if phi.shape != (n,) or not np.all(np.isfinite(phi)):
        raise ValueError(f"history must be {n} finite numbers")
    N = t.size - 1
    # estimate before allocating: X, Fs, Fe (n each) and the block path's copy of X (n),
    # Y (p, when stored), w samples (3 m), the node grid and step indices
    need = 8 * (N + 1) * (4 * n + (p if store else 0) + 3 * m + 9)
    if need > MAX_RUN_BYTES:
        raise ValueError(
            f"this run needs about {need / 1e9:.2g} GB ({N} steps of a {n}-state system); "
            f"at most {MAX_RUN_BYTES / 1e9:.2g} GB: pass a larger dt or a shorter duration"
        )
    if method == "auto":
        from ._blockpath import applies

        method = _choose_path(N, op, taus, applies(op, taus, float(np.max(np.diff(t)))))
    out = None
    if method == "blocks":
        from ._blockpath import integrate_blocks

        out = integrate_blocks(op, taus, grid, phi, float(state_bound), bool(store))
        method = "python" if out is None else method
    if out is not None:
        X, Y, sumsq, peak, steps, diverged = out
    elif method == "python":
        from ._pypath import integrate_python

        X, Y, sumsq, peak, steps, diverged = integrate_python(
            op, taus, grid, phi, float(state_bound), bool(store)
        )
    elif method == "compiled":
        from ._kernel_single import integrate_compiled

        X, Y, sumsq, peak, steps, diverged = integrate_compiled(
            op, taus, grid, phi, float(state_bound), bool(store)
        )
    elif method == "reference":
        X = np.zeros((N + 1, n))
        Fs = np.zeros((N, n))
        Fe = np.zeros((N, n))
        Y = np.zeros((N + 1, p) if store else (1, p))
        sumsq = np.zeros(p)
        peak = np.zeros(p)
        from ._reference import _integrate_reference, _RefSystem

        ref = _RefSystem(A, B, dde.E, C, Cd, dde.D, [
            (f.code, f.params, f.b_force, np.zeros(p) if f.d_force is None else f.d_force, b)
            for f, b in zip(laws, blocks, strict=True)
        ])  # fmt: skip
        steps, diverged = _integrate_reference(
            ref, np.ascontiguousarray(taus), t, ws, wm, we, phi, float(state_bound),
            X, Fs, Fe, Y, bool(store), sumsq, peak,
        )  # fmt: skip
    else:
        raise ValueError(
            f"method must be 'auto', 'compiled', 'python' or 'reference', got {method!r}"
        )
    steps = int(steps)
    return Trajectory(
        t=t,
        uniform=uniform,
        x=X,
        y=Y if store else None,
        integral_y2=sumsq,
        peak=peak,
        steps=steps,
        diverged=bool(diverged),
        diverged_at=float(t[steps + 1]) if diverged else None,
        h=h,
    )


@dataclass(frozen=True, eq=False)
class BatchTrajectory:
    """Raw output of :func:`integrate_batch`: ``R`` runs on one node grid, run index last.

    Attributes
    ----------
    x : ndarray, shape (N+1, n, R)
        States at the nodes (rows after a run's divergence are not valid).
    y : ndarray, shape (N+1, p, R) or (1, p, R)
        Outputs at the nodes when stored.
    integral_y2, peak : ndarray, shape (p, R)
    steps : ndarray of int, shape (R,)
    diverged : ndarray of bool, shape (R,)
    """

    x: np.ndarray
    y: np.ndarray
    integral_y2: np.ndarray
    peak: np.ndarray
    steps: np.ndarray
    diverged: np.ndarray


def integrate_batch(
    ops: Sequence[_operator.Operator],
    taus: np.ndarray,
    grid,
    history: np.ndarray,
    state_bound: float = DEFAULT_STATE_BOUND,
    *,
    store: bool = False,
    states: bool = True,
    stacked: tuple[tuple, int] | None = None,
) -> BatchTrajectory:
    """Integrate ``R`` systems of one shape on one node grid and input with the compiled kernel.

    Parameters
    ----------
    ops : sequence of Operator
        One per run (:func:`delaysusp.simulation._operator.build`), equal
        shapes and force law code.
    taus : ndarray
        The distinct delays of :func:`_delay_blocks` [s], shared by the runs.
    grid : tuple
        :func:`prepare_grid` result for these delays.
    history : ndarray, shape (n, R)
        Constant past per run.
    state_bound : float
    store : bool
        Keep the outputs at every node (memory ``8 (N+1) p R`` bytes).
    stacked : (tuple, int), optional
        In place of ``ops``: the operators already stacked
        (:func:`delaysusp.simulation._operator.stack_linear`) and their number of outputs.
    states : bool
        Keep the states at every node in ``x``; ``False``: only a ring of the
        last :func:`ring_rows` nodes, what the delayed lookups reach (``x`` is
        then that ring, not a history).

    Returns
    -------
    BatchTrajectory
    """
    from ._kernel import rk4_batch

    t, _, _, ws, wm, we = grid
    if stacked is None:
        stacked, p = _operator.stack(list(ops)), ops[0].p
    else:
        stacked, p = stacked
    R = stacked[2].shape[1]
    n = int(np.asarray(history).shape[0])
    N = t.size - 1
    M = ring_rows(t, taus) if not states else None
    X = np.empty((N + 1 if M is None else M, n, R))
    Fs = np.empty((N if M is None else M, n, R))
    Fe = np.empty_like(Fs)
    Y = np.zeros((N + 1, p, R) if store else (1, p, R))
    sumsq = np.zeros((p, R))
    peak = np.zeros((p, R))
    steps = np.zeros(R, dtype=np.int64)
    diverged = np.zeros(R, dtype=np.bool_)
    rk4_batch(
        *stacked, np.ascontiguousarray(taus, dtype=float), t,
        ws, wm, we, np.ascontiguousarray(history, dtype=float), float(state_bound),
        X, Fs, Fe, Y, bool(store), sumsq, peak, steps, diverged,
    )  # fmt: skip
    return BatchTrajectory(X, Y, sumsq, peak, steps, diverged)
