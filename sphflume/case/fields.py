"""The case fields: every field declared once. Its annotation is its type (float, int,
bool, str; Literal[...] for a choice; `| None` for a value derived from the others when
not given; Points and Positions for lists), and F() gives its default, documentation,
unit and range.

The validator (validate.py), the field table (`sphflume fields`, docs/fields.md) and
every error message read these declarations; the registries of the strategies a
choice names are tested against the Literal's values. Derived fields are filled in by
`sphflume.case.validate.resolve`.
"""

from dataclasses import dataclass, field
from typing import Literal

from ..constants import G

Points = list[list[float]]  # [[x, y], ...] in m
Positions = list[float]  # [x1, x2, ...] in m


def F(default, doc, unit="", lo=None, hi=None, lo_open=False):
    """A case field: default, documentation, unit and allowed range."""
    meta = dict(doc=doc, unit=unit, lo=lo, hi=hi, lo_open=lo_open)
    if isinstance(default, list):
        return field(default_factory=lambda: list(default), metadata=meta)
    return field(default=default, metadata=meta)


@dataclass(frozen=True)
class CaseSection:
    name: str = F("case", "case name; also the default output folder results/<name>")
    description: str = F("", "free text")


@dataclass(frozen=True)
class FlumeSection:
    type: Literal["channel", "periodic", "tank"] = F(
        "channel", "'channel': inflow piston upstream, open outflow downstream; "
                  "'periodic': the channel's flow periodic in x, no ends (the interior "
                  "scheme alone); 'tank': closed box, walls on three sides")
    length: float | None = F(None, "length from the inflow threshold x_in = 0 to the outflow "
                             "x_out (channel) or between the walls (tank); default: the "
                             "estimated development length (laminar, or turbulent with a "
                             "turbulence model) plus measured_length",
                             "m", lo=0.0, hi=100.0, lo_open=True)
    height: float = F(0.5, "height of the walls above the bed", "m", lo=0.0, hi=20.0, lo_open=True)
    slope: float = F(0.0, "bed slope S0 = tan(theta); enters as g = 9.81 (sin theta, -cos theta)",
                     "-", lo=-0.2, hi=0.2)
    measured_length: float = F(1.2, "length of the measured section after the development zone "
                               "(the paper's 1.2 m)", "m", lo=0.0, lo_open=True)
    bed: Points = F([], "optional bed polyline [[x, y], ...] in the flume frame (x not "
                  "decreasing: a vertical face repeats its x, on the dummy bed; flat at the "
                  "inflow); empty: flat bed y = 0", "m")


@dataclass(frozen=True)
class FluidSection:
    rho0: float = F(1000.0, "reference density", "kg/m^3", lo=1.0, hi=1e5)
    nu: float = F(1e-6, "kinematic viscosity nu0", "m^2/s", lo=0.0, hi=10.0, lo_open=True)
    gravity: float = F(G, "magnitude of gravity", "m/s^2", lo=0.0, hi=100.0, lo_open=True)


@dataclass(frozen=True)
class FlowSection:
    depth: float = F(0.1, "inflow depth d (tank: water depth)", "m", lo=0.0, lo_open=True)
    feed_velocity: float | None = F(
        None, "piston velocity U_feed (depth-averaged inflow); default: "
                                    "the mean velocity of eq. (20), 2/3 U_max, or with a "
                                    "turbulence model the depth mean of the law of the wall, "
                                    "u* [(ln(d u*/nu) - 1)/kappa + B - Delta B], u* = "
                                    "sqrt(g d S0), Delta B from bed.roughness", "m/s", lo=0.0,
                                    hi=50.0)
    start: Literal["plug", "rest", "developed"] = F(
        "plug", "initial state: 'plug' (the flume full at depth d moving at U_feed, the "
                   "sane start), 'rest' (still water, piston ramped over ramp_time) "
                   "or 'developed' (the flume full of the inflow_profile 'developed' flow)")
    inflow_profile: Literal["uniform", "developed"] = F(
        "uniform", "velocity profile fed at the inlet: 'uniform' (U_feed at "
                            "every depth, the paper; the flow must develop) or 'developed' (the "
                            "eq. (20) shape 1.5 U_feed (2 y/d - (y/d)^2) or, with a turbulence "
                            "model, the law of the wall u* (ln(y u*/nu)/kappa + B - Delta B) of "
                            "bed.roughness, "
                            "u* = sqrt(g d S0); same discharge; needs inflow.treatment = "
                            "'buffer')")
    ramp_time: float = F(1.0, "piston ramp from rest to U_feed when start = 'rest'", "s", lo=0.0)
    jitter: float = F(0.0, "random displacement of the initial fluid particles, as a fraction "
                      "of dx (a robustness test: the run must settle); fixed seed", "dx", lo=0.0,
                      hi=0.3)
    wave_amplitude: float = F(0.0, "tank only: start the first sloshing mode, amplitude a, at "
                              "its flat-surface instant (the linear velocity field; wave.csv "
                              "records its amplitude against linear theory); 0: still water",
                              "m", lo=0.0)
    column_width: float | None = F(None, "tank only: a dam break, the water a column this "
                                   "wide at the upstream wall (x = 0) and the rest of the "
                                   "tank dry, released at t = 0 (front.csv records its surge "
                                   "front); none: the whole tank filled", "m", lo=0.0,
                                   lo_open=True)
    column_height: float | None = F(None, "a dam break's column height; default flow.depth "
                                    "(given, it replaces flow.depth)", "m", lo=0.0,
                                    lo_open=True)


