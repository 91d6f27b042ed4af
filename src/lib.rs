//! coupler-design: designs and checks the power-coupling device of a dual-motor tracked
//! vehicle's steering system (Zhai, Huang, Kavuma, Energies 2017).
//!
//! The pipeline runs one way: design file → validated [`design::Design`] → load cases
//! ([`vehicle::steering`]) → coupling judgement and device torques ([`vehicle::coupling`]) →
//! verdict → report. [`analyse`] runs it; nothing here prints.
//!
//! ```
//! // The paper's design: Table 3's steady pivot turn needs 192 N·m per motor.
//! let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml")).unwrap();
//! let design = coupler_design::design::parse("designs/ngw.toml", &text).unwrap();
//! let analysis = coupler_design::analyse(design);
//! let pivot = analysis.load_cases.iter().find(|c| c.name == "0 B steady").unwrap();
//! assert!((pivot.outer.motor_torque_nm - 192.0).abs() < 0.5);
//! ```

#![warn(missing_docs)]

pub mod alloc;
pub mod check;
pub mod clutch;
pub mod design;
pub mod duty;
pub mod error;
pub mod finite;
pub mod format;
pub mod gears;
pub mod ids;
pub mod planetary_stage;
pub mod quiet;
pub mod rating;
pub mod report;
pub mod simulate;
pub mod standards;
pub mod units;
pub mod vehicle;
pub mod whatif;

use serde::Serialize;

/// The sweep's quiet switch lives in [`quiet`](mod@quiet); kept here for the crate's users.
pub use quiet::{quiet, with_quiet};

pub use planetary_stage::{StageAnalysis, analyse_stage};

use design::Design;
use gears::teeth::{self, GearStage, SunLoad};
use vehicle::coupling::{self, CaseCoupling, Devices};
use vehicle::steering::{self, LoadCase};

/// One pass or fail judgement, and a ranked remark: the ground floor's types (see [`check`]).
pub use check::{Check, Note, Severity, safety_text};

/// Everything the pipeline computes for one design.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    /// The validated design.
    pub design: Design,
    /// R0 of Eq. (7), when it exists.
    pub r0_m: Option<f64>,
    /// Load cases (the analogue of Table 3).
    pub load_cases: Vec<LoadCase>,
    /// Coupling of each load case (the analogue of Table 6).
    pub couplings: Vec<CaseCoupling>,
    /// Device torques (section 3.4).
    pub devices: Devices,
    /// Tooth counts, module sizing (Eq. (8)) and geometry (Table 7).
    pub gear_stage: GearStage,
    /// ISO 6336 rating of both meshes over every load case (Table 8); None without a gear set.
    pub rating: Option<rating::planetary::StageRating>,
    /// EM clutches and brake: duty, pack design, engagement, catalogue (section 3.4).
    pub device_results: clutch::DeviceResults,
    /// Life over the duty (ISO 6336-6:2019 Miner, static check, device wear); None without a
    /// gear set.
    pub life: Option<duty::DutyResult>,
    /// Drawing data of sun, planet and ring (accuracy, allowances, W_k, M_dK, chordal) and both
    /// meshes' backlash; None without a gear set.
    pub drawings: Option<gears::measurement::Drawings>,
    /// Scuffing of both meshes over the load cases (ISO/TS 6336-20/-21:2017); None without a
    /// rated gear set.
    pub scuffing: Option<rating::scuffing::ScuffingSummary>,
    /// The NGW stage's mesh power loss and efficiency per load case and side (tooth friction);
    /// empty without a rated gear set.
    pub efficiency: Vec<rating::efficiency::CaseEfficiency>,
    /// Every check of the verdict.
    #[serde(serialize_with = "finite::audited")]
    pub checks: Vec<Check>,
    /// Notes: limits applied, methods outside their range, differences from the paper, each
    /// with its severity.
    #[serde(serialize_with = "finite::audited")]
    pub notes: Vec<Note>,
    /// With `load_cases_from = "simulation"`: the device sizing iterated against the
    /// simulation, pass by pass; None otherwise.
    pub simulation_sizing: Option<simulate::cases::Sizing>,
}

impl Analysis {
    /// Whether every check passes.
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }
}

/// The largest sun torque over all load cases and sides: Eq. (8) sizes the module for it.
pub fn sun_load(couplings: &[CaseCoupling]) -> SunLoad {
    let mut best = SunLoad { torque_nm: 0.0, load_case: "-".into(), reason: "no load case".into() };
    for c in couplings {
        for (side, s) in ids::sides(&c.outer, &c.inner) {
            if s.sun_torque_nm.abs() > best.torque_nm {
                best = SunLoad {
                    torque_nm: s.sun_torque_nm.abs(),
                    load_case: c.name.clone(),
                    reason: format!("largest sun torque of all cases ({side} side, {} coupling)", s.mode.as_str()),
                };
            }
        }
    }
    best
}

/// The top-level design sections the load cases, R0, the couplings and the device torques are
/// computed from (`vehicle::steering::load_cases` and `r0_m`, `vehicle::coupling::couple` and
/// `devices`): a sweep that re-reads none of them has the base design's in every variant (the
/// sweep's audit takes their verdict once). A test changes a key of every other section and
/// finds them unchanged.
pub const CASES_READ: &[&str] =
    &["vehicle", "propulsion_motor", "steering_motor", "coupling", "model", "load_cases", "planetary"];

/// The part of [`CASES_READ`] that R0 and the load cases alone are computed from
/// (`vehicle::steering::load_cases` and `r0_m`: the couplings read the rest): a sweep of the
/// ratio re-reads `planetary`, which moves the couplings but not the load cases. The same test
/// checks it section by section.
pub const LOAD_CASES_READ: &[&str] = &["vehicle", "propulsion_motor", "model", "load_cases"];

/// The tooth-count search of `coupler-design teeth`: load cases and coupling give the sun load,
/// then every candidate is sized and judged.
pub fn teeth_search(design: &Design) -> GearStage {
    let load_cases = steering::load_cases(design);
    let couplings = coupling::couple(design, &load_cases);
    select_teeth(design, &couplings)
}

/// The smallest S_H/S_Hmin and S_F/S_Fmin of a stage rating (None when any governing value is
/// not finite: `f64::min` would drop a NaN, and the governing rows put a negative NaN first,
/// so a margin over the rest could exceed the best-only search's bound of the set and the two
/// searches choose differently; final review, review-15b).
pub(crate) fn strength_margin(r: &rating::planetary::StageRating) -> Option<gears::ranking::StrengthMargin> {
    let contact = least_finite(r.governing.iter().map(|g| g.s_h / r.min_safety.0))?;
    let bending = least_finite(r.governing.iter().map(|g| g.s_f / r.min_safety.1))?;
    Some(gears::ranking::StrengthMargin { contact, bending })
}

/// The least of `values`, or None when any is not finite or there is none.
fn least_finite(values: impl Iterator<Item = f64>) -> Option<f64> {
    let mut least = f64::INFINITY;
    for v in values {
        if !v.is_finite() {
            return None;
        }
        least = least.min(v);
    }
    least.is_finite().then_some(least)
}

/// The gear stage, with the stage rating as the quick rating of the ranking's strength gate
/// and of the `strength` objective.
fn select_teeth(design: &Design, couplings: &[CaseCoupling]) -> GearStage {
    let rate =
        |g: &gears::stage::GearSet| with_quiet(|| strength_margin(&rating::planetary::rate(design, g, couplings)));
    teeth::select_rated(design, sun_load(couplings), Some(&rate))
}

