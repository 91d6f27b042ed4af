//! The rating inputs of a gear-pair design (`[design] kind = "gear_pair"`): its two cut gears and
//! mesh (ISO 21771:2007), and the rating of one load point, so that the plain rating and the
//! duty's spectrum bins rate the pair the same way.

use crate::design::PairScope;
use crate::design::pair::PairDesign;
use crate::gears::involute::{GearSpec, Involute};
use crate::gears::mesh::{CutGear, Mesh, rack_root_form_diameter_mm, working_pressure_angle};
use crate::rating::{Dynamics, GearInput, Overrides, PairInput, PairRating, rate_pair};
use crate::units::DEG_PER_RAD;

/// The pair's cut gears and their mesh.
#[derive(Debug, Clone)]
pub struct PairGeometry {
    /// Pinion.
    pub g1: CutGear,
    /// Wheel (negative teeth when internal).
    pub g2: CutGear,
    /// The mesh.
    pub mesh: Mesh,
    /// Tip shortening k m_n applied to the external tips the design did not give, mm (<= 0).
    pub tip_shortening_mm: f64,
}

/// The cut gears and mesh of a pair design. Tips the design does not give follow from the
/// basic rack, shortened for an external pair with Σx > 0 by k m_n, k = (a_w − a)/m_n − Σx
/// (DIN 3960:1987 3.6.5, as the planetary stage's external mesh), so that the bottom clearance
/// of the basic rack is kept at the working centre distance.
pub fn geometry(d: &PairDesign) -> PairGeometry {
    let m = d.normal_module_mm;
    let rack = &d.basic_rack;
    let spec = |teeth: i32, x: f64| GearSpec {
        teeth,
        normal_module_mm: m,
        normal_pressure_angle_deg: d.normal_pressure_angle_deg,
        helix_angle_deg: d.helix_angle_deg,
        profile_shift: x,
    };
    let z2 = if d.internal_wheel { -(d.wheel_teeth as i32) } else { d.wheel_teeth as i32 };
    let i1 = Involute::new(spec(d.pinion_teeth as i32, d.profile_shift_pinion));
    let i2 = Involute::new(spec(z2, d.profile_shift_wheel));
    let x_sum = d.profile_shift_pinion + d.profile_shift_wheel;
    let k = if d.tip_shortening && !d.internal_wheel {
        let alpha_n = d.normal_pressure_angle_deg / DEG_PER_RAD;
        let alpha_w = working_pressure_angle(i1.spec.teeth, i2.spec.teeth, i1.alpha_t(), alpha_n, x_sum);
        let a = 0.5 * i1.transverse_module_mm * f64::from(i1.spec.teeth + i2.spec.teeth);
        let a_w = a * i1.alpha_t().cos() / alpha_w.cos(); // ISO 21771 Eq. (113)
        ((a_w - a) / m - x_sum).min(0.0)
    } else {
        0.0
    };
    let cut = |inv: Involute, tip: Option<f64>, b: f64| {
        let teeth = inv.spec.teeth;
        let x = inv.spec.profile_shift;
        let sign = if teeth < 0 { -1.0 } else { 1.0 };
        let shortening = if teeth > 0 { k } else { 0.0 };
        CutGear {
            involute: inv,
            tip_diameter_mm: tip
                .map_or(inv.reference_diameter_mm + 2.0 * m * (rack.addendum_coefficient + x + shortening), |t| {
                    sign * t
                }),
            root_diameter_mm: inv.reference_diameter_mm - 2.0 * m * (rack.dedendum_coefficient - x),
            root_form_diameter_mm: (teeth > 0).then(|| {
                rack_root_form_diameter_mm(&inv, rack.dedendum_coefficient * m, rack.root_radius_coefficient * m)
            }),
            face_width_mm: b,
        }
    };
    let g1 = cut(i1, d.pinion_tip_diameter_mm, d.gears[0].face_width_mm);
    let g2 = cut(i2, d.wheel_tip_diameter_mm, d.gears[1].face_width_mm);
    let mesh = Mesh::new(&g1, &g2);
    PairGeometry { g1, g2, mesh, tip_shortening_mm: k * m }
}

/// One load point of a pair.
#[derive(Debug, Clone, Copy)]
pub struct LoadPoint {
    /// Pinion torque, N·m.
    pub torque_nm: f64,
    /// Pinion speed, 1/min.
    pub speed_rpm: f64,
    /// Load cycles of pinion and wheel.
    pub cycles: [f64; 2],
    /// K_A.
    pub k_a: f64,
    /// Beyond the endurance knee.
    pub beyond: crate::rating::life::BeyondEndurance,
}

