"""Named kinematic errors shared by every robot model, so callers catch one family."""

from __future__ import annotations


class KinematicsError(ValueError):
    """Base of every kinematic failure; the message names the pose or joint and the limit.
    `sample`: the index of the failing sample of a path, when the failure is one of a sampled
    path."""

    def __init__(self, message: str, sample: int | None = None) -> None:
        super().__init__(message)
        self.sample = sample


class UnreachablePoseError(KinematicsError):
    """The pose lies outside the reachable workspace."""


class SingularPoseError(KinematicsError):
    """The pose is at (or within the stated band of) a kinematic singularity."""


class JointLimitError(KinematicsError):
    """Every solution for the pose violates a joint limit."""


class ForwardKinematicsError(KinematicsError):
    """Numerical forward kinematics did not converge within its residual bound."""
