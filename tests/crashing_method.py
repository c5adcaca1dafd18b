"""A method that dies natively (segmentation fault) inside plan(): exercises the harness's crash path."""

import ctypes

from bad_methods import FakeMethod


class CrashingMethod(FakeMethod):
    def __init__(self, name: str = "crash"):
        super().__init__(name)

    def plan(self, scenario, *, seed: int):
        ctypes.string_at(0)  # reads address 0: SIGSEGV in this process only
