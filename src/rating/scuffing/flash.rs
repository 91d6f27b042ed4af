//! The flash temperature method: ISO/TS 6336-20:2017 (ISO/TR 13989-1:2000 with `Edition::Tr2000`;
//! the TS edition takes the TR's mean coefficient of friction, [`TS_MU_NOTE`]).
//!
//! The contact temperature θ_B = θ_M + θ_fl along the path of contact (Blok's flash temperature
//! θ_fl on the bulk temperature θ_M), its maximum against the scuffing temperature θ_S from the
//! oil's FZG load stage: S_B = (θ_S − θ_oil)/(θ_Bmax − θ_oil).

use serde::Serialize;

use super::{Common, Edition, MeshConstants, ScuffingMesh, Settings};
use crate::check::Note;

/// One point of the path of contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathPoint {
    /// Γ (0 at the pitch point, negative on the approach side).
    pub gamma: f64,
    /// Load sharing factor X_Γ.
    pub x_gamma: f64,
    /// Approach factor X_J.
    pub x_j: f64,
    /// Geometry factor X_G = X_αβ · X_BE-form(Γ).
    pub x_g: f64,
    /// θ_fl, °C (K above θ_M).
    pub theta_fl_c: f64,
    /// θ_B = θ_M + θ_fl, °C.
    pub theta_b_c: f64,
}

/// The flash temperature method's result.
#[derive(Debug, Clone, Serialize)]
pub struct Flash {
    /// Mean coefficient of friction μ_m.
    pub mu_m: f64,
    /// Roughness factor X_R of μ_m, 3.8 (R_a/d_1)^0.25 (ISO/TR 13989-1:2000 Eq. (28), in both
    /// editions; [`TS_MU_NOTE`]).
    pub x_r: f64,
    /// Lubricant factor X_L (of the oil's base and viscosity).
    pub x_l: f64,
    /// Approach factor X_J at the point of the maximum.
    pub x_j: f64,
    /// Optimum tip relief C_eff = K_A F_t / (b c_γα) of X_J, µm.
    pub c_eff_um: f64,
    /// Multiple mesh factor X_mp.
    pub x_mp: f64,
    /// Mean flash temperature θ_flm over the path, K.
    pub theta_flm_k: f64,
    /// Bulk temperature θ_M = θ_oil + X_S 0.47 X_mp θ_flm, °C.
    pub theta_m_c: f64,
    /// Highest contact temperature θ_Bmax, °C.
    pub theta_b_max_c: f64,
    /// Γ of θ_Bmax.
    pub gamma_of_max: f64,
    /// Scuffing temperature θ_S = 80 + (0.85 + 1.4 X_W) X_L S_FZG², °C.
    pub theta_s_c: f64,
    /// S_B = (θ_S − θ_oil)/(θ_Bmax − θ_oil).
    pub s_b: f64,
    /// S_Bmin.
    pub s_b_min: f64,
    /// Points A, B, C, D, E (B and D where single contact exists) and the maximum.
    pub points: Vec<PathPoint>,
}

/// The note of the ISO/TS 6336-20:2017 edition: its flash method takes ISO/TR 13989-1:2000's μ_m.
pub const TS_MU_NOTE: &str = "scuffing: the mean coefficient of friction of ISO/TS 6336-20:2017's flash method is not verified here; μ_m is ISO/TR 13989-1:2000's (Eq. (25): 0.060 (w_Bt/(v_ΣC ρ_redC))^0.2 X_L X_R, X_R = 3.8 (R_a/d_1)^0.25), higher than the integral method's μ_mC and so the conservative choice (docs/validation.md)";

/// Points along the path for the mean (midpoint rule).
const STEPS: usize = 400;

/// What the factors along the path of contact take from the mesh and the load case, computed
/// once per case rather than at each of the path's points (the same operations in the same
/// order, so the same bits).
struct Path {
    /// Γ_A, Γ_E.
    ga: f64,
    ge: f64,
    rho_c1: f64,
    /// Transverse base pitch p_bt = π d_b1 / z_1, mm.
    p_bt: f64,
    eps_alpha: f64,
    eps_beta: f64,
    /// X_but at A and E.
    x_but_end: f64,
    /// The width of X_but's ramp, ΔΓ = 0.2 sin β_b.
    ramp_width: f64,
    pinion_drives: bool,
    /// (C_eff − C_a)/50 of X_J.
    relief: f64,
    shape: super::Shape,
}

