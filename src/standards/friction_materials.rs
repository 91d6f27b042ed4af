//! Friction materials of the EM clutches and brake (`standards/friction_materials.toml`:
//! Shigley's Table 16-3 and generic design values, each column's source in the file).

use serde::{Deserialize, Serialize};

use super::fit_tables::{TableError, from_toml};

/// A friction material row of `standards/friction_materials.toml`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionMaterial {
    /// Name.
    pub name: String,
    /// `dry` or `wet`.
    pub lubrication: String,
    /// μ when slipping.
    pub mu_dynamic: f64,
    /// μ when holding.
    pub mu_static: f64,
    /// p_max, N/mm².
    pub max_pressure_mpa: f64,
    /// Continuous temperature limit, °C.
    pub max_temperature_c: f64,
    /// Highest sliding speed, m/s.
    pub max_sliding_speed_m_s: f64,
    /// p·v limit at engagement, N/mm² · m/s.
    pub pv_limit_mpa_m_s: f64,
    /// Permissible energy of one engagement per mm² of face, J/mm².
    pub energy_per_area_j_mm2: f64,
    /// Permissible friction power while slipping, per mm² of all faces, W/mm².
    pub slip_power_per_area_w_mm2: f64,
    /// Permissible friction power averaged over an hour, per mm² of all faces, W/mm².
    pub mean_power_per_area_w_mm2: f64,
    /// Worn volume per joule, mm³/J (0: unknown).
    pub wear_rate_mm3_per_j: f64,
    /// Specific heat of the plates, J/(kg K).
    pub specific_heat_j_kgk: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    material: Vec<FrictionMaterial>,
}

/// The bundled friction materials.
pub const FRICTION_TOML: &str = include_str!("../../standards/friction_materials.toml");
/// Parses a friction material file (unknown fields refused; `path` names it in the message).
pub fn parse(path: &str, text: &str) -> Result<Vec<FrictionMaterial>, TableError> {
    from_toml::<MaterialFile>(path, text).map(|f| f.material)
}

/// The friction materials, parsed once (build.rs runs the same parse on the same file, so a
/// broken file stops the build and the fallback is never taken).
pub fn friction_materials() -> &'static [FrictionMaterial] {
    static CELL: std::sync::OnceLock<Vec<FrictionMaterial>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| parse("standards/friction_materials.toml", FRICTION_TOML).unwrap_or_default())
}
