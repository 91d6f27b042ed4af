//! The load factors of ISO 6336-1:2006 method B for one load case: the mesh stiffness
//! (clause 9), the dynamic factor K_v (6.5), the face load factors K_Hβ, K_Fβ (7.6, 7.8) and
//! the transverse load factors K_Hα, K_Fα (8.3). What does not depend on the load (c'_th,
//! C_R, C_B, tolerances, the reduced mass, Table 10's coefficients, N_F, the limits of K_α) is
//! prepared once per mesh.

use std::borrow::Cow;

use super::{Geometry, Rec};
use crate::gears::tolerances::{self, RatingTolerances};
use crate::rating::iso6336_1::{self, ResonanceRange};
use crate::rating::materials::IsoClass;
use crate::rating::{Dynamics, GearInput, GivenTolerances, PairInput, PairLoad, Resonance, Symbol};

/// The load-independent part of the load factors.
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    k_gamma: f64,
    c_th: f64,
    c_r: f64,
    c_b: f64,
    c_r_limited: bool,
    /// c'_th C_M C_R C_B cos β (ISO 6336-1:2006 Eq. (63) before the line-load term).
    c_prime_full_load: f64,
    /// 0.75 ε_α + 0.25 of Eq. (65).
    c_gamma_ratio: f64,
    z_n1: f64,
    z_n2: Option<f64>,
    tol: Tolerances,
    classes: [IsoClass; 2],
    sigma_hlim: [f64; 2],
    m_red: f64,
    /// 30 000 / (π z1) of Eq. (6).
    n_e1_per_root: f64,
    c_a: f64,
    c_v: [f64; 7],
    f_bx: f64,
    n_f: f64,
    bh_limited: bool,
    /// d, m_n or b outside the ISO 1328-1:1995 ranges the tolerances are taken from.
    iso_range_notes: Vec<Cow<'static, str>>,
    h_max: f64,
    f_max: f64,
}

/// C_M of ISO 6336-1:2006 9.3.2 for solid disc gears.
const C_M: f64 = 0.8;

/// The mesh's tolerances (ISO 1328-1:1995, or given), the larger of its two gears'.
#[derive(Debug, Clone)]
struct Tolerances {
    f_pb: f64,
    f_fa: f64,
    /// f_pb, f_fα, F_β of ISO 1328-1:1995 at the grades, kept beside given tolerances.
    iso: Option<[f64; 3]>,
    note: Option<Cow<'static, str>>,
}

/// The load factors of one load case.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LoadFactors {
    pub v_m_s: f64,
    pub k_a: f64,
    pub k_gamma: f64,
    pub k_v: f64,
    pub k_h_beta: f64,
    pub k_f_beta: f64,
    pub k_h_alpha: f64,
    pub k_f_alpha: f64,
    pub resonance: Resonance,
}

