"""Reading a case: TOML and overrides, field-by-field checks, cross-field rules, and
the remarks about a valid case."""

import dataclasses
import math
import tomllib
import types
import typing

import numpy as np
import pandas as pd
import tomli_w

from ..flume import FLUMES
from ..hydraulics import log_law_mean
from . import shipped
from .fields import SECTIONS, Points, Positions
from .model import Case
from .preflight import regime_warnings


class CaseError(ValueError):
    """Bad input: names the field, its value, and what is allowed."""

    def __init__(self, key, value, allowed):
        # one line whatever the input holds: odd keys are quoted, long values cut
        key = key if key.isprintable() else repr(key)
        text = repr(value)
        # a long value is cut in the middle: a path keeps its file name
        text = text if len(text) <= 80 else text[:32] + "..." + text[-45:]
        allowed = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(allowed))
        self.key, self.value, self.allowed = key, value, allowed
        super().__init__(f"{key} = {text}: {allowed}")


def field_types(cls):
    """{field name: its annotation} of a section, Literal and unions as declared."""
    return typing.get_type_hints(cls)


def declared_type(section, name):
    """The annotation of the field section.name (e.g. Literal['dummy', 'mirror'])."""
    return field_types(SECTIONS[section])[name]


def choices_of(hint):
    """The values a Literal (or a union holding one) allows, else ()."""
    if typing.get_origin(hint) is typing.Literal:
        return typing.get_args(hint)
    return tuple(c for a in typing.get_args(hint) for c in choices_of(a))


def _base(hint):
    """The non-None, non-Literal type of an annotation (float for `float | None`)."""
    if typing.get_origin(hint) in (types.UnionType, typing.Union):
        rest = [a for a in typing.get_args(hint)
                if a is not type(None) and typing.get_origin(a) is not typing.Literal]
        return rest[0] if rest else None
    return None if typing.get_origin(hint) is typing.Literal else hint


def _range(f):
    md = f.metadata
    parts = []
    if md["lo"] is not None:
        parts.append(("> " if md["lo_open"] else ">= ") + f"{md['lo']:g}")
    if md["hi"] is not None:
        parts.append(f"<= {md['hi']:g}")
    unit = f" {md['unit']}" if md["unit"] and md["unit"] not in ("-", "dx") else ""
    return " and ".join(parts) + unit if parts else ""


def _allowed(f, hint):
    """What a field allows, in words (the error messages and the field table)."""
    choices, base = choices_of(hint), _base(hint)
    words = " or ".join(repr(c) for c in choices)
    if base is None:
        return "must be one of " + ", ".join(repr(c) for c in choices)
    if base in (float, int) and choices:
        return f"must be {words} or a number {_range(f)}".rstrip()
    if base == Points:
        if f.metadata["unit"] == "s, m/s":
            return "must be a list of [t, U_feed] pairs in s and m/s"
        return "must be a list of [x, y] points in m"
    if base == Positions:
        return "must be a list of x positions in m"
    return "must be " + _range(f) if _range(f) else ""


def _number(key, f, v, want, hint):
    if want is int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise CaseError(key, v, "must be an integer; " + _allowed(f, hint))
    elif isinstance(v, bool) or not isinstance(v, (int, float)):
        raise CaseError(key, v, "must be a number; " + _allowed(f, hint))
    if isinstance(v, float) and not math.isfinite(v):
        raise CaseError(key, v, "must be finite; " + _allowed(f, hint))
    md = f.metadata
    lo, hi = md["lo"], md["hi"]
    if lo is not None and (v < lo or (md["lo_open"] and v == lo)) or hi is not None and v > hi:
        raise CaseError(key, v, _allowed(f, hint))
    return int(v) if want is int else float(v)


def _real(c):
    return not isinstance(c, bool) and isinstance(c, (int, float)) and math.isfinite(c)


