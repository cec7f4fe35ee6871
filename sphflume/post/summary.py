"""The end of a run: summary.json's numbers, the profile files and the figures."""

import numpy as np
import pandas as pd

from .. import figures
from ..constants import KAPPA, LOG_B
from ..dam_break import BUCHNER, REFERENCES, DamBreak, references_apply
from ..flood_wave import FloodWave
from ..hydraulic_jump import HydraulicJump
from ..weir import Weir
from ..hydraulics import hydrostatic, power_law_profile
from ..io import output
from ..particles import FLUID
from ..standing_wave import StandingWave, wave_summary
from .profiles import fit_power_law, profile_errors
from .run_folder import stress_budget
from .sampler import reference_profile
from .sections import inflow_pressure, section_profiles, separation


def summarise(case, sim, sampler, out, wall, particle_steps):
    """summary.json's numbers of a run, and its profile files and figures."""
    P = sim.parts
    s = dict(
        particles_total=int(P.physical().sum()), particles_fluid=int(np.count_nonzero(P.kind == FLUID)),
        particles_boundary=int(P.n_boundary), steps=int(sim.step_no), t_end_s=float(sim.t),
        wall_time_s=round(wall, 3),
        particle_steps_per_s=round(particle_steps / wall, 1) if wall > 0 else None,
        ppe_iterations_mean=round(sim.ppe.total_iterations / max(sim.ppe.solves, 1), 2),
        ppe_rebuilds=sim.ppe.rebuilds, dt_last_s=sim.dt,
        **sim.accounting(),
    )
    s.update(sim.bed.summary())
    if sim.flume.flowing:
        if case.turbulent:
            s["u_star_m_per_s"] = case.u_star
        else:
            s["u_max_eq20_m_per_s"] = case.u_max
        s["feed_velocity_m_per_s"] = case.flow.feed_velocity
    mean = sampler.mean()
    uniform = sim.flume.uniform_at(sim.geometry, case.output.section)
    if mean is not None and sampler.averages is not None:
        s.update(_averages(case, sim, sampler.averages, out, uniform))
    if mean is not None and case.flow.column_width is None:
        if not sim.flume.flowing:
            s.update(_tank_section(case, sim, sampler, out, *mean))
        elif uniform:
            s.update(_channel_section(case, sim, sampler, out, *mean))
    if case.flow.wave_amplitude > 0 and (out / "wave.csv").exists():
        s["standing_wave"] = _standing_wave(case, out)
    if case.inflow.hydrograph and (out / "water_level.csv").exists():
        s["flood_wave"] = FloodWave(case).summary(pd.read_csv(out / "water_level.csv"))
    weir, jump = ((kind.of(case, sim.geometry) if sim.flume.flowing else None)
                  for kind in (Weir, HydraulicJump))
    if (weir or jump) and (out / "water_level.csv").exists():
        levels = pd.read_csv(out / "water_level.csv")
        window = levels[levels["t_s"] >= sim.t - case.output.average_window]
        if weir is not None:
            s["weir"] = weir.summary(window)
        if jump is not None:
            s["hydraulic_jump"] = jump.summary(window, _flow_field(out))
    if case.flow.column_width is not None and (out / "front.csv").exists():
        s["dam_break"] = _dam_break(case, sim, out)
    if "profile_l2_error" in s and s.get("sections"):
        # the main section has one error: its profile's (profile.csv), not a second one
        # from the sections' own sampling of the same x
        s["sections"][0]["l2_error"] = s["profile_l2_error"]
    figures.save(figures.particles_figure(P, f"{case.case.name}, t = {sim.t:.2f} s",
                                          case.output.plot_field, case.output.section,
                                          sim.geometry.depth, sim.geometry.poly),
                 out / "particles.png", dpi=110)
    return s


def _flow_field(out):
    """The averaged field's x and u (flow_field.npz), or None if the run wrote none."""
    if not (out / "flow_field.npz").exists():
        return None
    with np.load(out / "flow_field.npz") as f:
        return {k: f[k] for k in ("x", "u")}


def _standing_wave(case, out):
    """The standing wave's period and decay against linear theory; wave.png."""
    wave = StandingWave(case)
    table = pd.read_csv(out / "wave.csv")
    s = wave_summary(wave, table)
    figures.save(figures.wave_figure(table, f"{case.case.name}: the first mode's amplitude"),
                 out / "wave.png")
    return s


