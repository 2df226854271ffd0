"""Closures for arithmetic over float64 scalars and (n,) arrays, reusing fresh temporaries.

A closure marked *fresh* returns an array made by itself and held nowhere else (or a scalar);
an operator whose operand is fresh writes its result into that array instead of allocating
another. ``daylum.cal.compiler`` builds expressions from these.
"""

from __future__ import annotations

import numpy as np

UFUNC = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide, "^": np.power}


def fresh(fn):
    """Mark ``fn`` as returning a new array (or a scalar) that nothing else holds."""
    fn.fresh = True
    return fn


def is_fresh(fn) -> bool:
    return getattr(fn, "fresh", False)


def fold(op, a, b):
    """``a op b`` of two constants, as the operator does it on arrays."""
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    if op == "/":
        return a / b
    return a ** b


def negation(a):
    """Fresh closure of ``-a``."""
    if is_fresh(a):
        def neg(L, F):
            x = a(L, F)
            return np.negative(x, out=x) if type(x) is np.ndarray else -x
    else:
        def neg(L, F):
            return -a(L, F)
    return fresh(neg)


def binop(op, a, ca, b, cb):
    """Fresh closure of ``a op b`` with at most one of the constants ``ca``, ``cb`` known
    (None: not constant); ``x ^ 2`` is ``x * x``."""
    uf = UFUNC[op]
    # A fresh temporary (an array made by this sub-expression and held nowhere else) is
    # overwritten with the result instead of allocating another array.
    fa, fb = is_fresh(a), is_fresh(b)
    if cb is not None:
        if op == "^" and cb == 2.0:
            uf, cb = np.multiply, None
            if fa:
                def f(L, F):
                    x = a(L, F)
                    return uf(x, x, out=x) if type(x) is np.ndarray else x * x
            else:
                def f(L, F):
                    x = a(L, F)
                    return x * x
        elif fa:
            def f(L, F):
                x = a(L, F)
                return uf(x, cb, out=x) if type(x) is np.ndarray else uf(x, cb)
        else:
            def f(L, F):
                return uf(a(L, F), cb)
    elif ca is not None:
        if fb:
            def f(L, F):
                y = b(L, F)
                return uf(ca, y, out=y) if type(y) is np.ndarray else uf(ca, y)
        else:
            def f(L, F):
                return uf(ca, b(L, F))
    elif fa:
        def f(L, F):
            x = a(L, F)
            y = b(L, F)
            return uf(x, y, out=x) if type(x) is np.ndarray else uf(x, y)
    elif fb:
        def f(L, F):
            x = a(L, F)
            y = b(L, F)
            return uf(x, y, out=y) if type(y) is np.ndarray else uf(x, y)
    else:
        def f(L, F):
            return uf(a(L, F), b(L, F))
    return fresh(f)
