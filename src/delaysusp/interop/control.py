"""python-control objects from delaysusp results: time responses and exact delayed frequency responses.

python-control (``control``) has no native time delay: its users approximate
``e^{-s tau}`` by a Padé rational function (its issues #238 and #628).
delaysusp evaluates the delayed transfer function exactly on a frequency grid
(:func:`delaysusp.analysis.response.frequency_response`), so the
:class:`control.FrequencyResponseData` returned here is the exact response at
those frequencies, with no approximation; python-control's Bode, Nyquist and
margin functions then work on it as on any measured response.

* :func:`to_control`: a simulation (:class:`~delaysusp.simulation.simulate.SimulationResult`,
  :class:`~delaysusp.simulation.system.SystemResult`) as
  :class:`control.TimeResponseData` (outputs and states named, input the road),
  or a :class:`~delaysusp.analysis.response.FrequencyResponse` as
  :class:`control.FrequencyResponseData`;
* :func:`delayed_frd`: the exact response of a quarter car or any
  :class:`~delaysusp.model.dde.LinearDDE` on a grid in rad/s (python-control's unit);
* :func:`delay_loop_frd`: the loop ``L(s) = Q(s) e^{-s tau} / P(s)`` of the
  characteristic quasi-polynomial ``P + Q e^{-s tau}`` (eq. 5 and 16-17 of the
  paper), whose phase margin over the gain crossover frequency is the delay
  margin, the distance to the critical delay of the crossing analysis.

python-control is an optional extra (``pip install 'delaysusp[control]'``),
imported when one of these functions is called.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, overload

import numpy as np
from numpy.polynomial import polynomial as npoly

from ._extras import require
from ._results import Kind, convert

if TYPE_CHECKING:
    import control

    from ..analysis.quasipoly import QuasiPolynomial
    from ..analysis.response import FrequencyResponse
    from ..model.dde import LinearDDE
    from ..model.quarter_car import QuarterCar
    from ..simulation.simulate import SimulationResult
    from ..simulation.system import SystemResult

__all__ = ["to_control", "delayed_frd", "delay_loop_frd", "ROAD_INPUT"]

#: Input label of a response driven by the road (the quarter car's ``E`` column).
ROAD_INPUT = "road_displacement"


def _control(what: str) -> Any:
    return require("control", "control", what)


@overload
def to_control(
    result: FrequencyResponse, *, input_name: str = ..., name: str | None = ...
) -> control.FrequencyResponseData: ...
@overload
def to_control(
    result: SimulationResult | SystemResult, *, input_name: str = ..., name: str | None = ...
) -> control.TimeResponseData: ...
def to_control(
    result: FrequencyResponse | SimulationResult | SystemResult,
    *,
    input_name: str = ROAD_INPUT,
    name: str | None = None,
) -> control.TimeResponseData | control.FrequencyResponseData:
    """A delaysusp result as the python-control object of the same data.

    Parameters
    ----------
    result : SimulationResult, SystemResult or FrequencyResponse
        A simulation with its series (``output_series=True``), or an exact
        frequency response.
    input_name : str
        Label of the input (the road displacement ``q`` [m]).
    name : str, optional
        python-control's system name (no ``.``); default ``delaysusp`` (the
        delays are in the title).

    Returns
    -------
    control.TimeResponseData
        For a simulation: ``time`` [s], ``outputs`` (the quarter car's
        body_acceleration [m/s^2], suspension_travel [m], tire_load [N]; a
        system's own outputs), ``states`` and ``inputs`` (the road [m]), each
        labelled; ``success`` is False for a run that diverged (``message``
        says when).
    control.FrequencyResponseData
        For a frequency response: one input (the road), one output per
        response, ``omega = 2 pi f`` [rad/s] increasing, the exact complex
        gains (no Padé approximation).

    Raises
    ------
    ImportError
        python-control is not installed (the message names the extra).
    TypeError
        Another kind of object.
    ValueError
        A simulation without series, or a frequency response with repeated frequencies.
    """
    converters: dict[Kind, Any] = {
        "simulation": lambda r: _time_response(r, input_name, name),
        "frequency": lambda r: _frd_of(r, input_name, name),
    }
    return convert(result, converters, "to_control")


def _time_response(
    result: SimulationResult | SystemResult, input_name: str, name: str | None
) -> control.TimeResponseData:
    from ..simulation.simulate import SimulationResult

    control = _control("to_control")
    if result.t.size == 0:
        raise ValueError("the simulation kept no series: simulate with output_series=True")
    params: dict[str, float]
    if isinstance(result, SimulationResult):
        from ..model.outputs import OUTPUT_NAMES, STATE_NAMES

        outputs = {k: result.signals[k] for k in OUTPUT_NAMES}
        states = {k: result.signals[k] for k in STATE_NAMES}
        road = result.signals["road_displacement"]
        params = {"tau": result.tau}
    else:
        outputs, states, road = result.signals, result.states, result.road_displacement
        params = dict(result.delays)
    delays = ", ".join(f"{k}={v:g} s" for k, v in params.items())
    diverged = result.diverged_at
    return control.TimeResponseData(
        result.t,
        np.array(list(outputs.values())),
        states=np.array(list(states.values())) if states else None,
        inputs=np.asarray(road)[None, :],
        issiso=False,
        output_labels=list(outputs),
        state_labels=list(states) or None,
        input_labels=[input_name],
        title=f"delaysusp simulation, {delays}",
        sysname=name or "delaysusp",
        params=params,
        success=diverged is None,
        message=None if diverged is None else f"diverged at {diverged:g} s",
    )


def _increasing(omega: np.ndarray) -> np.ndarray:
    """Sort order of ``omega``; repeated frequencies refused (python-control needs them increasing)."""
    order = np.argsort(omega, kind="stable")
    if np.any(np.diff(omega[order]) <= 0):
        raise ValueError("the frequencies must be distinct (python-control needs them increasing)")
    return order


def _frd_of(
    fr: FrequencyResponse, input_name: str, name: str | None
) -> control.FrequencyResponseData:
    control = _control("to_control")
    omega = 2.0 * np.pi * np.asarray(fr.frequencies_hz, dtype=float)
    order = _increasing(omega)
    data = np.array([h[order] for h in fr.responses.values()])[:, None, :]
    delays = fr.delays or {"tau": fr.tau}
    text = ", ".join(f"{k}={v:g} s" for k, v in delays.items())
    return control.frd(
        data,
        omega[order],
        outputs=list(fr.responses),
        inputs=[input_name],
        name=name or "delaysusp",
        title=f"delaysusp exact delayed frequency response, {text}",
    )


def _omega(omega: Sequence[float] | np.ndarray) -> np.ndarray:
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)) or np.any(w < 0):
        raise ValueError("omega must be finite frequencies >= 0 [rad/s]")
    return w


def delayed_frd(
    system: QuarterCar | LinearDDE,
    tau: float | Sequence[float] | dict[str, float],
    omega: Sequence[float] | np.ndarray,
    *,
    input_index: int = 0,
    input_delays: Sequence[float] | None = None,
    name: str | None = None,
) -> control.FrequencyResponseData:
    """Exact delayed frequency response of a system as :class:`control.FrequencyResponseData`.

    ``H(i w) = (C + sum_k C_k e^{-i w tau_k}) (i w I - A - sum_k B_k e^{-i w tau_k})^{-1} E + D``
    (:func:`delaysusp.analysis.response.frequency_response`) on ``omega``, no Padé approximation.

    Parameters
    ----------
    system : QuarterCar or LinearDDE
        The quarter car (eq. 1 of the paper, road displacement to its three
        outputs) or any linear delay system with outputs.
    tau : float, sequence or mapping
        Delay(s) [s], as for ``frequency_response``.
    omega : array_like
        Frequencies [rad/s], >= 0, distinct (python-control's unit; sorted here).
    input_index : int
        Input column of ``E`` that drives the system.
    input_delays : sequence of float, optional
        Every input driven by the one road, column ``j`` lagging by ``input_delays[j]`` [s].
    name : str, optional
        python-control's system name.

    Returns
    -------
    control.FrequencyResponseData
        Outputs labelled by the system's output names, one input.
    """
    from ..analysis.response import frequency_response
    from ..model.quarter_car import QuarterCar, quarter_car_dde

    _control("delayed_frd")
    w = _omega(omega)
    dde = quarter_car_dde(system) if isinstance(system, QuarterCar) else system
    fr = frequency_response(
        dde, tau, w / (2.0 * np.pi), input_index=input_index, input_delays=input_delays
    )
    if input_delays is None and dde.input_names:
        input_name = dde.input_names[input_index]
    else:
        input_name = ROAD_INPUT
    return _frd_of(fr, input_name, name)


def delay_loop_frd(
    system: QuasiPolynomial | QuarterCar | LinearDDE,
    tau: float,
    omega: Sequence[float] | np.ndarray,
    *,
    name: str | None = None,
) -> control.FrequencyResponseData:
    """The delayed loop ``L(i w) = Q(i w) e^{-i w tau} / P(i w)`` as :class:`control.FrequencyResponseData`.

    The characteristic equation ``P(s) + Q(s) e^{-s tau} = 0`` (eq. 5; eq.
    16-17 for the quarter car) is ``1 + L(s) = 0``: python-control's
    negative-feedback convention, so its :func:`control.stability_margins`
    reads the loop directly. A gain crossover ``|L(i w)| = 1`` is a root of
    ``F = |P|^2 - |Q|^2`` (eq. 21) and the phase margin ``PM`` [rad] over its
    frequency ``w_c`` is the delay still to add before that pair crosses,
    ``(PM mod 2 pi) / w_c`` (eq. 24 with ``k = 0``, less ``tau``), no Padé
    approximation. The delay margin is the smallest of these over all
    crossovers (``stability_margins(loop, returnall=True)``): python-control's
    single ``pm`` is the smallest *phase* margin, which need not be it (the
    paper's car at ``c_r`` = 1300 N*s/m has two crossovers, 9.34 and 95.4 rad/s,
    with the same phase margin and delay margins 0.262 and 0.0257 s).

    Parameters
    ----------
    system : QuasiPolynomial, QuarterCar or LinearDDE
        The quasi-polynomial, or the system it is built from (a single-delay
        system whose delayed matrix has rank one,
        :func:`~delaysusp.analysis.quasipoly.quasi_polynomial_from_dde`).
    tau : float
        Delay [s], >= 0, already in the loop.
    omega : array_like
        Frequencies [rad/s], >= 0, distinct; ``P(i w)`` must not vanish on them.
    name : str, optional
        python-control's system name.
    """
    from ..analysis.quasipoly import (
        QuasiPolynomial,
        quarter_car_quasi_polynomial,
        quasi_polynomial_from_dde,
    )
    from ..model.quarter_car import QuarterCar

    control = _control("delay_loop_frd")
    if not (np.isfinite(tau) and tau >= 0):
        raise ValueError(f"tau must be a finite number >= 0 [s], got {tau!r}")
    if isinstance(system, QuasiPolynomial):
        qp = system
    elif isinstance(system, QuarterCar):
        qp = quarter_car_quasi_polynomial(system)
    else:
        qp = quasi_polynomial_from_dde(system)
    w = _omega(omega)
    w = w[_increasing(w)]
    s = 1j * w
    p = npoly.polyval(s, qp.p)
    if np.any(p == 0):
        raise ValueError("P(i omega) vanishes on the grid: the loop Q/P is not defined there")
    loop = npoly.polyval(s, qp.q) * np.exp(-s * float(tau)) / p
    return control.frd(
        loop,
        w,
        name=name or "delaysusp_loop",
        title=f"delaysusp delayed loop Q e^(-s tau) / P, tau={float(tau):g} s",
    )
