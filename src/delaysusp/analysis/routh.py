"""Routh-Hurwitz table and verdict for a real polynomial (Table 1, eq. 6-7 of the paper)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RouthTable", "routh_table"]


@dataclass(frozen=True)
class RouthTable:
    """Routh array of ``a_n s^n + ... + a_0``.

    Attributes
    ----------
    rows : list of list of float
        Row ``k`` belongs to power ``s^(n-k)``.
    first_column : list of float
        First entries of the rows; all > 0 (with ``a_n > 0``) iff stable.
    sign_changes : int
        Sign changes in the first column: the number of right-half-plane
        roots when the table is regular.
    regular : bool
        False when a zero appeared in the first column (a root on or
        symmetric about the imaginary axis); then ``unstable_roots`` comes
        from the polynomial's roots instead.
    unstable_roots : int
        Roots with ``Re s > 0`` (open right half plane).
    imaginary_axis_roots : int
        Roots on the imaginary axis (only possible for an irregular table).
    stable : bool
        All roots have ``Re s < 0``.
    """

    rows: list[list[float]]
    first_column: list[float]
    sign_changes: int
    regular: bool
    unstable_roots: int
    imaginary_axis_roots: int
    stable: bool

    def __repr__(self) -> str:
        degree = len(self.rows) - 1
        if self.stable:
            verdict = "stable"
        elif self.unstable_roots:
            verdict = f"unstable, {self.unstable_roots} roots with Re s > 0"
        else:
            verdict = "not asymptotically stable"
        if self.imaginary_axis_roots:
            verdict += f", {self.imaginary_axis_roots} roots on the imaginary axis"
        kind = "" if self.regular else ", irregular (zero in the first column)"
        return f"RouthTable(degree {degree}, sign changes {self.sign_changes}{kind}, {verdict})"

    def to_dict(self) -> dict:
        return {
            "rows": self.rows,
            "first_column": self.first_column,
            "sign_changes": self.sign_changes,
            "regular": self.regular,
            "unstable_roots": self.unstable_roots,
            "imaginary_axis_roots": self.imaginary_axis_roots,
            "stable": self.stable,
        }


def routh_table(coeffs_ascending) -> RouthTable:
    """Routh array and stability verdict.

    Parameters
    ----------
    coeffs_ascending : array_like
        Real coefficients ``a_0 ... a_n`` (ascending powers), ``a_n != 0``.

    Returns
    -------
    RouthTable
    """
    a = np.trim_zeros(np.asarray(coeffs_ascending, dtype=float), "b")[::-1]  # descending
    if a.size == 0:
        raise ValueError("polynomial is identically zero")
    n = a.size - 1
    if a[0] < 0:
        a = -a
    width = n // 2 + 1
    table = np.zeros((n + 1, width))
    table[0, : len(a[0::2])] = a[0::2]
    if n >= 1:
        table[1, : len(a[1::2])] = a[1::2]
    regular = True
    for k in range(2, n + 1):
        pivot = table[k - 1, 0]
        scale = np.max(np.abs(table[k - 1])) or 1.0
        if abs(pivot) <= 1e-13 * max(scale, np.max(np.abs(table[k - 2]))):
            regular = False
            break
        # Standard recurrence: b_j = (p * c_{j+1} - c_0 * p_{j+1}) / p.
        for j in range(width - 1):
            table[k, j] = (
                pivot * table[k - 2, j + 1] - table[k - 2, 0] * table[k - 1, j + 1]
            ) / pivot
    first = table[:, 0]
    if regular and n >= 1 and abs(first[-1]) <= 1e-13 * np.max(np.abs(table[-2])):
        regular = False  # a_0 == 0: root at the origin
    if regular:
        signs = np.sign(first)
        changes = int(np.sum(signs[1:] != signs[:-1]))
        unstable, on_axis = changes, 0
    else:
        changes = int(np.sum(np.sign(first[1:]) != np.sign(first[:-1])))
        roots = np.roots(a)
        tol = 1e-9 * max(1.0, float(np.max(np.abs(roots)))) if roots.size else 0.0
        unstable = int(np.sum(roots.real > tol))
        on_axis = int(np.sum(np.abs(roots.real) <= tol))
    rows = [list(map(float, r[: max(1, width - (k // 2))])) for k, r in enumerate(table)]
    return RouthTable(
        rows=rows,
        first_column=[float(x) for x in first],
        sign_changes=changes,
        regular=regular,
        unstable_roots=unstable,
        imaginary_axis_roots=on_axis,
        stable=regular and unstable == 0,
    )
