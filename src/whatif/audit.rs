//! The finiteness audit of a sweep's variant (issue 14): the guarantee of
//! [`crate::audit_finite`] (no NaN or infinity in any result; a non-finite one makes the
//! variant invalid, naming the field), at the cost of what the variant computed rather than of
//! the whole analysis. Its first walk takes each part of the [`Analysis`] the cheapest sure way:
//!
//! - the design: the base design is walked once, and a variant's only in the sections it
//!   re-reads (`design::partial::reread_is_finite`), the others being the base's;
//! - the load cases, R0, the couplings and the device torques, when the sweep re-reads none of
//!   the sections they are computed from ([`crate::CASES_READ`]): every variant's are the base
//!   design's, so the verdict of a worker's first variant stands for the rest;
//! - the chosen set of a searched gear stage: its sizing and gear set come from the worker's
//!   search memo, the same for every variant that reuses it, and carry the verdict they had when
//!   first seen ([`SetVerdicts`]); the rest of the candidate (its rating margins, score) is
//!   checked each time;
//! - results that carry their own verdict (reused scuffing results, device results, drawings) or check
//!   themselves without serde ([`crate::finite::Finite`]: the load cases, couplings and device
//!   torques, the search's candidates with their sizing and gear set, the stage's rating rows,
//!   the duty, the efficiency, the scuffing summary), and the rest by the serde walk.
//!
//! When the first walk finds something not finite, the whole analysis is audited as outside a
//! sweep ([`crate::audit_finite`]), which names the field.

use crate::Analysis;
use crate::design::{self, Design};
use crate::finite::{Finite, walk_is_finite};
use crate::gears::stage::GearSet;
use crate::gears::teeth::{Candidate, GearStage};

/// What identifies a set within one search memo: its tooth counts, planets, module, helix angle,
/// centre distance and profile shifts.
pub(super) type SetKey = (design::Teeth, u32, f64, f64, f64, [f64; 3]);

/// The set's key (see [`SetKey`]).
pub(super) fn set_key(g: &GearSet) -> SetKey {
    let x = [g.sun.profile_shift, g.planet.profile_shift, g.ring.profile_shift];
    (g.teeth, g.planets, g.normal_module_mm, g.helix_angle_deg, g.center_distance_mm, x)
}

/// The verdicts of the chosen sets a search memo gave (sizing and gear set), by [`SetKey`]: the
/// memo's sets are made once, from the memo's inputs, and every variant that reuses the memo
/// gets the same set. The few most recent are kept.
#[derive(Default)]
pub(super) struct SetVerdicts {
    kept: Vec<(SetKey, bool)>,
}

impl SetVerdicts {
    /// How many sets' verdicts a memo keeps.
    const KEPT: usize = 8;

    /// Whether the chosen candidate's sizing and gear set are finite: the verdict of the first
    /// time this memo gave the set, else their own checks.
    fn of(&mut self, c: &Candidate) -> bool {
        let check = || set_is_finite(c);
        let Some(key) = c.gear_set.as_ref().map(set_key) else { return check() };
        if let Some((_, v)) = self.kept.iter().find(|(k, _)| *k == key) {
            return *v;
        }
        let v = check();
        if self.kept.len() >= Self::KEPT {
            self.kept.remove(0);
        }
        self.kept.push((key, v));
        v
    }
}

/// What a sweep knows before its variants run, for their audit.
pub(super) struct Rule {
    /// The sections each variant re-reads.
    pub reread: design::partial::Reread,
    /// Whether every number of the base design is finite.
    pub base_finite: bool,
    /// Whether the load cases, R0, couplings and device torques are the base design's in every
    /// variant (no section of [`crate::CASES_READ`] re-read, load cases from the file).
    pub cases_constant: bool,
    /// Whether R0 and the load cases are (no section of [`crate::LOAD_CASES_READ`] re-read,
    /// load cases from the file).
    pub load_cases_constant: bool,
}

impl Rule {
    /// The rule of a sweep of `base` whose variants re-read `reread`.
    pub fn new(base: &Design, reread: design::partial::Reread) -> Rule {
        let from_file = base.load_cases_from == design::LoadCasesFrom::File;
        let cases_constant = from_file && !reread.any(crate::CASES_READ);
        let load_cases_constant = from_file && !reread.any(crate::LOAD_CASES_READ);
        Rule { base_finite: from_file && walk_is_finite(base), cases_constant, load_cases_constant, reread }
    }
}

/// A worker's verdicts of what its variants share.
#[derive(Default)]
pub(super) struct Known {
    /// The verdict of the first variant's load cases, R0, couplings and device torques, when
    /// [`Rule::cases_constant`].
    cases: Option<bool>,
    /// The verdict of its R0 and load cases, when [`Rule::load_cases_constant`].
    load_cases: Option<bool>,
}

