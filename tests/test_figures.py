"""sphflume.figures: the flow field drawn to the water surface with vectors that do not
merge and a true-scale panel that fills its place, the bed drawn under a mirror bed,
titles that are not cut, and no offset text on the convergence differences."""

import numpy as np
from matplotlib.collections import QuadMesh
from matplotlib.quiver import Quiver

from sphflume import figures


def _field(eta=0.101):
    """A 2 dx grid (dx = 0.0125) over a 0.1 m flow whose top wet node is 0.094 m:
    nodes above it never sampled water."""
    x = np.arange(0.0125, 2.0, 0.025)
    y = np.arange(0.00625, 0.15, 0.025)
    u = np.where(y[:, None] < 0.095, 0.2 * y[:, None] / 0.1 + 0 * x, np.nan)
    return dict(x=x, y=y, u=u, v=np.where(np.isfinite(u), 0.0, np.nan), bed_x=np.array([-5.0, 5.0]),
                bed_y=np.array([0.0, 0.0]), eta=np.full(x.size, eta))


def test_the_field_reaches_the_averaged_surface():
    f = _field()
    filled = figures.fill_to_surface(f["y"], f["u"], f["eta"])
    top = f["y"][np.isfinite(filled[:, 0])].max()
    assert top - 0.0125 < 0.101 <= top + 0.0125  # the node whose cell holds the surface
    fig = figures.flow_field_figure(f, "test")
    mesh = [c for c in fig.axes[0].collections if isinstance(c, QuadMesh)][0]
    assert mesh.get_clip_path() is not None  # the colour stops at the surface, not above
    poly = figures.water_polygon(f["x"], f["eta"], f["bed_x"], f["bed_y"], -0.05)
    assert np.allclose(poly[: f["x"].size, 1], 0.101)


def test_vectors_never_merge_and_the_true_scale_panel_fills_its_place():
    fig = figures.flow_field_figure(_field(), "test")
    fig.canvas.draw()
    for ax in fig.axes[:2]:
        q = [c for c in ax.collections if isinstance(c, Quiver)][0]
        n = np.unique(q.X).size
        speed = np.ma.array(np.hypot(q.U, q.V), mask=q.Umask)  # the wet vectors
        assert speed.max() / q.scale < 1.0 / n  # shorter than the spacing
    height = sum(ax.get_window_extent().height for ax in fig.axes[:2])
    assert height > 0.6 * fig.bbox.height


def test_a_mirror_bed_is_drawn():
    from sphflume import case as C
    from sphflume.simulation import Simulation
    bed = [[0.0, 0.0], [0.3, 0.0], [0.4, 0.05], [0.6, 0.05], [0.7, 0.0], [1.0, 0.0]]
    c = C.from_dict({"flume": {"slope": 4e-4, "length": 1.0, "bed": bed}, "fluid": {"nu": 1e-4},
                     "numerics": {"dx": 0.0125}, "bed": {"treatment": "mirror"}})
    sim = Simulation(c)
    fig = figures.particles_figure(sim.parts, "weir", bed=sim.geometry.poly)
    lines = [ln for ln in fig.axes[0].lines if np.isclose(np.max(ln.get_ydata()), 0.05)]
    assert lines, "the weir's crest is not drawn"


def test_a_long_title_is_wrapped_not_cut():
    title = ("trench: pressure at x = 0.048 m (inflow region), averaged over t = 36-40 s, "
             "L2 = 0.0151, with more words than one line holds")
    fig = figures.profile_figure(np.linspace(0, 0.1, 9), np.ones(9), np.ones(9), title,
                                 ref_label="hydrostatic", xlabel="p (Pa)", xerr=np.ones(9))
    fig.canvas.draw()
    box = fig.axes[0].title.get_window_extent()
    assert box.x0 >= 0 and box.x1 <= fig.bbox.width and box.y1 <= fig.bbox.height
    assert "more words" in fig.axes[0].get_title()


def test_the_convergence_differences_carry_their_scale_in_the_label():
    y = np.linspace(0.005, 0.195, 40)
    conv = dict(y_m=y, u_m_per_s=[y, y + 2e-3, y + 2.5e-3], parameter="numerics.dx",
                u_law_m_per_s=y, CR=1.2, E=[2e-3, 5e-4], depth_m=0.2, case="c",
                runs=[dict(value=0.01), dict(value=0.005), dict(value=0.0025)])
    fig = figures.convergence_figure(conv)
    fig.canvas.draw()
    ax = fig.axes[1]
    assert ax.xaxis.get_offset_text().get_text() == ""
    assert "1e-3" in ax.get_xlabel()
