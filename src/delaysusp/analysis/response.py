"""Exact frequency response of a linear system with delayed terms.

``H(i w) = (C + sum_k C_k e^{-i w tau_k}) (i w I - A - sum_k B_k e^{-i w tau_k})^{-1} E + D``,
no Padé approximation. For the quarter car (:func:`delaysusp.model.quarter_car.quarter_car_dde`)
the outputs are body acceleration [(m/s^2)/m], suspension travel [m/m] and
dynamic tire load [N/m] per metre of road displacement.

An unstable system has no steady state: the response is still defined (it is
the Fourier transform of the impulse response only when stable), and the
result carries ``stable`` and the analysis that decided it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.dde import LinearDDE
from ..model.quarter_car import QuarterCar, quarter_car_dde
from .quasipoly import quasi_polynomial_from_dde
from .stability import analyze_delay_stability

__all__ = [
    "FrequencyResponse",
    "frequency_response",
    "quarter_car_frequency_response",
    "iso8608_weighted_rms",
    "road_weighted_rms",
    "is_stable",
]


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Complex frequency response from the input to every output.

    Attributes
    ----------
    frequencies_hz : numpy.ndarray
        Frequencies [Hz].
    tau : float
        Delay [s] (the largest, for a system with several).
    responses : dict of str to numpy.ndarray
        Complex gain per output name (quarter car: body_acceleration
        [(m/s^2)/m], suspension_travel [m/m], tire_load [N/m]).
    stable : bool
        Every characteristic root has Re s < 0 at this delay; if False the
        response is not a steady state.
    """

    frequencies_hz: np.ndarray
    tau: float
    responses: dict[str, np.ndarray]
    stable: bool
    #: Every named delay [s], for a system with several (empty: the one delay ``tau``).
    delays: dict[str, float] = field(default_factory=dict)

    def __repr__(self) -> str:
        f = self.frequencies_hz
        span = f"{f.size} frequencies {f.min():g}..{f.max():g} Hz" if f.size else "no frequency"
        verdict = "stable" if self.stable else "unstable: not a steady state"
        return (
            f"FrequencyResponse(tau={self.tau:g} s, {span}, "
            f"outputs {', '.join(self.responses)}; {verdict})"
        )

    def plot(self, ax=None, *, outputs=None, **kwargs):
        """Gain of each output vs frequency, log-log; returns the matplotlib Figure.

        :func:`delaysusp.plotting.timefreq.plot_frequency_response` (imported here:
        the analysis layer loads matplotlib only when a figure is wanted).

        Parameters
        ----------
        ax : Axes or sequence of Axes, optional
            One per output; default a new figure.
        outputs : sequence of str, optional
            Output names to draw; default all of :attr:`responses`.
        **kwargs
            Options of the plotting function (``crossings_hz``).
        """
        from ..plotting.timefreq import plot_frequency_response

        names = tuple(self.responses) if outputs is None else tuple(outputs)
        return plot_frequency_response([self], outputs=names, axes=ax, **kwargs)[0]

    def gain(self, name: str) -> np.ndarray:
        """``|H|`` of one output."""
        return np.abs(self.responses[name])

    def phase_deg(self, name: str) -> np.ndarray:
        """Unwrapped phase of one output [deg]."""
        return np.degrees(np.unwrap(np.angle(self.responses[name])))

    def to_dict(self) -> dict:
        out = {
            "frequencies_hz": self.frequencies_hz.tolist(),
            "tau": self.tau,
            "stable": self.stable,
        }
        if self.delays:
            out["delays"] = dict(self.delays)
        for name, h in self.responses.items():
            out[name] = np.abs(h).tolist()
            out[name + "_phase_deg"] = self.phase_deg(name).tolist()
        if not self.stable:
            out["warning"] = "unstable at this delay: the frequency response is not a steady state"
        return out


