"""Where a URDF's meshes may be read from: its own directory and the package directories.

A URDF names its meshes by ``package://pkg/path``, ``file:///abs/path``, an absolute path or
a path relative to the URDF. Pinocchio opens whatever the name resolves to, so a hostile
URDF could make the viewer or the collision model read any file of the machine (and its
error messages would tell whether the file exists). :func:`check_mesh_paths` refuses, before
any file is opened, every name that lexically leaves the allowed directories (``..`` going
above them, an absolute path or ``file://`` URL outside them), unless the caller opts in;
its message is the same whether or not the file exists.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from ..errors import ModelError


def _inside(path: str, roots: Sequence[str]) -> bool:
    p = os.path.normpath(os.path.abspath(path))
    for root in roots:
        r = os.path.normpath(os.path.abspath(root))
        if p == r or p.startswith(r.rstrip(os.sep) + os.sep):
            return True
    return False


def _stays_below(relative: str) -> bool:
    """A relative path that ``..`` never takes above its starting directory."""
    rel = os.path.normpath(relative.replace("\\", "/"))
    return not (os.path.isabs(rel) or rel == ".." or rel.startswith(".." + os.sep))


def check_mesh_paths(meshes: Sequence[str], roots: Sequence[str], allow_outside: bool) -> None:
    """Refuse mesh names that leave ``roots`` (the URDF's directory and the package dirs).

    Raises:
        ModelError: A mesh name that leaves them (the first, with the rule and the opt-in).
    """
    if allow_outside:
        return
    for name in meshes:
        if name.startswith("package://"):
            ok = _stays_below(name[len("package://") :])
        elif name.startswith("file://") or os.path.isabs(name):
            ok = _inside(name[len("file://") :] if name.startswith("file://") else name, roots)
        else:
            ok = _stays_below(name) and bool(roots)
        if not ok:
            raise ModelError(
                f"the mesh {name!r} lies outside the URDF's directory and the package "
                f"directories ({', '.join(map(repr, roots)) or 'none given'}); meshes are read "
                "only from inside them. Pass package_dirs=[...] that contain it, or "
                "allow_meshes_outside=True if you trust this URDF"
            )
