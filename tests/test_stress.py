"""The TibiaStress FMU through FMPy: closed forms, the chapter's with/without-muscles comparison, in-vivo magnitudes, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from support import DATA, Slave, fmu_path

NAME = "TibiaStress"
CORTICES = ("anterior", "posterior", "medial", "lateral")


@pytest.fixture
def fmu():
    s = Slave(NAME)
    yield s
    s.fmu.freeInstance()


def sections(s: Slave, n: int, what: str) -> np.ndarray:
    return np.array(s.get(*[f"{what}[{k}]" for k in range(1, n + 1)]))


def cortex(s: Slave, n: int, what: str = "sigma") -> dict[str, np.ndarray]:
    return {c: sections(s, n, f"{what}_{c}") for c in CORTICES}


def test_validate():
    assert validate_fmu(str(fmu_path(NAME))) == []


def test_axial_load_is_p_over_a(fmu):
    """Collinear axial joint reactions (the femur pushes the tibia distally, the talus back): P = -F, sigma = P/A everywhere."""
    f = 800.0
    fmu.init(F_knee_zeta=f, F_ankle_zeta=-f)
    n = 51
    area = sections(fmu, n, "A")
    for c, sigma in cortex(fmu, n).items():
        assert sigma == pytest.approx(-f / area / 1e6, rel=1e-9), c
    assert fmu["sigma_min"] == pytest.approx((-f / area / 1e6).min(), rel=1e-9)


def test_sections_and_their_geometry(fmu):
    fmu.init(n_sections=11, length=0.40)
    z = sections(fmu, 13, "zeta")
    assert z[:11] == pytest.approx(np.linspace(0, 0.40, 11))
    assert z[11] == z[12] == pytest.approx(0.40)  # slots past n_sections repeat the last section
    area = sections(fmu, 11, "A")
    # A cortical shell of a few hundred mm^2 at midshaft (in-vivo pQCT: about 300-450 mm^2).
    assert 250e-6 < area[5] < 500e-6
    i_xi, i_eta, i_eta_xi = (sections(fmu, 11, k) for k in ("I_xi", "I_eta", "I_eta_xi"))
    assert np.all(i_xi > 0) and np.all(i_eta > 0) and np.all(i_xi * i_eta > i_eta_xi**2)


def test_pure_sagittal_bending(fmu):
    """Equal and opposite couples about xi at the ends: pure bending, no axial stress on the neutral (xi) axis."""
    m = 20.0
    fmu.init(M_knee_xi=m, M_ankle_xi=-m)
    s = cortex(fmu, 51)
    assert np.abs(s["medial"]).max() < 1e-9 * np.abs(s["anterior"]).max()
    assert np.all(np.sign(s["anterior"]) == -np.sign(s["posterior"]))
    # The load does not change along the bone, so the stress varies only with the section.
    assert np.argmax(np.abs(s["anterior"])) == np.argmin(sections(fmu, 51, "I_xi"))


def stance(s: Slave, with_muscles: bool = True, **extra):
    """A stance-like instant: joint reactions of about body weight (the skeleton's, muscles as joint torques), and
    the stance tibia's muscles: soleus pulling distally from the posterior proximal shaft, the patellar ligament
    (vasti) pulling proximally at the tibial tuberosity."""
    loads = dict(F_knee_zeta=780.0, F_ankle_zeta=-780.0)  # collinear, along the knee-ankle line
    if with_muscles:
        loads |= {
            "muscle[1].F_zeta": 2000.0, "muscle[1].F_eta": -150.0, "muscle[1].r_zeta": 0.12, "muscle[1].r_eta": -0.012,
            "muscle[2].F_zeta": -1400.0, "muscle[2].F_eta": 250.0, "muscle[2].r_zeta": 0.05, "muscle[2].r_eta": 0.02,
        }
    s.init(**(loads | extra))


def test_muscles_dominate_the_stress(fmu):
    """The chapter: computed from joint reactions alone (NM) the stress is underestimated by about an order of
    magnitude. The FMU computes both cases from the same inputs. Along the shaft (the ends, whose thin metaphyseal
    shell stands in for trabecular bone, left out) the muscles' bending multiplies the axial NM stress several times
    over already with these moderate forces."""
    stance(fmu)
    shaft = slice(5, 46)
    full, nm = cortex(fmu, 51), cortex(fmu, 51, "sigma_nm")
    peak = max(np.abs(full[c][shaft]).max() for c in CORTICES)
    peak_nm = max(np.abs(nm[c][shaft]).max() for c in CORTICES)
    assert peak > 3 * peak_nm
    # Stance bends the tibia posteriorly: compression posterior, tension anterior (Yang et al. 2014).
    assert full["posterior"][25] < 0 < full["anterior"][25]
    # In vivo, walking strains at the midshaft mean about 5-15 MPa and tens of MPa at most (REFERENCE-DATA.md 4).
    assert 5.0 < max(abs(full[c][25]) for c in CORTICES) < 30.0
    assert max(abs(fmu["sigma_max"]), abs(fmu["sigma_min"])) < 60.0
    assert peak_nm < 5.0


def test_nm_case_equals_the_full_case_without_muscles(fmu):
    stance(fmu, with_muscles=False)
    full, nm = cortex(fmu, 51, "sigma"), cortex(fmu, 51, "sigma_nm")
    for c in CORTICES:
        assert np.array_equal(full[c], nm[c]), c


def test_outputs_follow_the_inputs_at_each_step(fmu):
    stance(fmu)
    s0 = fmu["sigma_min"]
    fmu.step(1e-3)
    fmu.set(**{"muscle[1].F_zeta": 4000.0})
    s1 = fmu["sigma_min"]  # direct feedthrough: no step needed
    fmu.step(1e-3)
    assert s1 == fmu["sigma_min"] and s1 != s0


def test_zero_length_is_an_error(fmu):
    fmu.fmu.setupExperiment(startTime=0.0)
    fmu.set(length=0.0)
    fmu.fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu.fmu.exitInitializationMode()
    assert any("bone length" in m for m in fmu.log.messages(3)), fmu.log.text()


def test_negative_length_and_too_few_sections_are_refused(fmu):
    with pytest.raises(FMICallException):
        fmu.set(length=-0.4)
    with pytest.raises(FMICallException):
        fmu.set(n_sections=1)


def test_attachment_outside_the_bone_is_a_discard(fmu):
    stance(fmu)
    fmu.set(**{"muscle[1].r_eta": 0.2})
    assert fmu.raw_do_step(1e-3) == 2
    assert any("outside" in m for m in fmu.log.messages(2)), fmu.log.text()
    fmu.fmu.reset()
    stance(fmu)
    fmu.step(1e-3)


def test_nan_load_is_refused(fmu):
    stance(fmu)
    with pytest.raises(FMICallException):
        fmu.set(F_knee_zeta=float("nan"))


# --- unsymmetric sections (section = polygon): the product of inertia and the coupling of the bending planes ---

MM = 1e-3


def angle_section(a: float, b: float, t: float) -> list[tuple[float, float]]:
    """An unequal angle: a leg a x t along eta and a leg t x (b - t) on it along xi (m), counter-clockwise."""
    return [(0.0, 0.0), (a, 0.0), (a, t), (t, t), (t, b), (0.0, b)]


def angle_properties(a: float, b: float, t: float):
    """Closed form from two rectangles and the parallel-axis theorem: A, centroid, int eta^2, int xi^2, int eta xi."""
    rects = [(0.0, a, 0.0, t), (0.0, t, t, b)]  # (eta0, eta1, xi0, xi1)
    area = sum((e1 - e0) * (x1 - x0) for e0, e1, x0, x1 in rects)
    ce = sum((e1 - e0) * (x1 - x0) * (e0 + e1) / 2 for e0, e1, x0, x1 in rects) / area
    cx = sum((e1 - e0) * (x1 - x0) * (x0 + x1) / 2 for e0, e1, x0, x1 in rects) / area
    ee = xx = ex = 0.0
    for e0, e1, x0, x1 in rects:
        w, h, ar = e1 - e0, x1 - x0, (e1 - e0) * (x1 - x0)
        de, dx = (e0 + e1) / 2 - ce, (x0 + x1) / 2 - cx
        ee += h * w**3 / 12 + ar * de**2
        xx += w * h**3 / 12 + ar * dx**2
        ex += ar * de * dx
    return area, (ce, cx), ee, xx, ex


def ray_exit(poly, origin, d):
    """The farthest point where the ray origin + s d (s > 0) crosses the polygon's edges (the cortex point)."""
    best = None
    n = len(poly)
    for k in range(n):
        p, q = np.array(poly[k]), np.array(poly[(k + 1) % n])
        m = np.array([[d[0], p[0] - q[0]], [d[1], p[1] - q[1]]])
        if abs(np.linalg.det(m)) < 1e-30:
            continue
        s, u = np.linalg.solve(m, p - np.array(origin))
        if s > 0 and 0 <= u <= 1 and (best is None or s > best):
            best = s
    return np.array(d) * best


def polygon_parameters(poly, hole=None) -> dict:
    v = {"section": "polygon", "polygon_n": len(poly), "hole_n": len(hole) if hole else 0}
    for k, (e, x) in enumerate(poly, start=1):
        v[f"polygon[{k}].eta"], v[f"polygon[{k}].xi"] = e, x
    for k, (e, x) in enumerate(hole or [], start=1):
        v[f"hole[{k}].eta"], v[f"hole[{k}].xi"] = e, x
    return v


@pytest.mark.parametrize("dims, m_eta, m_xi", [
    ((60 * MM, 40 * MM, 20 * MM), 50.0, 0.0),   # the FMU's default polygon, bending about eta alone
    ((45 * MM, 70 * MM, 22 * MM), -20.0, 35.0),  # another unequal angle, a moment with both components
])
def test_unsymmetric_section_pure_bending_against_the_principal_axes_form(fmu, dims, m_eta, m_xi):
    """Pure bending (equal and opposite couples at the ends) of an unequal-angle section, whose I_eta_xi is not zero.
    Expected values from the textbook principal-axes form of unsymmetric bending (e.g. Hibbeler, Mechanics of
    Materials, "Unsymmetric bending"; Boresi & Schmidt, Advanced Mechanics of Materials, "Nonsymmetrical bending of
    straight beams"): with principal centroidal axes (u, v), u at theta_p from eta, tan 2 theta_p =
    2 I_eta_xi / (int eta^2 - int xi^2), sigma = M_u v / I_u - M_v u / I_v (I_u = int v^2, I_v = int u^2; the
    chapter's right-handed sign convention M_u = int sigma v dA), and the neutral axis at alpha from u with
    tan alpha = (I_u / I_v) tan phi, phi the angle of the moment vector from u. The FMU uses the chapter's formula in
    eta, xi with I_eta_xi; neither the section's properties nor the cortex points are taken from the FMU."""
    a, b, t = dims
    poly = angle_section(a, b, t)
    fmu.init(**polygon_parameters(poly), n_sections=5,
             M_knee_eta=m_eta, M_knee_xi=m_xi, M_ankle_eta=-m_eta, M_ankle_xi=-m_xi)
    area, (ce, cx), ee, xx, ex = angle_properties(a, b, t)
    n = 5
    assert sections(fmu, n, "A") == pytest.approx(area, rel=1e-12)
    assert sections(fmu, n, "I_xi") == pytest.approx(ee, rel=1e-12)     # I_xi = int eta^2
    assert sections(fmu, n, "I_eta") == pytest.approx(xx, rel=1e-12)    # I_eta = int xi^2
    assert sections(fmu, n, "I_eta_xi") == pytest.approx(ex, rel=1e-12)
    assert ex < -0.1 * np.sqrt(ee * xx)  # well away from symmetric

    th = 0.5 * np.arctan2(2 * ex, ee - xx)
    c, s = np.cos(th), np.sin(th)
    i_v = ee * c * c + xx * s * s + 2 * ex * s * c  # int u^2
    i_u = ee * s * s + xx * c * c - 2 * ex * s * c  # int v^2
    # internal moment on the +zeta face: it balances the knee couple, so it is minus it
    me, mx = -m_eta, -m_xi
    mu, mv = me * c + mx * s, -me * s + mx * c
    centre = (ce, cx)
    dirs = {"anterior": (1.0, 0.0), "posterior": (-1.0, 0.0), "lateral": (0.0, 1.0), "medial": (0.0, -1.0)}  # right tibia
    got = cortex(fmu, n)
    pts = {}
    for site, d in dirs.items():
        p = ray_exit([(e - ce, x - cx) for e, x in poly], (0.0, 0.0), d)
        pts[site] = p
        u, v = p[0] * c + p[1] * s, -p[0] * s + p[1] * c
        expected = (mu * v / i_u - mv * u / i_v) / 1e6
        assert got[site] == pytest.approx(expected, rel=1e-9, abs=1e-9), site
    assert centre  # the section was placed off the origin: the FMU centres it
    # The coupling: bending about eta alone stresses the cortex on the eta axis (where xi = 0), which a section
    # symmetric about eta never does.
    if m_xi == 0.0:
        assert abs(got["anterior"][0]) > 1.0 and got["anterior"][0] * got["posterior"][0] < 0
    # The neutral axis from the FMU's stresses (sigma = A_ xi - B_ eta through the centroid in pure bending),
    # against the textbook angle.
    b_ = -got["anterior"][2] / pts["anterior"][0]
    a_ = got["lateral"][2] / pts["lateral"][1]
    beta_fmu = np.arctan2(b_, a_) % np.pi
    phi = np.arctan2(mv, mu)
    alpha = np.arctan(i_u / i_v * np.tan(phi))
    beta_book = (th + alpha) % np.pi
    assert min(abs(beta_fmu - beta_book), np.pi - abs(beta_fmu - beta_book)) < 1e-9
    # and it is not where a symmetric-section formula (I_eta_xi ignored) would put it
    beta_naive = np.arctan2(mx / ee, me / xx) % np.pi
    assert min(abs(beta_fmu - beta_naive), np.pi - abs(beta_fmu - beta_naive)) > np.radians(5)
    print(f"\nangle {a / MM:.0f} x {b / MM:.0f} x {t / MM:.0f} mm: theta_p = {np.degrees(th):.2f} deg, "
          f"neutral axis {np.degrees(beta_fmu):.2f} deg from eta (textbook {np.degrees(beta_book):.2f}, "
          f"ignoring I_eta_xi {np.degrees(beta_naive):.2f})")


def clipped_first_moments(rects, axis: int, cut: float):
    """First moments (int eta dA, int xi dA) of the part of a union of rectangles (eta0, eta1, xi0, xi1) where
    coordinate `axis` (0 = eta, 1 = xi) is >= cut."""
    se = sx = 0.0
    for r in rects:
        lo, hi = list(r[:2]), list(r[2:])
        box = [lo, hi]  # [[eta0, eta1], [xi0, xi1]]
        box[axis] = [max(box[axis][0], cut), box[axis][1]]
        (e0, e1), (x0, x1) = box
        if e1 > e0 and x1 > x0:
            ar = (e1 - e0) * (x1 - x0)
            se += ar * (e0 + e1) / 2
            sx += ar * (x0 + x1) / 2
    return se, sx


@pytest.mark.parametrize("f_eta, f_xi", [(400.0, 0.0), (0.0, 300.0), (-250.0, 350.0)])
def test_unsymmetric_section_transverse_shear_against_an_independent_slice_balance(fmu, f_eta, f_xi):
    """Transverse shear of the unequal angle (I_eta_xi != 0) under a constant shear force: knee force F, ankle force
    -F and the ankle couple L zeta x F that balances them (so P = -F and dM/dzeta = zeta x F all along). Expected
    values from the equilibrium along zeta of the part S beyond the centroidal chord through each cortex point
    (Jourawski): tau = (1 / chord) int_S d(sigma)/d(zeta) dA, with d(sigma)/d(zeta) from the principal-axes form
    of the bending stress (as in the bending test) and the first moments of S from the two rectangles. The chapter's
    formula in eta, xi with its I_eta_xi terms is what the FMU computes."""
    a, b, t = 60 * MM, 40 * MM, 20 * MM
    poly = angle_section(a, b, t)
    length = 0.4
    fmu.init(**polygon_parameters(poly), n_sections=5, length=length,
             F_knee_eta=f_eta, F_knee_xi=f_xi, F_ankle_eta=-f_eta, F_ankle_xi=-f_xi,
             M_ankle_eta=-length * f_xi, M_ankle_xi=length * f_eta)  # L zeta x F = (0, -L F_xi, L F_eta)
    area, (ce, cx), ee, xx, ex = angle_properties(a, b, t)
    th = 0.5 * np.arctan2(2 * ex, ee - xx)
    c, s = np.cos(th), np.sin(th)
    i_v = ee * c * c + xx * s * s + 2 * ex * s * c
    i_u = ee * s * s + xx * c * c - 2 * ex * s * c
    dme, dmx = -f_xi, f_eta  # d M / d zeta = zeta x F_knee = (0, -F_xi, F_eta)
    dmu, dmv = dme * c + dmx * s, -dme * s + dmx * c

    def dsigma_int(se, sx):
        """int_S d(sigma)/d(zeta) dA for first moments (se, sx) of S about the centroid: the stress is linear."""
        su, sv = se * c + sx * s, -se * s + sx * c
        return dmu * sv / i_u - dmv * su / i_v

    rects = [(0.0 - ce, a - ce, 0.0 - cx, t - cx), (0.0 - ce, t - ce, t - cx, b - cx)]
    # chord parallel to eta through the anterior and posterior points (xi = 0): S = {xi >= 0}, chord length h
    h = a  # at xi = 0 (15 mm up the 20 mm leg) the material runs the whole 60 mm
    tau_xi = dsigma_int(*clipped_first_moments(rects, 1, 0.0)) / h / 1e6
    # chord parallel to xi through the medial and lateral points (eta = 0): S = {eta >= 0}, chord length w
    w = t  # at eta = 0 (25 mm along) only the 20 mm leg
    tau_eta = dsigma_int(*clipped_first_moments(rects, 0, 0.0)) / w / 1e6
    n = 5
    for site in ("anterior", "posterior"):
        assert sections(fmu, n, f"tau_zeta_xi_{site}") == pytest.approx(tau_xi, rel=1e-9, abs=1e-12), site
    for site in ("medial", "lateral"):
        assert sections(fmu, n, f"tau_zeta_eta_{site}") == pytest.approx(tau_eta, rel=1e-9, abs=1e-12), site
    # the product of inertia matters: the same slice balance with I_eta_xi dropped (sigma = M_eta xi / I_eta -
    # M_xi eta / I_xi) is well off
    naive = lambda se, sx: dme * sx / xx - dmx * se / ee  # noqa: E731
    naive_xi = naive(*clipped_first_moments(rects, 1, 0.0)) / h / 1e6
    naive_eta = naive(*clipped_first_moments(rects, 0, 0.0)) / w / 1e6
    print(f"\nF = ({f_eta}, {f_xi}) N: tau_zeta_xi {tau_xi:.4f} MPa (I_eta_xi dropped: {naive_xi:.4f}), "
          f"tau_zeta_eta {tau_eta:.4f} MPa (dropped: {naive_eta:.4f})")
    assert max(abs(tau_xi - naive_xi), abs(tau_eta - naive_eta)) > 0.1 * max(abs(tau_xi), abs(tau_eta))
    # and the bending stress grows linearly from the knee (P constant)
    z = sections(fmu, n, "zeta")
    ant = sections(fmu, n, "sigma_anterior")
    assert np.allclose(np.diff(ant) / np.diff(z), (ant[-1] - ant[0]) / length, rtol=1e-9, atol=1e-12)


def test_the_parametric_section_has_no_coupling(fmu):
    """The comparison case: the default (parametric) tibia is symmetric about eta, so I_eta_xi is zero to round-off and
    bending about eta alone leaves the cortex on the eta axis unstressed."""
    fmu.init(M_knee_eta=50.0, M_ankle_eta=-50.0)
    n = 51
    i_eta_xi, i_eta = sections(fmu, n, "I_eta_xi"), sections(fmu, n, "I_eta")
    assert np.abs(i_eta_xi).max() < 1e-12 * i_eta.min()
    s = cortex(fmu, n)
    assert np.abs(s["anterior"]).max() < 1e-9 * np.abs(s["lateral"]).max()


def test_hollow_polygon_section(fmu):
    """A square tube as polygon and hole: A and I in closed form, I_eta_xi zero, axial stress P/A."""
    ao, ai = 30 * MM, 20 * MM
    sq = lambda h: [(-h / 2, -h / 2), (h / 2, -h / 2), (h / 2, h / 2), (-h / 2, h / 2)]  # noqa: E731
    fmu.init(**polygon_parameters(sq(ao), list(reversed(sq(ai)))), n_sections=3, F_knee_zeta=900.0, F_ankle_zeta=-900.0)
    assert sections(fmu, 3, "A") == pytest.approx(ao**2 - ai**2, rel=1e-12)
    assert sections(fmu, 3, "I_eta") == pytest.approx((ao**4 - ai**4) / 12, rel=1e-12)
    assert np.abs(sections(fmu, 3, "I_eta_xi")).max() < 1e-12 * (ao**4 - ai**4)
    assert cortex(fmu, 3)["medial"] == pytest.approx(-900.0 / (ao**2 - ai**2) / 1e6, rel=1e-12)


@pytest.mark.parametrize("poly, hole, message", [
    ([(0, 0), (0.03, 0.01), (0.03, 0), (0, 0.02)], None, "not a simple polygon"),          # a bow tie
    ([(0, 0), (0.01, 0), (0.02, 0)], None, "not positive"),                                # collinear: no area
    ([(0, 0), (0.02, 0), (0.02, 0.02), (0, 0.02)], [(0.005, 0.005), (0.03, 0.005), (0.03, 0.015)], "outer contour"),
    ([(0, 0), (0.02, 0), (0.02, 0.02), (0, 0.02)], [(0.005, 0.005), (0.01, 0.005)], "vertices"),  # a 2-vertex hole
])
def test_invalid_section_polygon_is_an_error(fmu, poly, hole, message):
    """Section data that are not a valid polygon are refused at initialization (fmi2Error) with a message."""
    fmu.fmu.setupExperiment(startTime=0.0)
    fmu.set(**polygon_parameters(poly, hole))
    fmu.fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu.fmu.exitInitializationMode()
    errors = fmu.log.messages(3)
    assert any("section polygon" in m and message in m for m in errors), fmu.log.text()


def test_distributed_residual_follows_the_section_areas(fmu):
    """residual = distribute (the default) spreads a net load by the bone's mass: an unbalanced axial knee force F is
    taken up along the bone in proportion to the section area, so the axial force is P(zeta) = -F (1 - S(zeta) / S(L)),
    S the integral of A from the knee, here the trapezoidal sum of the FMU's own section areas (exact for the area
    linear between sections, which is how the FMU interpolates it). Not the uniform spreading it replaced, P linear in
    zeta: the wide, thin-walled plateau takes up more of it than the shaft."""
    f = 100.0
    fmu.init(F_knee_zeta=f)  # nothing balances it
    n = 51
    z, area = sections(fmu, n, "zeta"), sections(fmu, n, "A")
    s = np.concatenate([[0.0], np.cumsum(0.5 * (area[1:] + area[:-1]) * np.diff(z))])
    p_expected = -f * (1 - s / s[-1])
    for c, sigma in cortex(fmu, n).items():
        assert sigma * area * 1e6 == pytest.approx(p_expected, rel=1e-9, abs=1e-9 * f), c
    p_uniform = -f * (1 - z / z[-1])
    assert np.abs(p_expected - p_uniform).max() > 0.05 * f


def test_uniform_residual_is_linear_along_the_bone(fmu):
    """residual = uniform (the distribute of before issue 14): the same unbalanced force taken up uniformly, P linear."""
    f = 100.0
    fmu.init(F_knee_zeta=f, residual="uniform")
    n = 51
    z, area = sections(fmu, n, "zeta"), sections(fmu, n, "A")
    assert cortex(fmu, n)["anterior"] * area * 1e6 == pytest.approx(-f * (1 - z / z[-1]), rel=1e-9, abs=1e-9 * f)


# --- section = published: adult tibiae at 20-80 % of the length (data/tibia_csg_bertsatos2025.csv) ---

PUBLISHED = DATA / "tibia_csg_bertsatos2025.csv"
STATIONS = (0.20, 0.35, 0.50, 0.65, 0.80)
N21 = 21  # sections every 5 % of L: the stations are sections 5, 8, 11, 14, 17


def published_rows() -> list[dict]:
    """The published means in SI (m^2, m^4): Ix = int eta^2 (about the mediolateral axis), Iy = int xi^2."""
    import csv

    with open(PUBLISHED) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return [{"s": float(r["station_percent"]) / 100, "A": float(r["area_mm2"]) * 1e-6,
             **{k: float(r[f"{k.lower()}_mm4"]) * 1e-12 for k in ("Ix", "Iy", "Imin", "Imax")}} for r in rows]


def principal(i_eta, i_xi, i_eta_xi):
    """Principal values and the angle theta of the I_max axis from +xi towards +eta, deg."""
    m, h = (i_eta + i_xi) / 2, np.sqrt(((i_xi - i_eta) / 2) ** 2 + i_eta_xi**2)
    return m + h, m - h, 0.5 * np.degrees(np.arctan2(-2 * i_eta_xi, i_xi - i_eta))


def station_index(s: float) -> int:
    return round(s * (N21 - 1))


def test_published_section_at_the_stations(fmu):
    """At each station the FMU's section has the published mean area and principal second moments (1e-6: the annulus
    polygon), its I_xi and I_eta are the published I_x, I_y to half the mismatch of their traces (the means of
    I_x + I_y and I_max + I_min differ by up to 0.43 %), and its principal angle is the one those four means fix,
    cos 2 theta = (I_x - I_y) / (I_max - I_min) (the data hold no angle; the sign is the model's: theta > 0 on a
    right tibia). I_eta_xi is not zero and falls 16-fold from 20 to 80 % as the data give."""
    fmu.init(section="published", n_sections=N21)
    got = {k: sections(fmu, N21, k) for k in ("A", "I_eta", "I_xi", "I_eta_xi")}
    pe = []
    for row in published_rows():
        k = station_index(row["s"])
        a, ie, ix, iex = (got[n][k] for n in ("A", "I_eta", "I_xi", "I_eta_xi"))
        imax, imin, theta = principal(ie, ix, iex)
        assert a == pytest.approx(row["A"], rel=1e-6)
        assert imax == pytest.approx(row["Imax"], rel=1e-6) and imin == pytest.approx(row["Imin"], rel=1e-6)
        assert ix == pytest.approx(row["Ix"], rel=6e-3) and ie == pytest.approx(row["Iy"], rel=6e-3)
        expected = 0.5 * np.degrees(np.arccos((row["Ix"] - row["Iy"]) / (row["Imax"] - row["Imin"])))
        assert theta == pytest.approx(expected, abs=1e-4)
        # |I_eta_xi| the four means fix (the tensor with the published principal values and I_x - I_y)
        mag = np.sqrt(((row["Imax"] - row["Imin"]) / 2) ** 2 - ((row["Ix"] - row["Iy"]) / 2) ** 2)
        assert -iex == pytest.approx(mag, rel=1e-6)
        pe.append(iex)
    assert np.all(np.array(pe) < 0) and pe[0] / pe[-1] > 10


def test_published_section_between_and_beyond_the_stations(fmu):
    """Linear in A, I_max, I_min and theta between the stations; the nearest station's section beyond 20-80 %."""
    n = 41  # every 2.5 %: 27.5 % is half-way from the 20 % to the 35 % station
    fmu.init(section="published", n_sections=n)
    got = [sections(fmu, n, k) for k in ("A", "I_eta", "I_xi", "I_eta_xi")]
    rows = published_rows()
    half = [principal(got[1][k], got[2][k], got[3][k]) for k in (8, 11, 14)]  # 20, 27.5, 35 %
    assert got[0][11] == pytest.approx((rows[0]["A"] + rows[1]["A"]) / 2, rel=1e-6)
    for j in range(3):  # I_max, I_min, theta at 27.5 % are the means of those at 20 and 35 %
        assert half[1][j] == pytest.approx((half[0][j] + half[2][j]) / 2, rel=1e-6)
    for k in range(0, 8):
        assert [g[k] for g in got] == pytest.approx([g[8] for g in got], rel=1e-12)
    for k in range(33, n):
        assert [g[k] for g in got] == pytest.approx([g[32] for g in got], rel=1e-12)


def test_published_section_mirrored_on_a_left_tibia(fmu):
    fmu.init(section="published", n_sections=N21)
    right = [sections(fmu, N21, k) for k in ("A", "I_eta", "I_xi", "I_eta_xi")]
    fmu.fmu.freeInstance()
    left_fmu = Slave(NAME)
    left_fmu.init(section="published", side="left", n_sections=N21)
    left = [sections(left_fmu, N21, k) for k in ("A", "I_eta", "I_xi", "I_eta_xi")]
    fmu.fmu = left_fmu.fmu  # freed by the fixture
    for r, g in zip(right[:3], left[:3]):
        assert g == pytest.approx(r, rel=1e-9)
    assert left[3] == pytest.approx(-right[3], rel=1e-9)


@pytest.mark.parametrize("m_eta, m_xi", [(40.0, 0.0), (-15.0, 30.0)])
def test_published_section_pure_bending_against_the_principal_axes_form(fmu, m_eta, m_xi):
    """Pure bending of the published tibia: at every station sigma at the four cortex points against the textbook
    principal-axes form with the PUBLISHED I_max, I_min and the angle they fix, the cortex points on the equivalent
    ellipse in closed form (semi-axes from A, I_max, I_min) -- nothing taken from the FMU; 2e-4: the cortex points
    of its 360-gon lie within 5e-5 of the ellipse."""
    fmu.init(section="published", n_sections=N21, M_knee_eta=m_eta, M_knee_xi=m_xi, M_ankle_eta=-m_eta,
             M_ankle_xi=-m_xi)
    got = cortex(fmu, N21)
    me, mx = -m_eta, -m_xi  # the internal moment on the +zeta face
    dirs = {"anterior": (1.0, 0.0), "posterior": (-1.0, 0.0), "lateral": (0.0, 1.0), "medial": (0.0, -1.0)}
    for row in published_rows():
        k = station_index(row["s"])
        theta = 0.5 * np.arccos((row["Ix"] - row["Iy"]) / (row["Imax"] - row["Imin"]))  # I_max axis from xi to eta
        th = np.pi / 2 - theta  # the same axis u from eta towards xi, as in the angle-section test
        c, s = np.cos(th), np.sin(th)
        i_u, i_v = row["Imax"], row["Imin"]  # about u (int v^2) and about v
        q = 4 * np.pi * np.sqrt(i_u * i_v) / row["A"] ** 2
        k2 = (q - 1) / (q + 1)
        ab = row["A"] / (np.pi * (1 - k2))
        a, b = np.sqrt(ab / np.sqrt(i_u / i_v)), np.sqrt(ab * np.sqrt(i_u / i_v))  # along u (short), along v
        mu, mv = me * c + mx * s, -me * s + mx * c
        for site, d in dirs.items():
            du, dv = d[0] * c + d[1] * s, -d[0] * s + d[1] * c
            t = 1 / np.sqrt((du / a) ** 2 + (dv / b) ** 2)
            u, v = t * du, t * dv
            expected = (mu * v / i_u - mv * u / i_v) / 1e6
            assert got[site][k] == pytest.approx(expected, rel=2e-4), (row["s"], site)
        if m_xi == 0.0:  # bending about eta alone stresses the cortex on the eta axis: the product of inertia at work
            # (8 % of the lateral stress at 80 %, where I_eta_xi is smallest; below 1e-9 on the parametric tibia)
            assert abs(got["anterior"][k]) > 0.05 * abs(got["lateral"][k])
