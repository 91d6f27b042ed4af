//! The integral temperature method: ISO/TS 6336-21:2017 (ISO/TR 13989-2:2000 with
//! `Edition::Tr2000`; no difference between the two could be verified for this method).
//!
//! The integral temperature θ_int = θ_M + C_2 θ_flaint, a weighted mean of the flash temperature
//! over the path on the bulk temperature θ_M = θ_oil + X_S C_1 θ_flaint, against the integral
//! scuffing temperature θ_intS from the oil's FZG load stage: S_int = θ_intS / θ_int.

use serde::Serialize;

use super::{Common, MeshConstants, ScuffingMesh, Settings};
use crate::check::Note;

/// Weighting factor C_1 of the bulk temperature (0.70, the report's printed θ_M formula).
pub const C_1: f64 = 0.70;
/// Weighting factor C_2 of the flash temperature in θ_int (1.5 for spur and helical gears).
pub const C_2: f64 = 1.5;

/// The integral temperature method's result.
#[derive(Debug, Clone, Serialize)]
pub struct Integral {
    /// Mean coefficient of friction μ_mC.
    pub mu_mc: f64,
    /// Lubricant factor X_L of the oil's base.
    pub x_l: f64,
    /// Geometry factor X_BE at the pinion tip E.
    pub x_be: f64,
    /// Contact ratio factor X_ε.
    pub x_eps: f64,
    /// Tip relief factor X_Ca.
    pub x_ca: f64,
    /// Optimum tip relief C_eff = K_A F_t / (b c_γα), µm.
    pub c_eff_um: f64,
    /// Meshing factor X_Q.
    pub x_q: f64,
    /// Running-in factor X_E (1: run in).
    pub x_e: f64,
    /// Flash temperature at E, θ_flaE, K.
    pub theta_fla_e_k: f64,
    /// Mean flash temperature θ_flaint = θ_flaE X_ε, K.
    pub theta_flaint_k: f64,
    /// Bulk temperature θ_M = θ_oil + X_S C_1 θ_flaint, °C.
    pub theta_m_c: f64,
    /// Integral temperature θ_int = θ_M + C_2 θ_flaint, °C.
    pub theta_int_c: f64,
    /// FZG pinion torque T_1T at the load stage, N·m.
    pub t_1t_nm: f64,
    /// Integral scuffing temperature θ_intS = θ_MT + X_WrelT C_2 θ_flaintT, °C.
    pub theta_int_s_c: f64,
    /// S_int = θ_intS / θ_int.
    pub s_int: f64,
    /// S_SL = (θ_intS − θ_oil) / (θ_int − θ_oil), the safety on the transmitted torque.
    pub s_sl: f64,
    /// S_intSmin.
    pub s_int_min: f64,
}

/// μ_mC = 0.045 (w_Bt K_Bγ / (v_ΣC ρ_redC))^0.2 η_oil^−0.05 X_R X_L (ISO/TR 13989-2:2000
/// Eq. (1); matches the report's 0.030).
pub fn mu_mc(c: &Common, x_l: f64) -> f64 {
    mu_mc_with(c, c.eta_oil_mpa_s.powf(-0.05), x_l)
}

/// [`mu_mc`] with η_oil^−0.05 given.
fn mu_mc_with(c: &Common, eta_oil_pow: f64, x_l: f64) -> f64 {
    0.045 * (c.w_bt_n_mm * c.k_b_gamma / (c.v_sum_c_m_s * c.rho_red_c_mm)).powf(0.2) * eta_oil_pow * c.x_r * x_l
}

/// X_ε from the addendum contact ratios ε_1 (pinion) and ε_2 (ISO/TR 13989-2:2000 Eqs. (39) to
/// (44), the six cases by ε_α and which ε reaches 1; matches the report's 0.263 in the case 1 <= ε_α < 2,
/// ε_1, ε_2 < 1). The forms join continuously at every boundary (tested).
pub fn x_eps(e1: f64, e2: f64) -> f64 {
    let ea = e1 + e2;
    let k = 1.0 / (2.0 * ea * e1);
    if ea < 1.0 {
        k * (e1 * e1 + e2 * e2)
    } else if ea < 2.0 {
        if e1 < 1.0 && e2 < 1.0 {
            k * (0.70 * (e1 * e1 + e2 * e2) - 0.22 * ea + 0.52 - 0.60 * e1 * e2)
        } else if e1 >= 1.0 {
            k * (0.18 * e1 * e1 + 0.70 * e2 * e2 + 0.82 * e1 - 0.52 * e2 - 0.30 * e1 * e2)
        } else {
            k * (0.70 * e1 * e1 + 0.18 * e2 * e2 - 0.52 * e1 + 0.82 * e2 - 0.30 * e1 * e2)
        }
    } else if e1 >= e2 {
        k * (0.44 * e1 * e1 + 0.59 * e2 * e2 + 0.30 * e1 - 0.30 * e2 - 0.15 * e1 * e2)
    } else {
        k * (0.59 * e1 * e1 + 0.44 * e2 * e2 - 0.30 * e1 + 0.30 * e2 - 0.15 * e1 * e2)
    }
}