/// The audit's first walk over variant `a` (see the module's text): true when every number is
/// finite. `sets` is the memo's set verdicts when the stage came from a search memo.
pub(super) fn first_walk(rule: &Rule, known: &mut Known, a: &Analysis, sets: Option<&mut SetVerdicts>) -> bool {
    let Analysis {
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
        simulation_sizing,
    } = a;
    if design.load_cases_from != design::LoadCasesFrom::File {
        // The simulation adds load cases to the design: walked whole.
        return walk_is_finite(a);
    }
    let design_ok = rule.base_finite && design::partial::reread_is_finite(design, &rule.reread);
    let loads = || r0_m.is_finite() && load_cases.is_finite();
    let coupled = || couplings.is_finite() && devices.is_finite();
    let cases_ok = match (rule.cases_constant, known.cases) {
        (true, Some(v)) => v,
        (true, None) => *known.cases.insert(loads() && coupled()),
        (false, _) => {
            let loads_ok = match (rule.load_cases_constant, known.load_cases) {
                (true, Some(v)) => v,
                (true, None) => *known.load_cases.insert(loads()),
                (false, _) => loads(),
            };
            loads_ok && coupled()
        }
    };
    design_ok
        && cases_ok
        && stage_is_finite(gear_stage, sets.filter(|_| design.planetary.teeth.is_none()))
        && rating.is_finite()
        && walk_is_finite(device_results)
        && life.is_finite()
        && drawings.is_finite()
        && scuffing.is_finite()
        && efficiency.is_finite()
        && checks.is_finite()
        && notes.is_finite()
        && walk_is_finite(simulation_sizing)
}

/// A stage rating: its rows and parts by their own checks, the resonance by the serde walk (a
/// field it skips is private to the rating), the rest named here. With the duty's below, these
/// replaced the first walk's serde walk of both (issue 14: 1.5–1.6 k instructions a variant,
/// fe7c554's measured drop).
impl Finite for crate::rating::planetary::StageRating {
    fn is_finite(&self) -> bool {
        let crate::rating::planetary::StageRating { rows, governing, min_safety, notes, resonance, k_gamma_note } =
            self;
        rows.is_finite()
            && governing.is_finite()
            && min_safety.is_finite()
            && notes.is_finite()
            && walk_is_finite(resonance)
            && k_gamma_note.is_finite()
    }
}

/// A mesh's governing safeties and stresses (the mesh, the gear and the cases are names).
impl Finite for crate::rating::planetary::Governing {
    fn is_finite(&self) -> bool {
        let crate::rating::planetary::Governing {
            mesh: _,
            gear: _,
            s_h,
            s_h_case: _,
            s_h_at: _,
            sigma_h_mpa,
            sigma_hp_mpa,
            s_f,
            s_f_case: _,
            sigma_f_mpa,
            sigma_fp_mpa,
        } = self;
        [s_h, sigma_h_mpa, sigma_hp_mpa, s_f, sigma_f_mpa, sigma_fp_mpa].iter().all(|v| v.is_finite())
    }
}

/// The note on a K_γ other than the usual one (the planets are a count).
impl Finite for crate::rating::planetary::KGammaNote {
    fn is_finite(&self) -> bool {
        let crate::rating::planetary::KGammaNote { k_gamma, usual, planets: _ } = self;
        k_gamma.is_finite() && usual.is_finite()
    }
}

/// The life over the duty: its parts by their own checks, the rest named here.
impl Finite for crate::duty::DutyResult {
    fn is_finite(&self) -> bool {
        let crate::duty::DutyResult {
            duty_h,
            application_factor,
            sn_curve,
            spectrum,
            gears,
            devices,
            planet_root_both_meshes,
            first_to_fail,
            notes: _,
        } = self;
        // A choice of two, no number.
        let (design::duty::SnCurve::AnnexC | design::duty::SnCurve::Interpolated) = sn_curve;
        duty_h.is_finite()
            && application_factor.is_finite()
            && spectrum.is_finite()
            && gears.is_finite()
            && devices.is_finite()
            && planet_root_both_meshes.is_finite()
            && first_to_fail.is_finite()
    }
}

/// The first part to fail over the duty (the part is a name).
impl Finite for crate::duty::FirstToFail {
    fn is_finite(&self) -> bool {
        let crate::duty::FirstToFail { part: _, life_h } = self;
        life_h.is_finite()
    }
}