/// `select_teeth` for a sweep: the best set only, from the search `memo` (see
/// [`teeth::Memo`]), the one `select_teeth` chooses; with the strength gate's rating of the
/// chosen set, which in a quiet run is the rating stage's own (so it is not run twice). A set
/// that surely ranks after the best found so far is not rated whole ([`gears::ranking::Gate`]):
/// the rating of one mesh at one load point bounds its margin ([`strength_bound`]).
pub fn select_teeth_memo(
    design: &Design,
    couplings: &[CaseCoupling],
    memo: &mut teeth::Memo,
) -> (GearStage, Option<rating::planetary::StageRating>) {
    let rated = std::cell::RefCell::new(Vec::new());
    // The whole set, not its tooth counts and module alone: a search may try several helix
    // angles or profile shifts at one module.
    let key = |g: &gears::stage::GearSet| {
        let x = [g.sun.profile_shift, g.planet.profile_shift, g.ring.profile_shift];
        (g.teeth, g.planets, g.normal_module_mm, g.helix_angle_deg, g.center_distance_mm, x)
    };
    let rate = |g: &gears::stage::GearSet| {
        let r = with_quiet(|| rating::planetary::rate(design, g, couplings));
        let m = strength_margin(&r);
        let point = tightest_point(couplings, &r);
        // Kept to be handed back (below) only in a quiet run; a loud one rates the stage again
        // with its texts (review-19 L2: it kept every rating to drop them all).
        if quiet() {
            rated.borrow_mut().push((key(g), r));
        }
        (m, point)
    };
    let bound = |g: &gears::stage::GearSet, point: usize| with_quiet(|| strength_bound(design, couplings, g, point));
    let gate = gears::ranking::Gate { rate: &rate, bound: &bound };
    let stage = teeth::select_memo(design, sun_load(couplings), Some(&gate), memo);
    let chosen = stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref());
    let rating = chosen.filter(|_| quiet()).and_then(|g| {
        let mut all = rated.borrow_mut();
        let at = all.iter().position(|(k, _)| *k == key(g))?;
        Some(all.swap_remove(at).1)
    });
    (stage, rating)
}

/// The part of a stage rating `r` over `couplings` (numbered as [`strength_bound`] takes it:
/// a load point's mesh) whose rows give the smallest min(S_H/S_Hmin, S_F/S_Fmin); None
/// without rows.
pub fn tightest_point(couplings: &[CaseCoupling], r: &rating::planetary::StageRating) -> Option<usize> {
    let (s_h_min, s_f_min) = r.min_safety;
    let margin = |row: &rating::planetary::RatingRow| (row.s_h / s_h_min).min(row.s_f / s_f_min);
    let row = r.rows.iter().min_by(|a, b| margin(a).total_cmp(&margin(b)))?;
    let case = couplings.iter().position(|c| c.name == row.load_case)?;
    let side = usize::from(row.side == Some(ids::Side::Inner));
    Some(4 * case + 2 * side + usize::from(row.mesh == ids::MeshId::PlanetRing))
}

/// min(S_H/S_Hmin, S_F/S_Fmin) over the two rows (both gears) that
/// [`rating::planetary::rate`] gives set `g` in one mesh at one load point, rated alone by the
/// same code: never below the least over every row, `strength_margin`'s min(contact,
/// bending). `part` is 4 × the load case's index in `couplings`, + 2 for its inner side, + 1
/// for the planet–ring mesh. A symmetric case's inner side is its outer side's rows (the stage
/// rating copies them). None when the point is not rated (no such case, no sun torque) or its
/// margin is not finite.
pub fn strength_bound(
    design: &Design,
    couplings: &[CaseCoupling],
    g: &gears::stage::GearSet,
    part: usize,
) -> Option<f64> {
    let (case, spec) = (couplings.get(part / 4)?, design.load_cases.get(part / 4)?);
    let (outer, inner) = (&case.outer, &case.inner);
    // The inner side of a symmetric case (a pivot turn) is rated as its outer side, whose rows
    // `rating::planetary::rate` copies when it rated them (the same test).
    let symmetric = (inner.sun_torque_nm.abs() - outer.sun_torque_nm.abs()).abs() < 1e-12
        && inner.propulsion.speed_rpm == outer.propulsion.speed_rpm
        && inner.ring_speed_rpm == outer.ring_speed_rpm
        && outer.sun_torque_nm.abs() > 0.0;
    let s = if part % 4 >= 2 && !symmetric { inner } else { outer };
    let t_sun = s.sun_torque_nm.abs();
    if t_sun <= 0.0 {
        return None;
    }
    // The point's loads and cycles as the stage rating finds them.
    let r = &design.rating;
    let hours = r.life_h * spec.life_share_pct / 100.0 / 2.0;
    let sp = gears::kinematics::speeds(g.teeth, s.propulsion.speed_rpm, s.ring_speed_rpm);
    let n_p = f64::from(g.planets);
    let cycles = [
        units::load_cycles(sp.sun_relative_rpm.abs(), hours) * n_p,
        units::load_cycles(sp.planet_relative_rpm.abs(), hours),
        units::load_cycles(sp.ring_relative_rpm.abs(), hours) * n_p,
    ];
    let f_t = units::N_PER_NM_PER_MM_DIAMETER * t_sun / (g.sun.reference_diameter_mm * n_p);
    let none = rating::Overrides::new();
    let inputs = rating::planetary::pair_inputs(design, g, cycles, f_t, &sp, &none);
    let mesh = part % 2;
    let rated = match r.planetary_k_v {
        // Each mesh rated alone with its own K_v, as `rating::planetary::rate_prepared` rates it.
        // The mesh shared with the sweep's store, not copied out of it.
        design::PlanetaryKv::PerMesh => {
            rating::reuse::prepared_shared(rating::Method::default(), &inputs[mesh]).rate(&inputs[mesh].load())
        }
        // K_v of the larger mesh: both are needed.
        design::PlanetaryKv::LargerOfMeshes => {
            let [sp_in, pr_in] = inputs;
            let [a, b] = rating::planetary::rate_meshes(&sp_in, &pr_in, r.planetary_k_v);
            if mesh == 0 { a } else { b }
        }
    };
    least_finite_margin(rated.gears.iter().map(|gr| [gr.s_h / r.min_safety_contact, gr.s_f / r.min_safety_bending]))
}

/// The least of the margins `pairs` (each gear's S_H/S_Hmin and S_F/S_Fmin), or None when any is
/// not finite or there is none: a bound over a NaN row is unknown, and such a set is rated
/// whole, where [`strength_margin`] gives it no margin (review-14, review-15b).
fn least_finite_margin(pairs: impl Iterator<Item = [f64; 2]>) -> Option<f64> {
    least_finite(pairs.flatten())
}

/// A warning when the vehicle's drive ratio i_g and the planetary stage's ratio disagree by more
/// than 0.5 %: the paper's section 3.2 makes the stage the drive from motor to sprocket, so
/// i_g = 1 + z_ring / z_sun. The load cases turn track force into motor torque and sprocket
/// speed into motor speed with i_g (the paper's Eqs. (5) and (6)), while the coupling and the
/// ratings turn motor speed and torque into the sun's with the stage's ratio; with two
/// different ratios the motor torques and the sun's load are inconsistent by their quotient.
fn drive_ratio_warning(design: &Design) -> Option<Note> {
    let ratio = 1.0 + design.planetary.k();
    let i_g = design.vehicle.drive_ratio;
    let off_pct = (ratio / i_g - 1.0) * 100.0;
    (off_pct.abs() > 0.5).then(|| {
        Note::warning(detail!(
            "vehicle.drive_ratio = {i_g} differs from the planetary stage's ratio {ratio:.4} by {off_pct:+.1} %: the load cases turn track force into motor torque with the drive ratio (Eqs. (5), (6)), the coupling and the ratings use the stage's ratio, so the motor torques and the sun's load disagree by that much; set vehicle.drive_ratio = {ratio:.4} when the stage drives the sprocket directly (section 3.2), or give the stage the drive's ratio"
        ))
        .citing("the paper's section 3.2, Eqs. (5) and (6)")
    })
}

