//! Scuffing of cylindrical gears by the flash temperature method (ISO/TS 6336-20:2017, the
//! revision of ISO/TR 13989-1:2000) and the integral temperature method (ISO/TS 6336-21:2017, the
//! revision of ISO/TR 13989-2:2000), for an external pair and, outside both documents' scope,
//! for an internal mesh (the planet–ring mesh of a planetary stage).
//!
//! References and what is verified:
//! - ISO/TR 13989-1:2000 and ISO/TR 13989-2:2000 as printed by the KISSsoft report in
//!   `../shared/references/kisssoft-helical-pair-24-95.toml` (section 5 of the report, with its
//!   intermediate values in the public report file "stage_03" of gfsReboucas/Drivetrain): every
//!   factor of the integral method (K_Bγ, X_αβ, X_BE, X_ε, X_Ca, X_Q, μ_mC, θ_flaint, θ_M, θ_int,
//!   S_int, S_SL) and the flash method's X_M, w_Bt, Γ_A, Γ_E, θ_M and θ_S are reproduced by the
//!   formulas below (tests/validation_kisssoft_scuffing.rs).
//! - The texts of ISO/TS 6336-20/-21:2017 and ISO/TR 13989:2000 are not available here. The
//!   formulas are written from the documents' published structure; where one reproduces the
//!   report's printed value it is marked "matches the report", and where it does not the
//!   difference is stated in docs/validation.md.
//! - **Equation numbers.** The numbers cited, "(ISO/TR 13989-1:2000 Eq. (n))" and "(ISO/TR
//!   13989-2:2000 Eq. (n))", are the TRs' numbering as the one independent implementation of both
//!   TRs found by search cites it (a C# gear calculator, `Iso13989FlashTemperature.cs` and
//!   `Iso13989IntegralTemperature.cs`); they were not checked against the TRs' text. No source
//!   with the equation numbers of ISO/TS 6336-20:2017 or ISO/TS 6336-21:2017 was found, so no
//!   formula here cites a TS equation number: each TS formula is the TR formula named beside it.
//! - Formulas that differ between the editions: none could be established. The flash method's
//!   mean coefficient of friction is ISO/TR 13989-1:2000's, μ_m = 0.060 (w_Bt /
//!   (v_ΣC ρ_redC))^0.2 X_L X_R with X_R = 3.8 (R_a/d_1)^0.25 (Eqs. (25), (28)), in both:
//!   ISO/TS 6336-20:2017's own could not be verified, and the TS edition says so in a note
//!   ([`flash::TS_MU_NOTE`]). `scuffing.edition` names the documents in the output.
//!
//! Units are the documents' own: mm, N, N/mm, m/s, mPa·s, °C.

pub mod flash;
pub mod integral;
pub(crate) mod kept;

use serde::Serialize;

use crate::check::Note;
pub use crate::design::scuffing::{Edition, LubricationMethod, OilBase, Spec};
use crate::design::symbol::Symbol;
use crate::gears::mesh::{CutGear, Mesh};
use crate::rating::Factors;

/// The oil, as both methods need it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Lubricant {
    /// ν at 40 °C, mm²/s.
    pub nu40_mm2_s: f64,
    /// ν at 100 °C, mm²/s.
    pub nu100_mm2_s: f64,
    /// Density at 15 °C, kg/m³.
    pub density_15c_kg_m3: f64,
    /// Oil (sump or injection) temperature θ_oil, °C.
    pub oil_temperature_c: f64,
    /// FZG load stage passed in test A/8.3/90 (ISO 14635-1), 1 ..= 14.
    pub fzg_load_stage: u32,
    /// Lubricant factor X_L of the oil's base (1.0 for a mineral oil).
    pub base_factor_x_l: f64,
}

/// Kinematic viscosity at `theta_c` by Ubbelohde–Walther (ASTM D341:
/// lg lg(ν + 0.7) = A − B lg T) through ν40 and ν100, mm²/s.
pub(crate) fn kinematic_viscosity_mm2_s(nu40: f64, nu100: f64, theta_c: f64) -> f64 {
    let ll = |nu: f64| (nu + 0.7).log10().log10();
    let (t40, t100, t) = ((40.0 + KELVIN).log10(), (100.0 + KELVIN).log10(), (theta_c + KELVIN).log10());
    let b = (ll(nu40) - ll(nu100)) / (t100 - t40);
    let y = ll(nu40) - b * (t - t40);
    10f64.powf(10f64.powf(y)) - 0.7
}

/// °C to K.
const KELVIN: f64 = 273.15;

/// Density at `theta_c` from the density at 15 °C, kg/m³: ρ = ρ15 (1 − 0.00065 (θ − 15)), the
/// usual mineral-oil expansion (DIN 51757's order of magnitude; an assumption, stated in the output).
pub(crate) fn density_kg_m3(rho15: f64, theta_c: f64) -> f64 {
    rho15 * (1.0 - 0.00065 * (theta_c - 15.0))
}

impl Lubricant {
    /// Dynamic viscosity at the oil temperature, mPa·s.
    pub fn eta_oil_mpa_s(&self) -> f64 {
        let nu = kinematic_viscosity_mm2_s(self.nu40_mm2_s, self.nu100_mm2_s, self.oil_temperature_c);
        nu * density_kg_m3(self.density_15c_kg_m3, self.oil_temperature_c) / crate::units::MM2_S_KG_M3_PER_MPA_S
    }
}

