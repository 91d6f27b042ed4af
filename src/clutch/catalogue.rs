//! Choice of a catalogue size: the smallest that meets the required dynamic and static torque,
//! the speed and the engagement energy (per engagement and per hour), with the reason each
//! smaller size fails.

use serde::Serialize;

use super::{Catalogue, CatalogueSize};
use crate::design::{CatalogueChoice, Device, DeviceSpec};
use crate::standards::catalogues::bundled_catalogue;

/// The catalogue choice.
#[derive(Debug, Clone, Serialize)]
pub struct CatalogueChoiceResult {
    /// The catalogue's source.
    pub source: String,
    /// The chosen size.
    pub size: CatalogueSize,
    /// Why each smaller size failed.
    pub smaller_failed: Vec<String>,
    /// Why no larger size is needed.
    pub why: String,
}

pub(super) fn catalogue_for(spec: &DeviceSpec) -> Option<&Catalogue> {
    match &spec.catalogue {
        CatalogueChoice::None => None,
        CatalogueChoice::File(c) => Some(c),
        CatalogueChoice::Generic => bundled_catalogue(matches!(spec.device, Device::Brake1 | Device::Brake)),
    }
}

/// The rating of a catalogue size that falls short of the duty.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SizeLimit {
    /// The rated slipping torque, N·m.
    DynamicTorque,
    /// The rated holding torque, N·m.
    StaticTorque,
    /// The maximum speed, 1/min.
    Speed,
    /// The energy per engagement, J.
    EnergyPerEngagement,
    /// The energy per hour, J.
    EnergyPerHour,
}

/// Why one catalogue size falls short: the rating it has and the figure the duty needs. The text
/// is formatted in `Display` from the numbers, so it is the same in a quiet run.
#[derive(Debug, Clone, PartialEq)]
pub struct SizeShortfall {
    /// The size's name.
    pub size: String,
    /// The rating that falls short.
    pub limit: SizeLimit,
    /// The size's rating (unit of `limit`).
    pub have: f64,
    /// What the duty needs (unit of `limit`).
    pub need: f64,
}

impl std::fmt::Display for SizeShortfall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (size, have, need) = (&self.size, self.have, self.need);
        match self.limit {
            SizeLimit::DynamicTorque => write!(f, "{size}: dynamic {have} N·m < {need:.1} N·m"),
            SizeLimit::StaticTorque => write!(f, "{size}: static {have} N·m < {need:.1} N·m"),
            SizeLimit::Speed => write!(f, "{size}: max speed {have} 1/min < {need:.0} 1/min"),
            SizeLimit::EnergyPerEngagement => write!(f, "{size}: {have} J per engagement < {need:.0} J"),
            SizeLimit::EnergyPerHour => write!(f, "{size}: {have} J per hour < {need:.0} J"),
        }
    }
}

/// No catalogue size meets the duty: why the largest falls short (`None` for a catalogue
/// without sizes). Formatted from its numbers, never through the quiet switch.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no size large enough: {}", .largest.as_ref().map_or_else(|| "the catalogue lists no size".to_string(), ToString::to_string))]
pub struct NoSizeError {
    /// Why the largest size falls short.
    pub largest: Option<SizeShortfall>,
}

/// The first rating of `s` that falls short: (limit, have, need).
fn shortfall(
    s: &CatalogueSize,
    req_dyn: f64,
    req_static: f64,
    max_speed: f64,
    energy_j: f64,
    per_hour: f64,
) -> Option<(SizeLimit, f64, f64)> {
    if s.dynamic_torque_nm < req_dyn {
        Some((SizeLimit::DynamicTorque, s.dynamic_torque_nm, req_dyn))
    } else if s.static_torque_nm < req_static {
        Some((SizeLimit::StaticTorque, s.static_torque_nm, req_static))
    } else if s.max_speed_rpm < max_speed {
        Some((SizeLimit::Speed, s.max_speed_rpm, max_speed))
    } else if s.energy_per_engagement_j < energy_j {
        Some((SizeLimit::EnergyPerEngagement, s.energy_per_engagement_j, energy_j))
    } else if s.energy_per_hour_j < energy_j * per_hour {
        Some((SizeLimit::EnergyPerHour, s.energy_per_hour_j, energy_j * per_hour))
    } else {
        None
    }
}