/// Runs the whole pipeline on a validated design.
pub fn analyse(design: Design) -> Analysis {
    analyse_staged(design, |d, c| (select_teeth(d, c), None))
}

/// [`analyse`] with the gear stage given by `stage` (from the design and its couplings), and
/// with it, when it has one, the rating of its chosen set: a sweep passes one that reuses the
/// tooth-count search of an earlier variant. A design with `load_cases_from = "simulation"`
/// runs [`analyse`]'s two passes instead (the stage is searched afresh).
pub(crate) fn analyse_staged(
    design: Design,
    stage: impl FnOnce(&Design, &[CaseCoupling]) -> (GearStage, Option<rating::planetary::StageRating>),
) -> Analysis {
    analyse_staged_from(design, None, stage)
}

/// What an analysis computes from the sections of [`CASES_READ`] alone (and `load_cases_from`
/// = "file"): R0, the load cases, their couplings and the device torques. A sweep that re-reads
/// none of those sections has the base design's in every variant (the rule `whatif::audit`
/// takes their verdict by, tested section by section), so a worker hands each variant the
/// last one's instead of computing them again (issue 14); one that re-reads none of
/// [`LOAD_CASES_READ`] hands on R0 and the load cases.
pub(crate) struct Cases {
    /// R0 of Eq. (7).
    pub r0_m: Option<f64>,
    /// The load cases.
    pub load_cases: Vec<LoadCase>,
    /// Their couplings and the device torques; None when only R0 and the load cases are kept
    /// (a sweep that re-reads a section of [`CASES_READ`] but none of [`LOAD_CASES_READ`]).
    pub coupled: Option<(Vec<CaseCoupling>, Devices)>,
}

impl Cases {
    /// The cases of `a`, moved out of it: R0 and the load cases, and with `coupled` its
    /// couplings and device torques too (review-18b F3: a sweep that hands on only R0 and the
    /// load cases cloned the device torques to drop them).
    pub(crate) fn of(a: &mut Analysis, coupled: bool) -> Cases {
        Cases {
            r0_m: a.r0_m,
            load_cases: std::mem::take(&mut a.load_cases),
            coupled: coupled.then(|| (std::mem::take(&mut a.couplings), a.devices.clone())),
        }
    }
}

/// [`analyse_staged`] with `cases`, when given, as the design's [`Cases`]: the caller's word
/// that they are what the design's sections of [`CASES_READ`] give (a sweep's worker passes the
/// last variant's when its sweep re-reads none of them). A simulated design ignores them.
pub(crate) fn analyse_staged_from(
    design: Design,
    cases: Option<Cases>,
    stage: impl FnOnce(&Design, &[CaseCoupling]) -> (GearStage, Option<rating::planetary::StageRating>),
) -> Analysis {
    match design.load_cases_from {
        design::LoadCasesFrom::File => analyse_with(design, Vec::new(), cases, stage),
        design::LoadCasesFrom::Simulation => analyse_simulated(design),
    }
}

/// `load_cases_from = "simulation"`: the file's load cases size the devices the simulation runs
/// with; every manoeuvre simulated with the device adds its peaks as load cases
/// ([`simulate::cases`]), and the pipeline runs again on both; the simulated engagements of
/// the EM clutches and the brake are checked against the engagement each device was sized for.
fn analyse_simulated(design: Design) -> Analysis {
    let fresh = |d: &Design, c: &[CaseCoupling]| (select_teeth(d, c), None);
    let first = analyse_with(design.clone(), Vec::new(), None, fresh);
    let start = simulate::Capacities::from_devices(&first.device_results);
    // The simulated peaks size the devices, the resized devices change the simulation: iterated
    // to a fixed point (simulate::cases::fixed_point).
    let fixed = simulate::cases::fixed_point(&design, &design.name, start, |sim| {
        let extra = sim.specs.iter().cloned().zip(sim.cases.iter().cloned()).collect();
        let a = analyse_with(design.clone(), extra, None, fresh);
        let caps = simulate::Capacities::from_devices(&a.device_results);
        (a, caps)
    });
    let (mut a, sim, sizing) = match fixed {
        Ok(x) => x,
        Err(e) => {
            let mut a = first;
            a.checks.push(Check {
                name: "load cases from the simulation".into(),
                pass: false,
                detail: detail!("not simulated: {e}"),
            });
            return a;
        }
    };
    sizing_findings(&mut a, sim.cases.len(), sim.runs.len(), &sizing);
    a.simulation_sizing = Some(sizing);
    engagement_energy_checks(&mut a, &simulate::cases::engagement_energy(&sim.runs));
    a
}

/// The note on the load cases the simulation added and the check that the device sizing
/// against the simulation converged.
fn sizing_findings(a: &mut Analysis, added: usize, runs: usize, sizing: &simulate::cases::Sizing) {
    let last = sizing.passes.last().map_or(0.0, |p| p.largest_change);
    // A quiet run keeps no note (review-19 L1).
    if !quiet() {
        a.notes.push(Note::info(detail!(
        "load_cases_from = \"simulation\": {added} load cases from {} manoeuvres simulated with the device (docs/simulation.md); the devices sized against the simulation in {} passes ({}), to a tolerance of {} %: {}",
        runs,
        sizing.passes.len(),
        if sizing.converged { "converged" } else { "not converged" },
        100.0 * sizing.tolerance,
        sizing.history()
    )));
    }
    let tol_pct = 100.0 * sizing.tolerance;
    a.checks.push(Check {
        name: "device sizing against the simulation: converged".into(),
        pass: sizing.converged,
        detail: if sizing.converged {
            detail!(
                "{} passes, the last changed the sizes by {:.2} % (simulation.sizing_tolerance: {tol_pct} %)",
                sizing.passes.len(),
                100.0 * last
            )
        } else {
            detail!(
                "not converged: simulation.sizing_max_passes = {} passes, and the last still changed the {} by {:.2} % (simulation.sizing_tolerance: {tol_pct} %); the devices and the load cases are those of the last pass. A device that keeps growing slips at its capacity in every pass: bound it with its table (clutch_1, clutch_2, brake_1: max_friction_diameter_mm or a given pack), or raise simulation.sizing_max_passes",
                sizing.max_passes,
                sizing.passes.last().map_or("", |p| p.changed.as_str()),
                100.0 * last
            )
        },
    });
}

/// Each device's simulated engagement energy (the largest of one engagement, how many, in which
/// manoeuvre) against the energy it was sized for, with the temperature rise and the wear life
/// scaled to it.
fn engagement_energy_checks(a: &mut Analysis, energies: &[(f64, u32, String)]) {
    let devices = [
        ("EM clutch 1", &a.device_results.clutch_1),
        ("EM clutch 2", &a.device_results.clutch_2),
        ("brake 1", &a.device_results.brake_1),
    ];
    for ((name, r), &(w_sim, count, ref manoeuvre)) in devices.into_iter().zip(energies) {
        let Some(eng) = &r.engagement else { continue };
        if count == 0 {
            continue;
        }
        // The adiabatic temperature rise and the wear life scale with the energy of one
        // engagement (clutch::engagement).
        let scale = if eng.energy_j > 0.0 { w_sim / eng.energy_j } else { f64::INFINITY };
        let wear = eng
            .wear_life_engagements
            .filter(|_| w_sim > 0.0 && scale.is_finite())
            .map_or(String::new(), |n| detail!("; wear life {:.3e} engagements at that energy", n / scale));
        let rise = if scale.is_finite() {
            detail!(
                ", a temperature rise of {:.1} K against {:.1} K",
                eng.temperature_rise_k * scale,
                eng.temperature_rise_k
            )
        } else {
            String::new()
        };
        a.checks.push(Check {
            name: detail!("{name}: simulated engagement energy"),
            pass: w_sim <= eng.energy_j,
            detail: detail!(
                "{} ({count} engagements over the manoeuvres) against the {:.0} J it was sized for{rise}{wear}",
                if manoeuvre.is_empty() {
                    "no slip: every engagement locked at once".to_string()
                } else {
                    detail!("{w_sim:.0} J in one engagement (\"{manoeuvre}\")")
                },
                eng.energy_j
            ),
        });
    }
}

