"""Running a case: the time loop with progress, snapshots on a cadence, the
time-averaged profile, and the summary. Ctrl-C stops cleanly after writing what
the run has."""

import signal
import sys
import threading
import time
from pathlib import Path

import numpy as np
import tomli_w

from .constants import KAPPA, LOG_B
from .hydraulics import hydrostatic, log_law_profile, power_law_profile
from .io import checkpoint, figures, output
from .particles import FLUID
from .post.profiles import fit_power_law, profile_errors
from .post.run_folder import stress_budget
from .post.sampler import ProfileSampler, reference_profile
from .simulation import Simulation


def _threads(n):
    from threadpoolctl import threadpool_limits
    threadpool_limits(1)  # BLAS threads would fight numba's for the same cores
    if n:
        import numba
        numba.set_num_threads(min(n, numba.config.NUMBA_NUM_THREADS))

class OutputExists(RuntimeError):
    """The output folder holds another run."""


def _prepare(out, force):
    """Refuse to write over another run's folder unless force (then clear its files)."""
    if (out / "summary.json").exists() or (out / "checkpoint.npz").exists():
        if not force:
            raise OutputExists(f"{out}/ holds the results of another run: choose another --out, "
                               f"continue it with `sphflume resume {out}`, or pass --force to "
                               "replace it")
        for sub in ("vtu", "snapshots"):
            for f in (out / sub).glob("*"):
                f.unlink()
        for name in ("summary.json", "checkpoint.npz", "history.csv", "particles.pvd",
                     "profile.csv", "profile.png", "particles.png"):
            (out / name).unlink(missing_ok=True)


class RestartError(ValueError):
    """A --restart-from checkpoint that does not fit the case."""


