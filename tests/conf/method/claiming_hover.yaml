# test-only method (tests/bad_methods.py): holds every drone at its start and claims robustness 0.75, gap 0.125
_target_: bad_methods.ClaimingHoverMethod
name: claiming_hover