@dataclass(frozen=True)
class NumericsSection:
    dx: float = F(0.005, "particle spacing; h = 1.2 dx", "m", lo=0.0, hi=1.0, lo_open=True)
    dt: float | Literal["auto"] = F(
        "auto", "time step in seconds, or 'auto' (CFL, viscous and force limits)", "s",
        lo=0.0, hi=1.0, lo_open=True)
    cfl: float = F(0.25, "CFL number of the adaptive step, dt <= cfl h / |u|max", "-", lo=0.0,
                   hi=1.0, lo_open=True)
    dt_max: float = F(3e-3, "largest adaptive step (the largest that kept laminar-d010 within "
                      "2% of eq. 20: docs/performance.md)", "s", lo=0.0, lo_open=True)
    leak: Literal["stop", "count", "reflect"] = F(
        "stop", "fluid that crosses the bed or a wall, or leaves the domain: 'stop' "
                  "(a fatal health condition, exit 3), 'count' (removed, counted as "
                  "particles_lost) or 'reflect' (a crossing of the bed or a tank's wall "
                  "mirrored back, its velocity into the wall stopped, counted as "
                  "particles_reflected; fluid thrown out of the domain removed and counted "
                  "as particles_lost: the contact violent flows need, a dam break's impact)")
    dt_min: float = F(1e-7, "an adaptive step below this is a failure", "s", lo=0.0, lo_open=True)
    position_update: Literal["symplectic", "trapezoidal"] = F(
        "symplectic", "particle positions: 'trapezoidal' (eq. 10, r += (u_t + "
                             "u_t+1)/2 dt; amplifies surface waves) or 'symplectic' (r += u_t+1 dt)")
    xsph: float = F(0.2, "XSPH coefficient (Monaghan 1992); 0 switches it off", "-", lo=0.0, hi=1.0)
    shifting: float = F(2.0, "Fickian particle shifting coefficient A, D = A h |u| dt (Skillen "
                        "et al. 2013), with a Taylor velocity correction; within a kernel of "
                        "the free surface only along it (Lind et al. 2012); 0 switches it off", "-", lo=0.0, hi=50.0)
    shifting_correction: Literal["taylor", "relative"] = F(
        "taylor", "velocity correction of a shifted particle: 'taylor' (u + grad u . dr; "
                  "changes the momentum where rows drift) or 'relative' (its pairs' relative "
                  "displacement only: conserves momentum; an extension, docs/method.md)")
    shifting_limiter: bool = F(
        False, "keep a Taylor-corrected velocity within the range of its neighbours' "
        "(Barth & Jespersen 1989): beside a particle thrown out of a splash grad u . dr "
        "carries the outlier into its neighbours, step by step (a dam break's run-up at "
        "dx = 0.005: 30 m/s, then 100, and the step collapsed). Off where the flume cases "
        "were validated without it: there it clips at the surface and the walls too")
    surface_filter: float = F(60.0, "relaxation rate of the particle-scale part of the vertical "
                              "velocity (v minus its kernel mean) within a kernel of the free "
                              "surface: a numerical damping of particle-scale surface waves, which "
                              "eq. (19) does not damp; 0 = off", "1/s", lo=0.0, hi=1000.0)
    surface_filter_components: Literal["auto", "vertical", "both"] = F(
        "auto", "velocity components the surface filter relaxes: "
                                       "'vertical' (v only), 'both' (also u, towards its "
                                       "linearly corrected kernel mean, so a sheared u is kept: "
                                       "needed at nu0 = 1e-6, where single surface particles "
                                       "shot to 3-6 m/s in a 0.6 m/s flow), or 'auto' ('both' "
                                       "with a turbulence model, else 'vertical')")
    reorder_every: int = F(200, "steps between sorts of the flow's particles by cell (neighbours "
                           "stay close in memory as the flow shears; each sort costs one AMG "
                           "set-up); 0 = never", "-", lo=0, hi=10**9)


