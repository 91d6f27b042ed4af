//! Pitting, ISO 6336-2:2006 method B, for one load case: the mesh's Z factors and σ_H0
//! (Eq. (2)), and each gear's σ_H (Eqs. (3), (4)), σ_HP (Eq. (5)) and S_H. Z_H, Z_E, Z_ε, Z_β,
//! Z_B, Z_D, Z_L and Z_R depend on the geometry, materials and lubricant only and are
//! prepared once per mesh; Z_v follows the pitch line velocity of each load case.

use std::borrow::Cow;

use super::life_factors::{self, pow_life};
use super::load_factors::LoadFactors;
use super::{Geometry, MeshState, Rec, Stress, resolved};
use crate::rating::iso6336_2;
use crate::rating::materials::IsoClass;
use crate::rating::{GearInput, PairInput, PairLoad, Symbol};

/// The load-independent part of the mesh's pitting factors (as computed; overrides are taken
/// when recorded, and in the products below).
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    z_h: f64,
    z_e: f64,
    z_eps: f64,
    z_beta: f64,
    m_1: f64,
    m_2: f64,
    z_b: f64,
    z_d: f64,
    c_zl: f64,
    zl_limited: bool,
    rho_red: f64,
    z_l: f64,
    z_r: f64,
    /// Z_H Z_E Z_ε Z_β of Eq. (2), with the design's values where it gives them.
    z_product: f64,
}

/// The mesh's pitting results of one load case that its gears take.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MeshPitting {
    pub z_b: f64,
    pub z_d: f64,
    /// Z_L Z_v Z_R.
    pub z_lvr: f64,
    pub sigma_h0: f64,
    /// √(K_A K_γ K_v K_Hβ K_Hα) of Eqs. (3), (4).
    pub k_root: f64,
}

impl Prepared {
    /// The pitting factors that the load does not change.
    pub fn new(p: &PairInput, g: &Geometry, over: &super::Given) -> Self {
        let i1 = &p.g1.gear.involute;
        let i2 = &p.g2.gear.involute;
        let (m1, m2) = (p.g1.material, p.g2.material);
        let z_h = iso6336_2::z_h_with(g.cos_beta_b, g.cos_alpha_t, g.sin_cos_alpha_wt); // Eq. (9)
        let z_e = iso6336_2::z_e(m1.young_modulus_mpa, m1.poisson_ratio, m2.young_modulus_mpa, m2.poisson_ratio);
        let z_eps = iso6336_2::z_eps(g.eps_a, g.eps_b);
        let z_beta = iso6336_2::z_beta_with(g.cos_beta); // Eq. (27)
        // Radii of curvature at the pitch point C (Z_R's ρ_red) and the ratios M_1, M_2 at the
        // inner points of single pair contact, B of the pinion and D of the wheel (Eqs. (14), (15)).
        let (rb1, rb2) = (0.5 * i1.base_diameter_mm, 0.5 * i2.base_diameter_mm.abs());
        let (ra1, ra2) = (0.5 * p.g1.gear.tip_diameter_mm, 0.5 * p.g2.gear.tip_diameter_mm.abs());
        let tan_wt = g.tan_alpha_wt;
        let (rho1c, rho2c) = (rb1 * tan_wt, rb2 * tan_wt);
        let tip_ratio = |ra: f64, rb: f64| ((ra / rb).powi(2) - 1.0).max(0.0).sqrt();
        let (m_1, m_2) = iso6336_2::m1_m2(tan_wt, g.eps_a, g.z1, g.z2, [tip_ratio(ra1, rb1), tip_ratio(ra2, rb2)]);
        let sigma_hlim_low = p.g1.sigma_hlim_mpa.min(p.g2.sigma_hlim_mpa);
        let (c_zl, zl_limited) = iso6336_2::c_zl(sigma_hlim_low);
        let rho_red = if g.internal { rho1c * rho2c / (rho2c - rho1c) } else { rho1c * rho2c / (rho1c + rho2c) };
        let rz = 0.5 * (p.g1.flank_rz_um + p.g2.flank_rz_um);
        let r = |s: Symbol, v: f64| resolved(over, s, v);
        Prepared {
            z_h,
            z_e,
            z_eps,
            z_beta,
            m_1,
            m_2,
            z_b: iso6336_2::z_bd(m_1, g.eps_b),
            z_d: if g.internal { 1.0 } else { iso6336_2::z_bd(m_2, g.eps_b) },
            c_zl,
            zl_limited,
            rho_red,
            z_l: iso6336_2::z_l(c_zl, p.nu40_mm2_s),
            z_r: iso6336_2::z_r(rz, rho_red, sigma_hlim_low),
            z_product: r(Symbol::ZH, z_h) * r(Symbol::ZE, z_e) * r(Symbol::ZEps, z_eps) * r(Symbol::ZBeta, z_beta),
        }
    }

