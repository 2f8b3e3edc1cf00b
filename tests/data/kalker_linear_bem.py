#!/usr/bin/env python3
"""
kalker_linear_bem.py -- independent check of Kalker's creepage coefficients C11, C22, C23,
C33 (core/contact/kalker.c) by a direct boundary-element solution of Kalker's linear theory of
rolling contact (full adhesion, steady state, two quasi-identical elastic half-spaces).

Not a ctest (no test_ prefix): it regenerates the reference values used by
tests/c/test_kalker.c.  Usage:  /usr/bin/python3 kalker_linear_bem.py [M]   (numpy only;
M = elements along the diameter of the equivalent circle, default 36; ~2 min for M = 36).

Model (Kalker 1990, "Three-dimensional elastic bodies in rolling contact", sec. 2.3 and the
discretisation of ch. 5 as used in CONTACT):
  * ellipse x^2/a^2 + y^2/b^2 < 1 with c = sqrt(ab) = 1, shear modulus G = 1, rolling along x;
  * piecewise-constant tractions (px, py) on a uniform mx x my grid (elements whose centre is
    inside the ellipse);
  * surface displacement of a half-space under a tangential point load Q_x at the origin
    (Cerruti; Johnson 1985, "Contact Mechanics", eq. 3.86a/b):
        u_x = Q_x/(2 pi G) [(1-nu)/r + nu x^2/r^3],   u_y = Q_x/(2 pi G) nu x y/r^3,
    integrated analytically over each rectangle with the primitives
        1/r -> x ln(y+r) + y ln(x+r),  x^2/r^3 -> y ln(x+r),  y^2/r^3 -> x ln(y+r),
        x y/r^3 -> -r;
    the displacement difference of two identical bodies is twice that of one (Kalker's G is
    the combined modulus of the pair);
  * steady-state no-slip condition at every element (Kalker's first-order upwind
    discretisation, leading edge at x = +a):
        (u(x_i) - u(x_i + dx))/dx = -creepage(x_i + dx/2)
    i.e. the creepage is taken at the point where the difference quotient is centred;
    creepage fields: (1, 0) for xi, (0, 1) for eta, (-y, x) for the spin phi;
  * C11 = -Fx/xi, C22 = -Fy/eta, C23 = Mz/eta, C33 = -Mz/phi
    (Kalker's sign convention, contact.h), each rescaled by the discrete/true area ratio
    (C11, C22 by rho, C23 by rho^1.5, C33 by rho^2) to remove the staircase-boundary error.

Accuracy: against the CONTACT copy of Kalker's Table E3 the C11, C22, C23 values from M = 36
agree to within a few per cent (the numbers are quoted in docs/theory/contact.md); the C33
column of core/contact/kalker.c is checked against this solution in tests/c/test_kalker.c.
"""
import sys

import numpy as np


def _prim(x, y, kind):
    x = np.where(np.abs(x) < 1e-10, 0.0, x)
    y = np.where(np.abs(y) < 1e-10, 0.0, y)
    r = np.sqrt(x * x + y * y)
    with np.errstate(divide='ignore', invalid='ignore'):
        if kind == 'xx':
            return np.where(y != 0, y * np.log(np.where(y != 0, x + r, 1.0)), 0.0)
        if kind == 'yy':
            return np.where(x != 0, x * np.log(np.where(x != 0, y + r, 1.0)), 0.0)
    return -r


def _rect(X, Y, hx, hy, kind):
    x1, x2, y1, y2 = X - hx / 2, X + hx / 2, Y - hy / 2, Y + hy / 2
    return (_prim(x2, y2, kind) - _prim(x1, y2, kind) - _prim(x2, y1, kind)
            + _prim(x1, y1, kind))


def _infl(X, Y, hx, hy, nu):
    ixx, iyy, ixy = (_rect(X, Y, hx, hy, k) for k in ('xx', 'yy', 'xy'))
    f = 1 / (2 * np.pi)
    return (f * ((1 - nu) * (ixx + iyy) + nu * ixx), f * ((1 - nu) * (ixx + iyy) + nu * iyy),
            f * nu * ixy)


def coeffs(aob, nu, mx, my):
    """(C11, C22, C23, C33) for a/b = aob and Poisson ratio nu on an mx x my grid."""
    a, b = np.sqrt(aob), 1 / np.sqrt(aob)
    hx, hy = 2 * a / mx, 2 * b / my
    XX, YY = np.meshgrid(-a + hx * (np.arange(mx) + 0.5), -b + hy * (np.arange(my) + 0.5),
                         indexing='ij')
    inside = (XX / a) ** 2 + (YY / b) ** 2 < 1
    x, y = XX[inside], YY[inside]
    n = x.size
    DX, DY = x[:, None] - x[None, :], y[:, None] - y[None, :]
    A, B = _infl(DX, DY, hx, hy, nu), _infl(DX + hx, DY, hx, hy, nu)
    # relative displacement of two identical bodies: twice the compliance of one
    M = 2 * np.block([[A[0] - B[0], A[2] - B[2]], [A[2] - B[2], A[1] - B[1]]])
    lu_rhs = np.stack([np.concatenate([np.ones(n), np.zeros(n)]),
                       np.concatenate([np.zeros(n), np.ones(n)]),
                       np.concatenate([-y, x + hx / 2])], axis=1)
    P = np.linalg.solve(M, -lu_rhs * hx)
    dA = hx * hy
    px, py = P[:n], P[n:]
    Fx, Fy = px.sum(axis=0) * dA, py.sum(axis=0) * dA
    Mz = (x[:, None] * py - y[:, None] * px).sum(axis=0) * dA
    rho = n * dA / (np.pi * a * b)
    return -Fx[0] / rho, -Fy[1] / rho, Mz[1] / rho ** 1.5, -Mz[2] / rho ** 2


def grid(g, M):
    if g <= 1:
        return max(20, round(M * g ** 0.5)), min(100, round(M / g ** 0.5))
    return min(100, round(M * g ** 0.5)), max(20, round(M / g ** 0.5))


if __name__ == '__main__':
    M = int(sys.argv[1]) if len(sys.argv) > 1 else 36
    rows = [0.1 * i for i in range(1, 11)] + [1 / (0.1 * i) for i in range(9, 0, -1)]
    print('# a/b   grid    nu=0: C11 C22 C23 C33 | nu=0.25 ... | nu=0.5 ...')
    for g in rows:
        mx, my = grid(g, M)
        res = [coeffs(g, nu, mx, my) for nu in (0.0, 0.25, 0.5)]
        print('%7.4f %3dx%-3d ' % (g, mx, my)
              + ' | '.join('%.3f %.3f %.3f %.3f' % c for c in res), flush=True)