/// Rates one load point of the pair, with the overrides of the mesh factors (`mesh_overrides`:
/// the design's `[rating.overrides.mesh]` unless a spectrum bin adds its own K_Hβ). ISO 6336
/// calls the gear with fewer teeth the pinion (c_th of ISO 6336-1:2006 Eq. (64), Z_B of
/// ISO 6336-2:2006 Eq. (14), u >= 1): an external pair whose driving "pinion" is the larger gear
/// is rated with its roles exchanged, and the results are given back in the design's order. The
/// tangential force is the same on both reference circles.
pub fn rate(d: &PairDesign, geo: &PairGeometry, at: LoadPoint, mesh_overrides: &Overrides) -> PairRating {
    let none = Overrides::new();
    let (input, swapped) = input(d, geo, at, mesh_overrides, &none);
    let mut r = rate_pair(&input);
    if swapped {
        // Its gears and notes are no longer in the prepared mesh's order (review-11 R2).
        r.again.rerate = false;
        r.gears.swap(0, 1);
        r.notes.insert(
            0,
            format!(
                "the wheel ({} teeth) has fewer teeth than the driving pinion ({}): it is the pinion of ISO 6336 (c_th, Z_B, u = {:.4}); results are listed in the design's order",
                d.wheel_teeth,
                d.pinion_teeth,
                f64::from(d.pinion_teeth) / f64::from(d.wheel_teeth)
            )
            .into(),
        );
    }
    r
}

/// The rating input of one load point of the pair (see [`rate`]) and whether its gears are
/// exchanged (the design's wheel has fewer teeth and is ISO 6336's pinion). `none` stands in for
/// a gear whose overrides the design does not give.
pub fn input<'a>(
    d: &'a PairDesign,
    geo: &PairGeometry,
    at: LoadPoint,
    mesh_overrides: &'a Overrides,
    none: &'a Overrides,
) -> (PairInput<'a>, bool) {
    let LoadPoint { torque_nm, speed_rpm, cycles, k_a, beyond } = at;
    let rack = &d.basic_rack;
    let q = d.quality.index();
    let over = |k: PairScope| d.overrides.get(&k).unwrap_or(none);
    let gi = |gear, pinion: bool, cycles| {
        let mat = if pinion { &d.pinion_material } else { &d.wheel_material };
        let own = &d.gears[usize::from(!pinion)];
        GearInput {
            gear,
            material: mat,
            sigma_hlim_mpa: mat.sigma_hlim_mpa[q],
            sigma_flim_mpa: mat.sigma_flim_mpa[q],
            accuracy_grade: own.accuracy_grade,
            flank_rz_um: own.flank_roughness_rz_um,
            root_rz_um: own.root_roughness_rz_um,
            load_cycles: cycles,
            alternating_bending: false,
            overrides: over(if pinion { PairScope::Pinion } else { PairScope::Wheel }),
            blank: own.blank,
            tolerances: own.tolerances,
        }
    };
    let (g1, g2) = (geo.g1, geo.g2);
    let swapped = !d.internal_wheel && d.wheel_teeth < d.pinion_teeth;
    let f_t = crate::units::tangential_force_n(torque_nm, g1.involute.reference_diameter_mm);
    let (small, large, n_small) = if swapped {
        let n_wheel = speed_rpm * f64::from(d.pinion_teeth) / f64::from(d.wheel_teeth);
        (gi(g2, false, cycles[1]), gi(g1, true, cycles[0]), n_wheel)
    } else {
        (gi(g1, true, cycles[0]), gi(g2, false, cycles[1]), speed_rpm)
    };
    let rated_mesh = if swapped { Mesh::new(&g2, &g1) } else { geo.mesh.clone() };
    let input = PairInput {
        g1: small,
        g2: large,
        mesh: rated_mesh,
        f_t_n: f_t,
        n1_rpm: n_small,
        k_a,
        k_gamma: 1.0,
        dynamics: Dynamics::Parallel,
        nu40_mm2_s: d.lubricant_viscosity_40c_mm2_s,
        tip_relief_um: d.tip_relief_um,
        misalignment_um: d.misalignment_um,
        rack: (rack.dedendum_coefficient, rack.root_radius_coefficient),
        internal_form: d.internal_form,
        s_min: d.min_safety,
        beyond,
        alternating_factor: crate::units::IDLER_BENDING_FACTOR,
        overrides: mesh_overrides,
        root_forms: None,
    };
    (input, swapped)
}