@dataclass(frozen=True)
class PressureSection:
    solver: Literal["amg-cg", "direct"] = F("amg-cg", "PPE solver")
    tol: float = F(1e-6, "relative residual the PPE is solved to", "-", lo=1e-14, hi=1e-2)
    maxiter: int = F(500, "largest number of CG iterations", "-", lo=1, hi=100000)
    rebuild_every: int = F(20, "steps between full AMG set-ups (in between, the hierarchy is "
                           "kept and only the smoother sees the current matrix)", "-", lo=1, hi=100000)
    amg: Literal["smoothed-aggregation", "ruge-stuben"] = F(
        "smoothed-aggregation", "AMG preconditioner of 'amg-cg' (pyamg): "
                 "'smoothed-aggregation' or 'ruge-stuben' (classical AMG)")
    source: Literal["density", "divergence", "mixed"] = F(
        "mixed", "PPE source: 'density' (the paper's eq. 12, rho* at r*), "
                    "'divergence' (div u*/dt) or 'mixed' (div u*/dt + alpha density term, "
                    "Asai et al. 2012)")
    alpha: float = F(0.05, "weight of the density term in the 'mixed' source", "-", lo=0.0, hi=1.0)
    alpha_dt: float = F(2e-3, "time step at and above which alpha is the fraction of the "
                        "density error the 'mixed' source removes a step; at a smaller dt the "
                        "fraction is alpha dt / alpha_dt, so that the relaxation time "
                        "(alpha_dt / alpha = 0.04 s) and the velocity kick it gives (about "
                        "alpha delta dx / dt) do not grow as dt falls", "s", lo=0.0,
                        lo_open=True)
    gradient: Literal["symmetric", "corrected"] = F(
        "corrected", "pressure gradient: 'symmetric' (eq. 15) or 'corrected' "
                      "(kernel-gradient-corrected difference form, no background-pressure error)")
    free_surface: Literal["density", "divergence"] = F(
        "divergence", "free-surface test: 'density' (rho < fs_density rho0, the "
                          "paper with 0.99) or 'divergence' (div r < 1.5, Lee et al. 2008, or "
                          "rho < fs_density rho0)")
    hydrostatic: bool = F(True, "hydrostatic splitting: P = P_h + P', P_h = rho0 |g_y| (eta_ref - "
                          "y) below the initial surface eta_ref; the predictor takes grad P_h "
                          "exactly and the PPE solves only P' (the truncated kernel near the "
                          "surface and the bed then cannot distort the hydrostatic part)")
    surface_pressure: Literal["zero", "half-spacing"] = F(
        "half-spacing", "pressure of free-surface particles: 'zero' (the "
                              "paper) or 'half-spacing', the weight rho0 max(-g.n, 0) dx/2 of the "
                              "half particle of fluid above the centre")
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
        "-", lo=1.5, hi=3.0)


