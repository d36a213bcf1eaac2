"""ISO 2631-1 frequency weightings W_k, W_d, W_e, weighted RMS and vibration total values.

Each weighting is the product of four analogue filters, ISO 2631-1:1997
Annex A, eq. (A.1)-(A.4), with the parameters of Table A.2 (the same in
ISO 8041:2005, Table 3.1 as reproduced in [1]_)::

    band limiting (high pass)  H_h = s^2 / (s^2 + w1 s / Q1 + w1^2)
    band limiting (low pass)   H_l = w2^2 / (s^2 + w2 s / Q2 + w2^2)
    a-v transition             H_t = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)
    upward step                H_s = (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2)
                                     * (w5 / w6)^2

with ``w_i = 2 pi f_i`` and ``Q1 = Q2 = 1/sqrt(2)``; ``f5 = f6 = inf`` (W_d,
W_e) means no upward step (``H_s = 1``). The weightings (:data:`WEIGHTINGS`):

- ``W_k``: vertical (z) at the seat surface, f1 = 0.4, f2 = 100, f3 = f4 = 12.5 Hz,
  Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91;
- ``W_d``: horizontal (x, y), f3 = f4 = 2 Hz, Q4 = 0.63, no step;
- ``W_e``: rotational (r_x, r_y, r_z) at the seat surface, f3 = f4 = 1 Hz,
  Q4 = 0.63, no step.

The weighted RMS ``a_w`` is the RMS of the filtered signal (ISO 2631-1
eq. 1), in the unit of the input ([m/s^2], or [rad/s^2] for rotation). The
point vibration total value combines the axes of one point with the
multiplying factors of clause 8.2.2 (:data:`SEAT_COMFORT_FACTORS`),
``a_v = sqrt(sum_j k_j^2 a_wj^2)`` (clause 8.2.3, eq. 9); the overall
vibration total value is the root sum of squares of the point values
(:func:`overall_vibration_total_value`).

:mod:`scipy.signal` is imported only by :func:`weighted_rms`, the reference
filter: it costs about 0.5 s of imports, more than a whole ``simulate`` run.
:func:`weighted_rms_fast`, used by every simulation, filters mode by mode in
numpy (:func:`weighting_modes`, :mod:`delaysusp.signals.modal_filter`), exact
for the same piecewise-linear input. :func:`weighting_discrete` gives the
first-order-hold state space of ``scipy.signal.tf2ss`` and
``scipy.signal.cont2discrete(method="foh")`` (``tests/test_startup.py``
compares them).

References
----------
.. [1] Larson Davis, *HVM200 Reference Manual*, Table 3.1 "Parameters and
   transfer functions of the frequency weightings (source: ISO 8041)".
.. [2] A. N. Rimell and N. J. Mansfield, "Design of digital filters for
   frequency weightings required for risk assessments of workers exposed to
   vibration", *Industrial Health* 45 (2007) 512-519, doi:10.2486/indhealth.45.512.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .modal_filter import modal_filter

__all__ = [
    "Weighting",
    "Axis",
    "WK_PARAMETERS",
    "WEIGHTINGS",
    "SEAT_COMFORT_FACTORS",
    "SEAT_WEIGHTINGS",
    "weighting_transfer_function",
    "frequency_weighting",
    "weighting_state_space",
    "weighting_discrete",
    "weighting_modes",
    "wk_weighting",
    "wk_transfer_function",
    "wk_state_space",
    "wk_discrete",
    "weighted_rms",
    "weighted_rms_fast",
    "weighted_rms_from_psd",
    "point_vibration_total_value",
    "overall_vibration_total_value",
    "SeatComfort",
    "seat_comfort",
    "seat_axis",
    "POINT_OUTPUTS",
    "MAX_DT",
]

#: The ISO 2631-1 weightings implemented here.
Weighting = Literal["W_k", "W_d", "W_e"]
#: Axes of a point (ISO 2631-1 Figure 1): translations x, y, z; rotations r_x (roll),
#: r_y (pitch), r_z (yaw).
Axis = Literal["x", "y", "z", "r_x", "r_y", "r_z"]

#: ISO 2631-1:1997 Table A.2 parameters of W_k [Hz] and quality factors.
WK_PARAMETERS = {
    "f1": 0.4,
    "f2": 100.0,
    "Q1": 1.0 / math.sqrt(2.0),
    "f3": 12.5,
    "f4": 12.5,
    "Q4": 0.63,
    "f5": 2.37,
    "Q5": 0.91,
    "f6": 3.35,
    "Q6": 0.91,
}

#: ISO 2631-1:1997 Table A.2 (ISO 8041:2005 Table 3.1, [1]) parameters [Hz] of each
#: weighting; ``f5 = f6 = inf``: no upward step.
WEIGHTINGS: dict[str, dict[str, float]] = {
    "W_k": WK_PARAMETERS,
    "W_d": {
        "f1": 0.4,
        "f2": 100.0,
        "Q1": 1.0 / math.sqrt(2.0),
        "f3": 2.0,
        "f4": 2.0,
        "Q4": 0.63,
        "f5": math.inf,
        "Q5": 1.0,
        "f6": math.inf,
        "Q6": 1.0,
    },
    "W_e": {
        "f1": 0.4,
        "f2": 100.0,
        "Q1": 1.0 / math.sqrt(2.0),
        "f3": 1.0,
        "f4": 1.0,
        "Q4": 0.63,
        "f5": math.inf,
        "Q5": 1.0,
        "f6": math.inf,
        "Q6": 1.0,
    },
}

#: Multiplying factors k_j for comfort at the seat surface, ISO 2631-1:1997 clause
#: 8.2.2: translations [-], rotations [m/rad] (so that ``k a_w`` is in [m/s^2]).
SEAT_COMFORT_FACTORS: dict[str, float] = {
    "x": 1.0,
    "y": 1.0,
    "z": 1.0,
    "r_x": 0.63,
    "r_y": 0.40,
    "r_z": 0.20,
}

#: The weighting of each axis at the seat surface for comfort (ISO 2631-1 Table 1).
SEAT_WEIGHTINGS: dict[str, Weighting] = {
    "x": "W_d",
    "y": "W_d",
    "z": "W_k",
    "r_x": "W_e",
    "r_y": "W_e",
    "r_z": "W_e",
}


def _parameters(weighting: str) -> dict[str, float]:
    try:
        return WEIGHTINGS[weighting]
    except KeyError:
        raise ValueError(
            f"weighting must be one of {sorted(WEIGHTINGS)}, got {weighting!r}"
        ) from None


@functools.lru_cache(maxsize=8)
def _sections(weighting: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """The four factors ``(num, den)`` of the weighting (descending powers of s [rad/s])."""
    p = _parameters(weighting)
    w1, w2, w3, w4, w5, w6 = (2 * math.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6"))
    q1, q4, q5, q6 = p["Q1"], p["Q4"], p["Q5"], p["Q6"]
    num_h, den_h = [1.0, 0.0, 0.0], [1.0, w1 / q1, w1**2]  # ISO 2631-1 eq. (A.1)
    num_l, den_l = [w2**2], [1.0, w2 / q1, w2**2]  # eq. (A.2)
    num_t, den_t = [1.0 / w3, 1.0], [1.0 / w4**2, 1.0 / (q4 * w4), 1.0]  # eq. (A.3)
    if math.isinf(w5):  # no upward step: H_s = 1 (W_d, W_e)
        num_s, den_s = [1.0], [1.0]
    else:  # eq. (A.4), unit gain at high frequency as Table 3 (|W_k(6.3 Hz)| = 1.054)
        gain_s = (w5 / w6) ** 2
        num_s = list(gain_s * np.array([1.0 / w5**2, 1.0 / (q5 * w5), 1.0]))
        den_s = [1.0 / w6**2, 1.0 / (q6 * w6), 1.0]
    pairs = ((num_h, den_h), (num_l, den_l), (num_t, den_t), (num_s, den_s))
    return [(np.array(n, dtype=float), np.array(d, dtype=float)) for n, d in pairs]


@functools.lru_cache(maxsize=8)
def _transfer_function(weighting: str) -> tuple[np.ndarray, np.ndarray]:
    num, den = np.array([1.0]), np.array([1.0])
    for num_j, den_j in _sections(weighting):
        num, den = np.polymul(num, num_j), np.polymul(den, den_j)
    num.flags.writeable = den.flags.writeable = False  # cached: shared by every caller
    return num, den


@functools.lru_cache(maxsize=8)
def weighting_modes(weighting: Weighting = "W_k") -> tuple[np.ndarray, np.ndarray]:
    """Poles [rad/s] and residues [rad/s] of W(s), factor by factor (partial fractions).

    ``W(s) = sum_i r_i / (s - p_i)``: every weighting is strictly proper with
    simple poles, two per second-order factor. Each pole comes from its own
    quadratic and each residue ``r_k = N(p_k) / (lead * prod_{i != k} (p_k - p_i))``
    from the factors, which keeps them accurate to rounding where the roots
    of the expanded 8th-order polynomial would not be.
    """
    sections = _sections(weighting)
    poles = np.concatenate([np.roots(den) for _, den in sections if den.size > 1])
    lead = math.prod(float(den[0]) for _, den in sections)
    numerator = np.ones(poles.size, dtype=complex)
    for num, _ in sections:
        numerator *= np.polyval(num, poles)
    gaps = poles[:, None] - poles[None, :]
    np.fill_diagonal(gaps, 1.0)
    residues = numerator / (lead * np.prod(gaps, axis=1))
    poles.flags.writeable = residues.flags.writeable = False
    return poles, residues


def weighting_transfer_function(weighting: Weighting = "W_k") -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of W(s) (descending powers of s, s in [rad/s]).

    Parameters
    ----------
    weighting : {"W_k", "W_d", "W_e"}
        The ISO 2631-1 weighting (module docstring, :data:`WEIGHTINGS`).

    Returns
    -------
    num, den : ndarray
        Polynomial coefficients [-]; W_k is 8th order, W_d and W_e 6th.
    """
    num, den = _transfer_function(weighting)
    return num.copy(), den.copy()