/// A gear stage: every number of its fields, the chosen set's sizing and gear set by the memo's
/// verdict when `sets` is given (the stage came from a search memo).
fn stage_is_finite(g: &GearStage, sets: Option<&mut SetVerdicts>) -> bool {
    let GearStage {
        sun_load,
        candidates,
        candidates_total: _,
        feasible_total: _,
        chosen,
        alternatives,
        choice: _,
        objective: _,
        first_failures: _,
        sole_failures: _,
        advice: _,
    } = g;
    let crate::gears::teeth::SunLoad { torque_nm, load_case: _, reason: _ } = sun_load;
    torque_nm.is_finite()
        && candidates.is_finite()
        && alternatives.is_finite()
        && chosen.as_ref().is_none_or(|c| candidate_is_finite(c, sets))
}

/// A candidate: every number of it (its teeth, planets and verdicts are counts and names).
impl Finite for Candidate {
    fn is_finite(&self) -> bool {
        candidate_is_finite(self, None)
    }
}

/// A candidate: its own numbers, and its sizing and gear set by the memo's verdict when `sets`
/// is given (the candidate came from a search memo), else by their own checks.
fn candidate_is_finite(c: &Candidate, sets: Option<&mut SetVerdicts>) -> bool {
    let Candidate {
        teeth: _,
        planets: _,
        ratio,
        ratio_error_pct,
        sizing: _,
        gear_set: _,
        feasible: _,
        reason: _,
        score,
        strength,
        rated: _,
    } = c;
    ratio.is_finite()
        && ratio_error_pct.is_finite()
        && score.is_finite()
        && strength.is_finite()
        && match sets {
            Some(sets) => sets.of(c),
            None => set_is_finite(c),
        }
}

/// A candidate's sizing and gear set, by their own checks ([`crate::gears::sizing`]'s and
/// [`crate::gears::stage`]'s `Finite`; issue 14: their serde walk was 7.8 k instructions of a
/// ratio variant, whose every variant chooses a set its memo had not given).
fn set_is_finite(c: &Candidate) -> bool {
    c.sizing.is_finite() && c.gear_set.is_finite()
}

/// A candidate's score and its terms (the objective and the terms' names are names).
impl Finite for crate::gears::ranking::Score {
    fn is_finite(&self) -> bool {
        let crate::gears::ranking::Score { objective: _, value, terms } = self;
        value.is_finite()
            && terms.iter().all(|t| {
                let crate::gears::ranking::ScoreTerm { name: _, value } = t;
                value.is_finite()
            })
    }
}

/// A quick rating's strength margins.
impl Finite for crate::gears::ranking::StrengthMargin {
    fn is_finite(&self) -> bool {
        let crate::gears::ranking::StrengthMargin { contact, bending } = *self;
        contact.is_finite() && bending.is_finite()
    }
}

// The finiteness audit's first walk over the efficiency and the scuffing summary
// (`crate::finite::Finite`, kept here as `finite` sits below `rating`): every field named, so
// that a field added fails to compile here until it is checked.

/// A mesh's power loss: every number named (its mesh and method are names).
impl Finite for crate::rating::efficiency::MeshLoss {
    fn is_finite(&self) -> bool {
        let crate::rating::efficiency::MeshLoss {
            mesh: _,
            rolling_power_kw,
            addendum_contact_ratios,
            loss_factor_h_v,
            friction_coefficient,
            friction_method: _,
            niemann_friction_coefficient,
            power_loss_kw,
            efficiency,
        } = self;
        rolling_power_kw.is_finite()
            && addendum_contact_ratios.is_finite()
            && loss_factor_h_v.is_finite()
            && friction_coefficient.is_finite()
            && niemann_friction_coefficient.is_finite()
            && power_loss_kw.is_finite()
            && efficiency.is_finite()
    }
}

/// A stage's or a pair's efficiency: its meshes and totals (scope and notes are text).
impl Finite for crate::rating::efficiency::Efficiency {
    fn is_finite(&self) -> bool {
        let crate::rating::efficiency::Efficiency {
            meshes,
            input_power_kw,
            power_loss_kw,
            efficiency,
            scope: _,
            notes: _,
        } = self;
        meshes.is_finite() && input_power_kw.is_finite() && power_loss_kw.is_finite() && efficiency.is_finite()
    }
}

/// One load case's and side's efficiency.
impl Finite for crate::rating::efficiency::CaseEfficiency {
    fn is_finite(&self) -> bool {
        let crate::rating::efficiency::CaseEfficiency { load_case: _, side: _, sun_torque_nm, efficiency } = self;
        sun_torque_nm.is_finite() && efficiency.is_finite()
    }
}

/// A mesh's governing scuffing safeties (the mesh and the cases are names).
impl Finite for crate::rating::scuffing::GoverningScuffing {
    fn is_finite(&self) -> bool {
        let crate::rating::scuffing::GoverningScuffing {
            mesh: _,
            s_b,
            s_b_case: _,
            theta_b_max_c,
            theta_s_c,
            s_b_min,
            s_int,
            s_int_case: _,
            theta_int_c,
            theta_int_s_c,
            s_int_min,
        } = self;
        [s_b, theta_b_max_c, theta_s_c, s_b_min, s_int, theta_int_c, theta_int_s_c, s_int_min]
            .iter()
            .all(|v| v.is_finite())
    }
}