/// Pinion torques of FZG test A/8.3/90, load stages 1 to 12 (ISO 14635-1:2000 Table 2), N·m:
/// the test's own values, against which T_1T = 3.726 S² is checked.
pub const FZG_TEST_TORQUES_NM: [f64; 12] =
    [3.3, 13.7, 35.3, 60.8, 94.1, 135.5, 183.4, 239.3, 302.0, 372.6, 450.1, 534.5];

/// Pinion torque of FZG test A/8.3/90 at load stage `s` as the integral method takes it,
/// T_1T = 3.726 S_FZG² (ISO/TR 13989-2:2000 Eq. (97); within 0.4 % of ISO 14635-1's Table 2 from
/// stage 5 up, exact at stage 10); stages 13 and 14 lie beyond the test's table (a note).
pub(crate) fn fzg_pinion_torque_nm(s: u32) -> (f64, Option<Note>) {
    let t = 3.726 * f64::from(s * s);
    let note = (s > 12).then(|| {
        Note::info(format!("scuffing: FZG load stage {s} lies beyond ISO 14635-1's table (stages 1 to 12): T_1T = 3.726 S² = {t:.1} N·m (ISO/TR 13989-2:2000 Eq. (97))"))
    });
    (t, note)
}

/// One mesh to check, in the standard's terms: gear 1 is the pinion (the smaller external
/// gear), gear 2 the wheel (negative teeth for an internal wheel).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScuffingMesh {
    /// `pair`, `sun_planet`, `planet_ring`.
    pub mesh: crate::ids::RatedMesh,
    /// z1, z2 (z2 < 0 internal).
    pub teeth: [f64; 2],
    /// α_t, rad.
    pub alpha_t: f64,
    /// α_wt, rad.
    pub alpha_wt: f64,
    /// β, rad.
    pub beta: f64,
    /// β_b, rad.
    pub beta_b: f64,
    /// |a_w|, mm.
    pub center_distance_mm: f64,
    /// d_b1, |d_b2|, mm.
    pub base_diameters_mm: [f64; 2],
    /// d_a1, |d_a2|, mm.
    pub tip_diameters_mm: [f64; 2],
    /// b, mm.
    pub face_width_mm: f64,
    /// ε_β.
    pub eps_beta: f64,
    /// Pinion reference pitch-line speed v_t = π d_1 n_1 / 60000 (relative to the carrier), m/s.
    pub v_m_s: f64,
    /// F_t at the reference circle per mesh, N.
    pub f_t_n: f64,
    /// K_A, K_γ, K_v, K_Hβ (= K_Bβ), K_Hα (= K_Bα).
    pub k: [f64; 5],
    /// c_γα, N/(mm µm).
    pub c_gamma_alpha: f64,
    /// Tip relief C_a, µm.
    pub tip_relief_um: f64,
    /// Reduced modulus E_r = 2 / ((1 − ν1²)/E1 + (1 − ν2²)/E2), N/mm².
    pub e_r_mpa: f64,
    /// Thermal contact coefficient B_M of pinion and wheel, N/(mm s^0.5 K).
    pub b_m: [f64; 2],
    /// Mean flank R_a, µm.
    pub ra_um: f64,
    /// Mean flank R_z, µm.
    pub rz_um: f64,
    /// Whether the pinion drives (sets the approach and recess paths for X_Q).
    pub pinion_drives: bool,
    /// Number of gears the pinion meshes with at once (planets on a sun), for X_mp.
    pub pinion_meshes: u32,
}

/// How the scuffing check is set up beyond the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Settings {
    /// Edition.
    pub edition: Edition,
    /// The oil.
    pub lubricant: Lubricant,
    /// Lubrication factor X_S (1.0 dip or injection lubrication, 1.2 spray of the mesh).
    pub x_s: f64,
    /// Welding factor X_W of the flash method (1.0 for through-hardened and case-hardened steel).
    pub x_w: f64,
    /// Relative welding factor X_WrelT of the integral method.
    pub x_w_rel: f64,
    /// S_Bmin of the flash method.
    pub min_safety_flash: f64,
    /// S_intSmin of the integral method.
    pub min_safety_integral: f64,
}

/// The shared geometry of both methods (ISO/TR 13989-1/-2:2000 clause "geometry"; the same in
/// ISO/TS 6336-20/-21:2017).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Common {
    /// u = z2/z1 (negative for an internal mesh).
    pub u: f64,
    /// Transverse radius of curvature of the pinion at the pitch point ρ_C1, mm.
    pub rho_c1_mm: f64,
    /// Normal relative radius of curvature at the pitch point ρ_redC (ρ_C in ISO/TR 13989), mm.
    pub rho_red_c_mm: f64,
    /// Addendum contact ratios ε_1 (pinion tip, point E) and ε_2 (wheel tip, point A).
    pub eps: [f64; 2],
    /// ε_α = ε_1 + ε_2.
    pub eps_alpha: f64,
    /// Γ at A (wheel tip) and at E (pinion tip).
    pub gamma_a_e: [f64; 2],
    /// Transverse unit load w_Bt = K_A K_γ K_v K_Bβ K_Bα F_t / b, N/mm.
    pub w_bt_n_mm: f64,
    /// Helical load factor K_Bγ.
    pub k_b_gamma: f64,
    /// Thermo-elastic factor X_M, K N^−3/4 s^1/2 m^−1/2 mm.
    pub x_m: f64,
    /// Angle factor X_αβ.
    pub x_alpha_beta: f64,
    /// Sum of tangential speeds at the pitch point v_ΣC = 2 v tan α_wt cos α_t, m/s.
    pub v_sum_c_m_s: f64,
    /// Roughness factor X_R = 2.2 (R_a / ρ_redC)^0.25.
    pub x_r: f64,
    /// η_oil at θ_oil, mPa·s.
    pub eta_oil_mpa_s: f64,
    /// Whether the mesh is internal (outside both documents' scope).
    pub internal: bool,
}

