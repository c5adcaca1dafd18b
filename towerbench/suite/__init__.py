"""Problem suites as datasets: a spec of variations made into scenario files with a manifest.

A spec (YAML; ``conf/suite/ladder.yaml`` is the committed one) names the suite, its default
instance seeds and its cases. Each case maps variations of the power-line generator
(``towerbench.scenarios.line.LineSpec``: n_drones, targets_per_drone, towers, obstacles,
tightness, homes, T, spacing_m) to a value or a list of values; a case stands for every
combination of its lists, and the suite is every case over every seed::

    name: ladder
    seeds: 0-2
    cases:
      - {n_drones: [1, 2, 4], towers: 1, tightness: [1.25, 2.0]}
      - {n_drones: 32, towers: 4, tightness: 2.0}

``python -m towerbench.suite make SPEC.yaml --out DIR [--seeds A-B]`` writes
``DIR/scenario/<instance>.yaml`` (a plain ``build_scenario`` config: the instance is data, not
a call of the generator) and ``DIR/manifest.json``: the spec, the generator's version, and per
instance its name, seed, variation, the SHA-256 of its YAML file and of the ``scenario.json``
the harness writes for it. An instance that fails validation is listed under ``rejected`` with
its reason. ``towerbench -m suite=DIR method=stl,rrtstar`` (or ``suite=NAME`` for
``conf/suite/NAME.yaml``, or ``suite=SPEC.yaml``) runs a suite as a sweep; a folder whose files do not match its
manifest is refused.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import os
import re
import shutil
import tempfile
from pathlib import Path

import yaml

from towerbench.options import check_fields
from towerbench.scenarios.line import GENERATOR_VERSION, SHORT_NAMES, LineSpec, line_config
from towerbench.scenarios.scenario import ScenarioError, build_scenario

GENERATOR = "towerbench.scenarios.line.tower_line"
VARIATIONS = tuple(f.name for f in dataclasses.fields(LineSpec) if f.name not in ("seed", "n_targets"))
SPEC_KEYS = ("name", "description", "seeds", "cases")
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")


class SuiteError(ValueError):
    """A spec or a suite folder that cannot be used; the message names the key and the value."""


@dataclasses.dataclass(frozen=True)
class Instance:
    name: str
    seed: int
    variation: dict


@dataclasses.dataclass(frozen=True)
class Suite:
    """A suite folder that matches its manifest."""

    root: Path
    name: str
    manifest: dict

    @property
    def names(self) -> list[str]:
        return [i["name"] for i in self.manifest["instances"]]


def parse_seeds(text, key: str = "seeds") -> list[int]:
    """``3``, ``0-9``, ``0,2,5`` or a list: the instance seeds."""
    if isinstance(text, bool):
        raise SuiteError(f"{key} must be seeds such as 0-9 or 0,2,5 (got {text!r})")
    if isinstance(text, int):
        items = [text]
    elif isinstance(text, list):
        items = text
    elif isinstance(text, str) and re.fullmatch(r"\s*\d+\s*-\s*\d+\s*", text):
        a, b = (int(x) for x in text.split("-"))
        if b < a:
            raise SuiteError(f"{key} = {text!r}: the range ends before it starts")
        items = list(range(a, b + 1))
    elif isinstance(text, str) and re.fullmatch(r"\s*\d+(\s*,\s*\d+)*\s*", text):
        items = [int(x) for x in text.split(",")]
    else:
        raise SuiteError(f"{key} must be seeds such as 0-9 or 0,2,5 (got {text!r})")
    if not items or any(isinstance(s, bool) or not isinstance(s, int) or not 0 <= s < 2**32 for s in items):
        raise SuiteError(f"{key} must be seeds 0..2^32-1 such as 0-9 or 0,2,5 (got {text!r})")
    if len(items) > 10_000:
        raise SuiteError(f"{key} = {text!r}: {len(items)} seeds, more than 10000")
    return sorted(set(items))


def read_spec(path: str | os.PathLike) -> dict:
    """A suite spec from YAML, checked: its keys, its name, its seeds, each case's variations and values."""
    p = Path(path)
    try:
        text = p.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise SuiteError(f"suite spec {str(p)!r} cannot be read ({e})") from None
    try:
        spec = yaml.safe_load(text)
    except yaml.YAMLError as e:
        first = str(e).strip().splitlines()[0]
        raise SuiteError(f"suite spec {str(p)!r} is not YAML ({first})") from None
    return check_spec(spec)


