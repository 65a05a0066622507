"""Compiled core of the event-driven Filippov solver (numba, nopython, cached).

One trajectory is a sequence of *arcs*: slip arcs with fixed s = sign(p) and sigma = sign(N), on which
the vector field is smooth,

    q' = p,   p' = (a sin q - g cos q)/l - (mu/l) sigma s N,   N = a cos q + g sin q - l p^2,

integrated with Dormand-Prince 5(4), and stick arcs (p = 0, q frozen) that last while the stick margin
m(t) = mu |a cos q + g sin q| - |a sin q - g cos q| stays >= 0. Arcs end at events located on the
dense output: s p = 0 (stop: stick or cross), sigma N = 0 (normal flip), q = 0 / q = pi (exit);
stick arcs end at release, m(t) < 0. The state is carried as scalars (q, p) so that no array is
allocated inside the stepping loop; only the optional recording writes to caller-owned buffers.

The defences against the known pitfalls (docs/solvers.md §3) are marked PITFALL in the code.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from nofall.solvers import _dopri5 as T

# Codes shared with trajectory.py (EVENT_KINDS, STATUSES) and model.py (modes).
EV_CROSS, EV_STICK, EV_RELEASE, EV_FLIP, EV_EXIT_LEFT, EV_EXIT_RIGHT = 0, 1, 2, 3, 4, 5
ST_SURVIVED, ST_EXIT_LEFT, ST_EXIT_RIGHT, ST_FAILED = 0, 1, 2, 3
FAIL_NONE, FAIL_MAX_STEPS, FAIL_MAX_EVENTS, FAIL_STEP_UNDERFLOW, FAIL_NONFINITE, FAIL_BUFFER = 0, 1, 2, 3, 4, 5

C2, C3, C4, C5 = T.C2, T.C3, T.C4, T.C5
A21 = T.A21
A31, A32 = T.A31, T.A32
A41, A42, A43 = T.A41, T.A42, T.A43
A51, A52, A53, A54 = T.A51, T.A52, T.A53, T.A54
A61, A62, A63, A64, A65 = T.A61, T.A62, T.A63, T.A64, T.A65
B1, B3, B4, B5, B6 = T.B1, T.B3, T.B4, T.B5, T.B6
E1, E3, E4, E5, E6, E7 = T.E1, T.E3, T.E4, T.E5, T.E6, T.E7
P10, P11, P12, P13 = T.P1
P31, P32, P33 = T.P3[1], T.P3[2], T.P3[3]
P41, P42, P43 = T.P4[1], T.P4[2], T.P4[3]
P51, P52, P53 = T.P5[1], T.P5[2], T.P5[3]
P61, P62, P63 = T.P6[1], T.P6[2], T.P6[3]
P71, P72, P73 = T.P7[1], T.P7[2], T.P7[3]

SAFETY, FAC_MIN, FAC_MAX = 0.9, 0.2, 10.0
N_SAMPLES = 8  # dense-output samples per step for the sign and minimum tests of s p
BISECT_ITERS = 60  # bisection on [0, 1] in theta: 2^-60 < machine epsilon
STICK_SAMPLES_PER_PERIOD = 64.0  # minima between samples are found from dm/dt sign changes

# Pitfall guards (docs/solvers.md §3), all on by default. Tests switch one off at a time to show that each
# is load-bearing: the same run then fails, loops into the event cap, or loses accuracy.
G_TOUCH = 1  # look for interior minima of s p on the dense output (p touching 0 inside a step)
G_FRESH = 2  # an arc starting on p = 0: skip the root at its start, shrink the first step if needed
G_TANGENCY = 4  # release from stick only when the margin drops below -eta (round-off band)
G_NORMAL = 8  # N = 0 as an event (flip sigma); off: sigma is frozen for the whole arc
G_DIP = 16  # in a stick, look for minima of the margin between samples (short release windows)
G_ALL = 31


@njit(cache=True, inline="always")
def accel(t, off, amp, om, ph):
    """a(t) = off + sum_k amp_k sin(om_k t + ph_k) [m/s^2]."""
    a = off
    for k in range(amp.shape[0]):
        a += amp[k] * math.sin(om[k] * t + ph[k])
    return a


@njit(cache=True, inline="always")
def slip_field(t, q, p, s, sig, l, g, mu, off, amp, om, ph):
    """(q', p', N) on the slip branch (s, sigma)."""
    a = accel(t, off, amp, om, ph)
    sq = math.sin(q)
    cq = math.cos(q)
    n = a * cq + g * sq - l * p * p
    return p, (a * sq - g * cq) / l - (mu / l) * sig * s * n, n


@njit(cache=True, inline="always")
def stick_margin(t, q, g, mu, off, amp, om, ph):
    """m = mu |a cos q + g sin q| - |a sin q - g cos q| [m/s^2]; >= 0 where p = 0 sticks."""
    a = accel(t, off, amp, om, ph)
    sq = math.sin(q)
    cq = math.cos(q)
    return mu * abs(a * cq + g * sq) - abs(a * sq - g * cq)


@njit(cache=True, inline="always")
def frozen_margin(t, sq, cq, g, mu, off, amp, om, ph):
    """(m, dm/dt) at a frozen angle with sin q = sq, cos q = cq [m/s^2, m/s^3].

    dm/dt is one-sided where N0 or lF vanish; a stick arc only evaluates trigonometric functions of
    the forcing phase, since q does not move.
    """
    a = off
    ad = 0.0
    for k in range(amp.shape[0]):
        arg = om[k] * t + ph[k]
        a += amp[k] * math.sin(arg)
        ad += amp[k] * om[k] * math.cos(arg)
    n0 = a * cq + g * sq
    fl = a * sq - g * cq
    sn = 1.0 if n0 > 0.0 else (-1.0 if n0 < 0.0 else 0.0)
    sf = 1.0 if fl > 0.0 else (-1.0 if fl < 0.0 else 0.0)
    return mu * abs(n0) - abs(fl), (mu * sn * cq - sf * sq) * ad


@njit(cache=True)
def release_time(ta, fa, tb, fb, sq, cq, g, mu, off, amp, om, ph):
    """First t in [ta, tb] with m(t) < 0, given m(ta) = fa >= 0 > fb = m(tb).

    Illinois regula falsi on the bracket; returns a time where m < 0 (so sign(F) is defined there).
    """
    if fa < 0.0:
        return ta
    side = 0
    for _ in range(4 * BISECT_ITERS):
        if tb - ta <= 4.0 * 2.220446049250313e-16 * max(abs(ta), abs(tb), 1.0):
            break
        c = (ta * fb - tb * fa) / (fb - fa)
        if not (ta < c < tb):
            c = 0.5 * (ta + tb)
        fc, _ = frozen_margin(c, sq, cq, g, mu, off, amp, om, ph)
        if fc >= 0.0:
            ta, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1
        else:
            tb, fb = c, fc
            if side == -1:
                fa *= 0.5
            side = -1
    return tb


@njit(cache=True, inline="always")
def tangential_l(t, q, g, off, amp, om, ph):
    """l F = a sin q - g cos q (its sign is the direction a state at p = 0 leaves into)."""
    a = accel(t, off, amp, om, ph)
    return a * math.sin(q) - g * math.cos(q)


@njit(cache=True, inline="always")
def normal0(t, q, g, off, amp, om, ph):
    a = accel(t, off, amp, om, ph)
    return a * math.cos(q) + g * math.sin(q)


@njit(cache=True, inline="always")
def poly(y0, h, c0, c1, c2, c3, th):
    """Dense output y(theta) = y0 + h theta (c0 + theta (c1 + theta (c2 + theta c3)))."""
    return y0 + h * th * (c0 + th * (c1 + th * (c2 + th * c3)))


@njit(cache=True, inline="always")
def dpoly(c0, c1, c2, c3, th):
    """d y / d theta divided by h."""
    return c0 + th * (2.0 * c1 + th * (3.0 * c2 + th * 4.0 * c3))


@njit(cache=True)
def bisect_poly_root(y0, h, c0, c1, c2, c3, sgn, lo, hi):
    """First theta in [lo, hi] where sgn*y(theta) <= 0, given sgn*y(lo) > 0 >= sgn*y(hi)."""
    for _ in range(BISECT_ITERS):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if sgn * poly(y0, h, c0, c1, c2, c3, mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return hi


@njit(cache=True)
def bisect_dpoly_root(c0, c1, c2, c3, sgn, lo, hi):
    """theta in [lo, hi] where sgn*y' changes from < 0 to >= 0 (a minimum of sgn*y)."""
    for _ in range(BISECT_ITERS):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if sgn * dpoly(c0, c1, c2, c3, mid) < 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@njit(cache=True, inline="always")