def run(case, out_dir=None, quiet=False, progress=True, resume=False, force=False,
        restart=None):
    """Run a case into out_dir (or, resume=True, continue the run checkpointed there;
    or, restart = a checkpoint.npz of another run, start from that run's flow state with
    this case's settings, e.g. another dt); returns the summary dict."""
    _threads(case.run.threads)
    out = Path(out_dir or Path("results") / case.case.name)
    if not resume:
        if out.exists():
            _prepare(out, force)
        out.mkdir(parents=True, exist_ok=True)
    (out / "vtu").mkdir(exist_ok=True)
    (out / "snapshots").mkdir(exist_ok=True)
    for folder in (out, out / "vtu", out / "snapshots"):  # temporaries of a killed write
        for f in folder.glob(".*"):
            if f.is_file():
                f.unlink()
    if not resume:
        output.write_text(out / "case.toml", tomli_w.dumps(case.to_dict()))
    sim = Simulation(case)
    sampler = ProfileSampler(case, sim.geometry)
    st = dict(pvd=[], history=[], next_out=0.0, n_out=0, particle_steps=0, wall_before=0.0,
              next_ckpt=0.0, resumed=0)
    if resume:
        st = checkpoint.load(out / "checkpoint.npz", sim)
        st["resumed"] += 1
        sampler.restore(st["sampler"])
    elif restart is not None:
        _restart(sim, restart, case, st)
    ckpt_every = case.output.checkpoint_interval or case.output.interval
    summary = dict(case=case.case.name, status="running", output_dir=str(out))
    output.write_json(out / "summary.json", summary)
    history, pvd = st["history"], st["pvd"]
    t0 = time.perf_counter()
    bar = None
    if progress and not quiet:
        from tqdm import tqdm
        bar = tqdm(total=case.run.t_end, initial=sim.t, unit="s", file=sys.stderr,
                   dynamic_ncols=True, mininterval=1.0 if sys.stderr.isatty() else 30.0,
                   bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}] {postfix}")
    status, reason = "finished", None

    def record():
        """One line of history.csv: the instantaneous profile against the reference."""
        res = sampler.profile(sim)
        row = dict(t=sim.t, step=sim.step_no, particles=sim.n_active, dt=sim.dt or 0.0,
                   u_bed=float(res[0, 0]), u_top=float(res[-1, 0]))
        if case.flume.type == "channel" and case.u_max > 0:
            ref = reference_profile(case, sampler.y, sim.geometry.depth, res[:, 0])
            row["l2_error"] = float(profile_errors(res[:, 0], ref)[0])
        history.append(row)
        output.write_text(out / "history.csv", ",".join(history[0]) + "\n" + "".join(
            ",".join(f"{v:.6g}" for v in r.values()) + "\n" for r in history))

    def snapshot():
        record()
        name = f"step_{st['n_out']:05d}.vtu"
        extra = sim.point_fields()
        output.write_vtu(out / "vtu" / name, sim.parts, extra)
        output.write_npz(out / "snapshots" / f"step_{st['n_out']:05d}.npz", sim.parts, sim.t,
                         sim.step_no, extra)
        pvd.append((sim.t, f"vtu/{name}"))
        output.write_pvd(out / "particles.pvd", pvd)
        st["n_out"] += 1

    def save_checkpoint():
        st["sampler"] = sampler.state()
        st["wall_before"] = wall_before + time.perf_counter() - t0
        checkpoint.save(out / "checkpoint.npz", sim, st)

    wall_before = st["wall_before"]
    stop = [None]  # the name of the signal that asked the run to stop

    def on_signal(signum, frame):
        # only a flag: an exception raised from a handler can land inside a numba or
        # scipy call and come out as a SystemError; the loop stops after the step
        stop[0] = signal.Signals(signum).name

    # SIGTERM (kill, a batch system's time limit) and SIGINT stop the run as Ctrl-C does,
    # also when it was started in the background, where the shell ignores SIGINT
    handlers = {}
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            handlers[sig] = signal.signal(sig, on_signal)
    try:
        while sim.t < case.run.t_end - 1e-12:
            if stop[0]:
                raise KeyboardInterrupt
            if sim.t + 1e-12 >= st["next_out"]:
                if case.output.vtu:
                    snapshot()
                else:
                    record()
                st["next_out"] += case.output.interval
            if sim.t + 1e-12 >= st["next_ckpt"]:
                st["next_ckpt"] += ckpt_every
                save_checkpoint()
            dt = sim.step()
            st["particle_steps"] += sim.n_active
            sampler.maybe_sample(sim)
            if bar is not None and (sim.step_no % 10 == 0):
                a = sim.accounting()
                bar.set_postfix_str(f"dt={dt:.2e} N={sim.n_active} ppe={sim.ppe.last_iterations} "
                                    f"in={a['particles_created']} out={a['particles_deleted']} "
                                    f"lost={a['particles_lost']}", refresh=False)
                # update() redraws at most once a mininterval (30 s into a log file)
                bar.update(min(sim.t, case.run.t_end) - bar.n)
    except KeyboardInterrupt:
        status, reason = "interrupted", stop[0] or "Ctrl-C"
    except Exception as e:  # numerical failure: keep what we have, report it
        status, reason = "failed", f"{type(e).__name__}: {e} (t = {sim.t:.6g} s)"
    finally:
        for sig, old in handlers.items():
            signal.signal(sig, old)
        if bar is not None:
            bar.n = min(sim.t, case.run.t_end)
            bar.close()
    wall = wall_before + time.perf_counter() - t0
    if status != "failed":
        save_checkpoint()  # the end state, so `resume --t-end` goes on from here
    if case.output.vtu and status != "failed":
        snapshot()
    elif status == "failed":
        # the failing state, for ParaView, beside the last good checkpoint
        try:
            output.write_vtu(out / "vtu" / "failed.vtu", sim.parts)
        except Exception:  # a state that cannot be written is reported below anyway
            pass
    summary.update(_finish(case, sim, sampler, out, wall, st["particle_steps"]))
    summary["status"] = status
    summary["state_digest"] = checkpoint.state_digest(sim.parts)
    summary["resumed"] = st["resumed"]
    if reason:
        summary["reason"] = reason
    output.write_json(out / "summary.json", summary)
    return summary