/// X_Ca = 1 + (0.06 + 0.18 C_a/C_eff) ε_max + (0.02 + 0.69 C_a/C_eff) ε_max² (ISO/TR 13989-2:2000
/// Eq. (32), C_a at most C_eff; matches the report's 1.095).
pub fn x_ca(ca_over_ceff: f64, eps_max: f64) -> f64 {
    1.0 + (0.06 + 0.18 * ca_over_ceff) * eps_max + (0.02 + 0.69 * ca_over_ceff) * eps_max * eps_max
}

/// X_Q from the approach and recess contact ratios: 1 for ε_f/ε_a <= 1.5,
/// 1.40 − 4/15 ε_f/ε_a up to 3, 0.60 beyond (ISO/TR 13989-2:2000 Eqs. (25) to (29)).
pub fn x_q(eps_approach: f64, eps_recess: f64) -> f64 {
    let r = eps_approach / eps_recess;
    if r <= 1.5 {
        1.0
    } else if r < 3.0 {
        1.40 - 4.0 / 15.0 * r
    } else {
        0.60
    }
}

/// Rates the mesh by the integral temperature method.
pub fn rate(m: &ScuffingMesh, s: &Settings, c: &Common, notes: &mut Vec<Note>) -> Integral {
    rate_with(m, s, c, &MeshConstants::of(m, s), notes)
}