def sig_normal_on_dense(t, h, q0, cq0, cq1, cq2, cq3, p0, cp0, cp1, cp2, cp3, sig, l, g, off, amp, om, ph, th):
    """sigma N at theta on the step's dense output."""
    qm = poly(q0, h, cq0, cq1, cq2, cq3, th)
    pm = poly(p0, h, cp0, cp1, cp2, cp3, th)
    a = accel(t + th * h, off, amp, om, ph)
    return sig * (a * math.cos(qm) + g * math.sin(qm) - l * pm * pm)


@njit(cache=True)
def normal_root(t, h, q0, cq0, cq1, cq2, cq3, p0, cp0, cp1, cp2, cp3, sig, l, g, off, amp, om, ph, a, fa, b, fb):
    """theta in [a, b] where sigma N on the dense output reaches 0 (fa = value at a > 0 >= fb at b).

    Illinois regula falsi (a bracketing method, superlinear): each evaluation costs trigonometric
    functions, so ~10 evaluations instead of bisection's ~50. Returns a theta with sigma N <= 0.
    """
    side = 0
    for _ in range(4 * BISECT_ITERS):
        if b - a <= 4.0 * 2.220446049250313e-16:
            break
        c = (a * fb - b * fa) / (fb - fa)
        if not (a < c < b):
            c = 0.5 * (a + b)
        fc = sig_normal_on_dense(t, h, q0, cq0, cq1, cq2, cq3, p0, cp0, cp1, cp2, cp3, sig, l, g, off, amp, om, ph, c)
        if fc > 0.0:
            a, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1
        else:
            b, fb = c, fc
            if fc == 0.0:
                break
            if side == -1:
                fa *= 0.5
            side = -1
    return b


