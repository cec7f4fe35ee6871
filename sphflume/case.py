"""A case is a TOML file validated into a typed, frozen object.

Every field is declared once below, with its unit, default and allowed range;
the README's field table and every error message come from these declarations.
Fields whose default is None are derived from the others (see `resolve`).
"""

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

G = 9.81


class CaseError(ValueError):
    """Bad input: names the field, its value, and what is allowed."""

    def __init__(self, key, value, allowed):
        # one line whatever the input holds: odd keys are quoted, long values cut
        key = key if key.isprintable() else repr(key)
        text = repr(value)
        text = text if len(text) <= 80 else text[:77] + "..."
        allowed = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(allowed))
        self.key, self.value, self.allowed = key, value, allowed
        super().__init__(f"{key} = {text}: {allowed}")


def F(default, doc, unit="", lo=None, hi=None, choices=None, lo_open=False, kind=None):
    """A case field: default, documentation, unit and allowed values."""
    meta = dict(doc=doc, unit=unit, lo=lo, hi=hi, choices=choices, lo_open=lo_open, kind=kind)
    if isinstance(default, list):
        return field(default_factory=lambda: list(default), metadata=meta)
    return field(default=default, metadata=meta)


@dataclass(frozen=True)
class CaseInfo:
    name: str = F("case", "case name; also the default output folder results/<name>")
    description: str = F("", "free text")


@dataclass(frozen=True)
class Flume:
    type: str = F("channel", "'channel': inflow piston upstream, open outflow downstream; "
                  "'tank': closed box, walls on three sides", choices=("channel", "tank"))
    length: float | None = F(None, "length from the inflow threshold x_in = 0 to the outflow "
                             "x_out (channel) or between the walls (tank); default: the "
                             "estimated development length (laminar, or turbulent with a "
                             "turbulence model) plus measured_length",
                             "m", lo=0.0, hi=100.0, lo_open=True, kind=float)
    height: float = F(0.5, "height of the walls above the bed", "m", lo=0.0, hi=20.0, lo_open=True)
    slope: float = F(0.0, "bed slope S0 = tan(theta); enters as g = 9.81 (sin theta, -cos theta)",
                     "-", lo=-0.2, hi=0.2)
    measured_length: float = F(1.2, "length of the measured section after the development zone "
                               "(the paper's 1.2 m)", "m", lo=0.0, lo_open=True)
    bed: list = F([], "optional bed polyline [[x, y], ...] in the flume frame (x increasing, "
                  "flat at the inflow); empty: flat bed y = 0", "m", kind=list)


@dataclass(frozen=True)
class Fluid:
    rho0: float = F(1000.0, "reference density", "kg/m^3", lo=1.0, hi=1e5)
    nu: float = F(1e-6, "kinematic viscosity nu0", "m^2/s", lo=0.0, hi=10.0, lo_open=True)
    gravity: float = F(G, "magnitude of gravity", "m/s^2", lo=0.0, hi=100.0, lo_open=True)


@dataclass(frozen=True)
class Flow:
    depth: float = F(0.1, "inflow depth d (tank: water depth)", "m", lo=0.0, lo_open=True)
    feed_velocity: float | None = F(None, "piston velocity U_feed (depth-averaged inflow); default: "
                                    "the mean velocity of eq. (20), 2/3 U_max, or with a "
                                    "turbulence model the depth mean of the smooth-wall log law, "
                                    "u* [(ln(d u*/nu) - 1)/kappa + B], u* = sqrt(g d S0)", "m/s", lo=0.0,
                                    hi=50.0, kind=float)
    start: str = F("plug", "initial state: 'plug' (the flume full at depth d moving at U_feed, the "
                   "sane start, FLUME-NOTES), 'rest' (still water, piston ramped over ramp_time) "
                   "or 'developed' (the flume full of the inflow_profile 'developed' flow)",
                   choices=("plug", "rest", "developed"))
    inflow_profile: str = F("uniform", "velocity profile fed at the inlet: 'uniform' (U_feed at "
                            "every depth, the paper; the flow must develop) or 'developed' (the "
                            "eq. (20) shape 1.5 U_feed (2 y/d - (y/d)^2) or, with a turbulence "
                            "model, the smooth-wall log law u* (ln(y u*/nu)/kappa + B), "
                            "u* = sqrt(g d S0); same discharge; needs inflow.treatment = "
                            "'buffer')", choices=("uniform", "developed"))
    ramp_time: float = F(1.0, "piston ramp from rest to U_feed when start = 'rest'", "s", lo=0.0)
    jitter: float = F(0.0, "random displacement of the initial fluid particles, as a fraction "
                      "of dx (a robustness test: the run must settle); fixed seed", "dx", lo=0.0,
                      hi=0.3)


