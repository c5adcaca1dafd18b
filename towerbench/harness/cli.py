"""What the ``towerbench`` command says of itself: its help, its version, and one-line errors with "did you mean".

The help is built from the configs themselves (each option of a config group is a YAML file in
``CONF_DIR/<group>``; its description is the file's first comment sentence), so a new method or
scenario file appears in ``towerbench --help`` without editing this module.
"""

from __future__ import annotations

import contextlib
import difflib
import os
import re
from pathlib import Path

from towerbench.harness.config import CONF_DIR

# the config groups a user picks from, in the order the help lists them
GROUPS = ("scenario", "method", "flight", "experiment", "suite")

COMMON = (
    ("seed=N", "the run's seed, 0..2^32-1 (seeds the initial guess, RRT*'s sampler, gusts and pushes)"),
    ("runs_dir=DIR", "where run directories go (default runs)"),
    ("force=true", "repeat a run that runs_dir already holds with the same config"),
    ("scenario.params.T=45", "any scenario, method or flight key, dotted (method.max_iter=500)"),
    ("harness.timeout_s=600", "kill a run that takes longer: a timeout row (default 3600)"),
    ("-m a=x,y b=z", "a sweep over every combination; hydra/launcher=joblib (parallel) or slurm"),
    ("-m suite=DIR", "every instance of a suite folder (python -m towerbench.suite make SPEC --out DIR)"),
)

EXIT_CODES = (
    (0, "the plan passed every check (a sweep: it finished)"),
    (1, "the run could not be written (a full disk); what was on disk is unchanged"),
    (2, "bad input: one line naming the key and the value; nothing written"),
    (3, "the run finished and wrote its row, but the plan is not a checked solution"),
    (4, "a Slurm sweep: Slurm ended some jobs without their result"),
    (130, "interrupted (Ctrl-C); 143 stopped by SIGTERM. Finished runs are kept"),
)


def options(group: str, conf_dir: str | os.PathLike = CONF_DIR) -> dict[str, str]:
    """{option: one-line description} of a config group (``scenario``: one entry per conf/scenario/*.yaml)."""
    folder = Path(conf_dir) / group
    if not folder.is_dir():
        return {}
    return {f.stem: describe(f) for f in sorted(folder.glob("*.yaml"))}


# a full stop after these is an abbreviation, not the end of the sentence
_ABBREVIATIONS = ("al", "Fig", "Figs", "eq", "Eq", "Sec", "e.g", "i.e", "vs", "cf", "Tab", "No")
_END = re.compile(r"(?<=[.:])(\s|$)")


def describe(path: Path) -> str:
    """A config file's first comment sentence (after ``# @package``), on one line."""
    words = []
    for line in path.read_text().splitlines():
        s = line.strip()
        if not s.startswith("#"):
            if words:
                break
            continue
        s = s.lstrip("#").strip()
        if s.startswith("@package"):
            continue
        if not s and words:
            break
        words.append(s)
    text = " ".join(words)
    for m in _END.finditer(text):
        head = text[:m.start()]
        last = re.split(r"[\s(]", head[:-1])[-1] if head else ""
        if head.endswith(":") or (last not in _ABBREVIATIONS and not re.fullmatch(r"[A-Z]", last)):
            text = head
            break
    text = text.rstrip(":.")
    if text.count("(") > text.count(")"):  # the sentence went on past the line: drop the open aside
        text = text[:text.rfind("(")].rstrip()
    return text if len(text) <= 110 else text[:107].rstrip() + "..."


def help_text(conf_dir: str | os.PathLike = CONF_DIR) -> str:
    from towerbench import __version__

    out = [f"towerbench {__version__}: plan drone-fleet missions from STL and benchmark the planners",
           "",
           "usage: towerbench [group=option ...] [key=value ...]      one run",
           "       towerbench -m group=a,b [key=x,y ...]              a sweep over every combination",
           "       towerbench --help | --version",
           "",
           "example: towerbench scenario=power_tower_2d4t method=stl seed=0"]
    for group in GROUPS:
        opts = options(group, conf_dir)
        if not opts:
            continue
        default = _default(group, conf_dir)
        out += ["", f"{group}=" + ("  (default " + default + ")" if default else "")]
        width = max(len(k) for k in opts)
        out += [f"  {k:<{width}}  {v}" for k, v in opts.items()]
    width = max(len(k) for k, _ in COMMON)
    out += ["", "common overrides:"] + [f"  {k:<{width}}  {v}" for k, v in COMMON]
    out += ["", "exit codes:"] + [f"  {c:>3}  {v}" for c, v in EXIT_CODES]
    out += ["", "A run is runs_dir/<scenario>/<method>/seed<seed>-<config hash>; the same config is not run twice.",
            "python -m towerbench.locate ARGS prints where; python -m towerbench.collect gathers runs into tables;",
            "python -m towerbench.report ROWS writes a page of any sweep; python -m towerbench.check_method",
            "method=NAME checks that a planner of your own keeps the contract.",
            "Docs: the README, and the site make docs builds from docs/ (mkdocs.yml)."]
    return "\n".join(out)


