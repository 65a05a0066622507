"""One Dormand–Prince 5(4) step of the spherical field and its dense output (numba).

The tableau, its dense-output matrix and the quartic interpolant ``poly`` are the planar solver's
(``nofall.solvers._dopri5`` through ``_event_kernel``); here they act on the 6-vector y = (u, v).
Work arrays: ``k`` (7, 6) stages (k[0] holds f(t, y) on entry: FSAL), ``ys`` (6,) a stage state,
``yn`` (6,) the new state, ``dc`` (6, 4) the dense coefficients.
"""

from __future__ import annotations

import math

from numba import njit

from nofall.solvers import _event_kernel as K
from nofall.sphere._field import field

E = (K.E1, 0.0, K.E3, K.E4, K.E5, K.E6, K.E7)
PD = ((K.P10, K.P11, K.P12, K.P13), (0.0, 0.0, 0.0, 0.0), (0.0, K.P31, K.P32, K.P33), (0.0, K.P41, K.P42, K.P43),
      (0.0, K.P51, K.P52, K.P53), (0.0, K.P61, K.P62, K.P63), (0.0, K.P71, K.P72, K.P73))


@njit(cache=True, error_model="numpy", inline="always")
def dopri_step(t, h, y, k, ys, yn, dc, nst, sig, par, frc, rtol, atol):
    """Stages 2..7 into k, y_{n+1} into yn, n at stages 2..7 into nst (6,); return the RMS error norm.

    One straight loop per stage with its own coefficients (no stage index inside the component loops),
    so every stage sum compiles to straight-line code.
    """
    for i in range(6):
        ys[i] = y[i] + h * (K.A21 * k[0, i])
    nst[0] = field(t + K.C2 * h, ys, k[1], sig, par, frc)
    for i in range(6):
        ys[i] = y[i] + h * (K.A31 * k[0, i] + K.A32 * k[1, i])
    nst[1] = field(t + K.C3 * h, ys, k[2], sig, par, frc)
    for i in range(6):
        ys[i] = y[i] + h * (K.A41 * k[0, i] + K.A42 * k[1, i] + K.A43 * k[2, i])
    nst[2] = field(t + K.C4 * h, ys, k[3], sig, par, frc)
    for i in range(6):
        ys[i] = y[i] + h * (K.A51 * k[0, i] + K.A52 * k[1, i] + K.A53 * k[2, i] + K.A54 * k[3, i])
    nst[3] = field(t + K.C5 * h, ys, k[4], sig, par, frc)
    for i in range(6):
        ys[i] = y[i] + h * (K.A61 * k[0, i] + K.A62 * k[1, i] + K.A63 * k[2, i] + K.A64 * k[3, i] + K.A65 * k[4, i])
    nst[4] = field(t + h, ys, k[5], sig, par, frc)
    for i in range(6):
        yn[i] = y[i] + h * (K.B1 * k[0, i] + K.B3 * k[2, i] + K.B4 * k[3, i] + K.B5 * k[4, i] + K.B6 * k[5, i])
    nst[5] = field(t + h, yn, k[6], sig, par, frc)
    err = 0.0
    for i in range(6):
        e = h * (E[0] * k[0, i] + E[2] * k[2, i] + E[3] * k[3, i] + E[4] * k[4, i] + E[5] * k[5, i] + E[6] * k[6, i])
        e /= atol + rtol * max(abs(y[i]), abs(yn[i]))
        err += e * e
        for j in range(4):
            dc[i, j] = (PD[0][j] * k[0, i] + PD[2][j] * k[2, i] + PD[3][j] * k[3, i] + PD[4][j] * k[4, i]
                        + PD[5][j] * k[5, i] + PD[6][j] * k[6, i])
    return math.sqrt(err / 6.0)


@njit(cache=True, error_model="numpy", inline="always")
def dense(y, h, dc, i, th):
    """Component i of the dense output at theta in [0, 1]."""
    return K.poly(y[i], h, dc[i, 0], dc[i, 1], dc[i, 2], dc[i, 3], th)


@njit(cache=True, error_model="numpy")
def dense_state(y, h, dc, th, out):
    """The dense output at theta into ``out`` (6,)."""
    for i in range(6):
        out[i] = dense(y, h, dc, i, th)