@dataclass(frozen=True)
class Numerics:
    dx: float = F(0.005, "particle spacing; h = 1.2 dx", "m", lo=0.0, hi=1.0, lo_open=True)
    dt: object = F("auto", "time step in seconds, or 'auto' (CFL, viscous and force limits)", "s",
                   kind="dt")
    cfl: float = F(0.25, "CFL number of the adaptive step, dt <= cfl h / |u|max", "-", lo=0.0,
                   hi=1.0, lo_open=True)
    dt_max: float = F(2e-3, "largest adaptive step", "s", lo=0.0, lo_open=True)
    leak: str = F("stop", "fluid that crosses the bed or a wall, or leaves the domain: 'stop' "
                  "(a fatal health condition, exit 3) or 'count' (removed, counted as "
                  "particles_lost)", choices=("stop", "count"))
    dt_min: float = F(1e-7, "an adaptive step below this is a failure", "s", lo=0.0, lo_open=True)
    position_update: str = F("symplectic", "particle positions: 'trapezoidal' (eq. 10, r += (u_t + "
                             "u_t+1)/2 dt; amplifies surface waves) or 'symplectic' (r += u_t+1 dt)",
                             choices=("symplectic", "trapezoidal"))
    xsph: float = F(0.2, "XSPH coefficient (Monaghan 1992); 0 switches it off", "-", lo=0.0, hi=1.0)
    shifting: float = F(2.0, "Fickian particle shifting coefficient A (with a Taylor velocity "
                        "correction); 0 switches it off", "-", lo=0.0, hi=50.0)
    shifting_surface: str = F("tangential", "shifting near the free surface: 'none' (surface "
                              "particles do not shift, the rows below shift freely, which lifts "
                              "them across the surface layer) or 'tangential' (Lind et al. 2012: "
                              "within a kernel of the surface only along it)",
                              choices=("none", "tangential"))
    surface_filter: float = F(60.0, "relaxation rate of the particle-scale part of the vertical "
                              "velocity (v minus its kernel mean) within a kernel of the free "
                              "surface: a numerical damping of particle-scale surface waves, which "
                              "eq. (19) does not damp (README); 0 = off", "1/s", lo=0.0, hi=1000.0)
    surface_filter_components: str = F("auto", "velocity components the surface filter relaxes: "
                                       "'vertical' (v only), 'both' (also u, towards its "
                                       "linearly corrected kernel mean, so a sheared u is kept: "
                                       "needed at nu0 = 1e-6, where single surface particles "
                                       "shot to 3-6 m/s in a 0.6 m/s flow), or 'auto' ('both' "
                                       "with a turbulence model, else 'vertical')",
                                       choices=("auto", "vertical", "both"))
    shifting_model: str = F("skillen", "'skillen': D = A h |u| dt (Skillen et al. 2013), vanishes "
                            "at rest; 'lind': D = A h^2 per step (Lind et al. 2012), stronger, but "
                            "it stirs still water (2% of sqrt(gH) measured at A = 0.1)",
                            choices=("lind", "skillen"))
    reorder_every: int = F(200, "steps between sorts of the flow's particles by cell (neighbours "
                           "stay close in memory as the flow shears; each sort costs one AMG "
                           "set-up); 0 = never", "-", lo=0, hi=10**9)


