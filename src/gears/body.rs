//! Mass and mass moment of inertia of a gear from its blank: the toothed rim taken as an annulus
//! out to the mean of tip and root diameter d_m = (d_a + d_f)/2 (the teeth fill about half the
//! tooth height, as ISO 6336-1:2006 Eq. (30) takes them for the dynamic mass), a web of
//! thickness b_s = (b_s/b) b between the rim's inner diameter d_f − 2 s_R and the bore when the
//! blank is webbed, and for an internal gear the ring between |d_m| and its outer diameter.
//! m = ρ π/4 Σ (D² − d²) w and J = ρ π/32 Σ (D⁴ − d⁴) w over the annuli (outer D, inner d,
//! width w).

use serde::Serialize;

use crate::gears::mesh::CutGear;
use crate::ids::RatedGear;
use crate::units::MM_PER_M;

/// The blank as the design gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BlankShape {
    /// Bore d_i (external gears), mm; 0 for a solid disc.
    pub bore_diameter_mm: f64,
    /// Web thickness ratio b_s/b; None for a solid blank.
    pub web_ratio: Option<f64>,
    /// Rim thickness s_R / m_n; None for a solid blank.
    pub rim_modules: Option<f64>,
    /// Outer diameter of an internal gear's rim, mm.
    pub outer_diameter_mm: Option<f64>,
}

/// One gear's mass and inertia.
#[derive(Debug, Clone, Serialize)]
pub struct Body {
    /// The gear.
    pub gear: RatedGear,
    /// m, kg.
    pub mass_kg: f64,
    /// J about the gear's axis, kg·m².
    pub moment_of_inertia_kgm2: f64,
    /// How the blank was modelled.
    pub model: String,
}

/// (mass kg, inertia kg·m²) of annuli (outer mm, inner mm, width mm) of density `rho` kg/m³.
fn annuli(parts: &[(f64, f64, f64)], rho_kg_m3: f64) -> (f64, f64) {
    let rho = rho_kg_m3 / MM_PER_M.powi(3); // kg/mm³
    let q = std::f64::consts::PI / 4.0;
    parts.iter().filter(|(o, i, w)| o > i && *w > 0.0).fold((0.0, 0.0), |(m, j), (o, i, w)| {
        let mass = rho * q * (o * o - i * i) * w;
        (m + mass, j + mass * (o * o + i * i) / 8.0 / MM_PER_M.powi(2))
    })
}

/// The body of gear `name` cut as `g`, blank `b`, density `rho_kg_m3`; the note says what was
/// assumed.
pub fn body(name: RatedGear, g: &CutGear, b: &BlankShape, rho_kg_m3: f64) -> (Body, Option<String>) {
    let d_m = 0.5 * (g.tip_diameter_mm.abs() + g.root_diameter_mm.abs());
    let w = g.face_width_mm;
    let m_n = g.involute.spec.normal_module_mm;
    let mut note = None;
    let (parts, model) = if g.involute.spec.teeth < 0 {
        let outer = match b.outer_diameter_mm {
            Some(o) => o,
            None => {
                let rim = crate::gears::stage::MIN_RIM_MODULES;
                let o = g.root_diameter_mm.abs() + 2.0 * rim * m_n;
                note = Some(format!(
                    "{name}: no outer diameter given: the mass takes a rim of {rim} m_n beyond the root, D_o = {o:.1} mm (where the design kind has it, give the ring's outer_diameter_mm)"
                ));
                o
            }
        };
        (vec![(outer, d_m, w)], format!("ring from d_m = {d_m:.1} to D_o = {outer:.1} mm"))
    } else {
        let bore = b.bore_diameter_mm;
        match (b.web_ratio, b.rim_modules) {
            (Some(web), Some(rim)) => {
                let rim_inner = g.root_diameter_mm - 2.0 * rim * m_n;
                if bore > rim_inner {
                    note = Some(format!(
                        "{name}: the bore {bore:.1} mm lies outside the rim's inner diameter d_f − 2 s_R = {rim_inner:.1} mm: the mass takes the rim down to the bore (no web)"
                    ));
                }
                let d_r = rim_inner.max(bore);
                (
                    vec![(d_m, d_r, w), (d_r, bore, web * w)],
                    format!("rim d_m = {d_m:.1} to {d_r:.1} mm, web b_s = {:.1} mm to the bore {bore:.1} mm", web * w),
                )
            }
            _ => (vec![(d_m, bore, w)], format!("solid from d_m = {d_m:.1} mm to the bore {bore:.1} mm")),
        }
    };
    let (mass_kg, moment_of_inertia_kgm2) = annuli(&parts, rho_kg_m3);
    (Body { gear: name, mass_kg, moment_of_inertia_kgm2, model }, note)
}

