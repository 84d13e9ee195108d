"""The UR5e verification arm carrying the sensorised water-tank container: kinematics, URDF,
PyBullet world."""
