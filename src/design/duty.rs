//! The `[duty]` section: how the design's life is spent, for the Miner summation of
//! ISO 6336-6:2019 (the `duty` stage).
//!
//! A drivetrain design shares its life `duty.life_h` between its load cases
//! (`[[duty.shares]]`, each in `hours` or `percent`) and the time the device carries no torque
//! (`duty.unloaded_hours` or `duty.unloaded_percent`, straight driving); the shares must add up
//! to the life. A gear-pair design gives a load spectrum instead (`[[duty.bins]]`, the form of
//! ISO 6336-6:2019 Table 4): bins of pinion torque (a level, or a class `torque_min_nm` to
//! `torque_max_nm` taken at its upper edge as Table C.2 does), each with its pinion load cycles
//! or its time, optionally its own speed and K_Hβ. The bins' time adds up to the life, or to
//! `duty.spectrum_h` when the spectrum is a measured sample that the life extrapolates.

use serde::Serialize;

use super::model::BeyondEndurance;
use super::reader::{Range, Section};

/// The S–N curve of the Miner summation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SnCurve {
    /// The life factor Z_NT (Y_NT) on the endurance strength with every other factor at its
    /// endurance value, the limited-life line extended below N_static: the curve of
    /// ISO 6336-6:2019 Annex C (its Table C.2 prints Z_NT = 1.61 at 9.05e4 cycles).
    AnnexC,
    /// The permissible stress of the single rating at every N: Z_L Z_v Z_R Z_X (Y_δrelT Y_RrelT
    /// Y_X) run to their static values at N_static (ISO 6336-2/-3:2006 clause 10), flat on the
    /// static limb.
    Interpolated,
}

impl SnCurve {
    /// The design-file spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            SnCurve::AnnexC => "annex_c",
            SnCurve::Interpolated => "interpolated",
        }
    }
}

/// Which pitting the flank's S–N curve allows (ISO 6336-2:2006 Table 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Pitting {
    /// No pitting permitted: the rating's own Z_NT line.
    NotPermitted,
    /// Limited pitting permitted (St, V, GGG, GTS, Eh, IF): 1.6 to 6·10^5, 1.0 from 10^7 to 10^9.
    Limited,
}

/// Settings common to every duty.
#[derive(Debug, Clone, Serialize)]
pub struct DutySettings {
    /// The design life the duty spans, h.
    pub life_h: f64,
    /// K_A on the spectrum's torques (1: the spectrum is the whole load, ISO 6336-6:2019).
    pub application_factor: f64,
    /// The S–N curve.
    pub sn_curve: SnCurve,
    /// Beyond the endurance knee.
    pub beyond_endurance: BeyondEndurance,
    /// The flank's curve.
    pub pitting: Pitting,
}

/// What a share of a drivetrain's life is spent in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShareOf {
    /// A `[[load_cases]]` entry, rated at its own steady or peak point.
    LoadCase,
    /// A `[[manoeuvres]]` entry, simulated and counted into a spectrum by time at level.
    Manoeuvre,
}

/// One load case's (or manoeuvre's) share of a drivetrain's life.
#[derive(Debug, Clone, Serialize)]
pub struct DutyShare {
    /// The load case's (or manoeuvre's) name.
    pub load_case: String,
    /// Which of the two it names.
    pub of: ShareOf,
    /// Hours in it over the life (half on each side of the vehicle).
    pub hours: f64,
    /// How the file gave it: `hours` or `percent`.
    pub given_as: ShareUnit,
}

/// How a duty share is given: hours over the life or a percentage of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShareUnit {
    /// Hours (`hours`, `unloaded_hours`).
    Hours,
    /// Per cent of the life (`percent`, `unloaded_percent`, `life_share_pct`).
    Percent,
}

impl ShareUnit {
    /// The hours of a share of `v` in this unit over a life of `life_h` hours.
    pub fn hours(self, v: f64, life_h: f64) -> f64 {
        match self {
            ShareUnit::Hours => v,
            ShareUnit::Percent => life_h * v / 100.0,
        }
    }
}

/// A drivetrain's duty.
#[derive(Debug, Clone, Serialize)]
pub struct StageDuty {
    /// Life, K_A, curve.
    pub settings: DutySettings,
    /// Loaded shares.
    pub shares: Vec<DutyShare>,
    /// Hours with no torque on the device.
    pub unloaded_h: f64,
    /// True when the design has no `[duty]` and the duty is `rating.life_h` shared by
    /// `load_cases[].life_share_pct`.
    pub from_life_shares: bool,
}

