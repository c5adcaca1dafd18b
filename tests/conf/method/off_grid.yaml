# test-only method (tests/bad_methods.py): a trajectory one sample short of the Ts grid
_target_: bad_methods.OffGridMethod
name: off_grid