def frequency_response(
    dde: LinearDDE,
    tau,
    frequencies_hz,
    *,
    input_index: int = 0,
    input_delays=None,
    stable: bool | None = None,
) -> FrequencyResponse:
    """Exact ``H(i w)`` of ``dde`` at delay ``tau`` [s] for ``frequencies_hz`` [Hz].

    Parameters
    ----------
    dde : LinearDDE
        System with outputs (``C``, ``C_delayed`` or each term's ``C_k``, ``D``).
    tau : float, sequence or mapping
        Delay [s], >= 0; for a system with several, one number (all equal), one
        per :attr:`~delaysusp.model.dde.LinearDDE.delay_names` or a name mapping.
    frequencies_hz : array_like
        Frequencies [Hz], >= 0.
    input_index : int
        Which input column of ``E`` drives the system.
    input_delays : sequence of float, optional
        Instead: every input driven by the one road, column ``j`` lagging by
        ``input_delays[j]`` [s] (a rear wheel on the front wheel's road):
        ``w_j = e^{-i w lag_j} q``, exact.
    stable : bool, optional
        Whether ``dde`` is stable at ``tau``, when the caller knows it already
        (an exact analysis it made); default: :func:`is_stable` decides.

    Raises
    ------
    ValueError
        Bad ``tau`` or frequencies, or a frequency so high that the response
        overflows (it is never returned as NaN).
    """
    if np.ndim(tau) == 0 and not isinstance(tau, dict) and not (np.isfinite(tau) and tau >= 0):
        raise ValueError(f"tau must be a finite number >= 0 [s], got {tau!r}")
    delays = dde.delays_vector(tau)
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("frequencies must be finite and >= 0 [Hz]")
    s = 2j * np.pi * f
    # Batched solve: (s I - A - sum_k B_k z_k) X = E w for every frequency at once.
    if input_delays is None:
        drive = np.zeros((len(f), dde.E.shape[1]), dtype=np.complex128)
        drive[:, input_index] = 1.0
    else:
        drive = np.exp(-s[:, None] * _checked_lags(dde, input_delays)[None, :])
    y = _responses(dde, delays, f, drive[..., None])[..., 0]
    names = dde.output_names or tuple(f"y{i}" for i in range(y.shape[1]))
    named = (
        {} if dde.is_single_delay else dict(zip(dde.delay_names, map(float, delays), strict=True))
    )
    stable = is_stable(dde, delays) if stable is None else bool(stable)
    return FrequencyResponse(
        f, float(delays.max()), {k: y[:, i] for i, k in enumerate(names)}, stable, named
    )


def _checked_lags(dde: LinearDDE, input_delays) -> np.ndarray:
    lags = np.asarray(input_delays, dtype=float).reshape(-1)
    if lags.size != dde.E.shape[1] or not (np.all(np.isfinite(lags)) and np.all(lags >= 0)):
        raise ValueError(
            f"input_delays must be {dde.E.shape[1]} finite numbers >= 0 [s], got {input_delays!r}"
        )
    return lags


def _responses(dde: LinearDDE, delays: np.ndarray, f: np.ndarray, drive: np.ndarray) -> np.ndarray:
    """Outputs ``y`` (nf, p, r) for the input combinations ``drive`` (nf, m, r) at ``f`` [Hz].

    ``(s I - A - sum_k B_k e^{-s tau_k}) x = E w``,
    ``y = (C + sum_k C_k e^{-s tau_k}) x + D w`` per frequency, batched.

    Raises
    ------
    ValueError
        A response that is not finite (overflow at a high frequency).
    """
    s = 2j * np.pi * f
    system = s[:, None, None] * np.eye(dde.order) - dde.A[None]
    delayed_out = []
    with np.errstate(over="ignore", invalid="ignore"):
        for name, delay in zip(dde.delay_names, delays, strict=True):
            z = np.exp(-s * delay)
            system = system - dde.delay_matrix(name)[None] * z[:, None, None]
            delayed_out.append((z, dde.delay_output_matrix(name)))
        x = np.linalg.solve(system, dde.E @ drive)  # (nf, n, r)
        y = dde.C @ x + dde.D @ drive
        for z, Ck in delayed_out:
            y = y + z[:, None, None] * (Ck @ x)
    if not np.all(np.isfinite(y)):
        bad = f[~np.all(np.isfinite(y), axis=(1, 2))]
        raise ValueError(
            f"the response at {bad[0]:g} Hz and delays {delays.tolist()} s is not finite "
            "(overflow); use lower frequencies or delays"
        )
    return y


def is_stable(dde: LinearDDE, delays) -> bool:
    """Every characteristic root of ``dde`` at ``delays`` [s] has ``Re s < 0``.

    Exact for one delay (the crossing analysis: closed form for a rank-one
    delayed matrix, the Kronecker method otherwise); for several delays the
    spectral method, checked for convergence.
    """
    delays = dde.delays_vector(delays)
    if dde.is_single_delay:
        tau = float(delays[0])
        if dde.delayed_rank() <= 1:
            qp = quasi_polynomial_from_dde(dde)
            return analyze_delay_stability(qp, max(tau, 1e-12)).is_stable_at(tau)
        from .dde_stability import analyze_dde_stability

        return analyze_dde_stability(dde, max(tau, 1e-12)).is_stable_at(tau)
    from .roots import count_unstable_roots

    return count_unstable_roots(dde, delays) == 0


def quarter_car_frequency_response(
    car: QuarterCar, tau: float, frequencies_hz
) -> FrequencyResponse:
    """:func:`frequency_response` of the quarter car, road displacement to its three outputs."""
    return frequency_response(quarter_car_dde(car), tau, frequencies_hz)