/// The scuffing of a stage or a pair: each case's result (with its verdict when a sweep reused
/// it) and the governing safeties; the edition and the notes hold no number.
impl Finite for crate::rating::scuffing::ScuffingSummary {
    fn is_finite(&self) -> bool {
        let crate::rating::scuffing::ScuffingSummary { edition: _, cases, governing, notes } = self;
        cases.iter().all(|c| {
            let crate::rating::scuffing::CaseScuffing { load_case: _, side: _, result } = c;
            result.is_finite()
        }) && governing.is_finite()
            && notes.is_finite()
    }
}

/// A motor limit passed: its numbers (the limit is a name).
impl Finite for crate::vehicle::motor::Exceedance {
    fn is_finite(&self) -> bool {
        let crate::vehicle::motor::Exceedance { limit: _, required, allowed, excess_pct } = self;
        required.is_finite() && allowed.is_finite() && excess_pct.is_finite()
    }
}

/// An operating point against a motor's envelopes (the region is a name).
impl Finite for crate::vehicle::motor::LimitCheck {
    fn is_finite(&self) -> bool {
        let crate::vehicle::motor::LimitCheck { available_torque_nm, region: _, peak, rated } = self;
        available_torque_nm.is_finite() && peak.is_finite() && rated.is_finite()
    }
}

/// One track's load (its direction is a name).
impl Finite for crate::vehicle::steering::TrackLoad {
    fn is_finite(&self) -> bool {
        let crate::vehicle::steering::TrackLoad {
            direction: _,
            track_speed_m_s,
            force_n,
            rolling_resistance_n,
            sprocket_torque_nm,
            sprocket_speed_rpm,
            motor_torque_nm,
            motor_speed_rpm,
            motor_power_kw,
            limits,
        } = self;
        [
            track_speed_m_s,
            force_n,
            rolling_resistance_n,
            sprocket_torque_nm,
            sprocket_speed_rpm,
            motor_torque_nm,
            motor_speed_rpm,
            motor_power_kw,
        ]
        .iter()
        .all(|v| v.is_finite())
            && limits.is_finite()
    }
}

/// A load case (its name, regime and equation are text).
impl Finite for crate::vehicle::steering::LoadCase {
    fn is_finite(&self) -> bool {
        let crate::vehicle::steering::LoadCase {
            name: _,
            regime: _,
            radius_m,
            radius_in_treads,
            yaw_rate_rad_s,
            yaw_acceleration_rad_s2,
            speed_kmh,
            lateral_acceleration_m_s2,
            equation: _,
            steering_resistance_coefficient,
            steering_resistance_moment_nm,
            longitudinal_inertia_force_n,
            yaw_inertia_moment_nm,
            outer,
            inner,
        } = self;
        [
            radius_m,
            radius_in_treads,
            yaw_rate_rad_s,
            yaw_acceleration_rad_s2,
            speed_kmh,
            lateral_acceleration_m_s2,
            steering_resistance_coefficient,
            steering_resistance_moment_nm,
            longitudinal_inertia_force_n,
            yaw_inertia_moment_nm,
        ]
        .iter()
        .all(|v| v.is_finite())
            && outer.is_finite()
            && inner.is_finite()
    }
}

/// Torque, speed and power.
impl Finite for crate::vehicle::coupling::OperatingPoint {
    fn is_finite(&self) -> bool {
        let crate::vehicle::coupling::OperatingPoint { torque_nm, speed_rpm, power_kw } = self;
        torque_nm.is_finite() && speed_rpm.is_finite() && power_kw.is_finite()
    }
}

/// One side's coupling (its modes are names).
impl Finite for crate::vehicle::coupling::SideCoupling {
    fn is_finite(&self) -> bool {
        let crate::vehicle::coupling::SideCoupling {
            mode: _,
            needed_mode: _,
            required,
            available_torque_nm,
            propulsion,
            steering_motor,
            sun_torque_nm,
            ring_torque_nm,
            ring_speed_rpm,
            delivered_torque_nm,
            delivered_power_kw,
            unmet_torque_nm,
            unmet_power_kw,
            without,
            clutch_1_torque_nm,
            clutch_2_torque_nm,
            brake_torque_nm,
        } = self;
        [
            available_torque_nm,
            sun_torque_nm,
            ring_torque_nm,
            ring_speed_rpm,
            delivered_torque_nm,
            delivered_power_kw,
            unmet_torque_nm,
            unmet_power_kw,
            clutch_1_torque_nm,
            clutch_2_torque_nm,
            brake_torque_nm,
        ]
        .iter()
        .all(|v| v.is_finite())
            && required.is_finite()
            && propulsion.is_finite()
            && steering_motor.is_finite()
            && without.is_finite()
    }
}

