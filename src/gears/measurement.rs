//! What goes on the drawing of a cut gear: tooth thickness allowances and the generating profile
//! shift x_E they give, the manufactured root diameter, the span W_k, the measurement over (for
//! an internal gear, between) two balls M_dK with the ball's contact diameter, the chordal tooth
//! thickness and height, and the backlash of a mesh from the allowances and the centre distance
//! tolerance.
//!
//! References: ISO 21771:2007 (5.4: span W_k Eq. (92), measurement over balls, chordal
//! thickness on the virtual spur gear; sign convention: internal gears have negative z and
//! diameters, a positive x or A_sn thickens the teeth of either kind); DIN 3960:1987 (x_E =
//! x + A_sn / (2 m_n tan α_n)); DIN 3967:1978 (the allowance conversions A_Wk = A_sn cos α_n and
//! the backlash j_t, j_n). The ball between two teeth is worked in the tests from the involute
//! itself.

use serde::Serialize;

pub use crate::design::manufacturing::{CenterDistanceSpec, GearSpec, ThicknessSpec};
use crate::error::FitError;
use crate::gears::involute::{Involute, inv, inv_inverse};
use crate::gears::mesh::{CutGear, Mesh};
use crate::gears::tolerances::{Accuracy, accuracy};
use crate::ids::{GearId, MeshId, RatedGear, RatedMesh};
use crate::units::DEG_PER_RAD;

/// Measuring ball (and pin) diameters the ball is chosen from, mm: the graded sets of gear
/// measuring balls (0.5 mm steps to 10 mm, then the R10/R20-like steps of the larger sets).
/// Not a standard's table: the KISSsoft report's 28.000 and 25.000 mm are members, 27 and 26 are
/// not. A design can give its own ball.
pub const BALL_SERIES_MM: [f64; 36] = [
    1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0, 9.0, 10.0,
    11.0, 12.0, 14.0, 16.0, 18.0, 20.0, 22.0, 25.0, 28.0, 30.0, 32.0, 35.0, 40.0, 45.0,
];

/// Thickness allowances and what follows from them (upper, lower).
#[derive(Debug, Clone, Serialize)]
pub struct Allowances {
    /// Where they come from: `DIN 3967 cd25` or `given`.
    pub source: String,
    /// A_sne, A_sni, mm.
    pub normal_thickness_mm: [f64; 2],
    /// Transverse allowances A_ste, A_sti = A_sn / cos β, mm.
    pub transverse_thickness_mm: [f64; 2],
    /// Generating profile shift x_E = x + A_sn / (2 m_n tan α_n) (DIN 3960:1987).
    pub generating_profile_shift: [f64; 2],
    /// Manufactured root diameter d_fE = d_f + 2 m_n (x_E − x), magnitudes, mm.
    pub root_diameter_mm: [f64; 2],
}

/// The span over k teeth (external gears).
#[derive(Debug, Clone, Serialize)]
pub struct Span {
    /// k.
    pub teeth_spanned: u32,
    /// W_k without allowance, mm.
    pub nominal_mm: f64,
    /// W_k with A_sne and A_sni: W_k + A_sn cos α_n (DIN 3967), mm.
    pub with_allowances_mm: Option<[f64; 2]>,
    /// Smallest face width that holds the measurement, W_k sin β_b, mm.
    pub min_face_width_mm: f64,
}

/// The measurement over (external) or between (internal) two balls.
#[derive(Debug, Clone, Serialize)]
pub struct Balls {
    /// D_M, mm.
    pub ball_diameter_mm: f64,
    /// Whether the design gave it (else chosen from the series).
    pub given: bool,
    /// The diameter that would touch the flank at mid-tooth, d + 2 x m_n, mm.
    pub ideal_ball_diameter_mm: f64,
    /// Diameter of the ball centre circle d_K, mm (magnitude).
    pub center_circle_diameter_mm: f64,
    /// Diameter where the ball touches the flanks, mm (magnitude).
    pub contact_diameter_mm: f64,
    /// M_dK without allowance, mm.
    pub nominal_mm: f64,
    /// M_dK at A_sne and A_sni, mm.
    pub with_allowances_mm: Option<[f64; 2]>,
}

/// Chordal tooth thickness and height in the normal section (on the virtual spur gear).
#[derive(Debug, Clone, Serialize)]
pub struct Chordal {
    /// Arc normal tooth thickness s_n at the reference circle, mm.
    pub arc_normal_thickness_mm: f64,
    /// s̄_n without allowance, mm.
    pub thickness_mm: f64,
    /// s̄_n at A_sne and A_sni, mm.
    pub thickness_with_allowances_mm: Option<[f64; 2]>,
    /// h̄_a, from the tip, mm.
    pub height_mm: f64,
}

