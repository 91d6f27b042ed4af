//! `[manufacturing]`: what the drawing needs beyond the rating, for every design kind with gears:
//! the tooth thickness allowances of each gear (a DIN 3967 tolerance such as `"cd25"`, or the
//! allowances themselves), its measuring ball, and the centre distance tolerance of the meshes
//! (an ISO 286 field such as `"js6"`, or the allowances themselves).

use serde::Serialize;

use super::reader::{Range, Section};
use crate::standards::fits::{CenterDistanceField, ThicknessFit};

/// How a gear's tooth thickness allowances are set.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ThicknessSpec {
    /// A DIN 3967 tolerance such as `cd25`.
    Din3967(ThicknessFit),
    /// Upper and lower normal allowances A_sne, A_sni given, mm.
    Given {
        /// A_sne, mm.
        upper_mm: f64,
        /// A_sni, mm.
        lower_mm: f64,
    },
}

/// How a mesh's centre distance tolerance is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CenterDistanceSpec {
    /// An ISO 286 field such as js6.
    Field(CenterDistanceField),
    /// Upper and lower allowances A_ae, A_ai given, mm.
    Given {
        /// A_ae, mm.
        upper_mm: f64,
        /// A_ai, mm.
        lower_mm: f64,
    },
}

/// One gear's manufacturing inputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearSpec {
    /// Thickness allowances; None: the drawing gives the nominal (no-backlash) values only.
    pub thickness: Option<ThicknessSpec>,
    /// A ball diameter given, mm; None chooses from `gears::measurement::BALL_SERIES_MM`.
    pub ball_diameter_mm: Option<f64>,
}

/// The manufacturing inputs of a design's gears.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ManufacturingSpec {
    /// Each gear's, in the order of the names given to [`read`].
    pub gears: Vec<GearSpec>,
    /// The centre distance tolerance of every mesh; None: backlash at the nominal centre distance.
    pub center_distance: Option<CenterDistanceSpec>,
}

/// Reads a tolerance name (`thickness_tolerance`) into its fit, reporting a bad one with the
/// allowed values.
fn fit(t: &Section, key: &'static str) -> Option<Option<ThicknessFit>> {
    let name = t.string_opt(key)?;
    match ThicknessFit::parse(&name) {
        Ok(f) => Some(Some(f)),
        Err(e) => {
            t.reader().problem(t.key(key), t.raw(key), e.to_string());
            Some(None)
        }
    }
}

/// An upper/lower pair of allowances, both or none, upper >= lower.
fn pair(t: &Section, upper: &'static str, lower: &'static str, range: Range) -> Option<(f64, f64)> {
    let u = t.f64_opt(upper, range);
    let l = t.f64_opt(lower, range);
    if t.has(upper) != t.has(lower) {
        let missing = if t.has(upper) { lower } else { upper };
        t.reader().problem_of(
            crate::error::ProblemKind::Missing,
            t.key(missing),
            None,
            format!("missing; {upper} and {lower} go together"),
        );
    }
    match (u, l) {
        (Some(u), Some(l)) if u >= l => Some((u, l)),
        (Some(u), Some(_)) => {
            t.reader().problem(
                t.key(lower),
                t.raw(lower),
                format!("the lower allowance must not exceed the upper one ({upper} = {u} mm)"),
            );
            None
        }
        _ => None,
    }
}

/// Reads `[manufacturing]` with one sub-table per gear name (`[manufacturing.pinion]`, ...).
/// A gear's keys take the section's `thickness_tolerance` when it gives none of its own.
pub fn read(t: &Section, names: &[&'static str]) -> ManufacturingSpec {
    let shared = fit(t, "thickness_tolerance").flatten();
    let field = t.string_opt("center_distance_tolerance").and_then(|name| match CenterDistanceField::parse(&name) {
        Ok(f) => Some(f),
        Err(e) => {
            t.reader().problem(t.key("center_distance_tolerance"), t.raw("center_distance_tolerance"), e.to_string());
            None
        }
    });
    let given =
        pair(t, "center_distance_allowance_upper_mm", "center_distance_allowance_lower_mm", Range::ge_le(-5.0, 5.0));
    if field.is_some() && given.is_some() {
        t.reader().problem(
            t.key("center_distance_tolerance"),
            t.raw("center_distance_tolerance"),
            "give either an ISO 286 field or center_distance_allowance_upper_mm and _lower_mm, not both",
        );
    }
    let center_distance = match (field, given) {
        (Some(f), _) => Some(CenterDistanceSpec::Field(f)),
        (None, Some((u, l))) => Some(CenterDistanceSpec::Given { upper_mm: u, lower_mm: l }),
        _ => None,
    };
    let mut gears = Vec::new();
    for name in names {
        let g = t.table(name);
        let own = fit(&g, "thickness_tolerance");
        let given = pair(&g, "thickness_allowance_upper_mm", "thickness_allowance_lower_mm", Range::ge_le(-10.0, 1.0));
        if own.is_some() && given.is_some() {
            g.reader().problem(
                g.key("thickness_tolerance"),
                g.raw("thickness_tolerance"),
                "give either a DIN 3967 tolerance or thickness_allowance_upper_mm and _lower_mm, not both",
            );
        }
        let ball = g.f64_opt("ball_diameter_mm", Range::gt_le(0.1, 200.0));
        g.finish();
        let thickness = match (own, given) {
            (Some(f), _) => f.map(ThicknessSpec::Din3967),
            (None, Some((u, l))) => Some(ThicknessSpec::Given { upper_mm: u, lower_mm: l }),
            (None, None) => shared.clone().map(ThicknessSpec::Din3967),
        };
        gears.push(GearSpec { thickness, ball_diameter_mm: ball });
    }
    t.finish();
    ManufacturingSpec { gears, center_distance }
}
