"""One rig per robot: what the shared pipeline needs that differs between the arm and the 4-UPU
(the plan of the scenario, the liquid plant riding on the world, the per-cycle samples, the
record and its outputs)."""