def _dam_break(case, sim, out):
    """The dam break's front against the experiments; front.png."""
    dam = DamBreak(case, sim.geometry)
    table = pd.read_csv(out / "front.csv")
    refs = REFERENCES if references_apply(dam.height, dam.a) else {}
    figures.save(figures.front_figure(table, refs, f"{case.case.name}: the surge "
                                      f"front, a = {dam.a:g} m, H = {dam.height:g} m"),
                 out / "front.png")
    if dam.wall_probes:
        ref = BUCHNER if dam.buchner_probe() is not None else None
        figures.save(figures.wall_pressure_figure(dam.wall_records(table), ref,
                                                  f"{case.case.name}: the far wall's pressure"),
                     out / "wall_pressure.png")
    return dam.summary(table)


def _channel_section(case, sim, sampler, out, uv, pm):
    """The section's profile against eq. (20) or, turbulent, eq. (21) and the log law;
    profile.csv, profile.png and the shear-stress budget."""
    s = {}
    u = uv[:, 0]
    y = sampler.y
    depth = sim.geometry.depth
    u_ref = reference_profile(case, y, depth, u)
    s.update(profile_section_x_m=case.output.section, profile_samples=sampler.n,
             near_bed_u_m_per_s=float(u[0]), near_bed_u_ref_m_per_s=float(u_ref[0]))
    s.update(_section_balance(case, sampler))
    t1 = sim.t
    title = (f"{case.case.name}: x = {case.output.section:.2f} m, averaged over "
             f"t = {sampler.t_start:.3g}-{t1:.3g} s")
    extra, plots = {}, {}
    if case.u_max > 0:  # eq. (20) needs a positive slope
        l2, linf = profile_errors(u, u_ref)
        s.update(profile_l2_error=round(l2, 5), profile_max_error=round(linf, 5))
        title += f", L2 = {l2:.3f}"
    if case.turbulent and case.u_max > 0:
        m, u_m = fit_power_law(y, u, depth)
        u_log = case.law_of_the_wall(y)
        l2_log, _ = profile_errors(u, u_log)
        s.update(fitted_m=round(m, 3), profile_l2_error_log_law=round(l2_log, 5))
        u_fit = power_law_profile(y, depth, u_m, m)
        extra = {"u_log_law": u_log, "u_power_fit": u_fit}
        law = (f"log law (kappa = {KAPPA}, B = {LOG_B})" if case.bed.roughness == 0 else
               f"rough log law (k_s = {case.bed.roughness:g} m)")
        plots = {law: u_log,
                 f"eq. (21) fitted, m = {m:.2f}": u_fit}
        title += f", m = {m:.2f}"
    extra["u_noise"] = sampler.noise()
    output.write_profile_csv(out / "profile.csv", y, u, u_ref, extra)
    figures.save(figures.profile_figure(y, u, u_ref, title, plots,
                                        "eq. (21), m = 6" if case.turbulent else "eq. (20)",
                                        depth), out / "profile.png")
    if case.flume.slope > 0:
        try:  # the averaging window's snapshots, as `sphflume budget` reads them
            meta = stress_budget(out, case=case, geometry=sim.geometry)[1]
            s["shear_stress_carried"] = round(meta["carried_fraction"], 4)
        except ValueError:  # no snapshot in the window: no budget
            pass
    return s


def _section_balance(case, sampler):
    """The section's time-averaged depth and discharge (from the particles in a slab
    as wide as the flow is deep) with their sampling noise, against the case's depth and the feed."""
    b = sampler.section_balance()
    q_feed = case.flow.feed_velocity * case.flow.depth

    def r(v, digits=7):
        return round(v, digits) if np.isfinite(v) else None
    return dict(section_depth_m=r(b["depth"]), section_depth_noise_m=r(b["depth_noise"], 9),
                section_depth_minus_d_mm=r(1e3 * (b["depth"] - case.flow.depth), 4),
                section_discharge_m2_per_s=r(b["q"]), section_discharge_noise_m2_per_s=r(
                    b["q_noise"], 9),
                section_discharge_over_feed=r(b["q"] / q_feed, 5) if q_feed > 0 else None)