    /// The mesh's pitting factors and σ_H0 at one load case.
    #[inline(always)]
    pub fn rate<const G: bool>(
        &self,
        g: &Geometry,
        load: &PairLoad,
        k: &LoadFactors,
        c: &mut Rec<'_, G>,
    ) -> MeshPitting {
        c.put(Symbol::ZH, self.z_h);
        c.put(Symbol::ZE, self.z_e);
        c.put(Symbol::ZEps, self.z_eps);
        c.put(Symbol::ZBeta, self.z_beta);
        c.set(Symbol::M1, self.m_1);
        c.set(Symbol::M2, self.m_2);
        let z_b = c.put(Symbol::ZB, self.z_b);
        let z_d = c.put(Symbol::ZD, self.z_d);
        if g.internal {
            c.note(Cow::Borrowed("Z_D = 1 for the internal wheel (ISO 6336-2:2006 6.2)"));
        }
        if self.zl_limited {
            c.note(Cow::Borrowed(
                "σ_Hlim outside 850..1200 N/mm²: limited for C_ZL, C_Zv and C_ZR (ISO 6336-2:2006 Eq. (32))",
            ));
        }
        c.set(Symbol::RhoRedMm, self.rho_red);
        let z_l = c.put(Symbol::ZL, self.z_l);
        let z_v = c.put(Symbol::ZV, iso6336_2::z_v(self.c_zl, k.v_m_s));
        let z_r = c.put(Symbol::ZR, self.z_r);
        let sigma_h0 = self.z_product * (load.f_t_n / g.d1_b * (g.u + 1.0) / g.u).sqrt(); // ISO 6336-2 Eq. (2)
        c.set(Symbol::SigmaH0Mpa, sigma_h0);
        let k_root = (k.k_a * k.k_gamma * k.k_v * k.k_h_beta * k.k_h_alpha).sqrt();
        MeshPitting { z_b, z_d, z_lvr: z_l * z_v * z_r, sigma_h0, k_root }
    }
}

/// One gear's load-independent pitting factors: Z_W (work hardening) and Z_X (size).
#[derive(Debug, Clone)]
pub(crate) struct GearPrepared {
    sigma_hlim: f64,
    z_w: f64,
    z_x: f64,
    /// The core hardness was limited for Z_W.
    hb_limited: bool,
    /// Z_W of a through-hardened gear against a surface-hardened mate.
    through_hardened: bool,
}

impl GearPrepared {
    /// Z_W and Z_X of gear `x` meshing with `mate`.
    pub fn new(x: &GearInput, mate: &GearInput, g: &Geometry, _over: &super::Given) -> Self {
        let class = x.material.iso_class;
        // Work hardening: a through-hardened gear against a surface-hardened mate.
        let through_hardened = class == IsoClass::V && mate.material.iso_class != IsoClass::V;
        let (z_w, hb_limited) =
            if through_hardened { iso6336_2::z_w_through_hardened(x.material.core_hardness_hb) } else { (1.0, false) };
        GearPrepared {
            sigma_hlim: x.sigma_hlim_mpa,
            z_w,
            z_x: iso6336_2::z_x(class, g.m_n),
            hb_limited,
            through_hardened,
        }
    }

    /// σ_H (ISO 6336-2:2006 Eqs. (3), (4)), σ_HP (Eq. (5)) and S_H at `n` load cycles, with
    /// Z_L Z_v Z_R and Z_X run from 1 at the static limb to their values at the knee
    /// (clause 10). `zbd` is Z_B of the pinion or Z_D of the wheel.
    #[inline(always)]
    pub fn rate<const G: bool>(
        &self,
        life: &life_factors::Prepared,
        zbd: f64,
        m: &MeshState,
        n: f64,
        s_min: f64,
        c: &mut Rec<'_, G>,
    ) -> Stress {
        let sigma = zbd * m.pitting.sigma_h0 * m.pitting.k_root; // ISO 6336-2 Eqs. (3), (4)
        self.permissible(life, m.pitting.z_lvr, n, sigma, s_min, c)
    }

