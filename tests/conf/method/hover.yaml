# test-only method (tests/bad_methods.py): ignores its seed, holds every drone at its start
_target_: bad_methods.HoverMethod
name: hover
