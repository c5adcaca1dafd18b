"""What leaves the house: a checked plan for a drone stack (``mrs``, csv) and sweeps for OMPL's Planner Arena (``ompl``)."""