/// √1000: the documents' X_M takes the speed in m/s inside a formula in mm.
const SQRT_MM_PER_M: f64 = 31.622_776_601_683_793;

/// The geometry and load shared by both methods.
pub fn common(m: &ScuffingMesh, s: &Settings) -> Common {
    common_at(m, &MeshConstants::of(m, s))
}

/// [`Common`] at the load case of `m` from its mesh's constants `k` ([`MeshConstants::of`]
/// for `m`'s mesh and the settings): the unit load and the sum of speeds.
pub(crate) fn common_at(m: &ScuffingMesh, k: &MeshConstants) -> Common {
    let [k_a, k_gamma, k_v, k_hb, k_ha] = m.k;
    // w_Bt = K_A K_γ K_v K_Bβ K_Bα F_t / b (ISO/TR 13989-1:2000 Eq. (11), -2 Eq. (4)).
    let w_bt = k_a * k_gamma * k_v * k_hb * k_ha * m.f_t_n / m.face_width_mm;
    // v_ΣC = 2 v tan α_wt cos α_t (ISO/TR 13989-2:2000 Eq. (2)): the sum ω_1 ρ_C1 + ω_2 ρ_C2 of
    // the flanks' tangential speeds at the pitch point, 2 v_w sin α_wt with v_w = v cos α_t / cos α_wt
    // the speed at the working pitch circle (v is at the reference circle).
    let v_sum = 2.0 * m.v_m_s * k.tan_alpha_wt * k.cos_alpha_t;
    Common { w_bt_n_mm: w_bt, v_sum_c_m_s: v_sum, ..k.common }
}

/// What both methods take from a mesh's geometry, its materials and flanks and the oil alone:
/// the same at every load case of the mesh (a stage's load cases rate its two meshes again and
/// again), computed once per mesh instead of at each case, by the same operations in the same
/// order, so the same bits. Found again by the exact bits of everything it is computed from
/// ([`MeshConstants::key`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct MeshConstants {
    key: [u64; 19],
    /// [`Common`] but for its load-case fields (w_Bt and v_ΣC, [`common_at`]).
    pub common: Common,
    /// tan α_wt and cos α_t of v_ΣC.
    tan_alpha_wt: f64,
    cos_alpha_t: f64,
    /// a^0.25 of both methods' flash temperatures.
    pub center_distance_quarter: f64,
    /// η_oil^−0.05 of X_L (flash) and μ_mC (integral).
    pub eta_oil_pow: f64,
    /// The flash method's X_R ([`flash::roughness_factor_tr`]).
    pub flash_x_r: f64,
    /// sin β_b of the flash method's buttressing ramp.
    pub sin_beta_b: f64,
    /// The integral method's X_BE at E.
    pub x_be: f64,
    /// (100/ν40)^0.02 of the integral method's θ_flaintT.
    pub viscosity_term: f64,
}

/// How many meshes' [`MeshConstants`] a thread keeps (a stage has two meshes, a pair one).
const CONSTANTS_KEPT: usize = 4;

