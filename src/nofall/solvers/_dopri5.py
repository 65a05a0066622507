"""Dormand–Prince 5(4) tableau and its quartic dense output, as named constants.

The pair is the one of Dormand & Prince (1980), "A family of embedded Runge-Kutta formulae",
J. Comp. Appl. Math. 6, 19-26, propagated with the 5th-order solution (local extrapolation), error
estimated by the difference to the embedded 4th-order one. FSAL: the last stage is the first stage
of the next step. The dense output is Shampine's (1986) free quartic interpolant
("Some practical Runge-Kutta formulas", Math. Comp. 46, 135-150), as used by scipy's RK45:

    y(t_n + theta h) = y_n + h * sum_{j=0..3} Q_j theta^(j+1),   Q_j = sum_i k_i P[i, j].

Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5-6, describe the step-size control used here.
"""

from __future__ import annotations

C2, C3, C4, C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0

A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0

# 5th-order weights (stage 2 has weight 0; row 7 of the tableau equals these: FSAL).
B1, B3, B4, B5, B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0

# Error weights: (5th-order) - (4th-order) solution, per stage (stage 2 weight 0).
E1, E3, E4, E5, E6, E7 = (
    -71.0 / 57600.0, 71.0 / 16695.0, -71.0 / 1920.0, 17253.0 / 339200.0, -22.0 / 525.0, 1.0 / 40.0,
)

# Dense-output matrix P[i][j] (stage i = 1..7, power j = 1..4); stage 2's row is zero.
P1 = (1.0, -8048581381.0 / 2820520608.0, 8663915743.0 / 2820520608.0, -12715105075.0 / 11282082432.0)
P3 = (0.0, 131558114200.0 / 32700410799.0, -68118460800.0 / 10900136933.0, 87487479700.0 / 32700410799.0)
P4 = (0.0, -1754552775.0 / 470086768.0, 14199869525.0 / 1410260304.0, -10690763975.0 / 1880347072.0)
P5 = (0.0, 127303824393.0 / 49829197408.0, -318862633887.0 / 49829197408.0, 701980252875.0 / 199316789632.0)
P6 = (0.0, -282668133.0 / 205662961.0, 2019193451.0 / 616988883.0, -1453857185.0 / 822651844.0)
P7 = (0.0, 40617522.0 / 29380423.0, -110615467.0 / 29380423.0, 69997945.0 / 29380423.0)

ORDER = 5  # of the propagated solution; the error estimate is O(h^5), the dense output O(h^4) accurate
