"""Path planning of the paper's secs. 3-4: standard PSO and GA-IPSO with the angle and distance
observers, and certified optima (tangent-arc-tangent, lattice Dijkstra) to measure them against.
SI inside (m, rad)."""