@dataclass(frozen=True)
class Pressure:
    solver: str = F("amg-cg", "PPE solver", choices=("amg-cg", "direct"))
    tol: float = F(1e-6, "relative residual the PPE is solved to", "-", lo=1e-14, hi=1e-2)
    maxiter: int = F(500, "largest number of CG iterations", "-", lo=1, hi=100000)
    rebuild_every: int = F(20, "steps between full AMG set-ups (the coarse operators are "
                           "recomputed from the current matrix in between)", "-", lo=1, hi=100000)
    refresh_every: int = F(0, "steps between recomputations of the coarse AMG operators from the "
                           "current matrix (R A P and the coarse LU) between full set-ups; 0 = "
                           "never (measured: no fewer iterations, README)", "-", lo=0, hi=100000)
    amg: str = F("smoothed-aggregation", "AMG preconditioner of 'amg-cg' (pyamg): "
                 "'smoothed-aggregation' or 'ruge-stuben' (classical AMG)",
                 choices=("smoothed-aggregation", "ruge-stuben"))
    source: str = F("mixed", "PPE source: 'density' (the paper's eq. 12, rho* at r*), "
                    "'divergence' (div u*/dt) or 'mixed' (div u*/dt + alpha density term, "
                    "Asai et al. 2012)", choices=("density", "divergence", "mixed"))
    alpha: float = F(0.05, "weight of the density term in the 'mixed' source", "-", lo=0.0, hi=1.0)
    alpha_dt: float = F(2e-3, "time step at and above which alpha is the fraction of the "
                        "density error the 'mixed' source removes a step; at a smaller dt the "
                        "fraction is alpha dt / alpha_dt, so that the relaxation time "
                        "(alpha_dt / alpha = 0.04 s) and the velocity kick it gives (about "
                        "alpha delta dx / dt) do not grow as dt falls", "s", lo=0.0,
                        lo_open=True)
    wall_source: str = F("fluid", "div u* of the 'divergence'/'mixed' source on wall rows: "
                         "'fluid' (from the fluid's velocities relative to the wall particle) or "
                         "'full' (all neighbours; a piston sliding over the resting bed then "
                         "adds a spurious U_feed/dx)", choices=("fluid", "full"))
    gradient: str = F("corrected", "pressure gradient: 'symmetric' (eq. 15) or 'corrected' "
                      "(kernel-gradient-corrected difference form, no background-pressure error)",
                      choices=("symmetric", "corrected"))
    free_surface: str = F("divergence", "free-surface test: 'density' (rho < fs_density rho0, the "
                          "paper with 0.99) or 'divergence' (div r < 1.5, Lee et al. 2008, or "
                          "rho < fs_density rho0)", choices=("density", "divergence"))
    hydrostatic: bool = F(True, "hydrostatic splitting: P = P_h + P', P_h = rho0 |g_y| (eta_ref - "
                          "y) below the initial surface eta_ref; the predictor takes grad P_h "
                          "exactly and the PPE solves only P' (the truncated kernel near the "
                          "surface and the bed then cannot distort the hydrostatic part)")
    surface_pressure: str = F("half-spacing", "pressure of free-surface particles: 'zero' (the "
                              "paper) or 'half-spacing', the weight rho0 max(-g.n, 0) dx/2 of the "
                              "half particle of fluid above the centre", choices=("zero", "half-spacing"))
    wall_dry_density: float = F(0.9, "a wall particle with rho below this ratio of rho0 is dry: "
                                "it leaves the pressure operators (it stands in air)", "-",
                                lo=0.0, hi=1.0)
    fs_density: float = F(0.95, "density ratio of the free-surface test", "-", lo=0.5, hi=1.0)
    fs_interior_divergence: float | None = F(
        None, "with free_surface = 'divergence', a particle whose kernel is this full (div r "
        ">= this, 2 in a full 2D kernel) is interior whatever its density: a density deficit "
        "there is a void in the flow, not a surface (near a mirror bed such voids, flagged "
        "P = 0, drew particles through the bed); 2 or more = the plain rule. Default: 1.8 "
        "with a mirror bed, 3 (the plain rule) otherwise: at a laminar free surface the "
        "exception took top-row particles for interior and roughened the surface",
        "-", lo=1.5, hi=3.0, kind=float)


