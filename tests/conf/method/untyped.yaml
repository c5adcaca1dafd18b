# test-only method (tests/bad_methods.py): a number option that nothing checks
_target_: bad_methods.UntypedMethod
name: untyped
height: 1.0
