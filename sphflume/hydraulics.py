"""Uniform open-channel flow: the laminar profile eq. (20), the smooth-bed power law
eq. (21), the smooth-wall log law, and development lengths."""

import math

import numpy as np

from .constants import KAPPA, LOG_B


def laminar_profile(y, depth, u_max):
    """Eq. (20): U / U_max = 2 [y/d - (y/d)^2 / 2], U_max = g S0 d^2 / (2 nu0)."""
    eta = np.clip(np.asarray(y) / depth, 0.0, 1.0)
    return u_max * 2.0 * (eta - 0.5 * eta ** 2)


def power_law_profile(y, depth, u_max, m=6.0):
    """Eq. (21): U / U_max = (y/d)^(1/m); m = 6 for a smooth bed (Cheng 2007)."""
    eta = np.clip(np.asarray(y, float) / depth, 0.0, 1.0)
    return u_max * eta ** (1.0 / m)


def log_law_profile(y, u_star, nu, kappa=KAPPA, b=LOG_B):
    """Smooth-wall law of the wall in wall units: u+ = y+ in the viscous sublayer,
    u+ = ln(y+)/kappa + B above the crossing of the two (y+ = 11.1 for kappa = 0.41,
    B = 5.2), u* = sqrt(g d S0)."""
    yp = np.maximum(np.asarray(y, float) * u_star / nu, 1e-12)
    return u_star * np.maximum(np.minimum(yp, np.log(yp) / kappa + b), 0.0)


def hydrostatic(y, surface, rho0, g):
    """rho0 g (surface - y) below the surface, 0 above."""
    return rho0 * g * np.maximum(surface - np.asarray(y), 0.0)


def laminar_shape(eta):
    """u / U_mean of the eq. (20) profile at eta = y/d (clipped to [0, 1]):
    1.5 (2 eta - eta^2), whose depth average is 1."""
    e = np.clip(eta, 0.0, 1.0)
    return 1.5 * (2.0 * e - e * e)


def development_length(depth, u_mean, nu):
    """Laminar development length of a free-surface channel of depth d, taken as a
    plane channel of height H = 2d (Durst et al. 2005, J. Fluids Eng. 127):
    L/H = [0.631^1.6 + (0.0442 Re_H)^1.6]^(1/1.6), Re_H = U_mean H / nu."""
    H = 2 * depth
    re = u_mean * H / nu
    return H * (0.631 ** 1.6 + (0.0442 * re) ** 1.6) ** (1 / 1.6)


def turbulent_development_length(depth, u_mean, nu):
    """Turbulent development length, from the pipe-flow estimate L/D = 4.4 Re_D^(1/6)
    (White, Fluid Mechanics, eq. 6.6) with the hydraulic diameter D = 4 d of a wide
    open channel: about 150 d at Re ~ 1e5-1e6 (measured open-channel values,
    e.g. Kirkgoz & Ardiclioglu 1997, are 50-100 d)."""
    D = 4 * depth
    return D * 4.4 * max(u_mean * D / nu, 1.0) ** (1 / 6)


def log_law_mean(depth, u_star, nu):
    """Depth mean of the smooth-wall log law u = u* [ln(y u*/nu)/kappa + B]:
    u* [(ln(d u*/nu) - 1)/kappa + B]."""
    return u_star * ((math.log(max(depth * u_star / nu, 1.0)) - 1.0) / KAPPA + LOG_B)