/// The pipeline on the file's load cases and `extra` ones (a specification and its computed
/// load case each), or on `kept` cases ([`analyse_staged_from`]; with no `extra`).
fn analyse_with(
    mut design: Design,
    extra: Vec<(design::LoadCaseSpec, LoadCase)>,
    kept: Option<Cases>,
    stage: impl FnOnce(&Design, &[CaseCoupling]) -> (GearStage, Option<rating::planetary::StageRating>),
) -> Analysis {
    let Cases { r0_m, load_cases, coupled } = match kept.filter(|_| extra.is_empty()) {
        Some(k) => k,
        None => {
            let mut load_cases = steering::load_cases(&design);
            for (spec, case) in extra {
                design.load_cases.push(spec);
                load_cases.push(case);
            }
            Cases { r0_m: steering::r0_m(&design), load_cases, coupled: None }
        }
    };
    let (couplings, devices) = coupled.unwrap_or_else(|| {
        let couplings = coupling::couple(&design, &load_cases);
        let devices = coupling::devices(&couplings);
        (couplings, devices)
    });
    // A quiet run (a sweep's variant) keeps no note: the sweep reads its verdicts and numbers,
    // and names the failures it reports from a run that is not quiet (issue 14: the notes'
    // copies and K_γ's note, formatted, were about 5 k instructions of a variant).
    let loud = !quiet();
    let mut notes: Vec<Note> = Vec::new();
    if loud {
        notes.extend(check::info_notes(&design.notes));
        notes.extend(drive_ratio_warning(&design));
    }
    let mut checks = Vec::new();
    traction_checks(&couplings, &mut checks, &mut notes);
    let (gear_stage, rated) = stage(&design, &couplings);
    gear_set_checks(&gear_stage, &mut checks, &mut notes);
    // A stage whose meshes are not concentric has no common centre distance: its meshes
    // cannot both be rated (the campaign of issue 9 found "planet–ring NaN mm"), so the rating
    // stops and the failed condition is the verdict's reason. Downstream stages (devices,
    // life, drawings) take only a set that can be assembled.
    let chosen_set = gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref());
    let gear_set = chosen_set.filter(|g| g.blocking_failure().is_none());
    let rating = gear_set.map(|g| rated.unwrap_or_else(|| rating::planetary::rate(&design, g, &couplings)));
    if let Some(b) = chosen_set.and_then(|g| g.blocking_failure()) {
        checks.push(Check {
            name: "rating".into(),
            pass: false,
            detail: detail!("not rated: the gear set fails its {} condition ({})", b.name, b.detail),
        });
    }
    if let Some(r) = &rating {
        rating_findings(r, &mut checks, &mut notes);
    }
    let device_results = clutch::size_devices(&design, &couplings, gear_set);
    device_checks(&device_results, &mut checks);
    let life = gear_set.map(|g| duty::stage::life(&design, g, &couplings, &device_results));
    if let Some(l) = &life {
        checks.extend(duty::checks(l));
        notes.extend(check::info_notes(&l.notes).filter(|_| loud));
    }
    let drawings = gear_set.map(|g| stage_drawings(&design, g));
    if let Some(d) = &drawings {
        checks.extend(named_checks(gears::measurement::checks(d)));
        notes.extend(check::info_notes(&d.notes).filter(|_| loud));
    }
    let rated_set = gear_set.filter(|_| rating.is_some());
    let scuffing = rating.as_ref().zip(rated_set).map(|(r, g)| stage_scuffing(&design, r, g));
    if let Some(s) = &scuffing {
        checks.extend(named_checks(rating::scuffing::checks(s)));
        notes.extend(s.notes.iter().filter(|_| loud).cloned());
    }
    let efficiency =
        rated_set.map(|g| rating::efficiency::drivetrain_cases(&design, g, &couplings)).unwrap_or_default();
    if let Some(e) = efficiency.first().filter(|_| loud) {
        notes.extend(crate::check::info_notes(&e.efficiency.notes));
    }
    Analysis {
        design,
        r0_m,
        load_cases,
        couplings,
        devices,
        gear_stage,
        rating,
        device_results,
        life,
        drawings,
        scuffing,
        efficiency,
        checks,
        notes,
        simulation_sizing: None,
    }
}

/// Whether each load case's traction demand is met, and the coupling's notes (none in a quiet
/// run).
fn traction_checks(couplings: &[CaseCoupling], checks: &mut Vec<Check>, notes: &mut Vec<Note>) {
    let loud = !quiet();
    for c in couplings {
        notes.extend(check::info_notes(&c.notes).filter(|_| loud));
        let detail = if c.met() {
            detail!("met; outer coupling {}, inner {}", c.outer.mode.as_str(), c.inner.mode.as_str())
        } else {
            detail!(
                "short: outer {:.1} N·m / {:.1} kW, inner {:.1} N·m / {:.1} kW",
                c.outer.unmet_torque_nm,
                c.outer.unmet_power_kw,
                c.inner.unmet_torque_nm,
                c.inner.unmet_power_kw
            )
        };
        checks.push(Check { name: detail!("traction demand met: {}", c.name), pass: c.met(), detail });
    }
}

/// Whether the tooth counts were found and the gear set built, with its conditions and notes
/// (none in a quiet run).
fn gear_set_checks(gear_stage: &GearStage, checks: &mut Vec<Check>, notes: &mut Vec<Note>) {
    let Some(c) = &gear_stage.chosen else {
        checks.push(Check { name: "gear set: tooth counts".into(), pass: false, detail: gear_stage.choice.clone() });
        return;
    };
    // A set that cannot be assembled (planets collide, meshes not concentric) is built as
    // geometry but is not a gear set: the check fails and names the condition.
    let blocking = c.gear_set.as_ref().and_then(|g| g.blocking_failure());
    checks.push(Check {
        name: "gear set: built".into(),
        pass: c.gear_set.is_some() && blocking.is_none(),
        detail: match blocking {
            Some(b) => {
                detail!("cannot be assembled: the {} condition fails ({}); not rated or drawn", b.name, b.detail)
            }
            None => c.reason.clone(),
        },
    });
    if let Some(g) = &c.gear_set {
        checks.extend(g.conditions.iter().map(|cond| cond.within("gear set")));
        notes.extend(check::info_notes(&g.notes).filter(|_| !quiet()));
    }
}

/// The stage rating's checks and notes: the governing safeties against their minimums, no load
/// case in a mesh's main resonance range (ISO 6336-1:2006 6.5) and K_γ against the usual value
/// of the planet count (the notes not in a quiet run).
fn rating_findings(r: &rating::planetary::StageRating, checks: &mut Vec<Check>, notes: &mut Vec<Note>) {
    checks.extend(r.governing.iter().flat_map(|g| planetary_stage::governing_checks(g, r.min_safety, true)));
    checks.extend(r.resonance.iter().map(|m| m.check()));
    if !quiet() {
        notes.extend(r.notes.iter().cloned());
        notes.extend(r.k_gamma_note.as_ref().map(|k| k.note()));
    }
}

