"""A method that dies natively (segmentation fault) inside plan(): exercises the harness's crash path."""

import ctypes


class CrashingMethod:
    def __init__(self, name: str = "crash"):
        self.name = name

    def validate(self, scenario):
        pass

    def plan(self, scenario, *, seed: int):
        ctypes.string_at(0)  # reads address 0: SIGSEGV in this process only