thread_local! {
    /// The [`MeshConstants`] of the last few meshes rated on this thread, newest last.
    static CONSTANTS: std::cell::RefCell<Vec<MeshConstants>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl MeshConstants {
    /// The bits of everything [`MeshConstants::of`] reads: the mesh's fields but its load case's
    /// (every field named, so that a field added to the mesh fails to compile here until it is
    /// in the key or said to be the load case's), and the oil's viscosities, density and
    /// temperature (its FZG stage and X_L of its base are read at each case).
    fn key(m: &ScuffingMesh, s: &Settings) -> [u64; 19] {
        let ScuffingMesh {
            mesh: _,
            teeth,
            alpha_t,
            alpha_wt,
            beta: _,
            beta_b,
            center_distance_mm,
            base_diameters_mm,
            tip_diameters_mm,
            face_width_mm: _,
            eps_beta,
            v_m_s: _,
            f_t_n: _,
            k: _,
            c_gamma_alpha: _,
            tip_relief_um: _,
            e_r_mpa,
            b_m,
            ra_um,
            rz_um: _,
            pinion_drives: _,
            pinion_meshes: _,
        } = *m;
        let Lubricant {
            nu40_mm2_s,
            nu100_mm2_s,
            density_15c_kg_m3,
            oil_temperature_c,
            fzg_load_stage: _,
            base_factor_x_l: _,
        } = s.lubricant;
        let b = f64::to_bits;
        [
            b(teeth[0]),
            b(teeth[1]),
            b(alpha_t),
            b(alpha_wt),
            b(beta_b),
            b(center_distance_mm),
            b(base_diameters_mm[0]),
            b(base_diameters_mm[1]),
            b(tip_diameters_mm[0]),
            b(tip_diameters_mm[1]),
            b(eps_beta),
            b(e_r_mpa),
            b(b_m[0]),
            b(b_m[1]),
            b(ra_um),
            b(nu40_mm2_s),
            b(nu100_mm2_s),
            b(density_15c_kg_m3),
            b(oil_temperature_c),
        ]
    }

    /// The constants of `m`'s mesh with the oil of `s`, computed now.
    pub(crate) fn of(m: &ScuffingMesh, s: &Settings) -> MeshConstants {
        let internal = m.teeth[1] < 0.0;
        let u = m.teeth[1] / m.teeth[0];
        let ua = u.abs();
        let t1t2 = m.center_distance_mm * m.alpha_wt.sin(); // length T1T2 of the line of action
        // ρ_C1 from T1T2 = ρ_C1 (|u| ± 1): external + , internal −.
        let rho_c1 = if internal { t1t2 / (ua - 1.0) } else { t1t2 / (ua + 1.0) };
        let rho_c2 = ua * rho_c1;
        let rho_rel_t =
            if internal { rho_c1 * rho_c2 / (rho_c2 - rho_c1) } else { rho_c1 * rho_c2 / (rho_c1 + rho_c2) };
        let rho_red_c = rho_rel_t / m.beta_b.cos();
        let ra = |k: usize| {
            let (da, db) = (m.tip_diameters_mm[k], m.base_diameters_mm[k]);
            0.5 * (da * da - db * db).max(0.0).sqrt()
        };
        let p_bt = std::f64::consts::PI * m.base_diameters_mm[0] / m.teeth[0];
        let (rho_e1, rho_a2) = (ra(0), ra(1));
        let e1 = (rho_e1 - rho_c1) / p_bt;
        // The wheel's tip at A: external ρ_A2 = ρ_a2 measured from T2; internal from T2 outward.
        let e2 = if internal { (rho_c2 - rho_a2) / p_bt } else { (rho_a2 - rho_c2) / p_bt };
        // Γ_E, Γ_A (ISO/TR 13989-1:2000 Eqs. (33), (30)).
        let gamma_e = rho_e1 / rho_c1 - 1.0;
        let gamma_a = if internal { rho_a2 / rho_c1 - ua } else { ua - rho_a2 / rho_c1 };
        let eps_gamma = e1 + e2 + m.eps_beta;
        // K_Bγ (ISO/TR 13989-2:2000 Eq. (5), helical load factor): 1 up to ε_γ = 2, 1.3 from 3.5.
        let k_b_gamma = if eps_gamma <= 2.0 {
            1.0
        } else if eps_gamma < 3.5 {
            1.0 + 0.2 * ((eps_gamma - 2.0) * (5.0 - eps_gamma)).sqrt()
        } else {
            1.3
        };
        // X_M = √1000 E_r^0.25 / B_M with v in m/s (ISO/TR 13989-1:2000 Eq. (A.13), -2 Eq. (11);
        // matches the report: 50.058 for E_r = 226 374 N/mm², B_M = 13.78); unequal materials take the
        // mean B_M (an approximation, noted by the caller).
        let b_m = 0.5 * (m.b_m[0] + m.b_m[1]);
        let x_m = SQRT_MM_PER_M * m.e_r_mpa.powf(0.25) / b_m;
        // X_αβ = 1.22 sin^0.25 α_wt cos^0.25 β_b / (cos^0.25 α_t cos^0.5 α_wt): ISO/TR 13989-2:2000
        // Eq. (13), 1.22 sin^0.25 α_wt cos^0.25 α_n cos^0.25 β / (cos^0.5 α_wt cos^0.5 α_t), written
        // with cos α_n cos β = cos α_t cos β_b. It reproduces the report's 1.016 (1.01608) and gives
        // 0.978 for a 20° spur pair. TR 13989-1's abbreviated Eq. (A.8) drops the α_t term (0.997
        // here); the report uses the full form in both methods, and so do we.
        let x_ab = 1.22 * m.alpha_wt.sin().powf(0.25) * m.beta_b.cos().powf(0.25)
            / (m.alpha_t.cos().powf(0.25) * m.alpha_wt.cos().sqrt());
        // X_R = 2.2 (R_a / ρ_redC)^0.25 (ISO/TR 13989-2:2000 Eq. (7)).
        let x_r = 2.2 * (m.ra_um / rho_red_c).powf(0.25);
        let eta_oil = s.lubricant.eta_oil_mpa_s();
        let common = Common {
            u,
            rho_c1_mm: rho_c1,
            rho_red_c_mm: rho_red_c,
            eps: [e1, e2],
            eps_alpha: e1 + e2,
            gamma_a_e: [gamma_a, gamma_e],
            // The load case's, set by `common_at`.
            w_bt_n_mm: 0.0,
            k_b_gamma,
            x_m,
            x_alpha_beta: x_ab,
            v_sum_c_m_s: 0.0,
            x_r,
            eta_oil_mpa_s: eta_oil,
            internal,
        };
        MeshConstants {
            key: MeshConstants::key(m, s),
            x_be: geometry_shape(&common, gamma_e),
            common,
            tan_alpha_wt: m.alpha_wt.tan(),
            cos_alpha_t: m.alpha_t.cos(),
            center_distance_quarter: m.center_distance_mm.powf(0.25),
            eta_oil_pow: eta_oil.powf(-0.05),
            flash_x_r: flash::roughness_factor_tr(m),
            sin_beta_b: m.beta_b.sin(),
            viscosity_term: (100.0 / s.lubricant.nu40_mm2_s).powf(0.02),
        }
    }

    /// [`MeshConstants::of`], the one kept on this thread when its key is `m`'s and `s`'s, else
    /// computed (and kept, the oldest dropped beyond [`CONSTANTS_KEPT`]).
    pub(crate) fn kept(m: &ScuffingMesh, s: &Settings) -> MeshConstants {
        let key = Self::key(m, s);
        CONSTANTS.with_borrow_mut(|kept| {
            if let Some(k) = kept.iter().find(|k| k.key == key) {
                return *k;
            }
            let k = Self::of(m, s);
            if kept.len() >= CONSTANTS_KEPT {
                kept.remove(0);
            }
            kept.push(k);
            k
        })
    }
}

/// The geometry factor at Γ without X_αβ (ISO/TR 13989-1:2000 Eq. (A.6); at E the integral
/// method's X_BE, ISO/TR 13989-2:2000 Eq. (22)):
/// 0.51 √|u + 1| |√(1 + Γ) − √((|u| ∓ Γ)/|u|)| / ((1 + Γ)^0.25 (|u| ∓ Γ)^0.25), the upper sign
/// external (ISO/TR 13989-2:2000 X_BE with ρ_E1 = ρ_C1 (1 + Γ), ρ_E2 = ρ_C1 (u − Γ)); an internal
/// mesh takes the lower sign and |u| − 1, the same heat-balance written with the concave ring flank.
pub(crate) fn geometry_shape(c: &Common, gamma: f64) -> f64 {
    Shape::of(c).at(gamma)
}

/// [`geometry_shape`] with what it takes from the mesh computed once, for the many points of the
/// flash method's path: the same operations in the same order, so the same bits.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Shape {
    ua: f64,
    internal: bool,
    /// √|u ± 1|.
    front: f64,
}

