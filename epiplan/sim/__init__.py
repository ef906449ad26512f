"""The simulated world (shapely geometry, unicycle motion, lidar): the ``planner`` extra.

Without it, importing this package raises :class:`~epiplan.errors.MissingExtraError`
naming the extra to install.
"""

from epiplan.extras import require

require("shapely", "planner", "epiplan.sim")