/// Each device's checks, named after the device.
fn device_checks(r: &clutch::DeviceResults, checks: &mut Vec<Check>) {
    for (name, r) in [("EM clutch 1", &r.clutch_1), ("EM clutch 2", &r.clutch_2), ("brake 1", &r.brake_1)] {
        checks.extend(r.checks.iter().map(|c| c.within(name)));
    }
}

/// A stage's drawing data. The drivetrain gives no blanks: solid sun and planet, the ring's rim
/// assumed (a note). Reused in a sweep when everything they read is an earlier variant's
/// ([`DrawingKey`]: a sweep of the rating's hours, the load cases or the devices keeps the gear
/// set, and with it the drawings); audited once, when made.
fn stage_drawings(design: &Design, g: &gears::stage::GearSet) -> gears::measurement::Drawings {
    let (m, mat) = (&design.manufacturing, &design.materials);
    let quiet = quiet();
    let cuts = [g.sun.cut, g.planet.cut, g.ring.cut];
    let grades = design.rating.accuracy_grades;
    let densities = [mat.sun.density_kg_m3, mat.planet.density_kg_m3, mat.ring.density_kg_m3].map(f64::to_bits);
    rating::reuse::Recent::get_or_by(
        &DRAWINGS,
        |(q, c, meshes, gr, specs, center, rho)| {
            *q == quiet
                && *c == cuts
                && *gr == grades
                && *rho == densities
                && *center == m.center_distance
                && meshes[0] == g.sun_planet
                && meshes[1] == g.planet_ring
                && *specs == m.gears
        },
        || {
            (
                quiet,
                cuts,
                [g.sun_planet.clone(), g.planet_ring.clone()],
                grades,
                m.gears.clone(),
                m.center_distance,
                densities,
            )
        },
        || {
            let mut d = stage_drawings_fresh(design, g);
            if rating::reuse::on() {
                d.audit = finite::Verdict::of(&d);
            }
            d
        },
    )
}

/// What [`stage_drawings`] reads: whether its texts are written, the set's cut sun, planet and
/// ring and its two meshes, the accuracy grades, each gear's manufacturing inputs, the centre
/// distance tolerance and the three materials' densities (as bits).
type DrawingKey = (
    bool,
    [gears::mesh::CutGear; 3],
    [gears::mesh::Mesh; 2],
    [u32; 3],
    Vec<design::manufacturing::GearSpec>,
    Option<design::manufacturing::CenterDistanceSpec>,
    [u64; 3],
);

thread_local! {
    static DRAWINGS: std::cell::RefCell<rating::reuse::Recent<DrawingKey, gears::measurement::Drawings>> =
        const { std::cell::RefCell::new(rating::reuse::Recent::new(4)) };
}

/// Forgets this thread's reused drawings (after a panic in a sweep's worker).
pub(crate) fn clear_reuse() {
    rating::reuse::Recent::clear(&DRAWINGS);
}

/// [`stage_drawings`] computed.
fn stage_drawings_fresh(design: &Design, g: &gears::stage::GearSet) -> gears::measurement::Drawings {
    let m = &design.manufacturing;
    let mut d = gears::measurement::stage_drawings(g, design.rating.accuracy_grades, &m.gears, m.center_distance);
    let solid =
        gears::body::BlankShape { bore_diameter_mm: 0.0, web_ratio: None, rim_modules: None, outer_diameter_mm: None };
    let mat = &design.materials;
    d.add_bodies(&[
        (ids::GearId::Sun.into(), &g.sun.cut, solid, mat.sun.density_kg_m3),
        (ids::GearId::Planet.into(), &g.planet.cut, solid, mat.planet.density_kg_m3),
        (ids::GearId::Ring.into(), &g.ring.cut, solid, mat.ring.density_kg_m3),
    ]);
    d
}

/// A rated stage's scuffing over its rating rows (R_a as the efficiency takes it).
fn stage_scuffing(
    design: &Design,
    r: &rating::planetary::StageRating,
    g: &gears::stage::GearSet,
) -> rating::scuffing::ScuffingSummary {
    let rz = design.rating.flank_roughness_rz_um;
    let ra = design.efficiency.ra_um(rz);
    let nu40 = design.rating.lubricant_viscosity_40c_mm2_s;
    planetary_stage::stage_scuffing(&design.scuffing, &design.materials, g, &r.rows, nu40, ra, rz)
}

/// Checks given as (name, pass, detail), as [`Check`]s.
fn named_checks(list: Vec<(String, bool, String)>) -> impl Iterator<Item = Check> {
    list.into_iter().map(|(name, pass, detail)| Check { name: detail!("{name}"), pass, detail: detail!("{detail}") })
}

/// The design sections a top-level result field is computed from, for the message of a
/// non-finite result.
fn inputs_behind(field: &str) -> &'static str {
    let top = field.split(['.', '[']).next().unwrap_or("");
    match top {
        "design" => "the design as read",
        "r0_m" | "load_cases" => "[vehicle], [model] and [[load_cases]]",
        "couplings" | "devices" => {
            "[vehicle], [[load_cases]], [propulsion_motor], [steering_motor], [coupling] and planetary.target_ratio or teeth"
        }
        "gear_stage" => "[planetary], [basic_rack], [module_sizing] and the sun torque of the load cases",
        "rating" => "[rating], [materials], the gear set and the load cases",
        "device_results" => "[clutch_1], [clutch_2], [brake_1], the gear set and the load cases",
        // Gear-pair designs.
        "mesh" => "[pair] and [basic_rack]",
        "load_cycles" => "[load]",
        _ => "the design's inputs",
    }
}

/// The finiteness audit of any result: the first NaN or infinity becomes an error naming the
/// field and the inputs behind it. `path` is the design file, for the message.
pub fn audit_finite<T: Serialize>(path: &str, result: &T) -> Result<(), error::AnalysisError> {
    audit_finite_with(path, result, inputs_behind)
}

/// The design sections a top-level field of a gear-pair result is computed from (issue 9: the
/// drivetrain's sections were named for a gear-pair design).
fn pair_inputs_behind(field: &str) -> &'static str {
    match field.split(['.', '[']).next().unwrap_or("") {
        "design" => "the design as read",
        "mesh" | "gears" | "geometry" | "pair_geometry" | "tip_shortening_mm" => {
            "[pair], [pinion], [wheel] and [basic_rack]"
        }
        "rating" => "[pair], [pinion], [wheel], [materials], [rating] and [load]",
        "load_cycles" => "[load]",
        "life" => "[duty], [load] and the rating",
        "drawings" => "[manufacturing], [pinion], [wheel] and the geometry",
        "efficiency" => "[efficiency], [rating] and [load]",
        "scuffing" => "[scuffing], [rating], [load] and the geometry",
        _ => "the design's inputs",
    }
}

fn audit_finite_with<T: Serialize>(
    path: &str,
    result: &T,
    inputs_behind: fn(&str) -> &'static str,
) -> Result<(), error::AnalysisError> {
    match finite::first_non_finite(result) {
        None => Ok(()),
        Some(f) => Err(error::AnalysisError::NonFinite {
            path: path.to_string(),
            inputs: inputs_behind(&f.path).to_string(),
            value: f.value.to_string(),
            field: f.path,
        }),
    }
}

/// [`analyse`], then the finiteness audit: what the CLI and the sweeps run, so that no NaN or
/// infinity reaches a report or a ranking. `path` is the design file, for the message.
pub fn analyse_checked(path: &str, design: Design) -> Result<Analysis, error::AnalysisError> {
    let a = analyse(design);
    audit_finite(path, &a)?;
    Ok(a)
}

