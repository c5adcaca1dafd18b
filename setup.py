"""What pyproject.toml cannot say: the top-level conf/ goes into the wheel as the package ``towerbench.conf``.

The repository keeps conf/ and paper_figs/ at its top; an installed towerbench finds its configs in
towerbench/conf (towerbench.harness.config.CONF_DIR looks there first, then beside the package).
hydra_plugins holds the Slurm launcher (Hydra loads launchers from that namespace).
"""

import os

from setuptools import find_namespace_packages, find_packages, setup


def conf_packages() -> list[str]:
    """towerbench.conf and one package per folder under conf/ (config groups such as conf/scenario)."""
    out = ["towerbench.conf"]
    for folder, _, _ in sorted(os.walk("conf")):
        rel = os.path.relpath(folder, "conf")
        if rel != ".":
            out.append("towerbench.conf." + rel.replace(os.sep, "."))
    return out


CONF = conf_packages()
# hydra_plugins is a namespace package (no __init__.py: Hydra scans it across installs), which find_packages
# does not see: without it an installed or editable towerbench has no Slurm launcher
setup(packages=find_packages(include=["towerbench", "towerbench.*", "paper_figs", "paper_figs.*"])
      + find_namespace_packages(include=["hydra_plugins", "hydra_plugins.*"]) + CONF,
      package_dir={"towerbench.conf": "conf"},
      package_data={p: ["*.yaml"] for p in CONF})