@dataclass(frozen=True)
class Bed:
    treatment: str = F("dummy", "bed model: 'dummy' (a fixed wall row + two dummy rows at rest, "
                       "Koshizuka et al. 1998; no-slip), 'mirror' (every step the particles within "
                       "2h of the bed are reflected across it, Cummins & Rudman 1999, the paper's "
                       "Appendix I: tangential velocity kept, free slip) or 'mirror-noslip' (the "
                       "same ghosts with the velocity reversed: no-slip)",
                       choices=("dummy", "mirror", "mirror-noslip"))
    wall_function: str = F("none", "bed shear stress over a 'mirror' bed: 'none' (free slip, the "
                           "paper's Appendix I: no friction) or 'log-law' (tau_w = rho u*^2 with u* "
                           "from the smooth-wall log law at each near-bed particle's distance and "
                           "speed, applied through the ghosts' kernel gradient)",
                           choices=("none", "log-law"))
    wall_velocity: str = F("extrapolated", "velocity the wall particles present to the viscous "
                           "term: 'zero' (the paper) or 'extrapolated' (Adami et al. 2012: no-slip "
                           "on the bed line)", choices=("zero", "extrapolated"))


@dataclass(frozen=True)
class Turbulence:
    model: str = F("none", "'none' (laminar: nu0 only), 'sps' (sub-particle-scale stress, Gotoh "
                   "et al. 2001, eqs. 3, 4, 17) or 'mixing-length' (the same stress with nu_T = "
                   "l^2 |S|, l = kappa y (1 - y/d)^(1/2) with van Driest damping: an eddy "
                   "viscosity that carries a uniform flow's shear stress; cs and ci unused)",
                   choices=("none", "sps", "mixing-length"))
    cs: float = F(0.1, "Smagorinsky constant Cs of eq. (4), nu_T = (Cs dx)^2 |S|", "-", lo=0.0,
                  hi=1.0)
    ci: float = F(0.0066, "Yoshizawa constant C_I of the SPS kinetic energy k = C_I dx^2 |S|^2 "
                  "(the paper leaves k open; the value of DualSPHysics' SPS)", "-", lo=0.0, hi=1.0)


@dataclass(frozen=True)
class Inflow:
    treatment: str = F("piston", "'piston': the paper's melting piston, a wall column and two "
                       "dummy columns standing extra_rows above the water; 'buffer': the same "
                       "three columns as open inlet particles with prescribed velocity U_feed and "
                       "pressure (inflow.buffer_pressure), no "
                       "wall at the inlet, so no corner with the bed or the surface",
                       choices=("buffer", "piston"))
    buffer_pressure: str = F("zero-gradient", "pressure of the inlet buffer (inflow.treatment = "
                             "'buffer'): 'zero-gradient', hydrostatic plus the row-wise mean P' "
                             "of the fluid within 2h downstream (from the step before); "
                             "'hydrostatic', P' = 0 at the inlet (removes the inlet oscillation "
                             "of d = 0.4 m at dt = 2e-3, README Known limitations)",
                             choices=("zero-gradient", "hydrostatic"))
    melt_offset: float = F(0.2, "the wall column melts past x_in + melt_offset dx", "dx", lo=0.2,
                           hi=0.3)
    damping_length: float = F(0.0, "length of a sponge downstream of the inlet in which the "
                              "vertical velocity is relaxed to zero (damps surface waves the "
                              "inlet sheds); 0 = off", "m", lo=0.0)
    damping_rate: float = F(20.0, "relaxation rate of the sponge at the inlet, falling as "
                            "(1 - x/damping_length)^2 to 0 at its end", "1/s", lo=0.0)
    extra_rows: int = F(5, "rows of piston above the water (FLUME-NOTES: walls 5 dx taller)", "-",
                        lo=0, hi=50)


