"""The report's content as a list of blocks (headings, paragraphs, tables, figures),
built from run folders and study folders; render.py writes it as HTML or Markdown.
Every number in a table is a Num that names the file and key it was read from."""

import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .. import figures
from ..case import CaseError, load, shipped
from ..case.compare import differences
from ..dam_break import BUCHNER, REFERENCES, references_apply, wall_records
from . import paper

# the order the paper calls first order: it reads its CR(dt) = 0.98 and 1.02 as O(dt)
FIRST_ORDER = 0.9


@dataclass(frozen=True)
class Num:
    """A number read from `source` ("FOLDER/FILE#key.path")."""
    value: object
    source: str

    def text(self):
        return fmt(self.value)


@dataclass(frozen=True)
class Heading:
    text: str
    anchor: str


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Table:
    header: tuple
    rows: list  # each a tuple of cells: str or Num


@dataclass(frozen=True)
class Figure:
    """A figure of the page: its file name, the PNG (bytes) and its caption. A block
    list under construction holds the matplotlib Figure in `image`; blocks_for()
    turns it into PNG bytes."""
    name: str
    image: object
    caption: str


def slug(folder):
    """A name for a folder's anchors and figure files: its last two path parts
    (`laminar-d020-dx/dx0.01` -> `laminar-d020-dx-dx0.01`), or one if it has one."""
    parts = [p for p in Path(folder).parts if p not in ("/", ".", "..")][-2:]
    return re.sub(r"[^A-Za-z0-9._-]", "-", "-".join(parts))


def fmt(v):
    """How a number is written in the report (the test reads it back the same way)."""
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def lookup(data, key):
    """data["a"]["b"][0] for key "a.b.0" (None where a part is missing)."""
    for part in key.split("."):
        if isinstance(data, list) and part.isdigit() and int(part) < len(data):
            data = data[int(part)]
        elif isinstance(data, dict) and part in data:
            data = data[part]
        else:
            return None
    return data


class Source:
    """A JSON file of a folder, whose values become Nums."""

    def __init__(self, folder, name):
        self.folder, self.name = str(folder), name
        p = Path(folder) / name
        self.data = json.loads(p.read_text()) if p.is_file() else {}

    def num(self, key):
        v = lookup(self.data, key)
        return None if v is None else Num(v, f"{self.folder}/{self.name}#{key}")


def _rows(src, items):
    """Table rows (label, Num, paper) for the keys the file holds."""
    rows = []
    for label, key, said in items:
        n = src.num(key)
        if n is not None:
            rows.append((label, n, said if said is not None else ""))
    return rows


def _meta_rows(src, items):
    return [(label, n) for label, n, _ in _rows(src, [(a, b, None) for a, b in items])]