@njit(cache=True)
def normal_rate(t, q, p, dq, dp, l, g, off, amp, om, ph):
    """dN/dt [m/s^3] along the slip field (dq, dp) = (q', p'), N = a cos q + g sin q - l p^2."""
    a = off
    ad = 0.0
    for k in range(amp.shape[0]):
        arg = om[k] * t + ph[k]
        a += amp[k] * math.sin(arg)
        ad += amp[k] * om[k] * math.cos(arg)
    sq = math.sin(q)
    cq = math.cos(q)
    return ad * cq + (g * cq - a * sq) * dq - 2.0 * l * p * dp


@njit(cache=True, inline="always")
def put4(a, b, c, d, i, va, vb, vc, vd):
    """Write one record (a sample t, q, p, mode or an event t, kind, q, p) at index i."""
    a[i] = va
    b[i] = vb
    c[i] = vc
    d[i] = vd


@njit(cache=True)
def err_norm(eq, ep, q, qn, p, pn, rtol, atol):
    """RMS norm of the error estimate, scaled by atol + rtol max(|y_old|, |y_new|)."""
    sq = atol + rtol * max(abs(q), abs(qn))
    sp = atol + rtol * max(abs(p), abs(pn))
    return math.sqrt(0.5 * ((eq / sq) ** 2 + (ep / sp) ** 2))


@njit(cache=True)
def initial_step(t, q, p, dq, dp, s, sig, direction_h, rtol, atol, l, g, mu, off, amp, om, ph):
    """Hairer-Wanner starting step (Solving ODEs I, §II.4): one extra RHS evaluation."""
    sq_ = atol + rtol * abs(q)
    sp_ = atol + rtol * abs(p)
    d0 = math.sqrt(0.5 * ((q / sq_) ** 2 + (p / sp_) ** 2))
    d1 = math.sqrt(0.5 * ((dq / sq_) ** 2 + (dp / sp_) ** 2))
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, direction_h)
    dq1, dp1, _ = slip_field(t + h0, q + h0 * dq, p + h0 * dp, s, sig, l, g, mu, off, amp, om, ph)
    d2 = math.sqrt(0.5 * (((dq1 - dq) / sq_) ** 2 + ((dp1 - dp) / sp_) ** 2)) / h0
    if max(d1, d2) <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
    return min(100.0 * h0, h1, direction_h)