/// [`analyse_pair`], then the finiteness audit.
pub fn analyse_pair_checked(path: &str, d: design::pair::PairDesign) -> Result<PairAnalysis, error::AnalysisError> {
    let a = analyse_pair(d);
    // A bore at or beyond the root circle leaves no rim under the teeth (the masses of the
    // rating and of the drawing data stop being physical): refused with its key and d_f.
    let bores = [("pinion.bore_diameter_mm", 0), ("wheel.bore_diameter_mm", 1)]
        .iter()
        .filter_map(|(key, k)| gears::body::bore_problem(key, &a.gears[*k], a.design.gears[*k].blank.bore_diameter_mm))
        .collect::<Vec<_>>();
    if !bores.is_empty() {
        return Err(error::AnalysisError::Geometry { path: path.to_string(), message: bores.join("; ") });
    }
    // Derived quantities checked where they stand: a transverse contact ratio at or below zero
    // means the tips do not reach the line of action (a tip below the reference or base
    // circle), and no ISO 6336 factor is defined for it.
    let e = a.mesh.contact_ratio_alpha;
    if e.is_nan() || e <= 0.0 {
        return Err(error::AnalysisError::Geometry {
            path: path.to_string(),
            message: format!(
                "the pair's transverse contact ratio ε_α = {e:.3} is not positive: the tips do not reach the line of action; from pair.normal_module_mm, the teeth, the profile shifts and pair.pinion_tip_diameter_mm / pair.wheel_tip_diameter_mm: give tips above the reference circles"
            ),
        });
    }
    audit_finite_with(path, &a, pair_inputs_behind)?;
    Ok(a)
}

/// The rating of a gear-pair design (`[design] kind = "gear_pair"`).
#[derive(Debug, Clone, Serialize)]
pub struct PairAnalysis {
    /// The design.
    pub design: design::pair::PairDesign,
    /// The mesh geometry.
    pub mesh: gears::mesh::Mesh,
    /// Pinion and wheel as cut.
    pub gears: [gears::mesh::CutGear; 2],
    /// Single-gear geometry of pinion and wheel (ISO 21771).
    pub geometry: [gears::stage::GearReport; 2],
    /// The pair's geometry beyond its mesh (points B and D, path of contact).
    pub pair_geometry: gears::pair::PairGeometry,
    /// Tip shortening k m_n applied to the external tips the design did not give, mm (<= 0).
    pub tip_shortening_mm: f64,
    /// Both gears' ratings and the mesh factors.
    pub rating: rating::PairRating,
    /// Load cycles of pinion and wheel.
    pub load_cycles: [f64; 2],
    /// Life over the load spectrum (`[duty]`), when the design gives one.
    pub life: Option<duty::DutyResult>,
    /// Drawing data of pinion and wheel and the mesh's backlash.
    pub drawings: gears::measurement::Drawings,
    /// Mesh power loss and efficiency at the design's load.
    pub efficiency: rating::efficiency::Efficiency,
    /// Scuffing by the flash and integral temperature methods (ISO/TS 6336-20/-21:2017).
    pub scuffing: rating::scuffing::ScuffingSummary,
    /// Every check.
    pub checks: Vec<Check>,
}

impl PairAnalysis {
    /// Whether every check passes.
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }
}

/// Rates a gear-pair design with the same ISO 6336 core as the planetary stage.
pub fn analyse_pair(d: design::pair::PairDesign) -> PairAnalysis {
    let geo = rating::gear_pair::geometry(&d);
    let n1 = units::load_cycles(d.pinion_speed_rpm, d.life_h);
    let n2 = n1 * f64::from(d.pinion_teeth) / f64::from(d.wheel_teeth);
    let none = rating::Overrides::new();
    let at = rating::gear_pair::LoadPoint {
        torque_nm: d.pinion_torque_nm,
        speed_rpm: d.pinion_speed_rpm,
        cycles: [n1, n2],
        k_a: d.application_factor,
        beyond: d.beyond_endurance,
    };
    let mut r = rating::gear_pair::rate(&d, &geo, at, d.overrides.get(&design::PairScope::Mesh).unwrap_or(&none));
    let mut checks = pair_safety_checks(&d, &r);
    let life = d.duty.as_ref().map(|duty| duty::pair::life(&d, duty));
    if let Some(l) = &life {
        checks.extend(duty::checks(l));
    }
    checks.extend(wheel_rim_check(&d, &geo, &mut r));
    let (hf, rho_fp) = (d.basic_rack.dedendum_coefficient, d.basic_rack.root_radius_coefficient);
    let geometry = [
        gears::stage::gear_report(&geo.g1, ids::GearKind::External, hf, rho_fp),
        gears::stage::gear_report(&geo.g2, ids::GearKind::of(d.internal_wheel), hf, rho_fp),
    ];
    let pair_geometry = gears::pair::geometry(&geo.g1, &geo.g2, &geo.mesh);
    let drawings = pair_drawings(&d, &geo);
    checks.extend(named_checks(gears::measurement::checks(&drawings)));
    let (efficiency, ra_um) = pair_efficiency(&d, &geo);
    let scuffing = pair_scuffing(&d, &geo, &r, ra_um);
    checks.extend(named_checks(rating::scuffing::checks(&scuffing)));
    PairAnalysis {
        design: d,
        mesh: geo.mesh,
        gears: [geo.g1, geo.g2],
        geometry,
        pair_geometry,
        tip_shortening_mm: geo.tip_shortening_mm,
        rating: r,
        load_cycles: [n1, n2],
        life,
        drawings,
        efficiency,
        scuffing,
        checks,
    }
}

/// Contact and bending of each gear against S_Hmin and S_Fmin, and the mesh outside its main
/// resonance range (ISO 6336-1:2006 6.5).
fn pair_safety_checks(d: &design::pair::PairDesign, r: &rating::PairRating) -> Vec<Check> {
    let mut checks = Vec::new();
    for (name, g) in [("pinion", &r.gears[0]), ("wheel", &r.gears[1])] {
        checks.push(Check {
            name: detail!("contact: {name}"),
            pass: g.s_h >= d.min_safety.0,
            detail: safety_text("S_H", g.s_h, d.min_safety.0, 4),
        });
        checks.push(Check {
            name: detail!("bending: {name}"),
            pass: g.s_f >= d.min_safety.1,
            detail: safety_text("S_F", g.s_f, d.min_safety.1, 4),
        });
    }
    checks.push(Check::new(
        "resonance: mesh",
        !r.resonance.in_main_range(),
        detail!("at {} 1/min: {}", d.pinion_speed_rpm, r.resonance.detail()),
    ));
    checks
}

/// An internal wheel's rim below its root, against 3.5 m_n (None for an external wheel or one
/// without an outer diameter): ISO 6336-3:2006 has no rim factor Y_B, so a thinner rim is not
/// rated but fails this check with a note in the rating.
fn wheel_rim_check(
    d: &design::pair::PairDesign,
    geo: &rating::gear_pair::PairGeometry,
    r: &mut rating::PairRating,
) -> Option<Check> {
    let (true, Some(outer)) = (d.internal_wheel, d.gears[1].outer_diameter_mm) else { return None };
    let m_n = d.normal_module_mm;
    let s_r = 0.5 * (outer - geo.g2.root_diameter_mm.abs());
    let rim = gears::stage::MIN_RIM_MODULES;
    let ok = s_r >= rim * m_n;
    let detail = detail!(
        "s_R = (D_o − d_f)/2 = ({outer} − {:.3})/2 = {s_r:.3} mm = {:.2} m_n {} {rim} m_n",
        geo.g2.root_diameter_mm.abs(),
        s_r / m_n,
        if ok { ">=" } else { "<" }
    );
    if !ok {
        r.notes.push(
            detail!(
                "thin wheel rim: {detail}; ISO 6336-3:2006 has no rim factor Y_B, so its root stress does not include the rim's bending: rate this wheel by another method (e.g. ISO 6336-3:2019 Y_B or a finite-element analysis)"
            )
            .into(),
        );
    }
    Some(Check { name: "wheel rim thickness".into(), pass: ok, detail })
}