def run_blocks(folder):
    """The blocks of one run folder."""
    d = Path(folder)
    case = load(d / "case.toml")
    s = Source(folder, "summary.json")
    name = case.case.name
    blocks = [Heading(f"Run {name} ({d})", f"run-{slug(d)}"),
              Paragraph((case.case.description or "") + ". " + _against_shipped(case))]
    blocks.append(Table(("run", "value"), _meta_rows(s, [
        ("status", "status"), ("simulated time (s)", "t_end_s"), ("steps", "steps"),
        ("particles", "particles_total"), ("wall time (s)", "wall_time_s"),
        ("particle-steps per second", "particle_steps_per_s"),
        ("commit", "provenance.commit"), ("host", "provenance.host"),
        ("CPU", "provenance.cpu"), ("cores", "provenance.cores"),
        ("threads", "provenance.threads"), ("made (UTC)", "provenance.date")])))
    if "provenance" not in s.data:
        blocks.append(Paragraph("This run's summary records no commit or machine (made "
                                "before sphflume recorded them)."))
    said_m = paper.fitted_m(case) if case.turbulent else None
    results = _rows(s, [
        ("relative L2 error against eq. (20)" if not case.turbulent else
         "relative L2 error against eq. (21), m = 6", "profile_l2_error",
         paper.LAMINAR if not case.turbulent else None),
        ("fitted m of eq. (21)", "fitted_m", said_m),
        ("relative L2 error against the log law", "profile_l2_error_log_law", None),
        ("near-bed u (m/s)", "near_bed_u_m_per_s", None),
        ("near-bed u of " + ("eq. (21), m = 6" if case.turbulent else "eq. (20)") + " (m/s)",
         "near_bed_u_ref_m_per_s", None),
        ("inflow pressure: relative L2 against hydrostatic", "inflow_pressure.l2_error",
         paper.INFLOW_PRESSURE),
        ("inflow pressure: noise (std / bed pressure)", "inflow_pressure.noise", None),
        ("separation x (m)", "recirculation.separation_x_m", paper.TRENCH),
        ("reattachment x (m)", "recirculation.reattachment_x_m", None),
        ("recirculation length (m)", "recirculation.recirculation_length_m", None),
        ("its height above the bed (m)", "recirculation.recirculation_height_m", None),
        ("near-bed flow (Simpson 1989)", "recirculation.state", None),
        ("backflow fraction's peak, dx above the bed", "recirculation.backflow_fraction.peak",
         None),
        ("its x (m)", "recirculation.backflow_fraction.x_m", None),
        ("reversed wall stress from x (m)", "recirculation.reversed_wall_stress.from_x_m", None),
        ("reversed wall stress to x (m)", "recirculation.reversed_wall_stress.to_x_m", None),
        ("dam break: front / Martin & Moyce (1952) - 1, mean",
         "dam_break.references.martin_moyce_1952.mean_relative_difference", None),
        ("dam break: front / Koshizuka & Oka (1996) - 1, mean",
         "dam_break.references.koshizuka_oka_1996.mean_relative_difference", None),
        ("dam break: T when the front meets the far wall", "dam_break.front_at_wall_T", None),
        ("dam break: far-wall sensor's plateau, p / (rho g H)",
         "dam_break.wall_pressure.0.plateau_mean", None),
        ("its plateau in Buchner's (2002) record",
         "dam_break.wall_pressure.0.buchner_2002.plateau_mean", None),
        ("dam break: the sensor's rise, t sqrt(g / H)", "dam_break.wall_pressure.0.impact_T",
         None),
        ("its rise in Buchner's record", "dam_break.wall_pressure.0.buchner_2002.impact_T",
         None),
        ("weir: discharge coefficient C_d", "weir.discharge_coefficient", None),
        ("weir: Bos's (1989) C_d", "weir.bos_1989.discharge_coefficient", None),
        ("weir: energy head over the crest H1 (m)", "weir.energy_head_m", None),
        ("hydraulic jump: Fr1", "hydraulic_jump.froude_upstream", None),
        ("hydraulic jump: y2 / y1", "hydraulic_jump.measured_ratio", None),
        ("hydraulic jump: Belanger's y2 / y1", "hydraulic_jump.belanger_ratio", None),
        ("hydraulic jump: the toe's drift (m/s)", "hydraulic_jump.toe_drift_m_per_s", None),
        ("flood wave: celerity of the rise's middle (m/s)", "flood_wave.celerity_m_per_s", None),
        ("flood wave: the diffusion wave's (Hayami 1951)",
         "flood_wave.diffusion_wave_celerity_m_per_s", None),
        ("flood wave: the kinematic wave's, dq/dD (Lighthill & Whitham 1955)",
         "flood_wave.kinematic_celerity_mid_m_per_s", None),
        ("particles lost", "particles_lost", None),
        ("particles reflected at a wall (numerics.leak)", "particles_reflected", None)])
    for i, ln in enumerate((s.data.get("inflow_pressure") or {}).get("lines", [])[1:], 1):
        at = f"inflow pressure at x = {ln['x_m']:.3g} m"
        results += [(f"{at}: relative L2", s.num(f"inflow_pressure.lines.{i}.l2"), ""),
                    (f"{at}: noise", s.num(f"inflow_pressure.lines.{i}.noise"), "")]
    if case.flume.bed and "separation_x_m" not in (s.data.get("recirculation") or {}):
        results.append(("recirculation", "none found", paper.TRENCH))
    if of_paper(case):
        blocks.append(Table(("result", "this run", "Tan et al. (2015)"), results))
    else:  # a user's case: nothing of the paper's to stand beside it
        blocks.append(Table(("result", "this run"), [r[:2] for r in results]))
    blocks += _run_figures(d, case, s)
    return blocks


# what a run may change in one of the paper's cases and stay that case: its resolution,
# its duration, its outputs and its start, not the channel, the water or the models
SAME_RUN = ("numerics.", "run.", "output.", "flow.start", "flow.jitter")