impl Path {
    /// `sin_beta_b`: sin β_b of the mesh.
    fn new(m: &ScuffingMesh, c: &Common, c_eff_um: f64, sin_beta_b: f64) -> Self {
        let [ga, ge] = c.gamma_a_e;
        let eb = m.eps_beta;
        Path {
            ga,
            ge,
            rho_c1: c.rho_c1_mm,
            p_bt: std::f64::consts::PI * m.base_diameters_mm[0] / m.teeth[0],
            eps_alpha: c.eps_alpha,
            eps_beta: eb,
            x_but_end: if eb >= 1.0 { 1.3 } else { 1.0 + 0.3 * eb },
            ramp_width: 0.2 * sin_beta_b,
            pinion_drives: m.pinion_drives,
            relief: (c_eff_um - m.tip_relief_um) / 50.0,
            shape: super::Shape::of(c),
        }
    }

    /// The load sharing factor X_Γ at Γ: spur (ε_β = 0) without profile modification 1/3 → 2/3
    /// on the double-contact zones and 1 on single contact (ISO/TR 13989-1:2000 Eqs. (57) to
    /// (59) with Q <= 7: an accuracy grade coarser than 7 would raise the ends to (Q − 2)/15,
    /// Eq. (60), not modelled); helical (ε_β >= 1) 1/ε_α times the buttressing factor X_but (1.3
    /// at A and E, falling linearly to 1 over ΔΓ = 0.2 sin β_b; Eqs. (49) to (56), (76));
    /// 0 < ε_β < 1 interpolates linearly in ε_β with X_but = 1 + 0.3 ε_β at the ends (the form
    /// of ISO/TR 13989-1:2000 and ISO/TR 15144-1, reconstructed: the report prints X_Γ = 0.889 =
    /// 1.3/1.4627 at E, which this reproduces).
    fn load_sharing(&self, gamma: f64) -> f64 {
        let (ga, ge) = (self.ga, self.ge);
        let s = (gamma - ga) * self.rho_c1 / self.p_bt; // base pitches from A
        let ea = self.eps_alpha;
        let spur = if ea < 1.0 {
            1.0
        } else if ea < 2.0 {
            let dz = ea - 1.0;
            if s <= dz {
                1.0 / 3.0 + s / (3.0 * dz)
            } else if s <= 1.0 {
                1.0
            } else {
                2.0 / 3.0 - (s - 1.0) / (3.0 * dz)
            }
        } else {
            1.0 / ea
        };
        let eb = self.eps_beta;
        if eb <= 0.0 {
            return spur;
        }
        let (x_but_end, dg) = (self.x_but_end, self.ramp_width);
        let ramp = |d: f64| if dg > 0.0 && d < dg { 1.0 + (x_but_end - 1.0) * (1.0 - d / dg) } else { 1.0 };
        let x_but = ramp(gamma - ga).max(ramp(ge - gamma));
        let helical = x_but / ea;
        if eb >= 1.0 { helical } else { (1.0 - eb) * spur + eb * helical }
    }

    /// The approach factor X_J at Γ (ISO/TR 13989-1:2000 Eqs. (45) to (48)): on the approach
    /// path (Γ < 0 when the pinion drives, Γ > 0 when the wheel drives) the mating tip enters
    /// contact unrelieved unless its tip relief C_a reaches C_eff,
    /// X_J = 1 + (C_eff − C_a)/50 · (|Γ| / (Γ_E − Γ_A))³ (C_eff, C_a in µm); 1 on the recess
    /// path and never below 1 (a relief beyond C_eff gives no credit).
    fn approach_factor(&self, gamma: f64) -> f64 {
        let (ga, ge) = (self.ga, self.ge);
        let approach = if self.pinion_drives { gamma < 0.0 } else { gamma > 0.0 };
        if !approach || ge <= ga {
            return 1.0;
        }
        let r = gamma.abs() / (ge - ga);
        (1.0 + self.relief * r * r * r).max(1.0)
    }
}

/// (X_Γ w_Bt)^0.75 of Eq. (A.5), the power computed once for each run of equal X_Γ: X_Γ is
/// constant over most of the path (single contact, or the helical middle between the ramps).
struct LoadPower {
    w_bt: f64,
    last: Option<(u64, f64)>,
}

impl LoadPower {
    fn at(&mut self, x_gamma: f64) -> f64 {
        match self.last {
            Some((bits, v)) if bits == x_gamma.to_bits() => v,
            _ => {
                let v = (x_gamma * self.w_bt).powf(0.75);
                self.last = Some((x_gamma.to_bits(), v));
                v
            }
        }
    }
}

