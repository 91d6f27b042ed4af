//! Surface durability (pitting), ISO 6336-2:2006 method B: zone factor Z_H (6.1), single pair
//! contact factors Z_B, Z_D (6.2), elasticity Z_E (7), contact ratio Z_ε (8), helix angle Z_β
//! (9), lubricant film factors Z_L, Z_v, Z_R (11), work hardening Z_W (12), size Z_X (13).

use crate::rating::materials::IsoClass;

/// Z_H = √(2 cos β_b cos α_wt / (cos² α_t sin α_wt)) (Eq. (9)).
pub fn z_h(beta_b: f64, alpha_t: f64, alpha_wt: f64) -> f64 {
    z_h_with(beta_b.cos(), alpha_t.cos(), alpha_wt.sin_cos())
}

/// [`z_h`] from cos β_b, cos α_t and (sin α_wt, cos α_wt) already found (the same bits): a
/// prepared mesh has them from its geometry.
pub(crate) fn z_h_with(cos_beta_b: f64, cos_alpha_t: f64, (sin_wt, cos_wt): (f64, f64)) -> f64 {
    (2.0 * cos_beta_b * cos_wt / (cos_alpha_t.powi(2) * sin_wt)).sqrt() // Eq. (9)
}

/// Z_E = √(1 / (π ((1 − ν1²)/E1 + (1 − ν2²)/E2))) (Eq. (23)).
pub fn z_e(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    (1.0 / (std::f64::consts::PI * ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2))).sqrt() // Eq. (23)
}

/// Z_ε (Eqs. (24)–(26)): spur √((4 − ε_α)/3); helical ε_β < 1:
/// √((4 − ε_α)/3 (1 − ε_β) + ε_β/ε_α); ε_β >= 1: √(1/ε_α).
pub fn z_eps(eps_alpha: f64, eps_beta: f64) -> f64 {
    if eps_beta >= 1.0 {
        (1.0 / eps_alpha).sqrt() // Eq. (26)
    } else {
        ((4.0 - eps_alpha) / 3.0 * (1.0 - eps_beta) + eps_beta / eps_alpha).sqrt() // Eq. (25)
    }
}

/// Z_β = 1/√cos β (2006 edition, Eq. (27)).
pub fn z_beta(beta: f64) -> f64 {
    z_beta_with(beta.cos())
}

/// [`z_beta`] from cos β already found (the same bits).
pub(crate) fn z_beta_with(cos_beta: f64) -> f64 {
    1.0 / cos_beta.sqrt() // Eq. (27)
}

/// M_1 and M_2 of ISO 6336-2:2006 Eqs. (14) and (15): the ratio of the radii of curvature at
/// the pitch point to those at the inner point of single pair contact B of the pinion (M_1) and
/// D of the wheel (M_2). `tip_ratio` is √((d_a/d_b)² − 1) of each gear as a magnitude; an
/// internal wheel enters with z2 < 0 (ISO 21771 signs), which turns −2π/z2 into the ring's
/// +p_bt: its radius of curvature grows from its tip towards its root. `tan_alpha_wt` is
/// tan α_wt (found once per mesh).
pub(crate) fn m1_m2(tan_alpha_wt: f64, eps_alpha: f64, z1: f64, z2: f64, tip_ratio: [f64; 2]) -> (f64, f64) {
    let tau = 2.0 * std::f64::consts::PI;
    let (t1, t2) = (tip_ratio[0], tip_ratio[1]);
    let m1 = tan_alpha_wt / ((t1 - tau / z1) * (t2 - (eps_alpha - 1.0) * tau / z2)).sqrt(); // Eq. (14)
    let m2 = tan_alpha_wt / ((t2 - tau / z2) * (t1 - (eps_alpha - 1.0) * tau / z1)).sqrt(); // Eq. (15)
    (m1, m2)
}