impl Shape {
    /// The mesh's constants.
    pub(crate) fn of(c: &Common) -> Self {
        let ua = c.u.abs();
        let front = if c.internal { (ua - 1.0).sqrt() } else { (ua + 1.0).sqrt() };
        Shape { ua, internal: c.internal, front }
    }

    /// The shape at Γ.
    pub(crate) fn at(&self, gamma: f64) -> f64 {
        let ua = self.ua;
        let r2 = if self.internal { ua + gamma } else { ua - gamma };
        let r1 = 1.0 + gamma;
        if r1 <= 0.0 || r2 <= 0.0 {
            return 0.0;
        }
        0.51 * self.front * (r1.sqrt() - (r2 / ua).sqrt()).abs() / (r1.powf(0.25) * r2.powf(0.25))
    }
}

/// Both methods' results for one mesh.
#[derive(Debug, Clone, Serialize)]
pub struct ScuffingResult {
    /// The mesh.
    pub mesh: crate::ids::RatedMesh,
    /// Which documents.
    pub edition: Edition,
    /// Shared geometry and factors.
    pub common: Common,
    /// Flash temperature method.
    pub flash: flash::Flash,
    /// Integral temperature method.
    pub integral: integral::Integral,
    /// Limits applied, methods outside their scope, each with its severity.
    pub notes: Vec<Note>,
    /// The finiteness audit's verdict when a sweep reuses the result (`rating::reuse`).
    #[serde(skip)]
    pub audit: crate::finite::Verdict,
}

/// Rates `m` by both methods.
pub fn rate(m: &ScuffingMesh, s: &Settings) -> ScuffingResult {
    rate_with(m, s, &MeshConstants::kept(m, s))
}

/// [`rate`] with the constants `k` of `m`'s mesh ([`MeshConstants::of`] for `m` and `s`).
pub(crate) fn rate_with(m: &ScuffingMesh, s: &Settings, k: &MeshConstants) -> ScuffingResult {
    let c = common_at(m, k);
    let mut notes = Vec::new();
    if c.internal {
        // A method outside its documents' scope: a warning.
        notes.push(Note::warning(crate::detail!(
            "scuffing ({}): an internal mesh lies outside the scope of {} as far as we can establish it (external spur and helical gears); the values use the same heat balance with the ring's concave flank and are an estimate, not a rating to the documents",
            m.mesh,
            s.edition.documents()
        )));
    }
    if (m.b_m[0] - m.b_m[1]).abs() > 1e-9 {
        notes.push(Note::info(crate::detail!(
            "scuffing ({}): B_M differs between the gears ({:.2}, {:.2}); X_M takes their mean",
            m.mesh,
            m.b_m[0],
            m.b_m[1]
        )));
    }
    let fl = flash::rate_with(m, s, &c, k, &mut notes);
    let int = integral::rate_with(m, s, &c, k, &mut notes);
    ScuffingResult {
        mesh: m.mesh,
        edition: s.edition,
        common: c,
        flash: fl,
        integral: int,
        notes,
        audit: Default::default(),
    }
}

/// ASTM D341 slope B of a typical mineral gear oil (ISO VG 46 to 460 with a viscosity index near
/// 95 lie within 3.4 .. 3.7), for ν100 when the design does not give it.
const DEFAULT_WALTHER_SLOPE: f64 = 3.55;

impl Spec {
    /// The settings, with a note for each default taken (an assumed oil property is a warning);
    /// `nu40` from the rating's lubricant.
    pub(crate) fn settings(&self, nu40_mm2_s: f64) -> (Settings, Vec<Note>) {
        let mut notes = Vec::new();
        let stage = self.fzg_load_stage.unwrap_or_else(|| {
            notes.push(Note::warning("scuffing: FZG load stage 12 assumed (an industrial gear oil of class CLP); give scuffing.fzg_load_stage from the oil's ISO 14635-1 test"));
            12
        });
        let theta = self.oil_temperature_c.unwrap_or_else(|| {
            notes.push(Note::warning("scuffing: oil temperature 80 °C assumed; give scuffing.oil_temperature_c"));
            80.0
        });
        let nu100 = self.nu100_mm2_s.unwrap_or_else(|| {
            let ll = |nu: f64| (nu + 0.7).log10().log10();
            let dt = (100.0 + KELVIN).log10() - (40.0 + KELVIN).log10();
            let v = 10f64.powf(10f64.powf(ll(nu40_mm2_s) - DEFAULT_WALTHER_SLOPE * dt)) - 0.7;
            notes.push(Note::info(crate::detail!(
                "scuffing: ν100 = {v:.2} mm²/s from ν40 = {nu40_mm2_s} mm²/s with a typical mineral-oil Walther slope {DEFAULT_WALTHER_SLOPE}; give scuffing.oil_viscosity_100c_mm2_s"
            )));
            v
        });
        let rho = self.density_15c_kg_m3.unwrap_or_else(|| {
            notes.push(Note::warning(
                "scuffing: oil density 890 kg/m³ at 15 °C assumed; give scuffing.oil_density_15c_kg_m3",
            ));
            890.0
        });
        let x_l = self.oil_base.x_l();
        let x_s = self.lubrication.x_s();
        (
            Settings {
                edition: self.edition,
                lubricant: Lubricant {
                    nu40_mm2_s,
                    nu100_mm2_s: nu100,
                    density_15c_kg_m3: rho,
                    oil_temperature_c: theta,
                    fzg_load_stage: stage,
                    base_factor_x_l: x_l,
                },
                x_s,
                x_w: self.welding_factor,
                x_w_rel: self.relative_welding_factor,
                min_safety_flash: self.min_safety_flash,
                min_safety_integral: self.min_safety_integral,
            },
            notes,
        )
    }
}