/// The steering motor's duty (what it serves and why are names and text).
impl Finite for crate::vehicle::coupling::SteeringMotorDuty {
    fn is_finite(&self) -> bool {
        let crate::vehicle::coupling::SteeringMotorDuty { point, available_torque_nm, serves: _, reason: _ } = self;
        point.is_finite() && available_torque_nm.is_finite()
    }
}

/// A load case's coupling (its name and notes are text).
impl Finite for crate::vehicle::coupling::CaseCoupling {
    fn is_finite(&self) -> bool {
        let crate::vehicle::coupling::CaseCoupling {
            name: _,
            outer,
            inner,
            steering_motor,
            without_speed_factor,
            notes: _,
        } = self;
        outer.is_finite() && inner.is_finite() && steering_motor.is_finite() && without_speed_factor.is_finite()
    }
}

/// A device's required torque (the case and side are names).
impl Finite for crate::vehicle::coupling::DeviceDuty {
    fn is_finite(&self) -> bool {
        let crate::vehicle::coupling::DeviceDuty { required_torque_nm, governing_load_case: _, governing_side: _ } =
            self;
        required_torque_nm.is_finite()
    }
}

/// The three devices' required torques.
impl Finite for crate::vehicle::coupling::Devices {
    fn is_finite(&self) -> bool {
        let crate::vehicle::coupling::Devices { clutch_1, clutch_2, brake_1 } = self;
        clutch_1.is_finite() && clutch_2.is_finite() && brake_1.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::partial::Reread;

    fn read(name: &str) -> (toml::Table, Design, std::path::PathBuf) {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let table: toml::Table = text.parse().unwrap();
        let d = design::from_table(name, &table, &dir).unwrap();
        (table, d, dir)
    }

    /// What a sweep that re-reads none of LOAD_CASES_READ takes from the last variant.
    fn loads_json(a: &Analysis) -> String {
        serde_json::to_string(&(&a.r0_m, &a.load_cases)).unwrap()
    }

    /// What the sweep's audit takes once for a sweep that re-reads none of CASES_READ.
    fn cases_json(a: &Analysis) -> String {
        serde_json::to_string(&(&a.r0_m, &a.load_cases, &a.couplings, &a.devices)).unwrap()
    }

    #[test]
    fn the_stage_rating_s_and_the_duty_s_own_checks_are_the_serde_walk_s() {
        // The stage rating's and the duty's Finite impls replace the serde walk of the stage rating
        // and the life over the duty in the first walk: on ngw.toml's both say finite, and with
        // a NaN or an infinity in any one number the first walk's check names (and in a part
        // checked by its own Finite: a row, a spectrum bin) both say not.
        let (_, d, _) = read("ngw.toml");
        let a = crate::analyse(d);
        let (r, l) = (a.rating.clone().unwrap(), a.life.clone().unwrap());
        assert_eq!((r.is_finite(), walk_is_finite(&r)), (true, true));
        assert_eq!((l.is_finite(), walk_is_finite(&l)), (true, true));
        type PokeR = fn(&mut crate::rating::planetary::StageRating);
        let rating_pokes: &[PokeR] = &[
            |r| r.rows[3].s_h = f64::NAN,
            |r| r.governing[1].s_h = f64::NAN,
            |r| r.governing[2].sigma_h_mpa = f64::NAN,
            |r| r.governing[0].sigma_hp_mpa = f64::INFINITY,
            |r| r.governing[3].s_f = f64::NAN,
            |r| r.governing[1].sigma_f_mpa = f64::NAN,
            |r| r.governing[2].sigma_fp_mpa = f64::NAN,
            |r| r.min_safety.0 = f64::NAN,
            |r| r.min_safety.1 = f64::NAN,
            |r| r.resonance[0].ratio_n = f64::NAN,
            |r| r.resonance[1].lower_limit_n_s = f64::NAN,
            |r| {
                r.k_gamma_note =
                    Some(crate::rating::planetary::KGammaNote { k_gamma: f64::NAN, usual: 1.0, planets: 3 })
            },
            |r| {
                r.k_gamma_note =
                    Some(crate::rating::planetary::KGammaNote { k_gamma: 1.0, usual: f64::NAN, planets: 3 })
            },
        ];
        for poke in rating_pokes {
            let mut bad = r.clone();
            poke(&mut bad);
            assert_eq!((bad.is_finite(), walk_is_finite(&bad)), (false, false));
        }
        type PokeL = fn(&mut crate::duty::DutyResult);
        let duty_pokes: &[PokeL] = &[
            |l| l.duty_h = f64::NAN,
            |l| l.application_factor = f64::INFINITY,
            |l| l.spectrum.bins[0].torque_nm = f64::NAN,
            |l| l.first_to_fail = Some(crate::duty::FirstToFail { part: "sun".into(), life_h: f64::NAN }),
            // The parts checked by their own Finite (review-20b M1: without these three, their
            // checks could be deleted with every test passing).
            |l| l.gears[0].flank.damage_sum = f64::NAN,
            |l| l.devices[0].engagements = f64::NAN,
            |l| {
                let mut life = l.gears[0].root.clone();
                life.damage_sum = f64::INFINITY;
                l.planet_root_both_meshes = Some(life);
            },
        ];
        assert!(!l.gears.is_empty() && !l.devices.is_empty(), "ngw.toml's duty rates gears and wears devices");
        for poke in duty_pokes {
            let mut bad = l.clone();
            poke(&mut bad);
            assert_eq!((bad.is_finite(), walk_is_finite(&bad)), (false, false));
        }
    }

    #[test]
    fn the_load_cases_and_couplings_read_only_the_sections_named() {
        // A key of every top-level section changed: where the change re-reads no section of
        // CASES_READ, the load cases, R0, couplings and device torques are the base design's
        // to the byte; where it does, the change is seen (so the comparison can fail).
        let (table, base, dir) = read("ngw-study.toml");
        let a = crate::analyse(base);
        let (before, loads_before) = (cases_json(&a), loads_json(&a));
        let edits: &[(&str, &str, toml::Value)] = &[
            ("design", "name", toml::Value::String("renamed".into())),
            ("vehicle", "mass_kg", toml::Value::Float(2300.0)),
            ("propulsion_motor", "max_torque_nm", toml::Value::Float(160.0)),
            ("steering_motor", "max_torque_nm", toml::Value::Float(250.0)),
            ("coupling", "gear_pair_1_ratio", toml::Value::Float(3.0)),
            ("model", "steering_resistance_b", toml::Value::Float(0.2)),
            ("load_cases", "", toml::Value::Float(0.0)),
            ("planetary", "target_ratio", toml::Value::Float(6.0)),
            ("basic_rack", "root_radius_coefficient", toml::Value::Float(0.3)),
            ("module_sizing", "k_m", toml::Value::Float(12.5)),
            ("materials", "quality", toml::Value::String("ME".into())),
            ("rating", "life_h", toml::Value::Float(4000.0)),
            ("clutch_1", "service_factor", toml::Value::Float(1.2)),
            ("clutch_2", "service_factor", toml::Value::Float(1.3)),
            ("brake_1", "service_factor", toml::Value::Float(1.4)),
            ("manufacturing", "center_distance_tolerance", toml::Value::String("js7".into())),
            ("scuffing", "fzg_load_stage", toml::Value::Integer(13)),
            ("efficiency", "friction_coefficient", toml::Value::Float(0.06)),
        ];
        let mut seen = std::collections::BTreeSet::new();
        for (section, key, value) in edits {
            let mut t = table.clone();
            if *section == "load_cases" {
                let cases = t.get_mut("load_cases").and_then(toml::Value::as_array_mut).unwrap();
                let first = cases[0].as_table_mut().unwrap();
                let yaw = first["yaw_rate_rad_s"].as_float().unwrap();
                first.insert("yaw_rate_rad_s".into(), toml::Value::Float(yaw * 1.1));
            } else {
                let s = t.entry(section.to_string()).or_insert_with(|| toml::Value::Table(Default::default()));
                s.as_table_mut().unwrap().insert(key.to_string(), value.clone());
            }
            let d = design::from_table("ngw-study.toml", &t, &dir).unwrap_or_else(|e| panic!("{section}.{key}: {e}"));
            let a = crate::analyse(d);
            let (after, loads_after) = (cases_json(&a), loads_json(&a));
            if Reread::of(&[section]).any(crate::CASES_READ) {
                assert!(after != before, "{section}: the edit changes nothing the test can see");
            } else {
                assert!(after == before, "{section}.{key} changes the load cases or couplings");
            }
            // R0 and the load cases alone, against their part of the list.
            if Reread::of(&[section]).any(crate::LOAD_CASES_READ) {
                assert!(loads_after != loads_before, "{section}: the edit changes no load case");
            } else {
                assert!(loads_after == loads_before, "{section}.{key} changes R0 or the load cases");
            }
            seen.insert(*section);
        }
        for s in design::partial::TOP_SECTIONS {
            // The study has no time-domain set-up and no [duty] (its duty is its load cases' life
            // shares over rating.life_h: the rating's edit re-reads it); load_cases_from's other
            // value, "simulation", needs that set-up, and a variant with it is walked whole
            // (`first_walk`).
            let absent = ["simulation", "terrain", "control", "manoeuvres", "duty", "load_cases_from"].contains(s);
            assert!(seen.contains(s) || absent, "{s} is not edited");
        }
    }

    /// The path the full audit names.
    fn named(a: &Analysis) -> Option<String> {
        crate::audit_finite("x.toml", a).err().map(|e| match e {
            crate::error::AnalysisError::NonFinite { field, .. } => field,
            e => panic!("{e}"),
        })
    }

    #[test]
    fn a_variant_s_audit_finds_what_it_computed_and_takes_the_verdicts_of_what_it_shares() {
        let (_, base, _) = read("ngw-study.toml");
        let rule = Rule::new(&base, Reread::of(&["rating"]));
        assert!(rule.base_finite && rule.cases_constant);
        let a = crate::analyse(base.clone());
        let walk = |a: &Analysis| first_walk(&rule, &mut Known::default(), a, None);
        assert!(walk(&a));
        // What every variant computes is walked, and the full audit names it.
        type Spoil = fn(&mut Analysis);
        let computed: &[(&str, Spoil)] = &[
            ("design.rating.life_h", |a| a.design.rating.life_h = f64::NAN),
            ("rating.rows[4].s_h", |a| a.rating.as_mut().unwrap().rows[4].s_h = f64::NAN),
            ("life.gears[0].flank.damage_sum", |a| a.life.as_mut().unwrap().gears[0].flank.damage_sum = f64::INFINITY),
            ("efficiency[3].efficiency.meshes[1].power_loss_kw", |a| {
                a.efficiency[3].efficiency.meshes[1].power_loss_kw = f64::NAN
            }),
            ("efficiency[0].sun_torque_nm", |a| a.efficiency[0].sun_torque_nm = f64::NEG_INFINITY),
            ("scuffing.governing[1].s_int", |a| a.scuffing.as_mut().unwrap().governing[1].s_int = f64::NAN),
            ("scuffing.cases[2].result.flash.s_b", |a| {
                a.scuffing.as_mut().unwrap().cases[2].result.flash.s_b = f64::NAN
            }),
            ("gear_stage.chosen.strength.bending", |a| {
                a.gear_stage.chosen.as_mut().unwrap().strength.as_mut().unwrap().bending = f64::NAN
            }),
            ("gear_stage.chosen.strength.contact", |a| {
                a.gear_stage.chosen.as_mut().unwrap().strength.as_mut().unwrap().contact = f64::NAN
            }),
            // The candidates' own checks (`Finite for Candidate`, `Score`; the sizing's and the
            // gear set's): the chosen one's and a listed one's.
            ("gear_stage.chosen.ratio_error_pct", |a| a.gear_stage.chosen.as_mut().unwrap().ratio_error_pct = f64::NAN),
            ("gear_stage.chosen.score.value", |a| {
                a.gear_stage.chosen.as_mut().unwrap().score.as_mut().unwrap().value = f64::NAN
            }),
            ("gear_stage.chosen.score.terms[1].value", |a| {
                a.gear_stage.chosen.as_mut().unwrap().score.as_mut().unwrap().terms[1].value = f64::INFINITY
            }),
            ("gear_stage.chosen.sizing.ranges[2].high", |a| {
                a.gear_stage.chosen.as_mut().unwrap().sizing.as_mut().unwrap().ranges[2].high = f64::NAN
            }),
            ("gear_stage.chosen.gear_set.phasing.rotational_excitation", |a| {
                a.gear_stage.chosen.as_mut().unwrap().gear_set.as_mut().unwrap().phasing.rotational_excitation =
                    f64::NAN
            }),
            ("gear_stage.candidates[1].ratio", |a| a.gear_stage.candidates[1].ratio = f64::NAN),
            ("gear_stage.candidates[2].sizing.inputs.phi_d", |a| {
                a.gear_stage.candidates[2].sizing.as_mut().unwrap().inputs.phi_d = f64::NAN
            }),
            ("gear_stage.candidates[0].gear_set.sun.tip_diameter_mm", |a| {
                a.gear_stage.candidates[0].gear_set.as_mut().unwrap().sun.tip_diameter_mm = f64::NAN
            }),
            ("drawings.gears[1].span.nominal_mm", |a| {
                a.drawings.as_mut().unwrap().gears[1].span.as_mut().unwrap().nominal_mm = f64::NAN
            }),
        ];
        assert!(a.gear_stage.candidates.len() > 2, "the study's search lists its candidates");
        for (path, spoil) in computed {
            let mut b = a.clone();
            spoil(&mut b);
            assert!(!walk(&b), "{path}");
            assert_eq!(named(&b).as_deref(), Some(*path));
        }
        // The load cases and couplings: walked in a worker's first variant, then its verdict.
        let mut b = a.clone();
        b.couplings[1].outer.sun_torque_nm = f64::NAN;
        assert_eq!(named(&b).as_deref(), Some("couplings[1].outer.sun_torque_nm"));
        assert!(!first_walk(&rule, &mut Known::default(), &b, None));
        let mut known = Known::default();
        assert!(first_walk(&rule, &mut known, &a, None));
        assert!(first_walk(&rule, &mut known, &b, None), "the first variant's verdict stands in");
        // ... only when the sweep re-reads none of the sections they are computed from.
        let vehicle = Rule::new(&base, Reread::of(&["vehicle"]));
        assert!(!vehicle.cases_constant);
        let mut known = Known::default();
        assert!(first_walk(&vehicle, &mut known, &a, None));
        assert!(!first_walk(&vehicle, &mut known, &b, None));
        // Without serde: every kind of field of the load cases, couplings and device torques
        // is found, and named by the full audit.
        let cases: [(&str, Spoil); 9] = [
            ("load_cases[1].yaw_inertia_moment_nm", |a| a.load_cases[1].yaw_inertia_moment_nm = f64::NAN),
            ("load_cases[0].inner.motor_power_kw", |a| a.load_cases[0].inner.motor_power_kw = f64::INFINITY),
            ("load_cases[2].outer.limits.available_torque_nm", |a| {
                a.load_cases[2].outer.limits.available_torque_nm = f64::NAN
            }),
            ("load_cases[3].outer.limits.rated[0].excess_pct", |a| {
                a.load_cases[3].outer.limits.rated.insert(
                    0,
                    crate::vehicle::motor::Exceedance {
                        limit: crate::vehicle::motor::MotorLimit::RatedPower,
                        required: 1.0,
                        allowed: 0.0,
                        excess_pct: f64::INFINITY,
                    },
                )
            }),
            ("couplings[3].inner.without.power_kw", |a| a.couplings[3].inner.without.power_kw = f64::NAN),
            ("couplings[0].steering_motor.point.speed_rpm", |a| {
                a.couplings[0].steering_motor.point.speed_rpm = f64::NEG_INFINITY
            }),
            ("couplings[2].without_speed_factor", |a| a.couplings[2].without_speed_factor = f64::NAN),
            ("couplings[1].outer.clutch_2_torque_nm", |a| a.couplings[1].outer.clutch_2_torque_nm = f64::NAN),
            ("devices.brake_1.required_torque_nm", |a| a.devices.brake_1.required_torque_nm = f64::NAN),
        ];
        for (path, spoil) in cases {
            let mut b = a.clone();
            spoil(&mut b);
            assert!(!first_walk(&vehicle, &mut Known::default(), &b, None), "{path}");
            assert_eq!(named(&b).as_deref(), Some(path));
        }
        // A ratio sweep: the load cases' verdict of the first variant stands in, the couplings
        // are walked in each.
        let ratio = Rule::new(&base, Reread::of(&["planetary"]));
        assert!(ratio.load_cases_constant && !ratio.cases_constant);
        let mut known = Known::default();
        assert!(first_walk(&ratio, &mut known, &a, None));
        let mut c = a.clone();
        c.load_cases[0].yaw_inertia_moment_nm = f64::NAN;
        assert!(!first_walk(&ratio, &mut Known::default(), &c, None));
        assert!(first_walk(&ratio, &mut known, &c, None), "the first variant's verdict stands in");
        let mut c = a.clone();
        c.couplings[1].outer.sun_torque_nm = f64::NAN;
        assert!(!first_walk(&ratio, &mut known, &c, None), "the couplings are walked");
        // A section the variant took from the base: the base's verdict.
        let mut b = a.clone();
        b.design.vehicle.mass_kg = f64::NAN;
        assert!(walk(&b));
        assert!(!first_walk(&vehicle, &mut Known::default(), &b, None));
        // The chosen set's sizing and gear set: the memo's verdict of the first time it gave it.
        let mut sets = SetVerdicts::default();
        assert!(first_walk(&rule, &mut Known::default(), &a, Some(&mut sets)));
        let mut b = a.clone();
        let set = b.gear_stage.chosen.as_mut().unwrap().gear_set.as_mut().unwrap();
        set.ring.reference_diameter_mm = f64::NAN;
        assert!(first_walk(&rule, &mut Known::default(), &b, Some(&mut sets)), "the memo's verdict stands in");
        assert!(!first_walk(&rule, &mut Known::default(), &b, Some(&mut SetVerdicts::default())));
        assert!(!first_walk(&rule, &mut Known::default(), &b, None));
        assert_eq!(named(&b).as_deref(), Some("gear_stage.chosen.gear_set.ring.reference_diameter_mm"));
        // A base design that is not finite sends every variant's design to the full audit.
        let mut bad = base.clone();
        bad.vehicle.mass_kg = f64::INFINITY;
        assert!(!Rule::new(&bad, Reread::of(&["rating"])).base_finite);
    }
}