/// The flash method's roughness factor of ISO/TR 13989-1:2000 (its Eq. (28)), taken as
/// X_R = 3.8 (R_a / d_1)^0.25 with d_1 = d_b1 / cos α_t the pinion's reference diameter. The
/// TR's text was not available. The two implementations found (a C# gear calculator citing
/// Eq. (28), and a Python one following Vullo's "Gears" vol. 2 on ISO/TS 6336-20) write
/// X_R = R_a^0.25; the reference report's chain rejects that for the TR: R_a^0.25 gives μ_m =
/// 0.0465, θ_flm 34.1 K and S_B 3.64 where the report prints 0.041, 30.20 K and 4.156, and this
/// form gives 0.0412, 30.17 K and 4.118 (docs/validation.md; the integral method's
/// 2.2 (R_a/ρ_redC)^0.25 gives 0.0377).
pub(crate) fn roughness_factor_tr(m: &ScuffingMesh) -> f64 {
    let d1 = m.base_diameters_mm[0] / m.alpha_t.cos();
    3.8 * (m.ra_um / d1).powf(0.25)
}

/// X_L, X_R and μ_m of the mesh (with the TS edition's note on μ_m), with η_oil^−0.05 and X_R
/// from the mesh's constants `k`.
fn friction(s: &Settings, c: &Common, k: &MeshConstants, notes: &mut Vec<Note>) -> (f64, f64, f64) {
    let lub = &s.lubricant;
    // X_L = X_L,base η_oil^−0.05 (ISO/TR 13989-1:2000 Eq. (27)): the report's X_L = 0.843 for its
    // mineral oil is η_oil^−0.05 at 30.09 mPa·s (0.8437).
    let x_l = lub.base_factor_x_l * k.eta_oil_pow;
    // ISO/TR 13989-1:2000 Eq. (25): μ_m = 0.060 (w_Bt / (v_ΣC ρ_redC))^0.2 X_L X_R, X_R of Eq. (28),
    // in both editions. ISO/TS 6336-20:2017's own μ_m could not be verified (docs/validation.md:
    // the two implementations of the flash method found both write this 0.060 form, none the
    // integral method's μ_mC that the TS edition took before); the TR's is the conservative
    // choice (above μ_mC: 0.0412 against 0.0297 on the KISSsoft reference) and is said in a note.
    let x_r = k.flash_x_r;
    let mu_m = 0.060 * (c.w_bt_n_mm / (c.v_sum_c_m_s * c.rho_red_c_mm)).powf(0.2) * x_l * x_r;
    if s.edition == Edition::Ts2017 {
        // A formula not verified against its document: a warning.
        notes.push(Note::warning(TS_MU_NOTE));
    }
    (x_l, x_r, mu_m)
}

/// The flash temperature along the path of contact of one mesh at one load case.
struct FlashAlong<'a> {
    path: &'a Path,
    /// μ_m X_M v^0.5 / a^0.25 of Eq. (A.5).
    scale: f64,
    load_power: LoadPower,
}

impl FlashAlong<'_> {
    /// (X_Γ, X_J, X_G, θ_fl) at Γ: θ_fl = μ_m X_M X_J X_G (X_Γ w_Bt)^0.75 v^0.5 / a^0.25
    /// (ISO/TR 13989-1:2000 Eq. (A.5)): every factor at the point, as the scan and the named
    /// points were computed before the path's geometry was kept (the tests' reference).
    #[cfg(test)]
    fn at(&mut self, c: &Common, g: f64) -> (f64, f64, f64, f64) {
        let xg = self.path.load_sharing(g);
        let xj = self.path.approach_factor(g);
        let x_geo = c.x_alpha_beta * self.path.shape.at(g);
        (xg, xj, x_geo, self.scale * xj * x_geo * self.load_power.at(xg))
    }

    /// The sum of θ_fl over the [`STEPS`] midpoints from Γ_A to Γ_E, and θ_fl's maximum with its
    /// point over the midpoints and the ends themselves (the maximum is often at A or E). X_Γ, X_G,
    /// the side of the pitch point and |Γ|/(Γ_E − Γ_A) at each point depend on the mesh's
    /// geometry only and come from [`Geometric`], made once per mesh; θ_fl is the product of
    /// `FlashAlong::at` (the tests' reference) in the same order, so the same bits. (X_Γ w_Bt)^0.75 is computed again
    /// only where X_Γ differs from the point before, as [`LoadPower`] would.
    fn scan<'p>(&self, geo: &'p Geometric) -> (f64, f64, &'p AlongPoint) {
        let mut sum = 0.0;
        let (mid, ends) = geo.points.split_at(STEPS);
        // Γ_E (the last point) where no θ_fl exceeds −∞.
        let (mut max_t, mut max_p) = (f64::NEG_INFINITY, &ends[1]);
        let w_bt = self.load_power.w_bt;
        // X_J's approach side: Γ < 0 when the pinion drives, Γ > 0 when the wheel drives; no
        // approach term where Γ_E <= Γ_A (Path::approach_factor: so a NaN keeps the term).
        let relieved = !matches!(
            self.path.ge.partial_cmp(&self.path.ga),
            Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
        );
        let (drives, relief, scale) = (self.path.pinion_drives, self.path.relief, self.scale);
        let mut load = 0.0;
        let approach = |p: &AlongPoint| relieved && if drives { p.below_pitch } else { p.above_pitch };
        let mut theta = |p: &AlongPoint, approach: bool| {
            if !p.same_x_gamma {
                load = (p.x_gamma * w_bt).powf(0.75);
            }
            let xj = if approach { (1.0 + relief * p.r * p.r * p.r).max(1.0) } else { 1.0 };
            scale * xj * p.x_geo * load
        };
        // The midpoints on the approach side, as a range where the sides split the path into a
        // run below the pitch point and one above it (Geometric::sides), so that each run's
        // points are not asked their side; else each point is asked.
        let range = match (relieved, geo.sides) {
            (false, _) => Some(0..0),
            (true, Some((below_end, above_start))) => Some(if drives { 0..below_end } else { above_start..STEPS }),
            (true, None) => None,
        };
        let mut add = |p: &'p AlongPoint, t: f64| {
            sum += t;
            if t > max_t {
                (max_t, max_p) = (t, p);
            }
        };
        match range {
            Some(r) => {
                for p in &mid[..r.start] {
                    add(p, theta(p, false));
                }
                for p in &mid[r.clone()] {
                    add(p, theta(p, true));
                }
                for p in &mid[r.end..] {
                    add(p, theta(p, false));
                }
            }
            None => {
                for p in mid {
                    add(p, theta(p, approach(p)));
                }
            }
        }
        for p in ends {
            let t = theta(p, approach(p));
            if t > max_t {
                (max_t, max_p) = (t, p);
            }
        }
        (sum, max_t, max_p)
    }
}