/// What a mesh's scuffing check takes from its materials and flanks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flanks {
    /// (E, ν) of gear 1 and gear 2 as given to `mesh_input`, N/mm².
    pub elastic: [(f64, f64); 2],
    /// B_M of gear 1 and gear 2, N/(mm s^0.5 K).
    pub b_m: [f64; 2],
    /// Mean flank R_a, µm.
    pub ra_um: f64,
    /// Mean flank R_z, µm.
    pub rz_um: f64,
}

/// The scuffing input of the mesh of `g1` (external) and `g2` (external, or internal with
/// negative teeth), from the rating's mesh factors `f` (K_A, K_γ, K_v, K_Hβ, K_Hα, F_t, v,
/// c_γα, C_a as [`crate::rating`] records them). The pinion is the external gear with fewer
/// teeth, as in the rating; `g1_drives` says whether `g1` drives. None when a factor is missing
/// (a rating that stopped early).
pub(crate) fn mesh_input(
    name: crate::ids::RatedMesh,
    g: [&CutGear; 2],
    mesh: &Mesh,
    f: &Factors,
    flanks: &Flanks,
    g1_drives: bool,
    g1_meshes: u32,
) -> Option<ScuffingMesh> {
    let get = |k: Symbol| f.value(k).filter(|v| v.is_finite());
    let k = [get(Symbol::KA)?, get(Symbol::KGamma)?, get(Symbol::KV)?, get(Symbol::KHBeta)?, get(Symbol::KHAlpha)?];
    let swap = g[1].involute.spec.teeth > 0 && g[1].involute.spec.teeth < g[0].involute.spec.teeth;
    let (p, w) = if swap { (g[1], g[0]) } else { (g[0], g[1]) };
    let (e_p, e_w) = if swap { (flanks.elastic[1], flanks.elastic[0]) } else { (flanks.elastic[0], flanks.elastic[1]) };
    let b_m = if swap { [flanks.b_m[1], flanks.b_m[0]] } else { flanks.b_m };
    let e_r = 2.0 / ((1.0 - e_p.1 * e_p.1) / e_p.0 + (1.0 - e_w.1 * e_w.1) / e_w.0);
    let i1 = &p.involute;
    Some(ScuffingMesh {
        mesh: name,
        teeth: [f64::from(i1.spec.teeth), f64::from(w.involute.spec.teeth)],
        alpha_t: i1.alpha_t(),
        alpha_wt: mesh.working_pressure_angle_deg / crate::units::DEG_PER_RAD,
        beta: i1.beta(),
        beta_b: i1.base_helix_angle_deg / crate::units::DEG_PER_RAD,
        center_distance_mm: mesh.working_center_distance_mm,
        base_diameters_mm: [i1.base_diameter_mm.abs(), w.involute.base_diameter_mm.abs()],
        tip_diameters_mm: [p.tip_diameter_mm.abs(), w.tip_diameter_mm.abs()],
        face_width_mm: mesh.face_width_mm,
        eps_beta: mesh.contact_ratio_beta,
        // The pitch-line speed at the reference circles is the same for both gears.
        v_m_s: get(Symbol::VMS)?,
        f_t_n: get(Symbol::FTN)?,
        k,
        c_gamma_alpha: get(Symbol::CGammaAlpha)?,
        tip_relief_um: get(Symbol::TipReliefUm)?,
        e_r_mpa: e_r,
        b_m,
        ra_um: flanks.ra_um,
        rz_um: flanks.rz_um,
        pinion_drives: if swap { !g1_drives } else { g1_drives },
        pinion_meshes: if swap { 1 } else { g1_meshes },
    })
}

/// One mesh at one load case of a stage.
#[derive(Debug, Clone, Serialize)]
pub struct CaseScuffing {
    /// The load case.
    pub load_case: String,
    /// The side the case loads; None (serialised `-`) where the load point has none.
    #[serde(serialize_with = "crate::ids::side_or_dash")]
    pub side: Option<crate::ids::Side>,
    /// The result.
    #[serde(serialize_with = "crate::finite::audited")]
    pub result: ScuffingResult,
}

impl CaseScuffing {
    /// The load case with its side, `case (outer)`, or the case alone where it has no side.
    pub fn label(&self) -> String {
        match self.side {
            Some(side) => format!("{} ({side})", self.load_case),
            None => self.load_case.clone(),
        }
    }
}

