//! A gear pair's life over its load spectrum (`[duty]` of a `gear_pair` design): each bin rated
//! by [`crate::rating::gear_pair`] at its own torque and speed, the Miner sums of both gears'
//! flanks and roots, and the static check at the peak bin.

use crate::design::PairScope;
use crate::design::duty::{BinAmount, PairDuty, SpectrumBinSpec};
use crate::design::pair::PairDesign;
use crate::duty::{BinLoad, BinSpec, DutyResult, GearLife, N_FAR, Spectrum, SpectrumBin, StaticCheck, miner, rate_bin};
use crate::ids::{RatedGear, RatedMesh};
use crate::rating::Overrides;
use crate::rating::gear_pair::{self, LoadPoint};

/// The life of both gears of a pair over `duty`.
pub fn life(d: &PairDesign, duty: &PairDuty) -> DutyResult {
    let s = &duty.settings;
    let geo = gear_pair::geometry(d);
    let base_mesh = d.overrides.get(&PairScope::Mesh).cloned().unwrap_or_default();
    let (spectrum, loads, peak) = rate_bins(d, duty, &geo, &base_mesh);
    let mut notes = Vec::new();
    if duty.bins.iter().any(|b| b.k_h_beta.is_some()) {
        notes.push("K_Hβ given per bin (duty.bins[].k_h_beta) replaces ISO 6336-1's value in those bins; the computed value is shown beside it".to_string());
    }
    if s.application_factor == 1.0 {
        notes.push("K_A = 1 on the spectrum: ISO 6336-6:2019 takes the spectrum as the whole load; raise duty.application_factor for shocks the spectrum does not hold".to_string());
    }
    let static_checks = match peak {
        Some((i, t)) => static_checks(d, duty, &geo, &base_mesh, i, t),
        None => Vec::new(),
    };
    let mut gears = Vec::new();
    let [l1, l2] = loads;
    for ((name, [fl, rt]), st) in [(RatedGear::Pinion, l1), (RatedGear::Wheel, l2)].into_iter().zip(static_checks) {
        gears.push(GearLife {
            mesh: RatedMesh::Pair,
            gear: name,
            flank: miner(crate::duty::Failure::Flank, fl, d.min_safety.0, s.life_h),
            root: miner(crate::duty::Failure::Root, rt, d.min_safety.1, s.life_h),
            static_check: st,
        });
    }
    let first_to_fail = DutyResult::find_first(&gears, &[]);
    DutyResult::of_gears(s, spectrum, gears, None, first_to_fail, notes)
}

/// Per gear (pinion, wheel), its flank and root loads.
type PairLoads = [[Vec<BinLoad>; 2]; 2];

/// Rates every bin of `duty` with load: the spectrum as given (every bin), each gear's flank
/// and root loads, and the peak bin (index and torque; the first of equal torques).
fn rate_bins(
    d: &PairDesign,
    duty: &PairDuty,
    geo: &gear_pair::PairGeometry,
    base_mesh: &Overrides,
) -> (Spectrum, PairLoads, Option<(usize, f64)>) {
    let s = &duty.settings;
    let scale = duty.spectrum_h.map_or(1.0, |h| s.life_h / h);
    let ratio = f64::from(d.pinion_teeth) / f64::from(d.wheel_teeth);
    let classes = [d.pinion_material.iso_class, d.wheel_material.iso_class];
    let mut loads: PairLoads = Default::default();
    let mut spectrum = Spectrum { member: "pinion".into(), bins: Vec::new() };
    let mut peak: Option<(usize, f64)> = None;
    for (i, b) in duty.bins.iter().enumerate() {
        let speed = b.speed_rpm.unwrap_or(d.pinion_speed_rpm);
        let (hours, n1) = match b.amount {
            BinAmount::Seconds(t) => {
                let h = t / crate::units::S_PER_H * scale;
                (h, crate::units::load_cycles(speed, h))
            }
            BinAmount::Cycles(c) => (crate::units::hours_for_cycles(c * scale, speed), c * scale),
        };
        spectrum.bins.push(SpectrumBin { label: b.label.clone(), torque_nm: b.torque_nm, speed_rpm: speed, hours });
        if b.torque_nm <= 0.0 || hours <= 0.0 {
            continue;
        }
        if peak.is_none_or(|(_, t)| b.torque_nm > t) {
            peak = Some((i, b.torque_nm));
        }
        let mesh_over = bin_overrides(base_mesh, b);
        let at = |cycles: [f64; 2]| LoadPoint {
            torque_nm: b.torque_nm,
            speed_rpm: speed,
            cycles,
            k_a: s.application_factor,
            beyond: s.beyond_endurance,
        };
        let rate = |cycles: [f64; 2]| gear_pair::rate(d, geo, at(cycles), &mesh_over);
        let computed = b.k_h_beta.map(|_| {
            let r = gear_pair::rate(d, geo, at([N_FAR, N_FAR]), base_mesh);
            r.mesh_factors.value(crate::rating::Symbol::KHBeta).unwrap_or(f64::NAN)
        });
        let spec = BinSpec {
            label: b.label.clone(),
            torque_nm: b.torque_nm,
            speed_rpm: speed,
            hours,
            cycles: [n1, n1 * ratio],
        };
        let [g1, g2] = rate_bin(&rate, classes, s.sn_curve, s.beyond_endurance, s.pitting, &spec, computed);
        for (g, [fl, rt]) in [g1, g2].into_iter().enumerate() {
            loads[g][0].push(fl);
            loads[g][1].push(rt);
        }
    }
    (spectrum, loads, peak)
}

/// The mesh's overrides in bin `b`: the design's, with the bin's own K_Hβ where it gives one.
fn bin_overrides(base_mesh: &Overrides, b: &SpectrumBinSpec) -> Overrides {
    let mut mesh_over = base_mesh.clone();
    if let Some(k) = b.k_h_beta {
        mesh_over.insert(crate::rating::Symbol::KHBeta, k);
    }
    mesh_over
}

/// Both gears' static checks at the peak bin `i` of torque `t` (K_A = 1, no load cycles).
fn static_checks(
    d: &PairDesign,
    duty: &PairDuty,
    geo: &gear_pair::PairGeometry,
    base_mesh: &Overrides,
    i: usize,
    t: f64,
) -> Vec<StaticCheck> {
    let b = &duty.bins[i];
    let at = LoadPoint {
        torque_nm: t,
        speed_rpm: b.speed_rpm.unwrap_or(d.pinion_speed_rpm),
        cycles: [0.0, 0.0],
        k_a: 1.0,
        beyond: duty.settings.beyond_endurance,
    };
    let r = gear_pair::rate(d, geo, at, &bin_overrides(base_mesh, b));
    StaticCheck::of_rating(&r, &b.label, t, d.min_safety)
}