def frequency_weighting(frequencies_hz, weighting: Weighting = "W_k") -> np.ndarray:
    """Complex gain of ``weighting`` at ``frequencies_hz`` [Hz] (ISO 2631-1 Annex A).

    ``|W_k|`` is 1.054 near 6.3 Hz; ``|W_d|`` peaks at 1.011 near 1 Hz; ``|W_e|``
    at 0.94 near 0.7 Hz and falls as ``1 Hz / f`` above a few hertz.
    """
    num, den = _transfer_function(weighting)
    s = 2j * np.pi * np.asarray(frequencies_hz, dtype=float)
    return np.polyval(num, s) / np.polyval(den, s)


def wk_transfer_function() -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of W_k(s): :func:`weighting_transfer_function` ``("W_k")``."""
    return weighting_transfer_function("W_k")


def wk_weighting(frequencies_hz) -> np.ndarray:
    """Complex W_k gain at ``frequencies_hz`` [Hz]: :func:`frequency_weighting` ``(f, "W_k")``."""
    return frequency_weighting(frequencies_hz, "W_k")


#: Largest time step [s] accepted: the Nyquist frequency ``0.5 / dt`` must reach 1 Hz,
#: inside the band of every weighting (0.4 Hz high pass; W_k peaks at 4-8 Hz). A larger ``dt`` is
#: almost surely a sampling rate [Hz] passed in its place.
MAX_DT = 0.5


def _check_dt(dt: float) -> float:
    """``dt`` [s] as a float, refused when it cannot be a time step for W_k."""
    try:
        if isinstance(dt, (bool, str, bytes)):
            raise TypeError
        dt = float(dt)
    except (TypeError, ValueError):
        raise ValueError(f"dt must be a number, the time step [s]; got {dt!r}") from None
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be > 0 [s], got {dt!r}")
    if dt >= 1.0:
        raise ValueError(
            f"dt is the time step [s]; got {dt:g}, did you pass a sampling rate in Hz? "
            f"use dt = 1/{dt:g}"
        )
    if dt > MAX_DT:
        raise ValueError(
            f"dt = {dt:g} s is too coarse for the ISO 2631-1 weightings: the Nyquist frequency "
            f"0.5/dt = {0.5 / dt:.3g} Hz lies below 1 Hz (dt <= {MAX_DT:g} s needed)"
        )
    return dt


def _check_record(acceleration, dt: float) -> np.ndarray:
    a = np.asarray(acceleration, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise ValueError("acceleration must be a 1-D record of at least 2 samples")
    _check_dt(dt)
    if not np.all(np.isfinite(a)):
        raise ValueError("acceleration record contains non-finite values")
    return a


def weighted_rms(acceleration, dt: float, *, weighting: Weighting = "W_k") -> float:
    """Weighted RMS ``a_w`` of an acceleration record sampled every ``dt`` [s].

    The analogue filter is applied exactly for a piecewise-linear input
    (:func:`scipy.signal.lsim`), starting from rest.

    Parameters
    ----------
    acceleration : array_like
        Acceleration samples, 1-D, at least 2: [m/s^2] (translation) or
        [rad/s^2] (rotation, with ``W_e``); ``a_w`` is in the same unit.
    dt : float
        Time step between samples [s], ``0 < dt <= MAX_DT`` (0.5 s): the time step,
        not the sampling rate (``dt = 1 / fs``).
    weighting : {"W_k", "W_d", "W_e"}
        The ISO 2631-1 weighting; ``W_k`` (vertical) by default.

    Raises
    ------
    ValueError
        A bad record, or a ``dt`` that cannot be a time step (``dt >= 1`` is
        taken for a sampling rate in Hz and the message says so).
    """
    from scipy import signal as sps  # the reference filter only (see the module docstring)

    a = _check_record(acceleration, dt)
    num, den = _transfer_function(weighting)
    t = np.arange(a.size) * dt
    _, y, _ = sps.lsim((num, den), a, t)
    return float(np.sqrt(np.mean(y**2)))


@functools.lru_cache(maxsize=64)
def weighting_discrete(
    dt: float, weighting: Weighting = "W_k"
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """``weighting`` discretised for a piecewise-linear input sampled every ``dt`` [s].

    First-order-hold discretisation (exact for a piecewise-linear input, the
    same assumption as :func:`weighted_rms`) as a state space
    ``(Ad, Bd, Cd, Dd)``; kept in state-space form because the transfer
    function of the 8th-order filter at fine steps loses digits in its zeros.
    """
    from scipy.linalg import expm

    dt = _check_dt(dt)
    a, b, c, d = weighting_state_space(weighting)
    n = a.shape[0]
    # Franklin, Powell & Workman, Digital Control of Dynamic Systems, 3rd ed. (first-order hold):
    # exp([[A dt, B dt, 0], [0, 0, I], [0, 0, 0]]) holds Phi, Gamma1 and Gamma2 (the
    # block matrix scipy.signal.cont2discrete(method="foh") exponentiates).
    em = np.zeros((n + 2, n + 2))
    em[:n, :n] = a * dt
    em[:n, n] = b * dt
    em[n, n + 1] = 1.0
    ms = expm(em)
    phi, gamma1, gamma2 = ms[:n, :n], ms[:n, n], ms[:n, n + 1]
    bd = gamma1 - gamma2 + phi @ gamma2
    return (
        np.ascontiguousarray(phi),
        np.ascontiguousarray(bd),
        np.ascontiguousarray(c),
        float(d + c @ gamma2),
    )


def wk_discrete(dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """W_k discretised every ``dt`` [s]: :func:`weighting_discrete` ``(dt, "W_k")``."""
    return weighting_discrete(dt, "W_k")


def weighting_state_space(
    weighting: Weighting = "W_k",
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """W(s) in controller canonical form ``(A, B, C, D)``, as ``scipy.signal.tf2ss``.

    ``A`` [1/s] has the negated normalized denominator in its first row and
    ones below the diagonal, ``B`` is the first unit vector [-] (1-D here),
    ``C`` the normalized numerator [-] and ``D = 0`` (every weighting here is
    strictly proper).
    """
    num, den = _transfer_function(weighting)
    num, den = num / den[0], den / den[0]
    k = den.size
    num = np.concatenate([np.zeros(k - num.size), num])
    a = np.vstack([-den[1:], np.eye(k - 2, k - 1)])
    b = np.eye(k - 1, 1)[:, 0]
    c = num[1:] - num[0] * den[1:]
    return a, b, c, float(num[0])


def wk_state_space() -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """W_k(s) as a state space: :func:`weighting_state_space` ``("W_k")``."""
    return weighting_state_space("W_k")


def weighted_rms_fast(acceleration, dt: float, *, weighting: Weighting = "W_k") -> float:
    """:func:`weighted_rms` without :mod:`scipy.signal`: the same result, far faster.

    The weighting is applied mode by mode (:func:`weighting_modes`,
    :func:`delaysusp.signals.modal_filter.modal_filter`), exactly for a
    piecewise-linear input as :func:`weighted_rms`, in numpy only; for single
    runs, sweeps and optimisation loops. Arguments, unit of ``a_w`` and errors
    as :func:`weighted_rms`: ``dt`` is the time step [s].
    """
    a = _check_record(acceleration, dt)
    poles, residues = weighting_modes(weighting)
    y = modal_filter(poles, residues, a, float(dt))
    return float(np.sqrt(np.mean(y**2)))


def weighted_rms_from_psd(
    frequencies_hz, response, input_psd, *, weighting: Weighting = "W_k"
) -> float:
    """``a_w = sqrt(int |W H|^2 G_q df)`` for a stationary random input.

    Parameters
    ----------
    frequencies_hz : array_like
        Frequency grid [Hz] (trapezoidal integration).
    response : array_like
        Complex or absolute gain from the input to body acceleration [(m/s^2)/m].
    input_psd : array_like
        One-sided PSD of the input in the time-frequency domain [m^2/Hz].
    weighting : {"W_k", "W_d", "W_e"}
        The ISO 2631-1 weighting; ``W_k`` by default.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    gain = frequency_weighting(f, weighting)
    integrand = np.abs(gain * np.asarray(response)) ** 2 * np.asarray(input_psd)
    return float(np.sqrt(np.trapezoid(integrand, f)))