impl Prepared {
    /// Everything of the load factors that the load does not change.
    pub fn new(p: &PairInput, g: &Geometry) -> Self {
        let i1 = &p.g1.gear.involute;
        let i2 = &p.g2.gear.involute;
        let z_n1 = g.z_n[0];
        let z_n2 = if g.internal { None } else { Some(g.z_n[1]) };
        // Eq. (64) is written for the pinion, the gear with fewer teeth: a mesh listed larger gear
        // first (a sun with more teeth than its planets) takes its gears the other way round here.
        let c_th = match z_n2 {
            Some(zn2) if zn2 < z_n1 => iso6336_1::c_th(zn2, Some(z_n1), i2.spec.profile_shift, i1.spec.profile_shift),
            _ => iso6336_1::c_th(z_n1, z_n2, i1.spec.profile_shift, i2.spec.profile_shift),
        };
        let c_b = iso6336_1::c_b(p.rack.0, i1.spec.normal_pressure_angle_deg);
        // Gear blank factor: each gear's C_R by Eq. (69); the pair takes their mean (a solid blank
        // is 1), ISO 6336-1:2006 9.3.3.
        let (c_r1, lim1) = iso6336_1::c_r(p.g1.blank.web_ratio, p.g1.blank.rim_ratio);
        let (c_r2, lim2) = iso6336_1::c_r(p.g2.blank.web_ratio, p.g2.blank.rim_ratio);
        let c_r = 0.5 * (c_r1 + c_r2);
        let h = |x: &GearInput| 0.5 * (x.gear.tip_diameter_mm.abs() - x.gear.root_diameter_mm.abs()).abs();
        let bh = (g.b / h(&p.g1)).min(g.b / h(&p.g2));
        // The limit of K_Hα takes Z_ε as computed, before any override.
        let z_eps = crate::rating::iso6336_2::z_eps(g.eps_a, g.eps_b);
        let c_a = p.tip_relief_um.unwrap_or_else(|| {
            let s = 0.5 * (p.g1.sigma_hlim_mpa + p.g2.sigma_hlim_mpa);
            (1.0 / 18.0) * (s / 97.0 - 18.45).powi(2) + 1.5 // C_ay, Table 8
        });
        // ISO 1328-1:1995 of both gears at their grades; F_β of the pinion is the mesh's F_βx
        // when neither a misalignment nor a helix deviation is given.
        let d2 = p.g2.gear.involute.reference_diameter_mm;
        let (iso, outside) = tolerances::iso1328_1995_rating_pair(
            [g.d1, d2],
            g.m_n,
            g.b,
            g.cos_alpha_t,
            [p.g1.accuracy_grade, p.g2.accuracy_grade],
        );
        // The notes' text only when a size lies outside the ranges.
        let mut iso_range_notes: Vec<Cow<'static, str>> = Vec::new();
        for d in [g.d1, d2].into_iter().filter(|_| outside) {
            for n in tolerances::iso1328_1995_range_notes(d, g.m_n, g.b) {
                if !iso_range_notes.iter().any(|x| *x == n) {
                    iso_range_notes.push(n.into());
                }
            }
        }
        let f_bx =
            p.misalignment_um.unwrap_or_else(|| p.g1.tolerances.f_beta_um.unwrap_or(iso[0].total_helix_f_beta_um));
        Prepared {
            k_gamma: p.k_gamma,
            c_th,
            c_r,
            c_b,
            c_r_limited: lim1 || lim2,
            c_prime_full_load: c_th * C_M * c_r * c_b * g.cos_beta, // Eq. (63)
            c_gamma_ratio: 0.75 * g.eps_a + 0.25,
            z_n1,
            z_n2,
            tol: tolerances(p, g, &iso),
            classes: [p.g1.material.iso_class, p.g2.material.iso_class],
            sigma_hlim: [p.g1.sigma_hlim_mpa, p.g2.sigma_hlim_mpa],
            m_red: reduced_mass(p, g.internal),
            n_e1_per_root: 30_000.0 / (std::f64::consts::PI * g.z1),
            c_a,
            c_v: iso6336_1::c_v(g.eps_g),
            f_bx,
            n_f: iso6336_1::n_f(if bh < 3.0 { 3.0 } else { bh }),
            bh_limited: bh < 3.0,
            iso_range_notes,
            h_max: g.eps_g / (g.eps_a * z_eps * z_eps),
            f_max: g.eps_g / (0.25 * g.eps_a + 0.75),
        }
    }