/// One gear's drawing data.
#[derive(Debug, Clone, Serialize)]
pub struct GearDrawing {
    /// The gear (`pinion`, `wheel`, `sun`, `planet`, `ring`).
    pub gear: RatedGear,
    /// ISO 1328 accuracy values.
    pub accuracy: Accuracy,
    /// Thickness allowances, when set.
    pub allowances: Option<Allowances>,
    /// W_k (external gears).
    pub span: Option<Span>,
    /// M_dK.
    pub balls: Option<Balls>,
    /// Chordal thickness and height.
    pub chordal: Chordal,
    /// Limits and choices, as notes.
    pub notes: Vec<String>,
}

/// Backlash of one mesh (max, min).
#[derive(Debug, Clone, Serialize)]
pub struct Backlash {
    /// The mesh (`pair`, `sun_planet`, `planet_ring`).
    pub mesh: RatedMesh,
    /// Where the centre distance allowances come from: `ISO 286 js6`, `given` or `none`.
    pub center_distance_source: String,
    /// A_ae, A_ai, mm.
    pub center_distance_allowances_mm: [f64; 2],
    /// Circumferential backlash at the working pitch circle j_t, max and min, mm.
    pub circumferential_mm: [f64; 2],
    /// Normal backlash j_n = j_t cos α_n cos β (DIN 3967), max and min, mm.
    pub normal_mm: [f64; 2],
    /// Backlash along the line of action j_bn = j_t cos α_wt cos β_b (ISO/TR 10064-2), max and min, mm.
    pub line_of_action_mm: [f64; 2],
}

/// The nearest member of [`BALL_SERIES_MM`].
fn nearest_ball(ideal: f64) -> f64 {
    BALL_SERIES_MM
        .iter()
        .copied()
        .fold(BALL_SERIES_MM[0], |best, b| if (b - ideal).abs() < (best - ideal).abs() { b } else { best })
}

/// inv α_Kt of the ball centre for profile shift `x` (signed z, ISO 21771 5.4.2):
/// inv α_Kt = inv α_t + D_M / (z m_n cos α_n) − π / (2z) + 2 x tan α_n / z.
fn inv_ball_center(i: &Involute, x: f64, d_m: f64) -> f64 {
    let z = f64::from(i.spec.teeth);
    let alpha_n = i.spec.normal_pressure_angle_deg / DEG_PER_RAD;
    inv(i.alpha_t()) + d_m / (z * i.spec.normal_module_mm * alpha_n.cos()) - std::f64::consts::PI / (2.0 * z)
        + 2.0 * x * alpha_n.tan() / z
}

/// M_dK for profile shift `x` and ball `d_m` (ISO 21771 5.4.2): d_K = d_b / cos α_Kt; over the
/// balls d_K + D_M (internal: between, |d_K| − D_M), times cos(π/2z) on d_K for odd z. Returns
/// (M_dK, |d_K|, contact diameter), or None when no centre circle exists.
fn over_balls(i: &Involute, x: f64, d_m: f64) -> Option<(f64, f64, f64)> {
    let v = inv_ball_center(i, x, d_m);
    if v.is_nan() || v <= 0.0 {
        return None;
    }
    let a_k = inv_inverse(v);
    let d_b = i.base_diameter_mm.abs();
    let d_k = d_b / a_k.cos();
    let z = i.spec.teeth;
    let odd = if z % 2 == 0 { 1.0 } else { (std::f64::consts::PI / (2.0 * f64::from(z.unsigned_abs()))).cos() };
    let bb = i.base_helix_angle_deg / DEG_PER_RAD;
    // The flank normal through the contact point passes the ball centre D_M/2 (in the normal
    // section; D_M / (2 cos β_b) in the transverse one) beyond it: outwards for an external
    // gear, inwards for an internal one.
    let u = d_m / (d_b * bb.cos());
    let tan_c = if z > 0 { a_k.tan() - u } else { a_k.tan() + u };
    let d_c = d_b * (1.0 + tan_c * tan_c).sqrt();
    let m = if z > 0 { d_k * odd + d_m } else { d_k * odd - d_m };
    Some((m, d_k, if tan_c > 0.0 { d_c } else { d_b }))
}

/// The ball diameter that touches the flanks at |d| + 2 x m_n (external) or |d| − 2 x m_n
/// (internal): α_Kt = tan α_yt ± η_b and D_M = |tan α_Kt − tan α_yt| d_b cos β_b, η_b the half
/// space angle at the base circle.
fn ideal_ball(i: &Involute) -> f64 {
    let z = f64::from(i.spec.teeth.unsigned_abs());
    let x = i.spec.profile_shift;
    let alpha_n = i.spec.normal_pressure_angle_deg / DEG_PER_RAD;
    let m_n = i.spec.normal_module_mm;
    let d_b = i.base_diameter_mm.abs();
    let bb = i.base_helix_angle_deg / DEG_PER_RAD;
    let external = i.spec.teeth > 0;
    let d_y = if external {
        i.reference_diameter_mm.abs() + 2.0 * x * m_n
    } else {
        i.reference_diameter_mm.abs() - 2.0 * x * m_n
    };
    let tan_y = ((d_y / d_b).powi(2) - 1.0).max(0.0).sqrt();
    let half_space = std::f64::consts::PI / (2.0 * z) - 2.0 * x * alpha_n.tan() / z;
    let a_k = if external {
        tan_y + half_space - i.inv_transverse_pressure_angle
    } else {
        tan_y - half_space - i.inv_transverse_pressure_angle
    };
    (a_k.tan() - tan_y).abs() * d_b * bb.cos()
}