def of_paper(case):
    """True if the case is one of the paper's runs (cases/paper.csv), changed at most in
    its resolution, duration, outputs and start (and what follows from them): only then
    does the report quote the paper beside it."""
    source = shipped.path(case.case.name)
    if case.case.name not in shipped.paper_cases() or source is None:
        return False
    try:
        own = {k: v for k, _, v in differences(load(source), case) if k.startswith(SAME_RUN)}
        return not differences(load(source, own), case)
    except CaseError:
        return False


def folder_of_paper(folder):
    """of_paper for a run folder, or for every run of a study folder."""
    d = Path(folder)
    if (d / "study.json").is_file():
        runs = Source(folder, "study.json").data.get("runs", [])
        return bool(runs) and all((d / r["folder"] / "case.toml").is_file()
                                  and of_paper(load(d / r["folder"] / "case.toml")) for r in runs)
    return of_paper(load(d / "case.toml"))


def _against_shipped(case):
    """How the run's case stands to the shipped case file of its name: the command that
    makes it again, with the fewest --set (fields that follow from others left out)."""
    name = case.case.name
    source = shipped.path(name)
    if source is None:
        return "Not a shipped case."
    try:
        sets = {k: v for k, _, v in differences(load(source), case)}
        for key in list(sets):
            fewer = {k: v for k, v in sets.items() if k != key}
            try:
                if not differences(load(source, fewer), case):
                    sets = fewer
            except CaseError:
                pass
    except CaseError:
        return "Not a shipped case."
    line = " ".join(f"--set {k}={fmt(v)}" for k, v in sets.items())
    return f"Made again by `sphflume run {name}{' ' + line if line else ''}`."


def _run_figures(d, case, s):
    """The run's figures, drawn from its files by the functions that drew them for the
    run (sphflume.figures)."""
    out, name = [], case.case.name
    if (d / "flow_field.npz").is_file():
        with np.load(d / "flow_field.npz") as z:
            field = {k: z[k] for k in z.files}
        out.append(Figure(f"{slug(d)}-flow-field", figures.flow_field_figure(
            field, f"{name}: time-averaged velocity", s.data.get("recirculation")),
            "Figs. 2, 3, 5: the time-averaged velocity, vectors and streamlines"))
    if (d / "front.csv").is_file():
        front = pd.read_csv(d / "front.csv")
        refs = REFERENCES if references_apply(case.flow.depth, case.flow.column_width) else {}
        out.append(Figure(f"{slug(d)}-front", figures.front_figure(
            front, refs, f"{name}: the surge front"),
            "the dam break's surge front against the experiments"))
        probes = case.output.wall_probes
        if probes:
            H = case.flow.depth
            recs = wall_records(front, probes, case.fluid.gravity, H,
                                case.fluid.rho0 * case.fluid.gravity * H)
            buchner = lookup(s.data, "dam_break.wall_pressure.0.buchner_2002")
            out.append(Figure(f"{slug(d)}-wall-pressure", figures.wall_pressure_figure(
                recs, BUCHNER if buchner else None, f"{name}: the far wall's pressure"),
                "the dam break's pressure on the far wall"))
    profile = pd.read_csv(d / "profile.csv") if (d / "profile.csv").is_file() else {}
    if "u_ref_m_per_s" in profile:  # a uniform bed upstream (else the sections show it)
        law = "eq. (21), m = 6" if case.turbulent else "eq. (20)"
        extra = {}
        if "u_power_fit_m_per_s" in profile:
            extra[f"eq. (21), fitted m = {s.data.get('fitted_m', 0):.2f}"] = \
                profile["u_power_fit_m_per_s"]
        if "u_log_law_m_per_s" in profile:
            extra["log law"] = profile["u_log_law_m_per_s"]
        fig = figures.profile_figure(
            profile["y_m"], profile["u_m_per_s"], profile["u_ref_m_per_s"],
            f"{name}: x = {s.data.get('profile_section_x_m', 0):.2f} m", extra, law)
        which = "Figs. 6, 7, A1" if case.turbulent else "Fig. 4"
        out.append(Figure(f"{slug(d)}-profile", fig,
                          f"{which}: time-averaged velocity profile at the section against {law}"))
    sections = _section_curves(d, s)
    if sections:
        out.append(Figure(f"{slug(d)}-sections", figures.sections_figure(
            sections, f"{name}: sections"),
            "Fig. A3: time-averaged u at the sections over the changed bed"
            if case.flume.bed else "time-averaged u at the measured sections"))
    if (d / "inflow_pressure.csv").is_file():
        t = pd.read_csv(d / "inflow_pressure.csv")
        out.append(Figure(f"{slug(d)}-inflow-pressure", figures.profile_figure(
            t["y_m"], t["p_Pa"], t["p_ref_Pa"], f"{name}: inflow pressure",
            ref_label="hydrostatic", xlabel="p (Pa)", xerr=t["p_std_Pa"]),
            "Fig. A4: pressure on the inflow line against hydrostatic"))
    return out


