//! What-if sweeps: vary any numeric or named key of the design file over a range or a list, run
//! the cartesian product of the variations through the full pipeline on all cores, and rank the
//! results by an objective. The ranking streams: each worker keeps its best few, the Pareto
//! front of stage mass against minimum safety and a sample of failures, so memory stays flat
//! however many variants run.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};
use toml::Value;

use crate::design::{self, Design};
use crate::error::{DesignError, KeyError, ProblemKind, UsageError};
use crate::{Analysis, analyse};

mod audit;
pub mod device;
pub mod kinds;

/// One `--vary KEY=SPEC`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Variation {
    /// Dotted key, with `[i]` for array elements.
    pub key: String,
    /// The values it takes.
    pub values: Values,
    /// Whether the values are a range `a..b:step` (evenly spaced) rather than a list.
    #[serde(skip)]
    pub from_range: bool,
}

/// The values a variation takes: a list, or an evenly spaced range kept as its start, step and
/// count, each value made when it is asked for (a range of 10^6 values is 32 MB once built, as
/// much as the rest of a sweep). It is written (JSON) and read back as the list of its values.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Values as listed.
    List(Vec<VaryValue>),
    /// `start + step · i` for i in 0..count, whole numbers.
    Ints {
        /// The first value.
        start: i64,
        /// The step.
        step: i64,
        /// How many values.
        count: usize,
    },
    /// `start + step · i` for i in 0..count, rounded to 12 significant digits (`round_clean`).
    Floats {
        /// The first value.
        start: f64,
        /// The step.
        step: f64,
        /// How many values.
        count: usize,
    },
}

impl Values {
    /// How many values.
    pub fn len(&self) -> usize {
        match self {
            Values::List(v) => v.len(),
            Values::Ints { count, .. } | Values::Floats { count, .. } => *count,
        }
    }

    /// No values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `i`-th value (i < len).
    pub fn get(&self, i: usize) -> VaryValue {
        match self {
            Values::List(v) => v[i].clone(),
            Values::Ints { start, step, .. } => VaryValue::Int(start + step * i as i64),
            Values::Floats { start, step, .. } => VaryValue::Float(round_clean(start + step * i as f64)),
        }
    }

    /// Every value, in order.
    pub fn iter(&self) -> impl Iterator<Item = VaryValue> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }
}

impl Serialize for Values {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

impl<'de> Deserialize<'de> for Values {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Vec::<VaryValue>::deserialize(d).map(Values::List)
    }
}

/// A value a key takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum VaryValue {
    /// A whole number.
    Int(i64),
    /// A number.
    Float(f64),
    /// true / false.
    Bool(bool),
    /// A name.
    Str(String),
}

impl VaryValue {
    pub(crate) fn to_toml(&self) -> Value {
        match self {
            VaryValue::Int(i) => Value::Integer(*i),
            VaryValue::Float(f) => Value::Float(*f),
            VaryValue::Bool(b) => Value::Boolean(*b),
            VaryValue::Str(s) => Value::String(s.clone()),
        }
    }

    /// As shown in tables.
    pub fn show(&self) -> String {
        match self {
            VaryValue::Int(i) => i.to_string(),
            VaryValue::Float(f) if *f != 0.0 && !(1e-5..1e16).contains(&f.abs()) => format!("{f:e}"),
            VaryValue::Float(f) => {
                let s = format!("{f:.6}");
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            }
            VaryValue::Bool(b) => b.to_string(),
            VaryValue::Str(s) => s.clone(),
        }
    }
}

fn bad(value: &str, message: impl Into<String>) -> UsageError {
    UsageError::BadFlag { flag: "--vary".into(), value: value.into(), message: message.into() }
}

/// The most values one range may hold.
pub const MAX_RANGE_VALUES: usize = 10_000_000;

/// How many values `KEY=SPEC` stands for, counted without building them (a range of 1e7 values
/// is 300 MB once built), so that a sweep beyond `--max-variants` is refused first. A spec that
/// does not parse counts as one: [`parse_variation`] then names its fault.
pub fn value_count(arg: &str) -> f64 {
    let Some((_, spec)) = arg.split_once('=') else { return 1.0 };
    if let Some((a, rest)) = spec.split_once("..")
        && let Some((b, step)) = rest.split_once(':')
        && let (Ok(a), Ok(b), Ok(s)) = (a.trim().parse::<f64>(), b.trim().parse::<f64>(), step.trim().parse::<f64>())
    {
        let steps = ((b - a) / s + 1e-9).floor();
        return if steps.is_nan() || steps < 0.0 { 1.0 } else { steps + 1.0 };
    }
    spec.split(',').filter(|v| !v.trim().is_empty()).count().max(1) as f64
}

/// Parses `KEY=a..b:step` or `KEY=v1,v2,...`.
pub fn parse_variation(arg: &str) -> Result<Variation, UsageError> {
    let Some((key, spec)) = arg.split_once('=') else {
        return Err(bad(
            arg,
            "expected KEY=SPEC, such as planetary.target_ratio=5.5..7.5:0.05 or materials.sun=20CrMnTi,18CrNiMo7-6",
        ));
    };
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.is_empty()) {
        return Err(bad(arg, "the key must be a dotted design-file key such as rating.life_h"));
    }
    let spec = spec.trim();
    let values = if let Some((range, step)) = spec.split_once("..").map(|(a, rest)| (a, rest.split_once(':'))) {
        let Some((b, step)) = step else {
            return Err(bad(arg, "a range needs a step: a..b:step"));
        };
        let b_text = b;
        let a: f64 = range.trim().parse().map_err(|_| bad(arg, format!("range start {range:?} is not a number")))?;
        let b: f64 = b.trim().parse().map_err(|_| bad(arg, format!("range end {b:?} is not a number")))?;
        let s: f64 = step.trim().parse().map_err(|_| bad(arg, format!("step {step:?} is not a number")))?;
        if !(a.is_finite() && b.is_finite() && s.is_finite()) || s <= 0.0 || b < a {
            return Err(bad(arg, "a range needs finite a <= b and a step > 0"));
        }
        // Counted in f64 first: (b − a)/s may exceed usize (or be infinite for a subnormal step).
        let steps = ((b - a) / s + 1e-9).floor();
        if !steps.is_finite() || steps + 1.0 > MAX_RANGE_VALUES as f64 {
            let count = if steps.is_finite() { format!("{:.0}", steps + 1.0) } else { "infinitely many".to_string() };
            return Err(bad(arg, format!("{count} values in one range; at most {MAX_RANGE_VALUES}")));
        }
        let n = steps as usize + 1;
        // Whole-number ends and step make whole values: an integer key (planetary.planets)
        // takes them, and a float key takes a whole number too.
        let whole = |t: &str| t.trim().parse::<i64>().ok();
        match (whole(range), whole(b_text), whole(step)) {
            (Some(a), Some(_), Some(s)) => Values::Ints { start: a, step: s, count: n },
            _ => Values::Floats { start: a, step: s, count: n },
        }
    } else {
        let list = spec
            .split(',')
            .map(|v| v.trim())
            .filter(|v| !v.is_empty())
            .map(|v| {
                if let Ok(i) = v.parse::<i64>() {
                    VaryValue::Int(i)
                } else if let Ok(f) = v.parse::<f64>() {
                    if f.is_finite() { VaryValue::Float(f) } else { VaryValue::Str(v.to_string()) }
                } else if v == "true" || v == "false" {
                    VaryValue::Bool(v == "true")
                } else {
                    VaryValue::Str(v.to_string())
                }
            })
            .collect::<Vec<_>>();
        Values::List(list)
    };
    if values.is_empty() {
        return Err(bad(arg, "no values"));
    }
    let from_range = spec.contains("..");
    Ok(Variation { key: key.to_string(), values, from_range })
}

/// `5.5-7.0`: two numbers joined by a dash, a range written the wrong way.
fn looks_like_dash_range(text: &str) -> bool {
    text.char_indices().skip(1).any(|(i, c)| {
        c == '-'
            && !text[..i].ends_with(['e', 'E'])
            && text[..i].parse::<f64>().is_ok()
            && text[i + 1..].parse::<f64>().is_ok()
    })
}

/// Rounds away the binary noise of a + s·i (keeps 12 significant digits).
fn round_clean(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let mag = 10f64.powi(11 - x.abs().log10().floor() as i32);
    let r = (x * mag).round() / mag;
    // A subnormal or huge x overflows the scale (x · inf / inf is NaN): keep it as it is.
    if r.is_finite() { r } else { x }
}

/// The part of the base table that a variant changing the top-level sections `changed` must
/// hold for `design::from_table_partial`: the sections it re-reads (`design::partial::Reread`,
/// the one statement of which sections are read together).
pub fn variant_table(base: &toml::Table, changed: &[String]) -> toml::Table {
    design::partial::variant_table(base, &design::partial::Reread::of(changed))
}