/// Chordal thickness and height of thickness `s_n` on the virtual spur gear d_n = z_n m_n:
/// s̄ = d_n sin(s_n/d_n), h̄ = h_a ± d_n/2 (1 − cos(s_n/d_n)) (+ external, − internal).
fn chordal(i: &Involute, s_n: f64, h_a: f64) -> (f64, f64) {
    let d_n = (i.virtual_teeth() * i.spec.normal_module_mm).abs();
    let psi = s_n / d_n;
    let sign = if i.spec.teeth > 0 { 1.0 } else { -1.0 };
    (d_n * psi.sin(), h_a + sign * 0.5 * d_n * (1.0 - psi.cos()))
}

/// Resolves the allowances of a gear of reference diameter `d` (magnitude).
fn allowances(spec: &ThicknessSpec, d: f64) -> Result<(String, f64, f64), FitError> {
    match spec {
        ThicknessSpec::Din3967(f) => {
            f.allowances_mm(d).map(|(u, l)| (format!("DIN 3967 {}{}", f.series, f.class), u, l))
        }
        ThicknessSpec::Given { upper_mm, lower_mm } => Ok(("given".into(), *upper_mm, *lower_mm)),
    }
}

/// The allowances of gear `name` cut as `g` of reference diameter `d` (magnitude), with the
/// generating profile shift and root diameter they give; None (and a note when they cannot be
/// resolved) without.
fn allowance_data(
    name: RatedGear,
    g: &CutGear,
    d: f64,
    spec: &GearSpec,
    notes: &mut Vec<String>,
) -> Option<Allowances> {
    let i = &g.involute;
    let alpha_n = i.spec.normal_pressure_angle_deg / DEG_PER_RAD;
    let m_n = i.spec.normal_module_mm;
    let x = i.spec.profile_shift;
    let beta = i.beta();
    let allow = spec.thickness.as_ref().and_then(|s| match allowances(s, d) {
        Ok(a) => Some(a),
        Err(e) => {
            notes.push(format!("{name}: {e}"));
            None
        }
    });
    allow.map(|(source, u, l)| {
        let x_e = |a: f64| x + a / (2.0 * m_n * alpha_n.tan()); // DIN 3960:1987: x_E = x + A_sn / (2 m_n tan α_n)
        let d_fe = |a: f64| (g.root_diameter_mm + 2.0 * m_n * (x_e(a) - x)).abs(); // signed: an internal root moves out
        Allowances {
            source,
            normal_thickness_mm: [u, l],
            transverse_thickness_mm: [u / beta.cos(), l / beta.cos()],
            generating_profile_shift: [x_e(u), x_e(l)],
            root_diameter_mm: [d_fe(u), d_fe(l)],
        }
    })
}

/// The span W_k of gear `name` cut as `g` (ISO 21771 Eq. (92)), with a note when the face
/// width cannot hold it; None where no span exists (an internal gear).
fn span_data(name: RatedGear, g: &CutGear, allow: Option<&Allowances>, notes: &mut Vec<String>) -> Option<Span> {
    let i = &g.involute;
    let alpha_n = i.spec.normal_pressure_angle_deg / DEG_PER_RAD;
    i.base_tangent_length().map(|(k, w)| {
        let bb = i.base_helix_angle_deg / DEG_PER_RAD;
        let min_b = w * bb.sin();
        if g.face_width_mm < min_b {
            notes.push(format!(
                "{name}: W_k over {k} teeth needs a face width of at least W_k sin β_b = {min_b:.3} mm; b = {} mm cannot hold it (measure over balls)",
                g.face_width_mm
            ));
        }
        Span {
            teeth_spanned: k,
            nominal_mm: w,
            with_allowances_mm: allow.map(|a| a.normal_thickness_mm.map(|s| w + s * alpha_n.cos())), // DIN 3967: A_Wk = A_sn cos α_n
            min_face_width_mm: min_b,
        }
    })
}