    /// The load factors of one load case, in the order of ISO 6336-1:2006; `k_v_forced`
    /// replaces the computed K_v without a note. Inlined into the mesh's one caller: out of line
    /// it cost ~110 instructions a load case more (its factors written through a pointer).
    #[inline(always)]
    pub fn rate<const G: bool>(
        &self,
        g: &Geometry,
        load: &PairLoad,
        k_v_forced: Option<f64>,
        c: &mut Rec<'_, G>,
    ) -> LoadFactors {
        let f_t = load.f_t_n;
        let v = crate::units::circumferential_speed_m_s(g.pi_d1, load.n1_rpm.abs()); // pitch line velocity, m/s
        c.set(Symbol::FTN, f_t);
        // Nominal axial and radial loads at the reference circle: F_t tan β, F_t tan α_t.
        c.set(Symbol::FAN, f_t * g.tan_beta);
        c.set(Symbol::FRN, f_t * g.tan_alpha_t);
        c.set(Symbol::VMS, v);
        let k_a = c.put(Symbol::KA, load.k_a);
        let k_gamma = c.put(Symbol::KGamma, self.k_gamma);
        if self.c_r_limited {
            c.note(Cow::Borrowed(
                "b_s/b limited to 0.2..1.2 and s_R/m_n to at least 1 for C_R (ISO 6336-1:2006 Eq. (69))",
            ));
        }
        let f_kk = f_t * k_a * k_gamma;
        let line = f_kk / g.b;
        let (c_prime, c_ga, c_gb) = self.stiffness(line, c);
        let t = &self.tol;
        if let Some(n) = &t.note {
            c.note(n.clone());
        }
        for n in &self.iso_range_notes {
            c.note(n.clone());
        }
        let running_in = |f: f64| {
            0.5 * (iso6336_1::running_in_alpha_um(self.classes[0], self.sigma_hlim[0], f, v)
                + iso6336_1::running_in_alpha_um(self.classes[1], self.sigma_hlim[1], f, v))
        };
        let (y_a, y_f_run) = (running_in(t.f_pb), running_in(t.f_fa));
        c.set(Symbol::FPbUm, t.f_pb);
        c.set(Symbol::FFAlphaUm, t.f_fa);
        c.set(Symbol::YAlphaUm, y_a);
        c.set(Symbol::YFUm, y_f_run);
        let mut resonance = Resonance::default();
        let k_v = self.dynamic(load, line, c_prime, c_ga, y_a, y_f_run, k_v_forced, &mut resonance, c);
        let (k_h_beta, k_f_beta) = self.face(f_kk * k_v / g.b, c_gb, v, c);
        let (k_h_alpha, k_f_alpha) = self.transverse(g, f_kk * k_v * k_h_beta, c_ga, y_a, c);
        LoadFactors { v_m_s: v, k_a, k_gamma, k_v, k_h_beta, k_f_beta, k_h_alpha, k_f_alpha, resonance }
    }

    /// c', c_γα, c_γβ at the line load F_t K_A K_γ / b (ISO 6336-1:2006 Eqs. (63), (65), (66)).
    #[inline(always)]
    fn stiffness<const G: bool>(&self, line: f64, c: &mut Rec<'_, G>) -> (f64, f64, f64) {
        let mut c_prime = self.c_prime_full_load;
        if line < 100.0 {
            c_prime *= (line / 100.0).sqrt().sqrt(); // Eq. (63) for F_t K_A / b < 100 N/mm: (w/100)^0.25
            c.note(Cow::Borrowed(
                "line load F_t K_A K_γ / b below 100 N/mm: c' reduced by (w/100)^0.25 (ISO 6336-1:2006 Eq. (63))",
            ));
        }
        let c_ga = c_prime * self.c_gamma_ratio; // Eq. (65)
        let c_gb = 0.85 * c_ga; // Eq. (66)
        c.set(Symbol::CTh, self.c_th);
        c.set(Symbol::CM, C_M);
        c.set(Symbol::CR, self.c_r);
        c.set(Symbol::CB, self.c_b);
        c.set(Symbol::CPrime, c_prime);
        c.set(Symbol::CGammaAlpha, c_ga);
        c.set(Symbol::CGammaBeta, c_gb);
        c.set(Symbol::ZN1, self.z_n1);
        if let Some(z) = self.z_n2 {
            c.set(Symbol::ZN2, z);
        }
        if let Some([pb, fa, fb]) = self.tol.iso {
            c.set(Symbol::FPbIso1328Um, pb);
            c.set(Symbol::FFAlphaIso1328Um, fa);
            c.set(Symbol::FBetaIso1328Um, fb);
        }
        (c_prime, c_ga, c_gb)
    }

