"""The spherical inverted pendulum with a horizontally moving pivot and dry friction (docs/sphere.md).

Layer: above ``nofall.solvers`` (it reuses the planar solver's Dormand–Prince tableau and dense
output), below ``nofall.science``.
"""

from nofall.sphere.model import PivotForcing, SphericalPendulum, rest_state
from nofall.sphere.periodic import SpherePeriodicOrbit, find_periodic_sphere
from nofall.sphere.solve import SphereTrajectory, simulate_sphere, simulate_sphere_batch
from nofall.sphere.wazewski import SphereWazewski, wazewski_sphere
from nofall.sphere.winding import SphereExitMap, exit_map

__all__ = ["PivotForcing", "SphereExitMap", "SpherePeriodicOrbit", "SphereTrajectory", "SphereWazewski",
           "SphericalPendulum", "exit_map", "find_periodic_sphere", "rest_state", "simulate_sphere",
           "simulate_sphere_batch", "wazewski_sphere"]
