//! Involute cylindrical gear geometry of one gear, ISO 21771:2007.
//!
//! Internal gears follow ISO 21771's sign convention: the number of teeth z and every diameter
//! are negative, and the same formulas then hold for both kinds. A positive profile shift x
//! thickens the teeth of either kind (for an internal gear it moves the profile towards the
//! axis). Results keep the signs; reports show magnitudes.

use serde::Serialize;

use crate::units::DEG_PER_RAD;

/// inv α = tan α − α (ISO 21771, 4.3).
pub fn inv(alpha: f64) -> f64 {
    alpha.tan() - alpha
}

/// The angle α in [0, π/2) whose involute is `value` (Newton's method on tan α − α).
pub fn inv_inverse(value: f64) -> f64 {
    if value <= 0.0 {
        return 0.0;
    }
    // Start from the series inversion α ≈ (3 v)^(1/3), good for small angles.
    let mut a = (3.0 * value).cbrt().min(1.5);
    for _ in 0..60 {
        let f = inv(a) - value;
        let df = a.tan().powi(2); // d(tan a − a)/da = tan² a
        if df <= 0.0 {
            break;
        }
        let step = f / df;
        a = (a - step).clamp(1e-12, std::f64::consts::FRAC_PI_2 - 1e-6);
        if step.abs() < 1e-16 {
            break;
        }
    }
    a
}

/// Inputs that define one gear's involute.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GearSpec {
    /// z; negative for an internal gear.
    pub teeth: i32,
    /// m_n.
    pub normal_module_mm: f64,
    /// α_n.
    pub normal_pressure_angle_deg: f64,
    /// β (magnitude; the hand does not change the geometry).
    pub helix_angle_deg: f64,
    /// x.
    pub profile_shift: f64,
}

/// One gear's geometry at its reference circle (ISO 21771, clause 4 and 5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Involute {
    /// The inputs.
    pub spec: GearSpec,
    /// m_t = m_n / cos β, Eq. (ISO 21771 4.7).
    pub transverse_module_mm: f64,
    /// α_t = atan(tan α_n / cos β).
    pub transverse_pressure_angle_deg: f64,
    /// β_b = atan(tan β cos α_t).
    pub base_helix_angle_deg: f64,
    /// d = z m_t (negative for an internal gear).
    pub reference_diameter_mm: f64,
    /// d_b = d cos α_t.
    pub base_diameter_mm: f64,
    /// inv α_t.
    pub inv_transverse_pressure_angle: f64,
    /// s_t = m_t (π/2 + 2 x tan α_n).
    pub transverse_tooth_thickness_mm: f64,
    /// e_t = π m_t − s_t.
    pub transverse_space_width_mm: f64,
    /// s_n = s_t cos β.
    pub normal_tooth_thickness_mm: f64,
    /// e_n = e_t cos β.
    pub normal_space_width_mm: f64,
}

/// Geometry at a diameter d_y.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct AtDiameter {
    /// d_y (same sign as d).
    pub diameter_mm: f64,
    /// α_yt = acos(d_b / d_y).
    pub pressure_angle_deg: f64,
    /// s_yt = d_y (s_t / d + inv α_t − inv α_yt).
    pub transverse_thickness_mm: f64,
    /// ρ_y = r_b tan α_yt (magnitude).
    pub radius_of_curvature_mm: f64,
    /// β_y = atan(tan β d_y / d).
    pub helix_angle_deg: f64,
}

impl Involute {
    /// Computes the reference-circle geometry (ISO 21771:2007, 4.2–4.3 and 5.1–5.2).
    pub fn new(spec: GearSpec) -> Self {
        let beta = (spec.helix_angle_deg / DEG_PER_RAD).abs();
        let alpha_n = spec.normal_pressure_angle_deg / DEG_PER_RAD;
        let m_t = spec.normal_module_mm / beta.cos(); // ISO 21771 Eq. (4)
        let alpha_t = (alpha_n.tan() / beta.cos()).atan(); // ISO 21771 Eq. (3)
        let beta_b = (beta.tan() * alpha_t.cos()).atan(); // ISO 21771 Eq. (11)
        let d = f64::from(spec.teeth) * m_t; // ISO 21771 Eq. (5)
        let s_t = m_t * (std::f64::consts::FRAC_PI_2 + 2.0 * spec.profile_shift * alpha_n.tan()); // ISO 21771 Eq. (61)
        let e_t = std::f64::consts::PI * m_t - s_t;
        Involute {
            spec,
            transverse_module_mm: m_t,
            transverse_pressure_angle_deg: alpha_t * DEG_PER_RAD,
            base_helix_angle_deg: beta_b * DEG_PER_RAD,
            reference_diameter_mm: d,
            base_diameter_mm: d * alpha_t.cos(), // ISO 21771 Eq. (10)
            inv_transverse_pressure_angle: inv(alpha_t),
            transverse_tooth_thickness_mm: s_t,
            transverse_space_width_mm: e_t,
            normal_tooth_thickness_mm: s_t * beta.cos(),
            normal_space_width_mm: e_t * beta.cos(),
        }
    }

    /// α_t in radians.
    pub fn alpha_t(&self) -> f64 {
        self.transverse_pressure_angle_deg / DEG_PER_RAD
    }

