//! Tooth bending, ISO 6336-3:2006 method B, for one load case: each gear's σ_F0 (Eq. (2)),
//! σ_F (Eq. (1)), σ_FP (Eq. (3)) and S_F. The tooth form (Y_F, Y_S and the root geometry),
//! Y_β and the reference values of Y_δrelT, Y_RrelT and Y_X depend on the geometry and
//! material only and are prepared once per mesh; the load cycles place them between their
//! static and reference values (clause 10).

use std::borrow::Cow;

use super::life_factors::{self, pow_life};
use super::{Geometry, MeshState, Rec, Stress, resolved};
use crate::rating::iso6336_3::{self, CutterProblem, FormMethod, InternalToothForm, RootForm};
use crate::rating::{GearInput, PairInput, PairLoad, Symbol};
use crate::units::DEG_PER_RAD;

/// One gear's load-independent bending factors.
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    pub form: RootForm,
    form_note: Option<Cow<'static, str>>,
    q_s_note: Option<Cow<'static, str>>,
    sigma_flim: f64,
    y_delta_ref: f64,
    /// Y_δrelT of the static limb, with the design's Y_S where it gives one.
    y_delta_static: f64,
    y_r_ref: f64,
    y_x_ref: f64,
    y_m: f64,
}

impl Prepared {
    /// Gear `x`'s bending factors from its tooth form `form` and its reference Y_RrelT `y_r_ref`
    /// ([`y_r_rel_t_ref`]).
    pub fn new(
        p: &PairInput,
        x: &GearInput,
        form: RootForm,
        y_r_ref: f64,
        g: &Geometry,
        over: &super::Given,
        which: &str,
    ) -> Self {
        let class = x.material.iso_class;
        let y_s = resolved(over, Symbol::YS, form.y_s);
        let rho_p = iso6336_3::slip_layer_mm(class, x.material.yield_strength_mpa);
        let q_s_note = (!(1.0..8.0).contains(&form.q_s)).then(|| {
            format!("{which}: notch parameter q_s = {:.3} outside 1 <= q_s < 8, the range of Y_S (ISO 6336-3:2006 Eq. (15))", form.q_s)
                .into()
        });
        Prepared {
            form,
            form_note: form_note(&form, p.internal_form),
            q_s_note,
            sigma_flim: x.sigma_flim_mpa,
            y_delta_ref: iso6336_3::y_delta_rel_t(rho_p, form.q_s),
            y_delta_static: iso6336_3::y_delta_rel_t_static(class, y_s, x.material.yield_strength_mpa),
            y_r_ref,
            y_x_ref: iso6336_3::y_x(class, g.m_n),
            y_m: if x.alternating_bending { p.alternating_factor } else { 1.0 },
        }
    }

