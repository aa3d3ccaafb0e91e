"""The replication's own computations beyond the figures' tables: the error study of MDTM
(``accuracy``) and the tables behind the paper's ambiguities (``errata``). Submodules load
on first use.
"""

from ..lazy import submodule_getattr

__all__: list[str] = []
__getattr__ = submodule_getattr(__name__, __file__)
