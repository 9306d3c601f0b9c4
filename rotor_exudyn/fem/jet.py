"""Second-order forward-mode automatic differentiation ("jets"), vectorised over points.

The element energies of the beam (``rotor_exudyn.fem.energy``) are written as plain formulas of
the local field values (u', v'', phi, ...). Evaluating the same formulas on :class:`Jet` objects
gives, exactly and in one pass, the energy density, its gradient and its Hessian with respect to
those field values at every Gauss point. The internal forces and tangent matrices of the element
follow by the chain rule with the (linear) shape-function map, so no hand-derived stiffness
matrix can drift from the energy it comes from.

A jet carries, for P points and n independent variables,

    value : (P,)       f
    grad  : (P, n)     df/dz_i
    hess  : (P, n, n)  d2f/dz_i dz_j

and the rules (f g)'' = f'' g + 2 f' g' + f g'' and sin(f)'' = cos(f) f'' - sin(f) f' f'^T.
"""
from __future__ import annotations

import numpy as np


class Jet:
    """A scalar field with exact first and second derivatives at P points (see module doc)."""

    __slots__ = ("value", "grad", "hess")
    __array_ufunc__ = None  # ndarray * Jet defers to Jet.__rmul__ instead of broadcasting over objects

    def __init__(self, value: np.ndarray, grad: np.ndarray, hess: np.ndarray):
        self.value = value
        self.grad = grad
        self.hess = hess

    @staticmethod
    def variables(values: np.ndarray) -> list["Jet"]:
        """Independent variables z_0..z_{n-1} with the given values, shape (P, n)."""
        values = np.asarray(values, dtype=float)
        points, count = values.shape
        eye = np.eye(count)
        zero_hess = np.zeros((points, count, count))
        return [Jet(values[:, i].copy(), np.broadcast_to(eye[i], (points, count)).copy(), zero_hess)
                for i in range(count)]

    # --- arithmetic ---------------------------------------------------------------------
    def __add__(self, other):
        if isinstance(other, Jet):
            return Jet(self.value + other.value, self.grad + other.grad, self.hess + other.hess)
        return Jet(self.value + other, self.grad, self.hess)

    __radd__ = __add__

    def __neg__(self):
        return Jet(-self.value, -self.grad, -self.hess)

    def __sub__(self, other):
        return self + (-other)

    def __rsub__(self, other):
        return (-self) + other

    def __mul__(self, other):
        if isinstance(other, Jet):
            a, b = self, other
            hess = (a.value[:, None, None] * b.hess + b.value[:, None, None] * a.hess
                    + a.grad[:, :, None] * b.grad[:, None, :] + b.grad[:, :, None] * a.grad[:, None, :])
            return Jet(a.value * b.value, a.value[:, None] * b.grad + b.value[:, None] * a.grad, hess)
        c = np.asarray(other, dtype=float)
        if c.ndim == 0:
            return Jet(self.value * c, self.grad * c, self.hess * c)
        return Jet(self.value * c, self.grad * c[:, None], self.hess * c[:, None, None])

    __rmul__ = __mul__

    def square(self) -> "Jet":
        """f^2 (cheaper than f * f)."""
        hess = 2.0 * (self.value[:, None, None] * self.hess + self.grad[:, :, None] * self.grad[:, None, :])
        return Jet(self.value**2, 2.0 * self.value[:, None] * self.grad, hess)

    def _chain(self, f0, f1, f2) -> "Jet":
        """g(self) for a scalar function g with g = f0, g' = f1, g'' = f2 evaluated at self."""
        hess = f1[:, None, None] * self.hess + f2[:, None, None] * self.grad[:, :, None] * self.grad[:, None, :]
        return Jet(f0, f1[:, None] * self.grad, hess)


def sin(x: Jet) -> Jet:
    s, c = np.sin(x.value), np.cos(x.value)
    return x._chain(s, c, -s)


def cos(x: Jet) -> Jet:
    s, c = np.sin(x.value), np.cos(x.value)
    return x._chain(c, -s, -c)