/// Sets a dotted key (with `[i]` indices) in a TOML table, creating tables on the way.
pub fn set_key(table: &mut toml::Table, key: &str, value: Value) -> Result<(), KeyError> {
    // A key the table holds already (a sweep worker's variant table holds every varied key,
    // set by the last variant) is assigned in place: no part list, no key string made (issue
    // 14). The walk below gives the same table: it would replace the same value.
    if let Some(slot) = existing_mut(table, key) {
        *slot = value;
        return Ok(());
    }
    set_key_walk(table, key, value)
}

/// [`set_key`] by walking the path, creating tables on the way.
fn set_key_walk(table: &mut toml::Table, key: &str, value: Value) -> Result<(), KeyError> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut cur: &mut toml::Table = table;
    for (n, part) in parts.iter().enumerate() {
        let last = n + 1 == parts.len();
        let (name, index) = match part.split_once('[') {
            Some((name, rest)) => {
                let idx: usize =
                    rest.trim_end_matches(']').parse().map_err(|_| KeyError::BadIndex { part: part.to_string() })?;
                (name, Some(idx))
            }
            None => (*part, None),
        };
        match index {
            None if last => {
                cur.insert(name.to_string(), value);
                return Ok(());
            }
            None => {
                let entry = cur.entry(name.to_string()).or_insert_with(|| Value::Table(toml::Table::new()));
                cur = entry.as_table_mut().ok_or_else(|| KeyError::NotATable { name: name.to_string() })?;
            }
            Some(i) => {
                let arr = cur
                    .get_mut(name)
                    .and_then(Value::as_array_mut)
                    .ok_or_else(|| KeyError::NotAnArray { name: name.to_string() })?;
                let len = arr.len();
                let el =
                    arr.get_mut(i).ok_or_else(|| KeyError::IndexBeyond { name: name.to_string(), index: i, len })?;
                if last {
                    *el = value;
                    return Ok(());
                }
                cur =
                    el.as_table_mut().ok_or_else(|| KeyError::ElementNotATable { name: name.to_string(), index: i })?;
            }
        }
    }
    Ok(())
}

/// The value at dotted `key` (with `[i]` indices) when every part of it exists, each but the
/// last a table (an element `[i]` of an array), and every index is written `[digits]`; None
/// otherwise, and [`set_key`] then walks and creates the path, or names what is wrong with it.
fn existing_mut<'t>(table: &'t mut toml::Table, key: &str) -> Option<&'t mut Value> {
    let element = |t: &'t mut toml::Table, part: &str| -> Option<&'t mut Value> {
        match part.split_once('[') {
            None => t.get_mut(part),
            Some((name, rest)) => {
                let digits = rest.strip_suffix(']')?;
                if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
                    return None;
                }
                t.get_mut(name)?.as_array_mut()?.get_mut(digits.parse::<usize>().ok()?)
            }
        }
    };
    let mut parts = key.split('.');
    let mut cur = element(table, parts.next()?)?;
    for part in parts {
        cur = element(cur.as_table_mut()?, part)?;
    }
    Some(cur)
}

/// What to rank by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Smallest ring reference diameter that passes every check.
    MinRingDiameter,
    /// Smallest stage mass (sun, planets, ring) that passes every check.
    MinMass,
    /// Largest minimum safety ratio (S/S_min over every gear, contact and bending).
    MaxMinSafety,
    /// Longest life of the first part to fail over the duty (gears by ISO 6336-6:2019 Miner,
    /// clutch and brake linings by wear); a variant where nothing wears out ranks first.
    MaxMinLifeH,
}

impl Objective {
    /// Parses the CLI name.
    pub fn parse(s: &str) -> Option<Objective> {
        match s {
            "min_ring_diameter" => Some(Objective::MinRingDiameter),
            "min_mass" => Some(Objective::MinMass),
            "max_min_safety" => Some(Objective::MaxMinSafety),
            "max_min_life_h" => Some(Objective::MaxMinLifeH),
            _ => None,
        }
    }

    /// The CLI name.
    pub fn as_str(self) -> &'static str {
        match self {
            Objective::MinRingDiameter => "min_ring_diameter",
            Objective::MinMass => "min_mass",
            Objective::MaxMinSafety => "max_min_safety",
            Objective::MaxMinLifeH => "max_min_life_h",
        }
    }
}

/// What the pipeline chose for a variant's gear stage: the tooth counts, planets, module and
/// helix angle its tooth-count search (or the design) gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chosen {
    /// β, degrees.
    pub helix_angle_deg: f64,
    /// m_n, mm.
    pub normal_module_mm: f64,
    /// Number of planets.
    pub planets: u32,
    /// z_planet.
    pub z_planet: u32,
    /// z_ring.
    pub z_ring: u32,
    /// z_sun.
    pub z_sun: u32,
}

/// One variant's outcome. A figure the variant did not compute (an invalid design, a stage
/// not built or not rated) is None (JSON null), never 0.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Outcome {
    /// What the pipeline chose for the gear stage (None: no stage built).
    pub chosen: Option<Chosen>,
    /// Position in the cartesian product (the last `--vary` changes fastest), from 0.
    pub index: usize,
    /// Life of the first part to fail over the duty, h (None: nothing wears out, or no gear set).
    pub min_life_h: Option<f64>,
    /// Smallest S/S_min over every gear and mesh, contact and bending.
    pub min_safety_ratio: Option<f64>,
    /// Every check passes.
    pub pass: bool,
    /// The first failing check, or the design error.
    pub reason: String,
    /// Ring reference diameter, mm.
    pub ring_diameter_mm: Option<f64>,
    /// Stage mass estimate, kg.
    pub stage_mass_kg: Option<f64>,
    /// The varied keys' values, in `--vary` order, typed as the design file takes them.
    pub values: Vec<VaryValue>,
    /// The variant could not be read or its results were not finite: its reason is final (a
    /// failed check's reason is found again without the quiet switch).
    #[serde(skip)]
    pub invalid: bool,
}

impl Outcome {
    fn mass(&self) -> f64 {
        self.stage_mass_kg.unwrap_or(0.0)
    }

    fn safety(&self) -> f64 {
        self.min_safety_ratio.unwrap_or(0.0)
    }

    fn key(&self, o: Objective) -> f64 {
        match o {
            Objective::MinRingDiameter => self.ring_diameter_mm.unwrap_or(f64::INFINITY),
            Objective::MinMass => self.stage_mass_kg.unwrap_or(f64::INFINITY),
            Objective::MaxMinSafety => -self.safety(),
            Objective::MaxMinLifeH => match (&self.min_life_h, self.ring_diameter_mm.is_some()) {
                (Some(h), _) => -h,
                (None, true) => f64::NEG_INFINITY,
                (None, false) => f64::INFINITY,
            },
        }
    }

    /// A variant that did not compute: every figure None.
    fn failed(index: usize, values: Vec<VaryValue>, reason: String) -> Outcome {
        Outcome {
            index,
            values,
            pass: false,
            min_safety_ratio: None,
            ring_diameter_mm: None,
            stage_mass_kg: None,
            min_life_h: None,
            chosen: None,
            reason,
            invalid: true,
        }
    }
}

/// Stage mass: sun and planets as discs of their reference diameter, the ring as an annulus from
/// its tip circle to 3.5 m_n beyond its root, steel at 7850 kg/m³.
pub fn stage_mass_kg(a: &Analysis) -> f64 {
    let Some(g) = a.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref()) else { return 0.0 };
    let rho = crate::clutch::STEEL_DENSITY_KG_M3 * crate::units::KG_MM3_PER_KG_M3; // kg/mm³
    let disc = |d: f64, b: f64| std::f64::consts::PI / 4.0 * d * d * b * rho;
    let ring_o = g.ring.root_diameter_mm + 2.0 * crate::gears::stage::MIN_RIM_MODULES * g.normal_module_mm;
    let ring =
        std::f64::consts::PI / 4.0 * (ring_o * ring_o - g.ring.tip_diameter_mm.powi(2)) * g.ring.face_width_mm * rho;
    disc(g.sun.reference_diameter_mm, g.sun.face_width_mm)
        + f64::from(g.planets) * disc(g.planet.reference_diameter_mm, g.planet.face_width_mm)
        + ring
}

fn outcome(index: usize, values: Vec<VaryValue>, a: &Analysis) -> Outcome {
    let ratio = a.rating.as_ref().map(|r| {
        r.governing.iter().map(|g| (g.s_h / r.min_safety.0).min(g.s_f / r.min_safety.1)).fold(f64::INFINITY, f64::min)
    });
    let reason = a
        .checks
        .iter()
        .find(|c| !c.pass)
        .map_or_else(|| "every check passes".to_string(), |c| format!("{}: {}", c.name, c.detail));
    let set = a.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref());
    Outcome {
        index,
        values,
        invalid: false,
        pass: a.pass(),
        min_safety_ratio: ratio.filter(|r| r.is_finite()),
        ring_diameter_mm: set.map(|g| g.ring.reference_diameter_mm),
        stage_mass_kg: set.map(|_| stage_mass_kg(a)),
        min_life_h: a.life.as_ref().and_then(|l| l.min_life_h()),
        chosen: set.map(|g| Chosen {
            z_sun: g.teeth.sun,
            z_planet: g.teeth.planet,
            z_ring: g.teeth.ring,
            planets: g.planets,
            normal_module_mm: g.normal_module_mm,
            helix_angle_deg: g.helix_angle_deg,
        }),
        reason,
    }
}

