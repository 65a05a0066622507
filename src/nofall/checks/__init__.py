"""Numerical checks of the two properties the paper's Propositions rest on.

- ``uniqueness``  right-uniqueness: inequality (4) sampled, the transversality condition, one solution
  computed by many solvers, and the failure of backward uniqueness.
- ``continuity``  continuous dependence on initial data: eps(delta) curves and the exit map along a curve.

Units: SI; q [rad] from the horizontal (pi/2 upright), p = dq/dt [rad/s], t [s].
"""

from nofall.checks import continuity, uniqueness

__all__ = ["uniqueness", "continuity"]