    /// K_v by method B (ISO 6336-1:2006 6.5): the resonance speed n_E1 of Eq. (6) from c_γα
    /// and the reduced mass, the ratio N of Eq. (9), N_S of Eqs. (11), (12), B_p, B_f, B_k of
    /// Eqs. (15)–(17), and K_v in N's range.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn dynamic<const G: bool>(
        &self,
        load: &PairLoad,
        line: f64,
        c_prime: f64,
        c_ga: f64,
        y_a: f64,
        y_f_run: f64,
        k_v_forced: Option<f64>,
        resonance: &mut Resonance,
        c: &mut Rec<'_, G>,
    ) -> f64 {
        let n_e1 = self.n_e1_per_root * (c_ga / self.m_red).sqrt(); // Eq. (6)
        let n_ratio = load.n1_rpm.abs() / n_e1; // Eq. (9)
        let n_s = if line < 100.0 { 0.5 + 0.35 * (line / 100.0).sqrt() } else { 0.85 }; // Eqs. (11), (12)
        let b_p = c_prime * (self.tol.f_pb - y_a) / line; // Eq. (15)
        let b_f = c_prime * (self.tol.f_fa - y_f_run) / line; // Eq. (16)
        let b_k = (1.0 - c_prime * self.c_a / line).abs(); // Eq. (17)
        let (kv, range) = iso6336_1::k_v_with(&self.c_v, n_ratio, n_s, b_p, b_f, b_k);
        // The main resonance range is a failed check of the caller's ([`Resonance`]); the
        // intermediate range, where K_v is interpolated, a note.
        *resonance = Resonance { ratio_n: n_ratio, lower_limit_n_s: n_s, range };
        if range == ResonanceRange::Intermediate {
            c.warn(
                format!(
                    "resonance ratio N = {n_ratio:.3} lies in the {} range of ISO 6336-1 (N_S = {n_s:.3} to 1.5): avoid this speed",
                    range.as_str()
                )
                .into(),
            );
        }
        c.set(Symbol::NE1Rpm, n_e1);
        c.set(Symbol::ResonanceRatioN, n_ratio);
        c.set(Symbol::MRedKgMm, self.m_red);
        c.set(Symbol::TipReliefUm, self.c_a);
        match k_v_forced {
            Some(k) => {
                c.set(Symbol::KV, k);
                k
            }
            None => c.put(Symbol::KV, kv),
        }
    }

    /// K_Hβ by Eqs. (41), (42) from F_βy = F_βx − y_β (Eqs. (44)–(46)) at the load F_m/b, and
    /// K_Fβ = K_Hβ^N_F (Eq. (57), b/h at least 3, ISO 6336-1:2006 7.8).
    #[inline(always)]
    fn face<const G: bool>(&self, f_m_b: f64, c_gb: f64, v: f64, c: &mut Rec<'_, G>) -> (f64, f64) {
        let f_bx = self.f_bx;
        let y_b = 0.5
            * (iso6336_1::running_in_beta_um(self.classes[0], self.sigma_hlim[0], f_bx, v)
                + iso6336_1::running_in_beta_um(self.classes[1], self.sigma_hlim[1], f_bx, v));
        let f_by = (f_bx - y_b).max(0.0);
        c.set(Symbol::FBetaXUm, f_bx);
        c.set(Symbol::FBetaYUm, f_by);
        let k_hb = c.put(Symbol::KHBeta, iso6336_1::k_h_beta(c_gb, f_by, f_m_b));
        if self.bh_limited {
            c.note(Cow::Borrowed("b/h below 3: taken as 3 for K_Fβ (ISO 6336-1:2006 7.8)"));
        }
        let k_fb = c.put(Symbol::KFBeta, k_hb.powf(self.n_f)); // Eq. (57)
        (k_hb, k_fb)
    }

    /// K_Hα, K_Fα (ISO 6336-1:2006 8.3) at F_tH = F_t K_A K_γ K_v K_Hβ, with their limits.
    #[inline(always)]
    fn transverse<const G: bool>(
        &self,
        g: &Geometry,
        f_th: f64,
        c_ga: f64,
        y_a: f64,
        c: &mut Rec<'_, G>,
    ) -> (f64, f64) {
        // Eqs. (75), (76): f_pb, replaced by f_fα where that is the larger (ISO 6336-1:2006 8.3.4),
        // less the running-in allowance y_α of the base pitch deviation (Table 8).
        let f_pe = self.tol.f_pb.max(self.tol.f_fa);
        let term = c_ga * (f_pe - y_a) / (f_th / g.b);
        let raw = iso6336_1::k_alpha_raw(g.eps_g, term);
        let k_ha_v = raw.clamp(1.0, self.h_max.max(1.0));
        let k_fa_v = raw.clamp(1.0, self.f_max.max(1.0));
        if raw < 1.0 {
            c.note(Cow::Borrowed("K_Hα, K_Fα below 1 from Eq. (75): taken as 1 (ISO 6336-1:2006 8.3.4)"));
        }
        if raw > self.h_max {
            c.note(Cow::Borrowed("K_Hα limited to ε_γ/(ε_α Z_ε²) (ISO 6336-1:2006 Eq. (77))"));
        }
        if raw > self.f_max {
            c.note(Cow::Borrowed("K_Fα limited to ε_γ/(0.25 ε_α + 0.75) (ISO 6336-1:2006 Eq. (78))"));
        }
        (c.put(Symbol::KHAlpha, k_ha_v), c.put(Symbol::KFAlpha, k_fa_v))
    }
}

