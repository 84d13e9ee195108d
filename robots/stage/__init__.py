"""A one-axis linear stage (a shake table) carrying the sensorised water tank: the rig of most
published sloshing experiments, on the same seam as the arm and the 4-UPU."""