/// One point of the scan with its load-independent factors: Γ, X_Γ, X_G = X_αβ X_BE-form(Γ),
/// the side of the pitch point, r = |Γ|/(Γ_E − Γ_A) of X_J, and whether X_Γ is the point
/// before's to the bit (the first point's is not).
#[derive(Debug, Clone, Copy, PartialEq)]
struct AlongPoint {
    gamma: f64,
    x_gamma: f64,
    x_geo: f64,
    /// Γ < 0.
    below_pitch: bool,
    /// Γ > 0.
    above_pitch: bool,
    r: f64,
    same_x_gamma: bool,
}

/// The scan's [`STEPS`] midpoints and its two ends (Γ_A, Γ_E) with their X_Γ and X_G: what
/// the scan takes from the mesh's geometry alone, the same at every load case of the mesh (a
/// stage's 18 load cases walk the same path). Kept by the exact bits of everything it is
/// computed from ([`Geometric::key`]), so a kept one is what computing it again would give.
#[derive(Debug, Clone, PartialEq)]
struct Geometric {
    key: [u64; 12],
    points: Vec<AlongPoint>,
    /// (n, m): the first n midpoints lie below the pitch point and none after them, the
    /// midpoints from m on above it and none before them; None where the sides do not split
    /// the midpoints so, which no path [`Geometric::new`] builds gives (its Γ values are
    /// monotone, and a Γ that is not a number falls on neither side: `Some((0, STEPS))`); kept
    /// as the scan's point-by-point fallback (review-20b L1).
    sides: Option<(usize, usize)>,
    /// The named points A, B, C, D, E of [`named_points`] (B and D where single contact exists,
    /// C where the pitch point lies on the path), with their X_Γ and X_G.
    named: Vec<AlongPoint>,
}

impl Geometric {
    /// What [`Path::load_sharing`] and [`super::Shape::at`] read, and X_αβ, bit for bit; the
    /// load-case fields of [`Path`] (the tip relief's term of X_J, which drives) are not in it.
    fn key(path: &Path, c: &Common) -> [u64; 12] {
        let sh = &path.shape;
        [
            path.ga.to_bits(),
            path.ge.to_bits(),
            path.rho_c1.to_bits(),
            path.p_bt.to_bits(),
            path.eps_alpha.to_bits(),
            path.eps_beta.to_bits(),
            path.x_but_end.to_bits(),
            path.ramp_width.to_bits(),
            sh.ua.to_bits(),
            sh.front.to_bits(),
            u64::from(sh.internal),
            c.x_alpha_beta.to_bits(),
        ]
    }

