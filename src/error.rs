//! Error types, one enum per stage, and the top-level [`Error`](enum@Error) that `main` maps to exit codes.
//!
//! Messages are lowercase, carry no trailing period, and say what to do: the file, the dotted
//! TOML key, the value and what is allowed.

use std::fmt;

use thiserror::Error;

/// One problem found in a design file: the dotted key, the value as written, what is allowed,
/// and what kind of problem it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted TOML key, such as `vehicle.mass_kg` or `load_cases[2].radius_m`.
    pub key: String,
    /// The value as written in the file, when there is one.
    pub value: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
    /// What kind of problem, set where it is found (a sweep tells a bad value of its own from a
    /// design the value makes inconsistent by it, never by the message's words).
    pub kind: ProblemKind,
}

/// What kind of problem a [`Problem`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProblemKind {
    /// The value itself is wrong: out of range, not finite, of the wrong type, not one of the
    /// allowed choices or known names.
    Value,
    /// A value of another type where a number is expected.
    NotANumber,
    /// A key no reader asks for.
    UnknownKey,
    /// A required key is absent.
    Missing,
    /// Anything else: a cross-check between keys, a derived quantity, a file that cannot be read.
    Other,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.value {
            Some(v) => write!(f, "{} = {}: {}", self.key, v, self.message),
            None => write!(f, "{}: {}", self.key, self.message),
        }
    }
}

/// Problems reading or validating a design file (exit code 2).
#[derive(Debug, Error)]
pub enum DesignError {
    /// The file could not be read.
    #[error("{path}: cannot read the design file")]
    Io {
        /// Path as given on the command line.
        path: String,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid TOML; `message` keeps the toml crate's block (line, column, caret).
    #[error("{path}: {message}")]
    Syntax {
        /// Path as given.
        path: String,
        /// The parser's message with its line, column and caret block.
        message: String,
    },
    /// The file parsed but some values are missing, unknown, of the wrong type or out of range.
    #[error("{}", show_problems(.path, .problems))]
    Invalid {
        /// Path as given.
        path: String,
        /// Every problem found, in file order.
        problems: Vec<Problem>,
    },
}

fn show_problems(path: &str, problems: &[Problem]) -> String {
    let mut out = String::new();
    for p in problems {
        out.push_str(&format!("{path}: {p}\n"));
    }
    let n = problems.len();
    out.push_str(&format!("{n} problem{} in {path}", if n == 1 { "" } else { "s" }));
    out
}

/// Why a stage cannot be built at the given teeth and module. The text is always whole (never
/// through the quiet switch): a quiet sweep reports it as the variant's reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StageError {
    /// The centre distance is below the spur gears' (a helix only lengthens it).
    #[error(
        "centre distance {a_mm} mm is below the spur value {spur_mm:.3} mm of {sun} + {planet} teeth at m_n = {m_n_mm} mm"
    )]
    BelowSpur {
        /// The centre distance asked for.
        a_mm: f64,
        /// The spur value.
        spur_mm: f64,
        /// Sun teeth.
        sun: u32,
        /// Planet teeth.
        planet: u32,
        /// Normal module.
        m_n_mm: f64,
    },
    /// The centre distance needs more helix than allowed.
    #[error(
        "centre distance {a_mm} mm needs a helix angle above planetary.max_helix_angle_deg = {max_helix_deg}° at m_n = {m_n_mm} mm"
    )]
    HelixBeyondLimit {
        /// The centre distance asked for.
        a_mm: f64,
        /// `planetary.max_helix_angle_deg`.
        max_helix_deg: f64,
        /// Normal module.
        m_n_mm: f64,
    },
    /// No profile shift sum gives the sun–planet mesh this centre distance.
    #[error("centre distance {a_mm} mm cannot be met by the sun–planet mesh at β = {helix_deg}°")]
    SunPlanetUnreachable {
        /// The centre distance asked for.
        a_mm: f64,
        /// The helix angle given.
        helix_deg: f64,
    },
    /// No ring shift gives the planet–ring mesh the sun–planet centre distance.
    #[error("the planet–ring mesh cannot reach the centre distance {a_mm:.3} mm")]
    PlanetRingUnreachable {
        /// The sun–planet working centre distance.
        a_mm: f64,
    },
    /// The ring has no more teeth than the planet: no internal mesh (its reference centre
    /// distance m_t (z_ring − z_planet)/2 is 0 or negative, and ISO 21771 Eq. (112) divides by
    /// z_planet + z_ring = 0 at equal counts: issue 9's teeth.ring = 37 with a 37-tooth planet).
    #[error(
        "planetary.teeth: the ring's {ring} teeth are not more than the planet's {planet}: an internal mesh needs z_ring > z_planet (a standard stage has z_ring = z_sun + 2 z_planet = {standard})"
    )]
    RingNotLargerThanPlanet {
        /// Ring teeth.
        ring: u32,
        /// Planet teeth.
        planet: u32,
        /// z_sun + 2 z_planet.
        standard: u32,
    },
}