    /// σ_HP (Eq. (5)) and S_H at `n` load cycles for the contact stress `sigma` (what the load
    /// cycles change), with the mesh's Z_L Z_v Z_R `z_lvr`: every note and factor of this gear's
    /// pitting step.
    #[inline(always)]
    pub fn permissible<const G: bool>(
        &self,
        life: &life_factors::Prepared,
        z_lvr: f64,
        n: f64,
        sigma: f64,
        s_min: f64,
        c: &mut Rec<'_, G>,
    ) -> Stress {
        if self.hb_limited {
            c.note(Cow::Borrowed("core hardness limited to 130..470 HB for Z_W (ISO 6336-2:2006 Eq. (39))"));
        }
        if self.through_hardened {
            c.note(Cow::Borrowed(
                "Z_W = 1.2 − (HB − 130)/1700 for the through-hardened gear, without the 2006 edition's (3/R_zH)^0.15 term (conservative for R_zH < 3 µm)",
            ));
        }
        let z_w = c.put(Symbol::ZW, self.z_w);
        let z_x = c.put(Symbol::ZX, self.z_x);
        let (z_nt, t_h) = life.contact(n, c);
        let lvr = pow_life(z_lvr, t_h);
        let zx_eff = pow_life(z_x, t_h);
        let limit = self.sigma_hlim * z_nt * lvr * z_w * zx_eff;
        c.set(Symbol::LubricationLifeProduct, lvr);
        c.set(Symbol::LoadCycles, n);
        c.set(Symbol::SigmaHgMpa, limit);
        Stress { sigma_mpa: sigma, permissible_mpa: limit / s_min, safety: limit / sigma } // ISO 6336-2 Eq. (5)
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixture::spur_18_37;
    use crate::rating::{Symbol, rate_pair};
    use approx::assert_relative_eq;

    #[test]
    fn contact_stress_by_hand() {
        // The 18/37 spur pair with K_v, K_Hβ, K_Hα given (1.05, 1.2, 1.1), so that σ_H follows
        // from the pitting step alone. ISO 6336-2:2006: Z_H = √(2 cos α_wt/(cos² α_t sin α_wt))
        // = √(2/(cos 20° sin 20°)) = 2.494573 (Eq. (9)); Z_E = √(206000/(2π · 0.91)) = 189.8117
        // (Eq. (23)); Z_ε = √((4 − ε_α)/3) = √((4 − 1.613899)/3) = 0.891834 (Eq. (24)); Z_β = 1;
        // σ_H0 = Z_H Z_E Z_ε √(F_t/(d1 b) (u + 1)/u), u = 37/18:
        // 2.494573 · 189.8117 · 0.891834 · √(5000/720 · 1.486486) = 1356.7577 N/mm² (Eq. (2));
        // σ_H1 = Z_B σ_H0 √(K_A K_γ K_v K_Hβ K_Hα) = 1.078659 · 1356.7577 · √1.386 = 1722.93 (Eq. (3)).
        let given = [(Symbol::KV, 1.05), (Symbol::KHBeta, 1.2), (Symbol::KHAlpha, 1.1)];
        let r = rate_pair(&spur_18_37(&given));
        let m = &r.mesh_factors;
        assert_relative_eq!(m[Symbol::ZH], 2.494573, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::ZE], 189.8117, epsilon = 1e-4);
        assert_relative_eq!(m[Symbol::ZEps], 0.891834, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::SigmaH0Mpa], 1356.7577, epsilon = 1e-3);
        assert_relative_eq!(r.gears[0].sigma_h_mpa, 1722.93, epsilon = 5e-3);
        assert_relative_eq!(r.gears[1].sigma_h_mpa / r.gears[0].sigma_h_mpa, 1.0 / 1.078659, epsilon = 1e-6);
    }

    #[test]
    fn lubricant_factors_and_permissible_stress_by_hand() {
        // σ_Hlim = 1500 is limited to 1200 for C_ZL (Eq. (32)): C_ZL = 0.91, C_Zv = 0.93;
        // v = π · 36 · 1500/60000 = 2.827433 m/s: Z_v = 0.93 + 2 · 0.07/√(0.8 + 32/2.827433)
        // = 0.970218 (Eq. (33)); Z_L = 0.91 + 4 · 0.09/(1.2 + 134/220)² = 1.019997 (Eq. (30));
        // ρ_red = ρ1 ρ2/(ρ1 + ρ2) at C, ρ = r_b tan 20°: 4.141553 mm; R_z10 = 3 (10/4.141553)^(1/3),
        // C_ZR = 0.12 + (1000 − 1200)/5000 = 0.08: Z_R = (3/R_z10)^0.08 = 0.976767 (Eqs. (35)–(38)).
        // 10^8 cycles beyond the knee 5·10^7: Z_NT = 2^(ln 0.85/ln 200) = 0.978963 (Table 2, normal);
        // σ_HP = 1500 · Z_NT Z_L Z_v Z_R Z_W Z_X / S_Hmin (Eq. (5)), Z_W = Z_X = 1, S_Hmin = 1.
        let r = rate_pair(&spur_18_37(&[]));
        let m = &r.mesh_factors;
        assert_relative_eq!(m[Symbol::VMS], 2.827433, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::ZV], 0.970218, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::ZL], 1.019997, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::RhoRedMm], 4.141553, epsilon = 1e-6);
        assert_relative_eq!(m[Symbol::ZR], 0.976767, epsilon = 1e-6);
        let g = &r.gears[0];
        assert_relative_eq!(g.factors[Symbol::ZNT], 0.978963, epsilon = 1e-6);
        let hp = 1500.0 * 0.978963 * 1.019997 * 0.970218 * 0.976767;
        // hp is a product of four factors each rounded to 6 decimals (up to 5e-7/0.97 relative
        // each): up to ~2e-6 relative in all.
        assert_relative_eq!(g.sigma_hp_mpa, hp, max_relative = 2e-6);
        assert_relative_eq!(g.s_h, hp / g.sigma_h_mpa, max_relative = 2e-6);
        assert!(r.notes.iter().any(|n| n.starts_with("σ_Hlim outside 850..1200 N/mm²")));
    }
}