/// [`rate`] with the constants `k` of `m`'s mesh ([`MeshConstants::of`] for `m` and `s`).
pub(crate) fn rate_with(
    m: &ScuffingMesh,
    s: &Settings,
    c: &Common,
    k: &MeshConstants,
    notes: &mut Vec<Note>,
) -> Integral {
    let lub = &s.lubricant;
    let x_l = lub.base_factor_x_l;
    let mu = mu_mc_with(c, k.eta_oil_pow, x_l);
    let [e1, e2] = c.eps;
    // X_BE at E: geometry_shape(c, Γ_E).
    let x_be = k.x_be;
    let xe = x_eps(e1, e2);
    if c.eps_alpha >= 3.0 {
        notes.push(Note::info(crate::detail!(
            "scuffing ({}): ε_α = {:.3} >= 3 lies beyond X_ε's forms (ε_α < 3); the 2 <= ε_α < 3 form is used",
            m.mesh,
            c.eps_alpha
        )));
    }
    let [k_a, ..] = m.k;
    // C_eff = K_A F_t / (b c_γα) (ISO/TR 13989-2:2000 Eqs. (37), (38); the report's 44.74).
    let c_eff = k_a * m.f_t_n / (m.face_width_mm * m.c_gamma_alpha);
    let mut ratio = m.tip_relief_um / c_eff;
    if ratio > 1.0 {
        notes.push(Note::info(crate::detail!(
            "scuffing ({}): tip relief C_a = {:.1} µm exceeds C_eff = K_A F_t / (b c_γα) where the load is light; X_Ca is then taken at C_a = C_eff (the form's limit)",
            m.mesh, m.tip_relief_um
        )));
        ratio = 1.0;
    }
    let xca = x_ca(ratio, e1.max(e2));
    // Recess is on the driving gear's addendum: a driving pinion recesses on ε_1.
    let (approach, recess) = if m.pinion_drives { (e2, e1) } else { (e1, e2) };
    let xq = x_q(approach, recess);
    let x_e = 1.0;
    // θ_flaE = μ_mC X_M X_BE X_αβ (K_Bγ w_Bt)^0.75 v^0.5 / a^0.25 · X_E / (X_Q X_Ca)
    // (ISO/TR 13989-2:2000 Eq. (19)); θ_flaint = θ_flaE X_ε (Eq. (18)); θ_M = θ_oil + X_S C_1
    // θ_flaint (Eq. (20)); θ_int = θ_M + C_2 θ_flaint (Eq. (17)).
    let theta_fla_e = mu * c.x_m * x_be * c.x_alpha_beta * (c.k_b_gamma * c.w_bt_n_mm).powf(0.75) * m.v_m_s.sqrt()
        / k.center_distance_quarter
        * x_e
        / (xq * xca);
    let theta_flaint = theta_fla_e * xe;
    let theta_m = lub.oil_temperature_c + s.x_s * C_1 * theta_flaint;
    let theta_int = theta_m + C_2 * theta_flaint;
    let (t_1t, note) = super::fzg_pinion_torque_nm(lub.fzg_load_stage);
    notes.extend(note);
    // θ_MT = 80 + 0.23 T_1T X_L (Eq. (95)); θ_flaintT = 0.2 T_1T (100/ν40)^0.02 X_L (Eq. (96));
    // θ_intS = θ_MT + X_WrelT C_2 θ_flaintT (Eq. (94)); S_int = θ_intS/θ_int (Eq. (14)), S_SL
    // (Eq. (15)) (ISO/TR 13989-2:2000, test A/8.3/90).
    let theta_mt = 80.0 + 0.23 * t_1t * x_l;
    let theta_flaint_t = 0.2 * t_1t * k.viscosity_term * x_l;
    let theta_int_s = theta_mt + s.x_w_rel * C_2 * theta_flaint_t;
    let t_oil = lub.oil_temperature_c;
    Integral {
        mu_mc: mu,
        x_l,
        x_be,
        x_eps: xe,
        x_ca: xca,
        c_eff_um: c_eff,
        x_q: xq,
        x_e,
        theta_fla_e_k: theta_fla_e,
        theta_flaint_k: theta_flaint,
        theta_m_c: theta_m,
        theta_int_c: theta_int,
        t_1t_nm: t_1t,
        theta_int_s_c: theta_int_s,
        s_int: theta_int_s / theta_int,
        s_sl: (theta_int_s - t_oil) / (theta_int - t_oil),
        s_int_min: s.min_safety_integral,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn x_eps_forms_join_at_their_boundaries() {
        let close = |a: f64, b: f64| assert_relative_eq!(a, b, max_relative = 1e-9);
        // ε_α = 1 from below and above (ε_1 = 0.6, ε_2 = 0.4).
        close(x_eps(0.6, 0.4 - 1e-12), x_eps(0.6, 0.4));
        // ε_1 = 1 (ε_2 = 0.5) from below and above.
        close(x_eps(1.0 - 1e-12, 0.5), x_eps(1.0, 0.5));
        // ε_2 = 1 (ε_1 = 0.5).
        close(x_eps(0.5, 1.0 - 1e-12), x_eps(0.5, 1.0));
        // ε_α = 2 with ε_1 = 1.2 and with ε_1 = 0.9.
        close(x_eps(1.2, 0.8 - 1e-12), x_eps(1.2, 0.8));
        close(x_eps(0.9, 1.1 - 1e-12), x_eps(0.9, 1.1));
        // The report's case by hand: ε = 0.852035, 0.610674, ε_α = 1.462709:
        // [0.70 · 1.099897 − 0.22 · 1.462709 + 0.52 − 0.60 · 0.520318] / (2 · 1.462709 · 0.852035)
        // = 0.655236 / 2.492564 = 0.262876.
        assert_relative_eq!(x_eps(0.852035, 0.610674), 0.262876, max_relative = 2e-5);
    }

    #[test]
    fn x_q_and_x_ca_by_hand() {
        assert_eq!(x_q(0.6, 0.85), 1.0);
        assert_relative_eq!(x_q(2.0, 1.0), 1.4 - 8.0 / 15.0, max_relative = 1e-12);
        assert_eq!(x_q(3.5, 1.0), 0.6);
        // C_a/C_eff = 2/44.74 = 0.044703, ε_max = 0.852035:
        // 1 + 0.068047 · 0.852035 + 0.050845 · 0.725964 = 1.094891.
        assert_relative_eq!(x_ca(2.0 / 44.74, 0.852035), 1.094891, max_relative = 1e-5);
    }
}