/// Why a tooth-count candidate has no module (the tooth-count search: `gears::teeth` and
/// `gears::sizing`): shown as the candidate's reason.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SizingError {
    /// The stage cannot be built at the module tried.
    #[error(transparent)]
    Stage(#[from] StageError),
    /// The ring's diameter per unit module is not a positive number.
    #[error("the ring diameter per unit module is {per_module_mm}: no module meets the target")]
    NoModuleForRingTarget {
        /// The ring diameter at m_n = 1 mm.
        per_module_mm: f64,
    },
    /// The module a ring diameter target gives lies outside what `planetary.normal_module_mm` accepts.
    #[error("m_n = {m_n_mm:.4} mm from planetary.ring_diameter_target_mm = {target_mm} mm lies outside (0.05, 100] mm")]
    RingTargetModuleOutOfRange {
        /// The module.
        m_n_mm: f64,
        /// The target diameter.
        target_mm: f64,
    },
    /// The sun's virtual number of teeth lies outside the Y_Fa table.
    #[error(
        "the sun's virtual number of teeth z_v = {z_v:.2} lies below the Y_Fa table ({first} to {last}); give module_sizing.y_fa1"
    )]
    BelowToothFormTable {
        /// z_v of the sun.
        z_v: f64,
        /// The table's first z_v.
        first: f64,
        /// Its last.
        last: f64,
    },
    /// Eq. (8) gave no number.
    #[error("Eq. (8) could not be evaluated")]
    Eq8NotEvaluated,
    /// No module of the series builds a stage: the reasons at the smallest and the largest.
    #[error("no series module builds a stage: at the smallest, {first}; at the largest, {last}")]
    NoSeriesModuleBuilds {
        /// The smallest module's reason.
        first: String,
        /// The largest module's reason.
        last: String,
    },
    /// The one module tried does not build.
    #[error("no series module builds a stage: {only}")]
    OnlyModuleFails {
        /// Its reason.
        only: String,
    },
    /// Eq. (8) asks for more than the series has.
    #[error("Eq. (8) gives a module beyond the largest of the series (50 mm)")]
    BeyondSeries,
}

/// A tolerance name or a table cell of the fit tables (`standards::fits`) that is not there:
/// reported against the design key that named it, or as a note on the drawing.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    /// Not a DIN 3967 tolerance name.
    #[error(
        "not a DIN 3967 tooth thickness tolerance; give a deviation series ({series}) followed by a tolerance class ({classes}), e.g. \"cd25\""
    )]
    UnknownThicknessTolerance {
        /// The series the table names, comma-separated.
        series: String,
        /// The classes the table names, comma-separated.
        classes: String,
    },
    /// The bundled DIN 3967 table holds no cell for this diameter.
    #[error(
        "DIN 3967 {tolerance} at d = {d_mm:.3} mm: standards/din3967.toml holds no {missing} for this diameter (DIN 3967's tables end at 10 000 mm); give thickness_allowance_upper_mm and thickness_allowance_lower_mm"
    )]
    NoDin3967Cell {
        /// The tolerance, such as `cd25`.
        tolerance: String,
        /// The reference diameter, mm (magnitude).
        d_mm: f64,
        /// Which value is missing.
        missing: String,
    },
    /// Not an ISO 286 centre distance field.
    #[error("not an ISO 286 centre distance field; allowed: {allowed}")]
    UnknownCenterDistanceField {
        /// The fields allowed, comma-separated.
        allowed: String,
    },
    /// The centre distance lies beyond ISO 286-1 Table 1.
    #[error(
        "{mesh}: a_w = {a_w_mm:.3} mm is beyond ISO 286-1 Table 1 (3150 mm); give center_distance_allowance_upper_mm and _lower_mm"
    )]
    BeyondIso286 {
        /// The mesh.
        mesh: crate::ids::RatedMesh,
        /// The working centre distance, mm.
        a_w_mm: f64,
    },
}

