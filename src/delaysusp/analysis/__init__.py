"""Exact and spectral analysis of the linear delay equation.

Quasi-polynomial, Routh-Hurwitz, real-root isolation, crossings and stable
delay windows, characteristic roots and their locus, stability charts and the
exact delayed frequency response. Depends on :mod:`delaysusp.model` only.
"""