/// One part of a sweep spread over machines: variant i runs in shard i mod `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// How many shards the sweep is cut into.
    pub count: usize,
    /// This shard, 0 to `count` − 1.
    pub index: usize,
}

impl Shard {
    /// Parses `K/N` (0 <= K < N).
    pub fn parse(s: &str) -> Result<Shard, UsageError> {
        let bad = |m: &str| UsageError::BadFlag { flag: "--shard".into(), value: s.into(), message: m.into() };
        let (k, n) = s.split_once('/').ok_or_else(|| bad("expected K/N, such as 0/4 (shards 0 to N − 1)"))?;
        let (Ok(k), Ok(n)) = (k.trim().parse::<usize>(), n.trim().parse::<usize>()) else {
            return Err(bad("expected K/N with whole numbers, such as 0/4 (shards 0 to N − 1)"));
        };
        if n == 0 || k >= n {
            return Err(bad(&format!("the shard K must lie in 0 to N − 1 = {}", n.saturating_sub(1))));
        }
        Ok(Shard { index: k, count: n })
    }

    /// How many of `total` variants fall to this shard.
    pub fn len(&self, total: usize) -> usize {
        if self.index >= total { 0 } else { (total - self.index).div_ceil(self.count) }
    }

    /// The variant index of this shard's `j`-th variant.
    pub fn variant(&self, j: usize) -> usize {
        self.index + j * self.count
    }
}

/// The sweep's result.
///
/// Its fields, and those of [`Outcome`], [`Chosen`], [`Shard`] and
/// [`Variation`], are declared in alphabetical order: [`write_json`] writes them
/// straight from the structs, in declaration order, and the JSON has always had its keys sorted
/// (it was written through a `serde_json::Value`, whose maps sort). A test holds the two equal.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Sweep {
    /// A clutch or brake sweep: the outcome's figures are the device's (see [`device`]).
    #[serde(default)]
    pub device_sweep: bool,
    /// The first failing variants (by index) with their reasons.
    pub failures: Vec<Outcome>,
    /// How many of the best are kept (`--top`).
    pub keep: usize,
    /// Notes on the sweep itself.
    pub notes: Vec<String>,
    /// The objective.
    pub objective: Objective,
    /// Non-dominated passing variants: lighter or safer than every other.
    pub pareto_front: Vec<Outcome>,
    /// Variants that passed every check.
    pub passed: usize,
    /// Wall time; not part of the output, which is the same on every run.
    #[serde(skip)]
    pub seconds: f64,
    /// The shard this result is, when the sweep was cut into shards (`--shard K/N`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// The best passing variants, ranked.
    pub top: Vec<Outcome>,
    /// Variants run.
    pub total: usize,
    /// The variations.
    pub variations: Vec<Variation>,
}

/// Writes the sweep as pretty JSON, ending in a newline, as it goes: nothing of the size of the
/// document is held (a range's values are made one by one), so that a sweep of 10^6 values stays
/// small while it is written. The bytes are those of the sweep through a `serde_json::Value`
/// (keys sorted), as the JSON has always been written.
pub fn write_json(s: &Sweep, w: &mut dyn std::io::Write) -> std::io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, s)?;
    w.write_all(b"\n")
}

/// How many failing variants a sweep keeps (the first, by index).
const KEPT_FAILURES: usize = 20;

#[derive(Default)]
struct Acc {
    top: Vec<Outcome>,
    front: Vec<Outcome>,
    failures: Vec<Outcome>,
    passed: usize,
    /// Variants whose run panicked: index and message.
    panics: Vec<(usize, String)>,
}

/// The text of a caught panic.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into())
}

/// Which value of each variation variant `i` takes: the last variation changes fastest.
pub fn picks(variations: &[Variation], i: usize) -> Vec<usize> {
    let mut rest = i;
    let mut picks = vec![0usize; variations.len()];
    for (k, v) in variations.iter().enumerate().rev() {
        picks[k] = rest % v.values.len();
        rest /= v.values.len();
    }
    picks
}

/// `key = value` of every variation at variant `i`.
fn variant_values(variations: &[Variation], i: usize) -> String {
    variations
        .iter()
        .zip(picks(variations, i))
        .map(|(v, p)| format!("{} = {}", v.key, v.values.get(p).show()))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Acc {
    fn add(&mut self, o: Outcome, objective: Objective, keep: usize) {
        if !o.pass {
            if self.failures.len() < KEPT_FAILURES || self.failures.last().is_some_and(|l| l.index > o.index) {
                let pos = self.failures.partition_point(|f| f.index < o.index);
                self.failures.insert(pos, o);
                self.failures.truncate(KEPT_FAILURES);
            }
            return;
        }
        self.passed += 1;
        let better =
            |a: &Outcome, b: &Outcome| a.key(objective).total_cmp(&b.key(objective)).then(a.index.cmp(&b.index));
        let pos = self.top.partition_point(|t| better(t, &o).is_lt());
        if pos < keep {
            self.top.insert(pos, o.clone());
            self.top.truncate(keep);
        }
        // Pareto: minimise mass, maximise safety.
        let dominated = self.front.iter().any(|f| {
            f.mass() <= o.mass()
                && f.safety() >= o.safety()
                && (f.mass() < o.mass() || f.safety() > o.safety() || f.index < o.index)
        });
        if !dominated {
            self.front.retain(|f| !(o.mass() <= f.mass() && o.safety() >= f.safety()));
            self.front.push(o);
        }
    }

    /// Adds the kept outcomes of another part of the sweep (a worker's, or a shard's):
    /// the union's best, front and first failures are those of the whole.
    fn absorb(
        &mut self,
        top: Vec<Outcome>,
        front: Vec<Outcome>,
        failures: Vec<Outcome>,
        passed: usize,
        o: Objective,
        keep: usize,
    ) {
        // A variant can sit in both the top list and the front: add each once. `add` counts
        // the passing ones; the part's own count replaces that.
        let before = self.passed;
        let mut seen = std::collections::BTreeSet::new();
        for x in top.into_iter().chain(front).chain(failures) {
            if seen.insert(x.index) {
                self.add(x, o, keep);
            }
        }
        self.passed = before + passed;
    }
}

/// What to sweep.
pub struct SweepSpec<'a> {
    /// The design file's name, for messages.
    pub path: &'a str,
    /// The design file's table.
    pub base: &'a toml::Table,
    /// The design file's folder (relative file names resolve against it).
    pub dir: &'a std::path::Path,
    /// The variations.
    pub variations: Vec<Variation>,
    /// What to rank by.
    pub objective: Objective,
    /// How many of the best to keep.
    pub keep: usize,
    /// Largest sweep run without asking.
    pub max_variants: usize,
    /// Draw a progress bar on stderr (for runs longer than a second).
    pub progress: bool,
    /// Run only this shard's variants.
    pub shard: Option<Shard>,
}

/// Checks every `--vary` before any variant runs: the key must be one the design file knows and
/// may be varied, and each value (every listed one; a range's two ends and its second value, as
/// the ranges of the design file are intervals) must have the key's type and lie in its range.
/// A value is set alone in the base design; problems of other keys, and cross-field conditions,
/// are left to the variants, where they may depend on the other varied keys.
pub(crate) fn validate_values(
    path: &str,
    base: &toml::Table,
    dir: &std::path::Path,
    variations: &[Variation],
) -> Result<(), UsageError> {
    for v in variations {
        if v.key == "design.kind" {
            return Err(bad(&v.key, "the design kind cannot be varied: a sweep runs one kind of design"));
        }
        let n = v.values.len();
        let picks: Vec<usize> = if v.from_range { vec![0, 1.min(n - 1), n - 1] } else { (0..n).collect() };
        for &i in &picks {
            let val = &v.values.get(i);
            let shown = format!("{}={}", v.key, val.show());
            let mut t = base.clone();
            set_key(&mut t, &v.key, val.to_toml()).map_err(|e| bad(&shown, e.to_string()))?;
            let Err(DesignError::Invalid { problems, .. }) = design::any_from_table(path, &t, dir) else { continue };
            let own = |k: &str| {
                k == v.key || v.key.strip_prefix(k).is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
            };
            // The value's own problems (a cross-check with other keys is the variant's failure).
            if let Some(p) = problems.iter().find(|p| own(&p.key) && p.kind != ProblemKind::Other) {
                let mut msg = if p.key == v.key { p.message.clone() } else { format!("{}: {}", p.key, p.message) };
                if let VaryValue::Str(text) = val
                    && p.kind == ProblemKind::NotANumber
                    && looks_like_dash_range(text)
                {
                    msg.push_str("; a range is written a..b:step, such as 5.5..7.0:0.5");
                }
                // An unknown key is the key's fault; an unknown name (a material) the value's.
                return Err(bad(if p.kind == ProblemKind::UnknownKey { &v.key } else { &shown }, msg));
            }
        }
    }
    Ok(())
}