def _check(section, f, v, hint):
    """The value v of field f, checked against its declared type and range."""
    key = f"{section}.{f.name}"
    choices, base = choices_of(hint), _base(hint)
    if isinstance(v, str) and v in choices:
        return v
    if base is None or base is str:
        if not isinstance(v, str) or (choices and v not in choices):
            raise CaseError(key, v, _allowed(f, hint) or "must be a string")
        return v
    if base is bool:
        if not isinstance(v, bool):
            raise CaseError(key, v, "must be true or false")
        return v
    if base == Positions:
        if not isinstance(v, list) or not all(_real(c) for c in v):
            raise CaseError(key, v, _allowed(f, hint))
        return [float(c) for c in v]
    if base == Points:
        if not isinstance(v, list) or any(not isinstance(p, list) or len(p) != 2
                                          or not all(_real(c) for c in p) for p in v):
            raise CaseError(key, v, _allowed(f, hint))
        return [[float(a), float(b)] for a, b in v]
    if choices and isinstance(v, str):
        raise CaseError(key, v, _allowed(f, hint))
    return _number(key, f, v, base, hint)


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
        hints = field_types(cls)
        for name in raw:
            if name not in fields:
                raise CaseError(f"{sec}.{name}", raw[name],
                                "unknown field; allowed: " + ", ".join(fields))
        vals = {name: _check(sec, fields[name], v, hints[name]) for name, v in raw.items()}
        parts[sec] = cls(**vals)
    return resolve(Case(**parts))


def _feed_and_length(c):
    """U_feed (eq. 20's mean, or the log law's depth mean) and the flume length (the
    development length plus the measured section) where not given."""
    fl, flow, num = c.flume, c.flow, c.numerics
    u, length = flow.feed_velocity, fl.length
    if not FLUMES[fl.type].flowing:
        if length is None:
            raise CaseError("flume.length", None, "must be given for a tank")
        return (0.0 if u is None else u), length
    if fl.slope <= 0 and u is None:
        raise CaseError("flow.feed_velocity", None, "must be given when flume.slope <= 0 "
                        "(eq. 20 needs a positive slope)")
    if u is None:
        u = (log_law_mean(flow.depth, c.u_star, c.fluid.nu, c.bed.roughness) if c.turbulent
             else 2.0 / 3.0 * c.u_max)
    if c.flow.feed_velocity is None:
        _within_limits("flow", "feed_velocity", u, "eq. (20) or the log law")
    if length is None and fl.bed:
        length = fl.bed[-1][0]  # the bed polyline ends at the outflow
    if length is None:
        length = c.development_length(max(u, 1e-12)) + fl.measured_length
        length = math.ceil(length / num.dx) * num.dx
        _within_limits("flume", "length", length, "the development length plus "
                       "flume.measured_length")
    if length < 8 * c.h:
        raise CaseError("flume.length", length, f"must be at least 8 h = {8 * c.h:g} m")
    return u, length


def _periodic_box(c):
    """flume.type = 'periodic': a flat bed, and a length given, a whole number of
    particle spacings (the lattice must repeat after L)."""
    fl, dx = c.flume, c.numerics.dx
    if fl.type != "periodic":
        return
    if fl.length is None:
        raise CaseError("flume.length", None, "must be given for a periodic flume (it "
                        "has no development zone)")
    if fl.bed:
        raise CaseError("flume.bed", fl.bed, "must be empty for a periodic flume (its bed "
                        "is flat; the slope is flume.slope)")
    n = fl.length / dx
    if abs(n - round(n)) > 1e-6:
        raise CaseError("flume.length", fl.length, f"must be a whole number of numerics.dx = "
                        f"{dx:g} m in a periodic flume (it holds {n:.4g})")


def _clamped(c, key, value, remarks):
    """value, or run.t_end if it is longer than the run (with a remark)."""
    if value is None or value <= c.run.t_end:
        return value
    remarks.append(f"{key} = {value:g} s is longer than run.t_end = {c.run.t_end:g} s: "
                   f"{c.run.t_end:g} s is used")
    return c.run.t_end