@dataclass(frozen=True)
class Outflow:
    buffer: float | None = F(None, "length past x_out after which particles are deleted; "
                             "default 3 h", "m", lo=0.0, lo_open=True, kind=float)
    velocity: str = F("radiating", "velocity of OUTFLOW particles: 'frozen' (the paper), "
                      "'extrapolated' (row-wise zero gradient from the fluid upstream, no row "
                      "running backwards, scaled to the inflow discharge; a long wave reflects "
                      "from it as from a wall) or "
                      "'radiating' (the same shape, discharge q_in + sqrt(g d) (eta - d) from the "
                      "depth eta just upstream, so that long waves leave the flume)",
                      choices=("frozen", "extrapolated", "radiating"))


@dataclass(frozen=True)
class Run:
    t_end: float = F(40.0, "simulated time", "s", lo=0.0, lo_open=True)
    threads: int = F(0, "numba threads; 0 = all cores", "-", lo=0, hi=1024)


@dataclass(frozen=True)
class Output:
    interval: float = F(1.0, "simulated time between snapshots (npz + VTU)", "s", lo=0.0,
                        lo_open=True)
    checkpoint_interval: float | None = F(None, "simulated time between checkpoints "
                                          "(checkpoint.npz, for `sphflume resume`); default: "
                                          "output.interval", "s", lo=0.0, lo_open=True,
                                          kind=float)
    section: float | None = F(None, "x of the measured profile; default: middle of the measured "
                              "section (channel) or of the tank", "m", kind=float)
    average_window: float | None = F(None, "time window at the end of the run over which the "
                                     "profile is averaged; default 20% of t_end, at most 5 s", "s",
                                     lo=0.0, lo_open=True, kind=float)
    average_every: float = F(0.05, "simulated time between profile samples", "s", lo=0.0,
                             lo_open=True)
    vtu: bool = F(True, "write the VTU series and .pvd")


SECTIONS = {"case": CaseInfo, "flume": Flume, "fluid": Fluid, "flow": Flow, "numerics": Numerics,
            "pressure": Pressure, "bed": Bed, "turbulence": Turbulence, "inflow": Inflow,
            "outflow": Outflow, "run": Run, "output": Output}
KAPPA = 0.41  # von Karman constant of the smooth-wall log law
LOG_B = 5.2  # its additive constant (5.0-5.3 in the literature)


@dataclass(frozen=True)
class Case:
    case: CaseInfo
    flume: Flume
    fluid: Fluid
    flow: Flow
    numerics: Numerics
    pressure: Pressure
    bed: Bed
    turbulence: Turbulence
    inflow: Inflow
    outflow: Outflow
    run: Run
    output: Output

    # derived quantities -------------------------------------------------
    @property
    def h(self):
        return 1.2 * self.numerics.dx

    @property
    def theta(self):
        return math.atan(self.flume.slope)

    @property
    def gvec(self):
        g = self.fluid.gravity
        return (g * math.sin(self.theta), -g * math.cos(self.theta))

    @property
    def u_max(self):
        """U_max = g S0 d^2 / (2 nu0) of eq. (20)."""
        return self.fluid.gravity * self.flume.slope * self.flow.depth ** 2 / (2 * self.fluid.nu)

    @property
    def turbulent(self):
        return self.turbulence.model != "none"

    @property
    def u_star(self):
        """Shear velocity of uniform flow, u* = sqrt(g d S0)."""
        return math.sqrt(max(self.fluid.gravity * self.flow.depth * self.flume.slope, 0.0))

    def developed_shape(self, eta):
        """u / U_mean of the developed flow at eta = y/d, for the 'developed' inflow and
        start: eq. (20) (laminar) or, with a turbulence model, the smooth-wall log law
        (u+ = y+ below y+ = 11.1) with u* = sqrt(g d S0), over its depth mean."""
        if not self.turbulent:
            return developed_shape(eta)
        from .analysis import log_law_profile  # numba-backed module: not at case import
        d, us, nu = self.flow.depth, self.u_star, self.fluid.nu
        u = log_law_profile(np.clip(eta, 0.0, 1.0) * d, us, nu, KAPPA, LOG_B)
        return u / log_law_mean(d, us, nu)

    def development_length(self, u_mean):
        """Estimated development length from a uniform inflow: laminar (Durst et al.
        2005) or, with a turbulence model, turbulent (see turbulent_development_length)."""
        if self.turbulent:
            return turbulent_development_length(self.flow.depth, u_mean, self.fluid.nu)
        return development_length(self.flow.depth, u_mean, self.fluid.nu)

    def to_dict(self):
        return {k: {f.name: getattr(getattr(self, k), f.name)
                    for f in dataclasses.fields(SECTIONS[k])
                    if getattr(getattr(self, k), f.name) is not None}
                for k in SECTIONS}