    /// σ_F (ISO 6336-3:2006 Eqs. (1), (2)), σ_FP (Eq. (3)) and S_F at `n` load cycles.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn rate<const G: bool>(
        &self,
        life: &life_factors::Prepared,
        g: &Geometry,
        m: &MeshState,
        load: &PairLoad,
        n: f64,
        s_min: f64,
        c: &mut Rec<'_, G>,
    ) -> Stress {
        let (y_f, y_s, limit) = self.permissible(life, n, c);
        let k = &m.loads;
        let sigma_f0 = load.f_t_n / g.b_m_n * y_f * y_s * m.y_beta; // ISO 6336-3:2006 Eq. (2)
        let sigma = sigma_f0 * k.k_a * k.k_gamma * k.k_v * k.k_f_beta * k.k_f_alpha; // Eq. (1)
        c.set(Symbol::SigmaF0Mpa, sigma_f0);
        Stress { sigma_mpa: sigma, permissible_mpa: limit / s_min, safety: limit / sigma } // Eq. (3)
    }

    /// Every note and factor of this gear's bending step but σ_F0, at `n` load cycles: Y_F and
    /// Y_S as taken (for σ_F0) and σ_FG = σ_Flim Y_ST Y_NT Y_δrelT Y_RrelT Y_X (Y_M), the limit of
    /// Eq. (3), which is what the load cycles change.
    #[inline(always)]
    pub fn permissible<const G: bool>(
        &self,
        life: &life_factors::Prepared,
        n: f64,
        c: &mut Rec<'_, G>,
    ) -> (f64, f64, f64) {
        if let Some(t) = &self.form_note {
            c.note(t.clone());
        }
        if let Some(t) = &self.q_s_note {
            c.note(t.clone());
        }
        let form = &self.form;
        c.set(Symbol::SFnMm, form.s_fn_mm);
        c.set(Symbol::HFeMm, form.h_fe_mm);
        c.set(Symbol::RhoFMm, form.rho_f_mm);
        c.set(Symbol::QS, form.q_s);
        c.set(Symbol::AlphaFenDeg, form.alpha_fen * DEG_PER_RAD);
        let y_f = c.put(Symbol::YF, form.y_f);
        let y_s = c.put(Symbol::YS, form.y_s);
        let t_f = life.bending_position(n);
        // The static value matters only below the endurance knee.
        let yd_st = if t_f < 1.0 { self.y_delta_static } else { self.y_delta_ref };
        // Limited life: each of Y_δrelT, Y_RrelT, Y_X runs log-linearly from its static to its
        // reference value (ISO 6336-3:2006 clause 10).
        let interp = |st: f64, rf: f64| st * pow_life(rf / st, t_f);
        let y_delta = c.put(Symbol::YDeltaRelT, interp(yd_st, self.y_delta_ref));
        let y_r = c.put(Symbol::YRRelT, interp(1.0, self.y_r_ref));
        let y_x = c.put(Symbol::YX, interp(1.0, self.y_x_ref));
        let y_nt = c.put(Symbol::YNT, life.y_nt(n));
        let y_st = c.put(Symbol::YST, 2.0);
        let y_m = c.put(Symbol::YM, self.y_m);
        let limit = self.sigma_flim * y_st * y_nt * y_delta * y_r * y_x * y_m;
        c.set(Symbol::SigmaFgMpa, limit);
        (y_f, y_s, limit)
    }
}

/// The reference Y_RrelT (ISO 6336-3:2006 Eqs. (44)–(49), by material class and root roughness)
/// of pinion and wheel: found once when both gears have the same class and roughness, as most
/// pairs have (the same bits: the same function of the same values).
pub(crate) fn y_r_rel_t_ref(p: &PairInput) -> [f64; 2] {
    let of = |x: &GearInput| (x.material.iso_class, x.root_rz_um);
    let first = iso6336_3::y_r_rel_t(of(&p.g1).0, of(&p.g1).1);
    if of(&p.g2) == of(&p.g1) { [first, first] } else { [first, iso6336_3::y_r_rel_t(of(&p.g2).0, of(&p.g2).1)] }
}

/// The note that says how an internal gear's tooth form was found (none for an external gear).
fn form_note(form: &RootForm, internal: InternalToothForm) -> Option<Cow<'static, str>> {
    match form.method {
        FormMethod::ExternalRack => None,
        FormMethod::InternalCutter => match internal {
            InternalToothForm::Cutter(k) => Some(
                format!(
                    "Y_F, Y_S of the internal gear from the pinion-type cutter that cuts it (z_0 = {}, x_0 = {}, ρ_a0 = {} m_n; ISO 6336-3:2006 6.3), 60° tangent: ρ_F = {:.3} mm",
                    k.teeth, k.profile_shift, k.tip_radius_coefficient, form.rho_f_mm
                )
                .into(),
            ),
            InternalToothForm::Rack => None,
        },
        FormMethod::InternalRack => Some(Cow::Borrowed(
            "Y_F, Y_S of the internal gear by the rack substitute (60° tangent, fillet radius ρ_fP of the basic rack), as the design asks",
        )),
        FormMethod::InternalRackFallback(why) => Some(
            format!(
                "the cutter cannot generate the internal gear's root as given ({}): its Y_F, Y_S by the rack substitute (60° tangent, ρ_fP of the basic rack) instead",
                match why {
                    CutterProblem::TipRounding => "its tip rounding centre lies inside its base circle",
                    CutterProblem::NoCriticalSection => "no fillet point has its tangent at 60°",
                }
            )
            .into(),
        ),
    }
}

/// Y_F, Y_S and the root geometry of gear `idx` (0 pinion, 1 wheel) of a pair, by ISO 6336-3:2006
/// method B: the 30° tangent of external gears; for an internal gear the 60° tangent of the
/// fillet its pinion-type cutter generates (or the rack substitute when asked); the load at the
/// outer point of single tooth contact.
pub fn root_form(p: &PairInput, idx: usize) -> RootForm {
    form(p, &Geometry::of(p), idx)
}

