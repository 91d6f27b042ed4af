//! What-if sweeps of a stand-alone clutch or brake: each variant re-reads the whole (small)
//! design and runs the device stage. The three figures an outcome ranks on are, for a device:
//! the torque margin (capacity at p_max over the required dynamic torque) in place of the
//! minimum safety ratio, the friction outer diameter in place of the ring diameter, and the
//! steel mass of the discs in place of the stage mass, and the wear life in hours (at the
//! design's engagements per hour) in place of the gears' shortest life.

use std::time::Instant;

use super::{Acc, Outcome, Sweep, SweepSpec, VaryValue, check_limit, picks, product_size, set_key};
use crate::design::device;
use crate::error::DesignError;
use crate::{DeviceAnalysis, analyse_device};

/// Steel mass of the pack's discs: z + 1 discs (one for a single disc) of the plate thickness
/// over the friction annulus, kg.
pub(crate) fn disc_mass_kg(a: &DeviceAnalysis) -> f64 {
    let Some(p) = &a.device.result.design else { return 0.0 };
    let rho = crate::clutch::STEEL_DENSITY_KG_M3 * crate::units::KG_MM3_PER_KG_M3; // kg/mm³
    std::f64::consts::PI / 4.0
        * (p.outer_diameter_mm.powi(2) - p.inner_diameter_mm.powi(2))
        * a.design.device.plate_thickness_mm
        * f64::from(p.discs)
        * rho
}

fn outcome(index: usize, values: Vec<VaryValue>, a: &DeviceAnalysis) -> Outcome {
    let r = &a.device.result;
    let margin = r.design.as_ref().map(|p| p.capacity_at_max_pressure_nm / r.required_dynamic_nm);
    Outcome {
        index,
        values,
        invalid: false,
        pass: a.pass(),
        min_safety_ratio: margin.filter(|m| m.is_finite()),
        ring_diameter_mm: r.design.as_ref().map(|p| p.outer_diameter_mm),
        stage_mass_kg: r.design.as_ref().map(|_| disc_mass_kg(a)),
        chosen: None,
        // The wear life in hours at the design's engagement rate.
        min_life_h: a
            .device
            .wear
            .as_ref()
            .and_then(|w| w.life_engagements)
            .filter(|_| a.design.device.engagements_per_hour > 0.0)
            .map(|n| n / a.design.device.engagements_per_hour),
        reason: a
            .checks
            .iter()
            .find(|c| !c.pass)
            .map_or_else(|| "every check passes".to_string(), |c| format!("{}: {}", c.name, c.detail)),
    }
}

/// Runs the sweep of a device design, one variant after another (a device variant takes
/// microseconds).
pub fn run(spec: SweepSpec) -> Result<Sweep, crate::error::Error> {
    let SweepSpec { path, base, dir, mut variations, objective, keep, max_variants, progress: _, shard } = spec;
    variations.retain(|v| !v.values.is_empty());
    let total = product_size(&variations);
    check_limit(total, max_variants)?;
    // The same checks as a drivetrain sweep: every value against its key, before any runs.
    super::validate_values(path, base, dir, &variations)?;
    device::from_table(path, base, dir)?;
    let start = Instant::now();
    let variant = |i: usize| -> (Vec<VaryValue>, Result<device::DeviceDesign, DesignError>) {
        let mut t = base.clone();
        let shown: Vec<VaryValue> =
            variations.iter().zip(picks(&variations, i)).map(|(v, p)| v.values.get(p)).collect();
        let mut err = None;
        for (v, val) in variations.iter().zip(&shown) {
            if let Err(e) = set_key(&mut t, &v.key, val.to_toml()) {
                err = Some(e);
            }
        }
        let d = match err {
            Some(e) => Err(DesignError::Syntax { path: path.to_string(), message: e.to_string() }),
            None => device::from_table(path, &t, dir),
        };
        (shown, d)
    };
    let count = shard.map_or(total, |s| s.len(total));
    let mut acc = Acc::default();
    for j in 0..count {
        let i = shard.map_or(j, |s| s.variant(j));
        let (shown, d) = crate::with_quiet(|| variant(i));
        let o = match d {
            Ok(d) => {
                let a = crate::with_quiet(|| analyse_device(d));
                match crate::audit_finite(path, &a) {
                    Ok(()) => outcome(i, shown, &a),
                    Err(e) => Outcome::failed(i, shown, format!("invalid results: {e}")),
                }
            }
            Err(e) => Outcome::failed(
                i,
                shown,
                format!("invalid design: {}", e.to_string().lines().next().unwrap_or_default()),
            ),
        };
        acc.add(o, objective, keep.max(1));
    }
    let mut failures = acc.failures;
    // An invalid variant's reason (its design unread, its results not finite) is final, as
    // in the drivetrain's sweep: analysed again it read "every check passes" or another
    // check's failure in place of "invalid results: ..." (review-18b F4).
    for f in failures.iter_mut().filter(|f| !f.invalid) {
        if let (_, Ok(d)) = variant(f.index) {
            f.reason = outcome(f.index, Vec::new(), &analyse_device(d)).reason;
        }
    }
    let mut front = acc.front;
    front.sort_by(|a, b| a.mass().total_cmp(&b.mass()).then(a.index.cmp(&b.index)));
    Ok(Sweep {
        variations,
        objective,
        total: count,
        passed: acc.passed,
        keep: keep.max(1),
        shard,
        top: acc.top,
        pareto_front: front,
        failures,
        notes: vec![
            "a clutch or brake sweep: the torque margin is the capacity at p_max over the required dynamic torque (JSON min_safety_ratio), d_o the friction outer diameter (ring_diameter_mm), the disc mass the steel of the discs (stage_mass_kg), the wear life at the design's engagements per hour (min_life_h); min_ring_diameter ranks on d_o, min_mass on the disc mass, max_min_safety on the margin".into(),
        ],
        seconds: start.elapsed().as_secs_f64(),
        device_sweep: true,
    })
}