def _default(group: str, conf_dir) -> str:
    text = (Path(conf_dir) / "config.yaml").read_text()
    m = re.search(rf"^\s*-\s*{group}:\s*([\w.-]+)", text, re.M)
    return m.group(1) if m and m.group(1) != "null" else ""


def version_text() -> str:
    from importlib.metadata import PackageNotFoundError, version

    from towerbench import __version__

    parts = [f"towerbench {__version__}"]
    for dist in ("casadi", "ompl", "highspy"):
        try:
            parts.append(f"{dist} {version(dist)}")
        except PackageNotFoundError:
            parts.append(f"{dist} (not installed)")
    return ", ".join(parts)


def did_you_mean(word: str, choices) -> str:
    """`` (did you mean a or b?)`` for the nearest of ``choices``, or ``""`` when none is near."""
    near = difflib.get_close_matches(word, list(choices), n=3, cutoff=0.6)
    if not near:
        return ""
    return " (did you mean " + " or ".join(near) + "?)"


def explain(exc: BaseException, argv: list[str]) -> str:
    """One line for a Hydra composition error: what was not found, the key or the value, and the nearest names."""
    from hydra.errors import MissingConfigException, OverrideParseException

    first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    if isinstance(exc, OverrideParseException):
        bad = getattr(exc, "override", None) or _unparsable(argv) or "an argument"
        why = next((ln for ln in str(exc).splitlines() if ln and not ln.startswith(("Error parsing", "See "))), first)
        return (f"{bad}: Hydra cannot read this override ({why}); quote a value that holds brackets, parentheses, "
                f"commas or spaces, the quotes inside the shell's: 'scenario.mission.reach_tr1=\"F[0,11](in(tr1))\"'")
    m = re.match(r"Ambiguous value for argument '([^']+)'", first)
    if m:
        arg = m.group(1)
        key, _, value = arg.partition("=")
        return (f"{arg}: several values in one run; to sweep over them: towerbench -m {arg}; a list: {key}=[{value}]; "
                f"text: {key}='{value}'")
    if isinstance(exc, MissingConfigException) and exc.missing_cfg_file and "/" in exc.missing_cfg_file:
        group, name = exc.missing_cfg_file.rsplit("/", 1)
        available = list(exc.options or []) or list(options(group))
        return (f"{group}={name}: no such {group}{did_you_mean(name, available)}; "
                f"options: {', '.join(sorted(available)) or 'none'}")
    m = re.search(r"Could not override '([^']+)'", first) or re.search(r"Key '([^']+)' is not in struct", first)
    if m:
        key = m.group(1)
        parent, _, leaf = key.rpartition(".")
        known = _keys_at(parent, [a for a in argv if not a.split("=", 1)[0].lstrip("+~") == key])
        hint = did_you_mean(leaf, known) if known else ""
        where = f"under {parent}" if parent else "at the top"
        if parent == "scenario.mission" and not known:  # a generated mission: nothing in the config to override
            return (f"{key}: no such key {where}: this scenario's mission is generated from its targets and homes, "
                    f"not written in its config; a mission of one's own is written whole and replaces it: "
                    f"+scenario.mission.NAME=\"FORMULA\" for every part (towerbench.api.scenario(...).mission_text "
                    f"lists the generated parts), or towerbench.api.plan(..., mission=...)")
        return f"{key}: no such key {where}{hint}" + ("" if hint else f"; keys {where}: {', '.join(sorted(known))}"
                                                      if known else "")
    return first


def _unparsable(argv: list[str]) -> str | None:
    """The first argument Hydra's override parser refuses, or None."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import OverrideParseException

    parser = OverridesParser.create()
    for a in argv:
        if a.startswith("-"):
            continue
        try:
            parser.parse_overrides([a])
        except OverrideParseException:
            return a
    return None


def _keys_at(parent: str, argv: list[str]) -> list[str]:
    """The keys of the config node ``parent`` (dotted; "" the top) composed from ``argv``, or [] if it does not compose."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from omegaconf import DictConfig, OmegaConf

    args = [a for a in argv if "=" in a and "," not in a.split("=", 1)[1] and not a.startswith(("-", "hydra.", "hydra/"))]
    try:
        GlobalHydra.instance().clear()
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            cfg = compose(config_name="config", overrides=args)
        node = OmegaConf.select(cfg, parent) if parent else cfg
        return [str(k) for k in node.keys()] if isinstance(node, DictConfig) else []
    except Exception:  # a second error in the same arguments: the first one is what the user gets told
        return []