/// [`root_form`] with the mesh's geometry already found.
pub(crate) fn form(p: &PairInput, geo: &Geometry, idx: usize) -> RootForm {
    let g = if idx == 0 { &p.g1 } else { &p.g2 };
    let inv_g = &g.gear.involute;
    let (m_n, alpha_n) = (geo.m_n, geo.alpha_n);
    let rack_rho = p.rack.1 * m_n;
    if inv_g.spec.teeth > 0 {
        return iso6336_3::external(&iso6336_3::ExternalInput {
            z: f64::from(inv_g.spec.teeth),
            z_n: geo.z_n[idx],
            m_n,
            alpha_n,
            sin_cos_alpha_n: geo.sin_cos_alpha_n,
            cos_beta: geo.cos_beta,
            cos_beta_b: geo.cos_beta_b,
            x: inv_g.spec.profile_shift,
            d: inv_g.reference_diameter_mm,
            d_a: g.gear.tip_diameter_mm,
            eps_alpha: geo.eps_a,
            h_fp: p.rack.0 * m_n,
            rho_fp: rack_rho,
        });
    }
    // The ring's outer point of single contact: from its tip contact, (ε_α − 1) base
    // pitches towards its root, on the transverse line of action.
    let rb2 = 0.5 * inv_g.base_diameter_mm.abs();
    let ra2 = 0.5 * g.gear.tip_diameter_mm.abs();
    let g2 = (ra2 * ra2 - rb2 * rb2).max(0.0).sqrt();
    let i1 = &p.g1.gear.involute;
    let p_bt = std::f64::consts::PI * i1.transverse_module_mm * geo.cos_alpha_t;
    let s_d = g2 + (geo.eps_a - 1.0) * p_bt;
    let r_d = (rb2 * rb2 + s_d * s_d).sqrt();
    let r_f = 0.5 * g.gear.root_diameter_mm.abs();
    let h_f = 0.5 * (g.gear.root_diameter_mm.abs() - inv_g.reference_diameter_mm.abs());
    let rack_form =
        || iso6336_3::internal_rack(m_n, alpha_n, inv_g.normal_tooth_thickness_mm, h_f, rack_rho, r_f - r_d);
    match p.internal_form {
        InternalToothForm::Rack => rack_form(),
        InternalToothForm::Cutter(k) => {
            // The virtual spur gears of the normal section (ISO 6336-3:2006 Eqs. (7)–(9)
            // for the internal gear): the load point (ε_αn − 1) normal base pitches from
            // the tip towards the root.
            let cbb = geo.cos_beta_b;
            let scale = 1.0 / (cbb * cbb * geo.cos_beta);
            let z_n = f64::from(inv_g.spec.teeth.unsigned_abs()) * scale;
            let r_n = 0.5 * m_n * z_n;
            let r_bn = r_n * geo.sin_cos_alpha_n.1;
            let r_an = r_n - 0.5 * (inv_g.reference_diameter_mm.abs() - g.gear.tip_diameter_mm.abs());
            let eps_an = geo.eps_a / (cbb * cbb);
            let p_bn = std::f64::consts::PI * m_n * geo.sin_cos_alpha_n.1;
            let rho_en = (r_an * r_an - r_bn * r_bn).max(0.0).sqrt() + (eps_an - 1.0) * p_bn;
            let input = iso6336_3::InternalInput {
                m_n,
                alpha_n,
                z_n,
                x: inv_g.spec.profile_shift,
                s_n: inv_g.normal_tooth_thickness_mm,
                r_f: r_n + h_f,
                r_en: (r_bn * r_bn + rho_en * rho_en).sqrt(),
                z_n0: f64::from(k.teeth) * scale,
                x_0: k.profile_shift,
                rho_a0: k.tip_radius_coefficient * m_n,
            };
            iso6336_3::internal_cutter(&input)
                .unwrap_or_else(|why| RootForm { method: FormMethod::InternalRackFallback(why), ..rack_form() })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixture::spur_18_37;
    use crate::rating::{Symbol, rate_pair};
    use approx::assert_relative_eq;

    #[test]
    fn root_stress_and_permissible_stress_by_hand() {
        // The 18/37 spur pair, K_v, K_Fβ, K_Fα given (1.05, 1.2, 1.1). ISO 6336-3:2006 Eq. (2):
        // σ_F0 = F_t/(b m_n) Y_F Y_S Y_β = 5000/40 Y_F Y_S (Y_β = 1, spur); Eq. (1):
        // σ_F = σ_F0 K_A K_γ K_v K_Fβ K_Fα = σ_F0 · 1.386.
        // Y_S of Eq. (15) from the critical section: (1.2 + 0.13 L) q_s^(1/(1.21 + 2.3/L)),
        // L = s_Fn/h_Fe.
        // σ_FP (Eq. (3)) at 10^8 cycles, beyond the knee 3·10^6: Y_NT = (10^8/3·10^6)^(ln 0.85/
        // ln(10^10/3·10^6)) = 0.932157 (Table 3, normal); Y_RrelT = 1.674 − 0.529 (10 + 1)^0.1
        // = 1.001651 (Eq. (47), R_z = 10 µm); Y_X = 1 (m_n <= 5); Y_ST = 2; Y_δrelT = (1 +
        // √(ρ' χ*))/(1 + √(1.2 ρ')), χ* = (1 + 2 q_s)/5, ρ' = 0.003 mm (case-hardened).
        //
        // The critical section and Y_F worked by hand, ISO 6336-3:2006 method B for external
        // gears (m_n = 2, α_n = 20°, x = 0, d_a = m_n (z + 2), h_fP = 1.25 m_n = 2.5,
        // ρ_fP = 0.38 m_n = 0.76, no protuberance, spur so z_n = z and ε_αn = ε_α = 1.613899):
        // E = π m_n/4 − h_fP tan α_n − (1 − sin α_n) ρ_fP/cos α_n = 0.128713 mm (Eq. (6));
        // G = ρ_fP/m_n − h_fP/m_n + x = −0.87 (Eq. (7)); H = 2/z_n (π/2 − E/m_n) − π/3 (Eq. (8)):
        // −0.879815 (z 18), −0.965768 (z 37); θ = 2G/z_n tan θ − H iterated from π/6 (Eq. (9)):
        // 0.783513 rad = 44.8920° (z 18), 0.905796 rad = 51.8983° (z 37);
        // s_Fn = m_n (z_n sin(π/3 − θ) + √3 (G/cos θ − ρ_fP/m_n)) (Eq. (10)): 3.812581, 4.228421 mm;
        // ρ_F = m_n (ρ_fP/m_n + 2G²/(cos θ (z_n cos² θ − 2G))) (Eq. (11)): 1.156663, 1.069985 mm;
        // d_en = 2 √((√((d_an/2)² − (d_bn/2)²) − π d cos β cos α_n (ε_αn − 1)/z)² + (d_bn/2)²)
        // (Eq. (17)): 36.648104, 74.994975 mm; α_en = acos(d_bn/d_en) (Eq. (18)): 22.6202°, 21.9936°;
        // γ_e = (π/2 + 2x tan α_n)/z_n + inv α_n − inv α_en (Eq. (19)): 0.080294, 0.037323 rad;
        // α_Fen = α_en − γ_e (Eq. (20)): 18.0197°, 19.8552°;
        // h_Fe = m_n/2 ((cos γ_e − sin γ_e tan α_Fen) d_en/m_n − z_n cos(π/3 − θ) − G/cos θ
        // + ρ_fP/m_n) (Eq. (12)): 2.017113, 2.125306 mm;
        // Y_F = 6 (h_Fe/m_n) cos α_Fen/((s_Fn/m_n)² cos α_n) (Eq. (5)): 1.685176, 1.427724;
        // Y_S (Eq. (15)), L = 1.890118, 1.989558, q_s = 1.648095, 1.975926: 1.776199, 1.945162.
        let by_hand =
            [(3.812581, 2.017113, 1.156663, 1.685176, 1.776199), (4.228421, 2.125306, 1.069985, 1.427724, 1.945162)];
        let given = [(Symbol::KV, 1.05), (Symbol::KFBeta, 1.2), (Symbol::KFAlpha, 1.1)];
        let r = rate_pair(&spur_18_37(&given));
        for (g, (s_fn, h_fe, rho_f, y_f, y_s)) in r.gears.iter().zip(by_hand) {
            let f = &g.factors;
            assert_relative_eq!(f[Symbol::SFnMm], s_fn, epsilon = 1e-6);
            assert_relative_eq!(f[Symbol::HFeMm], h_fe, epsilon = 1e-6);
            assert_relative_eq!(f[Symbol::RhoFMm], rho_f, epsilon = 1e-6);
            assert_relative_eq!(f[Symbol::YF], y_f, epsilon = 1e-6);
            assert_relative_eq!(f[Symbol::YS], y_s, epsilon = 1e-6);
            let (y_f, y_s) = (f[Symbol::YF], f[Symbol::YS]);
            let l = f[Symbol::SFnMm] / f[Symbol::HFeMm];
            let q_s = f[Symbol::SFnMm] / (2.0 * f[Symbol::RhoFMm]);
            assert_relative_eq!(y_s, (1.2 + 0.13 * l) * q_s.powf(1.0 / (1.21 + 2.3 / l)), max_relative = 1e-12);
            assert_relative_eq!(f[Symbol::SigmaF0Mpa], 125.0 * y_f * y_s, max_relative = 1e-12);
            assert_relative_eq!(g.sigma_f_mpa, 125.0 * y_f * y_s * 1.386, max_relative = 1e-12);
            assert_relative_eq!(f[Symbol::YNT], 0.932157, epsilon = 1e-6);
            assert_relative_eq!(f[Symbol::YRRelT], 1.001651, epsilon = 1e-6);
            assert_eq!((f[Symbol::YX], f[Symbol::YST]), (1.0, 2.0));
            let chi = (1.0 + 2.0 * q_s) / 5.0;
            let y_d = (1.0 + (0.003 * chi).sqrt()) / (1.0 + (0.003f64 * 1.2).sqrt());
            assert_relative_eq!(f[Symbol::YDeltaRelT], y_d, max_relative = 1e-12);
            // fp multiplies two factors rounded to 6 decimals (up to 5.4e-7 relative each):
            // ~1.1e-6 relative, so 2e-6.
            let fp = 500.0 * 2.0 * 0.932157 * y_d * 1.001651 / 1.4;
            assert_relative_eq!(g.sigma_fp_mpa, fp, max_relative = 2e-6);
        }
    }

    #[test]
    fn the_reference_roughness_factors_found_once_are_each_gears() {
        // y_r_rel_t_ref finds Y_RrelT once when both gears have the same class and roughness:
        // each of the two is, bit for bit, its own gear's (same and different roughness, the
        // smooth range, a nitrided wheel whose formula differs; a wheel taking the pinion's value
        // where they differ fails).
        use super::y_r_rel_t_ref;
        use crate::rating::iso6336_3::y_r_rel_t;
        use crate::rating::materials::catalogue;
        let nitrided: &'static crate::rating::materials::Material =
            Box::leak(Box::new(catalogue(&[]).into_iter().find(|m| m.name == "42CrMo nitrided").unwrap()));
        for (rz1, rz2) in [(10.0, 10.0), (10.0, 3.0), (0.5, 0.5), (0.5, 20.0), (60.0, 40.0)] {
            for wheel_nitrided in [false, true] {
                let mut p = spur_18_37(&[]);
                (p.g1.root_rz_um, p.g2.root_rz_um) = (rz1, rz2);
                if wheel_nitrided {
                    p.g2.material = nitrided;
                }
                let want = [
                    y_r_rel_t(p.g1.material.iso_class, rz1).to_bits(),
                    y_r_rel_t(p.g2.material.iso_class, rz2).to_bits(),
                ];
                assert_eq!(y_r_rel_t_ref(&p).map(f64::to_bits), want, "{rz1} {rz2} {wheel_nitrided}");
            }
        }
    }

    #[test]
    fn limited_life_runs_between_the_static_and_reference_values() {
        // 10^5 cycles on the case-hardened bending curve (static limb to 10^3, knee 3·10^6,
        // ISO 6336-3:2006 Table 3): t_F = ln(10^5/10^3)/ln(3·10^6/10^3) = 0.575188; Y_RrelT runs
        // from 1 to 1.001651: 1.001651^0.575188 = 1.000949; Y_NT = 2.5^(ln(3·10^6/10^5)/ln 3000)
        // = 2.5^0.424811 = 1.475875 (clause 10 and Table 3).
        let mut p = spur_18_37(&[]);
        (p.g1.load_cycles, p.g2.load_cycles) = (1e5, 1e5);
        let r = rate_pair(&p);
        let f = &r.gears[0].factors;
        assert_relative_eq!(f[Symbol::YRRelT], 1.000949, epsilon = 1e-6);
        assert_relative_eq!(f[Symbol::YNT], 1.475875, epsilon = 1e-6);
    }
}
