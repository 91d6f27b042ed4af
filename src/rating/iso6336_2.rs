//! Surface durability (pitting), ISO 6336-2:2006 method B: zone factor Z_H (6.1), single pair
//! contact factors Z_B, Z_D (6.2), elasticity Z_E (7), contact ratio Z_ε (8), helix angle Z_β
//! (9), lubricant film factors Z_L, Z_v, Z_R (11), work hardening Z_W (12), size Z_X (13).

use crate::rating::materials::IsoClass;

/// Z_H = √(2 cos β_b cos α_wt / (cos² α_t sin α_wt)) (Eq. (9)).
pub fn z_h(beta_b: f64, alpha_t: f64, alpha_wt: f64) -> f64 {
    (2.0 * beta_b.cos() * alpha_wt.cos() / (alpha_t.cos().powi(2) * alpha_wt.sin())).sqrt() // Eq. (9)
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
    1.0 / beta.cos().sqrt() // Eq. (27)
}

/// Z_B (or Z_D) from the ratio M of the radii of curvature at the pitch point and at the inner
/// point of single contact (Eqs. (14)–(19)): spur max(1, M); ε_β >= 1: 1; else
/// M − ε_β (M − 1), at least 1.
pub fn z_bd(m: f64, eps_beta: f64) -> f64 {
    if eps_beta >= 1.0 { 1.0 } else { (m - eps_beta * (m - 1.0)).max(1.0) }
}

/// C_ZL for σ_Hlim, limited to 850..1200 N/mm² as the standard prescribes (Eq. (32)).
/// Returns (C_ZL, whether σ_Hlim was limited).
pub fn c_zl(sigma_hlim: f64) -> (f64, bool) {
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
pub fn z_w_through_hardened(hb: f64) -> (f64, bool) {
    let h = hb.clamp(130.0, 470.0);
    (1.2 - (h - 130.0) / 1700.0, h != hb)
}

/// Z_X (ISO 6336-2:2006 Table 3).
pub fn z_x(class: IsoClass, m_n: f64) -> f64 {
    match class {
        IsoClass::V => 1.0,
        IsoClass::Eh => {
            if m_n <= 10.0 {
                1.0
            } else if m_n < 30.0 {
                1.05 - 0.005 * m_n
            } else {
                0.9
            }
        }
        IsoClass::NV => {
            if m_n <= 7.5 {
                1.0
            } else if m_n < 30.0 {
                1.08 - 0.011 * m_n
            } else {
                0.75
            }
        }
    }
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
    fn work_hardening_by_hand() {
        // 285 HB: 1.2 − 155/1700 = 1.10882.
        assert_relative_eq!(z_w_through_hardened(285.0).0, 1.2 - 155.0 / 1700.0, epsilon = 1e-12);
        assert!(z_w_through_hardened(500.0).1);
    }
}