/// How much of a bin the spectrum holds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BinAmount {
    /// Pinion load cycles.
    Cycles(f64),
    /// Time, s.
    Seconds(f64),
}

/// One bin of a gear pair's load spectrum (ISO 6336-6:2019 Table 4).
#[derive(Debug, Clone, Serialize)]
pub struct SpectrumBinSpec {
    /// The bin's label (its number in the file, from 1).
    pub label: String,
    /// The torque the bin is rated at (the class's upper edge), N·m.
    pub torque_nm: f64,
    /// The class's lower edge, when given, N·m.
    pub torque_min_nm: Option<f64>,
    /// Pinion speed, 1/min (None: the load's speed).
    pub speed_rpm: Option<f64>,
    /// Cycles or time in the spectrum.
    pub amount: BinAmount,
    /// K_Hβ of this bin when known from a load-distribution analysis.
    pub k_h_beta: Option<f64>,
}

/// A gear pair's duty.
#[derive(Debug, Clone, Serialize)]
pub struct PairDuty {
    /// Life, K_A, curve.
    pub settings: DutySettings,
    /// The length of the measured sample the bins describe, h (None: the bins span the life).
    pub spectrum_h: Option<f64>,
    /// The bins.
    pub bins: Vec<SpectrumBinSpec>,
}

/// How closely shares and bins must add up to the time they span (rounded inputs, such as a
/// measured spectrum's seconds, are allowed 0.01 %).
const SPAN_TOLERANCE: f64 = 1e-4;

fn settings(s: &Section, life_default: f64, beyond_default: BeyondEndurance) -> DutySettings {
    let life_h = s.f64_or("life_h", life_default, Range::gt_le(0.0, 1e7));
    let application_factor = s.f64_or("application_factor", 1.0, Range::ge_le(1.0, 4.0));
    let sn_curve = match s.choice("sn_curve", &["annex_c", "interpolated"], Some("annex_c")) {
        Some("interpolated") => SnCurve::Interpolated,
        _ => SnCurve::AnnexC,
    };
    let default_beyond = match beyond_default {
        BeyondEndurance::Flat => "flat",
        BeyondEndurance::Descending => "descending",
    };
    let beyond_endurance = match s.choice("beyond_endurance", &["descending", "flat"], Some(default_beyond)) {
        Some("flat") => BeyondEndurance::Flat,
        _ => BeyondEndurance::Descending,
    };
    let pitting = match s.choice("pitting", &["not_permitted", "limited"], Some("not_permitted")) {
        Some("limited") => Pitting::Limited,
        _ => Pitting::NotPermitted,
    };
    if pitting == Pitting::Limited && sn_curve == SnCurve::Interpolated {
        s.reader().problem(
            s.key("pitting"),
            s.raw("pitting"),
            "limited pitting has no interpolated curve (the single rating rates no pitting permitted); use sn_curve = \"annex_c\"",
        );
    }
    DutySettings { life_h, application_factor, sn_curve, beyond_endurance, pitting }
}

/// Exactly one of two keys, as a number >= 0; files a problem naming both otherwise.
/// One of two keys, hours (`a`) or per cent of the life (`b`), with the unit it was given in.
fn hours_or_percent(s: &Section, a: &'static str, b: &'static str) -> Option<(ShareUnit, f64)> {
    let va = s.f64_opt(a, Range::ge_le(0.0, 1e7));
    let vb = s.f64_opt(b, Range::ge_le(0.0, 100.0));
    match (s.raw(a).is_some(), s.raw(b).is_some()) {
        (true, true) => {
            s.reader().problem(s.key(b), s.raw(b), format!("give {a} or {b}, not both"));
            None
        }
        (false, false) => {
            s.reader().problem_of(
                crate::error::ProblemKind::Missing,
                s.key(a),
                None,
                format!("missing; give {a} or {b}"),
            );
            None
        }
        (true, false) => va.map(|v| (ShareUnit::Hours, v)),
        (false, true) => vb.map(|v| (ShareUnit::Percent, v)),
    }
}

