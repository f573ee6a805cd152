"""Hatchling build hook: compiles armkit's optional C kernels.

armkit is pure Python; a few inner loops also exist in C (``KERNELS`` below), each beside the
Python module it speeds up, which keeps its own Python loop as the reference and the fallback.
This hook compiles them with the C compiler Python was built with (``sysconfig``'s ``LDSHARED``,
or ``$CC`` and ``$LDSHARED`` when set). When there is no compiler, or a kernel does not
compile, the build says so and goes on: the package then runs on the Python loops. Set
``ARMKIT_NO_NATIVE=1`` to build without the kernels on purpose.

Editable installs (``pip install -e .``) put the compiled modules next to their sources in
the tree (ignored by git); a wheel carries them and is tagged for this interpreter.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sysconfig
import tempfile
from typing import Any

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

#: Importable name -> C source, relative to the project root.
KERNELS = {
    "armkit.navigation._gridsearch": "armkit/navigation/_gridsearch.c",
    "armkit.ik._closedform": "armkit/ik/_closedform.c",
    "armkit.collision._spheres": "armkit/collision/_spheres.c",
    "armkit.ik._bank": "armkit/ik/_bank.c",
    "armkit.ik._cholesky": "armkit/ik/_cholesky.c",
}

# -ffp-contract=off: no fused multiply-adds, so the C loops round as the Python ones do
CFLAGS = ["-O2", "-fPIC", "-ffp-contract=off", "-Wall", "-Werror=implicit-function-declaration"]


def _command(source: str, target: str) -> list[str]:
    ldshared = os.environ.get("LDSHARED") or sysconfig.get_config_var("LDSHARED") or "cc -shared"
    cmd = shlex.split(ldshared)
    if os.environ.get("CC"):  # the compiler the user asked for, with Python's link flags
        cmd = [*shlex.split(os.environ["CC"]), *cmd[1:]]
    include = sysconfig.get_paths()["include"]
    return [*cmd, *CFLAGS, f"-I{include}", source, "-o", target, "-lm"]


class CustomBuildHook(BuildHookInterface):
    """Compile ``KERNELS`` into the wheel (or next to their sources when editable)."""

    def initialize(self, version: str, build_data: dict[str, Any]) -> None:
        """Compile what compiles; warn about the rest (armkit falls back to Python)."""
        if self.target_name != "wheel" or os.environ.get("ARMKIT_NO_NATIVE"):
            return
        suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
        self._tmp = tempfile.mkdtemp(prefix="armkit-kernels-")
        built = 0
        for name, source in KERNELS.items():
            rel = name.replace(".", "/") + suffix
            editable = version == "editable"
            target = os.path.join(self.root if editable else self._tmp, rel)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            cmd = _command(os.path.join(self.root, source), target)
            try:
                subprocess.run(cmd, check=True, capture_output=True, text=True)
            except (OSError, subprocess.CalledProcessError) as exc:
                detail = getattr(exc, "stderr", "") or str(exc)
                self.app.display_warning(
                    f"armkit: {source} did not compile, {name} falls back to Python "
                    f"({shlex.join(cmd)}): {detail.strip()[:2000]}"
                )
                continue
            if not editable:
                build_data["force_include"][target] = rel
            built += 1
        if built:
            build_data["pure_python"] = False
            build_data["infer_tag"] = True

    def finalize(self, version: str, build_data: dict[str, Any], artifact_path: str) -> None:
        """Remove the temporary build directory."""
        tmp = getattr(self, "_tmp", None)
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