/// The bore of an external gear must stay inside its root circle: at or beyond d_f the blank has
/// no material under the teeth, and the rating's gear masses (ISO 6336-1:2006 Eq. (30), the
/// (1 − q⁴) of the bore) and this module's masses stop being physical. `key` is the dotted design
/// key of the bore; the message names it, the value and the root diameter. A webbed blank whose
/// bore lies inside the rim's inner diameter d_f − 2 s_R but outside the root is accepted with a
/// thinner rim (the note of [`body`]).
pub(crate) fn bore_problem(key: &str, g: &CutGear, bore_mm: f64) -> Option<String> {
    if g.involute.spec.teeth < 0 || bore_mm <= 0.0 {
        return None;
    }
    let d_f = g.root_diameter_mm;
    (bore_mm >= d_f).then(|| {
        format!(
            "{key} = {bore_mm} mm lies at or beyond the root diameter d_f = {d_f:.3} mm: the gear has no rim under its teeth; give a bore below {d_f:.3} mm (below d_f − 2 s_R for the rim a rating's C_R assumes)"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gears::involute::{GearSpec, Involute};
    use approx::assert_relative_eq;

    fn cut(z: i32, x: f64, d_a: f64, d_f: f64) -> CutGear {
        let involute = Involute::new(GearSpec {
            teeth: z,
            normal_module_mm: 14.0,
            normal_pressure_angle_deg: 20.0,
            helix_angle_deg: 10.0,
            profile_shift: x,
        });
        CutGear {
            involute,
            tip_diameter_mm: d_a,
            root_diameter_mm: d_f,
            root_form_diameter_mm: None,
            face_width_mm: 360.0,
        }
    }

    #[test]
    fn mass_and_inertia_of_the_commercial_report() {
        // kisssoft-helical-pair-24-95.toml [additional]: 200.473 / 971.249 kg, 3.87681 / 399.02862 kg·m²,
        // ρ = 7830 kg/m³ (the report's material). Solid from d_m to the bore, by hand:
        // pinion d_m = (380.747 + 319.623)/2 = 350.185, bore 179.10:
        //   m = 7.83e-6 · π/4 · (122629.5 − 32076.8) · 360 = 200.47 kg; J = m (d_m² + d_i²)/8 = 3.8768 kg·m².
        let p = cut(24, 0.48, 380.747, 319.623);
        let w = cut(95, 0.6691, 1395.376, 1334.252);
        let solid = |bore: f64| BlankShape {
            bore_diameter_mm: bore,
            web_ratio: None,
            rim_modules: None,
            outer_diameter_mm: None,
        };
        let (bp, _) = body(RatedGear::Pinion, &p, &solid(179.10), 7830.0);
        let (bw, _) = body(RatedGear::Wheel, &w, &solid(1193.32), 7830.0);
        assert_relative_eq!(bp.mass_kg, 200.473, max_relative = 5e-4);
        assert_relative_eq!(bw.mass_kg, 971.249, max_relative = 5e-4);
        assert_relative_eq!(bp.moment_of_inertia_kgm2, 3.87681, max_relative = 5e-4);
        assert_relative_eq!(bw.moment_of_inertia_kgm2, 399.02862, max_relative = 5e-4);
        // Webbed (b_s/b = 0.25, s_R = 5 m_n): the rim's inner diameter 319.623 − 140 = 179.623 lies
        // 0.52 mm outside the bore, so the web removes 0.75 · 360 mm of a 0.26 mm annulus:
        // 7.83e-6 · π/4 · (179.623² − 179.1²) · 270 = 0.311 kg (0.16 %).
        let webbed = BlankShape { web_ratio: Some(0.25), rim_modules: Some(5.0), ..solid(179.10) };
        let (bp2, _) = body(RatedGear::Pinion, &p, &webbed, 7830.0);
        assert_relative_eq!(
            bp.mass_kg - bp2.mass_kg,
            7.83e-6 * std::f64::consts::FRAC_PI_4 * (179.623f64.powi(2) - 179.1f64.powi(2)) * 270.0,
            max_relative = 1e-9
        );
    }

    #[test]
    fn a_bore_at_the_root_is_refused_with_its_key_value_and_root() {
        // The pinion's d_f = 319.623 mm: a bore of 319.623 or more has no rim; 319 mm is accepted.
        let p = cut(24, 0.48, 380.747, 319.623);
        let msg = bore_problem("pinion.bore_diameter_mm", &p, 330.0).unwrap();
        assert!(msg.contains("pinion.bore_diameter_mm = 330 mm"), "{msg}");
        assert!(msg.contains("d_f = 319.623 mm"), "{msg}");
        assert!(bore_problem("pinion.bore_diameter_mm", &p, 319.623).is_some());
        assert!(bore_problem("pinion.bore_diameter_mm", &p, 319.0).is_none());
        assert!(bore_problem("pinion.bore_diameter_mm", &p, 0.0).is_none());
        // An internal gear has no bore.
        let r = cut(-95, 0.0, -1320.0, -1409.628);
        assert!(bore_problem("ring.bore_diameter_mm", &r, 5000.0).is_none());
        // A webbed blank with the bore between d_f − 2 s_R = 179.623 and d_f is modelled with a
        // thinner rim and says so.
        let webbed = BlankShape {
            bore_diameter_mm: 250.0,
            web_ratio: Some(0.25),
            rim_modules: Some(5.0),
            outer_diameter_mm: None,
        };
        let (_, note) = body(RatedGear::Pinion, &p, &webbed, 7830.0);
        assert!(note.unwrap().contains("outside the rim's inner diameter"));
    }

    #[test]
    fn internal_ring_by_hand() {
        // Ring z = −95 (|d_a| = 1320, |d_f| = 1409.628, b = 360) with an outer diameter 1600:
        // d_m = 1364.814, d_m² = 1862717.3; m = 7.83e-6 · π/4 · (2560000 − 1862717.3) · 360 = 1543.70 kg;
        // J = m (1.6² + 1.364814²)/8 = 1543.70 · 4.422717/8 = 853.42 kg·m².
        let r = cut(-95, 0.0, -1320.0, -1409.628);
        let shape =
            BlankShape { bore_diameter_mm: 0.0, web_ratio: None, rim_modules: None, outer_diameter_mm: Some(1600.0) };
        let (b, note) = body(crate::ids::GearId::Ring.into(), &r, &shape, 7830.0);
        assert_relative_eq!(b.mass_kg, 1543.70, max_relative = 1e-5);
        assert_relative_eq!(b.moment_of_inertia_kgm2, 853.42, max_relative = 1e-5);
        assert!(note.is_none());
        let (_, note) =
            body(crate::ids::GearId::Ring.into(), &r, &BlankShape { outer_diameter_mm: None, ..shape }, 7830.0);
        assert!(note.unwrap().contains("outer_diameter_mm"));
    }
}
