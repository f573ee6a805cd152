"""Meshcat viewer; the only place that imports meshcat.

Robots, frames, ellipsoids, paths, trajectory animations, static HTML, and planar drawings for
the mobile module.
"""

from .meshcat_viewer import CAMERA_PRESETS, StaticScene, Viewer

__all__ = ["CAMERA_PRESETS", "StaticScene", "Viewer"]
