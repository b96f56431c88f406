"""Build hook: ship the top-level ``templates/`` inside the wheel as ``polelocus/templates/``.

Named in ``pyproject.toml`` (``[tool.setuptools.cmdclass] build_py``); setuptools loads
this file by path at build time, so it imports nothing of polelocus. The report templates
live at the top of the repository (where a reader looks for them), while
``packages.find`` finds only directories under ``polelocus/``: this ``build_py`` adds
``templates/`` and each of its sub-directories as the packages ``polelocus.templates``,
``polelocus.templates.<sub>``, ... with every file in them as package data (``.gitkeep``
and other dot files left out), so that :func:`importlib.resources.files` finds them in an
installed (non-editable) package. In an editable install the renderer reads the source
tree's ``templates/`` directly.
"""

import os

from setuptools.command.build_py import build_py

SOURCE = "templates"
PACKAGE = "polelocus.templates"


def template_packages(root=SOURCE):
    """``{package name: source directory}`` of ``root`` and its sub-directories."""
    if not os.path.isdir(root):
        return {}
    out = {}
    for here, dirs, _ in os.walk(root):
        dirs[:] = sorted(d for d in dirs if not d.startswith((".", "__")))
        rel = os.path.relpath(here, root)
        name = PACKAGE if rel == "." else f"{PACKAGE}.{rel.replace(os.sep, '.')}"
        out[name] = here
    return out


class BuildPy(build_py):
    """``build_py`` that also builds ``templates/`` as ``polelocus.templates``."""

    def finalize_options(self):
        super().finalize_options()
        extra = template_packages()
        self.packages = list(self.packages or []) + [p for p in extra if p not in
                                                     (self.packages or [])]
        self.package_dir = {**(self.package_dir or {}), **extra}
        self.package_data = {**(self.package_data or {}), **{p: ["*"] for p in extra}}
        self.__dict__.pop("data_files", None)      # recomputed from the new packages