def _output_times(c, length, remarks):
    """The output's section, averaging window, snapshot and checkpoint intervals,
    checked against the flume and clamped to the run."""
    section = c.output.section
    if section is None:
        section = FLUMES[c.flume.type].default_section(length, c.flume.measured_length)
    if not 0 < section < length:
        raise CaseError("output.section", section, f"must lie inside the flume, 0 < x < {length:g} m")
    window = c.output.average_window
    if window is None:
        window = min(0.2 * c.run.t_end, 5.0)
    o = c.output
    sections = [float(section)] + [x for x in o.sections if abs(x - section) > 1e-9]
    for x in sections[1:]:
        if not 0 < x < length:
            raise CaseError("output.sections", x, f"must lie inside the flume, 0 < x < {length:g} m")
    x_hi = FLUMES[c.flume.type].x_extent(length, c.outflow.buffer or 0.0)
    bed = c.flume.bed or [[0.0, 0.0], [1.0, 0.0]]
    for pt in o.probes:
        if not 0 <= pt[0] <= x_hi:
            raise CaseError("output.probes", pt, f"must lie inside the flume, 0 <= x <= {x_hi:g} m")
        yb = float(np.interp(pt[0], [p[0] for p in bed], [p[1] for p in bed]))
        if pt[1] <= yb:
            raise CaseError("output.probes", pt, f"must lie above the bed (at x = {pt[0]:g} m "
                            f"the bed is at y = {yb:g} m)")
    return dict(section=float(section), sections=sections,
                average_window=float(_clamped(c, "output.average_window", window, remarks)),
                interval=_clamped(c, "output.interval", o.interval, remarks),
                checkpoint_interval=_clamped(c, "output.checkpoint_interval",
                                             o.checkpoint_interval, remarks))


def _bed_polyline(c, length):
    """A bed polyline must start at the inflow (x = 0) with a flat first segment (the
    inflow columns stand on it), end at the outflow (or the tank's end wall) and stay
    inside the walls: below the inflow's water surface, above the walls' foot
    (flume.height below the inflow bed)."""
    bed = c.flume.bed
    if not bed:
        return
    xs, ys = [p[0] for p in bed], [p[1] for p in bed]
    if any(b < a for a, b in zip(xs, xs[1:])):
        raise CaseError("flume.bed", bed, "x must not decrease along the polyline (a "
                        "vertical face repeats its x: [[0.4, 0.0], [0.4, 0.06]])")
    if any(a == b and ya == yb for (a, ya), (b, yb) in zip(bed, bed[1:])):
        raise CaseError("flume.bed", bed, "has a repeated point")
    if c.bed.treatment == "mirror":
        _mirror_faces(bed)
    if len(bed) < 2 or abs(xs[0]) > 1e-9:
        raise CaseError("flume.bed", bed, "must start at the inflow, x = 0, with at least "
                        "two points")
    if abs(ys[1] - ys[0]) > 1e-9:
        raise CaseError("flume.bed", bed, "must be flat at the inflow: the first segment "
                        f"from x = 0 to x = {xs[1]:g} m must be level")
    if abs(xs[-1] - length) > 0.5 * c.numerics.dx:
        raise CaseError("flume.bed", bed, f"must end at the outflow, x = flume.length = "
                        f"{length:g} m (its last point is at x = {xs[-1]:g} m)")
    top, foot = ys[0] + c.flow.depth, ys[0] - c.flume.height
    for x, y in bed:
        if not foot < y < top:
            raise CaseError("flume.bed", [x, y], f"point at x = {x:g} m must lie inside the "
                            f"walls: above {foot:g} m (flume.height below the inflow bed) and "
                            f"below the inflow's water surface {top:g} m")


MIRROR_STEEPEST = 1.0  # dy/dx of the steepest face a mirror bed reflects correctly


