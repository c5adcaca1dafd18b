# test-only method (tests/bad_methods.py): a random offset drawn without the seed
_target_: bad_methods.UnseededMethod
name: unseeded