def point_vibration_total_value(
    weighted: Mapping[str, float], factors: Mapping[str, float] = SEAT_COMFORT_FACTORS
) -> float:
    """Point vibration total value ``a_v = sqrt(sum_j k_j^2 a_wj^2)`` [m/s^2].

    ISO 2631-1:1997 clause 8.2.3 (eq. 9), with the axes of one point.

    Parameters
    ----------
    weighted : mapping of axis to float
        Weighted RMS ``a_wj`` of each axis present (:data:`Axis` keys): [m/s^2]
        for ``x, y, z``, [rad/s^2] for ``r_x, r_y, r_z``.
    factors : mapping of axis to float
        Multiplying factors ``k_j``: [-] for translations, [m/rad] for
        rotations; the seat-surface comfort factors (clause 8.2.2) by default.

    Raises
    ------
    ValueError
        An axis without a factor, or a negative or non-finite ``a_w``.
    """
    total = 0.0
    for axis, aw in weighted.items():
        if axis not in factors:
            raise ValueError(f"no multiplying factor for axis {axis!r} (have {sorted(factors)})")
        aw = float(aw)
        if not (math.isfinite(aw) and aw >= 0):
            raise ValueError(f"a_w of axis {axis!r} must be finite and >= 0, got {aw!r}")
        total += (factors[axis] * aw) ** 2
    return math.sqrt(total)


