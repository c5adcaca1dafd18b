# test-only method (tests/bad_methods.py): hangs
_target_: bad_methods.SleepMethod
name: sleep