def developed_shape(eta):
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


def _allowed(f):
    md = f.metadata
    if md["choices"]:
        return "must be one of " + ", ".join(repr(c) for c in md["choices"])
    parts = []
    if md["lo"] is not None:
        parts.append(("> " if md["lo_open"] else ">= ") + f"{md['lo']:g}")
    if md["hi"] is not None:
        parts.append(f"<= {md['hi']:g}")
    unit = f" {md['unit']}" if md["unit"] and md["unit"] not in ("-", "dx") else ""
    return "must be " + " and ".join(parts) + unit if parts else ""


def _check(section, f, v):
    key = f"{section}.{f.name}"
    md = f.metadata
    kind = md["kind"]
    default = f.default if f.default is not dataclasses.MISSING else None
    if kind == "dt":
        if isinstance(v, str) and v == "auto":
            return v
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 < v <= 1.0):
            raise CaseError(key, v, "must be 'auto' or a time step in seconds, > 0 and <= 1")
        return float(v)
    if kind == list or isinstance(default, list):
        if not isinstance(v, list) or any(
                not isinstance(p, list) or len(p) != 2 or
                any(isinstance(c, bool) or not isinstance(c, (int, float)) for c in p) for p in v):
            raise CaseError(key, v, "must be a list of [x, y] points in m")
        return [[float(a), float(b)] for a, b in v]
    want = kind or type(default)
    if want is bool:
        if not isinstance(v, bool):
            raise CaseError(key, v, "must be true or false")
        return v
    if want is str:
        if not isinstance(v, str):
            raise CaseError(key, v, _allowed(f) or "must be a string")
        if md["choices"] and v not in md["choices"]:
            raise CaseError(key, v, _allowed(f))
        return v
    if want is int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise CaseError(key, v, "must be an integer; " + _allowed(f))
    elif isinstance(v, bool) or not isinstance(v, (int, float)):
        raise CaseError(key, v, "must be a number; " + _allowed(f))
    if isinstance(v, float) and not math.isfinite(v):
        raise CaseError(key, v, "must be finite; " + _allowed(f))
    lo, hi = md["lo"], md["hi"]
    if lo is not None and (v < lo or (md["lo_open"] and v == lo)) or hi is not None and v > hi:
        raise CaseError(key, v, _allowed(f))
    return int(v) if want is int else float(v)