def overall_vibration_total_value(point_values) -> float:
    """Overall vibration total value: root sum of squares of point values ``a_v`` [m/s^2].

    ISO 2631-1:1997 clause 8.2.3 combines the point vibration total values
    (:func:`point_vibration_total_value`) of the contact points (seat
    surface, seat back, feet) this way for comfort.
    """
    values = np.asarray(point_values, dtype=float).reshape(-1)
    if not (np.all(np.isfinite(values)) and np.all(values >= 0)):
        raise ValueError(f"point values must be finite and >= 0, got {point_values!r}")
    return float(np.sqrt(np.sum(values**2)))


def seat_axis(output_name: str) -> str | None:
    """The seat axis an output stands for, recognised by its name; None if not an acceleration.

    ``*roll_acceleration`` -> ``r_x``, ``*pitch_acceleration`` -> ``r_y``, any
    other ``*_acceleration`` (``body_acceleration``, ``seat_acceleration``, ...)
    -> ``z`` (vertical).
    """
    if output_name.endswith("roll_acceleration"):
        return "r_x"
    if output_name.endswith("pitch_acceleration"):
        return "r_y"
    if output_name.endswith("_acceleration"):
        return "z"
    return None


#: Outputs that form the one point of :func:`seat_comfort`, by axis, first present wins.
POINT_OUTPUTS: dict[str, tuple[str, ...]] = {
    "z": ("seat_acceleration", "body_acceleration"),
    "r_x": ("roll_acceleration",),
    "r_y": ("pitch_acceleration",),
}


