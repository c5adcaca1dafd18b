# Fly the plan in still air: RotorPy's rigid-body F450-class quadrotor and SE(3) controller at
# 100 Hz (towerbench/sim). Measures how well a real vehicle follows the plan.
name: nominal
enabled: true
rate_hz: 100.0
disturbances: {}
replanner:
  enabled: false