/// Reads a drivetrain's `[duty]`; `names` are the load cases' names. Without the section the
/// duty is `life_h` shared by each case's `life_share_pct`.
pub(crate) fn read_stage(
    s: &Section,
    names: &[String],
    manoeuvres: &[String],
    life_shares: &[f64],
    life_h: f64,
    beyond: BeyondEndurance,
) -> Option<StageDuty> {
    if !s.present() {
        return Some(life_share_duty(names, life_shares, life_h, beyond));
    }
    let settings = settings(s, life_h, beyond);
    let life = settings.life_h;
    let mut ok = true;
    let unloaded = read_unloaded(s, life);
    let mut shares = Vec::new();
    let items = s.tables("shares");
    if items.is_empty() && s.raw("shares").is_some() {
        s.reader().problem(s.key("shares"), None, "empty; list at least one load case with its hours or percent");
        ok = false;
    } else if items.is_empty() {
        s.reader().problem_of(
            crate::error::ProblemKind::Missing,
            s.key("shares"),
            None,
            "missing; give [[duty.shares]] with load_case and hours or percent for each loaded case",
        );
        ok = false;
    }
    let mut seen: Vec<String> = Vec::new();
    for t in &items {
        shares.extend(read_share(t, [names, manoeuvres], &mut seen, life, &mut ok));
    }
    s.finish();
    let unloaded_h = unloaded?;
    if ok {
        let total: f64 = shares.iter().map(|x| x.hours).sum::<f64>() + unloaded_h;
        if (total - life).abs() > SPAN_TOLERANCE * life {
            s.reader().problem(
                s.key("shares"),
                None,
                format!(
                    "the shares and the unloaded time add up to {total:.6} h ({:.4} %); they must add up to duty.life_h = {life} h (100 %, within 0.01 %)",
                    100.0 * total / life
                ),
            );
            ok = false;
        }
    }
    ok.then_some(StageDuty { settings, shares, unloaded_h, from_life_shares: false })
}

/// Without `[duty]`: `life_h` shared by each load case's `life_share_pct`, the rest unloaded.
fn life_share_duty(names: &[String], life_shares: &[f64], life_h: f64, beyond: BeyondEndurance) -> StageDuty {
    let shares: Vec<DutyShare> = names
        .iter()
        .zip(life_shares)
        .filter(|(_, p)| **p > 0.0)
        .map(|(n, p)| DutyShare {
            load_case: n.clone(),
            of: ShareOf::LoadCase,
            hours: life_h * p / 100.0,
            given_as: ShareUnit::Percent,
        })
        .collect();
    let loaded: f64 = shares.iter().map(|x| x.hours).sum();
    StageDuty {
        settings: DutySettings {
            life_h,
            application_factor: 1.0,
            sn_curve: SnCurve::AnnexC,
            beyond_endurance: beyond,
            pitting: Pitting::NotPermitted,
        },
        shares,
        unloaded_h: (life_h - loaded).max(0.0),
        from_life_shares: true,
    }
}

/// `duty.unloaded_hours` or `duty.unloaded_percent` of `life` h (none given: 0 h).
fn read_unloaded(s: &Section, life: f64) -> Option<f64> {
    match (s.raw("unloaded_hours").is_some(), s.raw("unloaded_percent").is_some()) {
        (false, false) => {
            s.has("unloaded_hours");
            s.has("unloaded_percent");
            Some(0.0)
        }
        _ => hours_or_percent(s, "unloaded_hours", "unloaded_percent").map(|(unit, v)| unit.hours(v, life)),
    }
}