/// The number of variants of the cartesian product (usize::MAX when it overflows).
fn product_size(variations: &[Variation]) -> usize {
    variations.iter().map(|v| v.values.len()).try_fold(1usize, |acc, n| acc.checked_mul(n)).unwrap_or(usize::MAX)
}

/// Refuses a sweep beyond `--max-variants`.
fn check_limit(total: usize, max_variants: usize) -> Result<(), UsageError> {
    if total > max_variants {
        return Err(UsageError::BadFlag {
            flag: "--vary".into(),
            value: format!("{total} variants"),
            message: format!("more than the limit of {max_variants}; pass --max-variants {total} to run them"),
        });
    }
    Ok(())
}

/// A drivetrain sweep made ready: the base design validated once, what each variant re-reads,
/// and which variations feed the tooth-count search.
struct Plan<'a> {
    path: &'a str,
    dir: &'a std::path::Path,
    variations: Vec<Variation>,
    objective: Objective,
    keep: usize,
    shard: Option<Shard>,
    total: usize,
    notes: Vec<String>,
    base_design: Design,
    changed: Vec<String>,
    variant_base: toml::Table,
    /// The variations in the sections the tooth-count search reads (`gears::teeth::READS`).
    search_keys: Vec<usize>,
    /// What the audit of a variant may take from the base design (`audit::Rule`).
    rule: audit::Rule,
}

impl<'a> Plan<'a> {
    fn new(spec: SweepSpec<'a>) -> Result<Plan<'a>, crate::error::Error> {
        let SweepSpec { path, base, dir, mut variations, objective, keep, max_variants, progress: _, shard } = spec;
        let mut notes = Vec::new();
        let mut base = base.clone();
        if variations.iter().any(|v| v.key == "planetary.target_ratio")
            && base.get("planetary").and_then(|p| p.get("teeth")).is_some()
            && let Some(p) = base.get_mut("planetary").and_then(Value::as_table_mut)
        {
            p.remove("teeth");
            notes.push(
                "planetary.teeth removed: with the ratio varied, each variant searches its own tooth counts".into(),
            );
        }
        variations.retain(|v| !v.values.is_empty());
        let total = product_size(&variations);
        check_limit(total, max_variants)?;
        validate_values(path, &base, dir, &variations)?;
        // The base design, validated whole once; each variant re-reads only its varied sections.
        let base_design = design::from_table(path, &base, dir).map_err(crate::error::Error::from)?;
        let section = |v: &Variation| v.key.split(['.', '[']).next().unwrap_or("").to_string();
        let changed: Vec<String> =
            variations.iter().map(section).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
        // A variation feeds the search when a section it makes the variant re-read (its own and
        // those read against it, `design::partial::Reread`) is one the search reads; the sun
        // torque, from the load cases, is part of each search's key besides.
        let search_keys = (0..variations.len())
            .filter(|k| design::partial::Reread::of(&[section(&variations[*k])]).any(crate::gears::teeth::READS))
            .collect();
        let variant_base = variant_table(&base, &changed);
        let rule = audit::Rule::new(&base_design, design::partial::Reread::of(&changed));
        Ok(Plan {
            path,
            dir,
            variations,
            objective,
            keep,
            shard,
            total,
            notes,
            base_design,
            changed,
            variant_base,
            search_keys,
            rule,
        })
    }

    /// The variants this run covers.
    fn count(&self) -> usize {
        self.shard.map_or(self.total, |s| s.len(self.total))
    }

    /// The variant index of the `j`-th variant this run covers.
    fn variant_index(&self, j: usize) -> usize {
        self.shard.map_or(j, |s| s.variant(j))
    }

    /// Variant `i`'s values and its design, re-read from the base where it varies.
    fn design(&self, i: usize) -> (Vec<usize>, Vec<VaryValue>, Result<Design, DesignError>) {
        self.design_in(i, &mut Scratch::default())
    }

    /// [`Plan::design`] in a worker's `scratch`: the variant's table is the scratch's (the
    /// base's re-read part with the last variant's values, each of which this variant sets
    /// again), and its design the last variant's, whose sections not re-read are the base's.
    fn design_in(&self, i: usize, scratch: &mut Scratch) -> (Vec<usize>, Vec<VaryValue>, Result<Design, DesignError>) {
        let t = scratch.table.get_or_insert_with(|| self.variant_base.clone());
        let picks = picks(&self.variations, i);
        let mut set_err = None;
        let shown: Vec<VaryValue> = self.variations.iter().zip(&picks).map(|(v, p)| v.values.get(*p)).collect();
        for (v, val) in self.variations.iter().zip(&shown) {
            if let Err(e) = set_key(t, &v.key, val.to_toml()) {
                set_err = Some(e);
            }
        }
        let d = match set_err {
            Some(e) => Err(DesignError::Syntax { path: self.path.to_string(), message: e.to_string() }),
            None => {
                let into = scratch.design.take().unwrap_or_else(|| self.base_design.clone());
                design::partial::reread_into(self.path, t, self.dir, &self.base_design, &self.changed, into)
            }
        };
        (picks, shown, d)
    }

    /// Runs variant `i` quietly, reusing the tooth-count search of an earlier variant of this
    /// worker when the search's inputs (its sections' varied values and the sun torque) agree;
    /// audited by what it computed (`audit`).
    fn run_variant(&self, i: usize, memos: &mut Memos, known: &mut audit::Known, scratch: &mut Scratch) -> Outcome {
        let (picks, shown, d) = crate::with_quiet(|| self.design_in(i, scratch));
        let d = match d {
            Ok(d) => d,
            Err(e) => {
                let reason = format!("invalid design: {}", e.to_string().lines().next().unwrap_or_default());
                return Outcome::failed(i, shown, reason);
            }
        };
        let search: Vec<usize> = self.search_keys.iter().map(|k| picks[*k]).collect();
        let mut used = None;
        // The outcome is taken where the analysis was made (an analysis is several kB: it is
        // not moved out of the closure); `outcome` writes its reason with `format!`, the same
        // text quiet or not.
        // The last variant's kept cases, when the sweep re-reads none of the sections its R0 and
        // load cases are computed from (`load_cases_constant`; `LOAD_CASES_READ` is a part of
        // `CASES_READ`, so `cases_constant` implies it). Whether its couplings and device
        // torques were kept too is decided where they are kept (`Cases::of`, below).
        let cases = if self.rule.load_cases_constant { scratch.cases.take() } else { None };
        crate::with_quiet(|| {
            let mut a = crate::analyse_staged_from(d, cases, |d, couplings| {
                let key = (search, crate::sun_load(couplings).torque_nm.to_bits());
                used = Some(key.clone());
                crate::select_teeth_memo(d, couplings, memos.get(key, d))
            });
            let sets = used.and_then(|key| memos.verdicts(&key));
            let o = if audit::first_walk(&self.rule, known, &a, sets) {
                outcome(i, shown, &a)
            } else {
                match crate::audit_finite(self.path, &a) {
                    Ok(()) => outcome(i, shown, &a),
                    Err(e) => Outcome::failed(i, shown, format!("invalid results: {e}")),
                }
            };
            // The design is kept for the next variant: no stage changes a design whose load
            // cases come from the file (the simulation's add load cases to it).
            if a.design.load_cases_from == design::LoadCasesFrom::File {
                if self.rule.load_cases_constant {
                    scratch.cases = Some(crate::Cases::of(&mut a, self.rule.cases_constant));
                }
                scratch.design = Some(a.design);
            }
            // The device results go back to their store unchanged, to be moved, not cloned,
            // into the next variant that asks for their inputs (`clutch::give_back`).
            crate::clutch::give_back(a.device_results);
            o
        })
    }

    /// Runs this run's variants on every core, each worker keeping its best, front and first
    /// failures; a panicking variant is caught and named.
    fn run_parallel(&self, progress: bool, start: Instant) -> (Acc, usize) {
        let count = self.count();
        let next = AtomicUsize::new(0);
        let done = AtomicUsize::new(0);
        let finished = AtomicBool::new(false);
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(count.max(1));
        let block = variant_block(count, threads);
        std::thread::scope(|scope| {
            if progress {
                let (done, finished) = (&done, &finished);
                scope.spawn(move || draw_progress(done, finished, count, start));
            }
            let workers: Vec<_> = (0..threads)
                .map(|_| {
                    scope.spawn(|| {
                        crate::rating::reuse::within(|| {
                            let mut acc = Acc::default();
                            let mut memos = Memos::default();
                            let mut known = audit::Known::default();
                            let mut scratch = Scratch::default();
                            while let Some(variants) = next_block(&next, count, block) {
                                for j in variants {
                                    let i = self.variant_index(j);
                                    // A panic is a bug: it is caught so that the sweep can name the
                                    // variant and fail, instead of losing this worker's results.
                                    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                                        #[cfg(test)]
                                        if tests::PANIC_AT.load(Ordering::Relaxed) == i + 1 {
                                            panic!("injected by the test");
                                        }
                                        self.run_variant(i, &mut memos, &mut known, &mut scratch)
                                    }));
                                    match run {
                                        Ok(o) => acc.add(o, self.objective, self.keep),
                                        Err(payload) => {
                                            acc.panics.push((i, panic_text(payload.as_ref())));
                                            // The memo may hold a half-made search.
                                            memos = Memos::default();
                                            known = audit::Known::default();
                                            scratch = Scratch::default();
                                            crate::rating::reuse::clear();
                                            crate::duty::stage::clear_reuse();
                                            crate::clutch::clear_reuse();
                                            crate::gears::teeth::clear_reuse();
                                            crate::clear_reuse();
                                        }
                                    }
                                    done.fetch_add(1, Ordering::Relaxed);
                                }
                            }
                            acc
                        })
                    })
                })
                .collect();
            let mut all = Acc::default();
            let mut lost_workers = 0;
            for w in workers {
                match w.join() {
                    Ok(a) => {
                        all.panics.extend(a.panics);
                        all.absorb(a.top, a.front, a.failures, a.passed, self.objective, self.keep);
                    }
                    Err(_) => lost_workers += 1,
                }
            }
            finished.store(true, Ordering::Relaxed);
            (all, lost_workers)
        })
    }

    /// The error of a sweep in which a variant panicked.
    fn void(&self, mut panics: Vec<(usize, String)>, lost_workers: usize) -> crate::error::Error {
        panics.sort_by_key(|p| p.0);
        let first = panics.first().map_or_else(
            || format!("{lost_workers} worker thread(s) stopped"),
            |(i, msg)| format!("variant {} ({}) panicked: {msg}", i + 1, variant_values(&self.variations, *i)),
        );
        crate::error::Error::Sweep {
            path: self.path.to_string(),
            message: format!(
                "{first}; {} of {} variants panicked, the sweep is void (a bug: please report it with this design and --vary)",
                panics.len(),
                self.count()
            ),
        }
    }

    /// The failures' reasons in full: each failure that computed is analysed again, not
    /// quiet ([`reason_analysis`]), on every core (issue 14: the first 20 failures' full
    /// analyses ran one after another on one thread, a quarter of a 2 001-variant sweep's
    /// time). Each reason is its own variant's, so the order of the work changes nothing.
    /// A panic in one of these analyses is caught as a worker's is and returned with its
    /// variant (review-16 F3: uncaught, it surfaced as the scope's bare "a scoped thread
    /// panicked", without the variant or the message).
    fn full_reasons(&self, failures: &mut [Outcome]) -> Vec<(usize, String)> {
        let todo: Vec<&mut Outcome> = failures.iter_mut().filter(|f| !f.invalid).collect();
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(todo.len());
        let panics = std::sync::Mutex::new(Vec::new());
        let reason = |f: &mut Outcome| {
            let i = f.index;
            if let Err(payload) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.full_reason(f))) {
                panics
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .push((i, panic_text(payload.as_ref())));
            }
        };
        if threads <= 1 {
            todo.into_iter().for_each(reason);
        } else {
            let work = std::sync::Mutex::new(todo);
            std::thread::scope(|scope| {
                for _ in 0..threads {
                    scope.spawn(|| {
                        loop {
                            let next = work.lock().unwrap_or_else(std::sync::PoisonError::into_inner).pop();
                            let Some(f) = next else { break };
                            reason(f);
                        }
                    });
                }
            });
        }
        panics.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// A failure's reason from its variant's analysis, not quiet (unchanged when it does not
    /// read): [`reason_analysis`].
    fn full_reason(&self, f: &mut Outcome) {
        #[cfg(test)]
        if tests::PANIC_IN_REASON.load(Ordering::Relaxed) == f.index + 1 {
            panic!("injected by the test");
        }
        if let (_, _, Ok(d)) = self.design(f.index) {
            f.reason = outcome(f.index, Vec::new(), &reason_analysis(d)).reason;
        }
    }

    /// The sweep from what the workers kept, the failures' reasons already found in full
    /// ([`Plan::full_reasons`]).
    fn finish(self, acc: Acc, start: Instant) -> Sweep {
        let failures = acc.failures;
        let mut front = acc.front;
        front.sort_by(|a, b| a.mass().total_cmp(&b.mass()).then(a.index.cmp(&b.index)));
        Sweep {
            total: self.count(),
            variations: self.variations,
            objective: self.objective,
            passed: acc.passed,
            keep: self.keep,
            shard: self.shard,
            top: acc.top,
            pareto_front: front,
            failures,
            notes: self.notes,
            seconds: start.elapsed().as_secs_f64(),
            device_sweep: false,
        }
    }
}