    /// Computes the points (the Γ of each as the scan always took it).
    fn new(path: &Path, c: &Common) -> Self {
        let (ga, ge) = (path.ga, path.ge);
        let point = |g: f64| AlongPoint {
            gamma: g,
            x_gamma: path.load_sharing(g),
            x_geo: c.x_alpha_beta * path.shape.at(g),
            below_pitch: g < 0.0,
            above_pitch: g > 0.0,
            r: g.abs() / (ge - ga),
            same_x_gamma: false,
        };
        let mut points = Vec::with_capacity(STEPS + 2);
        points.extend((0..STEPS).map(|i| point(ga + (ge - ga) * (i as f64 + 0.5) / STEPS as f64)));
        points.extend([point(ga), point(ge)]);
        for i in 1..points.len() {
            points[i].same_x_gamma = points[i].x_gamma.to_bits() == points[i - 1].x_gamma.to_bits();
        }
        let named = named_points(c, path.p_bt).into_iter().map(point).collect();
        let mid = &points[..STEPS];
        let below_end = mid.iter().take_while(|p| p.below_pitch).count();
        let above_start = STEPS - mid.iter().rev().take_while(|p| p.above_pitch).count();
        let split =
            !mid[below_end..].iter().any(|p| p.below_pitch) && !mid[..above_start].iter().any(|p| p.above_pitch);
        let sides = split.then_some((below_end, above_start));
        Geometric { key: Self::key(path, c), points, named, sides }
    }
}

/// How many meshes' [`Geometric`] a thread keeps (a planetary stage has two meshes, a pair one).
const GEOMETRIC_KEPT: usize = 4;

