"""nofall: numerics for an inverted pendulum with dry friction and a horizontally moving pivot.

Conventions: SI units; q [rad] is the angle from the horizontal (q = 0, pi horizontal, pi/2 upright);
p = dq/dt [rad/s]; the pivot acceleration a(t) = xi''(t) [m/s^2]; time t [s].
"""

from nofall.forcing import Forcing
from nofall.model import Pendulum
from nofall.simulation import simulate, simulate_batch
from nofall.solvers.trajectory import BatchResult, Event, Trajectory

__version__ = "0.1.0"

__all__ = ["Pendulum", "Forcing", "simulate", "simulate_batch", "Trajectory", "BatchResult", "Event", "__version__"]