def _tank_section(case, sim, sampler, out, uv, pm):
    """A tank's pressure profile against hydrostatic, its bottom pressure and the
    largest speed; profile.csv."""
    P, s = sim.parts, {}
    u, y = uv[:, 0], sampler.y
    g = abs(case.gvec[1])
    p_ref = hydrostatic(sampler.points[:, 1], sim.geometry.surface, case.fluid.rho0, g)
    l2, linf = profile_errors(pm, p_ref)
    depth = sim.geometry.depth
    f = P.kind == FLUID
    speed = np.hypot(*P.vel[f].T)
    # bottom pressure: the lowest sample extrapolated hydrostatically to the bed line
    p_bed = pm[0] + case.fluid.rho0 * g * y[0]
    s.update(pressure_profile_l2_error=round(l2, 5), pressure_profile_max_error=round(linf, 5),
             bottom_pressure_pa=round(float(p_bed), 2),
             bottom_pressure_ratio=round(float(p_bed / (case.fluid.rho0 * g * depth)), 5),
             speed_max_over_sqrt_gH=round(float(speed.max() / np.sqrt(g * depth)), 5),
             speed_rms_over_sqrt_gH=round(float(np.sqrt((speed ** 2).mean()) / np.sqrt(g * depth)), 5))
    output.write_profile_csv(out / "profile.csv", y, u, np.zeros_like(u),
                             {"p": pm, "p_ref": p_ref})
    figures.save(figures.profile_figure(
        y, pm, p_ref, f"{case.case.name}: pressure at x = {case.output.section:.2f} m, "
        f"averaged over t = {sampler.t_start:.3g}-{sim.t:.3g} s, L2 = {l2:.4f}",
        ref_label="hydrostatic", depth=depth, xlabel="p (Pa)"), out / "profile.png")
    return s


def _averages(case, sim, averages, out, uniform):
    """The sections (sections/x_*.csv, sections.png; the first is output.section, and
    its table is profile.csv where the bed under it is not the uniform channel's), the
    near-bed separation, the inflow pressure (inflow_pressure.csv, .png) and the averaged
    velocity field (flow_field.png, flow_field.npz)."""
    geo, s = sim.geometry, {}
    profiles = section_profiles(case, geo, averages)
    (out / "sections").mkdir(exist_ok=True)
    for cols, meta in profiles:
        output.write_csv(out / "sections" / f"x_{meta['x_m']:.3f}.csv", cols)
    s["sections"] = [{k: v for k, v in meta.items() if k != "measured"} for _, meta in profiles]
    if not uniform and len(profiles[0][0]["y"]):
        cols = profiles[0][0]
        output.write_csv(out / "profile.csv", cols)
        s.update(profile_section_x_m=case.output.section, profile_samples=profiles[0][1]["samples"])
    window = f"averaged over t = {case.run.t_end - case.output.average_window:.3g}-{sim.t:.3g} s"
    figures.save(figures.sections_figure([section_curves(c, m) for c, m in profiles],
                                         f"{case.case.name}: sections, {window}"),
                 out / "sections.png")
    sep = separation(case, averages)
    s["recirculation"] = sep
    m = averages.grid.mean()
    shape = (averages.grid_y.size, averages.grid_x.size)
    u, v = m["u"].reshape(shape), m["v"].reshape(shape)
    field = dict(x=averages.grid_x, y=averages.grid_y, u=u, v=v, p=m["p"].reshape(shape),
                 bed_x=geo.poly[:, 0], bed_y=geo.poly[:, 1],
                 eta=averages.level.at(averages.grid_x, averages.water_level()))
    output.write_npz_arrays(out / "flow_field.npz", **field)
    figures.save(figures.flow_field_figure(field, f"{case.case.name}: velocity, {window}", sep),
                 out / "flow_field.png")
    inflow, table = inflow_pressure(case, averages)
    if inflow is not None:
        s["inflow_pressure"] = inflow
        output.write_csv(out / "inflow_pressure.csv", table)
        figures.save(figures.profile_figure(
            table["y"], table["p"], table["p_ref"], f"{case.case.name}: pressure at x = "
            f"{inflow['x_m']:.3f} m (inflow region), {window}, L2 = {inflow['l2_error']:.4f}",
            ref_label="hydrostatic", depth=inflow["depth_m"], xlabel="p (Pa)",
            xerr=table["p_std"]), out / "inflow_pressure.png")
    return s


def section_curves(cols, meta):
    """A section for figures.sections_figure: its table's columns under their CSV names
    (u_m_per_s, ...) and its numbers."""
    return {**{output.header(k): np.asarray(v) for k, v in cols.items()}, **meta}
