//! The EM clutch and brake catalogue format and the bundled generic catalogues
//! (`standards/catalogues/`, each naming its source in its `source` field).

use serde::{Deserialize, Serialize};

/// The bundled generic clutch catalogue.
pub const CLUTCH_CATALOGUE_TOML: &str = include_str!("../../standards/catalogues/em_clutches_generic.toml");
/// The bundled generic brake catalogue.
pub const BRAKE_CATALOGUE_TOML: &str = include_str!("../../standards/catalogues/em_brakes_generic.toml");

/// The bundled generic catalogue of a brake (`true`) or a clutch: build.rs parsed both files
/// with [`parse_catalogue`] and wrote them as Rust (a broken file stops the build), so the
/// program builds them from literals instead of parsing (0.49 M instructions per process).
/// Absent from the build script itself, which is what writes them.
#[cfg(bundled_tables)]
pub(crate) fn bundled_catalogue(brake: bool) -> Option<&'static Catalogue> {
    static CLUTCH: std::sync::OnceLock<Catalogue> = std::sync::OnceLock::new();
    static BRAKE: std::sync::OnceLock<Catalogue> = std::sync::OnceLock::new();
    Some(if brake {
        BRAKE.get_or_init(|| include!(concat!(env!("OUT_DIR"), "/brake_catalogue.rs")))
    } else {
        CLUTCH.get_or_init(|| include!(concat!(env!("OUT_DIR"), "/clutch_catalogue.rs")))
    })
}

/// One catalogue size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalogueSize {
    /// Size name.
    pub size: String,
    /// Rated slipping torque.
    pub dynamic_torque_nm: f64,
    /// Rated holding torque.
    pub static_torque_nm: f64,
    /// Outer diameter.
    pub outer_diameter_mm: f64,
    /// Length.
    pub length_mm: f64,
    /// Highest speed.
    pub max_speed_rpm: f64,
    /// Armature-side inertia.
    pub inertia_kgm2: f64,
    /// Permissible energy of one engagement.
    pub energy_per_engagement_j: f64,
    /// Permissible energy per hour.
    pub energy_per_hour_j: f64,
}

/// A catalogue file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Catalogue {
    /// Where the sizes come from.
    pub source: String,
    /// `em_multi_plate_clutch` or `em_brake`.
    pub kind: String,
    /// Sizes, any order.
    pub size: Vec<CatalogueSize>,
}

/// Why a catalogue file cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CatalogueError {
    /// Not valid TOML or not the catalogue format; the toml crate's message.
    #[error("{0}")]
    Format(String),
    /// No sizes.
    #[error("the catalogue lists no [[size]]")]
    Empty,
    /// A size with a rating that is not a positive number.
    #[error("size \"{0}\": every rating must be a number > 0")]
    BadRating(String),
}

/// Parses a catalogue; every size must have positive ratings.
pub fn parse_catalogue(text: &str) -> Result<Catalogue, CatalogueError> {
    let c: Catalogue =
        toml::from_str(text).map_err(|e| CatalogueError::Format(e.to_string().trim_end().to_string()))?;
    if c.size.is_empty() {
        return Err(CatalogueError::Empty);
    }
    for s in &c.size {
        let v = [
            s.dynamic_torque_nm,
            s.static_torque_nm,
            s.outer_diameter_mm,
            s.length_mm,
            s.max_speed_rpm,
            s.energy_per_engagement_j,
            s.energy_per_hour_j,
        ];
        if v.iter().any(|x| !(x.is_finite() && *x > 0.0)) || s.inertia_kgm2 < 0.0 {
            return Err(CatalogueError::BadRating(s.size.clone()));
        }
    }
    Ok(c)
}
