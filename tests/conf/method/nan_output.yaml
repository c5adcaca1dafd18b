# test-only method (tests/bad_methods.py): claims success, returns NaN
_target_: bad_methods.NaNMethod
name: nan_output