@dataclass(frozen=True)
class SeatComfort:
    """ISO 2631-1 comfort of a vehicle's outputs, one point (:func:`seat_comfort`).

    Attributes
    ----------
    weighted_rms : dict of str -> float
        ``a_w`` of each recognised output: [m/s^2] (vertical) or [rad/s^2]
        (pitch, roll).
    weighting : dict of str -> str
        The weighting applied to each output (``W_k`` or ``W_e``).
    axes : dict of str -> str
        The seat axis each output stands for (:func:`seat_axis`).
    factors : dict of str -> float
        Multiplying factor ``k`` of each output (clause 8.2.2): [-] or [m/rad].
    point : dict of str -> str
        Axis -> output combined in :attr:`point_vtv` (:data:`POINT_OUTPUTS`).
    point_vtv : float or None
        Point vibration total value ``a_v`` [m/s^2]; None without a vertical output.
    """

    weighted_rms: dict[str, float]
    weighting: dict[str, Weighting]
    axes: dict[str, str]
    factors: dict[str, float]
    point: dict[str, str]
    point_vtv: float | None

    def to_dict(self) -> dict:
        """JSON-ready copy of the fields."""
        return {
            "weighted_rms": dict(self.weighted_rms),
            "weighting": dict(self.weighting),
            "axes": dict(self.axes),
            "factors": dict(self.factors),
            "point": dict(self.point),
            "point_vtv": self.point_vtv,
        }