thread_local! {
    /// The [`Geometric`] of the last few meshes scanned on this thread, newest last.
    static GEOMETRIC: std::cell::RefCell<Vec<Geometric>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// `f` on the [`Geometric`] of `path` and `c`: the one kept when its key is theirs, else a new
/// one (kept, the oldest dropped beyond [`GEOMETRIC_KEPT`]).
fn with_geometric<T>(path: &Path, c: &Common, f: impl FnOnce(&Geometric) -> T) -> T {
    let key = Geometric::key(path, c);
    GEOMETRIC.with_borrow_mut(|kept| {
        let i = match kept.iter().position(|g| g.key == key) {
            Some(i) => i,
            None => {
                if kept.len() >= GEOMETRIC_KEPT {
                    kept.remove(0);
                }
                kept.push(Geometric::new(path, c));
                kept.len() - 1
            }
        };
        f(&kept[i])
    })
}

/// Γ of the named points A, B, C, D, E (B and D where single contact exists, C where the pitch
/// point lies on the path), in that order (the output adds the maximum's).
fn named_points(c: &Common, p_bt: f64) -> Vec<f64> {
    let [ga, ge] = c.gamma_a_e;
    let mut named = vec![ga];
    if c.eps_alpha > 1.0 && c.eps_alpha < 2.0 {
        named.push(ga + (c.eps_alpha - 1.0) * p_bt / c.rho_c1_mm); // B
    }
    if (ga..=ge).contains(&0.0) {
        named.push(0.0); // C
    }
    if c.eps_alpha > 1.0 && c.eps_alpha < 2.0 {
        named.push(ga + p_bt / c.rho_c1_mm); // D
    }
    named.push(ge);
    named
}

/// Rates the mesh by the flash temperature method.
pub fn rate(m: &ScuffingMesh, s: &Settings, c: &Common, notes: &mut Vec<Note>) -> Flash {
    rate_with(m, s, c, &MeshConstants::of(m, s), notes)
}

/// [`rate`] with the constants `k` of `m`'s mesh ([`MeshConstants::of`] for `m` and `s`).
pub(crate) fn rate_with(m: &ScuffingMesh, s: &Settings, c: &Common, k: &MeshConstants, notes: &mut Vec<Note>) -> Flash {
    let lub = &s.lubricant;
    let (x_l, x_r, mu_m) = friction(s, c, k, notes);
    let [k_a, ..] = m.k;
    let c_eff = k_a * m.f_t_n / (m.face_width_mm * m.c_gamma_alpha);
    notes.push(Note::info(crate::detail!(
        "scuffing ({}): load sharing X_Γ for unmodified profiles (spur) or with the 1.3 buttressing at the tips (helical); the forms for modified profiles are not modelled, tip relief enters through X_J",
        m.mesh
    )));
    // X_mp = (1 + n_p)/2 for a pinion meshing with n_p gears at once (Eq. (23)).
    let x_mp = 0.5 * (1.0 + f64::from(m.pinion_meshes.max(1)));
    let scale = mu_m * c.x_m * m.v_m_s.sqrt() / k.center_distance_quarter;
    let path = Path::new(m, c, c_eff, k.sin_beta_b);
    let stage = f64::from(lub.fzg_load_stage);
    // θ_S = 80 + (0.85 + 1.4 X_W) X_L S_FZG² (Eq. (99)).
    let theta_s = 80.0 + (0.85 + 1.4 * s.x_w) * x_l * stage * stage;
    // The scan and the named points take X_Γ and X_G from the mesh's kept geometry; θ_fl at a
    // point is FlashAlong::at's product, in its order ((X_Γ w_Bt)^0.75 computed again only where
    // X_Γ differs from the point before, as LoadPower does).
    let (theta_flm, theta_m, max_t, max_g, points) = with_geometric(&path, c, |geo| {
        let along = FlashAlong { path: &path, scale, load_power: LoadPower { w_bt: c.w_bt_n_mm, last: None } };
        let (sum, max_t, max_p) = along.scan(geo);
        // θ_flm, the mean over the path (Eq. (24)); θ_M = θ_oil + X_S 0.47 X_mp θ_flm (Eq. (22)).
        let theta_flm = sum / STEPS as f64;
        let theta_m = lub.oil_temperature_c + s.x_s * 0.47 * x_mp * theta_flm;
        let mut load_power = LoadPower { w_bt: c.w_bt_n_mm, last: None };
        let points = geo
            .named
            .iter()
            .chain(std::iter::once(max_p))
            .map(|p| {
                let (xg, x_geo) = (p.x_gamma, p.x_geo);
                let xj = path.approach_factor(p.gamma);
                let t = scale * xj * x_geo * load_power.at(xg);
                PathPoint { gamma: p.gamma, x_gamma: xg, x_j: xj, x_g: x_geo, theta_fl_c: t, theta_b_c: theta_m + t }
            })
            .collect::<Vec<_>>();
        (theta_flm, theta_m, max_t, max_p.gamma, points)
    });
    let theta_b_max = theta_m + max_t;
    // S_B (Eq. (100)).
    let s_b = (theta_s - lub.oil_temperature_c) / (theta_b_max - lub.oil_temperature_c);
    Flash {
        mu_m,
        x_r,
        x_l,
        x_j: path.approach_factor(max_g),
        c_eff_um: c_eff,
        x_mp,
        theta_flm_k: theta_flm,
        theta_m_c: theta_m,
        theta_b_max_c: theta_b_max,
        gamma_of_max: max_g,
        theta_s_c: theta_s,
        s_b,
        s_b_min: s.min_safety_flash,
        points,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rating::scuffing::{Lubricant, common};

    /// The KISSsoft helical pair of tests/validation_kisssoft_scuffing.rs (its report's inputs).
    fn mesh() -> ScuffingMesh {
        ScuffingMesh {
            mesh: crate::ids::RatedMesh::Pair,
            teeth: [24.0, 95.0],
            alpha_t: 20.284f64.to_radians(),
            alpha_wt: 22.856f64.to_radians(),
            beta: 10f64.to_radians(),
            beta_b: 9.391f64.to_radians(),
            center_distance_mm: 861.0,
            base_diameters_mm: [320.026, 1266.770],
            tip_diameters_mm: [380.747, 1395.376],
            face_width_mm: 360.0,
            eps_beta: 1.421,
            v_m_s: 20.83,
            f_t_n: 240064.4,
            k: [1.25, 1.0, 1.092, 1.150, 1.069],
            c_gamma_alpha: 18.632,
            tip_relief_um: 2.0,
            e_r_mpa: 206000.0 / (1.0 - 0.3 * 0.3),
            b_m: [13.78, 13.78],
            ra_um: 0.6,
            rz_um: 4.8,
            pinion_drives: true,
            pinion_meshes: 1,
        }
    }

    fn settings() -> Settings {
        Settings {
            edition: Edition::Tr2000,
            lubricant: Lubricant {
                nu40_mm2_s: 220.0,
                nu100_mm2_s: 19.0,
                density_15c_kg_m3: 880.0,
                oil_temperature_c: 80.0,
                fzg_load_stage: 14,
                base_factor_x_l: 1.0,
            },
            x_s: 1.0,
            x_w: 1.0,
            x_w_rel: 1.0,
            min_safety_flash: 2.0,
            min_safety_integral: 1.8,
        }
    }

    /// The scan as it was before the path's geometry and the mesh's constants were kept: every
    /// factor computed at each point by [`FlashAlong::at`], the constants afresh. Returns
    /// (θ_flm, θ_fl max, Γ of max, θ_fl at the named points and the maximum).
    fn direct(m: &ScuffingMesh, s: &Settings) -> (f64, f64, f64, Vec<f64>) {
        let c = common(m, s);
        let (_, _, mu_m) = friction(s, &c, &MeshConstants::of(m, s), &mut Vec::new());
        let c_eff = m.k[0] * m.f_t_n / (m.face_width_mm * m.c_gamma_alpha);
        let scale = mu_m * c.x_m * m.v_m_s.sqrt() / m.center_distance_mm.powf(0.25);
        let path = Path::new(m, &c, c_eff, m.beta_b.sin());
        let mut along = FlashAlong { path: &path, scale, load_power: LoadPower { w_bt: c.w_bt_n_mm, last: None } };
        let [ga, ge] = c.gamma_a_e;
        let mut sum = 0.0;
        let (mut max_t, mut max_g) = (f64::NEG_INFINITY, ge);
        for i in 0..STEPS {
            let g = ga + (ge - ga) * (i as f64 + 0.5) / STEPS as f64;
            let t = along.at(&c, g).3;
            sum += t;
            if t > max_t {
                (max_t, max_g) = (t, g);
            }
        }
        for g in [ga, ge] {
            let t = along.at(&c, g).3;
            if t > max_t {
                (max_t, max_g) = (t, g);
            }
        }
        let mut named = named_points(&c, path.p_bt);
        named.push(max_g);
        let named = named.into_iter().map(|g| along.at(&c, g).3).collect();
        (sum / STEPS as f64, max_t, max_g, named)
    }

    #[test]
    fn kept_mesh_constants_give_the_fresh_result_bit_for_bit() {
        // Meshes and oils that differ from the base in one input each of the mesh's constants
        // (each a part of MeshConstants::key), and load cases of the base mesh (which take its
        // constants), rated in turn twice, more than CONSTANTS_KEPT hold: each result through
        // the kept constants is the one with its constants computed afresh (the named source),
        // to the bit (serde: every number's shortest round-trip form). With a key part left out,
        // a mesh differing in it takes another's constants and fails here (tried: R_a).
        use crate::rating::scuffing::{MeshConstants, rate_with};
        let base = mesh();
        let s0 = settings();
        let mut cases: Vec<(ScuffingMesh, Settings)> = Vec::new();
        let m = |f: &dyn Fn(&mut ScuffingMesh)| {
            let mut x = base;
            f(&mut x);
            (x, s0)
        };
        cases.push((base, s0));
        cases.push(m(&|x| x.teeth[0] = 25.0));
        cases.push(m(&|x| x.teeth[1] = 96.0));
        cases.push(m(&|x| x.alpha_t = 20.5f64.to_radians()));
        cases.push(m(&|x| x.alpha_wt = 23.5f64.to_radians()));
        cases.push(m(&|x| x.beta_b = 12f64.to_radians()));
        cases.push(m(&|x| x.center_distance_mm = 865.0));
        cases.push(m(&|x| x.base_diameters_mm[0] = 321.0));
        cases.push(m(&|x| x.base_diameters_mm[1] = 1268.0));
        cases.push(m(&|x| x.tip_diameters_mm[0] = 382.0));
        cases.push(m(&|x| x.tip_diameters_mm[1] = 1397.0));
        cases.push(m(&|x| x.eps_beta = 0.6));
        cases.push(m(&|x| x.e_r_mpa = 210000.0));
        cases.push(m(&|x| x.b_m[0] = 14.5));
        cases.push(m(&|x| x.b_m[1] = 14.5));
        cases.push(m(&|x| x.ra_um = 0.8));
        let oil = |f: &dyn Fn(&mut Lubricant)| {
            let mut s = s0;
            f(&mut s.lubricant);
            (base, s)
        };
        cases.push(oil(&|l| l.nu40_mm2_s = 320.0));
        cases.push(oil(&|l| l.nu100_mm2_s = 24.0));
        cases.push(oil(&|l| l.density_15c_kg_m3 = 900.0));
        cases.push(oil(&|l| l.oil_temperature_c = 90.0));
        // Load cases of the base mesh: its constants kept, the case's own inputs read afresh.
        cases.push(m(&|x| {
            x.f_t_n = 150000.0;
            x.k = [1.0, 1.0, 1.05, 1.2, 1.1];
            x.v_m_s = 12.0;
        }));
        cases.push(m(&|x| x.tip_relief_um = 90.0));
        cases.push(oil(&|l| l.fzg_load_stage = 10));
        let text = |r: &crate::rating::scuffing::ScuffingResult| serde_json::to_string(r).unwrap();
        let fresh: Vec<String> = cases.iter().map(|(m, s)| text(&rate_with(m, s, &MeshConstants::of(m, s)))).collect();
        for (k, f) in fresh.iter().enumerate().skip(1) {
            assert_ne!(*f, fresh[0], "case {k} changes the result");
        }
        // Each right after the base, whose constants are then kept: a key that missed the
        // input a case changes would hand it the base's.
        let rate = |k: usize| text(&crate::rating::scuffing::rate(&cases[k].0, &cases[k].1));
        for round in 0..2 {
            for k in 0..cases.len() {
                assert_eq!(rate(0), fresh[0], "round {round}, the base before case {k}");
                assert_eq!(rate(k), fresh[k], "round {round}, case {k}");
            }
        }
    }

    #[test]
    fn the_scan_by_sides_is_the_scan_point_by_point() {
        // The scan that takes the approach side as a run of midpoints (Geometric::sides) against
        // the same scan asking each point its side (sides = None, the form for a path the sides
        // do not split): the same sum, maximum and point, to the bit, with either gear driving,
        // a relief below and beyond C_eff, spur and helical.
        let base = mesh();
        let s = settings();
        let mut split = 0;
        for m in [
            base,
            ScuffingMesh { pinion_drives: false, ..base },
            ScuffingMesh { eps_beta: 0.0, ..base },
            ScuffingMesh { tip_relief_um: 90.0, ..base },
            ScuffingMesh { f_t_n: 150000.0, pinion_drives: false, ..base },
        ] {
            let c = common(&m, &s);
            let k = MeshConstants::of(&m, &s);
            let (_, _, mu_m) = friction(&s, &c, &k, &mut Vec::new());
            let c_eff = m.k[0] * m.f_t_n / (m.face_width_mm * m.c_gamma_alpha);
            let path = Path::new(&m, &c, c_eff, k.sin_beta_b);
            let scale = mu_m * c.x_m * m.v_m_s.sqrt() / k.center_distance_quarter;
            let along = FlashAlong { path: &path, scale, load_power: LoadPower { w_bt: c.w_bt_n_mm, last: None } };
            let geo = Geometric::new(&path, &c);
            split += usize::from(geo.sides.is_some_and(|(b, a)| b > 0 && a < STEPS));
            let pointwise = Geometric { sides: None, ..geo.clone() };
            let bits = |(sum, t, p): (f64, f64, &AlongPoint)| (sum.to_bits(), t.to_bits(), p.gamma.to_bits());
            assert_eq!(bits(along.scan(&geo)), bits(along.scan(&pointwise)), "{m:?}");
        }
        assert_eq!(split, 5, "each path has midpoints on both sides of the pitch point");
    }

    #[test]
    fn kept_path_geometry_gives_the_direct_scan_bit_for_bit() {
        // Meshes that differ in one geometric input each (each changes a field of the key),
        // and load cases on the same geometry (which reuse it), rated in turn more often than
        // GEOMETRIC_KEPT holds: every result is the direct scan's, to the bit. A key that
        // missed a field would hand one mesh another's X_Γ or X_G and fail here.
        let base = mesh();
        let mut meshes = vec![base];
        meshes.push(ScuffingMesh { eps_beta: 0.0, ..base }); // spur load sharing
        meshes.push(ScuffingMesh { eps_beta: 0.6, ..base }); // the interpolated form
        meshes.push(ScuffingMesh { beta_b: 20f64.to_radians(), ..base }); // ramp width
        meshes.push(ScuffingMesh { alpha_wt: 23.5f64.to_radians(), ..base }); // X_αβ, ρ_C1
        meshes.push(ScuffingMesh { tip_diameters_mm: [382.0, 1395.376], ..base }); // Γ_E, ε_α
        meshes.push(ScuffingMesh { teeth: [24.0, 96.0], ..base }); // u
        meshes.push(ScuffingMesh { pinion_drives: false, ..base }); // X_J's side (not geometry)
        meshes.push(ScuffingMesh { f_t_n: 150000.0, k: [1.0, 1.0, 1.05, 1.2, 1.1], ..base }); // a load case
        meshes.push(ScuffingMesh { tip_relief_um: 90.0, ..base }); // C_a beyond C_eff: X_J = 1
        let s = settings();
        for round in 0..2 {
            for (k, m) in meshes.iter().enumerate() {
                let c = common(m, &s);
                let f = rate(m, &s, &c, &mut Vec::new());
                let (flm, max_t, max_g, named) = direct(m, &s);
                let what = format!("round {round}, mesh {k}");
                let got: Vec<u64> = f.points.iter().map(|p| p.theta_fl_c.to_bits()).collect();
                assert_eq!(got, named.iter().map(|t| t.to_bits()).collect::<Vec<_>>(), "{what}: named points");
                assert_eq!(f.theta_flm_k.to_bits(), flm.to_bits(), "{what}: θ_flm {} against {flm}", f.theta_flm_k);
                assert_eq!(f.gamma_of_max.to_bits(), max_g.to_bits(), "{what}: Γ of max");
                assert_eq!(f.theta_b_max_c.to_bits(), (f.theta_m_c + max_t).to_bits(), "{what}: θ_Bmax");
            }
        }
        // The meshes differ: no two give the same mean flash temperature (the test would not
        // tell a wrong reuse from a right one otherwise).
        let flm: Vec<u64> = meshes.iter().map(|m| direct(m, &s).0.to_bits()).collect();
        for i in 0..flm.len() {
            for j in 0..i {
                assert_ne!(flm[i], flm[j], "meshes {i} and {j} give the same θ_flm");
            }
        }
    }
}