/// Tolerances (ISO 1328-1:1995 `iso` of pinion and wheel at their grades, or given) of the
/// mesh: each the larger of its two gears'.
fn tolerances(p: &PairInput, g: &Geometry, iso: &[RatingTolerances; 2]) -> Tolerances {
    let cos_at = g.cos_alpha_t;
    // ISO/TR 10064-1: f_pb = f_pt cos α_t
    let tol = |x: &GearInput, t: &RatingTolerances| {
        let f_pb = x.tolerances.f_pb_um.unwrap_or_else(|| x.tolerances.f_pt_um.map_or(t.f_pb_um, |f| f * cos_at));
        (f_pb, x.tolerances.f_f_alpha_um.unwrap_or(t.profile_form_f_f_alpha_um))
    };
    let (f_pb1, f_fa1) = tol(&p.g1, &iso[0]);
    let (f_pb2, f_fa2) = tol(&p.g2, &iso[1]);
    let (f_pb, f_fa) = (f_pb1.max(f_pb2), f_fa1.max(f_fa2));
    let given = |t: &GivenTolerances| t.f_pt_um.or(t.f_pb_um).or(t.f_f_alpha_um).or(t.f_beta_um).is_some();
    if !(given(&p.g1.tolerances) || given(&p.g2.tolerances)) {
        return Tolerances { f_pb, f_fa, iso: None, note: None };
    }
    // Tolerances given as values: the ISO 1328-1:1995 values are kept beside them.
    let pb = iso[0].f_pb_um.max(iso[1].f_pb_um);
    let fa = iso[0].profile_form_f_f_alpha_um.max(iso[1].profile_form_f_f_alpha_um);
    let note = format!(
        "tolerances given: f_pb = {f_pb:.2} µm, f_fα = {f_fa:.2} µm (ISO 1328-1:1995 at the grades: {pb:.2}, {fa:.2} µm)"
    );
    Tolerances { f_pb, f_fa, iso: Some([pb, fa, iso[0].total_helix_f_beta_um]), note: Some(note.into()) }
}

