import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from delaysusp.analysis.realroots import real_roots


@settings(max_examples=150, deadline=None)
@given(st.lists(st.floats(0.01, 1e4), min_size=1, max_size=8, unique=True))
def test_finds_every_positive_root(roots):
    # Well-conditioned sets only: clustered roots of a high-degree polynomial are
    # ill-conditioned in any floating-point method (see the close-pair test below).
    roots = sorted(roots)
    kept = [roots[0]]
    for r in roots[1:]:
        if r > 1.05 * kept[-1]:
            kept.append(r)
    roots = kept
    # one negative root and a complex pair must not be reported
    coeffs = np.polynomial.polynomial.polyfromroots(roots + [-3.0, 1.0 + 2.0j, 1.0 - 2.0j]).real
    found = real_roots(coeffs, 0.0)
    assert len(found) == len(roots), (roots, found)
    np.testing.assert_allclose([r.x for r in found], roots, rtol=1e-6)


def test_close_pair_that_companion_roots_lose():
    # (u - 1)(u - 1 - 1e-6): numpy.roots may return a complex pair here.
    c = np.polynomial.polynomial.polyfromroots([1.0, 1.0 + 1e-6, 5.0])
    found = real_roots(c, 0.0)
    assert len(found) >= 2 or found[0].repeated


def test_double_root_is_flagged():
    c = np.polynomial.polynomial.polyfromroots([2.0, 2.0, 7.0])
    found = real_roots(c, 0.0)
    assert [round(r.x, 6) for r in found] == [2.0, 7.0]
    assert found[0].repeated and not found[1].repeated