def check_spec(spec) -> dict:
    if not isinstance(spec, dict):
        raise SuiteError(f"a suite spec must be a mapping with {', '.join(SPEC_KEYS)} (got {spec!r})")
    for k in spec:
        if k not in SPEC_KEYS:
            raise SuiteError(f"suite spec key {k!r} is unknown; keys: {', '.join(SPEC_KEYS)}")
    name = spec.get("name")
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise SuiteError(f"name must be letters, digits, '_', '.' or '-', at most 64 (got {name!r})")
    parse_seeds(spec.get("seeds", 0))
    cases = spec.get("cases")
    if not isinstance(cases, list) or not cases:
        raise SuiteError(f"cases must be a non-empty list of mappings of variations (got {cases!r})")
    for i, case in enumerate(cases):
        if not isinstance(case, dict) or not case:
            raise SuiteError(f"cases[{i}] must be a mapping of variations to values (got {case!r})")
        for k, vals in case.items():
            if k not in VARIATIONS:
                raise SuiteError(f"cases[{i}].{k}: no such variation; variations: {', '.join(VARIATIONS)}")
            for v in (vals if isinstance(vals, list) else [vals]):
                try:
                    LineSpec(**check_fields(LineSpec, {k: v}, f"cases[{i}]", SuiteError))
                except ScenarioError as e:
                    raise SuiteError(str(e).replace("scenario.", f"cases[{i}].")) from None
            if isinstance(vals, list) and not vals:
                raise SuiteError(f"cases[{i}].{k} is an empty list")
    return spec


def instances(spec: dict, seeds: list[int] | None = None) -> list[Instance]:
    """Every case's combinations over every seed, in spec order; the same instance twice is one."""
    seeds = seeds if seeds is not None else parse_seeds(spec.get("seeds", 0))
    out, seen = [], set()
    for case in spec["cases"]:
        keys = list(case)
        lists = [case[k] if isinstance(case[k], list) else [case[k]] for k in keys]
        for combo in itertools.product(*lists):
            var = dict(zip(keys, combo))
            for seed in seeds:
                name = instance_name(spec["name"], var, seed)
                if name not in seen:
                    seen.add(name)
                    out.append(Instance(name, seed, var))
    return out


def instance_name(suite: str, variation: dict, seed: int) -> str:
    parts = [f"{SHORT_NAMES[k]}{variation[k]:g}" if isinstance(variation[k], float) else f"{SHORT_NAMES[k]}{variation[k]}"
             for k in VARIATIONS if k in variation]
    return "_".join([suite, *parts, f"s{seed}"])


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def scenario_json_sha256(config: dict) -> str:
    """The SHA-256 of the scenario.json the harness writes for this instance config."""
    return scenario_sha256(build_scenario(**{k: v for k, v in config.items() if k not in ("_target_", "suite")}))


def scenario_sha256(scn) -> str:
    """The SHA-256 of a Scenario's scenario.json, byte for byte as the harness writes it."""
    return sha256(scenario_json_bytes(scn))


def scenario_json_bytes(scn) -> bytes:
    return scn.json_text().encode()


def instance_config(suite: str, inst: Instance) -> dict:
    """The instance's scenario config: build_scenario's arguments and the suite's columns (``suite``)."""
    spec = LineSpec(**check_fields(LineSpec, dict(inst.variation, seed=inst.seed), "scenario", ScenarioError))
    cfg = _plain(line_config(spec, inst.name))
    return {"_target_": "towerbench.scenarios.build_scenario", **cfg,
            "suite": {"name": suite, "instance": inst.name, "seed": inst.seed,
                      "variation": {k: inst.variation.get(k, getattr(LineSpec, k, None)) for k in VARIATIONS}}}