/// A pair's drawing data, with each gear's body from its blank.
fn pair_drawings(d: &design::pair::PairDesign, geo: &rating::gear_pair::PairGeometry) -> gears::measurement::Drawings {
    let mut drawings = gears::measurement::pair_drawings(
        [&geo.g1, &geo.g2],
        [d.gears[0].accuracy_grade, d.gears[1].accuracy_grade],
        &d.manufacturing.gears,
        &geo.mesh,
        d.manufacturing.center_distance,
    );
    let shape = |k: usize| {
        let b = &d.gears[k].blank;
        gears::body::BlankShape {
            bore_diameter_mm: b.bore_diameter_mm,
            web_ratio: b.web_ratio,
            rim_modules: b.rim_ratio,
            outer_diameter_mm: d.gears[k].outer_diameter_mm,
        }
    };
    drawings.add_bodies(&[
        (ids::RatedGear::Pinion, &geo.g1, shape(0), d.pinion_material.density_kg_m3),
        (ids::RatedGear::Wheel, &geo.g2, shape(1), d.wheel_material.density_kg_m3),
    ]);
    drawings
}

/// A pair's mesh efficiency at its load, and the flank roughness R_a (µm) it took.
fn pair_efficiency(
    d: &design::pair::PairDesign,
    geo: &rating::gear_pair::PairGeometry,
) -> (rating::efficiency::Efficiency, f64) {
    let (inputs, eff_notes) = d.efficiency.inputs(
        d.lubricant_viscosity_40c_mm2_s,
        0.5 * (d.gears[0].flank_roughness_rz_um + d.gears[1].flank_roughness_rz_um),
    );
    let loss = rating::efficiency::mesh_loss(
        ids::RatedMesh::Pair,
        &rating::efficiency::LossGeometry::of(&geo.g1, &geo.g2, &geo.mesh),
        d.pinion_torque_nm,
        d.pinion_speed_rpm,
        &inputs,
    );
    let p_in = d.pinion_torque_nm * d.pinion_speed_rpm / units::RPM_PER_RAD_S / units::W_PER_KW;
    (rating::efficiency::total(vec![loss], 1.0, p_in, eff_notes), inputs.flank_roughness_ra_um)
}

/// A pair's scuffing at its load (the pinion drives; R_a as the efficiency takes it).
fn pair_scuffing(
    d: &design::pair::PairDesign,
    geo: &rating::gear_pair::PairGeometry,
    r: &rating::PairRating,
    ra_um: f64,
) -> rating::scuffing::ScuffingSummary {
    use rating::scuffing;
    let (settings, mut notes) = d.scuffing.settings(d.lubricant_viscosity_40c_mm2_s);
    let e = |m: &rating::materials::Material| (m.young_modulus_mpa, m.poisson_ratio);
    let rz = 0.5 * (d.gears[0].flank_roughness_rz_um + d.gears[1].flank_roughness_rz_um);
    let flanks = scuffing::flanks_of([e(&d.pinion_material), e(&d.wheel_material)], &d.scuffing, ra_um, rz);
    let cases =
        scuffing::mesh_input(ids::RatedMesh::Pair, [&geo.g1, &geo.g2], &geo.mesh, &r.mesh_factors, &flanks, true, 1)
            .map(|m| {
                vec![scuffing::CaseScuffing {
                    load_case: "load".into(),
                    side: None,
                    result: scuffing::rate(&m, &settings),
                }]
            })
            .unwrap_or_default();
    let mut s = scuffing::summarise(settings.edition, cases);
    notes.append(&mut s.notes);
    s.notes = notes;
    s
}

/// The result of a stand-alone clutch or brake design (`[design] kind = "clutch"` or `"brake"`).
#[derive(Debug, Clone, Serialize)]
pub struct DeviceAnalysis {
    /// The design.
    pub design: design::device::DeviceDesign,
    /// The rating (the drivetrain's code) and the service checks.
    pub device: clutch::standalone::StandaloneResult,
    /// Every check.
    pub checks: Vec<Check>,
}

impl DeviceAnalysis {
    /// Whether every check passes.
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }
}