def _mirror_faces(bed):
    """A mirror bed reflects each particle across its nearest segment only, so at a face
    steeper than 1:1 the ghosts of the two segments meeting at a corner overlap or leave
    a gap, and the PPE fails (a vertical face stopped at step 2, 2026-12-21; 1:1 faces
    ran): refused here, with the bed that takes them."""
    for (a, ya), (b, yb) in zip(bed, bed[1:]):
        if abs(yb - ya) > MIRROR_STEEPEST * (b - a) + 1e-12:
            raise CaseError("flume.bed", [[a, ya], [b, yb]], "is steeper than 1:1, which a "
                            "mirror bed cannot reflect (its ghosts mirror each particle "
                            "across the nearest segment only); use bed.treatment = 'dummy' "
                            "for vertical or steep faces, or slope the face at 1:1 or less")


def _tailwater(c, length):
    """outflow.level: given (above the bed at x_out and below the walls' top), or the
    uniform flow's, the bed at x_out plus flow.depth."""
    bed = c.flume.bed or [[0.0, 0.0], [length, 0.0]]
    y_out = float(np.interp(length, [p[0] for p in bed], [p[1] for p in bed]))
    level = c.outflow.level
    if level is None:
        return y_out + c.flow.depth
    top = bed[0][1] + c.flume.height
    if not y_out < level < top:
        raise CaseError("outflow.level", level, f"must lie above the bed at the outflow "
                        f"(y = {y_out:g} m) and below the walls' top ({top:g} m)")
    return float(level)


def _within_limits(section, name, value, what):
    """A derived value checked against the limits of its field, named as derived."""
    f = next(f for f in dataclasses.fields(SECTIONS[section]) if f.name == name)
    try:
        _check(section, f, value, declared_type(section, name))
    except CaseError as e:
        raise CaseError(f"{section}.{name}", value, f"{e.allowed} (derived from {what}; give "
                        "it explicitly or change those)") from None


def _combinations(c):
    """Rules between sections: resolution, inflow, bed, time step, bed polyline."""
    fl, flow, num = c.flume, c.flow, c.numerics
    if flow.depth >= fl.height:
        raise CaseError("flow.depth", flow.depth, f"must be below flume.height = {fl.height:g} m")
    if flow.depth / num.dx < 8 - 1e-9:
        raise CaseError("numerics.dx", num.dx, f"must give at least 8 particles across "
                        f"flow.depth = {flow.depth:g} m (dx <= {flow.depth / 8:g})")
    if flow.inflow_profile == "developed" and c.inflow.treatment != "buffer":
        raise CaseError("flow.inflow_profile", flow.inflow_profile,
                        "'developed' needs inflow.treatment = 'buffer' (a wall piston moves as "
                        "one block)")
    slips = c.bed.treatment == "mirror" or c.bed.wall_velocity == "slip"
    if c.bed.wall_function != "none" and not slips:
        raise CaseError("bed.wall_function", c.bed.wall_function,
                        f"needs a slipping bed, bed.treatment = 'mirror' or bed.wall_velocity "
                        f"= 'slip' (not {c.bed.wall_velocity!r}): a no-slip wall has its own "
                        "friction")
    if c.bed.wall_velocity == "slip" and c.bed.treatment != "dummy":
        raise CaseError("bed.wall_velocity", "slip", "needs bed.treatment = 'dummy' (the "
                        "mirror bed slips by its reflection; its tank walls stay no-slip)")
    if c.turbulence.model == "k-epsilon" and c.bed.wall_function != "log-law":
        raise CaseError("turbulence.model", "k-epsilon", "needs bed.wall_function = 'log-law' "
                        "on a slipping bed (bed.treatment = 'mirror', or 'dummy' with "
                        "bed.wall_velocity = 'slip'): k and eps take the wall function's u* "
                        "in the first row")
    if c.bed.roughness > 0 and c.bed.wall_function != "log-law":
        raise CaseError("bed.roughness", c.bed.roughness, "needs bed.wall_function = 'log-law' "
                        "(on a slipping bed): the particle beds have no roughness of their own")
    if isinstance(num.dt, float) and num.dt < num.dt_min:
        raise CaseError("numerics.dt", num.dt, f"must be >= numerics.dt_min = {num.dt_min:g} s")
    _standing_wave(c)
    _dam_break(c)
    _hydrograph(c)


