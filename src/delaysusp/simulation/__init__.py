"""Time-domain simulation: force laws, the RK4 delay integrator and its compiled kernel.

:func:`delaysusp.simulation.simulate.simulate` is the one entry for a case.
Depends on :mod:`delaysusp.model` and :mod:`delaysusp.signals`.
"""