def _plain(x):
    """Plain YAML values: numpy's numbers as Python's."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if hasattr(x, "item") and not isinstance(x, (str, bytes)):
        return x.item()
    return x


def make(spec: dict, out: str | os.PathLike, seeds: list[int] | None = None, progress=None) -> dict:
    """Write the suite into ``out`` (a new folder, or one holding this very suite) and return its manifest.

    The folder is written beside ``out`` and renamed into place, so ``out`` is either absent,
    the old suite, or the whole new one. A folder that holds something else is refused.
    """
    from towerbench import __version__

    out = Path(out)
    manifest = {"suite": spec["name"], "generator": GENERATOR, "generator_version": GENERATOR_VERSION,
                "towerbench_version": __version__, "spec": spec,
                "seeds": seeds if seeds is not None else parse_seeds(spec.get("seeds", 0)),
                "instances": [], "rejected": []}
    files: dict[str, bytes] = {}
    todo = instances(spec, manifest["seeds"])
    for k, inst in enumerate(todo):
        if progress:
            progress(k, len(todo), inst.name)
        try:
            cfg = instance_config(spec["name"], inst)
            scn_sha = scenario_json_sha256(cfg)
            cfg["suite"]["scenario_json_sha256"] = scn_sha  # the harness checks each run's scenario.json against it
        except ScenarioError as e:
            manifest["rejected"].append({"name": inst.name, "seed": inst.seed, "variation": inst.variation,
                                         "reason": str(e)})
            continue
        text = (f"# {spec['name']} instance {inst.name}: made by python -m towerbench.suite make "
                f"({GENERATOR} version {GENERATOR_VERSION}); the manifest holds its SHA-256\n").encode()
        text += yaml.safe_dump(cfg, sort_keys=False, default_flow_style=None, width=120).encode()
        rel = f"scenario/{inst.name}.yaml"
        files[rel] = text
        manifest["instances"].append({"name": inst.name, "seed": inst.seed, "variation": cfg["suite"]["variation"],
                                      "file": rel, "yaml_sha256": sha256(text), "scenario_json_sha256": scn_sha})
    if not manifest["instances"]:
        raise SuiteError(f"suite {spec['name']!r}: every instance failed validation; first: "
                         f"{manifest['rejected'][0]['reason'] if manifest['rejected'] else 'none made'}")
    try:
        _write_folder(out, files, manifest)
    except OSError as e:
        raise SuiteError(f"--out {str(out)!r} cannot be written ({e}); nothing written") from None
    return manifest


def _write_folder(out: Path, files: dict[str, bytes], manifest: dict) -> None:
    body = (json.dumps(manifest, indent=1) + "\n").encode()
    if out.exists():
        old = out / "manifest.json"
        if not old.is_file():
            raise SuiteError(f"--out {str(out)!r} exists and is no suite folder (no manifest.json); nothing written")
        if old.read_bytes() == body:
            return
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        for rel, data in files.items():
            (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
            (tmp / rel).write_bytes(data)
        (tmp / "manifest.json").write_bytes(body)
        if out.exists():  # a suite folder of an older spec: swap it out, then remove it
            trash = Path(tempfile.mkdtemp(prefix=f".{out.name}.old.", dir=out.parent))
            os.rename(out, trash / out.name)
            os.rename(tmp, out)
            shutil.rmtree(trash, ignore_errors=True)
        else:
            os.rename(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def load(root: str | os.PathLike) -> Suite:
    """A suite folder, checked against its manifest: every listed file present with its SHA-256, no others."""
    root = Path(root)
    if root.is_file():
        raise SuiteError(f"suite={root} is a file, not a suite folder (a spec? python -m towerbench.suite make "
                         f"{root} --out DIR)")
    mf = root / "manifest.json"
    try:
        manifest = json.loads(mf.read_text())
        entries = manifest["instances"]
        name = manifest["suite"]
        listed = {e["file"]: e["yaml_sha256"] for e in entries}
    except FileNotFoundError:
        raise SuiteError(f"suite={root}: no manifest.json (make one with python -m towerbench.suite make)") from None
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise SuiteError(f"suite={root}: manifest.json is damaged ({type(e).__name__}: {e})") from None
    present = {str(p.relative_to(root)) for p in (root / "scenario").glob("*.yaml")} if (root / "scenario").is_dir() \
        else set()
    for rel in sorted(present - set(listed)):
        raise SuiteError(f"suite={root}: {rel} is not in manifest.json; the folder does not match its manifest")
    for rel, digest in listed.items():
        p = root / rel
        if not p.is_file():
            raise SuiteError(f"suite={root}: {rel} is listed in manifest.json but missing")
        if sha256(p.read_bytes()) != digest:
            raise SuiteError(f"suite={root}: {rel} does not match its SHA-256 in manifest.json (edited or damaged)")
    return Suite(root, str(name), manifest)


def spec_path(name: str, conf_dir: str | os.PathLike) -> Path | None:
    p = Path(conf_dir) / "suite" / f"{name}.yaml"
    return p if _NAME.fullmatch(name) and p.is_file() else None


def resolve(arg: str, runs_dir: str, conf_dir: str | os.PathLike) -> Suite:
    """``suite=`` of the command line: a folder made by ``make``; or a spec, by its name in conf/suite or as a
    YAML file, made under ``runs_dir/suites/<its name>`` (again only when the spec changed)."""
    p = Path(arg).expanduser()
    if (p / "manifest.json").is_file() or (p.is_dir() and not spec_path(arg, conf_dir)):
        return load(p)
    spec_file = p if p.is_file() and p.suffix in (".yaml", ".yml") else spec_path(arg, conf_dir)
    if spec_file is None:
        from difflib import get_close_matches

        names = sorted(f.stem for f in (Path(conf_dir) / "suite").glob("*.yaml"))
        near = get_close_matches(arg, names, n=2, cutoff=0.6)
        hint = f" (did you mean {' or '.join(near)}?)" if near else ""
        raise SuiteError(f"suite={arg}: no such suite{hint}; give a folder made by python -m towerbench.suite make, "
                         f"a spec file, or one of: {', '.join(names) or 'none'}")
    spec = read_spec(spec_file)
    target = Path(runs_dir) / "suites" / spec["name"]
    if (target / "manifest.json").is_file():
        suite = load(target)
        m = suite.manifest
        if m.get("spec") == spec and m.get("generator_version") == GENERATOR_VERSION and \
                m.get("seeds") == parse_seeds(spec.get("seeds", 0)):
            return suite
    make(spec, target)
    return load(target)
