"""Tables to figures and pages: what the workflow's figure and report jobs run. Nothing here
runs a simulation, so editing a module here reruns only figure and report jobs
(``workflow/rules/common.smk``): ``analysis`` (critical and optimum points of a sweep),
``scorecard`` (claims to verdicts), ``plotting`` (the paper's figures), ``report`` (the
HTML page), ``design_plots`` and ``design_report`` (the design section), ``circuit_plots``
and ``circuit_report`` (the circuit section), ``numbers`` (how the pages print numbers).
Submodules load on first use.
"""

from ..lazy import submodule_getattr

__all__: list[str] = []
__getattr__ = submodule_getattr(__name__, __file__)