/// A dotted key that a sweep cannot set in a design's table (`whatif::set_key`).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum KeyError {
    /// An index that is not a whole number.
    #[error("{part}: index must be a whole number")]
    BadIndex {
        /// The key's part, such as `load_cases[x]`.
        part: String,
    },
    /// A part on the way is a value, not a table.
    #[error("{name} is not a table")]
    NotATable {
        /// The part.
        name: String,
    },
    /// An indexed part is not an array of tables (or is missing).
    #[error("{name} is not an array of tables")]
    NotAnArray {
        /// The part.
        name: String,
    },
    /// The index is beyond the array.
    #[error("{name}[{index}]: the design has {len} elements")]
    IndexBeyond {
        /// The array.
        name: String,
        /// The index given.
        index: usize,
        /// Its length.
        len: usize,
    },
    /// The element is a value, not a table.
    #[error("{name}[{index}] is not a table")]
    ElementNotATable {
        /// The array.
        name: String,
        /// The index.
        index: usize,
    },
}

/// Problems with the command line that clap cannot see (exit code 2).
#[derive(Debug, Error)]
pub enum UsageError {
    /// A flag's value is outside what is allowed.
    #[error("{flag} {value}: {message}")]
    BadFlag {
        /// The flag as typed.
        flag: String,
        /// The value given.
        value: String,
        /// What is allowed.
        message: String,
    },
}

/// A computed quantity came out non-finite: the inputs behind it are bad input (exit code 2).
#[derive(Debug, Error)]
pub enum AnalysisError {
    /// A derived geometric quantity outside what the methods are defined for.
    #[error("{path}: {message}")]
    Geometry {
        /// The design file.
        path: String,
        /// The quantity, its value and the inputs behind it.
        message: String,
    },
    /// The finiteness audit found a NaN or an infinity in the results.
    #[error(
        "{path}: the analysis computed {field} = {value}, not a finite number; it follows from {inputs}: check those values"
    )]
    NonFinite {
        /// The design file.
        path: String,
        /// Dotted path of the result field, as in the JSON document.
        field: String,
        /// NaN, inf or -inf.
        value: String,
        /// The design sections (and keys) the field is computed from.
        inputs: String,
    },
}

/// Any error the library returns; every one of them means exit code 2.
#[derive(Debug, Error)]
pub enum Error {
    /// The design file.
    #[error(transparent)]
    Design(#[from] DesignError),
    /// The command line.
    #[error(transparent)]
    Usage(#[from] UsageError),
    /// A sweep that cannot stand: a variant panicked.
    #[error("{path}: {message}")]
    Sweep {
        /// The design file.
        path: String,
        /// Which variant, and why.
        message: String,
    },
    /// A non-finite result.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// A simulation run.
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// Writing an output file.
    #[error("{path}: cannot write")]
    Write {
        /// The output path.
        path: String,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
}

/// Errors of a simulation run (exit code 2).
#[derive(Debug, Error)]
pub enum SimError {
    /// The design has no time-domain set-up.
    #[error(
        "{path}: no [[manoeuvres]]; add the [simulation], [terrain] and [[manoeuvres]] sections (see docs/simulation.md)"
    )]
    NoSimulation {
        /// The design file.
        path: String,
    },
    /// `--manoeuvre NAME` names none of the file's manoeuvres.
    #[error("--manoeuvre {name}: unknown manoeuvre; the design has {known}")]
    UnknownManoeuvre {
        /// The name given.
        name: String,
        /// The names in the file.
        known: String,
    },
    /// The step is above the explicit scheme's stability limit.
    #[error(
        "{path}: simulation.step_s = {step_s}: above the stability limit {limit_s:.5} s of the explicit RK4 scheme ({why}); use a smaller step"
    )]
    Unstable {
        /// The design file.
        path: String,
        /// The step.
        step_s: f64,
        /// The limit.
        limit_s: f64,
        /// Which limit.
        why: String,
    },
    /// The integration left the physical range.
    #[error(
        "manoeuvre \"{manoeuvre}\" ({variant}): the integration diverged at t = {t_s:.3} s ({what}); reduce simulation.step_s (now {step_s} s)"
    )]
    Diverged {
        /// The manoeuvre.
        manoeuvre: String,
        /// With or without the device.
        variant: &'static str,
        /// When.
        t_s: f64,
        /// Which quantity.
        what: String,
        /// The step.
        step_s: f64,
    },
}
