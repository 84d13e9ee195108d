"""Pendulum slosh model of the paper's section 5.1: parameters (eqs. 20-22), linear (eq. 19) and nonlinear
(eq. 18) dynamics, exact and RK4 integration (DOP853 as the reference), slosh metrics."""

from planner.slosh.excitation import Excitation
from planner.slosh.linear import SloshResponse, discretize, simulate_linear, state_space
from planner.slosh.metrics import peak_abs, residual_amplitude
from planner.slosh.nonlinear import simulate_nonlinear
from planner.slosh.params import (
    G,
    SloshParams,
    container_params,
    cylinder_omega,
    cylinder_zeta,
    eq21_zeta,
    paper_params,
)

__all__ = ["G", "Excitation", "SloshParams", "SloshResponse", "container_params", "cylinder_omega",
           "cylinder_zeta", "discretize", "eq21_zeta", "paper_params", "peak_abs", "residual_amplitude",
           "simulate_linear", "simulate_nonlinear", "state_space"]