/// M_dK of gear `name` cut as `g` over (internal: between) the given ball or the nearest of
/// [`BALL_SERIES_MM`] to the ideal one (ISO 21771 5.4.2), with notes where the ball touches
/// off the active involute, does not stand clear of the tip or finds no place.
fn ball_data(
    name: RatedGear,
    g: &CutGear,
    spec: &GearSpec,
    allow: Option<&Allowances>,
    notes: &mut Vec<String>,
) -> Option<Balls> {
    let i = &g.involute;
    let x = i.spec.profile_shift;
    let ideal = ideal_ball(i);
    let (d_m, given) = match spec.ball_diameter_mm {
        Some(b) => (b, true),
        None => (nearest_ball(ideal), false),
    };
    match over_balls(i, x, d_m) {
        Some((m, d_k, d_c)) => {
            let (r_a, r_f) = (g.tip_diameter_mm.abs(), g.root_diameter_mm.abs());
            let (lo, hi) = (r_a.min(r_f), r_a.max(r_f));
            if d_c <= lo.max(i.base_diameter_mm.abs())
                || d_c >= hi
                || (i.spec.teeth > 0 && d_c >= r_a)
                || (i.spec.teeth < 0 && d_c <= r_a)
            {
                notes.push(format!("{name}: the ball of {d_m} mm touches the flanks at d = {d_c:.3} mm, off the active involute between the root and the tip; give another ball_diameter_mm"));
            }
            let protrudes = if i.spec.teeth > 0 { d_k + d_m > r_a } else { d_k - d_m < r_a };
            if !protrudes {
                notes.push(format!("{name}: the ball of {d_m} mm does not stand clear of the tip circle; give a larger ball_diameter_mm"));
            }
            Some(Balls {
                ball_diameter_mm: d_m,
                given,
                ideal_ball_diameter_mm: ideal,
                center_circle_diameter_mm: d_k,
                contact_diameter_mm: d_c,
                nominal_mm: m,
                with_allowances_mm: allow.and_then(|a| {
                    let u = over_balls(i, a.generating_profile_shift[0], d_m)?.0;
                    let l = over_balls(i, a.generating_profile_shift[1], d_m)?.0;
                    Some([u, l])
                }),
            })
        }
        None => {
            notes.push(format!("{name}: a ball of {d_m} mm finds no place between the teeth"));
            None
        }
    }
}

/// The chordal thickness and height of gear `g` of reference diameter `d` (magnitude), nominal
/// and at its allowances.
fn chordal_data(g: &CutGear, d: f64, allow: Option<&Allowances>) -> Chordal {
    let i = &g.involute;
    let alpha_n = i.spec.normal_pressure_angle_deg / DEG_PER_RAD;
    let m_n = i.spec.normal_module_mm;
    let x = i.spec.profile_shift;
    let s_n = m_n * (std::f64::consts::FRAC_PI_2 + 2.0 * x * alpha_n.tan()); // ISO 21771 Eq. (61) in the normal section
    let h_a = 0.5 * (g.tip_diameter_mm.abs() - d).abs();
    let (s_c, h_c) = chordal(i, s_n, h_a);
    Chordal {
        arc_normal_thickness_mm: s_n,
        thickness_mm: s_c,
        thickness_with_allowances_mm: allow.map(|a| a.normal_thickness_mm.map(|s| chordal(i, s_n + s, h_a).0)),
        height_mm: h_c,
    }
}

/// The drawing data of gear `name` cut as `g`, at ISO 1328 `grade`.
pub fn drawing(name: RatedGear, g: &CutGear, grade: u32, spec: &GearSpec) -> GearDrawing {
    let i = &g.involute;
    let mut notes = Vec::new();
    let d = i.reference_diameter_mm.abs();
    let acc = accuracy(d, i.spec.normal_module_mm, g.face_width_mm, i.alpha_t(), grade);
    let allow = allowance_data(name, g, d, spec, &mut notes);
    let span = span_data(name, g, allow.as_ref(), &mut notes);
    let balls = ball_data(name, g, spec, allow.as_ref(), &mut notes);
    let chordal = chordal_data(g, d, allow.as_ref());
    notes.extend(acc.notes.iter().map(|n| format!("{name}: {n}")));
    GearDrawing { gear: name, accuracy: acc, allowances: allow, span, balls, chordal, notes }
}

