"""A weir: a block on the bed. A flat crest long against the head over it (broad-crested)
carries the flow through critical depth; over a thin plate (sharp-crested) the nappe
springs clear. The weir is read from the bed polyline (its
highest flat segment, above both ends of the bed) and measured on water_level.csv over the
averaging window:

- the approach section 4 crest heights P upstream of the crest's upstream edge (past the
  drawdown, as a gauge is set at 3-4 times the largest head): its depth h1, its level over
  the crest h = eta - P, its velocity U1 = q / h1 and the energy head over the crest
  H1 = h + U1^2 / (2 g);
- the discharge q over the crest's middle and the depth there, beside the critical depth
  y_c = (q^2 / g)^(1/3);
- the discharge coefficient of q = C_d (2/3)^(3/2) g^(1/2) H1^(3/2) (C_d = 1 for the ideal
  weir: critical depth 2/3 H1, no losses), against the coefficient of a rectangular,
  square-edged broad-crested weir, 0.848 for 0.08 <= H1 / L <= 0.33 (Bos 1989, Discharge
  measurement structures, 3rd ed., ILRI Publ. 20, Wageningen, section 4.2; L the crest
  length). Outside that range of H1 / L the weir is short-crested or long-crested, and no
  constant is compared;
- above H1 / L = 1.5 the nappe springs clear from the crest's upstream edge and the weir
  acts as a sharp-crested one (Bos 1989, section 1.9 and chapter 5): then also the
  coefficient of q = C_e (2/3) (2 g)^(1/2) h^(3/2), against Rehbock's (1929)
  C_e = 0.611 + 0.08 h / P, with h the head at the approach gauge (without Rehbock's
  1-mm addition to h for surface tension, which a particle model does not have)."""

import numpy as np

BOS_CD, BOS_RANGE = 0.848, (0.08, 0.33)
SHARP_CRESTED = 1.5  # H1 / L above which the nappe springs clear of the crest


def rehbock(head, P):
    """Rehbock's (1929) coefficient of a sharp-crested weir, C_e = 0.611 + 0.08 h / P."""
    return 0.611 + 0.08 * head / P


def crest(poly):
    """(x0, x1, P) of the highest flat segment of a bed polyline if it stands above both
    ends of the bed (a weir), or None."""
    poly = np.asarray(poly, float)
    flat = np.flatnonzero(np.isclose(poly[1:, 1], poly[:-1, 1]) & (poly[1:, 0] > poly[:-1, 0]))
    if not flat.size:
        return None
    k = flat[np.argmax(poly[flat, 1])]
    P = poly[k, 1]
    if not (P > poly[0, 1] and P > poly[-1, 1]):
        return None
    return float(poly[k, 0]), float(poly[k + 1, 0]), float(P)


class Weir:
    """The weir of a channel case, its gauges, and the classic relation beside it."""

    def __init__(self, case, geometry):
        self.x0, self.x1, self.P = crest(geometry.poly)
        self.g = float(case.fluid.gravity)
        self.bed = geometry.bed_height
        self.x_approach = max(self.x0 - 4.0 * self.P, 0.5 * self.x0)

    @classmethod
    def of(cls, case, geometry):
        """The case's weir, or None (no raised flat crest in its bed)."""
        return cls(case, geometry) if crest(geometry.poly) is not None else None

    def _at(self, table, x):
        """The time-mean eta and q of the water_level.csv column nearest x."""
        xs = np.unique(table["x_m"].to_numpy())
        col = table[table["x_m"] == xs[np.argmin(np.abs(xs - x))]]
        return float(col["eta_m"].mean()), float(col["q_m2_per_s"].mean()), float(col["x_m"].iloc[0])

    def summary(self, table):
        """summary.json's `weir` from water_level.csv rows within the averaging window."""
        g, P = self.g, self.P
        eta1, q1, xa = self._at(table, self.x_approach)
        h1 = eta1 - float(self.bed(np.array([xa]))[0])
        head = eta1 - P
        U1 = q1 / h1
        H1 = head + U1 ** 2 / (2.0 * g)
        eta_c, q, xc = self._at(table, 0.5 * (self.x0 + self.x1))
        cd = q / ((2.0 / 3.0) ** 1.5 * np.sqrt(g) * H1 ** 1.5)
        ratio = H1 / (self.x1 - self.x0)
        in_range = BOS_RANGE[0] <= ratio <= BOS_RANGE[1]
        return dict(crest_height_m=P, crest_length_m=self.x1 - self.x0,
                    approach_x_m=xa, approach_depth_m=h1, head_m=head,
                    energy_head_m=H1, discharge_m2_per_s=q, crest_x_m=xc,
                    crest_depth_m=eta_c - P, critical_depth_m=(q * q / g) ** (1.0 / 3.0),
                    head_over_crest_length=ratio, discharge_coefficient=float(cd),
                    bos_1989=dict(discharge_coefficient=BOS_CD if in_range else None,
                                  valid_head_over_crest_length=list(BOS_RANGE),
                                  ratio=float(cd / BOS_CD) if in_range else None),
                    sharp_crested=self._sharp_crested(q, head, ratio))

    def _sharp_crested(self, q, head, ratio):
        """The sharp-crested coefficient C_e of q = C_e (2/3) (2 g)^(1/2) h^(3/2) beside
        Rehbock's, when the nappe springs clear (H1 / L > 1.5); None otherwise."""
        if ratio <= SHARP_CRESTED:
            return None
        ce = q / ((2.0 / 3.0) * np.sqrt(2.0 * self.g) * head ** 1.5)
        ref = rehbock(head, self.P)
        return dict(discharge_coefficient=float(ce), rehbock_1929=float(ref),
                    ratio=float(ce / ref), head_over_crest_height=float(head / self.P))