def _hydrograph(c):
    """inflow.hydrograph: a channel's, from t = 0, times increasing, velocities >= 0; a
    normal-depth outflow needs a slope (its law)."""
    hg, key = c.inflow.hydrograph, "inflow.hydrograph"
    if c.outflow.control == "normal-depth" and c.flume.slope <= 0:
        raise CaseError("outflow.control", "normal-depth", "needs flume.slope > 0 (the "
                        "uniform flow's law gives the discharge of a depth)")
    if not hg:
        return
    if c.flume.type != "channel":
        raise CaseError(key, hg, "needs flume.type = 'channel' (an inflow to feed)")
    ts, us = [p[0] for p in hg], [p[1] for p in hg]
    if len(hg) < 2 or ts[0] != 0 or any(b <= a for a, b in zip(ts, ts[1:])):
        raise CaseError(key, hg, "must start at t = 0 and list at least two points with "
                        "t increasing")
    if min(us) < 0 or max(us) > 50:
        raise CaseError(key, hg, "velocities must be between 0 and 50 m/s")
    if c.flow.start == "rest":
        raise CaseError(key, hg, "starts at flow.feed_velocity: use flow.start = 'plug' "
                        "or 'developed' (a hydrograph from 0 ramps up by itself)")
    u = c.flow.feed_velocity
    if u is not None and abs(u - us[0]) > 1e-9 * max(1.0, u):
        raise CaseError(key, hg, f"must start at flow.feed_velocity = {u:g} m/s (or leave "
                        "that out: it is then the hydrograph's first velocity)")


def _dam_break(c):
    """flow.column_width: a column at a tank's upstream wall, narrower than the tank and
    at least 4 particles wide; not with a standing wave."""
    a, flow = c.flow.column_width, c.flow
    if a is None:
        if flow.column_height is not None:
            raise CaseError("flow.column_height", flow.column_height,
                            "needs flow.column_width (a dam break's column)")
        if c.output.wall_probes:
            raise CaseError("output.wall_probes", c.output.wall_probes,
                            "needs flow.column_width (a dam break's wall sensors)")
        return
    for y in c.output.wall_probes:
        if not 0 < y < c.flume.height:
            raise CaseError("output.wall_probes", y, "a height above the bed, below "
                            f"flume.height = {c.flume.height:g} m")
    if c.flume.type != "tank":
        raise CaseError("flow.column_width", a, "needs flume.type = 'tank' (a column "
                        "released between closed ends)")
    if not 4 * c.numerics.dx <= a < c.flume.length:
        raise CaseError("flow.column_width", a, f"must be at least 4 dx "
                        f"({4 * c.numerics.dx:g} m) and below flume.length = "
                        f"{c.flume.length:g} m (the tank beyond it is dry)")
    if flow.wave_amplitude > 0:
        raise CaseError("flow.column_width", a, "a dam break starts from a still column: "
                        "set flow.wave_amplitude = 0")


def _standing_wave(c):
    """flow.wave_amplitude: the first mode of a flat-bottomed tank, below the depth."""
    a = c.flow.wave_amplitude
    if a == 0:
        return
    if c.flume.type != "tank":
        raise CaseError("flow.wave_amplitude", a, "needs flume.type = 'tank' (a standing "
                        "wave between closed ends)")
    if c.flume.bed and any(abs(p[1] - c.flume.bed[0][1]) > 1e-12 for p in c.flume.bed):
        raise CaseError("flow.wave_amplitude", a, "needs a flat bed (flume.bed level): the "
                        "start is the linear mode of a flat-bottomed tank")
    if a >= 0.5 * c.flow.depth or a + c.flow.depth >= c.flume.height:
        raise CaseError("flow.wave_amplitude", a, f"must be below half flow.depth "
                        f"({0.5 * c.flow.depth:g} m) and keep the crest below flume.height")