@dataclass(frozen=True)
class BedSection:
    treatment: Literal["dummy", "mirror"] = F(
        "dummy", "bed model: 'dummy' (a fixed wall row + two dummy rows at rest, "
                       "Koshizuka et al. 1998; no-slip) or 'mirror' (every step the particles "
                       "within 2h of the bed are reflected across it, Cummins & Rudman 1999, the "
                       "paper's Appendix I: tangential velocity kept, free slip)")
    wall_function: Literal["none", "log-law"] = F(
        "none", "bed shear stress over a slipping bed (a 'mirror' bed, or 'dummy' with "
                           "bed.wall_velocity = 'slip'): 'none' (free slip, the "
                           "paper's Appendix I: no friction) or 'log-law' (tau_w = rho u*^2 with u* "
                           "from the law of the wall (smooth, or of bed.roughness) at each near-bed "
                           "particle's distance and "
                           "speed, applied through the bed's kernel gradient)")
    roughness: float = F(0.0, "equivalent sand roughness k_s of the bed in the log-law wall "
                         "function, the developed inflow and the references: u/u* = "
                         "ln(30 y/k_s)/kappa fully rough, blended to the smooth law "
                         "by k_s+ = k_s u*/nu (docs/method.md); 0 = smooth", "m", lo=0.0, hi=1.0)
    wall_velocity: Literal["zero", "extrapolated", "slip"] = F(
        "extrapolated", "velocity the wall particles present to the viscous "
                           "term: 'zero' (the paper) or 'extrapolated' (Adami et al. 2012: no-slip "
                           "on the bed line), or 'slip' (the fluid's beside the wall reflected "
                           "across it, as a mirror ghost: the bed's stress is then "
                           "bed.wall_function's; a 'dummy' bed with vertical faces and corners "
                           "can carry the log law)")


@dataclass(frozen=True)
class TurbulenceSection:
    model: Literal["none", "sps", "mixing-length", "k-epsilon"] = F(
        "none", "'none' (laminar: nu0 only), 'sps' (sub-particle-scale stress, Gotoh "
                   "et al. 2001, eqs. 3, 4, 17), 'mixing-length' (the same stress with nu_T = "
                   "l^2 |S|, l = kappa y (s/D)^(1/2), y the distance to the bed, s the depth under "
                   "the surface, D the local depth, with van Driest damping (shifted by bed.roughness): an eddy "
                   "viscosity that carries a uniform flow's shear stress) or 'k-epsilon' (the "
                   "standard k-epsilon model, Launder & Spalding 1974, nu_T = C_mu k^2/eps "
                   "with Durbin's bound, k and eps carried by the particles; needs the log-law "
                   "wall function on a slipping bed; fit for separated flow); cs and ci are "
                   "the SPS's")
    cs: float = F(0.1, "Smagorinsky constant Cs of eq. (4), nu_T = (Cs dx)^2 |S|", "-", lo=0.0,
                  hi=1.0)
    ci: float = F(0.0066, "Yoshizawa constant C_I of the SPS kinetic energy k = C_I dx^2 |S|^2 "
                  "(the paper leaves k open; the value of DualSPHysics' SPS)", "-", lo=0.0, hi=1.0)


@dataclass(frozen=True)
class InflowSection:
    treatment: Literal["buffer", "piston"] = F(
        "piston", "'piston': the paper's melting piston, a wall column and two "
                       "dummy columns standing extra_rows above the water; 'buffer': the same "
                       "three columns as open inlet particles with prescribed velocity U_feed and "
                       "pressure (inflow.buffer_pressure), no "
                       "wall at the inlet, so no corner with the bed or the surface")
    buffer_pressure: Literal["zero-gradient", "hydrostatic"] = F(
        "zero-gradient", "pressure of the inlet buffer (inflow.treatment = "
                             "'buffer'): 'zero-gradient', hydrostatic plus the row-wise mean P' "
                             "of the fluid within 2h downstream (from the step before); "
                             "'hydrostatic', P' = 0 at the inlet (removes the inlet oscillation "
                             "of d = 0.4 m at dt = 2e-3, docs/measurements.md, Known limitations)")
    melt_offset: float = F(0.2, "the wall column melts past x_in + melt_offset dx", "dx", lo=0.2,
                           hi=0.3)
    damping_length: float = F(0.0, "length of a sponge downstream of the inlet in which the "
                              "vertical velocity is relaxed to zero (damps surface waves the "
                              "inlet sheds); 0 = off", "m", lo=0.0)
    damping_rate: float = F(20.0, "relaxation rate of the sponge at the inlet, falling as "
                            "(1 - x/damping_length)^2 to 0 at its end", "1/s", lo=0.0)
    extra_rows: int = F(
        5, "rows of piston above the water (so the surface cannot climb over it)", "-",
                        lo=0, hi=50)
    hydrograph: Points = F([], "an unsteady inflow: [[t, U_feed], ...] in s and m/s, the "
                           "inflow's velocity in time, linearly interpolated and held "
                           "beyond the last point, from t = 0 at flow.feed_velocity (the "
                           "inflow depth stays flow.depth); empty: U_feed steady", "s, m/s")