/// One `[[duty.shares]]` entry: a load case (of `lists[0]`) or a manoeuvre (of `lists[1]`) with
/// its hours or percent of `life`, named once (`seen`). A problem is filed and clears `ok`; the
/// share is None when it cannot be counted.
fn read_share(
    t: &Section,
    lists: [&[String]; 2],
    seen: &mut Vec<String>,
    life: f64,
    ok: &mut bool,
) -> Option<DutyShare> {
    let (names, manoeuvres) = (lists[0], lists[1]);
    let of = if t.raw("manoeuvre").is_some() && t.raw("load_case").is_none() {
        ShareOf::Manoeuvre
    } else {
        ShareOf::LoadCase
    };
    let (key, known_names) = match of {
        ShareOf::LoadCase => ("load_case", names),
        ShareOf::Manoeuvre => ("manoeuvre", manoeuvres),
    };
    t.has("manoeuvre");
    let name = t.string_opt(if of == ShareOf::LoadCase { "load_case" } else { "manoeuvre" });
    if t.raw("manoeuvre").is_some() && t.raw("load_case").is_some() {
        t.reader().problem(t.key("manoeuvre"), t.raw("manoeuvre"), "give load_case or manoeuvre, not both");
        *ok = false;
    } else if name.is_none() && !t.has("load_case") {
        t.reader().problem_of(
            crate::error::ProblemKind::Missing,
            t.key("load_case"),
            None,
            "missing; the name of a [[load_cases]] entry (or manoeuvre = a [[manoeuvres]] entry) is required",
        );
    }
    let amount = hours_or_percent(t, "hours", "percent");
    t.finish();
    let (Some(name), Some((how, v))) = (name, amount) else {
        *ok = false;
        return None;
    };
    if !known_names.contains(&name) {
        let known = if known_names.is_empty() {
            "none".to_string()
        } else {
            known_names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")
        };
        let what = if of == ShareOf::LoadCase { "load case" } else { "manoeuvre" };
        t.reader().problem_of(
            crate::error::ProblemKind::Value,
            t.key(key),
            t.raw(key),
            format!("no {what} of that name; known: {known}"),
        );
        *ok = false;
        return None;
    }
    if seen.contains(&name) {
        t.reader().problem(t.key(key), t.raw(key), "listed twice; give each one share");
        *ok = false;
        return None;
    }
    seen.push(name.clone());
    let hours = how.hours(v, life);
    Some(DutyShare { load_case: name, of, hours, given_as: how })
}

/// Reads a gear pair's `[duty]`; None when the design has none (or it is invalid, with the
/// problems filed).
pub(crate) fn read_pair(s: &Section, life_h: f64, speed_rpm: f64, beyond: BeyondEndurance) -> Option<Option<PairDuty>> {
    read_spectrum(s, life_h, speed_rpm, beyond, true)
}

/// A bin's amount: its `cycles`, `time_s` or `hours` (exactly one).
fn read_bin_amount(t: &Section) -> Option<BinAmount> {
    match (t.raw("cycles").is_some(), t.raw("time_s").is_some(), t.raw("hours").is_some()) {
        (true, false, false) => t.f64_opt("cycles", Range::ge_le(0.0, 1e15)).map(BinAmount::Cycles),
        (false, true, false) => t.f64_opt("time_s", Range::ge_le(0.0, 1e12)).map(BinAmount::Seconds),
        (false, false, true) => {
            t.f64_opt("hours", Range::ge_le(0.0, 1e9)).map(|h| BinAmount::Seconds(h * crate::units::S_PER_H))
        }
        (false, false, false) => {
            t.reader().problem_of(
                crate::error::ProblemKind::Missing,
                t.key("cycles"),
                None,
                "missing; give the bin's cycles, time_s or hours",
            );
            None
        }
        _ => {
            for k in ["cycles", "time_s", "hours"] {
                t.has(k);
            }
            t.reader().problem(t.key("time_s"), None, "give one of cycles, time_s or hours, not several");
            None
        }
    }
}

/// A bin's torque, N·m: `torque_nm` (`level`), or the upper edge of the class `torque_min_nm`
/// (`lo`) .. `torque_max_nm` (`hi`); one of the two forms, whole.
fn read_bin_torque(t: &Section, level: Option<f64>, lo: Option<f64>, hi: Option<f64>) -> Option<f64> {
    match (t.raw("torque_nm").is_some(), lo, hi) {
        (true, None, None) if t.raw("torque_min_nm").is_none() && t.raw("torque_max_nm").is_none() => level,
        (false, Some(a), Some(b)) => {
            if a > b {
                t.reader().problem(
                    t.key("torque_min_nm"),
                    t.raw("torque_min_nm"),
                    format!("above torque_max_nm = {b} N·m; a bin runs from its lower to its upper torque"),
                );
                None
            } else {
                Some(b)
            }
        }
        (false, None, None) if t.raw("torque_min_nm").is_none() && t.raw("torque_max_nm").is_none() => {
            t.reader().problem_of(
                crate::error::ProblemKind::Missing,
                t.key("torque_nm"),
                None,
                "missing; give torque_nm or torque_min_nm and torque_max_nm",
            );
            None
        }
        (true, _, _) => {
            t.reader().problem(
                t.key("torque_nm"),
                t.raw("torque_nm"),
                "give torque_nm or the class torque_min_nm .. torque_max_nm, not both",
            );
            None
        }
        _ => {
            if t.raw("torque_min_nm").is_none() || t.raw("torque_max_nm").is_none() {
                let missing = if t.raw("torque_min_nm").is_none() { "torque_min_nm" } else { "torque_max_nm" };
                t.reader().problem_of(
                    crate::error::ProblemKind::Missing,
                    t.key(missing),
                    None,
                    "missing; a class needs both torque_min_nm and torque_max_nm",
                );
            }
            None
        }
    }
}