def _restart(sim, path, case, st):
    """Load another run's flow state into sim (a fresh run from there: new history,
    profile average and outputs; simulated time goes on from the checkpoint's)."""
    n_boundary = sim.parts.n_boundary
    try:
        checkpoint.load(path, sim)
    except (OSError, ValueError, KeyError) as e:
        raise RestartError(f"--restart-from = {str(path)!r}: not a sphflume checkpoint ({e})") from None
    if sim.parts.n_boundary != n_boundary:
        raise RestartError(f"--restart-from = {str(path)!r}: its geometry ({sim.parts.n_boundary} "
                           f"boundary particles) is not this case's ({n_boundary}): flume, bed, "
                           "depth and dx must be the same")
    if sim.t >= case.run.t_end:
        raise RestartError(f"--restart-from = {str(path)!r}: it is at t = {sim.t:g} s, not before "
                           f"run.t_end = {case.run.t_end:g} s")
    sim.ppe.reset_counters()
    sim.dt = None
    st.update(next_out=sim.t, next_ckpt=sim.t)


def _finish(case, sim, sampler, out, wall, particle_steps):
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
    if case.flume.type == "channel":
        if case.turbulent:
            s["u_star_m_per_s"] = case.u_star
        else:
            s["u_max_eq20_m_per_s"] = case.u_max
        s["feed_velocity_m_per_s"] = case.flow.feed_velocity
    mean = sampler.mean()
    if mean is None:
        return s
    uv, pm = mean
    u = uv[:, 0]
    y = sampler.y
    if case.flume.type == "channel":
        depth = sim.geometry.depth
        u_ref = reference_profile(case, y, depth, u)
        s.update(profile_section_x_m=case.output.section, profile_samples=sampler.n,
                 near_bed_u_m_per_s=float(u[0]), near_bed_u_ref_m_per_s=float(u_ref[0]))
        title = f"{case.case.name}: x = {case.output.section:.2f} m"
        extra, plots = {}, {}
        if case.u_max > 0:  # eq. (20) needs a positive slope
            l2, linf = profile_errors(u, u_ref)
            s.update(profile_l2_error=round(l2, 5), profile_max_error=round(linf, 5))
            title += f", L2 = {l2:.3f}"
        if case.turbulent and case.u_max > 0:
            m, u_m = fit_power_law(y, u, depth)
            u_log = log_law_profile(y, case.u_star, case.fluid.nu)
            l2_log, _ = profile_errors(u, u_log)
            s.update(fitted_m=round(m, 3), profile_l2_error_log_law=round(l2_log, 5))
            u_fit = power_law_profile(y, depth, u_m, m)
            extra = {"u_log_law": u_log, "u_power_fit": u_fit}
            plots = {f"log law (kappa = {KAPPA}, B = {LOG_B})": u_log,
                     f"eq. (21) fitted, m = {m:.2f}": u_fit}
            title += f", m = {m:.2f}"
        output.write_profile_csv(out / "profile.csv", y, u, u_ref, extra)
        figures.plot_profile(out / "profile.png", y, u, u_ref, title, plots,
                            "eq. (21), m = 6" if case.turbulent else "eq. (20)")
        if case.flume.slope > 0:
            try:  # the averaging window's snapshots, as `sphflume budget` reads them
                meta = stress_budget(out, case=case, geometry=sim.geometry)[1]
                s["shear_stress_carried"] = round(meta["carried_fraction"], 4)
            except ValueError:  # no snapshot in the window: no budget
                pass
    else:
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
    figures.plot_particles(out / "particles.png", P, f"{case.case.name}, t = {sim.t:.2f} s")
    return s