def _section_curves(d, s):
    """The sections of a run folder (sections/x_*.csv), each with its numbers from
    summary.json, as figures.sections_figure takes them."""
    meta = {round(m["x_m"], 3): m for m in s.data.get("sections", [])}
    out = []
    for p in sorted((d / "sections").glob("x_*.csv")) if (d / "sections").is_dir() else []:
        t = pd.read_csv(p)
        x = float(p.stem[2:])
        numbers = dict(x_m=x, bed_m=float(t["bed_m"].iloc[0]), depth_m=float(t["depth_m"].iloc[0]))
        numbers.update({k: v for k, v in meta.get(round(x, 3), {}).items() if k == "reference"})
        out.append({**{c: t[c].to_numpy() for c in t.columns}, **numbers})
    return out


RUN_ROWS = [("L2 against the log law", "profile_l2_error_log_law"), ("fitted m", "fitted_m"),
            ("depth at the section - d (mm)", "section_depth_minus_d_mm"),
            ("discharge at the section / the feed's", "section_discharge_over_feed"),
            ("period / linear theory's - 1", "standing_wave.period_error"),
            ("decay rate (1/s)", "standing_wave.decay_per_s")]


def _invocation(i):
    """What one invocation of a study made, and on what; an interrupted one left no time."""
    where = (f"{i.get('workers')} Dask worker(s) of {i.get('scheduler')}, "
             f"{i.get('threads_per_run')} thread(s) a run")
    if "wall_time_s" not in i:
        return f"{len(i['runs_made'])} started on {where}, interrupted"
    return f"{len(i['runs_made'])} made on {where}, in {i['wall_time_s']:.0f} s"


def study_blocks(folder):
    """The blocks of one study folder: its runs, its wall time and, for a convergence
    series, the order against the paper's with Figs. 8-10."""
    d = Path(folder)
    st = Source(folder, "study.json")
    runs = st.data.get("runs", [])
    made = [i for i in st.data.get("invocations", []) if i.get("runs_made")]
    how = "; ".join(_invocation(i) for i in made)
    blocks = [Heading(f"Study {d.name} ({st.data.get('kind')})", f"study-{slug(d)}"),
              Paragraph(f"Case {st.data.get('plan', {}).get('case')}, {len(runs)} runs: "
                        f"{how or 'none made by the study'}.")]
    rows = []
    for i, r in enumerate(runs):
        for label, key in (("status", "status"), ("wall time (s)", "wall_time_s"),
                           ("steps", "steps"), ("particles", "particles_total")):
            n = st.num(f"runs.{i}.{key}")
            if n is not None:
                rows.append((f"{r['name']}: {label}", n))
        # what each run says of itself beside the series' measure (the log law, the level)
        rows += [(f"{r['name']}: {label}", n)
                 for label, n in _meta_rows(Source(d / r["folder"], "summary.json"), RUN_ROWS)]
    rows += _meta_rows(st, [("study wall time (s)", "wall_time_s"),
                            ("sum of the runs' wall times (s)", "runs_wall_time_s")])
    blocks.append(Table(("study", "value"), rows))
    conv_path = d / "convergence.json"
    if conv_path.is_file():
        blocks += _convergence_blocks(d, Source(folder, "convergence.json"))
    elif st.data.get("kind") == "sweep":  # each run of a sweep is a result of its own
        for r in runs:
            if (d / r["folder"] / "summary.json").is_file():
                blocks += run_blocks(d / r["folder"])
    return blocks


# a kept study's note of what was measured to explain its CR (written by hand, kept in
# validation/ beside the study's outputs)
WHY = "why.md"