/// Z_B (or Z_D) from the ratio M of the radii of curvature at the pitch point and at the inner
/// point of single contact (Eqs. (14)–(19)): spur max(1, M); ε_β >= 1: 1; else
/// M − ε_β (M − 1), at least 1.
pub(crate) fn z_bd(m: f64, eps_beta: f64) -> f64 {
    if eps_beta >= 1.0 { 1.0 } else { (m - eps_beta * (m - 1.0)).max(1.0) }
}

/// C_ZL for σ_Hlim, limited to 850..1200 N/mm² as the standard prescribes (Eq. (32)).
/// Returns (C_ZL, whether σ_Hlim was limited).
pub(crate) fn c_zl(sigma_hlim: f64) -> (f64, bool) {
    let s = sigma_hlim.clamp(850.0, 1200.0);
    (0.83 + 0.08 * (s - 850.0) / 350.0, s != sigma_hlim) // Eq. (32)
}

/// Z_L = C_ZL + 4 (1 − C_ZL) / (1.2 + 134/ν40)² (Eq. (30)).
pub fn z_l(c_zl: f64, nu40: f64) -> f64 {
    c_zl + 4.0 * (1.0 - c_zl) / (1.2 + 134.0 / nu40).powi(2) // Eq. (30)
}

/// Z_v = C_Zv + 2 (1 − C_Zv) / √(0.8 + 32/v), C_Zv = C_ZL + 0.02 (Eqs. (33), (34)).
pub fn z_v(c_zl: f64, v_m_s: f64) -> f64 {
    let c = c_zl + 0.02;
    c + 2.0 * (1.0 - c) / (0.8 + 32.0 / v_m_s).sqrt() // Eq. (33)
}

/// Z_R = (3 / R_z10)^C_ZR with R_z10 = R_z (10/ρ_red)^(1/3) and
/// C_ZR = 0.12 + (1000 − σ_Hlim)/5000, σ_Hlim limited to 850..1200 (Eqs. (35)–(38)).
pub fn z_r(rz_um: f64, rho_red_mm: f64, sigma_hlim: f64) -> f64 {
    let s = sigma_hlim.clamp(850.0, 1200.0);
    let c = 0.12 + (1000.0 - s) / 5000.0; // Eq. (38)
    let rz10 = rz_um * (10.0 / rho_red_mm).cbrt(); // Eq. (36)
    (3.0 / rz10).powf(c) // Eq. (35)
}

/// Z_W of a through-hardened gear meshing with a surface-hardened one: 1.2 − (HB − 130)/1700,
/// HB limited to 130..470 (ISO 6336-2 Eq. (39)). Returns (Z_W, whether HB was limited).
pub(crate) fn z_w_through_hardened(hb: f64) -> (f64, bool) {
    let h = hb.clamp(130.0, 470.0);
    (1.2 - (h - 130.0) / 1700.0, h != hb)
}

