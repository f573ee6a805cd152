"""Estimation: Kalman filter and EKF, localisation, mapping, SLAM, particle filter.

Pure predict/update steps and logging classes, the notes' 1-D exercises, and plots.
"""

from .kalman import (
    EKF,
    KalmanFilter,
    Step,
    check_covariance,
    ekf_predict,
    ekf_update,
    kf_predict,
    uncertainty,
)
from .localization import (
    EKFSLAM,
    DeadReckoning,
    MapBuilding,
    MapLocalization,
    ParticleFilter,
    nees,
)
from .oned import Run1D, dead_reckoning_1d, localization_1d, mapping_1d, slam_1d

__all__ = [
    "EKF",
    "EKFSLAM",
    "DeadReckoning",
    "KalmanFilter",
    "MapBuilding",
    "MapLocalization",
    "ParticleFilter",
    "Run1D",
    "Step",
    "check_covariance",
    "dead_reckoning_1d",
    "ekf_predict",
    "ekf_update",
    "kf_predict",
    "localization_1d",
    "mapping_1d",
    "nees",
    "slam_1d",
    "uncertainty",
]
