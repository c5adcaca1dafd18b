# test-only method (tests/bad_methods.py): holds every drone at its start after nap_s seconds
_target_: bad_methods.SlowHoverMethod
name: slow_hover
nap_s: 20.0
