"""The arm's rig folder: the UR5e carrying the water tank (rig.py), its Cartesian envelope
(envelope.py)."""