def expand_suite(argv: list[str], conf_dir: str | os.PathLike = CONF_DIR) -> list[str]:
    """``suite=DIR_OR_NAME [scenario=a,b]``: the suite's instances as ``scenario=...`` with the folder on Hydra's search path.

    The suite folder is checked against its manifest first (``towerbench.suite``); a name is a
    spec in conf/suite, made under ``runs_dir/suites/NAME``. Raises SuiteError naming the value.
    """
    from towerbench.suite import SuiteError, resolve

    picks = [a for a in argv if a.split("=", 1)[0].lstrip("+") == "suite" and "=" in a]
    if not picks:
        return argv
    if len(picks) > 1 or "," in picks[0].split("=", 1)[1]:
        raise SuiteError(f"suite: one suite at a time (got {' '.join(picks)})")
    value = picks[0].split("=", 1)[1].strip()
    if not value:
        raise SuiteError("suite= needs a folder made by python -m towerbench.suite make, or a name in conf/suite")
    runs = next((a.split("=", 1)[1] for a in argv if a.startswith("runs_dir=")), "runs")
    suite = resolve(value, runs, conf_dir)
    chosen = next((a.split("=", 1)[1] for a in argv if a.split("=", 1)[0] == "scenario"), None)
    names = suite.names
    if chosen is not None:
        wanted = [s.strip() for s in chosen.split(",") if s.strip()]
        for w in wanted:
            if w not in names:
                raise SuiteError(f"scenario={w}: no such instance in suite {suite.name}{did_you_mean(w, names)}; "
                                 f"{len(names)} instances, listed in {suite.root / 'manifest.json'}")
        names = wanted
    if len(names) > 1 and not any(a in ("-m", "--multirun") for a in argv):
        raise SuiteError(f"suite={value} has {len(names)} instances: a suite runs as a sweep (add -m), "
                         f"or pick one with scenario=NAME")
    paths = [f"file://{Path(suite.root).resolve()}"]
    rest = []
    for a in argv:
        key = a.split("=", 1)[0]
        if a in picks or key == "scenario":
            continue
        if key == "hydra.searchpath":
            paths = [p.strip() for p in a.split("=", 1)[1].strip().strip("[]").split(",") if p.strip()] + paths
            continue
        rest.append(a)
    return rest + [f"scenario={','.join(names)}", f"hydra.searchpath=[{','.join(paths)}]"]


@contextlib.contextmanager
def composed_once(argv: list[str]):
    """A run without ``-m`` composes its config once, not twice, while inside this block.

    Hydra's ``hydra.main`` composes the whole config to learn ``hydra.mode`` (``Hydra.get_mode``, a multirun
    compose) and then composes it again to run it: about a quarter of a second each, the larger part of a
    cached run's time. Here ``get_mode`` composes the config as the run will (run mode, the same overrides)
    and the run is handed that config. A config that does not compose that way (a sweep value such as
    ``seed=0,1`` without ``-m``, a missing group) is left to Hydra's own ``get_mode``, so its error is
    Hydra's. An experiment whose config sets ``hydra.mode: MULTIRUN`` still sweeps. The one difference in
    what the run sees: Hydra records ``hydra.mode=RUN`` among ``hydra.overrides.hydra`` when it had to add
    it; here the mode is ``RUN`` without that entry (towerbench writes no Hydra output directory, so
    nothing reads it). ``tests/harness/test_cli_compose.py`` compares the two ways' configs.
    """
    try:
        from hydra._internal.hydra import Hydra
        from hydra.types import RunMode
    except ImportError:  # another Hydra: its own way
        yield
        return
    if any(a in ("-m", "--multirun") for a in argv) or not callable(getattr(Hydra, "get_mode", None)):
        yield
        return
    hydras_get_mode = Hydra.get_mode

    def get_mode(self, config_name, overrides):
        loader = self.config_loader
        key = (config_name, tuple(overrides), RunMode.RUN)
        try:
            cfg = loader.load_configuration(config_name=config_name, overrides=list(overrides),
                                            run_mode=RunMode.RUN)
        except Exception:
            return hydras_get_mode(self, config_name, overrides)
        mode = cfg.hydra.mode
        if mode is not None and mode != RunMode.RUN:  # an experiment's sweep: Hydra composes it as a multirun
            return mode
        loads = loader.load_configuration

        def load_once(config_name, overrides, run_mode, from_shell=True, validate_sweep_overrides=True):
            del loader.load_configuration  # one use: the class's method again
            if (config_name, tuple(overrides), run_mode) == key and from_shell and validate_sweep_overrides:
                return cfg
            return loads(config_name=config_name, overrides=overrides, run_mode=run_mode, from_shell=from_shell,
                         validate_sweep_overrides=validate_sweep_overrides)

        loader.load_configuration = load_once
        return RunMode.RUN

    Hydra.get_mode = get_mode
    try:
        yield
    finally:
        Hydra.get_mode = hydras_get_mode
