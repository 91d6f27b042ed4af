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
    /// Ratings out of their range: every one, a line each (`size "S": dynamic_torque_nm = 0:
    /// allowed a finite number > 0`).
    #[error("{}", .0.join("\n"))]
    BadRatings(Vec<String>),
}

/// Parses a catalogue; every size must have positive ratings.
pub fn parse_catalogue(text: &str) -> Result<Catalogue, CatalogueError> {
    let c: Catalogue =
        toml::from_str(text).map_err(|e| CatalogueError::Format(e.to_string().trim_end().to_string()))?;
    if c.size.is_empty() {
        return Err(CatalogueError::Empty);
    }
    let mut problems = Vec::new();
    for s in &c.size {
        let positive = [
            ("dynamic_torque_nm", s.dynamic_torque_nm),
            ("static_torque_nm", s.static_torque_nm),
            ("outer_diameter_mm", s.outer_diameter_mm),
            ("length_mm", s.length_mm),
            ("max_speed_rpm", s.max_speed_rpm),
            ("energy_per_engagement_j", s.energy_per_engagement_j),
            ("energy_per_hour_j", s.energy_per_hour_j),
        ];
        let bad = positive
            .iter()
            .filter(|(_, x)| !(x.is_finite() && *x > 0.0))
            .map(|(key, x)| (*key, *x, "a finite number > 0"))
            .chain(
                // The inertia may be zero (not given by the maker), never negative or non-finite
                // (build.rs could not write it as a Rust literal).
                (!(s.inertia_kgm2.is_finite() && s.inertia_kgm2 >= 0.0)).then_some((
                    "inertia_kgm2",
                    s.inertia_kgm2,
                    "a finite number >= 0",
                )),
            );
        for (key, x, allowed) in bad {
            // TOML's spelling of a non-finite value, as the file has it.
            let x = if x.is_nan() {
                "nan".to_string()
            } else if x.is_infinite() {
                (if x > 0.0 { "inf" } else { "-inf" }).to_string()
            } else {
                x.to_string()
            };
            problems.push(format!("size \"{}\": {key} = {x}: allowed {allowed}", s.size));
        }
    }
    if !problems.is_empty() {
        return Err(CatalogueError::BadRatings(problems));
    }
    Ok(c)
}
