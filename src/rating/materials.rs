//! Gear materials (`standards/materials.toml`, extendable by a user file of the same format).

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
#[derive(Debug, Clone, Serialize, Deserialize)]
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

/// Parses a material file; the error names the problem.
pub fn parse(text: &str) -> Result<Vec<Material>, String> {
    let f: File = toml::from_str(text).map_err(|e| e.to_string().trim_end().to_string())?;
    for m in &f.material {
        let ok = m.sigma_hlim_mpa.iter().chain(m.sigma_flim_mpa.iter()).all(|v| v.is_finite() && *v > 0.0)
            && m.young_modulus_mpa > 0.0
            && (0.0..0.5).contains(&m.poisson_ratio)
            && m.density_kg_m3 > 0.0
            && m.yield_strength_mpa > 0.0;
        if !ok {
            return Err(format!(
                "material \"{}\": stress numbers, E, density and yield must be > 0 and ν in [0, 0.5)",
                m.name
            ));
        }
    }
    Ok(f.material)
}

/// The bundled materials, parsed once.
pub fn bundled() -> &'static [Material] {
    static CELL: std::sync::OnceLock<Vec<Material>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| parse(MATERIALS_TOML).unwrap_or_default())
}

/// The bundled materials, then `extra` (a user's rows override bundled ones of the same name).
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