def _convergence_blocks(d, cv):
    c = cv.data
    said = paper.order(c["parameter"], c.get("turbulent"))
    rows = [("CR, eq. (24)/(27)", cv.num("CR"), f"{said}" if said else "")]
    if c["CR"] == "unresolved":  # the order solved all the same, marked as noise
        rows.append(("CR from differences within twice their noise", cv.num("CR_measured"), ""))
    rows.append(("first order or better, as the paper finds", _first_order(c["CR"]), ""))
    if "normalised" in c:  # the turbulent figures' U/U_max
        rows.append(("CR of U/U_max", cv.num("normalised.CR"), ""))
    unit = c.get("unit", "m/s")
    for i in range(len(c["E"])):
        rows.append((f"E between runs {i + 1} and {i + 2} ({unit})", cv.num(f"E.{i}"), ""))
        n = cv.num(f"noise.{i}")
        if n is not None:
            rows.append((f"its noise ({unit})", n, ""))
    for i, r in enumerate(c["runs"]):
        rows.append((f"{r['name']}: L2 against {c.get('law')}", cv.num(f"runs.{i}.l2_vs_law"), ""))
        n = cv.num(f"runs.{i}.l2_vs_richardson")
        if n is not None:
            rows.append((f"{r['name']}: L2 against the Richardson profile", n, ""))
    sym = "Figs. 8 and 10" if c["parameter"].endswith("dx") else "Fig. 9"
    caption = (f"{sym}: profiles of the series on {c['points']} points over the depth, "
               "their differences, and the near-bed region")
    if c.get("quantity") == "standing wave":
        caption = (f"the standing wave's amplitude on {c['points']} times against linear "
                   "theory, and the differences of consecutive runs (an extension: the "
                   "paper's Fig. 9 is a steady profile)")
    blocks = [Table(("convergence", "this study", "Tan et al. (2015)"), rows)]
    why = d / WHY
    if why.is_file():  # the measured reason where the series differs from the paper
        blocks.append(Paragraph(f"Why ({why}): " + " ".join(why.read_text().split())))
    return blocks + [Figure(f"{slug(d)}-convergence", figures.convergence_figure(c), caption)]


def _first_order(cr):
    """Whether a series' CR agrees with the paper's finding of first order, and why not."""
    if cr == "unresolved":
        return "not measured: the finer difference is within twice its noise"
    if not cr == cr:  # NaN
        return "no order: a difference is zero"
    if cr < 0:
        return "no: each refinement changes the result more than the one before (CR < 0)"
    return "yes" if cr >= FIRST_ORDER else f"no: below first order ({FIRST_ORDER})"


def _part_row(folder):
    """(folder, what, status, commit, wall time of its runs) of one run or study folder."""
    d = Path(folder)
    if (d / "study.json").is_file():
        st = Source(folder, "study.json")
        runs = st.data.get("runs", [])
        first = Source(d / runs[0]["folder"], "summary.json") if runs else st
        done = sum(r.get("status") == "finished" for r in runs)
        case = Path(str(st.data.get("plan", {}).get("case"))).stem
        return (str(d), f"{st.data.get('kind')} of {case}", f"{done} of {len(runs)} runs finished",
                first.num("provenance.commit") or "", st.num("runs_wall_time_s") or "")
    s = Source(folder, "summary.json")
    return (str(d), f"run of {s.data.get('case')}", s.data.get("status", "?"),
            s.num("provenance.commit") or "", s.num("wall_time_s") or "")


def overview_blocks(folders, missing=()):
    """The page's first table: each part, what it is, the commit that made it and its
    runs' wall time, their sum (one after another on the machines they name), and the
    parts not made yet."""
    rows = [_part_row(f) for f in folders]
    total = sum(r[4].value for r in rows if isinstance(r[4], Num))
    blocks = [Heading("Parts of this report", "parts"),
              Table(("part", "what", "status", "commit", "wall time of its runs (s)"), rows),
              Paragraph(f"The runs of these parts took {total:,.0f} s ({total / 3600:.1f} h) "
                        "one after another, each on the threads its table names.")]
    if missing:
        blocks.append(Paragraph("Not made yet, so not in this report: " + ", ".join(missing)
                                + "."))
    return blocks


def blocks_for(folders, missing=()):
    """The report's blocks for run and study folders, in the order given, after the
    table of parts (a Figure's image is its PNG); `missing`: parts expected but not made."""
    out = overview_blocks(folders, missing)
    for f in folders:  # figures become PNG bytes folder by folder (few open at once)
        blocks = study_blocks(f) if (Path(f) / "study.json").is_file() else run_blocks(f)
        out += [Figure(b.name, figures.png_bytes(b.image), b.caption)
                if isinstance(b, Figure) else b for b in blocks]
    return out
