# A planner of your own (examples/waypoints/waypoints.py): straight, smooth legs from target to target.
_target_: waypoints.WaypointPlanner
name: waypoints
dwell_s: 1.5
arrive_at: 0.5