/// A stage's (or pair's) scuffing over its load cases, with the lowest safeties per mesh.
#[derive(Debug, Clone, Serialize)]
pub struct ScuffingSummary {
    /// Which documents.
    pub edition: Edition,
    /// Every mesh at every load case.
    pub cases: Vec<CaseScuffing>,
    /// Per mesh: (mesh, lowest S_B and its case, lowest S_int and its case).
    pub governing: Vec<GoverningScuffing>,
    /// Notes, once each, with their severity.
    pub notes: Vec<Note>,
}

/// The lowest scuffing safeties of one mesh.
#[derive(Debug, Clone, Serialize)]
pub struct GoverningScuffing {
    /// The mesh.
    pub mesh: crate::ids::RatedMesh,
    /// Lowest S_B.
    pub s_b: f64,
    /// Its load case (and side).
    pub s_b_case: String,
    /// θ_Bmax there, °C.
    pub theta_b_max_c: f64,
    /// θ_S, °C.
    pub theta_s_c: f64,
    /// S_Bmin.
    pub s_b_min: f64,
    /// Lowest S_int.
    pub s_int: f64,
    /// Its load case.
    pub s_int_case: String,
    /// θ_int there, °C.
    pub theta_int_c: f64,
    /// θ_intS, °C.
    pub theta_int_s_c: f64,
    /// S_intSmin.
    pub s_int_min: f64,
}

/// Collects `cases` into the summary: the lowest safeties per mesh, notes once each.
pub(crate) fn summarise(edition: Edition, cases: Vec<CaseScuffing>) -> ScuffingSummary {
    let mut governing: Vec<GoverningScuffing> = Vec::new();
    // Per governing entry, the cases of its lowest S_B and S_int: labelled once, at the end.
    let mut governing_cases: Vec<[Option<usize>; 2]> = Vec::new();
    let mut notes: Vec<Note> = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        let r = &c.result;
        for n in &r.notes {
            if !notes.contains(n) {
                notes.push(n.clone());
            }
        }
        let at = match governing.iter().position(|g| g.mesh == r.mesh) {
            Some(i) => i,
            None => {
                governing.push(GoverningScuffing {
                    mesh: r.mesh,
                    s_b: f64::INFINITY,
                    s_b_case: String::new(),
                    theta_b_max_c: 0.0,
                    theta_s_c: r.flash.theta_s_c,
                    s_b_min: r.flash.s_b_min,
                    s_int: f64::INFINITY,
                    s_int_case: String::new(),
                    theta_int_c: 0.0,
                    theta_int_s_c: r.integral.theta_int_s_c,
                    s_int_min: r.integral.s_int_min,
                });
                governing_cases.push([None; 2]);
                governing.len() - 1
            }
        };
        let g = &mut governing[at];
        if r.flash.s_b < g.s_b {
            (g.s_b, g.theta_b_max_c) = (r.flash.s_b, r.flash.theta_b_max_c);
            governing_cases[at][0] = Some(k);
        }
        if r.integral.s_int < g.s_int {
            (g.s_int, g.theta_int_c) = (r.integral.s_int, r.integral.theta_int_c);
            governing_cases[at][1] = Some(k);
        }
    }
    // A quiet run reads no label (the checks' details are not written, `crate::detail!`), and
    // a quiet summary is kept and taken only by quiet runs (`rating::reuse::stage_scuffing`).
    let labelled = if crate::quiet() { Vec::new() } else { governing_cases };
    for (g, [b, i]) in governing.iter_mut().zip(labelled) {
        if let Some(b) = b {
            g.s_b_case = cases[b].label();
        }
        if let Some(i) = i {
            g.s_int_case = cases[i].label();
        }
    }
    ScuffingSummary { edition, cases, governing, notes }
}

/// The checks of a summary: S_B >= S_Bmin and S_int >= S_intSmin per mesh, as (name, pass, detail).
pub fn checks(s: &ScuffingSummary) -> Vec<(String, bool, String)> {
    let mut out = Vec::new();
    for g in &s.governing {
        out.push((
            crate::detail!("scuffing, flash temperature: {}", g.mesh.label()),
            g.s_b >= g.s_b_min,
            crate::detail!(
                "{} ({}; θ_Bmax = {:.1} °C, θ_S = {:.1} °C)",
                crate::check::safety_text("S_B", g.s_b, g.s_b_min, 3),
                g.s_b_case,
                g.theta_b_max_c,
                g.theta_s_c
            ),
        ));
        out.push((
            crate::detail!("scuffing, integral temperature: {}", g.mesh.label()),
            g.s_int >= g.s_int_min,
            crate::detail!(
                "{} ({}; θ_int = {:.1} °C, θ_intS = {:.1} °C)",
                crate::check::safety_text("S_int", g.s_int, g.s_int_min, 3),
                g.s_int_case,
                g.theta_int_c,
                g.theta_int_s_c
            ),
        ));
    }
    out
}

/// One mesh at one load point of a stage, as the scuffing check reads it from the stage's
/// rating rows: the load case, its side and the mesh's input ([`mesh_input`]; None when a
/// factor it needs is not finite, and the point is not checked).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StageInput<'a> {
    /// The mesh.
    pub mesh: crate::ids::MeshId,
    /// The load case.
    pub load_case: &'a str,
    /// Its side.
    pub side: Option<crate::ids::Side>,
    /// The mesh's input there.
    pub input: Option<ScuffingMesh>,
}

