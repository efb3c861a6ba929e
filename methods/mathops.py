"""Math namespaces, so that the model and the transcriptions are written once.

The same function evaluates on NumPy floats or arrays (simulation, metrics), CasADi SX
symbols (the CasADi and SciPy back ends) and Pyomo expressions (the Pyomo back end).
Only the elementary functions differ; arithmetic is Python's own. Each namespace also
accepts NumPy object arrays of scalar expressions, element by element.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np


def _elementwise(scalar_fn):
    ufunc = np.frompyfunc(scalar_fn, 1, 1)

    def fn(x):
        if isinstance(x, np.ndarray) and x.dtype == object:
            return ufunc(x)
        return scalar_fn(x)

    fn.__name__ = getattr(scalar_fn, "__name__", "fn")
    return fn


def _namespace(name: str, sin, cos, sqrt, exp, tanh) -> SimpleNamespace:
    return SimpleNamespace(
        name=name,
        sin=_elementwise(sin),
        cos=_elementwise(cos),
        sqrt=_elementwise(sqrt),
        exp=_elementwise(exp),
        tanh=_elementwise(tanh),
    )


#: NumPy: works on floats and on float arrays (vectorised over time).
NUMPY = SimpleNamespace(name="numpy", sin=np.sin, cos=np.cos, sqrt=np.sqrt, exp=np.exp, tanh=np.tanh)

#: Plain Python floats (``math``), handy for scalar checks.
MATH = _namespace("math", math.sin, math.cos, math.sqrt, math.exp, math.tanh)


def casadi_ops() -> SimpleNamespace:
    import casadi as ca

    return _namespace("casadi", ca.sin, ca.cos, ca.sqrt, ca.exp, ca.tanh)


def pyomo_ops(wrap=None) -> SimpleNamespace:
    """Pyomo's functions; ``wrap(e)``, if given, is applied to every result (e.g. to name it)."""
    import pyomo.environ as pyo

    fns = (pyo.sin, pyo.cos, pyo.sqrt, pyo.exp, pyo.tanh)
    if wrap is None:
        return _namespace("pyomo", *fns)
    return _namespace("pyomo_named", *(lambda e, f=f: wrap(f(e)) for f in fns))