@dataclass(frozen=True)
class OutflowSection:
    buffer: float | None = F(None, "length past x_out after which particles are deleted; "
                             "default 3 h", "m", lo=0.0, lo_open=True)
    velocity: Literal["frozen", "extrapolated", "radiating"] = F(
        "radiating", "velocity of OUTFLOW particles: 'frozen' (the paper), "
                      "'extrapolated' (row-wise zero gradient from the fluid upstream, no row "
                      "running backwards, scaled to the inflow discharge; a long wave reflects "
                      "from it as from a wall) or "
                      "'radiating' (the same shape, discharge q_in + c (eta - D) + c J "
                      "from the depth eta just upstream, c = sqrt(g d), D the tailwater "
                      "depth of outflow.level: long waves leave the flume, and the integral "
                      "J of eta - D over 4 L / c, a tailgate's slow hand, holds the water at "
                      "outflow.level there)")
    control: Literal["level", "normal-depth"] = F(
        "level", "what the 'radiating' outflow holds: 'level' (outflow.level, a tailgate "
                 "set for the steady flow) or 'normal-depth' (the discharge of the uniform "
                 "flow at the gauged depth, the case's own law: eq. (20)'s g S0 D^3 / (3 nu) "
                 "or the log law's depth mean; a rating curve that lets a flood wave leave)")
    level: float | None = F(None, "elevation (flume frame) of the tailwater surface the "
                            "'radiating' outflow holds just upstream of x_out, as a flume's "
                            "tailgate sets it; default: the uniform flow's, the bed at x_out "
                            "plus flow.depth", "m")


@dataclass(frozen=True)
class RunSection:
    t_end: float = F(40.0, "simulated time", "s", lo=0.0, lo_open=True)
    threads: int = F(0, "numba threads; 0 = all cores", "-", lo=0, hi=1024)


@dataclass(frozen=True)
class OutputSection:
    interval: float = F(1.0, "simulated time between snapshots (npz + VTU)", "s", lo=0.0,
                        lo_open=True)
    checkpoint_interval: float | None = F(None, "simulated time between checkpoints "
                                          "(checkpoint.npz, for `sphflume resume`); default: "
                                          "output.interval", "s", lo=0.0, lo_open=True)
    section: float | None = F(None, "x of the measured profile; default: middle of the measured "
                              "section (channel) or of the tank", "m")
    sections: Positions = F([], "x of further measured sections [x1, x2, ...]: each one's "
                       "time-averaged profile from the local bed to the averaged free surface "
                       "(sections/, summary.json); output.section is always one of them", "m")
    reference: str = F("", "CSV of measured velocities the sections are compared with "
                       "(columns x_m, elevation_m, u_m_per_s; a section takes the rows within "
                       "dx of its x), a path relative to the case file; '' = none")
    probes: Points = F([], "points [[x, y], ...] whose u, v, p are written at every "
                     "output.interval (probes.csv); x along the flume, y the elevation in the "
                     "flume frame (the bed polyline's frame: y = 0 is the inflow's bed, the "
                     "water surface starts at y = flow.depth there); a probe above the water "
                     "reads NaN until the water reaches it", "m")
    wall_probes: Positions = F([], "a dam break's pressure sensors on the downstream wall, "
                               "heights above the bed [y1, ...]: the wall row's pressure "
                               "there, at every step, in front.csv (p_wall_<y>m_Pa)", "m")
    average_window: float | None = F(None, "time window at the end of the run over which the "
                                     "profile is averaged; default 20% of t_end, at most 5 s", "s",
                                     lo=0.0, lo_open=True)
    average_every: float = F(0.05, "simulated time between profile samples", "s", lo=0.0,
                             lo_open=True)
    vtu: bool = F(True, "write the VTU series and .pvd")
    plot_field: Literal["speed", "u", "v", "pressure", "density"] = F(
        "speed", "particle field that colours particles.png")


SECTIONS = {"case": CaseSection, "flume": FlumeSection, "fluid": FluidSection,
            "flow": FlowSection, "numerics": NumericsSection,
            "pressure": PressureSection, "bed": BedSection, "turbulence": TurbulenceSection, "inflow": InflowSection,
            "outflow": OutflowSection, "run": RunSection, "output": OutputSection}