/// The smallest size meeting torque (with the service factor), speed and energy.
pub fn choose(
    cat: &Catalogue,
    req_dyn: f64,
    req_static: f64,
    max_speed: f64,
    energy_j: f64,
    per_hour: f64,
) -> Result<CatalogueChoiceResult, NoSizeError> {
    let mut sizes = cat.size.clone();
    sizes.sort_by(|a, b| a.dynamic_torque_nm.total_cmp(&b.dynamic_torque_nm));
    let mut failed = Vec::new();
    let mut largest = None;
    for s in sizes {
        match shortfall(&s, req_dyn, req_static, max_speed, energy_j, per_hour) {
            Some((limit, have, need)) => {
                let short = SizeShortfall { size: s.size, limit, have, need };
                // The report's list of smaller sizes is a detail (blank in a quiet run); the
                // error keeps the numbers.
                failed.push(crate::detail!("{short}"));
                largest = Some(short);
            }
            None => {
                let reason = crate::detail!(
                    "the smallest size meeting {req_dyn:.1} N·m dynamic, {req_static:.1} N·m static, {max_speed:.0} 1/min and {energy_j:.0} J per engagement; larger sizes only add margin"
                );
                return Ok(CatalogueChoiceResult {
                    source: cat.source.clone(),
                    size: s,
                    smaller_failed: failed,
                    why: reason,
                });
            }
        }
    }
    Err(NoSizeError { largest })
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_size_names_an_empty_catalogue() {
        // A catalogue built in code without sizes: the message says so instead of ending blank.
        let e = super::NoSizeError { largest: None };
        assert_eq!(e.to_string(), "no size large enough: the catalogue lists no size");
    }

    use super::*;

    fn size(name: &str, torque_nm: f64) -> CatalogueSize {
        CatalogueSize {
            size: name.into(),
            dynamic_torque_nm: torque_nm,
            static_torque_nm: torque_nm,
            outer_diameter_mm: 100.0,
            length_mm: 50.0,
            max_speed_rpm: 3000.0,
            inertia_kgm2: 0.001,
            energy_per_engagement_j: 1e4,
            energy_per_hour_j: 1e5,
        }
    }

    #[test]
    fn no_size_keeps_its_text_in_a_quiet_run() {
        // Sizes of 50 and 100 N·m against 150 N·m: the largest, B, falls short on the dynamic
        // torque, and the error says so with the sweep's quiet switch on as off.
        let cat = Catalogue {
            source: "test".into(),
            kind: "em_multi_plate_clutch".into(),
            size: vec![size("B", 100.0), size("A", 50.0)],
        };
        let expected = "no size large enough: B: dynamic 100 N·m < 150.0 N·m";
        let quiet = crate::with_quiet(|| choose(&cat, 150.0, 150.0, 1000.0, 10.0, 1.0).unwrap_err());
        assert_eq!(quiet.to_string(), expected);
        assert_eq!(choose(&cat, 150.0, 150.0, 1000.0, 10.0, 1.0).unwrap_err().to_string(), expected);
        // The speed and the energy per hour, each the only limit missed.
        let e = crate::with_quiet(|| choose(&cat, 10.0, 10.0, 4000.0, 10.0, 1.0).unwrap_err());
        assert_eq!(e.to_string(), "no size large enough: B: max speed 3000 1/min < 4000 1/min");
        let e = crate::with_quiet(|| choose(&cat, 10.0, 10.0, 1000.0, 5000.0, 30.0).unwrap_err());
        assert_eq!(e.to_string(), "no size large enough: B: 100000 J per hour < 150000 J");
    }
}
