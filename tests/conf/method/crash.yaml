# test-only method (tests/crashing_method.py): segfaults inside plan()
_target_: crashing_method.CrashingMethod
name: crash