    /// β in radians.
    pub fn beta(&self) -> f64 {
        self.spec.helix_angle_deg.abs() / DEG_PER_RAD
    }

    /// Geometry at diameter `d_y` (same sign as d; |d_y| >= |d_b|), ISO 21771 5.3.
    pub fn at(&self, d_y: f64) -> AtDiameter {
        let d = self.reference_diameter_mm;
        let cos_a = (self.base_diameter_mm / d_y).clamp(-1.0, 1.0);
        let alpha_y = cos_a.acos();
        let s_y = d_y * (self.transverse_tooth_thickness_mm / d + self.inv_transverse_pressure_angle - inv(alpha_y)); // ISO 21771 Eq. (63)
        AtDiameter {
            diameter_mm: d_y,
            pressure_angle_deg: alpha_y * DEG_PER_RAD,
            transverse_thickness_mm: s_y,
            radius_of_curvature_mm: 0.5 * self.base_diameter_mm.abs() * alpha_y.tan(),
            helix_angle_deg: (self.beta().tan() * d_y / d).atan() * DEG_PER_RAD,
        }
    }

    /// Virtual number of teeth z_n = z / (cos² β_b cos β) (ISO 21771 Eq. (13)).
    pub fn virtual_teeth(&self) -> f64 {
        let bb = self.base_helix_angle_deg / DEG_PER_RAD;
        self.virtual_teeth_with(bb.cos(), self.beta().cos())
    }

    /// [`Involute::virtual_teeth`] with cos β_b and cos β already found (the same bits).
    pub fn virtual_teeth_with(&self, cos_beta_b: f64, cos_beta: f64) -> f64 {
        f64::from(self.spec.teeth) / (cos_beta_b.powi(2) * cos_beta)
    }

    /// Base tangent length W_k over k teeth and the span count k, for an external gear
    /// (ISO 21771 Eqs. (92), (94)): W_k = m_n cos α_n [π (k − 0.5) + 2 x tan α_n + z inv α_t].
    pub(crate) fn base_tangent_length(&self) -> Option<(u32, f64)> {
        if self.spec.teeth <= 0 {
            return None;
        }
        let alpha_n = self.spec.normal_pressure_angle_deg / DEG_PER_RAD;
        let z = f64::from(self.spec.teeth);
        let x = self.spec.profile_shift;
        // Span count for contact near mid-tooth height: the measuring line touches the flanks
        // at the diameter d + 2 x m_n (ISO 21771 5.4.1).
        let d_m = (self.reference_diameter_mm + 2.0 * x * self.spec.normal_module_mm).abs();
        let cos_am = (self.base_diameter_mm / d_m).clamp(-1.0, 1.0);
        let alpha_mt = cos_am.acos();
        let bb = self.base_helix_angle_deg / DEG_PER_RAD;
        let k_real = z / std::f64::consts::PI
            * (alpha_mt.tan() / bb.cos().powi(2) - 2.0 * x * alpha_n.tan() / z - self.inv_transverse_pressure_angle)
            + 0.5;
        let k = k_real.round().max(1.0) as u32;
        let w = self.spec.normal_module_mm
            * alpha_n.cos()
            * (std::f64::consts::PI * (f64::from(k) - 0.5)
                + 2.0 * x * alpha_n.tan()
                + z * self.inv_transverse_pressure_angle);
        Some((k, w))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn involute_and_its_inverse() {
        // inv 20° = tan 20° − 20° π/180 = 0.36397023 − 0.34906585 = 0.01490438
        assert_relative_eq!(inv(20f64.to_radians()), 0.014_904_383_867_336_446, max_relative = 1e-12);
        for deg in [1.0f64, 10.0, 20.0, 35.0, 60.0, 80.0] {
            assert_relative_eq!(inv_inverse(inv(deg.to_radians())), deg.to_radians(), max_relative = 1e-12);
        }
    }

    #[test]
    fn paper_sun_gear_reference_diameter() {
        // Section 3.3.1: z = 17, m_n = 2.5, β = 15.3589°: d = 17 · 2.5/cos β = 44.0741 and
        // d_b = d cos(atan(tan 20°/cos β)) = 41.2345; Table 7 prints 44.074 and 41.234.
        let g = Involute::new(GearSpec {
            teeth: 17,
            normal_module_mm: 2.5,
            normal_pressure_angle_deg: 20.0,
            helix_angle_deg: 15.3589,
            profile_shift: 0.0,
        });
        assert_relative_eq!(g.reference_diameter_mm, 44.0741, epsilon = 1e-4);
        assert_relative_eq!(g.base_diameter_mm, 41.2345, epsilon = 1e-4);
    }

    #[test]
    fn spur_base_tangent_length_by_hand() {
        // Spur z = 20, m = 2, x = 0: k = 20·20/180 + 0.5 = 2.72 → 3;
        // W_3 = 2 cos 20° (2.5 π + 20 inv 20°) = 1.879385 · (7.853982 + 0.298088) = 15.3209 mm.
        let g = Involute::new(GearSpec {
            teeth: 20,
            normal_module_mm: 2.0,
            normal_pressure_angle_deg: 20.0,
            helix_angle_deg: 0.0,
            profile_shift: 0.0,
        });
        let (k, w) = g.base_tangent_length().unwrap();
        assert_eq!(k, 3);
        assert_relative_eq!(w, 15.3209, epsilon = 1e-4);
    }
}