/// The analysis of a failure for its reason: [`analyse`]'s, not quiet, with the tooth-count
/// search of a sweep (`crate::select_teeth_memo` on a search of its own): the best set only,
/// the one [`analyse`]'s search chooses, where that search rates every candidate and writes
/// each one's texts (issue 14: about 26 M instructions a failure, 19 % of a 2 001-variant ratio
/// sweep, where the reason reads only the checks). Its checks are [`analyse`]'s: they read the
/// chosen set and, when no set meets every condition, the full search's text, which the
/// best-only search then runs (`teeth::select_memo`, not quiet). Run outside a worker, so no
/// result of another variant is reused.
fn reason_analysis(d: Design) -> Analysis {
    crate::analyse_staged(d, |d, couplings| {
        crate::select_teeth_memo(d, couplings, &mut crate::gears::teeth::Memo::new(d))
    })
}

/// What a worker keeps of its last variant's inputs (issue 14: a variant cloned the base's
/// table and the whole base design): the variant table with the last values set, the last
/// variant's design, whose sections a variant does not re-read are the base design's, and its
/// load cases and couplings where no variant changes them.
#[derive(Default)]
struct Scratch {
    table: Option<toml::Table>,
    design: Option<Design>,
    /// The last variant's R0, load cases, couplings and device torques, kept when the sweep's
    /// rule says every variant has the base design's load cases
    /// (`audit::Rule::load_cases_constant`); the couplings are handed on only when it says so
    /// of them too (`cases_constant`).
    cases: Option<crate::Cases>,
}

/// A worker's reusable tooth-count searches, keyed by the values of the varied keys the search
/// reads and the sun torque's bits; the few most recent are kept, so memory stays flat. Each
/// keeps the audit's verdicts of the sets it gave (`audit::SetVerdicts`).
#[derive(Default)]
struct Memos {
    entries: std::collections::VecDeque<(MemoKey, crate::gears::teeth::Memo, audit::SetVerdicts)>,
}

/// A search memo's key: the varied keys' values the search reads, the sun torque's bits.
type MemoKey = (Vec<usize>, u64);

impl Memos {
    /// How many searches a worker keeps.
    const KEPT: usize = 4;

    fn get(&mut self, key: MemoKey, d: &Design) -> &mut crate::gears::teeth::Memo {
        match self.entries.iter().position(|(k, _, _)| *k == key) {
            Some(at) => &mut self.entries[at].1,
            None => {
                if self.entries.len() >= Self::KEPT {
                    self.entries.pop_front();
                }
                self.entries.push_back((key, crate::gears::teeth::Memo::new(d), audit::SetVerdicts::default()));
                let last = self.entries.len() - 1;
                &mut self.entries[last].1
            }
        }
    }

    /// The set verdicts of the memo of `key`.
    fn verdicts(&mut self, key: &MemoKey) -> Option<&mut audit::SetVerdicts> {
        self.entries.iter_mut().find(|(k, _, _)| k == key).map(|(_, _, v)| v)
    }
}

/// Runs the sweep (or one shard of it).
pub fn run(spec: SweepSpec) -> Result<Sweep, crate::error::Error> {
    if design::device::kind_of(spec.base).is_some() {
        return device::run(spec);
    }
    let progress = spec.progress;
    let plan = Plan::new(spec)?;
    let start = Instant::now();
    let (acc, lost_workers) = plan.run_parallel(progress, start);
    if lost_workers > 0 || !acc.panics.is_empty() {
        return Err(plan.void(acc.panics, lost_workers));
    }
    // The failures run again, not quiet, for their reasons in full.
    let mut acc = acc;
    let panics = plan.full_reasons(&mut acc.failures);
    if !panics.is_empty() {
        return Err(plan.void(panics, 0));
    }
    Ok(plan.finish(acc, start))
}