def resolve(c):
    """Fill derived defaults and check cross-field rules."""
    if c.inflow.hydrograph and c.flow.feed_velocity is None:  # U_feed at t = 0
        c = dataclasses.replace(c, flow=dataclasses.replace(
            c.flow, feed_velocity=c.inflow.hydrograph[0][1]))
    if c.flow.column_height is not None:  # a dam break's column is its water depth
        c = dataclasses.replace(c, flow=dataclasses.replace(c.flow, depth=c.flow.column_height))
    _combinations(c)
    _periodic_box(c)
    u, length = _feed_and_length(c)
    _bed_polyline(c, length)
    remarks = []
    out = _output_times(c, length, remarks)
    buffer = c.outflow.buffer if c.outflow.buffer is not None else 3 * c.h
    if buffer <= 2 * c.h:
        raise CaseError("outflow.buffer", buffer, f"must be longer than 2 h = {2 * c.h:g} m")
    level = _tailwater(c, length)
    fsd = c.pressure.fs_interior_divergence
    if fsd is None:
        fsd = 1.8 if c.bed.treatment == "mirror" else 3.0
    comps = c.numerics.surface_filter_components
    if comps == "auto":
        comps = "both" if c.turbulent else "vertical"
    return dataclasses.replace(
        c,
        flume=dataclasses.replace(c.flume, length=float(length)),
        flow=dataclasses.replace(c.flow, feed_velocity=float(u)),
        output=dataclasses.replace(c.output, **out),
        outflow=dataclasses.replace(c.outflow, buffer=float(buffer), level=level),
        numerics=dataclasses.replace(c.numerics, surface_filter_components=comps),
        pressure=dataclasses.replace(c.pressure, fs_interior_divergence=float(fsd)),
        remarks=tuple(remarks),
    )


def override_strings(overrides):
    """'section.key=value' strings from a dict {"flow.depth": 0.15} or
    {"flow": {"depth": 0.15}} (values written as TOML), or the strings as given."""
    if not isinstance(overrides, dict):
        return list(overrides or ())
    out = []
    for key, value in overrides.items():
        if isinstance(value, dict):
            out += override_strings({f"{key}.{k}": v for k, v in value.items()})
            continue
        text = tomli_w.dumps({"v": value}).split("=", 1)[1].strip()
        out.append(f"{key}={text}")
    return out