def seat_comfort(signals: Mapping[str, np.ndarray], dt: float) -> SeatComfort | None:
    """ISO 2631-1 comfort of the acceleration outputs among ``signals``, sampled every ``dt`` [s].

    Each output recognised by name (:func:`seat_axis`) is weighted as at the
    seat surface (:data:`SEAT_WEIGHTINGS`: W_k vertical, W_e pitch and roll)
    and scaled by the comfort factors (:data:`SEAT_COMFORT_FACTORS`: 1 for z,
    0.40 m/rad for pitch, 0.63 m/rad for roll). The point vibration total
    value combines the seat's (or else the body's) vertical acceleration with
    the body's pitch and roll at one point.

    The vehicle models carry no seat position: the body's pitch and roll at
    its centre of gravity stand in for the rotation of the seat, and the
    vertical acceleration is that of the seat mass or of the body's centre of
    gravity, not of a seat placed off the centre (where pitch and roll add
    vertical motion). The value is therefore a comfort index of the body
    motion in ISO 2631-1's form, not a measurement on a seat.

    Returns
    -------
    SeatComfort or None
        None when no output is recognised or the records are shorter than 2 samples.
    """
    axes = {n: a for n in signals if (a := seat_axis(n)) is not None}
    names = list(axes)
    if not names or any(np.asarray(signals[n]).size < 2 for n in names):
        return None
    weighting = {n: SEAT_WEIGHTINGS[axes[n]] for n in names}
    aw = {n: weighted_rms_fast(signals[n], dt, weighting=weighting[n]) for n in names}
    point = {}
    for axis, candidates in POINT_OUTPUTS.items():
        present = [n for n in candidates if n in aw]
        if present:
            point[axis] = present[0]
    vtv = (
        point_vibration_total_value({axis: aw[n] for axis, n in point.items()})
        if "z" in point
        else None
    )
    return SeatComfort(
        weighted_rms=aw,
        weighting=weighting,
        axes=axes,
        factors={n: SEAT_COMFORT_FACTORS[axes[n]] for n in names},
        point=point,
        point_vtv=vtv,
    )
