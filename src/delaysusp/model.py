"""Quarter-car model with a delayed adjustable damper and its linear DDE form.

The model is eq. (1) of Wang, Luo & Zhang (2023) [1]_::

    m2 z2'' + k2 (z2 - z1) + c2 (z2' - z1') + F(t - tau) = 0
    m1 z1'' - k2 (z2 - z1) - c2 (z2' - z1') + k1 (z1 - q) - F(t - tau) = 0
    F(t - tau) = c_r [z2'(t - tau) - z1'(t - tau)]

with body (sprung) mass ``m2``, wheel (unsprung) mass ``m1``, suspension
stiffness ``k2``, tire stiffness ``k1``, base damping ``c2`` and adjustable
damping ``c_r`` whose force acts with the actuator delay ``tau``.

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
   DOI 10.20104/j.cnki.1674-6546.20230269
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

__all__ = [
    "QuarterCar",
    "LinearDDE",
    "PAPER_TABLE2",
    "quarter_car_dde",
    "QUARTER_CAR_STATES",
    "QUARTER_CAR_OUTPUTS",
]

#: State order of :func:`quarter_car_dde`: wheel and body displacement [m], then velocities [m/s].
QUARTER_CAR_STATES = ("z1", "z2", "z1_dot", "z2_dot")
#: Output order of :func:`quarter_car_dde`.
QUARTER_CAR_OUTPUTS = ("body_acceleration", "suspension_travel", "tire_load")

_POSITIVE = ("sprung_mass", "unsprung_mass", "suspension_stiffness", "tire_stiffness")
_NONNEGATIVE = ("base_damping", "adjustable_damping")


@dataclass(frozen=True)
class QuarterCar:
    """Quarter-car parameters, eq. (1) of [1]_, in SI units.

    Parameters
    ----------
    sprung_mass : float
        Body mass ``m2`` [kg], > 0.
    unsprung_mass : float
        Wheel mass ``m1`` [kg], > 0.
    suspension_stiffness : float
        Suspension spring rate ``k2`` [N/m], > 0.
    tire_stiffness : float
        Tire vertical stiffness ``k1`` [N/m], > 0.
    base_damping : float
        Instantaneous (undelayed) damping ``c2`` [N*s/m], >= 0.
    adjustable_damping : float
        Adjustable damping ``c_r`` [N*s/m], >= 0, whose force acts with delay ``tau``.

    Raises
    ------
    ValueError
        If a parameter is not a finite number in its allowed range.
    """

    sprung_mass: float
    unsprung_mass: float
    suspension_stiffness: float
    tire_stiffness: float
    base_damping: float
    adjustable_damping: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
                raise ValueError(f"{f.name} must be a number, got {value!r}")
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f"{f.name} must be finite, got {value!r}")
            if f.name in _POSITIVE and value <= 0:
                raise ValueError(f"{f.name} must be > 0, got {value!r}")
            if f.name in _NONNEGATIVE and value < 0:
                raise ValueError(f"{f.name} must be >= 0, got {value!r}")
            object.__setattr__(self, f.name, value)

    def with_adjustable_damping(self, adjustable_damping: float) -> QuarterCar:
        """Return a copy with another adjustable damping ``c_r`` [N*s/m]."""
        return replace(self, adjustable_damping=adjustable_damping)

    @property
    def static_tire_load(self) -> float:
        """Static wheel load ``(m1 + m2) g`` [N], g = 9.80665 m/s^2."""
        return (self.sprung_mass + self.unsprung_mass) * 9.80665

    def to_dict(self) -> dict[str, float]:
        """Parameters as a JSON-ready dict (SI units)."""
        return asdict(self)


#: The paper's Table 2 with c_r = 800 N*s/m, the delay-independent case of section 4.
PAPER_TABLE2 = QuarterCar(
    sprung_mass=350.0,
    unsprung_mass=40.0,
    suspension_stiffness=27_000.0,
    tire_stiffness=254_000.0,
    base_damping=1_000.0,
    adjustable_damping=800.0,
)


def _as_matrix(name: str, value, shape: tuple[int, int]) -> np.ndarray:
    arr = np.array(value, dtype=float, copy=True)
    if arr.ndim == 1 and shape[1] == 1:
        arr = arr.reshape(-1, 1)
    if arr.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class LinearDDE:
    """Linear single-delay system ``x' = A x + B x(t - tau) + E w(t)``.

    Outputs are ``y = C x + C_d x(t - tau) + D w``. The delay ``tau`` [s] is
    not part of the object: analyses sweep it.

    Parameters
    ----------
    A : array_like, shape (n, n)
        Instantaneous state matrix [1/s].
    B : array_like, shape (n, n)
        Delayed state matrix [1/s].
    E : array_like, shape (n, m)
        Input matrix (road input ``w``, e.g. displacement ``q`` [m]).
    C, C_delayed, D : array_like, optional
        Output matrices; zero-size outputs by default.
    state_names, input_names, output_names : tuple of str
        Names for reports and CSV headers.
    """

    A: np.ndarray
    B: np.ndarray
    E: np.ndarray
    C: np.ndarray | None = None
    C_delayed: np.ndarray | None = None
    D: np.ndarray | None = None
    state_names: tuple[str, ...] = ()
    input_names: tuple[str, ...] = ()
    output_names: tuple[str, ...] = ()
    description: str = field(default="")

    def __post_init__(self) -> None:
        A = np.asarray(self.A, dtype=float)
        if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] == 0:
            raise ValueError(f"A must be a non-empty square matrix, got shape {A.shape}")
        n = A.shape[0]
        E = np.asarray(self.E, dtype=float)
        m = 1 if E.ndim == 1 else E.shape[1]
        object.__setattr__(self, "A", _as_matrix("A", A, (n, n)))
        object.__setattr__(self, "B", _as_matrix("B", self.B, (n, n)))
        object.__setattr__(self, "E", _as_matrix("E", E, (n, m)))
        p = 0
        for name in ("C", "C_delayed", "D"):
            value = getattr(self, name)
            if value is not None:
                p = np.atleast_2d(np.asarray(value, dtype=float)).shape[0]
                break
        object.__setattr__(self, "C", _as_matrix("C", _or_zeros(self.C, (p, n)), (p, n)))
        object.__setattr__(
            self, "C_delayed", _as_matrix("C_delayed", _or_zeros(self.C_delayed, (p, n)), (p, n))
        )
        object.__setattr__(self, "D", _as_matrix("D", _or_zeros(self.D, (p, m)), (p, m)))
        for name, size in (("state_names", n), ("input_names", m), ("output_names", p)):
            names = tuple(getattr(self, name))
            if names and len(names) != size:
                raise ValueError(f"{name} must have {size} entries, got {len(names)}")
            object.__setattr__(self, name, names)

    @property
    def order(self) -> int:
        """Number of states ``n``."""
        return self.A.shape[0]

    def delayed_rank(self, rtol: float = 1e-12) -> int:
        """Rank of the delayed matrix ``B`` (1 for a single delayed force)."""
        if not np.any(self.B):
            return 0
        return int(np.linalg.matrix_rank(self.B, tol=rtol * np.linalg.norm(self.B, 2)))


def _or_zeros(value, shape):
    return np.zeros(shape) if value is None else np.atleast_2d(np.asarray(value, dtype=float))


def quarter_car_dde(car: QuarterCar) -> LinearDDE:
    """Linear DDE form of eq. (1) of [1]_: ``x' = A x + B x(t - tau) + E q``.

    State ``x = (z1, z2, z1', z2')`` [m, m, m/s, m/s]; input road displacement
    ``q`` [m]; outputs body acceleration ``z2''`` [m/s^2] (including the
    delayed damper force), suspension travel ``z2 - z1`` [m] and dynamic tire
    load ``k1 (z1 - q)`` [N].

    Parameters
    ----------
    car : QuarterCar
        Parameters [SI].

    Returns
    -------
    LinearDDE
    """
    m1, m2 = car.unsprung_mass, car.sprung_mass
    k1, k2 = car.tire_stiffness, car.suspension_stiffness
    c2, cr = car.base_damping, car.adjustable_damping
    A = np.array(
        [
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [-(k1 + k2) / m1, k2 / m1, -c2 / m1, c2 / m1],  # wheel, eq. (1) second line
            [k2 / m2, -k2 / m2, c2 / m2, -c2 / m2],  # body, eq. (1) first line
        ]
    )
    # F(t - tau) = c_r (z2'(t - tau) - z1'(t - tau)) pushes the wheel up, the body down.
    B = np.zeros((4, 4))
    B[2, 2], B[2, 3] = -cr / m1, cr / m1
    B[3, 2], B[3, 3] = cr / m2, -cr / m2
    E = np.array([[0.0], [0.0], [k1 / m1], [0.0]])
    C = np.array([A[3], [-1.0, 1.0, 0.0, 0.0], [k1, 0.0, 0.0, 0.0]])
    C_delayed = np.array([B[3], np.zeros(4), np.zeros(4)])
    D = np.array([[0.0], [0.0], [-k1]])
    return LinearDDE(
        A=A,
        B=B,
        E=E,
        C=C,
        C_delayed=C_delayed,
        D=D,
        state_names=QUARTER_CAR_STATES,
        input_names=("road_displacement",),
        output_names=QUARTER_CAR_OUTPUTS,
        description="quarter car with delayed adjustable damper, eq. (1) of Wang et al. 2023",
    )