def load(path, overrides=()):
    """Read, override ('section.key=value' strings, or a dict) and validate a case file,
    or a shipped case by name (`sphflume cases`)."""
    p = shipped.resolve(path)
    if not p.is_file():
        raise CaseError("case file", str(path), "no such file, and no shipped case of that "
                        "name (`sphflume cases` lists them)")
    try:
        data = tomllib.loads(p.read_text())
    except OSError as e:
        raise CaseError("case file", str(path), f"cannot be read ({e.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise CaseError("case file", str(path), f"is not valid TOML ({e})") from None
    data = apply_overrides(data, override_strings(overrides))
    data.setdefault("case", {}).setdefault("name", p.stem)
    ref = data.get("output", {}).get("reference")
    if isinstance(ref, str) and ref:  # relative to the case file, kept absolute
        data["output"]["reference"] = str((p.parent / ref).resolve())
    c = from_dict(data)
    if c.output.reference:
        measured_profiles(c.output.reference)  # a bad file is refused before the run
    return c


MEASURED_COLUMNS = ("x_m", "elevation_m", "u_m_per_s")


def measured_profiles(path):
    """The measured velocities of output.reference as a DataFrame, or a CaseError that
    names the file and what is wrong."""
    try:
        data = pd.read_csv(path)
    except (OSError, ValueError) as e:
        raise CaseError("output.reference", path, f"cannot be read as CSV ({e})") from None
    missing = [k for k in MEASURED_COLUMNS if k not in data.columns]
    if missing or len(data) == 0:
        raise CaseError("output.reference", path, "must hold the columns " + ", ".join(
            MEASURED_COLUMNS) + (f" (missing: {', '.join(missing)})" if missing else " and rows"))
    try:
        finite = np.isfinite(data[list(MEASURED_COLUMNS)].to_numpy(float)).all()
    except ValueError:
        finite = False
    if not finite:
        raise CaseError("output.reference", path, "must hold finite numbers only in "
                        + ", ".join(MEASURED_COLUMNS))
    return data


def warnings_for(c):
    """Non-fatal remarks about a valid case (printed by the runner)."""
    out = list(c.remarks) + regime_warnings(c)
    # a developed inflow has no development zone
    fed = FLUMES[c.flume.type].fed
    if (fed and c.fluid.nu > 0 and c.flow.feed_velocity > 0
            and c.flow.inflow_profile == "uniform"):
        ldev = c.development_length(c.flow.feed_velocity)
        if c.output.section < ldev:
            src = "turbulent, 4.4 Re^(1/6) D" if c.turbulent else "Durst et al. 2005"
            out.append(f"output.section = {c.output.section:g} m lies inside the estimated "
                       f"development zone ({ldev:.2f} m, {src}): the profile "
                       "will not be developed")
    if fed and c.flow.feed_velocity > 0 and c.flow.start != "developed":
        # the profile window must see fluid that entered through the inlet
        transit = c.output.section / c.flow.feed_velocity
        if c.run.t_end - c.output.average_window < transit:
            out.append(f"run.t_end = {c.run.t_end:g} s: the averaging window starts at "
                       f"{c.run.t_end - c.output.average_window:g} s, before the inflow's "
                       f"fluid reaches the section (x = {c.output.section:g} m at "
                       f"{c.flow.feed_velocity:.3g} m/s: {transit:.1f} s); the profile is "
                       "the initial fill's")
    surface = (c.flume.bed[0][1] if c.flume.bed else 0.0) + c.flow.depth
    for pt in c.output.probes:
        if pt[1] > surface:
            out.append(f"output.probes: {pt} stands above the water (y is an elevation in the "
                       f"flume frame; the surface starts at y = {surface:g} m): it reads NaN "
                       "until the water reaches it")
    if (c.turbulence.model == "mixing-length" and c.bed.treatment == "dummy"
            and c.bed.wall_velocity != "slip"):
        # the first row's l^2 |S|, its |S| taken against the no-slip wall's zero velocity,
        # becomes the bed stress (measured on turbulent-d010: the flow carried 200% of
        # g S0 (d - y) and the flume filled up); the mirror's wall function sets u*^2
        out.append("turbulence.model = 'mixing-length' over bed.treatment = 'dummy': the "
                   "closure's stress at the first row acts on the no-slip wall and drags "
                   "the flow (measured: 2x the uniform flow's shear stress, the depth "
                   "rising); use bed.wall_function = 'log-law' on a slipping bed ('mirror', "
                   "or 'dummy' with bed.wall_velocity = 'slip')")
    return out


def field_table():
    """Markdown table of every field (for the README)."""
    rows = ["| key | default | unit | allowed | meaning |", "|---|---|---|---|---|"]
    for sec, cls in SECTIONS.items():
        hints = field_types(cls)
        for f in dataclasses.fields(cls):
            d = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            rows.append(f"| `{sec}.{f.name}` | {'derived' if d is None else repr(d)} | "
                        f"{f.metadata['unit']} | {_allowed(f, hints[f.name])} | "
                        f"{f.metadata['doc']} |")
    return "\n".join(rows)