/// The reduced mass of K_v (ISO 6336-1:2006 6.5.9), kg/mm: a planetary sun shares its mass
/// with its planets, a ring is taken as infinitely heavy against its planet.
fn reduced_mass(p: &PairInput, internal: bool) -> f64 {
    let mass = |x: &GearInput| {
        iso6336_1::equivalent_mass_kg_mm(
            x.gear.tip_diameter_mm,
            x.gear.root_diameter_mm,
            x.gear.involute.base_diameter_mm,
            x.blank.bore_diameter_mm,
            x.material.density_kg_m3 * crate::units::KG_MM3_PER_KG_M3,
        )
    };
    let m1 = mass(&p.g1);
    match (p.dynamics, internal) {
        // The ring is taken as infinitely heavy against the planet (ISO 6336-1:2006 6.5.9).
        (Dynamics::PlanetRing, _) | (Dynamics::Parallel, true) => m1,
        (Dynamics::SunPlanet { planets }, _) => {
            let mp = mass(&p.g2);
            m1 * mp / (m1 + f64::from(planets) * mp)
        }
        (Dynamics::Parallel, false) => {
            // ISO 6336-1:2006 6.5.9, m_red = m1 m2 / (m1 + m2), the reduced mass Eq. (30) writes with
            // the pinion's d_m1, d_b1 and u²: each gear's mass here refers to its own base radius.
            let m2 = mass(&p.g2);
            m1 * m2 / (m1 + m2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixture::spur_18_37;
    use crate::rating::{Symbol, rate_pair};
    use approx::assert_relative_eq;

    #[test]
    fn mesh_stiffness_by_hand() {
        // The 18/37 spur pair, m_n = 2, x = 0, d_a = m (z + 2): ε_α = (g_a1 + g_a2 − a sin α)/p_bt
        // = (10.672432 + 17.667557 − 18.811108)/5.904263 = 1.613899 (ISO 21771).
        // c'_th by ISO 6336-1:2006 Eq. (64): q' = 0.04723 + 0.15551/18 + 0.25791/37 = 0.0628399,
        // c'_th = 15.913435; C_B (Eq. (67)) = 1 + 0.5 (1.2 − 1.25) = 0.975; C_M = 0.8, C_R = 1,
        // β = 0: c' = 15.913435 · 0.8 · 0.975 = 12.412479 (Eq. (63), F_t K_A/b = 250 >= 100);
        // c_γα = c' (0.75 ε_α + 0.25) = 18.127481 (Eq. (65)); c_γβ = 0.85 c_γα = 15.408359 (Eq. (66)).
        let r = rate_pair(&spur_18_37(&[]));
        let m = &r.mesh_factors;
        assert_relative_eq!(m[Symbol::CTh], 15.913435, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::CB], 0.975, epsilon = 1e-12);
        assert_relative_eq!(m[Symbol::CPrime], 12.412479, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::CGammaAlpha], 18.127481, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::CGammaBeta], 15.408359, epsilon = 1e-6);
        // F_t = 1500 N: the line load 75 N/mm < 100, c' × (75/100)^0.25 = 0.930605 → 11.551113.
        let mut p = spur_18_37(&[]);
        p.f_t_n = 1500.0;
        let r = rate_pair(&p);
        assert_relative_eq!(r.mesh_factors[Symbol::CPrime], 11.551113, epsilon = 1e-6);
        assert!(r.notes.iter().any(|n| n.starts_with("line load F_t K_A K_γ / b below 100 N/mm")));
    }

    #[test]
    fn iso1328_tolerances_taken_outside_their_ranges_are_noted() {
        // ISO 1328-1:1995 tabulates b from 4 to 1000 mm (and d from 5, m_n from 0.5 mm): the
        // 18/37 pair (d = 36, 74 mm, m_n = 2, b = 20 mm) is inside, a 1200 mm face is not; its
        // formulas then take b itself, said once for the mesh.
        let r = rate_pair(&spur_18_37(&[]));
        assert!(!r.notes.iter().any(|n| n.starts_with("ISO 1328-1:1995:")), "{:?}", r.notes);
        let mut wide = spur_18_37(&[]);
        wide.mesh.face_width_mm = 1200.0;
        let r = rate_pair(&wide);
        let want = "ISO 1328-1:1995: b = 1200.000 mm is outside its ranges (4 to 1000 mm); the tolerance formulas take the value itself";
        assert_eq!(r.notes.iter().filter(|n| *n == want).count(), 1, "{:?}", r.notes);
    }

    #[test]
    fn face_and_transverse_load_factors_by_hand() {
        // K_v given as 1.05 so that the face and transverse factors are worked from it alone.
        // F_βx = F_β of ISO 1328-1:1995, grade 6, d = 36 mm (20..50: 31.623), b = 20 mm (10..20:
        // 14.142): (0.1 · 5.6234 + 0.63 · 3.7606 + 4.2) √2 = 10.085 → 10 µm; y_β = 0.15 F_βx = 1.5
        // (Eq. (45), case-hardened), F_βy = 8.5 µm; F_m/b = 5000 · 1.05/20 = 262.5 N/mm:
        // K_Hβ = 1 + 15.408359 · 8.5/(2 · 262.5) = 1.249469 (Eq. (41)).
        // h = (d_a − d_f)/2 = (40 − 31)/2 = 4.5 mm, b/h = 4.4444: N_F = (b/h)²/(1 + b/h + (b/h)²)
        // = 0.783929 (Eq. (57)), K_Fβ = 1.249469^0.783929 = 1.190764.
        let r = rate_pair(&spur_18_37(&[(Symbol::KV, 1.05)]));
        let m = &r.mesh_factors;
        assert_eq!(m[Symbol::FBetaXUm], 10.0);
        assert_relative_eq!(m[Symbol::FBetaYUm], 8.5, epsilon = 1e-12);
        assert_relative_eq!(m[Symbol::KHBeta], 1.249469, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::KFBeta], 1.190764, epsilon = 1e-6);
        assert!(!r.notes.iter().any(|n| n.starts_with("b/h below 3")));
        // A face of 10 mm: b/h = 2.22 < 3 is taken as 3 (ISO 6336-1:2006 7.8), N_F = 9/13.
        let mut narrow = spur_18_37(&[(Symbol::KV, 1.05), (Symbol::KHBeta, 1.25)]);
        narrow.mesh.face_width_mm = 10.0;
        let n = rate_pair(&narrow);
        assert_relative_eq!(n.mesh_factors[Symbol::KFBeta], 1.25f64.powf(9.0 / 13.0), max_relative = 1e-12);
        assert!(n.notes.iter().any(|t| t.starts_with("b/h below 3")));
        // K_Hα: f_pt (grade 6) of the wheel, d = 74 mm (50..125: 79.06): (0.3 (1 + 0.4 · 8.8914) + 4) √2
        // = 7.590 → 7.5 µm; f_pb = 7.5 cos 20° = 7.047695 (the pinion's 7.0 is smaller); f_fα 6.5 µm;
        // y_α = 0.075 f_pb = 0.528577; F_tH/b = 262.5 · 1.249469 = 327.98:
        // ε_γ/2 (0.9 + 0.4 · 18.127481 (7.047695 − 0.528577)/327.98) = 0.842554 < 1 (Eq. (75)):
        // K_Hα = K_Fα = 1 with its note (ISO 6336-1:2006 8.3.4).
        assert_relative_eq!(m[Symbol::FPbUm], 7.047695, epsilon = 1e-6);
        assert_eq!(m[Symbol::FFAlphaUm], 6.5);
        assert_relative_eq!(m[Symbol::YAlphaUm], 0.528577, epsilon = 1e-6);
        assert_eq!((m[Symbol::KHAlpha], m[Symbol::KFAlpha]), (1.0, 1.0));
        assert!(r.notes.iter().any(|n| n.starts_with("K_Hα, K_Fα below 1 from Eq. (75)")));
        assert!(r.notes.iter().any(|n| n.starts_with("k_v = 1.05 given (computed ")));
    }

    #[test]
    fn resonance_speed_and_the_main_resonance_range_by_hand() {
        // The 18/37 spur pair of steel (ρ = 7830 kg/m³): m* = π/8 (d_m/d_b)² d_m² ρ per gear
        // (ISO 6336-1:2006 6.5.9), d_m = (d_a + d_f)/2 = 35.5 and 73.5 mm, d_b = 33.828932 and
        // 69.537250 mm: m*_1 = 0.00426735, m*_2 = 0.01855820 kg/mm, m_red = m*_1 m*_2/(m*_1 + m*_2)
        // = 0.00346955 kg/mm; n_E1 = 30 000/(π z1) √(c_γα/m_red) = 530.5165 · √(18.127481/0.00346955)
        // = 38 346.97 1/min (Eq. (6)). At 1500 1/min N = 0.0391: subcritical.
        let r = rate_pair(&spur_18_37(&[]));
        assert_relative_eq!(r.mesh_factors[Symbol::MRedKgMm], 0.00346955, epsilon = 1e-8);
        assert_relative_eq!(r.mesh_factors[Symbol::NE1Rpm], 38346.97, epsilon = 0.05);
        assert!(!r.resonance.in_main_range());
        // At n_1 = n_E1 (N = 1, above N_S = 0.85 for F_t K_A/b = 250 >= 100 N/mm, Eq. (12)) the
        // mesh runs in the main resonance range (ISO 6336-1:2006 6.5, Eq. (20)): the caller's
        // check fails; at N = 1.3 it is the intermediate range, a note.
        let mut p = spur_18_37(&[]);
        p.n1_rpm = 38346.97;
        let r = rate_pair(&p);
        assert!(r.resonance.in_main_range());
        assert_relative_eq!(r.resonance.ratio_n, 1.0, epsilon = 1e-5);
        assert_eq!(r.resonance.lower_limit_n_s, 0.85);
        assert!(r.resonance.detail().contains("lies in the main resonance range N_S = 0.850 < N <= 1.15"));
        assert!(r.notes.iter().all(|n| !n.starts_with("resonance ratio")));
        p.n1_rpm = 1.3 * 38346.97;
        let r = rate_pair(&p);
        assert!(!r.resonance.in_main_range());
        assert!(r.notes.iter().any(|n| n.starts_with("resonance ratio N = 1.300 lies in the intermediate range")));
    }
}