/// Z_X of ISO 6336-2:2006 clause 13 (size factor for pitting): the 2006 edition gives no size
/// function for the flank and takes Z_X = 1 for every material, unlike DIN 3990-2 (whose
/// 1.05 − 0.005 m_n for surface-hardened gears the 1996 edition's Table 2 carried). The class
/// and module are kept in the signature so that a later edition can differ.
pub fn z_x(_class: IsoClass, _m_n: f64) -> f64 {
    1.0 // ISO 6336-2:2006 clause 13
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn lubricant_factors_of_iso_tr_6336_30_example_1() {
        // σ_Hlim = 1500 is limited to 1200: C_ZL = 0.91; ν40 = 320:
        // Z_L = 0.91 + 0.36/(1.2 + 0.41875)² = 1.04738 (the example prints 1.04739);
        // v = 2.664 m/s: Z_v = 0.93 + 0.14/√(0.8 + 12.012) = 0.96911.
        let (c, limited) = c_zl(1500.0);
        assert!(limited);
        assert_relative_eq!(c, 0.91, epsilon = 1e-12);
        assert_relative_eq!(z_l(c, 320.0), 1.04739, epsilon = 2e-5);
        assert_relative_eq!(z_v(c, 2.664), 0.96911, epsilon = 2e-5);
    }

    #[test]
    fn zone_and_helix_factors_from_kept_cosines_are_the_fresh_ones() {
        // A prepared mesh gives z_h_with the sine and cosine of α_wt found together (sin_cos) and
        // z_beta_with the cos β of its geometry: over angles across every range a mesh may have,
        // both are z_h and z_beta bit for bit (a sincos that differed from sin and cos in a last
        // bit fails).
        for i in 0..2000 {
            let t = f64::from(i) / 2000.0;
            let (beta_b, alpha_t, alpha_wt) = (0.7 * t, 0.3 + 0.2 * t, 0.25 + 0.35 * (1.0 - t));
            let kept = z_h_with(beta_b.cos(), alpha_t.cos(), alpha_wt.sin_cos());
            assert_eq!(kept.to_bits(), z_h(beta_b, alpha_t, alpha_wt).to_bits(), "{beta_b} {alpha_t} {alpha_wt}");
            let wt = std::hint::black_box(alpha_wt);
            assert_eq!(wt.sin_cos().0.to_bits(), wt.sin().to_bits());
            assert_eq!(wt.sin_cos().1.to_bits(), wt.cos().to_bits());
            assert_eq!(z_beta_with((0.7 * t).cos()).to_bits(), z_beta(0.7 * t).to_bits());
        }
    }

    #[test]
    fn contact_ratio_and_helix_factors_by_hand() {
        // ε_β >= 1: Z_ε = √(1/1.549) = 0.8035; spur ε_α = 1.6: √(2.4/3) = 0.8944.
        assert_relative_eq!(z_eps(1.549, 1.08), (1.0f64 / 1.549).sqrt(), epsilon = 1e-12);
        assert_relative_eq!(z_eps(1.6, 0.0), 0.8f64.sqrt(), epsilon = 1e-12);
        // β = 15.8°: 1/√0.96222 = 1.01944 (the example's Z_β).
        assert_relative_eq!(z_beta(15.8f64.to_radians()), 1.01944, epsilon = 1e-5);
        // Steel on steel: √(206000/(2π · 0.91)) = 189.81.
        assert_relative_eq!(z_e(206000.0, 0.3, 206000.0, 0.3), 189.8117, epsilon = 1e-4);
        assert_eq!(z_bd(1.2, 1.0), 1.0);
        assert_relative_eq!(z_bd(1.2, 0.5), 1.1, epsilon = 1e-12);
    }

    #[test]
    fn single_pair_points_b_and_d_by_hand() {
        // Spur z1 = 18, z2 = 37, α_wt = 20°, d_a/d_b from d_a = m (z + 2), d_b = m z cos 20°:
        // t1 = √((20/(18 cos 20°))² − 1) = 0.630965,
        // t2 = √((39/(37 cos 20°))² − 1) = 0.508147,
        // ε_α = [18 (t1 − tan 20°) + 37 (t2 − tan 20°)] / 2π = 1.613899.
        // Eq. (14): M1 = 0.363970 / √((0.630965 − 0.349066)(0.508147 − 0.613899 · 0.169816))
        //          = 0.363970 / √(0.281899 · 0.403897) = 0.363970 / 0.337428 = 1.078659.
        // Eq. (15): M2 = 0.363970 / √((0.508147 − 0.169816)(0.630965 − 0.613899 · 0.349066))
        //          = 0.363970 / √(0.338331 · 0.416674) = 0.363970 / 0.375464 = 0.969387.
        // The pinion of 18 teeth gets Z_B = 1.0787 at its point B; the wheel Z_D = 1.
        let c = 20f64.to_radians().cos();
        let t1 = ((20.0 / (18.0 * c)).powi(2) - 1.0).sqrt();
        let t2 = ((39.0 / (37.0 * c)).powi(2) - 1.0).sqrt();
        let tan_a = 20f64.to_radians().tan();
        let eps = (18.0 * (t1 - tan_a) + 37.0 * (t2 - tan_a)) / (2.0 * std::f64::consts::PI);
        assert_relative_eq!(eps, 1.613899, epsilon = 2e-6);
        let (m1, m2) = m1_m2(20f64.to_radians().tan(), eps, 18.0, 37.0, [t1, t2]);
        assert_relative_eq!(m1, 1.078659, epsilon = 5e-6);
        assert_relative_eq!(m2, 0.969387, epsilon = 5e-6);
        assert_relative_eq!(z_bd(m1, 0.0), 1.078659, epsilon = 5e-6);
        assert_eq!(z_bd(m2, 0.0), 1.0);
    }

    #[test]
    fn single_pair_point_b_of_an_internal_mesh_by_hand() {
        // Planet z1 = 18 in a ring z2 = −54 (signed), spur, m = 1, α_wt = 20° (no shift):
        // t1 = 0.630965 as above; ring d_a = 52 (magnitude), d_b = 54 cos 20° = 50.7434:
        // t2 = √((52/50.7434)² − 1) = 0.223921.
        // Line T1T2 = (r_b2 − r_b1) tan 20° = (25.3717 − 8.4572) · 0.363970 = 6.156363;
        // ρ_a1 = 8.4572 · 0.630965 = 5.336216, ρ_a2 = 25.3717 · 0.223921 = 5.681268,
        // g_α = ρ_a1 − (ρ_a2 − T1T2) = 5.336216 + 0.475095 = 5.811311,
        // p_bt = π cos 20° = 2.952131, ε_α = 1.968514.
        // Point B of the planet: ρ_B1 = ρ_a1 − p_bt = 2.384085, ρ_B2 = ρ_B1 + T1T2 = 8.540447;
        // ρ_C1 = 8.4572 · 0.363970 = 3.078181, ρ_C2 = 25.3717 · 0.363970 = 9.234544;
        // M1 = √(ρ_C1 ρ_C2 / (ρ_B1 ρ_B2)) = √(28.425598 / 20.361152) = 1.181554.
        let c = 20f64.to_radians().cos();
        let (rb1, rb2) = (9.0 * c, 27.0 * c);
        let t1 = ((20.0 / (18.0 * c)).powi(2) - 1.0).sqrt();
        let t2 = ((52.0 / (54.0 * c)).powi(2) - 1.0).sqrt();
        let tan_a = 20f64.to_radians().tan();
        let line = (rb2 - rb1) * tan_a;
        let g_alpha = rb1 * t1 - (rb2 * t2 - line);
        let p_bt = std::f64::consts::PI * c;
        let eps = g_alpha / p_bt;
        assert_relative_eq!(eps, 1.968514, epsilon = 2e-6);
        let rho_b1 = rb1 * t1 - p_bt;
        let by_radii = ((rb1 * tan_a) * (rb2 * tan_a) / (rho_b1 * (rho_b1 + line))).sqrt();
        assert_relative_eq!(by_radii, 1.181554, epsilon = 2e-6);
        let (m1, _) = m1_m2(20f64.to_radians().tan(), eps, 18.0, -54.0, [t1, t2]);
        assert_relative_eq!(m1, by_radii, epsilon = 1e-12);
    }

    #[test]
    fn size_factor_of_the_2006_edition() {
        // ISO 6336-2:2006 clause 13: Z_X = 1 (the commercial reports give 1.000 at m_n = 14, 21, 45).
        for m in [2.0, 14.0, 21.0, 45.0] {
            assert_eq!(z_x(IsoClass::Eh, m), 1.0);
            assert_eq!(z_x(IsoClass::NV, m), 1.0);
        }
    }

    #[test]
    fn work_hardening_by_hand() {
        // 285 HB: 1.2 − 155/1700 = 1.10882.
        assert_relative_eq!(z_w_through_hardened(285.0).0, 1.2 - 155.0 / 1700.0, epsilon = 1e-12);
        assert!(z_w_through_hardened(500.0).1);
    }
}
