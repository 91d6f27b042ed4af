//! Gear materials (`standards/materials.toml`, each row naming its source; extendable by a user
//! file of the same format): the row type, its ISO 6336-5 quality columns and the parser.

use serde::{Deserialize, Serialize};

/// ISO 6336 material class: decides the life curves, the slip-layer thickness, Y_RrelT, Y_X
/// and Z_X.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IsoClass {
    /// Case-hardened (carburized) wrought steel.
    Eh,
    /// Through-hardened wrought alloy steel.
    V,
    /// Nitrided through-hardening steel.
    NV,
}

/// Heat treatment, as the design file names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Treatment {
    /// Case-carburized and hardened.
    CaseCarburized,
    /// Quenched and tempered.
    ThroughHardened,
    /// Gas nitrided.
    Nitrided,
}

/// One material row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name used in the design file.
    pub name: String,
    /// Heat treatment.
    pub treatment: Treatment,
    /// ISO 6336 class.
    pub iso_class: IsoClass,
    /// Hardness as specified.
    pub hardness: String,
    /// Surface hardness, HV.
    pub surface_hardness_hv: f64,
    /// Core hardness, HB.
    pub core_hardness_hb: f64,
    /// σ_0.2 of the core, N/mm².
    pub yield_strength_mpa: f64,
    /// σ_Hlim for qualities ML, MQ, ME.
    pub sigma_hlim_mpa: [f64; 3],
    /// σ_Flim for qualities ML, MQ, ME.
    pub sigma_flim_mpa: [f64; 3],
    /// E.
    pub young_modulus_mpa: f64,
    /// ν.
    pub poisson_ratio: f64,
    /// ρ.
    pub density_kg_m3: f64,
    /// Where the numbers come from.
    pub source: String,
}

/// ISO 6336-5 material quality.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Quality {
    /// Modest demands.
    ML,
    /// Normal demands (experienced manufacturer, moderate cost).
    MQ,
    /// High demands.
    ME,
}

impl Quality {
    /// Column index in the material rows.
    pub fn index(self) -> usize {
        match self {
            Quality::ML => 0,
            Quality::MQ => 1,
            Quality::ME => 2,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    material: Vec<Material>,
}

/// The bundled table.
pub const MATERIALS_TOML: &str = include_str!("../../standards/materials.toml");

/// Why a material file cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialFileError {
    /// Not valid TOML or not the material format; the toml crate's message.
    #[error("{0}")]
    Format(String),
    /// A row with a value outside its physical range (or not finite).
    #[error("material \"{name}\": {key} = {value}: allowed [{lo}, {hi}] (every stress number finite)")]
    OutOfRange {
        /// The row's name.
        name: String,
        /// The column.
        key: &'static str,
        /// The value found.
        value: f64,
        /// Smallest allowed.
        lo: f64,
        /// Largest allowed.
        hi: f64,
    },
    /// A σ_Flim column outside its range.
    #[error("material \"{0}\": sigma_flim_mpa: each allowed [20, 1500]")]
    BendingLimit(String),
}

/// Parses a material file; the error names the problem.
pub fn parse(text: &str) -> Result<Vec<Material>, MaterialFileError> {
    let f: File = toml::from_str(text).map_err(|e| MaterialFileError::Format(e.to_string().trim_end().to_string()))?;
    for m in &f.material {
        // Physical ranges, not "> 0": a row with E = inf or a NaN hardness would reach the
        // rating as a NaN (issue 9). The spans hold every ISO 6336-5:2016 material with margin.
        let checks: [(&str, f64, f64, f64); 9] = [
            ("surface_hardness_hv", m.surface_hardness_hv, 50.0, 1500.0),
            ("core_hardness_hb", m.core_hardness_hb, 50.0, 800.0),
            ("yield_strength_mpa", m.yield_strength_mpa, 50.0, 3000.0),
            ("young_modulus_mpa", m.young_modulus_mpa, 1e4, 5e5),
            ("poisson_ratio", m.poisson_ratio, 0.0, 0.499),
            ("density_kg_m3", m.density_kg_m3, 500.0, 20000.0),
            ("sigma_hlim_mpa", m.sigma_hlim_mpa.iter().copied().fold(f64::NAN, f64::min), 100.0, 3000.0),
            ("sigma_hlim_mpa", m.sigma_hlim_mpa.iter().copied().fold(f64::NAN, f64::max), 100.0, 3000.0),
            ("sigma_flim_mpa", m.sigma_flim_mpa.iter().copied().fold(f64::NAN, f64::min), 20.0, 1500.0),
        ];
        let all_finite = m.sigma_hlim_mpa.iter().chain(m.sigma_flim_mpa.iter()).all(|v| v.is_finite());
        for (key, v, lo, hi) in checks {
            if !(all_finite && v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(MaterialFileError::OutOfRange { name: m.name.clone(), key, value: v, lo, hi });
            }
        }
        if m.sigma_flim_mpa.iter().any(|v| !(20.0..=1500.0).contains(v)) {
            return Err(MaterialFileError::BendingLimit(m.name.clone()));
        }
    }
    Ok(f.material)
}

/// The bundled materials: build.rs parsed `standards/materials.toml` with [`parse`] and wrote
/// the rows as Rust (a broken file stops the build), so the program builds them from literals
/// instead of parsing (0.54 M instructions per process). Absent from the build script itself,
/// which is what writes them.
#[cfg(bundled_tables)]
pub fn bundled() -> &'static [Material] {
    static CELL: std::sync::OnceLock<Vec<Material>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| include!(concat!(env!("OUT_DIR"), "/gear_materials.rs")))
}

/// The bundled materials, then `extra` (a user's rows override bundled ones of the same name).
#[cfg(bundled_tables)]
pub fn catalogue(extra: &[Material]) -> Vec<Material> {
    let mut all = bundled().to_vec();
    for m in extra {
        all.retain(|b| b.name != m.name);
        all.push(m.clone());
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_table_parses_and_holds_the_required_steels() {
        let all = parse(MATERIALS_TOML).unwrap();
        for name in [
            "20CrMnTi",
            "42CrMo",
            "42CrMo nitrided",
            "18CrNiMo7-6",
            "17CrNiMo6",
            "16MnCr5",
            "20MnCr5",
            "42CrMo4",
            "34CrNiMo6",
        ] {
            assert!(all.iter().any(|m| m.name == name), "{name}");
        }
        for m in &all {
            // Quality grades rise ML <= MQ <= ME.
            assert!(m.sigma_hlim_mpa.windows(2).all(|w| w[0] <= w[1]), "{}", m.name);
            assert!(m.sigma_flim_mpa.windows(2).all(|w| w[0] <= w[1]), "{}", m.name);
            assert!(!m.source.is_empty());
        }
    }
}