def iso8608_weighted_rms(car: QuarterCar, tau: float, road, *, points: int = 20_000) -> float:
    """ISO 2631-1 W_k-weighted RMS body acceleration [m/s^2] of the quarter car on an ISO 8608 road.

    :func:`road_weighted_rms` of :func:`~delaysusp.model.quarter_car.quarter_car_dde`.
    """
    return road_weighted_rms(quarter_car_dde(car), tau, road, points=points)


def road_weighted_rms(
    dde: LinearDDE,
    tau,
    road,
    *,
    output: str = "body_acceleration",
    input_delays=None,
    input_y=None,
    points: int = 20_000,
) -> float:
    """ISO 2631-1 W_k-weighted RMS of an acceleration output [m/s^2] on a stationary ISO 8608 road.

    One track (every contact on the same profile, ``input_delays`` the lag of
    each, fully coherent)::

        a_w^2 = int |W_k(f) H(f)|^2 G_q(f) df,   H = sum_j H_j e^{-i w lag_j}

    with the exact delayed response ``H_j`` (road input ``j`` to the output)
    and the road's time-domain PSD ``G_q(f) = G_d(f / v) / v`` [m^2/Hz] at speed
    ``v``. A road whose wheel paths differ (a
    :class:`~delaysusp.model.roads.TwoTrackRoad`; ``input_y``, each contact's
    lateral position [m]) drives the contacts with the cross-spectral matrix
    ``S_q,jk(f) = G_q(f) coh_jk(f / v) e^{-i w (lag_j - lag_k)}`` (``coh_jk`` = 1
    for two contacts on one wheel path, the road's left/right coherence
    otherwise)::

        a_w^2 = int W_k(f)^2 H(f) S_q(f) H(f)^* df     (H the row of H_j)

    which for ``coh = 1`` is the one-track integral. Integrated on a dense
    log grid 0.05-200 Hz (``points`` nodes), which resolves the sharp resonance
    next to a critical delay. Meaningful only where the system is stable.

    Parameters
    ----------
    dde : LinearDDE
    tau : float, sequence or mapping
        Delay(s) [s] (:func:`frequency_response`).
    road : ISO8608Road or TwoTrackRoad
        Road class and speed (its ``psd(n)`` and ``speed_m_s`` [m/s] are used).
    output : str
        The acceleration output weighted.
    input_delays : sequence of float, optional
        Lag [s] of each input column (:func:`frequency_response`); None: input
        0 (one track), no lag (``input_y``).
    input_y : sequence of float, optional
        Lateral position [m] (left positive) of each input column's contact;
        needed for a road whose wheel paths differ.
    points : int
        Frequency nodes.
    """
    from ..signals.comfort import weighted_rms_from_psd

    f = np.geomspace(0.05, 200.0, int(points))
    v = road.speed_m_s
    psd = road.psd(f / v) / v
    if input_y is None:
        if getattr(road, "multi_track", False):
            raise ValueError(
                "the road differs between left and right: give input_y, the lateral "
                "position of each input's contact"
            )
        fr = frequency_response(dde, tau, f, input_delays=input_delays)
        if output not in fr.responses:
            raise ValueError(f"no output {output!r}; the system has {', '.join(fr.responses)}")
        return weighted_rms_from_psd(f, fr.responses[output], psd)
    m = dde.E.shape[1]
    ys = np.asarray(input_y, dtype=float).reshape(-1)
    if ys.size != m or not np.all(np.isfinite(ys)):
        raise ValueError(f"input_y must be {m} finite numbers [m] (one per input), got {input_y!r}")
    names = dde.output_names or tuple(f"y{i}" for i in range(dde.C.shape[0]))
    if output not in names:
        raise ValueError(f"no output {output!r}; the system has {', '.join(names)}")
    lags = np.zeros(m) if input_delays is None else _checked_lags(dde, input_delays)
    delays = dde.delays_vector(tau)
    # Row of H_j e^{-i w lag_j}: every input alone (drive = identity), lagged.
    h = _responses(dde, delays, f, np.broadcast_to(np.eye(m), (f.size, m, m)))
    g = h[:, names.index(output), :] * np.exp(-2j * np.pi * f[:, None] * lags[None, :])
    n = f / v
    power = np.zeros(f.size)
    for j in range(m):
        for k in range(m):
            coh = road.track_coherence(n, float(ys[j]), float(ys[k]))
            power += coh * np.real(g[:, j] * np.conj(g[:, k]))
    # H S_q H^* >= 0 (S_q is a cross-spectral matrix); clip round-off below zero
    return weighted_rms_from_psd(f, np.sqrt(np.clip(power, 0.0, None)), psd)