/// The backlash of `mesh` between `g1` (external) and `g2` from their thickness allowances and
/// the centre distance tolerance (DIN 3967:1978): the transverse allowances carried to the working
/// pitch circles, j_t = −Σ A_st,i d_w,i/d_i ± 2 A_a tan α_wt (+ for an external mesh, where a
/// larger centre distance opens the backlash, − for an internal one); j_n = j_t cos α_n cos β.
/// None when either gear has no allowances.
pub fn backlash(
    name: RatedMesh,
    mesh: &Mesh,
    gears: [(&CutGear, &GearDrawing); 2],
    center: Option<CenterDistanceSpec>,
) -> Result<Option<Backlash>, FitError> {
    let (Some(a1), Some(a2)) = (&gears[0].1.allowances, &gears[1].1.allowances) else { return Ok(None) };
    let (src, a_up, a_lo) = match center {
        None => ("none".to_string(), 0.0, 0.0),
        Some(CenterDistanceSpec::Given { upper_mm, lower_mm }) => ("given".to_string(), upper_mm, lower_mm),
        Some(CenterDistanceSpec::Field(f)) => match f.allowances_mm(mesh.working_center_distance_mm) {
            Some((u, l)) => (format!("ISO 286 js{}", f.grade), u, l),
            None => {
                return Err(FitError::BeyondIso286 { mesh: name, a_w_mm: mesh.working_center_distance_mm });
            }
        },
    };
    let i1 = &gears[0].0.involute;
    let alpha_n = i1.spec.normal_pressure_angle_deg / DEG_PER_RAD;
    let beta = i1.beta();
    let alpha_wt = mesh.working_pressure_angle_deg / DEG_PER_RAD;
    let bb = i1.base_helix_angle_deg / DEG_PER_RAD;
    let ratio = |k: usize| mesh.working_pitch_diameters_mm[k] / gears[k].0.involute.reference_diameter_mm.abs();
    let internal = gears[1].0.involute.spec.teeth < 0;
    // Max backlash: both gears at their lower allowance, the centre distance at the end that opens the mesh.
    let thick = |k: usize| -(a1.transverse_thickness_mm[k] * ratio(0) + a2.transverse_thickness_mm[k] * ratio(1));
    let open = |a: f64| 2.0 * a * alpha_wt.tan() * if internal { -1.0 } else { 1.0 };
    let (a_max, a_min) = if internal { (a_lo, a_up) } else { (a_up, a_lo) };
    let j_t = [thick(1) + open(a_max), thick(0) + open(a_min)];
    Ok(Some(Backlash {
        mesh: name,
        center_distance_source: src,
        center_distance_allowances_mm: [a_up, a_lo],
        circumferential_mm: j_t,
        normal_mm: j_t.map(|j| j * alpha_n.cos() * beta.cos()),
        line_of_action_mm: j_t.map(|j| j * alpha_wt.cos() * bb.cos()),
    }))
}

/// The drawing data of a design's gears and the backlash of its meshes.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Drawings {
    /// Each gear's.
    pub gears: Vec<GearDrawing>,
    /// Each mesh's backlash, when both gears have allowances.
    pub backlash: Vec<Backlash>,
    /// Each gear's mass and moment of inertia from its blank.
    pub bodies: Vec<crate::gears::body::Body>,
    /// Every gear's notes and the meshes'.
    pub notes: Vec<String>,
    /// The finiteness audit's verdict when a sweep reuses the drawings (`crate::analyse`'s
    /// stage drawings, kept by their inputs).
    #[serde(skip)]
    pub audit: crate::finite::Verdict,
}

/// Drawings a sweep reused are walked by the audit only when their verdict does not say
/// finite (outside a sweep, or when they held a NaN or an infinity when made).
impl crate::finite::Finite for Drawings {
    fn is_finite(&self) -> bool {
        self.audit.finite() || crate::finite::walk_is_finite(self)
    }
}

impl Drawings {
    /// Adds the mass and inertia of each (name, gear, blank, density kg/m³), with their notes.
    pub(crate) fn add_bodies(&mut self, gears: &[(RatedGear, &CutGear, crate::gears::body::BlankShape, f64)]) {
        for (name, g, shape, rho) in gears {
            let (b, note) = crate::gears::body::body(*name, g, shape, *rho);
            self.bodies.push(b);
            self.notes.extend(note);
        }
    }

    fn finish(mut self) -> Self {
        let own: Vec<String> = self.gears.iter().flat_map(|g| g.notes.iter().cloned()).collect();
        self.notes.splice(0..0, own);
        self
    }

    fn add_backlash(&mut self, r: Result<Option<Backlash>, FitError>) {
        match r {
            Ok(Some(b)) => self.backlash.push(b),
            Ok(None) => {}
            Err(e) => self.notes.push(e.to_string()),
        }
    }
}

/// The drawings of a gear pair: `gears` pinion and wheel with their grades and specs.
pub(crate) fn pair_drawings(
    gears: [&CutGear; 2],
    grades: [u32; 2],
    specs: &[GearSpec],
    mesh: &Mesh,
    center: Option<CenterDistanceSpec>,
) -> Drawings {
    let none = GearSpec { thickness: None, ball_diameter_mm: None };
    let spec = |k: usize| specs.get(k).unwrap_or(&none);
    let d1 = drawing(RatedGear::Pinion, gears[0], grades[0], spec(0));
    let d2 = drawing(RatedGear::Wheel, gears[1], grades[1], spec(1));
    let mut out = Drawings::default();
    out.add_backlash(backlash(RatedMesh::Pair, mesh, [(gears[0], &d1), (gears[1], &d2)], center));
    out.gears = vec![d1, d2];
    out.finish()
}

