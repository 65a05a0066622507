"""The survivor classes' names, shared by the planar (``nofall.science.survivors``) and the spherical
(``nofall.sphere.wazewski``) shooting; what each one shows is documented in ``nofall.science.survivors``."""

CLASSES = ("permanent_equilibrium", "periodic", "boundary", "finite_horizon", "none")
#: Largest |P(x) - x| of the stroboscopic map accepted as a numerically closed orbit (both shootings).
PERIODIC_RESIDUAL = 1e-10
#: Largest motion (max |u(t) - u0| over a period, unit sphere) of a spherical closed orbit counted as a near-rest:
#: a rest on the edge of the all-time stick set, released and re-stuck by round-off once a period.
NEAR_REST_MOTION = 1e-8
