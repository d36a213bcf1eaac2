"""The linear delay differential equation every analysis and simulation works on.

``x'(t) = A x(t) + B x(t - tau) + E w(t)`` with outputs
``y = C x + C_delayed x(t - tau) + D w``: the form of eq. (1) of Wang, Luo &
Zhang (2023) once the delayed damper force is written on the state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["LinearDDE"]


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
