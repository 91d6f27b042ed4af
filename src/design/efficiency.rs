//! `[efficiency]`: how the mesh power loss finds its mean coefficient of friction (given, or
//! Niemann's from the oil's viscosity and the flank roughness).

use serde::Serialize;

use super::reader::{Range, Section};

/// The `[efficiency]` inputs; None takes the documented default (with a note).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EfficiencySpec {
    /// μ_m given.
    pub friction_coefficient: Option<f64>,
    /// η_oil at the operating temperature, mPa·s.
    pub oil_dynamic_viscosity_mpa_s: Option<f64>,
    /// R_a of the flanks, µm.
    pub flank_roughness_ra_um: Option<f64>,
}

/// Reads `[efficiency]`.
pub fn read(t: &Section) -> EfficiencySpec {
    let s = EfficiencySpec {
        friction_coefficient: t.f64_opt("friction_coefficient", Range::gt_le(0.001, 0.3)),
        oil_dynamic_viscosity_mpa_s: t.f64_opt("oil_dynamic_viscosity_mpa_s", Range::gt_le(0.5, 5000.0)),
        flank_roughness_ra_um: t.f64_opt("flank_roughness_ra_um", Range::gt_le(0.0, 10.0)),
    };
    t.finish();
    s
}

impl EfficiencySpec {
    /// R_a of the flanks, µm: given, or R_z / 6 (the ratio ISO/TR 13989-1:2000 takes when only
    /// R_z is known), without the note [`EfficiencySpec::inputs`] writes for the default.
    pub fn ra_um(&self, rz_um: f64) -> f64 {
        self.flank_roughness_ra_um.unwrap_or(rz_um / 6.0)
    }

    /// The friction inputs, with notes for the defaults: η_oil from ν40 at 880 kg/m³ (the oil at
    /// 40 °C, which overstates the loss of a warmer oil), R_a = R_z / 6 (the ratio ISO/TR
    /// 13989-1:2000 takes when only R_z is known).
    pub fn inputs(&self, nu40_mm2_s: f64, rz_um: f64) -> (super::model::FrictionInputs, Vec<String>) {
        let mut notes = Vec::new();
        let eta = self.oil_dynamic_viscosity_mpa_s.unwrap_or_else(|| {
            let e = 0.88 * nu40_mm2_s;
            if self.friction_coefficient.is_none() {
                notes.push(format!("efficiency: η_oil = {e:.1} mPa·s from ν40 = {nu40_mm2_s} mm²/s at 880 kg/m³, the oil at 40 °C; give efficiency.oil_dynamic_viscosity_mpa_s at the operating temperature"));
            }
            e
        });
        if self.flank_roughness_ra_um.is_none() && self.friction_coefficient.is_none() {
            notes.push(format!(
                "efficiency: R_a = R_z/6 = {:.2} µm (ISO/TR 13989-1:2000); give efficiency.flank_roughness_ra_um",
                rz_um / 6.0
            ));
        }
        let ra = self.ra_um(rz_um);
        (
            super::model::FrictionInputs {
                friction_coefficient: self.friction_coefficient,
                oil_dynamic_viscosity_mpa_s: eta,
                flank_roughness_ra_um: ra,
            },
            notes,
        )
    }
}
