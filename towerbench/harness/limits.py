"""Bounded input: a config file larger than ``MAX_BYTES``, or one whose YAML aliases expand past ``MAX_NODES``
nodes (an alias bomb: 8 levels of 10 aliases is 10^8 nodes), is refused before it is expanded.

``install()`` makes every YAML file Hydra and OmegaConf load go through these limits (it wraps
OmegaConf's loader). The count follows aliases without expanding them (a node met again costs
its whole size again, computed once), so a bomb is refused in milliseconds.
"""

from __future__ import annotations

import os

import yaml

MAX_BYTES = 16 * 2**20  # 16 MiB: a scenario with thousands of obstacles is far below this
MAX_NODES = 200_000  # the expanded node count of one file; conf/'s largest has a few hundred


class InputTooLarge(ValueError):
    """A config file beyond the size or expansion limits; the message names the file and the limit."""


def _name(stream) -> str:
    return str(getattr(stream, "name", "a YAML string"))


def _check_size(stream) -> None:
    try:
        size = os.fstat(stream.fileno()).st_size
    except (AttributeError, OSError, ValueError):
        size = len(stream) if isinstance(stream, (str, bytes)) else 0
    if size > MAX_BYTES:
        _refuse(f"{_name(stream)}: {size} bytes, more than the {MAX_BYTES} a config file may have")


def expanded_size(node) -> int:
    """Nodes of ``node`` with every alias expanded, counted without expanding them (a cycle counts once)."""
    memo: dict[int, int] = {}

    def size(n) -> int:
        key = id(n)
        if key in memo:
            return memo[key]
        memo[key] = 1
        if isinstance(n, yaml.MappingNode):
            total = 1 + sum(size(k) + size(v) for k, v in n.value)
        elif isinstance(n, yaml.SequenceNode):
            total = 1 + sum(size(v) for v in n.value)
        else:
            total = 1
        memo[key] = total
        return total

    return size(node) if node is not None else 0


def bounded(loader_cls):
    """A subclass of the YAML loader ``loader_cls`` that refuses files beyond the limits."""
    class Bounded(loader_cls):
        def __init__(self, stream):
            _check_size(stream)
            self._tb_name = _name(stream)
            super().__init__(stream)

        def get_single_node(self):
            node = super().get_single_node()
            n = expanded_size(node)
            if n > MAX_NODES:
                _refuse(f"{self._tb_name}: its YAML aliases expand to {n} nodes, more than the {MAX_NODES} a "
                        f"config file may have")
            return node

    Bounded.__name__ = Bounded.__qualname__ = f"Bounded{loader_cls.__name__}"
    return Bounded


_INSTALLED = False
_EXIT: int | None = None  # the CLI's: print the one line and exit with this code (Hydra would print a traceback)


def _refuse(message: str):
    if _EXIT is not None:
        import sys

        print(f"towerbench: error: {message}", file=sys.stderr)
        raise SystemExit(_EXIT)
    raise InputTooLarge(message)


def install(exit_code: int | None = None) -> None:
    """Put every YAML load of OmegaConf (and so of Hydra) under the limits, once per process; with
    ``exit_code`` (the CLI) a refused file ends the process with that code and one line."""
    global _INSTALLED, _EXIT
    if exit_code is not None:
        _EXIT = exit_code
    if _INSTALLED:
        return
    from omegaconf import _utils

    plain = _utils.get_yaml_loader

    def get_yaml_loader():
        return bounded(plain())

    _utils.get_yaml_loader = get_yaml_loader
    _INSTALLED = True
