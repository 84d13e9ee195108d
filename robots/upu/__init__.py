"""The paper's 4-UPU pouring mechanism: geometry, kinematics, screws, singularity, URDF and
PyBullet model."""
