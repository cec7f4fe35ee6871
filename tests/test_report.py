"""`sphflume report`: one self-contained HTML page whose every figure is embedded and
whose every number equals the summary, study or convergence record it names; and a
small dt series made as a study, with its order written to convergence.json."""

import base64
import json
from html.parser import HTMLParser
from pathlib import Path

import numba
import pytest

from sphflume.report.page import fmt, lookup, slug
from sphflume.report.render import write_report
from sphflume.study.make import make_study

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "tutorial.toml"
PNG = b"\x89PNG\r\n\x1a\n"


class _Page(HTMLParser):
    """The report's figures (id -> PNG bytes), numbers (source -> text) and links."""

    def __init__(self):
        super().__init__()
        self.figures, self.numbers, self.external = {}, [], []
        self._figure, self._num = None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "figure":
            self._figure = a["id"]
        if tag == "img":
            src = a["src"]
            if not src.startswith("data:image/png;base64,"):
                self.external.append(src)
            else:
                self.figures[self._figure] = base64.b64decode(src.split(",", 1)[1])
        if tag in ("link", "script") or (tag == "a" and not a.get("href", "#").startswith("#")):
            self.external.append(str(a))
        if tag == "td" and "data-source" in a:
            self._num = [a["data-source"], ""]

    def handle_data(self, data):
        if self._num is not None:
            self._num[1] += data

    def handle_endtag(self, tag):
        if tag == "td" and self._num is not None:
            self.numbers.append(tuple(self._num))
            self._num = None


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """A dt series of the tutorial (dt = 4e-3, 2e-3, 1e-3 s to t = 0.4 s) on a local
    Dask cluster of two workers."""
    out = tmp_path_factory.mktemp("report") / "tutorial-dt"
    plan = dict(kind="convergence", case=str(CASE), dt=[4e-3, 2e-3, 1e-3],
                set=["run.t_end=0.4", "output.interval=0.2", "output.average_window=0.2"])
    record = make_study(plan, out, workers=2, echo=lambda s: None)
    yield out, record
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)


@pytest.mark.slow
def test_a_dt_series_writes_its_order(study):
    out, record = study
    assert [r["status"] for r in record["runs"]] == ["finished"] * 3
    conv = json.loads((out / "convergence.json").read_text())
    assert conv["points"] == 40 and conv["parameter"] == "numerics.dt"
    assert [r["value"] for r in conv["runs"]] == [4e-3, 2e-3, 1e-3]
    e01, e12 = conv["E"]
    assert e01 > 0 and e12 > 0
    # eq. (27): E_01 / E_12 = 2^CR
    assert conv["CR"] == pytest.approx(float(__import__("numpy").log2(e01 / e12)), rel=1e-9)
    assert (out / "convergence.png").read_bytes().startswith(PNG)
    assert record["convergence"]["CR"] == conv["CR"]


def test_the_report_embeds_every_figure_and_every_number_is_its_source_s(study, tmp_path):
    out, _ = study
    run_dir = out / "dt0.002"
    html, md = write_report([str(run_dir), str(out)], tmp_path / "report",
                            markdown=tmp_path / "docs" / "validation.md",
                            missing=["validation/paper/not-yet"])
    page = _Page()
    page.feed(html.read_text())
    assert not page.external  # self-contained: nothing to fetch
    expected = {f"fig-{slug(run_dir)}-{name}" for name, f in [
        ("flow-field", "flow_field.npz"), ("profile", "profile.csv"),
        ("inflow-pressure", "inflow_pressure.csv")] if (run_dir / f).is_file()}
    expected |= {f"fig-{slug(out)}-convergence"}
    assert len(expected) >= 3 and expected <= set(page.figures)
    assert all(png.startswith(PNG) and len(png) > 5000 for png in page.figures.values())
    assert len(page.numbers) >= 20
    for source, text in page.numbers:
        path, key = source.split("#")
        value = lookup(json.loads(Path(path).read_text()), key)
        assert text == fmt(value), source
    keys = {s.split("#")[1] for s, _ in page.numbers}
    assert {"CR", "E.0", "E.1", "profile_l2_error", "provenance.commit", "wall_time_s"} <= keys
    # the Markdown page holds the same figures as files beside it
    figs = list((md.parent / "figures" / "validation").glob("*.png"))
    assert len(figs) == len(page.figures)
    assert all(f"figures/validation/{f.name}" in md.read_text() for f in figs)
    # the table of parts: their runs' wall time added up, and the parts not made yet
    walls = (json.loads((run_dir / "summary.json").read_text())["wall_time_s"]
             + json.loads((out / "study.json").read_text())["runs_wall_time_s"])
    text = md.read_text()
    assert f"The runs of these parts took {walls:,.0f} s" in text
    assert "Not made yet, so not in this report: validation/paper/not-yet." in text


def test_the_paper_is_quoted_only_beside_its_own_runs():
    """One of the paper's cases stays the paper's at another dx, duration or start, not
    in another channel or water; a user's case or another shipped one is not the paper's,
    and a page of such runs is not titled a reproduction."""
    from sphflume.case import load, shipped
    from sphflume.report.page import of_paper
    lam = shipped.path("laminar-d010")
    assert of_paper(load(lam, ["numerics.dx=0.01", "run.t_end=5", "flow.start=plug"]))
    assert not of_paper(load(lam, ["flow.depth=0.15"]))
    assert not of_paper(load(shipped.path("tutorial")))


def test_a_page_of_a_users_runs_quotes_no_paper(study, tmp_path):
    out, _ = study  # the tutorial's dt series: a shipped case that is not the paper's
    html, = write_report([str(out / "dt0.002")], tmp_path / "report")
    text = html.read_text()
    assert "<title>sphflume report</title>" in text
    assert "<th>this run</th></tr>" in text  # no column of the paper's beside it


def test_an_interrupted_invocation_is_named_and_leaves_the_studys_time_unknown(study, tmp_path,
                                                                             capsys):
    """A study stopped mid-run (its first invocation killed, the runs finished by a later
    one or a resume) records no time for that invocation: the study's wall time is then
    unknown, not the sum of the others, and the page says the invocation was interrupted."""
    import shutil

    from sphflume.report.page import study_blocks
    src, _ = study
    out = tmp_path / "tutorial-dt"
    shutil.copytree(src, out)
    rec = json.loads((out / "study.json").read_text())
    killed = dict(started="2026-12-24T00:03:31Z", runs_made=["dt0.004"], workers=2,
                  scheduler="tcp://127.0.0.1:1", threads_per_run=1)  # no wall_time_s
    rec["invocations"].insert(0, killed)
    (out / "study.json").write_text(json.dumps(rec))
    record = make_study(rec["plan"], out, echo=lambda s: None)  # every run finished: none made
    assert record["wall_time_s"] is None
    from sphflume import cli
    p = rec["plan"]
    args = ["study", "convergence", p["case"], "--dt", *map(str, p["dt"]), "--out", str(out)]
    assert cli.main(args + [a for kv in p["set"] for a in ("--set", kv)]) == 0  # no traceback
    assert record["runs_wall_time_s"] > 0
    text = " ".join(str(getattr(b, "text", "")) for b in study_blocks(out))
    assert "1 started on 2 Dask worker(s) of tcp://127.0.0.1:1, 1 thread(s) a run, interrupted" in text
    assert "wall unknown (an invocation was interrupted)" in capsys.readouterr().out