/// The drawings of the planetary stage's sun, planet and ring, and both meshes' backlash.
pub(crate) fn stage_drawings(
    set: &crate::gears::stage::GearSet,
    grades: [u32; 3],
    specs: &[GearSpec],
    center: Option<CenterDistanceSpec>,
) -> Drawings {
    let none = GearSpec { thickness: None, ball_diameter_mm: None };
    let spec = |k: usize| specs.get(k).unwrap_or(&none);
    let (s, p, r) = (&set.sun.cut, &set.planet.cut, &set.ring.cut);
    let ds = drawing(GearId::Sun.into(), s, grades[0], spec(0));
    let dp = drawing(GearId::Planet.into(), p, grades[1], spec(1));
    let dr = drawing(GearId::Ring.into(), r, grades[2], spec(2));
    let mut out = Drawings::default();
    out.add_backlash(backlash(MeshId::SunPlanet.into(), &set.sun_planet, [(s, &ds), (p, &dp)], center));
    out.add_backlash(backlash(MeshId::PlanetRing.into(), &set.planet_ring, [(p, &dp), (r, &dr)], center));
    out.gears = vec![ds, dp, dr];
    out.finish()
}

/// The checks of the drawings: every mesh keeps a positive minimum backlash (it would jam at
/// the tightest fit otherwise). (name, pass, detail).
pub fn checks(d: &Drawings) -> Vec<(String, bool, String)> {
    d.backlash
        .iter()
        .map(|b| {
            let mesh = b.mesh.label();
            (
                crate::detail!("backlash: {mesh}"),
                b.normal_mm[1] > 0.0,
                crate::detail!(
                    "j_n = {:.3} .. {:.3} mm (thickness allowances, centre distance {}); the minimum must stay above 0",
                    b.normal_mm[1],
                    b.normal_mm[0],
                    b.center_distance_source
                ),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gears::involute::GearSpec as InvoluteSpec;
    use crate::standards::fits::{CenterDistanceField, ThicknessFit};
    use approx::assert_relative_eq;

    fn cut(z: i32, m_n: f64, beta: f64, x: f64, d_a: f64, d_f: f64, b: f64) -> CutGear {
        let involute = Involute::new(InvoluteSpec {
            teeth: z,
            normal_module_mm: m_n,
            normal_pressure_angle_deg: 20.0,
            helix_angle_deg: beta,
            profile_shift: x,
        });
        CutGear { involute, tip_diameter_mm: d_a, root_diameter_mm: d_f, root_form_diameter_mm: None, face_width_mm: b }
    }

    fn cd25() -> GearSpec {
        GearSpec {
            thickness: Some(ThicknessSpec::Din3967(ThicknessFit::parse("cd25").unwrap())),
            ball_diameter_mm: None,
        }
    }

    #[test]
    fn measurements_of_the_commercial_report() {
        // kisssoft-helical-pair-24-95.toml [measurements] (section 6 of the report), cd25; each
        // value is compared within its printed rounding (0.5 µm at three decimals) or 0.5 %.
        let p = cut(24, 14.0, 10.0, 0.48, 380.747, 319.623, 360.0);
        let w = cut(95, 14.0, 10.0, 0.6691, 1395.376, 1334.252, 360.0);
        let (dp, dw) = (drawing(RatedGear::Pinion, &p, 6, &cd25()), drawing(RatedGear::Wheel, &w, 6, &cd25()));
        let close = |ours: f64, theirs: f64, what: &str| {
            let tol = (0.005 * theirs.abs()).max(0.0005 + 1e-9);
            assert!((ours - theirs).abs() <= tol, "{what}: ours {ours:.4}, report {theirs}");
        };
        let (sp, sw) = (dp.span.as_ref().unwrap(), dw.span.as_ref().unwrap());
        assert_eq!((sp.teeth_spanned, sw.teeth_spanned), (4, 13));
        close(sp.nominal_mm, 154.167, "W_k pinion");
        close(sw.nominal_mm, 542.490, "W_k wheel");
        let (wp, ww) = (sp.with_allowances_mm.unwrap(), sw.with_allowances_mm.unwrap());
        // W_k + A_sn cos α_n: 154.1673 − 0.130 · 0.939693 = 154.0451; − 0.190 · 0.939693 = 153.9887.
        close(wp[0], 154.045, "W_k pinion upper");
        close(wp[1], 153.989, "W_k pinion lower");
        close(ww[0], 542.264, "W_k wheel upper");
        close(ww[1], 542.171, "W_k wheel lower");
        let (bp, bw) = (dp.balls.as_ref().unwrap(), dw.balls.as_ref().unwrap());
        // Ideal balls 27.006 and 24.679 mm (contact at d + 2 x m_n); the series' nearest are the
        // report's 28 and 25.
        assert_eq!((bp.ball_diameter_mm, bw.ball_diameter_mm), (28.0, 25.0));
        close(bp.nominal_mm, 397.284, "M_dK pinion");
        close(bw.nominal_mm, 1404.574, "M_dK wheel");
        close(dp.chordal.arc_normal_thickness_mm, 26.883, "s_n pinion");
        close(dw.chordal.arc_normal_thickness_mm, 28.810, "s_n wheel");
        close(dp.chordal.thickness_mm, 26.857, "chordal thickness pinion");
        close(dw.chordal.thickness_mm, 28.808, "chordal thickness wheel");
        // h̄ = h_a + d_n/2 (1 − cos ψ): 19.782 + 0.515 = 20.297 against the report's 20.271
        // (0.13 %; 22.579 against 22.553 for the wheel), see docs/validation.md.
        close(dp.chordal.height_mm, 20.271, "chordal height pinion");
        close(dw.chordal.height_mm, 22.553, "chordal height wheel");
        // x_E = x + A_sn / (2 m_n tan α_n): 0.48 − 0.130 / (28 · 0.363970) = 0.467244.
        assert_relative_eq!(dp.allowances.as_ref().unwrap().generating_profile_shift[0], 0.467244, epsilon = 1e-6);
        // d_fE = d_f + 2 m_n (x_E − x) = 319.623 − 0.130 / tan α_n = 319.2658.
        assert_relative_eq!(
            dp.allowances.as_ref().unwrap().root_diameter_mm[0],
            319.623 - 0.130 / 20f64.to_radians().tan(),
            epsilon = 1e-9
        );
    }

    #[test]
    fn backlash_of_the_commercial_report_by_hand() {
        // a_w = 861, js6 = ±0.028; d_w/d = 347.294/341.183 = 1374.706/1350.517 = 1.017911,
        // A_st = A_sn / cos 10°; tan α_wt = tan 22.856° = 0.421490:
        // j_t,max = (0.190 + 0.340)/0.984808 · 1.017911 + 2 · 0.028 · 0.421490 = 0.547821 + 0.023603 = 0.571424
        // j_t,min = (0.130 + 0.240)/0.984808 · 1.017911 − 0.023603 = 0.382440 − 0.023603 = 0.358837
        // j_n = j_t cos 20° cos 10° = j_t · 0.925417: 0.528806 and 0.332074.
        // The report: j_t = 0.571 / 0.359, j_n = 0.529 / 0.332.
        let p = cut(24, 14.0, 10.0, 0.48, 380.747, 319.623, 360.0);
        let w = cut(95, 14.0, 10.0, 0.6691, 1395.376, 1334.252, 360.0);
        let mesh = Mesh::new(&p, &w);
        let (dp, dw) = (drawing(RatedGear::Pinion, &p, 6, &cd25()), drawing(RatedGear::Wheel, &w, 6, &cd25()));
        let f = CenterDistanceSpec::Field(CenterDistanceField::parse("js6").unwrap());
        let b = backlash(RatedMesh::Pair, &mesh, [(&p, &dp), (&w, &dw)], Some(f)).unwrap().unwrap();
        assert_relative_eq!(b.circumferential_mm[0], 0.571424, epsilon = 2e-4);
        assert_relative_eq!(b.circumferential_mm[1], 0.358837, epsilon = 2e-4);
        assert_relative_eq!(b.normal_mm[0], 0.528806, epsilon = 2e-4);
        assert_relative_eq!(b.normal_mm[1], 0.332074, epsilon = 2e-4);
        assert_eq!(b.center_distance_source, "ISO 286 js6");
        // No allowances on one gear: no backlash.
        let bare = drawing(RatedGear::Wheel, &w, 6, &GearSpec { thickness: None, ball_diameter_mm: None });
        assert!(backlash(RatedMesh::Pair, &mesh, [(&p, &dp), (&w, &bare)], Some(f)).unwrap().is_none());
    }

    #[test]
    fn ball_between_two_internal_teeth_worked_from_the_involute() {
        // Internal spur gear z = −60, m = 2, α = 20°, x = 0.2 (ISO 21771: thicker teeth), D_M = 3.5:
        // inv α_K = inv 20° − D_M/(|z| m cos α) + π/(2|z|) − 2 x tan α/|z|
        //         = 0.0149044 − 0.0310385 + 0.0261799 − 0.0024265 = 0.0076193 → α_K = 16.0877°;
        // d_K = d_b / cos α_K = 112.7631 / 0.960843 = 117.3591; M_dK = d_K − D_M = 113.8591 (between the balls).
        // The contact lies outward of the centre: tan α_C = tan α_K + D_M/d_b, d_C = 118.3767.
        let g = cut(-60, 2.0, 0.0, 0.2, -116.8, -126.2, 20.0);
        let spec = GearSpec { thickness: None, ball_diameter_mm: Some(3.5) };
        let d = drawing(GearId::Ring.into(), &g, 6, &spec);
        let b = d.balls.as_ref().unwrap();
        assert_relative_eq!(b.center_circle_diameter_mm, 117.35907, epsilon = 1e-4);
        assert_relative_eq!(b.nominal_mm, 113.85907, epsilon = 1e-4);
        assert_relative_eq!(b.contact_diameter_mm, 118.37673, epsilon = 1e-4);
        assert!(d.span.is_none(), "no span over internal teeth");
        // The same ball from the involute itself: the flank of the space at radius r lies at the
        // polar angle η(r) = π/|z| − s_t/|d| + inv α_t − inv α(r) from the space's centre line
        // (the internal tooth thickens outwards). The distance from the ball centre (r_K, 0) to
        // that curve is smallest, D_M/2, exactly where the closed form puts the contact.
        let (r_b, r_k) = (0.5 * 112.763_114_7, 0.5 * b.center_circle_diameter_mm);
        let s_t = 2.0 * (std::f64::consts::FRAC_PI_2 + 0.4 * 20f64.to_radians().tan());
        let (mut best, mut at) = (f64::MAX, 0.0);
        for k in 0..=100_000 {
            let r = r_b + 10.0 * f64::from(k) / 100_000.0;
            let eta = std::f64::consts::PI / 60.0 - s_t / 120.0 + inv(20f64.to_radians()) - inv((r_b / r).acos());
            let dist = (r * eta.cos() - r_k).hypot(r * eta.sin());
            if dist < best {
                (best, at) = (dist, 2.0 * r);
            }
        }
        assert_relative_eq!(best, 1.75, epsilon = 1e-6);
        assert_relative_eq!(at, b.contact_diameter_mm, epsilon = 1e-3);
        // An external gear's chordal height adds the arc's rise, an internal one's subtracts it.
        assert!(d.chordal.height_mm < 0.5 * (120.0 - 116.8));
    }

    #[test]
    fn given_allowances_and_a_ball_that_cannot_fit() {
        let p = cut(24, 14.0, 10.0, 0.48, 380.747, 319.623, 360.0);
        let spec = GearSpec {
            thickness: Some(ThicknessSpec::Given { upper_mm: -0.1, lower_mm: -0.2 }),
            ball_diameter_mm: Some(2.0),
        };
        // A 2 mm ball sinks below the base circle of a 14 mm module space.
        let d = drawing(RatedGear::Pinion, &p, 6, &spec);
        assert_eq!(d.allowances.as_ref().unwrap().source, "given");
        assert!(d.notes.iter().any(|n| n.contains("finds no place")), "{:?}", d.notes);
        // The paper's sun, d = 44.07 mm: cd25 from DIN 3967 Tables 1 and 2 over 10 up to 50 mm,
        // A_sne = −54 µm, T_sn = 30 µm, A_sni = −84 µm.
        let small = cut(17, 2.5, 15.3589, 0.0, 49.074, 37.824, 43.0);
        let d = drawing(GearId::Sun.into(), &small, 6, &cd25());
        let a = d.allowances.as_ref().unwrap();
        assert_eq!(a.source, "DIN 3967 cd25");
        assert_relative_eq!(a.normal_thickness_mm[0], -0.054, epsilon = 1e-12);
        assert_relative_eq!(a.normal_thickness_mm[1], -0.084, epsilon = 1e-12);
    }

    #[test]
    fn internal_backlash_closes_as_the_centre_distance_grows() {
        // Spur pinion z = 20 in a ring z = −60, m = 2, x = 0: a_w = 40 mm, α_wt = 20°, d_w = d.
        // A_sn = −0.05 / −0.10 on both, A_a = ±0.02: a larger centre distance pushes the pinion
        // into the ring's teeth on the loaded side, so the maximum takes A_ai:
        // j_t,max = 0.10 + 0.10 − 2 (−0.02) tan 20° = 0.2 + 0.014559 = 0.214559;
        // j_t,min = 0.05 + 0.05 − 2 (0.02) tan 20° = 0.085441.
        let p = cut(20, 2.0, 0.0, 0.0, 44.0, 35.0, 20.0);
        let r = cut(-60, 2.0, 0.0, 0.0, -116.0, -125.0, 20.0);
        let mesh = Mesh::new(&p, &r);
        assert_relative_eq!(mesh.working_center_distance_mm, 40.0, epsilon = 1e-9);
        let spec = GearSpec {
            thickness: Some(ThicknessSpec::Given { upper_mm: -0.05, lower_mm: -0.10 }),
            ball_diameter_mm: None,
        };
        let (dp, dr) = (drawing(GearId::Planet.into(), &p, 6, &spec), drawing(GearId::Ring.into(), &r, 6, &spec));
        let c = CenterDistanceSpec::Given { upper_mm: 0.02, lower_mm: -0.02 };
        let b = backlash(MeshId::PlanetRing.into(), &mesh, [(&p, &dp), (&r, &dr)], Some(c)).unwrap().unwrap();
        let t = 20f64.to_radians().tan();
        assert_relative_eq!(b.circumferential_mm[0], 0.2 + 0.04 * t, epsilon = 1e-9);
        assert_relative_eq!(b.circumferential_mm[1], 0.1 - 0.04 * t, epsilon = 1e-9);
        // The ring's thinner teeth move its root out: d_fE = |−125 + 2 · 2 (−0.10 / (4 tan 20°))|.
        assert_relative_eq!(dr.allowances.as_ref().unwrap().root_diameter_mm[1], 125.0 + 0.10 / t, epsilon = 1e-9);
    }
}
