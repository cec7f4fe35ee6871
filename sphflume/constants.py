"""Physical constants, each stated once."""

G = 9.81  # gravity (m/s^2), the default of fluid.gravity
KAPPA = 0.41  # von Karman constant of the smooth-wall log law
LOG_B = 5.2  # its additive constant (5.0-5.3 in the literature)
VAN_DRIEST_A = 26.0  # A+ of van Driest's damping, 1 - exp(-y+/A+)
C_MU = 0.09  # k-epsilon constant: equilibrium k = nu_T |S| / C_mu^(1/2)