/// Merges the results of a sweep's shards (`whatif --shard K/N`, each its JSON) into the result
/// of the whole sweep: the same ranking, Pareto front and first failures as one run of it.
/// Every shard 0 to N − 1 must be there once, of the same sweep (variations, objective, `--top`).
pub fn merge(parts: Vec<(String, Sweep)>) -> Result<Sweep, UsageError> {
    let bad = |value: &str, message: String| UsageError::BadFlag {
        flag: "whatif-merge".into(),
        value: value.into(),
        message,
    };
    let Some((first_name, first)) = parts.first() else {
        return Err(bad("", "give the JSON results of every shard".into()));
    };
    let Some(n) = first.shard.map(|s| s.count) else {
        return Err(bad(first_name, "not a shard's result (run whatif --shard K/N --format json)".into()));
    };
    let mut seen = vec![None::<&str>; n];
    let same = |a: &Sweep, b: &Sweep| {
        serde_json::to_value(&a.variations).ok() == serde_json::to_value(&b.variations).ok()
            && a.objective == b.objective
            && a.keep == b.keep
            && a.device_sweep == b.device_sweep
            && a.notes == b.notes
    };
    for (name, s) in &parts {
        let Some(sh) = s.shard.filter(|sh| sh.count == n) else {
            return Err(bad(name, format!("not a shard of the {n}-shard sweep of {first_name}")));
        };
        if !same(first, s) {
            return Err(bad(
                name,
                format!("a shard of another sweep than {first_name} (variations, objective or --top differ)"),
            ));
        }
        if let Some(other) = seen[sh.index] {
            return Err(bad(name, format!("shard {}/{n} given twice (also {other})", sh.index)));
        }
        seen[sh.index] = Some(name);
    }
    let missing: Vec<String> = (0..n).filter(|k| seen[*k].is_none()).map(|k| format!("{k}/{n}")).collect();
    if !missing.is_empty() {
        return Err(bad(first_name, format!("shards missing: {}", missing.join(", "))));
    }
    let (objective, keep) = (first.objective, first.keep);
    let mut acc = Acc::default();
    let mut total = 0;
    let mut merged = first.clone();
    for (_, s) in parts {
        total += s.total;
        acc.absorb(s.top, s.pareto_front, s.failures, s.passed, objective, keep);
    }
    acc.front.sort_by(|a, b| a.mass().total_cmp(&b.mass()).then(a.index.cmp(&b.index)));
    merged.total = total;
    merged.passed = acc.passed;
    merged.shard = None;
    merged.top = acc.top;
    merged.pareto_front = acc.front;
    merged.failures = acc.failures;
    Ok(merged)
}

/// Variant `index`'s design file: the base table with the variant's values set, as TOML, with a
/// header naming the sweep and what the pipeline chose for it. Comments of the base file are
/// not kept (the TOML is written from its table).
pub fn emit_design(
    path: &str,
    base: &toml::Table,
    dir: &std::path::Path,
    variations: &[Variation],
    index: usize,
) -> Result<String, crate::error::Error> {
    let total = product_size(variations);
    if index >= total {
        return Err(UsageError::BadFlag {
            flag: "--emit-design".into(),
            value: index.to_string(),
            message: format!("the sweep has variants 0 to {} (the index of its JSON and CSV)", total.saturating_sub(1)),
        }
        .into());
    }
    validate_values(path, base, dir, variations)?;
    let mut t = base.clone();
    if variations.iter().any(|v| v.key == "planetary.target_ratio")
        && let Some(p) = t.get_mut("planetary").and_then(Value::as_table_mut)
    {
        p.remove("teeth");
    }
    for (v, p) in variations.iter().zip(picks(variations, index)) {
        set_key(&mut t, &v.key, v.values.get(p).to_toml()).map_err(|e| UsageError::BadFlag {
            flag: "--vary".into(),
            value: v.key.clone(),
            message: e.to_string(),
        })?;
    }
    let mut head = format!("# variant {index} of the sweep of {path}: {}\n", variant_values(variations, index));
    if design::device::kind_of(&t).is_none() && crate::whatif::kinds_of(&t).is_none() {
        let d = design::from_table(path, &t, dir)?;
        let a = analyse(d);
        if let Some(g) = a.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref()) {
            head.push_str(&format!(
                "# the pipeline chose z = {}/{}/{} (sun/planet/ring), {} planets, m_n = {} mm, β = {:.4}°; {}\n",
                g.teeth.sun,
                g.teeth.planet,
                g.teeth.ring,
                g.planets,
                g.normal_module_mm,
                g.helix_angle_deg,
                if a.pass() { "every check passes" } else { "a check fails (run check on this file)" }
            ));
        }
    } else {
        design::any_from_table(path, &t, dir)?;
    }
    head.push_str("# written by coupler-design whatif --emit-design; the base file's comments are not kept\n\n");
    let body =
        toml::to_string(&t).map_err(|e| crate::error::Error::Sweep { path: path.into(), message: e.to_string() })?;
    Ok(head + &body)
}

/// The kind of a `gear_pair` or `planetary_stage` design table (swept by [`kinds`]), else None.
pub(crate) fn kinds_of(table: &toml::Table) -> Option<&'static str> {
    match table.get("design").and_then(|d| d.get("kind")).and_then(Value::as_str) {
        Some("gear_pair") => Some("gear_pair"),
        Some("planetary_stage") => Some("planetary_stage"),
        _ => None,
    }
}

/// How many neighbouring variants a worker of [`Plan::run_parallel`] takes at a time: a worker's
/// stores (the kept tooth-count evaluations, prepared meshes, ...) serve the variants next to
/// its last, so variants handed out one by one left each worker every other ratio of a sweep,
/// with every new set prepared by both. At most 64, and at least 8 blocks for each of
/// `threads` workers (a short sweep still spreads over them; the last block is shorter).
fn variant_block(count: usize, threads: usize) -> usize {
    (count / (8 * threads.max(1))).clamp(1, 64)
}

/// The next block of `block` neighbouring variants of `0..count` a worker takes from the shared
/// counter `next` (the last block shorter), or None when every variant is handed out.
fn next_block(next: &AtomicUsize, count: usize, block: usize) -> Option<std::ops::Range<usize>> {
    let first = next.fetch_add(block, Ordering::Relaxed);
    (first < count).then(|| first..count.min(first + block))
}

