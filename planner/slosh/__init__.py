"""Pendulum slosh model of the paper's section 5.1: parameters (eqs. 20-22, `params`), linear
(eq. 19, `linear`) and nonlinear (eq. 18, `nonlinear`) dynamics, exact and RK4 integration
(DOP853 as the reference), slosh metrics (`metrics`). Import from the modules: a run loads only
what it uses."""