/// Sizes and checks a stand-alone clutch or brake with the drivetrain's device code.
pub fn analyse_device(d: design::device::DeviceDesign) -> DeviceAnalysis {
    let device = clutch::standalone::analyse(&d);
    let checks = device.result.checks.iter().chain(&device.checks).cloned().collect();
    DeviceAnalysis { design: d, device, checks }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ngw() -> Design {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        design::parse("designs/ngw.toml", &std::fs::read_to_string(path).unwrap()).unwrap()
    }

    #[test]
    fn a_quiet_analysis_keeps_no_note_and_the_same_verdicts() {
        // A sweep's variants run quiet and read no note (issue 14): none is made, while every
        // check is judged as in the loud run; the paper's design has notes of every source
        // (the design's motors, the rating, K_γ, the life, the drawings, the scuffing).
        let d = ngw();
        let loud = analyse(d.clone());
        let quiet = with_quiet(|| analyse(d));
        assert!(loud.notes.len() > 10, "{}", loud.notes.len());
        assert!(quiet.notes.is_empty(), "{:?}", quiet.notes);
        let verdicts = |a: &Analysis| a.checks.iter().map(|c| c.pass).collect::<Vec<_>>();
        assert_eq!(verdicts(&quiet), verdicts(&loud));
        // With the load cases from the simulation too, whose sizing adds its own note
        // (review-19 L1: it kept an empty one in a quiet run).
        let mut d = ngw();
        d.load_cases_from = crate::design::LoadCasesFrom::Simulation;
        let loud = analyse(d.clone());
        let quiet = with_quiet(|| analyse(d));
        assert!(loud.notes.iter().any(|n| n.text.starts_with("load_cases_from = \"simulation\"")), "{:?}", loud.notes);
        assert!(quiet.notes.is_empty(), "{:?}", quiet.notes);
        assert_eq!(verdicts(&quiet), verdicts(&loud));
    }

    #[test]
    fn a_bound_with_a_non_finite_margin_is_none_so_the_set_is_rated_whole() {
        // Finite margins: the least of the eight values, by hand 0.9 (the second gear's bending).
        let finite = [[1.2, 1.5], [1.1, 0.9], [2.0, 1.3]];
        assert_eq!(least_finite_margin(finite.into_iter()), Some(0.9));
        // A NaN that f64::min would drop (a positive one and the negative one 0/0 gives on
        // x86), and an infinity: each makes the bound unknown, never the least of the rest.
        for bad in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in 0..3 {
                for side in 0..2 {
                    let mut pairs = finite;
                    pairs[at][side] = bad;
                    assert_eq!(least_finite_margin(pairs.into_iter()), None, "{bad} at {at}/{side}");
                }
            }
        }
        // No gear rated: no bound.
        assert_eq!(least_finite_margin(std::iter::empty()), None);
        // The whole rating's margin: the same rule over each of contact and bending (by hand,
        // the least of 1.2, 1.1, 2.0 is 1.1).
        assert_eq!(least_finite([1.2, 1.1, 2.0].into_iter()), Some(1.1));
        for bad in [f64::NAN, -f64::NAN, f64::INFINITY] {
            assert_eq!(least_finite([1.2, bad, 2.0].into_iter()), None, "{bad}");
        }
    }

    #[test]
    fn a_bound_on_a_shared_prepared_mesh_is_the_fresh_bound_and_its_key_holds_each_input() {
        // The strength gate's bound rates one mesh on the prepared mesh the sweep's store shares
        // (rating::reuse::prepared_shared). Bounded in a sweep right after the same set of a
        // design that differs in one input the mesh's preparation reads, the bound is the fresh
        // one to the bit, and each change moves it (so a key without that input would hand
        // out the first design's mesh and this test would fail).
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw-study.toml");
        let base = design::parse("designs/ngw-study.toml", &std::fs::read_to_string(path).unwrap()).unwrap();
        let cases = steering::load_cases(&base);
        let couplings = coupling::couple(&base, &cases);
        let stage = with_quiet(|| teeth_search(&base));
        let g = stage.chosen.as_ref().and_then(|c| c.gear_set.clone()).expect("the study builds a set");
        // Each of both meshes' inputs (the planet is in both).
        type Change = (&'static str, fn(&mut Design));
        let changes: [Change; 5] = [
            ("rating.accuracy_grade_planet", |d| d.rating.accuracy_grades[1] += 1),
            ("rating.root_roughness_rz_um", |d| d.rating.root_roughness_rz_um *= 4.0),
            ("rating.flank_roughness_rz_um", |d| d.rating.flank_roughness_rz_um *= 2.0),
            ("rating.lubricant_viscosity_40c_mm2_s", |d| d.rating.lubricant_viscosity_40c_mm2_s *= 0.5),
            ("rating.load_sharing_factor", |d| d.rating.load_sharing_factor += 0.1),
        ];
        let bound = |d: &Design, part| with_quiet(|| strength_bound(d, &couplings, &g, part));
        // Both meshes at the first two load cases' outer sides.
        let parts = [0, 1, 4, 5];
        let fresh_base: Vec<f64> = parts.iter().map(|&p| bound(&base, p).expect("a rated point")).collect();
        for (name, change) in changes {
            let mut d = base.clone();
            change(&mut d);
            let mut moved = false;
            for (&part, &fresh_base) in parts.iter().zip(&fresh_base) {
                let fresh = bound(&d, part).expect("a rated point");
                moved |= fresh.to_bits() != fresh_base.to_bits();
                let (first, reused) = rating::reuse::within(|| {
                    rating::reuse::clear();
                    let both = (bound(&base, part), bound(&d, part));
                    rating::reuse::clear();
                    both
                });
                assert_eq!(first.map(f64::to_bits), Some(fresh_base.to_bits()), "{name}, part {part}");
                assert_eq!(reused.map(f64::to_bits), Some(fresh.to_bits()), "{name}, part {part}: the kept mesh taken");
            }
            assert!(moved, "{name} moves a bound");
        }
        // The same design again: the shared mesh, the same bound.
        for (&part, &fresh_base) in parts.iter().zip(&fresh_base) {
            let again = rating::reuse::within(|| {
                rating::reuse::clear();
                let _ = bound(&base, part);
                let again = bound(&base, part);
                rating::reuse::clear();
                again
            });
            assert_eq!(again.map(f64::to_bits), Some(fresh_base.to_bits()), "part {part}");
        }
    }

    #[test]
    fn reused_drawings_are_the_fresh_ones_and_their_key_holds_every_input() {
        // The study's stage drawn after a design or set that differs in one input the drawings
        // read: the drawings a sweep reuses equal the fresh ones to the byte, and each change
        // changes them (so a key without it would hand out the first's).
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw-study.toml");
        let mut d = design::parse("designs/ngw-study.toml", &std::fs::read_to_string(path).unwrap()).unwrap();
        // The study gives no [manufacturing]: thickness allowances, so that the backlash, and
        // with it the centre distance tolerance, is drawn.
        let fit = crate::standards::fits::ThicknessFit::parse("cd25").unwrap();
        let spec = |ball| design::manufacturing::GearSpec {
            thickness: Some(design::manufacturing::ThicknessSpec::Din3967(fit.clone())),
            ball_diameter_mm: ball,
        };
        d.manufacturing.gears = vec![spec(None), spec(None), spec(None)];
        let a = analyse(d.clone());
        let g = a.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.clone()).unwrap();
        let json = |x: &gears::measurement::Drawings| serde_json::to_string(x).unwrap();
        let fresh = |d: &Design, g: &gears::stage::GearSet| json(&stage_drawings_fresh(d, g));
        assert_eq!(json(a.drawings.as_ref().unwrap()), fresh(&d, &g));
        type Change = fn(&mut Design, &mut gears::stage::GearSet);
        let changes: [(&str, Change); 8] = [
            ("accuracy grades", |d, _| d.rating.accuracy_grades[1] += 1),
            ("a gear's ball", |d, _| d.manufacturing.gears[2].ball_diameter_mm = Some(3.5)),
            ("the centre distance tolerance", |d, _| {
                d.manufacturing.center_distance =
                    Some(design::manufacturing::CenterDistanceSpec::Given { upper_mm: 0.02, lower_mm: -0.02 })
            }),
            ("a density", |d, _| d.materials.ring.density_kg_m3 *= 1.01),
            ("the sun's cut", |_, g| g.sun.cut.face_width_mm += 1.0),
            ("the ring's cut", |_, g| g.ring.cut.tip_diameter_mm -= 0.1),
            ("the sun-planet mesh", |_, g| g.sun_planet.working_pitch_diameters_mm[0] += 0.01),
            ("the planet-ring mesh", |_, g| g.planet_ring.working_pressure_angle_deg += 0.01),
        ];
        for (name, change) in changes {
            let (mut d2, mut g2) = (d.clone(), g.clone());
            change(&mut d2, &mut g2);
            let want = fresh(&d2, &g2);
            assert_ne!(want, fresh(&d, &g), "{name}: changes nothing");
            let got = rating::reuse::within(|| {
                clear_reuse();
                stage_drawings(&d, &g);
                let got = stage_drawings(&d2, &g2);
                let again = stage_drawings(&d2, &g2);
                assert!(again.audit.finite(), "{name}: the second is reused, with its verdict");
                clear_reuse();
                got
            });
            assert_eq!(json(&got), want, "{name}");
        }
    }

    #[test]
    fn a_gear_pair_audit_names_the_pair_sections() {
        // Issue 9: a non-finite gear-pair rating named [rating], [materials], "the gear set and
        // the load cases" (the drivetrain's inputs).
        #[derive(Serialize)]
        struct R {
            rating: f64,
        }
        let e = audit_finite_with("p.toml", &R { rating: f64::NAN }, pair_inputs_behind).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("[pair], [pinion], [wheel], [materials], [rating] and [load]"), "{text}");
        assert!(!text.contains("gear set"), "{text}");
    }

    #[test]
    fn an_inconsistent_drive_ratio_is_a_warning_with_its_reason() {
        // The stage 17/37/91 has i = 1 + 91/17 = 6.3529; the paper's i_g = 6.35 lies 0.046 %
        // from it (no warning), 5.5 lies (6.3529/5.5 − 1) = +15.5 % from it.
        let mut d = ngw();
        assert!(drive_ratio_warning(&d).is_none());
        d.vehicle.drive_ratio = 5.5;
        let n = drive_ratio_warning(&d).unwrap();
        assert_eq!(n.severity, Severity::Warning);
        assert!(n.text.contains("ratio 6.3529 by +15.5 %"), "{}", n.text);
        assert!(n.text.contains("set vehicle.drive_ratio = 6.3529"), "{}", n.text);
        assert!(n.clause.as_deref().is_some_and(|c| c.contains("section 3.2")));
        let a = analyse(d);
        assert!(a.notes.iter().any(|x| x.severity == Severity::Warning && x.contains("vehicle.drive_ratio")));
    }
}