/// Whether the spectrum's bins carry some load, and their time (cycles at their speed, or
/// `speed_rpm`) spans `spectrum_h` or else the life `life_h`; a problem is filed when not.
fn spectrum_spans(s: &Section, bins: &[SpectrumBinSpec], spectrum_h: Option<f64>, life_h: f64, speed_rpm: f64) -> bool {
    if bins
        .iter()
        .all(|b| b.torque_nm <= 0.0 || matches!(b.amount, BinAmount::Cycles(c) | BinAmount::Seconds(c) if c <= 0.0))
    {
        s.reader().problem(
            s.key("bins"),
            None,
            "no bin carries both a torque and some cycles or time; the spectrum is empty",
        );
        return false;
    }
    // The bins' time (cycles at their speed) spans the sample, or the life.
    let total_h: f64 = bins
        .iter()
        .map(|b| match b.amount {
            BinAmount::Seconds(t) => t / crate::units::S_PER_H,
            BinAmount::Cycles(c) => crate::units::hours_for_cycles(c, b.speed_rpm.unwrap_or(speed_rpm)),
        })
        .sum();
    let (span, key) = match spectrum_h {
        Some(h) => (h, "duty.spectrum_h"),
        None => (life_h, "duty.life_h"),
    };
    if (total_h - span).abs() > SPAN_TOLERANCE * span {
        s.reader().problem(
            s.key("bins"),
            None,
            format!(
                "the bins' time adds up to {total_h:.4} h; it must add up to {key} = {span} h (within 0.01 %); give duty.spectrum_h when the spectrum is a sample of the life"
            ),
        );
        return false;
    }
    true
}

/// Reads a spectrum `[duty]` (a pair's, or a planetary stage's of its input member: there
/// `cycles` are the input member's revolutions and a bin's K_Hβ is not asked for, the stage
/// having two meshes).
pub(crate) fn read_spectrum(
    s: &Section,
    life_h: f64,
    speed_rpm: f64,
    beyond: BeyondEndurance,
    allow_k_h_beta: bool,
) -> Option<Option<PairDuty>> {
    if !s.present() {
        return Some(None);
    }
    let settings = settings(s, life_h, beyond);
    let spectrum_h = s.f64_opt("spectrum_h", Range::gt_le(0.0, 1e7));
    let mut ok = true;
    let items = s.tables("bins");
    if items.is_empty() {
        let (kind, msg) = if s.raw("bins").is_some() {
            (
                crate::error::ProblemKind::Other,
                "empty spectrum; give at least one bin with its torque and its cycles or time",
            )
        } else {
            (
                crate::error::ProblemKind::Missing,
                "missing; give [[duty.bins]] (torque_nm or torque_min_nm and torque_max_nm, with cycles or time_s)",
            )
        };
        s.reader().problem_of(kind, s.key("bins"), None, msg);
        ok = false;
    }
    let mut bins = Vec::new();
    for (i, t) in items.iter().enumerate() {
        let level = t.f64_opt("torque_nm", Range::ge_le(0.0, 1e9));
        let lo = t.f64_opt("torque_min_nm", Range::ge_le(0.0, 1e9));
        let hi = t.f64_opt("torque_max_nm", Range::ge_le(0.0, 1e9));
        let speed = t.f64_opt("speed_rpm", Range::gt_le(0.0, 1e6));
        let khb = if allow_k_h_beta { t.f64_opt("k_h_beta", Range::ge_le(1.0, 10.0)) } else { None };
        let amount = read_bin_amount(t);
        let torque = read_bin_torque(t, level, lo, hi);
        t.finish();
        match (torque, amount) {
            (Some(torque_nm), Some(amount)) => bins.push(SpectrumBinSpec {
                label: format!("{}", i + 1),
                torque_nm,
                torque_min_nm: lo,
                speed_rpm: speed,
                amount,
                k_h_beta: khb,
            }),
            _ => ok = false,
        }
    }
    s.finish();
    let ok = ok && spectrum_spans(s, &bins, spectrum_h, settings.life_h, speed_rpm);
    ok.then_some(Some(PairDuty { settings, spectrum_h, bins }))
}
