"""towerbench: STL trajectory planning for fleets of inspection drones, and a benchmark around it."""

__version__ = "0.1.0"
