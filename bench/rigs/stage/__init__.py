"""The linear stage's rig folder: the shake table carrying the water tank (rig.py)."""