@njit(cache=True)
def integrate(
    q0, p0, t0, t1, l, g, mu, off, amp, om, ph, lip_a, omega_max,
    rtol, atol, max_step, max_steps, max_events, stop_on_exit, guards, record,
    tb, qb, pb, mb, et, ek, eq_, ep_,
):
    """Integrate one trajectory from (q0, p0) at t0 to t1.

    Returns (status, t, q, p, mode, n_rec, n_ev, n_stick, n_steps, n_rejected, n_rhs, exit_time, fail).
    With ``record`` the samples go to (tb, qb, pb, mb) and the events to (et, ek, eq_, ep_); when a
    buffer fills, the run stops with fail = FAIL_BUFFER and the caller retries with larger buffers.
    """
    cap = tb.shape[0] if record else 0
    ecap = et.shape[0] if record else 0
    n_rec = 0
    n_ev = 0
    n_stick = 0
    n_steps = 0
    n_rej = 0
    n_rhs = 0
    status = ST_SURVIVED
    exit_time = np.nan
    fail = FAIL_NONE
    watch = (q0 >= 0.0) and (q0 <= math.pi)  # boundary events only while the solution is in [0, pi]
    pi = math.pi
    scale = g + abs(off)
    for k in range(amp.shape[0]):
        scale += abs(amp[k])
    eta = 64.0 * 2.220446049250313e-16 * scale * (1.0 + abs(mu))  # round-off band of the margin
    if not (guards & G_TANGENCY):
        eta = 0.0
    t = t0
    q = q0
    p = p0

    # ---- initial mode
    if p > 0.0:
        mode = 1
    elif p < 0.0:
        mode = -1
    else:
        if stick_margin(t, q, g, mu, off, amp, om, ph) >= -eta:
            mode = 0
        else:
            mode = 1 if tangential_l(t, q, g, off, amp, om, ph) > 0.0 else -1
    fresh = p == 0.0  # arc starts on p = 0: s p has a root at the arc's start
    sig = 1.0
    h = -1.0  # no step size yet
    if record:
        put4(tb, qb, pb, mb, 0, t, q, p, mode)
        n_rec = 1

    while t < t1:
        if mode == 0:
            # ---------------- stick arc: q frozen, p = 0, find the release time
            if lip_a == 0.0:
                t = t1  # constant forcing: the margin is constant, the stick is permanent
                break
            lm = (abs(mu) * abs(math.cos(q)) + abs(math.sin(q))) * lip_a  # |dm/dt| <= lm
            dt_s = 2.0 * pi / (omega_max * STICK_SAMPLES_PER_PERIOD)
            released = False
            sq0 = math.sin(q)
            cq0_ = math.cos(q)
            tc = t
            mc, dc = frozen_margin(tc, sq0, cq0_, g, mu, off, amp, om, ph)
            while tc < t1:
                # Rigorous skip: m cannot fall below 0 within mc/lm. Otherwise sample on dt_s and
                # look inside each sample interval for a minimum (a sign change of dm/dt from - to +).
                dt = max(mc / lm, dt_s) if mc > 0.0 else dt_s
                tn = min(tc + dt, t1)
                mn, dn = frozen_margin(tn, sq0, cq0_, g, mu, off, amp, om, ph)
                # PITFALL: tangencies (m touching 0 within round-off, e.g. A = mu g at q = pi/2)
                # would give stick/release cycles that move nothing; only m < -eta releases, and
                # (at a start or a stop) m >= -eta sticks, so the two tests agree.
                if mn < -eta:
                    t = release_time(tc, mc, tn, mn, sq0, cq0_, g, mu, off, amp, om, ph)
                    released = True
                    break
                if (guards & G_DIP) and dt <= dt_s and dc < 0.0 and dn > 0.0:
                    # PITFALL: a release in a dip of m shorter than the sample spacing.
                    lo, hi = tc, tn
                    for _ in range(BISECT_ITERS):
                        mid = 0.5 * (lo + hi)
                        if mid <= lo or mid >= hi:
                            break
                        _, dmid = frozen_margin(mid, sq0, cq0_, g, mu, off, amp, om, ph)
                        if dmid < 0.0:
                            lo = mid
                        else:
                            hi = mid
                    tm = 0.5 * (lo + hi)
                    fm, _ = frozen_margin(tm, sq0, cq0_, g, mu, off, amp, om, ph)
                    if fm < -eta:
                        t = release_time(tc, mc, tm, fm, sq0, cq0_, g, mu, off, amp, om, ph)
                        released = True
                        break
                tc, mc, dc = tn, mn, dn
            if not released:
                t = t1
                break
            mode = 1 if tangential_l(t, q, g, off, amp, om, ph) > 0.0 else -1
            fresh = True
            if record:
                if n_rec >= cap or n_ev >= ecap:
                    fail = FAIL_BUFFER
                    break
                put4(tb, qb, pb, mb, n_rec, t, q, 0.0, 0)
                n_rec += 1
                put4(et, ek, eq_, ep_, n_ev, t, EV_RELEASE, q, 0.0)
            n_ev += 1
            if n_ev >= max_events:
                fail = FAIL_MAX_EVENTS
                break
            continue

        # ---------------- slip arc with s = mode
        s = float(mode)
        n0 = normal0(t, q, g, off, amp, om, ph) - l * p * p
        sig = 1.0 if n0 >= 0.0 else -1.0
        dq, dp, nn = slip_field(t, q, p, s, sig, l, g, mu, off, amp, om, ph)
        n_rhs += 1
        if h <= 0.0:
            h = initial_step(t, q, p, dq, dp, s, sig, min(max_step, t1 - t), rtol, atol, l, g, mu, off, amp, om, ph)
            n_rhs += 1
        arc_done = False
        redo = 0
        while not arc_done:
            if n_steps + n_rej >= max_steps:
                fail = FAIL_MAX_STEPS
                break
            # Relative to t only: events can lie ~1e-15 s after a start (e.g. p0 = 1e-14 under gravity).
            hmin = 16.0 * 2.220446049250313e-16 * abs(t) + 1e-300
            h = min(h, max_step, t1 - t)
            last = h == t1 - t  # this step lands on t1 exactly
            if h < hmin:
                if t1 - t < hmin:  # round-off short of t1
                    t = t1
                    arc_done = True
                    break
                fail = FAIL_STEP_UNDERFLOW
                break
            # -- one Dormand-Prince step (k1 = dq, dp by FSAL)
            k1q, k1p = dq, dp
            k2q, k2p, n2 = slip_field(t + C2 * h, q + h * A21 * k1q, p + h * A21 * k1p, s, sig, l, g, mu, off, amp, om, ph)
            k3q, k3p, n3 = slip_field(t + C3 * h, q + h * (A31 * k1q + A32 * k2q), p + h * (A31 * k1p + A32 * k2p),
                                     s, sig, l, g, mu, off, amp, om, ph)
            k4q, k4p, n4 = slip_field(t + C4 * h, q + h * (A41 * k1q + A42 * k2q + A43 * k3q),
                                     p + h * (A41 * k1p + A42 * k2p + A43 * k3p), s, sig, l, g, mu, off, amp, om, ph)
            k5q, k5p, n5 = slip_field(t + C5 * h, q + h * (A51 * k1q + A52 * k2q + A53 * k3q + A54 * k4q),
                                     p + h * (A51 * k1p + A52 * k2p + A53 * k3p + A54 * k4p),
                                     s, sig, l, g, mu, off, amp, om, ph)
            k6q, k6p, _ = slip_field(t + h, q + h * (A61 * k1q + A62 * k2q + A63 * k3q + A64 * k4q + A65 * k5q),
                                     p + h * (A61 * k1p + A62 * k2p + A63 * k3p + A64 * k4p + A65 * k5p),
                                     s, sig, l, g, mu, off, amp, om, ph)
            qn = q + h * (B1 * k1q + B3 * k3q + B4 * k4q + B5 * k5q + B6 * k6q)
            pn = p + h * (B1 * k1p + B3 * k3p + B4 * k4p + B5 * k5p + B6 * k6p)
            k7q, k7p, nn7 = slip_field(t + h, qn, pn, s, sig, l, g, mu, off, amp, om, ph)
            n_rhs += 6
            erq = h * (E1 * k1q + E3 * k3q + E4 * k4q + E5 * k5q + E6 * k6q + E7 * k7q)
            erp = h * (E1 * k1p + E3 * k3p + E4 * k4p + E5 * k5p + E6 * k6p + E7 * k7p)
            err = err_norm(erq, erp, q, qn, p, pn, rtol, atol)
            if not (math.isfinite(err) and math.isfinite(qn) and math.isfinite(pn)):
                n_rej += 1
                h *= 0.1
                if h < hmin:
                    fail = FAIL_NONFINITE
                    break
                continue
            if err > 1.0:
                n_rej += 1
                h *= max(FAC_MIN, SAFETY * err ** -0.2)
                continue
            # -- accepted (for now): dense-output coefficients
            cq0 = P10 * k1q
            cq1 = P11 * k1q + P31 * k3q + P41 * k4q + P51 * k5q + P61 * k6q + P71 * k7q
            cq2 = P12 * k1q + P32 * k3q + P42 * k4q + P52 * k5q + P62 * k6q + P72 * k7q
            cq3 = P13 * k1q + P33 * k3q + P43 * k4q + P53 * k5q + P63 * k6q + P73 * k7q
            cp0 = P10 * k1p
            cp1 = P11 * k1p + P31 * k3p + P41 * k4p + P51 * k5p + P61 * k6p + P71 * k7p
            cp2 = P12 * k1p + P32 * k3p + P42 * k4p + P52 * k5p + P62 * k6p + P72 * k7p
            cp3 = P13 * k1p + P33 * k3p + P43 * k4p + P53 * k5p + P63 * k6p + P73 * k7p

            # -- s p = 0: sign changes and interior minima on the dense output
            th_p = 2.0
            k_start = 0
            if fresh and (guards & G_FRESH):
                # PITFALL: the arc starts on p = 0, so s p has a root at theta = 0; look for roots
                # only after s p has become positive. If it never does in this step, the true
                # reversal may lie inside it: shrink the step instead of returning the start.
                for k in range(1, N_SAMPLES + 1):
                    if s * poly(p, h, cp0, cp1, cp2, cp3, k / N_SAMPLES) > 0.0:
                        k_start = k
                        break
                if k_start == 0:
                    if h > 64.0 * hmin:
                        n_rej += 1
                        h *= 0.125
                        continue
                    th_p = 1.0  # a departure too short to resolve: treat the step end as a new stop
            if th_p > 1.0:
                prev = k_start / N_SAMPLES
                dprev = s * dpoly(cp0, cp1, cp2, cp3, prev)
                for k in range(k_start + 1, N_SAMPLES + 1):
                    th = k / N_SAMPLES
                    if s * poly(p, h, cp0, cp1, cp2, cp3, th) <= 0.0:
                        th_p = bisect_poly_root(p, h, cp0, cp1, cp2, cp3, s, prev, th)
                        break
                    dth = s * dpoly(cp0, cp1, cp2, cp3, th)
                    # PITFALL: p may touch 0 inside a step and be of sign s at both ends.
                    if (guards & G_TOUCH) and dprev < 0.0 and dth >= 0.0:
                        thm = bisect_dpoly_root(cp0, cp1, cp2, cp3, s, prev, th)
                        if s * poly(p, h, cp0, cp1, cp2, cp3, thm) <= 0.0:
                            th_p = bisect_poly_root(p, h, cp0, cp1, cp2, cp3, s, prev, thm)
                            break
                    prev = th
                    dprev = dth

            # -- exits: q is monotone on a slip arc (q' = p has the sign s), so end values decide
            th_x = 2.0
            x_kind = -1
            if watch:
                if s < 0.0 and qn < 0.0:
                    th_x = 0.0 if q <= 0.0 else bisect_poly_root(q, h, cq0, cq1, cq2, cq3, 1.0, 0.0, 1.0)
                    x_kind = EV_EXIT_LEFT
                elif s > 0.0 and qn > pi:
                    th_x = 0.0 if q >= pi else bisect_poly_root(q - pi, h, cq0, cq1, cq2, cq3, -1.0, 0.0, 1.0)
                    x_kind = EV_EXIT_RIGHT

            # -- normal force sign: sigma N must stay > 0 on the arc (|N| = sigma N there), up to
            # th_o, the first other event (the step is used only that far).
            th_n = 2.0
            th_o = min(th_p, th_x, 1.0)
            if (guards & G_NORMAL) and th_o > 0.0:
                # PITFALL: sigma N can cross 0 twice in one step and have the same sign at both ends,
                # e.g. N = g sin q - l p^2 near q = 0 turns > 0 before a stop and < 0 after it: test
                # sigma N at th_o, not only at the step's end (one extra evaluation per event).
                # PITFALL: the same pair can lie inside a step with no other event (a rotation whose
                # l p^2 grazes a cos q + g sin q). The stages' N values come free with the step, so a
                # stage with sigma N < 0 before th_o gives an earlier bracket end th_e, confirmed on
                # the dense output (an extra evaluation only then: stage states are not on it).
                # A window of sigma N < 0 inside the stage gap theta in (0.3, 0.8) is still missed.
                th_e = th_o
                fo = 1.0
                if min(sig * n2, sig * n3, sig * n4, sig * n5) < 0.0:
                    for k in range(4):
                        if k == 0:
                            ck, fk = C2, sig * n2
                        elif k == 1:
                            ck, fk = C3, sig * n3
                        elif k == 2:
                            ck, fk = C4, sig * n4
                        else:
                            ck, fk = C5, sig * n5
                        if ck >= th_o:
                            break
                        if fk < 0.0:
                            fo = sig_normal_on_dense(t, h, q, cq0, cq1, cq2, cq3, p, cp0, cp1, cp2, cp3,
                                                     sig, l, g, off, amp, om, ph, ck)
                            n_rhs += 1
                            if fo < 0.0:
                                th_e = ck
                                break
                if th_e < th_o:
                    pass  # fo = sigma N < 0 at th_e
                elif th_o == 1.0:
                    fo = sig * nn7
                else:
                    fo = sig_normal_on_dense(t, h, q, cq0, cq1, cq2, cq3, p, cp0, cp1, cp2, cp3,
                                             sig, l, g, off, amp, om, ph, th_o)
                    n_rhs += 1
                if fo < 0.0:
                    lo_n = -1.0
                    f_lo = 0.0
                    if sig * nn > 0.0:
                        lo_n = 0.0
                        f_lo = sig * nn
                    else:
                        # N ~ 0 at the step start (after a flip, or started at N = 0). PITFALL: the
                        # root near th_e may be a second one; look for sigma N > 0 in between first.
                        for k in range(1, N_SAMPLES):
                            thk = th_e * k / N_SAMPLES
                            fk = sig_normal_on_dense(t, h, q, cq0, cq1, cq2, cq3, p, cp0, cp1, cp2, cp3,
                                                     sig, l, g, off, amp, om, ph, thk)
                            n_rhs += 1
                            if fk > 0.0:
                                lo_n = thk
                                f_lo = fk
                                break
                        if lo_n < 0.0:
                            if sig * normal_rate(t, q, p, dq, dp, l, g, off, amp, om, ph) > 0.0 and h > 64.0 * hmin:
                                # right branch, but sigma N > 0 too briefly to see: shrink the step
                                n_rej += 1
                                h *= 0.125
                                continue
                            if redo < 3:
                                # the branch was guessed wrong or N only touched 0: take the other one
                                sig = -sig
                                redo += 1
                                dq, dp, nn = slip_field(t, q, p, s, sig, l, g, mu, off, amp, om, ph)
                                n_rhs += 1
                                continue
                    if lo_n >= 0.0:
                        th_n = normal_root(t, h, q, cq0, cq1, cq2, cq3, p, cp0, cp1, cp2, cp3,
                                           sig, l, g, off, amp, om, ph, lo_n, f_lo, th_e, fo)

            n_steps += 1
            redo = 0
            # next step size from the controller (applies after an event too)
            fac = FAC_MAX if err == 0.0 else min(FAC_MAX, max(FAC_MIN, SAFETY * err ** -0.2))
            th_ev = min(th_n, th_p, th_x)
            if th_ev > 1.0:
                # no event: move to the step's end
                t = t1 if last else t + h
                q = qn
                p = pn
                dq, dp, nn = k7q, k7p, nn7
                fresh = False
                if record:
                    if n_rec >= cap:
                        fail = FAIL_BUFFER
                        break
                    put4(tb, qb, pb, mb, n_rec, t, q, p, mode)
                    n_rec += 1
                h = h * fac
                continue

            # -- an event at theta = th_ev
            te = t + th_ev * h
            qe = poly(q, h, cq0, cq1, cq2, cq3, th_ev)
            pe = poly(p, h, cp0, cp1, cp2, cp3, th_ev)
            # q is monotone on a slip arc; keep the interpolant's round-off from moving it backwards
            # (which could put a stop at q = 0 just outside [0, pi]).
            qe = max(qe, q) if s > 0.0 else min(qe, q)
            if th_ev == th_x:
                kind = x_kind
                qe = 0.0 if kind == EV_EXIT_LEFT else pi
            elif th_ev == th_p:
                pe = 0.0
                if stick_margin(te, qe, g, mu, off, amp, om, ph) >= -eta:
                    kind = EV_STICK
                    new_mode = 0
                else:
                    new_mode = 1 if tangential_l(te, qe, g, off, amp, om, ph) > 0.0 else -1
                    kind = EV_CROSS if new_mode != mode else -1  # touch and go: no mode change
            else:
                kind = EV_FLIP
            if record:
                if n_rec >= cap or n_ev >= ecap:
                    fail = FAIL_BUFFER
                    break
                put4(tb, qb, pb, mb, n_rec, te, qe, pe, mode)
                n_rec += 1
                if kind >= 0:
                    put4(et, ek, eq_, ep_, n_ev, te, kind, qe, pe)
            if kind >= 0:
                n_ev += 1
            t = te
            q = qe
            p = pe
            # the step size carries over to what follows the event: the controller's h was fine here
            if kind == EV_EXIT_LEFT or kind == EV_EXIT_RIGHT:
                if status == ST_SURVIVED:
                    status = ST_EXIT_LEFT if kind == EV_EXIT_LEFT else ST_EXIT_RIGHT
                    exit_time = te
                watch = False
                if stop_on_exit:
                    arc_done = True
                    t1 = te  # stop here
                    break
                dq, dp, nn = slip_field(t, q, p, s, sig, l, g, mu, off, amp, om, ph)
                n_rhs += 1
                fresh = False
            elif kind == EV_FLIP:
                sig = -sig
                dq, dp, nn = slip_field(t, q, p, s, sig, l, g, mu, off, amp, om, ph)
                n_rhs += 1
                fresh = False
            else:  # s p = 0
                if kind == EV_STICK:
                    n_stick += 1
                    mode = 0
                else:
                    mode = new_mode
                fresh = True
                arc_done = True
            if n_ev >= max_events:
                fail = FAIL_MAX_EVENTS
                break
        if fail != FAIL_NONE:
            break
        if stop_on_exit and status != ST_SURVIVED:
            break

    if fail != FAIL_NONE:
        status = ST_FAILED
    elif record and (n_rec == 0 or tb[n_rec - 1] < t):
        if n_rec >= cap:
            fail = FAIL_BUFFER
            status = ST_FAILED
        else:
            put4(tb, qb, pb, mb, n_rec, t, q, p, mode)
            n_rec += 1
    return status, t, q, p, mode, n_rec, n_ev, n_stick, n_steps, n_rej, n_rhs, exit_time, fail


@njit(cache=True, parallel=True)
def integrate_batch(
    q0s, p0s, t0, t1, l, g, mu, off, amp, om, ph, lip_a, omega_max,
    rtol, atol, max_step, max_steps, max_events, stop_on_exit, guards,
    status, t_end, q_end, p_end, mode_end, n_stick, n_events, exit_time, n_steps, fail,
):
    """``integrate`` without recording for every start; results written to the output arrays."""
    dummy = np.empty(1)
    dummyi = np.empty(1, dtype=np.int64)
    for i in prange(q0s.shape[0]):
        r = integrate(
            q0s[i], p0s[i], t0, t1, l, g, mu, off, amp, om, ph, lip_a, omega_max,
            rtol, atol, max_step, max_steps, max_events, stop_on_exit, guards, False,
            dummy, dummy, dummy, dummyi, dummy, dummyi, dummy, dummy,
        )
        status[i] = r[0]
        t_end[i] = r[1]
        q_end[i] = r[2]
        p_end[i] = r[3]
        mode_end[i] = r[4]
        n_events[i] = r[6]
        n_stick[i] = r[7]
        n_steps[i] = r[8]
        exit_time[i] = r[11]
        fail[i] = r[12]