def parse_value(text):
    """A --set value: TOML syntax (1e-3, true, "x", [1, 2]) or a bare string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(data, overrides):
    """Apply 'section.key=value' strings onto a raw case dict."""
    for item in overrides:
        if "=" not in item:
            raise CaseError("--set", item, "must be section.key=value, e.g. flow.depth=0.15")
        key, text = item.split("=", 1)
        key = key.strip()
        if key.count(".") != 1:
            raise CaseError("--set", item, "key must be section.key, e.g. numerics.dt")
        sec, name = key.split(".")
        data.setdefault(sec, {})
        if not isinstance(data[sec], dict):
            raise CaseError(sec, data[sec], "must be a table")
        data[sec][name] = parse_value(text.strip())
    return data


def from_dict(data):
    """Validate a raw dict into a Case (field by field, then cross-field rules)."""
    if not isinstance(data, dict):
        raise CaseError("case", data, "must be a TOML table")
    for sec in data:
        if sec not in SECTIONS:
            raise CaseError(sec, "...", "unknown section; allowed: " + ", ".join(SECTIONS))
    parts = {}
    for sec, cls in SECTIONS.items():
        raw = data.get(sec, {})
        if not isinstance(raw, dict):
            raise CaseError(sec, raw, "must be a table [" + sec + "]")
        fields = {f.name: f for f in dataclasses.fields(cls)}
        for name in raw:
            if name not in fields:
                raise CaseError(f"{sec}.{name}", raw[name],
                                "unknown field; allowed: " + ", ".join(fields))
        vals = {name: _check(sec, fields[name], v) for name, v in raw.items()}
        parts[sec] = cls(**vals)
    return resolve(Case(**parts))


def resolve(c):
    """Fill derived defaults and check cross-field rules."""
    fl, flow, num = c.flume, c.flow, c.numerics
    if flow.depth >= fl.height:
        raise CaseError("flow.depth", flow.depth, f"must be below flume.height = {fl.height:g} m")
    if flow.depth / num.dx < 8 - 1e-9:
        raise CaseError("numerics.dx", num.dx, f"must give at least 8 particles across "
                        f"flow.depth = {flow.depth:g} m (dx <= {flow.depth / 8:g})")
    u = flow.feed_velocity
    length = fl.length
    if fl.type == "channel":
        if fl.slope <= 0 and u is None:
            raise CaseError("flow.feed_velocity", None, "must be given when flume.slope <= 0 "
                            "(eq. 20 needs a positive slope)")
        if u is None:
            u = log_law_mean(flow.depth, c.u_star, c.fluid.nu) if c.turbulent else 2.0 / 3.0 * c.u_max
        if length is None:
            length = c.development_length(max(u, 1e-12)) + fl.measured_length
            length = math.ceil(length / num.dx) * num.dx
        if length < 8 * c.h:
            raise CaseError("flume.length", length, f"must be at least 8 h = {8 * c.h:g} m")
    else:
        u = 0.0 if u is None else u
        if length is None:
            raise CaseError("flume.length", None, "must be given for a tank")
    section = c.output.section
    if section is None:
        section = (length - fl.measured_length / 2) if fl.type == "channel" else length / 2
    if not 0 < section < length:
        raise CaseError("output.section", section, f"must lie inside the flume, 0 < x < {length:g} m")
    window = c.output.average_window
    if window is None:
        window = min(0.2 * c.run.t_end, 5.0)
    if window > c.run.t_end:
        raise CaseError("output.average_window", window,
                        f"must not exceed run.t_end = {c.run.t_end:g} s")
    if c.output.interval > c.run.t_end:
        raise CaseError("output.interval", c.output.interval,
                        f"must not exceed run.t_end = {c.run.t_end:g} s")
    if c.output.checkpoint_interval is not None and c.output.checkpoint_interval > c.run.t_end:
        raise CaseError("output.checkpoint_interval", c.output.checkpoint_interval,
                        f"must not exceed run.t_end = {c.run.t_end:g} s")
    buffer = c.outflow.buffer if c.outflow.buffer is not None else 3 * c.h
    if buffer <= 2 * c.h:
        raise CaseError("outflow.buffer", buffer, f"must be longer than 2 h = {2 * c.h:g} m")
    if flow.inflow_profile == "developed" and c.inflow.treatment != "buffer":
        raise CaseError("flow.inflow_profile", flow.inflow_profile,
                        "'developed' needs inflow.treatment = 'buffer' (a wall piston moves as "
                        "one block)")
    if c.bed.wall_function != "none" and c.bed.treatment != "mirror":
        raise CaseError("bed.wall_function", c.bed.wall_function,
                        f"needs bed.treatment = 'mirror' (a free-slip mirror bed), not "
                        f"{c.bed.treatment!r}: the no-slip beds have their own friction")
    fsd = c.pressure.fs_interior_divergence
    if fsd is None:
        fsd = 1.8 if c.bed.treatment != "dummy" else 3.0
    comps = num.surface_filter_components
    if comps == "auto":
        comps = "both" if c.turbulent else "vertical"
    if isinstance(num.dt, float) and num.dt < num.dt_min:
        raise CaseError("numerics.dt", num.dt, f"must be >= numerics.dt_min = {num.dt_min:g} s")
    if fl.bed:
        xs = [p[0] for p in fl.bed]
        if any(b <= a for a, b in zip(xs, xs[1:])):
            raise CaseError("flume.bed", fl.bed, "x must increase along the polyline")
    return dataclasses.replace(
        c,
        flume=dataclasses.replace(fl, length=float(length)),
        flow=dataclasses.replace(flow, feed_velocity=float(u)),
        output=dataclasses.replace(c.output, section=float(section), average_window=float(window)),
        outflow=dataclasses.replace(c.outflow, buffer=float(buffer)),
        numerics=dataclasses.replace(num, surface_filter_components=comps),
        pressure=dataclasses.replace(c.pressure, fs_interior_divergence=float(fsd)),
    )


def load(path, overrides=()):
    """Read, override and validate a case file."""
    p = Path(path)
    if not p.is_file():
        raise CaseError("case file", str(path), "no such file")
    try:
        data = tomllib.loads(p.read_text())
    except OSError as e:
        raise CaseError("case file", str(path), f"cannot be read ({e.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise CaseError("case file", str(path), f"is not valid TOML ({e})") from None
    data = apply_overrides(data, overrides)
    data.setdefault("case", {}).setdefault("name", p.stem)
    return from_dict(data)


def warnings_for(c):
    """Non-fatal remarks about a valid case (printed by the runner)."""
    out = []
    # a developed inflow has no development zone
    if (c.flume.type == "channel" and c.fluid.nu > 0 and c.flow.feed_velocity > 0
            and c.flow.inflow_profile == "uniform"):
        ldev = c.development_length(c.flow.feed_velocity)
        if c.output.section < ldev:
            src = "turbulent, 4.4 Re^(1/6) D" if c.turbulent else "Durst et al. 2005"
            out.append(f"output.section = {c.output.section:g} m lies inside the estimated "
                       f"development zone ({ldev:.2f} m, {src}): the profile "
                       "will not be developed")
    if c.flume.type == "channel" and c.flow.feed_velocity > 0:
        # the profile window must see fluid that entered through the inlet
        transit = c.output.section / c.flow.feed_velocity
        if c.run.t_end - c.output.average_window < transit:
            out.append(f"run.t_end = {c.run.t_end:g} s: the averaging window starts at "
                       f"{c.run.t_end - c.output.average_window:g} s, before the inflow's "
                       f"fluid reaches the section (x = {c.output.section:g} m at "
                       f"{c.flow.feed_velocity:.3g} m/s: {transit:.1f} s); the profile is "
                       "the initial fill's")
    if c.turbulence.model == "mixing-length" and c.bed.treatment == "dummy":
        # the first row's l^2 |S|, its |S| taken against the no-slip wall's zero velocity,
        # becomes the bed stress (session 10, turbulent-d010: the flow carried 200% of
        # g S0 (d - y) and the flume filled up); the mirror's wall function sets u*^2
        out.append("turbulence.model = 'mixing-length' over bed.treatment = 'dummy': the "
                   "closure's stress at the first row acts on the no-slip wall and drags "
                   "the flow (measured: 2x the uniform flow's shear stress, the depth "
                   "rising); use bed.treatment = 'mirror' with bed.wall_function = 'log-law'")
    return out


def field_table():
    """Markdown table of every field (for the README)."""
    rows = ["| key | default | unit | allowed | meaning |", "|---|---|---|---|---|"]
    for sec, cls in SECTIONS.items():
        for f in dataclasses.fields(cls):
            d = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            rows.append(f"| `{sec}.{f.name}` | {'derived' if d is None else repr(d)} | "
                        f"{f.metadata['unit']} | {_allowed(f)} | {f.metadata['doc']} |")
    return "\n".join(rows)