fn draw_progress(done: &AtomicUsize, finished: &AtomicBool, total: usize, start: Instant) {
    use std::io::Write;
    let mut drawn = false;
    while !finished.load(Ordering::Relaxed) {
        std::thread::sleep(Duration::from_millis(100));
        if start.elapsed() < Duration::from_secs(1) {
            continue;
        }
        let d = done.load(Ordering::Relaxed).min(total);
        let width = 30;
        let filled = d * width / total.max(1);
        let _ = write!(
            std::io::stderr(),
            "\r[{}{}] {:>3}% {d}/{total}",
            "#".repeat(filled),
            " ".repeat(width - filled),
            d * 100 / total.max(1)
        );
        drawn = true;
    }
    if drawn {
        let _ = writeln!(std::io::stderr());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Variant number (1-based) that panics in a test run; 0 for none.
    pub(super) static PANIC_AT: AtomicUsize = AtomicUsize::new(0);

    /// Variant number (1-based) whose full analysis for its failure's reason panics; 0 for none.
    pub(super) static PANIC_IN_REASON: AtomicUsize = AtomicUsize::new(0);

    /// Held by the tests that run sweeps, so that none runs while another injects a panic.
    static SWEEPS: std::sync::Mutex<()> = std::sync::Mutex::new(());

    /// designs/ngw-study.toml as a sweep's base table.
    fn study_table() -> toml::Table {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("designs/ngw-study.toml")).unwrap();
        design::parse_toml("ngw-study.toml", &text).unwrap()
    }

    /// A small sweep of `base` (the study) over `vary`, keeping three, ranked by mass.
    fn study_sweep<'a>(base: &'a toml::Table, vary: &str) -> SweepSpec<'a> {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        SweepSpec {
            path: "ngw-study.toml",
            base,
            dir: root.join("designs").leak(),
            variations: vec![parse_variation(vary).unwrap()],
            objective: Objective::MinMass,
            keep: 3,
            max_variants: 100,
            progress: false,
            shard: None,
        }
    }

    #[test]
    fn the_workers_blocks_cover_every_variant_once_and_spread_a_short_sweep() {
        // The blocks as `run_parallel` hands them out (`next_block` on one shared counter, taken
        // by `threads` workers at once), against the variants 0 to count - 1 each once, none
        // past the end (review-21c F1: the test copied the loop); and every worker gets a block
        // when there are at least as many variants as workers.
        for threads in [1, 2, 3, 8] {
            for count in [0, 1, 2, 7, 15, 16, 17, 100, 2001, 100_000] {
                let block = variant_block(count, threads);
                assert!((1..=64).contains(&block), "{count} {threads}: {block}");
                let next = AtomicUsize::new(0);
                let taken: Vec<Vec<std::ops::Range<usize>>> = std::thread::scope(|scope| {
                    let workers: Vec<_> = (0..threads)
                        .map(|_| scope.spawn(|| std::iter::from_fn(|| next_block(&next, count, block)).collect()))
                        .collect();
                    workers.into_iter().map(|w| w.join().unwrap()).collect()
                });
                let mut seen = vec![0u8; count];
                for r in taken.iter().flatten() {
                    assert!(r.end <= count && r.len() <= block, "{count} {threads}: {r:?}");
                    for n in &mut seen[r.clone()] {
                        *n += 1;
                    }
                }
                assert!(seen.iter().all(|n| *n == 1), "{count} {threads}");
                let blocks = taken.iter().map(Vec::len).sum::<usize>();
                assert!(blocks >= threads.min(count), "{count} {threads}: {blocks} blocks of {block}");
            }
        }
    }
    #[test]
    fn item3_a_panicking_variant_fails_the_sweep() {
        let _one = SWEEPS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let base = study_table();
        let spec = |base| study_sweep(base, "rating.life_h=1000,2000,3000,4000,5000");
        PANIC_AT.store(3, Ordering::Relaxed);
        let r = run(spec(&base));
        PANIC_AT.store(0, Ordering::Relaxed);
        let e = r.expect_err("a panicking variant fails the sweep").to_string();
        assert_eq!(
            e,
            "ngw-study.toml: variant 3 (rating.life_h = 3000) panicked: injected by the test; 1 of 5 variants \
             panicked, the sweep is void (a bug: please report it with this design and --vary)"
        );
        // Without the injected panic the same sweep runs all five.
        assert_eq!(run(spec(&base)).unwrap().total, 5);
    }

    #[test]
    fn a_panic_in_a_failures_full_analysis_fails_the_sweep_naming_the_variant() {
        // The failures are analysed again after the workers, on every core (Plan::full_reasons):
        // a panic there is a bug like a worker's, and must void the sweep with the variant and
        // the message, not surface as the thread scope's bare "a scoped thread panicked"
        // (review-16 F3). At 100 °C the study's stage fails the flash safety (S_B < 2), so
        // variant 2 is a failure whose reason is found again.
        let _one = SWEEPS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let base = study_table();
        let spec = |base| study_sweep(base, "scuffing.oil_temperature_c=60,100");
        let clean = run(spec(&base)).unwrap();
        assert_eq!(clean.failures.iter().map(|f| f.index).collect::<Vec<_>>(), [1], "100 °C fails");
        PANIC_IN_REASON.store(2, Ordering::Relaxed);
        let r = run(spec(&base));
        PANIC_IN_REASON.store(0, Ordering::Relaxed);
        let e = r.expect_err("a panic in a failure's reason fails the sweep").to_string();
        assert!(
            e.starts_with("ngw-study.toml: variant 2 (scuffing.oil_temperature_c = 100")
                && e.contains("panicked: injected by the test; 1 of 2 variants panicked"),
            "{e}"
        );
    }

    #[test]
    fn the_streamed_json_is_the_json_through_a_value() {
        // write_json writes the structs' fields in declaration order; the JSON was written
        // through serde_json::Value, whose maps sort their keys. Both must give the same bytes,
        // for top, front and failures (chosen and figures both given and null) and a shard.
        let _one = SWEEPS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("designs/ngw-study.toml")).unwrap();
        let base = design::parse_toml("ngw-study.toml", &text).unwrap();
        let sweep = run(SweepSpec {
            path: "ngw-study.toml",
            base: &base,
            dir: root.join("designs").leak(),
            variations: vec![
                parse_variation("planetary.planets=3..4:1").unwrap(),
                parse_variation("rating.life_h=1000.5..2000.5:500").unwrap(),
            ],
            objective: Objective::MinMass,
            keep: 2,
            max_variants: 100,
            progress: false,
            shard: Some(Shard { index: 0, count: 1 }),
        })
        .unwrap();
        assert!(!sweep.top.is_empty() && !sweep.failures.is_empty(), "{sweep:?}");
        assert!(matches!(sweep.variations[0].values, Values::Ints { count: 2, .. }));
        assert!(matches!(sweep.variations[1].values, Values::Floats { count: 3, .. }));
        let mut streamed = Vec::new();
        write_json(&sweep, &mut streamed).unwrap();
        let through_value = serde_json::to_string_pretty(&serde_json::to_value(&sweep).unwrap()).unwrap() + "\n";
        assert_eq!(String::from_utf8(streamed).unwrap(), through_value);
        assert!(through_value.contains("\"values\": [\n        1000.5,\n        1500.5,\n        2000.5\n      ]"));
    }

    #[test]
    fn a_swept_scuffing_or_efficiency_key_is_read_in_each_variant() {
        // [scuffing] and [efficiency] were not among the sections a variant re-reads: every
        // variant took the base file's value, so a sweep of the oil's FZG load stage passed
        // every variant. Each variant's pass and reason equal those of the design read whole
        // with its value. The flank roughness R_a feeds the flash method (at 3.0 µm the study's
        // sun–planet S_B falls below 2; at 0.1 µm it passes), so a sweep that kept the base's
        // value fails here; the efficiency's friction coefficient alone changes nothing a sweep
        // reports (review-14).
        let _one = SWEEPS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = root.join("designs");
        let text = std::fs::read_to_string(dir.join("ngw-study.toml")).unwrap();
        let base = design::parse_toml("ngw-study.toml", &text).unwrap();
        for vary in ["scuffing.fzg_load_stage=12,13,14", "efficiency.flank_roughness_ra_um=0.1,3.0"] {
            let variation = parse_variation(vary).unwrap();
            let sweep = run(SweepSpec {
                path: "ngw-study.toml",
                base: &base,
                dir: &dir,
                variations: vec![variation.clone()],
                objective: Objective::MinMass,
                keep: 5,
                max_variants: 100,
                progress: false,
                shard: None,
            })
            .unwrap();
            let mut fresh_passed = 0;
            for (i, value) in variation.values.iter().enumerate() {
                let mut t = base.clone();
                set_key(&mut t, &variation.key, value.to_toml()).unwrap();
                let a = analyse(design::from_table("ngw-study.toml", &t, &dir).unwrap());
                let got = sweep.top.iter().chain(&sweep.failures).find(|o| o.index == i).unwrap();
                assert_eq!(got.pass, a.pass(), "{vary}: variant {i}");
                assert_eq!(got.reason, outcome(i, Vec::new(), &a).reason, "{vary}: variant {i}");
                fresh_passed += usize::from(a.pass());
            }
            assert_eq!(sweep.passed, fresh_passed, "{vary}");
        }
    }

    /// A plan of ngw-study.toml with `vary`.
    fn study_plan<'a>(base: &'a toml::Table, dir: &'a std::path::Path, vary: &[&str]) -> Plan<'a> {
        Plan::new(SweepSpec {
            path: "ngw-study.toml",
            base,
            dir,
            variations: vary.iter().map(|v| parse_variation(v).unwrap()).collect(),
            objective: Objective::MinMass,
            keep: 3,
            max_variants: 100,
            progress: false,
            shard: None,
        })
        .unwrap()
    }

    #[test]
    fn a_failure_s_reason_analysis_has_the_full_analysis_checks() {
        // The failures' reasons come from an analysis with the best-only search
        // (`reason_analysis`), not `analyse`'s full one: every check (name, verdict, detail)
        // must be the full analysis's, for failures of each kind the bundled sweeps show: the
        // resonance and the bending (ratio), no feasible set (4 planets at 6.3 to 6.35, where
        // the full search's text is the reason), scuffing (FZG stage 8), a device (service
        // factor 1.0), and passing variants beside them. With the reason analysis run quiet
        // (its texts empty) this fails, tried.
        let base = study_table();
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
        let mut failed = std::collections::BTreeSet::new();
        for vary in [
            &["planetary.target_ratio=5.06..5.1:0.01"][..],
            &["planetary.target_ratio=5.9..5.92:0.01"],
            &["planetary.planets=4", "planetary.target_ratio=6.25..6.35:0.05"],
            &["scuffing.fzg_load_stage=8", "planetary.target_ratio=5.5..5.6:0.1"],
            &["clutch_1.service_factor=1.0..1.001:0.001"],
        ] {
            let plan = study_plan(&base, &dir, vary);
            for i in 0..plan.count() {
                let (_, _, d) = plan.design(i);
                let d = d.unwrap();
                let full = analyse(d.clone());
                let fast = reason_analysis(d);
                assert_eq!(fast.checks, full.checks, "{vary:?} variant {i}");
                if let Some(c) = full.checks.iter().find(|c| !c.pass) {
                    failed.insert(c.name.split(':').next().unwrap_or_default().to_string());
                }
            }
        }
        let kinds: Vec<&str> = failed.iter().map(String::as_str).collect();
        assert_eq!(kinds, ["EM clutch 1", "bending", "gear set", "resonance", "scuffing, flash temperature"]);
    }

    #[test]
    fn a_worker_s_kept_load_cases_are_each_variant_s_own() {
        // A sweep that re-reads no section the load cases, couplings and device torques are
        // computed from hands each variant the last one's: each analysis on them is the fresh
        // analysis to the byte (not quiet: every text too).
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
        let text = std::fs::read_to_string(dir.join("ngw-study.toml")).unwrap();
        let base = design::parse_toml("ngw-study.toml", &text).unwrap();
        let json = |a: &Analysis| serde_json::to_string(a).unwrap();
        let fresh_stage = |d: &Design, c: &[crate::vehicle::coupling::CaseCoupling]| (crate::select_teeth(d, c), None);
        let plan = study_plan(&base, &dir, &["materials.ring=42CrMo,18CrNiMo7-6", "rating.life_h=1000..3000:2000"]);
        assert!(plan.rule.cases_constant);
        let mut last: Option<Analysis> = None;
        for i in [0, 3, 1] {
            let d = plan.design(i).2.unwrap();
            let fresh = json(&analyse(d.clone()));
            let cases = last.as_mut().map(|a| crate::Cases::of(a, true));
            let a = crate::analyse_staged_from(d, cases, fresh_stage);
            assert_eq!(json(&a), fresh, "variant {i}");
            last = Some(a);
        }
        // The worker's loop: the same outcomes with its kept cases as with none.
        let same_outcomes = |plan: &Plan, order: &[usize]| {
            let (mut memos, mut known, mut scratch) = (Memos::default(), audit::Known::default(), Scratch::default());
            crate::rating::reuse::within(|| {
                for &i in order {
                    let kept = plan.run_variant(i, &mut memos, &mut known, &mut scratch);
                    assert_eq!(scratch.cases.is_some(), plan.rule.load_cases_constant);
                    // The couplings and device torques kept only where they are handed on.
                    if let Some(c) = &scratch.cases {
                        assert_eq!(c.coupled.is_some(), plan.rule.cases_constant);
                    }
                    let alone = plan.run_variant(i, &mut Memos::default(), &mut known, &mut Scratch::default());
                    assert_eq!(serde_json::to_string(&kept).unwrap(), serde_json::to_string(&alone).unwrap());
                }
            });
        };
        same_outcomes(&plan, &[0, 1, 2, 3, 1]);
        // A sweep of a section they read keeps none: the last variant's would be wrong (its
        // outcome too: with the rule's check left out of `run_variant`, this fails).
        let plan = study_plan(&base, &dir, &["vehicle.mass_kg=2000,2600"]);
        assert!(!plan.rule.cases_constant);
        let (d0, d1) = (plan.design(0).2.unwrap(), plan.design(1).2.unwrap());
        let mut a0 = analyse(d0);
        let wrong = crate::analyse_staged_from(d1.clone(), Some(crate::Cases::of(&mut a0, true)), fresh_stage);
        assert_ne!(json(&wrong), json(&analyse(d1)));
        same_outcomes(&plan, &[0, 1, 0]);
        // A ratio sweep moves the couplings but not the load cases: R0 and the load cases are
        // handed on, the couplings computed again.
        let plan = study_plan(&base, &dir, &["planetary.target_ratio=5.2..5.6:0.2"]);
        assert!(plan.rule.load_cases_constant && !plan.rule.cases_constant);
        let (d0, d1) = (plan.design(0).2.unwrap(), plan.design(2).2.unwrap());
        let mut a0 = analyse(d0);
        let cases = crate::Cases::of(&mut a0, false);
        assert!(cases.coupled.is_none());
        let on_kept = crate::analyse_staged_from(d1.clone(), Some(cases), fresh_stage);
        assert_eq!(json(&on_kept), json(&analyse(d1)));
        same_outcomes(&plan, &[0, 1, 2, 1]);
    }

    #[test]
    fn a_worker_s_kept_table_and_design_give_each_variant_s_fresh_design() {
        // Each variant read into the last one's table and design equals the variant read from
        // a fresh clone of the base, field by field (Debug prints every number exactly); the
        // analysis leaves its design as read, so a kept design is still the variant's.
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = root.join("designs");
        let text = std::fs::read_to_string(dir.join("ngw-study.toml")).unwrap();
        let base = design::parse_toml("ngw-study.toml", &text).unwrap();
        let plan = Plan::new(SweepSpec {
            path: "ngw-study.toml",
            base: &base,
            dir: &dir,
            variations: [
                "vehicle.mass_kg=2000,2300",
                "materials.ring=42CrMo,18CrNiMo7-6",
                "rating.life_h=1000..3000:1000",
            ]
            .iter()
            .map(|v| parse_variation(v).unwrap())
            .collect(),
            objective: Objective::MinMass,
            keep: 3,
            max_variants: 100,
            progress: false,
            shard: None,
        })
        .unwrap();
        assert_eq!(plan.total, 12);
        let mut scratch = Scratch::default();
        for i in [0, 1, 2, 5, 4, 11, 3, 6, 7] {
            let (_, values, kept) = plan.design_in(i, &mut scratch);
            let mut t = base.clone();
            for (v, value) in plan.variations.iter().zip(&values) {
                set_key(&mut t, &v.key, value.to_toml()).unwrap();
            }
            let fresh = design::from_table("ngw-study.toml", &t, &dir).unwrap();
            let kept = kept.unwrap();
            assert_eq!(format!("{kept:?}"), format!("{fresh:?}"), "variant {i}");
            scratch.design = Some(kept);
        }
        let d = scratch.design.take().unwrap();
        let shown = format!("{d:?}");
        assert_eq!(format!("{:?}", crate::with_quiet(|| analyse(d)).design), shown);
    }

    #[test]
    fn ranges_and_lists() {
        let v = parse_variation("planetary.target_ratio=5.5..7.5:0.05").unwrap();
        // (7.5 − 5.5)/0.05 + 1 = 41 values, the last exactly 7.5.
        assert_eq!(v.values.len(), 41);
        assert_eq!(v.values.get(40), VaryValue::Float(7.5));
        assert_eq!(v.values.get(1), VaryValue::Float(5.55));
        let v = parse_variation("materials.sun=20CrMnTi,18CrNiMo7-6").unwrap();
        assert_eq!(
            v.values,
            Values::List(vec![VaryValue::Str("20CrMnTi".into()), VaryValue::Str("18CrNiMo7-6".into())])
        );
        assert!(parse_variation("x=1..2").is_err());
        assert!(parse_variation("x=2..1:0.1").is_err());
        assert!(parse_variation("nokey").is_err());
    }

    #[test]
    fn a_key_set_in_place_gives_the_table_of_the_walk() {
        // set_key assigns a key the table holds in place (existing_mut); the walk that
        // creates the path (set_key_walk) must give the same table, for a top-level section's
        // key, a string, and an array element's key, each at a new value. A path
        // that does not exist, or whose index is not plain digits, is left to the walk and its
        // errors (keys_are_set_in_nested_tables_and_arrays).
        let base = study_table();
        for (key, value) in [
            ("rating.life_h", Value::Float(1234.5)),
            ("materials.sun", Value::String("16MnCr5".into())),
            ("planetary.target_ratio", Value::Float(6.0)),
            ("load_cases[1].life_share_pct", Value::Float(12.0)),
            ("load_cases[3].name", Value::String("x".into())),
        ] {
            let mut in_place = base.clone();
            assert!(existing_mut(&mut in_place, key).is_some(), "{key}");
            set_key(&mut in_place, key, value.clone()).unwrap();
            let mut walked = base.clone();
            set_key_walk(&mut walked, key, value.clone()).unwrap();
            assert_eq!(in_place, walked, "{key}");
            assert_ne!(in_place, base, "{key}");
        }
        let mut t = base.clone();
        for key in ["load_cases[x].name", "load_cases[1x].name", "load_cases[99].name", "rating.life_h.x", "nope.x"] {
            assert!(existing_mut(&mut t, key).is_none(), "{key}");
        }
    }

    #[test]
    fn keys_are_set_in_nested_tables_and_arrays() {
        let mut t: toml::Table = "[a]\nb = 1\n[[c]]\nd = 2\n".parse().unwrap();
        set_key(&mut t, "a.b", Value::Integer(5)).unwrap();
        set_key(&mut t, "c[0].d", Value::Float(2.5)).unwrap();
        set_key(&mut t, "e.f", Value::Boolean(true)).unwrap();
        assert_eq!(t["a"]["b"].as_integer(), Some(5));
        assert_eq!(t["c"][0]["d"].as_float(), Some(2.5));
        assert_eq!(t["e"]["f"].as_bool(), Some(true));
        assert!(set_key(&mut t, "c[3].d", Value::Integer(1)).is_err());
    }
}
