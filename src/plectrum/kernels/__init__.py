"""The numerical layer (numba): the contact law and pass protocol, the model's right-hand
side, the steppers and the event loop, the closed forms of the exact method, the Laplace-Pade
resummation of the paper's MDTM, and the scratch arrays and thread runner they share.

Modules: ``columns`` (kernel output layout), ``contact`` (contact law, zone, pass times),
``circuit`` (the interface circuits' phases, guards and events), ``passes`` (the per-pass
table), ``model``, ``metrics``, ``trajectory`` (a run's arrays and tables), ``roots``, ``rk``
(Dormand-Prince), ``taylor`` (DTM recurrences, Taylor stepper), ``steppers`` (registry),
``workspace``, ``engine`` (event loop), ``closedform``, ``exact`` (gamma = 0 in closed form),
``exact_circuit`` (its circuit phases), ``pade``, ``mdtm``. Submodules load on first use.
"""

from ..lazy import submodule_getattr

__all__: list[str] = []
__getattr__ = submodule_getattr(__name__, __file__)
