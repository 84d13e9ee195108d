"""The plant behind the drives besides the physics engine: the liquid (multi-mode slosh) riding
on the world, the level sensors, the carried frame's kinematics, and the plant process of a
two-process run (`host`)."""
