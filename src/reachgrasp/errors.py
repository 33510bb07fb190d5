"""Project exceptions.

Every error a user can cause (bad file, unknown name, NaN input) is raised as a
subclass of :class:`ReachgraspError`; the CLI prints its message as one line.
"""


class ReachgraspError(Exception):
    """Base class of all reachgrasp errors; the message is one line naming the problem."""


class ModelError(ReachgraspError):
    """A robot, hand or URDF description is missing, malformed or inconsistent."""


class InputError(ReachgraspError):
    """A user-supplied value is invalid (NaN pose, wrong shape, unknown option)."""


class FileFormatError(ReachgraspError):
    """A stored file is corrupt, truncated, of another format or version, or mismatched."""


class MeshError(ReachgraspError):
    """An object mesh cannot be loaded or repaired."""


class ClusterError(ReachgraspError):
    """A Ray cluster cannot be started or reached, or its workers cannot run the tasks."""