/// Each mesh's input at each load point of a stage's rating `rows` (the first row of each mesh,
/// load case and side: both gears of a mesh carry its factors), in the rows' order: all that
/// [`stage_cases`] reads of the gear set, the rows and the flanks. The sun is taken to drive
/// the planets and the planets the ring in the carrier's frame (only X_Q depends on it, and
/// only when the approach path is more than 1.5 times the recess path).
pub(crate) fn stage_inputs<'a>(
    g: &crate::gears::stage::GearSet,
    rows: &'a [crate::rating::planetary::RatingRow],
    flanks: [Flanks; 2],
) -> Vec<StageInput<'a>> {
    let mut out: Vec<StageInput<'a>> = Vec::with_capacity(rows.len() / 2);
    for r in rows {
        // The newest first: a mesh's second gear row follows its first.
        if out.iter().rev().any(|i| i.mesh == r.mesh && i.side == r.side && i.load_case == r.load_case.as_str()) {
            continue;
        }
        let input = if r.mesh == crate::ids::MeshId::SunPlanet {
            mesh_input(
                crate::ids::MeshId::SunPlanet.into(),
                [&g.sun.cut, &g.planet.cut],
                &g.sun_planet,
                &r.factors,
                &flanks[0],
                true,
                g.planets,
            )
        } else {
            mesh_input(
                crate::ids::MeshId::PlanetRing.into(),
                [&g.planet.cut, &g.ring.cut],
                &g.planet_ring,
                &r.factors,
                &flanks[1],
                true,
                1,
            )
        };
        out.push(StageInput { mesh: r.mesh, load_case: r.load_case.as_str(), side: r.side, input });
    }
    out
}

/// Both methods at each of a stage's load points ([`stage_inputs`]), with a note for each
/// point whose mesh does not roll.
pub(crate) fn stage_cases(inputs: &[StageInput], settings: &Settings) -> (Vec<CaseScuffing>, Vec<Note>) {
    let mut out = Vec::with_capacity(inputs.len());
    let mut notes = Vec::new();
    for i in inputs {
        match i.input {
            // No rolling, no flash temperature: the methods divide by the sum velocity.
            Some(m) if m.v_m_s < MIN_SPEED_M_S => notes.push(Note::info(crate::detail!(
                "scuffing ({}): not computed at {} ({}): the mesh does not roll relative to the carrier (v = {:.3} m/s)",
                m.mesh, i.load_case, crate::ids::side_text(i.side), m.v_m_s
            ))),
            Some(m) => out.push(CaseScuffing { load_case: i.load_case.to_string(), side: i.side, result: kept::rate(&m, settings) }),
            None => {}
        }
    }
    (out, notes)
}

/// Below this pitch-line speed a mesh is not checked for scuffing (it barely rolls), m/s.
pub const MIN_SPEED_M_S: f64 = 0.01;

/// The flanks of a mesh of two materials (E, ν) with the settings' B_M and roughness.
pub(crate) fn flanks_of(e: [(f64, f64); 2], spec: &Spec, ra_um: f64, rz_um: f64) -> Flanks {
    Flanks { elastic: e, b_m: [spec.thermal_contact_coefficient; 2], ra_um, rz_um }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::Severity;
    use approx::assert_relative_eq;

    #[test]
    fn ubbelohde_walther_through_both_points() {
        // The line passes through its two given points exactly.
        assert_relative_eq!(kinematic_viscosity_mm2_s(220.0, 19.0, 40.0), 220.0, max_relative = 1e-12);
        assert_relative_eq!(kinematic_viscosity_mm2_s(220.0, 19.0, 100.0), 19.0, max_relative = 1e-12);
        // By hand at 80 °C: lg lg 220.7 = 0.369920, lg lg 19.7 = 0.112094, B = 0.257826 / 0.076115
        // = 3.387322; y = 0.369920 − 3.387322 · 0.052190 = 0.193134; ν = 10^10^y − 0.7 = 35.65.
        assert_relative_eq!(kinematic_viscosity_mm2_s(220.0, 19.0, 80.0), 35.65, max_relative = 2e-3);
    }

    #[test]
    fn defaults_carry_their_severity_from_where_they_are_made() {
        // Every oil property left out is a default taken: the FZG stage, the oil temperature and
        // the density are assumed (warnings, whatever their wording); ν100 is derived from ν40
        // with a stated slope (information). The TS edition's μ_m is not verified (a warning).
        let (_, notes) = crate::design::scuffing::Spec::default().settings(220.0);
        let got: Vec<(Severity, &str)> = notes.iter().map(|n| (n.severity, &n.text[..18])).collect();
        assert_eq!(
            got,
            [
                (Severity::Warning, "scuffing: FZG load"),
                (Severity::Warning, "scuffing: oil temp"),
                (Severity::Info, "scuffing: ν100 = "),
                (Severity::Warning, "scuffing: oil dens"),
            ]
        );
        assert_eq!(fzg_pinion_torque_nm(14).1.map(|n| n.severity), Some(Severity::Info));
    }

    #[test]
    fn fzg_torques() {
        // Eq. (97) against the test's Table 2: 3.726 · 144 = 536.544 (534.5, +0.38 %), exact at 10.
        assert_relative_eq!(fzg_pinion_torque_nm(12).0, 536.544, max_relative = 1e-12);
        assert_relative_eq!(fzg_pinion_torque_nm(10).0, FZG_TEST_TORQUES_NM[9], max_relative = 1e-12);
        for s in 5..=12u32 {
            let t = fzg_pinion_torque_nm(s).0;
            assert!((t / FZG_TEST_TORQUES_NM[s as usize - 1] - 1.0).abs() < 0.0105, "stage {s}: {t}");
        }
        assert!(fzg_pinion_torque_nm(12).1.is_none());
        let (t, note) = fzg_pinion_torque_nm(14);
        assert_relative_eq!(t, 3.726 * 196.0, max_relative = 1e-12);
        assert!(note.is_some());
    }
}
