//! Clutches and brakes: the pack-designer options that every device table accepts (the
//! drivetrain's `[clutch_1]`, `[clutch_2]`, `[brake_1]` and a stand-alone device's `[clutch]` or
//! `[brake]`), and the stand-alone designs themselves (`[design] kind = "clutch"` or
//! `"brake"`): a required torque, its speeds, inertias and engagements, sized and checked by the
//! same code as the drivetrain's devices (`crate::clutch`).

use serde::Serialize;

use super::read::read_device;
use super::reader::{Range, Section};
use super::{Device, DeviceSpec};

/// How the pressure is taken to spread over the friction face.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PressureModel {
    /// p r = const (a run-in face): the design basis of every textbook and catalogue.
    UniformWear,
    /// p = const (a new, perfectly flat face).
    UniformPressure,
}

/// Which friction-surface counts the designer may choose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceParity {
    /// Every count.
    Any,
    /// Even counts: both end plates on one member, so the axial force closes inside it.
    Even,
    /// Odd counts: the end plates on different members (the axial force crosses a bearing).
    Odd,
}

impl SurfaceParity {
    /// Whether `z` surfaces are allowed.
    pub fn allows(self, z: u32) -> bool {
        match self {
            SurfaceParity::Any => true,
            SurfaceParity::Even => z.is_multiple_of(2),
            SurfaceParity::Odd => z % 2 == 1,
        }
    }
}

/// The series friction diameters are rounded to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum DiameterSeries {
    /// Multiples of a step, mm.
    Step(f64),
    /// An ISO 3 preferred-number series: its name and mantissas in [1, 10).
    Preferred(String, Vec<f64>),
}

impl DiameterSeries {
    /// Every series value in [lo, hi], ascending (at most a few hundred for any sensible range).
    pub(crate) fn values_between(&self, lo: f64, hi: f64) -> Vec<f64> {
        let mut out = Vec::new();
        if !(lo.is_finite() && hi.is_finite() && hi >= lo && hi > 0.0) {
            return out;
        }
        match self {
            DiameterSeries::Step(s) => {
                let first = (lo.max(0.0) / s - 1e-9).ceil().max(1.0);
                let mut k = first;
                while k * s <= hi * (1.0 + 1e-12) && out.len() < 2000 {
                    out.push(k * s);
                    k += 1.0;
                }
            }
            DiameterSeries::Preferred(_, m) => {
                let mut e = lo.max(1e-3).log10().floor() as i32;
                while 10f64.powi(e) <= hi * (1.0 + 1e-12) && out.len() < 2000 {
                    for v in m {
                        // Mantissas carry two decimals; rounding keeps 125 mm from printing as 125.00000000000001.
                        let x = (v * 10f64.powi(e) * 1e6).round() / 1e6;
                        if x >= lo * (1.0 - 1e-12) && x <= hi * (1.0 + 1e-12) {
                            out.push(x);
                        }
                    }
                    e += 1;
                }
            }
        }
        out
    }

    /// As written in the design file.
    pub fn show(&self) -> String {
        match self {
            DiameterSeries::Step(s) => format!("multiples of {s} mm"),
            DiameterSeries::Preferred(n, _) => format!("ISO 3 series {n}"),
        }
    }
}

/// The mantissas of series `name` (R10, R20 or R40), from `standards/preferred_numbers.toml`.
pub(crate) fn preferred_series(name: &str) -> Option<Vec<f64>> {
    crate::standards::preferred_series(name).map(<[f64]>::to_vec)
}

/// The pack designer's options of one device.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PackOptions {
    /// A fixed friction outer diameter: the designer solves the inner one.
    pub outer_diameter_mm: Option<f64>,
    /// A fixed friction inner diameter: the designer solves the outer one.
    pub inner_diameter_mm: Option<f64>,
    /// A fixed number of friction surfaces (`friction_surfaces` without both diameters).
    pub surfaces: Option<u32>,
    /// Fewest surfaces searched.
    pub min_surfaces: u32,
    /// Which counts are searched.
    pub parity: SurfaceParity,
    /// Series the designed diameters are rounded to (outer up, inner down).
    pub series: Option<DiameterSeries>,
    /// Area added to the net friction area for grooves and oil slots, % (gross = net (1 + a/100)).
    pub groove_allowance_pct: f64,
    /// Smallest d_i/d_o a solved diameter may take.
    pub min_inner_outer_ratio: f64,
    /// Largest d_i/d_o a solved diameter may take.
    pub max_inner_outer_ratio: f64,
    /// Pressure distribution of the capacity.
    pub pressure_model: PressureModel,
    /// Largest device envelope diameter (a check).
    pub max_envelope_diameter_mm: Option<f64>,
    /// Largest device envelope length (a check).
    pub max_envelope_length_mm: Option<f64>,
}

impl PackOptions {
    /// Whether any option moves the designer off the drivetrain's original free sizing (ratio
    /// fixed, outer diameter solved, no rounding).
    pub(crate) fn fixes_geometry(&self) -> bool {
        self.outer_diameter_mm.is_some() || self.inner_diameter_mm.is_some() || self.series.is_some()
    }
}

/// Reads the pack keys of a device table: the given pack (both diameters and the surface count),
/// else the designer's options. The inner diameter must be below the outer one.
pub(super) fn read_pack_options(s: &Section) -> (Option<(f64, f64, u32)>, PackOptions) {
    let d_o = s.f64_opt("friction_outer_diameter_mm", Range::ge_le(5.0, 2000.0));
    let d_i = s.f64_opt("friction_inner_diameter_mm", Range::ge_le(2.0, 2000.0));
    let z = s.u32_opt("friction_surfaces", 1, 40);
    if let (Some(o), Some(i)) = (d_o, d_i)
        && i >= o
    {
        s.reader().problem(
            s.key("friction_inner_diameter_mm"),
            s.raw("friction_inner_diameter_mm"),
            format!("must be less than {} = {o} mm", s.key("friction_outer_diameter_mm")),
        );
    }
    let min_surfaces = s.u32_or("min_surfaces", 1, 1, 40);
    let parity = match s.choice("surface_parity", &["any", "even", "odd"], Some("any")) {
        Some("even") => SurfaceParity::Even,
        Some("odd") => SurfaceParity::Odd,
        _ => SurfaceParity::Any,
    };
    let series = match s.raw("diameter_series") {
        None => {
            s.has("diameter_series");
            None
        }
        Some(toml::Value::String(name)) => {
            s.has("diameter_series");
            match preferred_series(name) {
                Some(m) => Some(DiameterSeries::Preferred(name.clone(), m)),
                None => {
                    s.reader().problem_of(
                        crate::error::ProblemKind::Value,
                        s.key("diameter_series"),
                        s.raw("diameter_series"),
                        "allowed \"R10\", \"R20\", \"R40\" (ISO 3) or a step in mm such as 5.0",
                    );
                    None
                }
            }
        }
        Some(_) => s.f64_opt("diameter_series", Range::ge_le(0.1, 1000.0)).map(DiameterSeries::Step),
    };
    let min_ratio = s.f64_or("min_inner_outer_ratio", 0.45, Range::ge_le(0.2, 0.95));
    let max_ratio = s.f64_or("max_inner_outer_ratio", 0.8, Range::ge_le(0.2, 0.95));
    if max_ratio < min_ratio {
        s.reader().problem(
            s.key("max_inner_outer_ratio"),
            s.raw("max_inner_outer_ratio"),
            format!("must be >= {} = {min_ratio}", s.key("min_inner_outer_ratio")),
        );
    }
    let pressure_model = match s.choice("pressure_model", &["uniform_wear", "uniform_pressure"], Some("uniform_wear")) {
        Some("uniform_pressure") => PressureModel::UniformPressure,
        _ => PressureModel::UniformWear,
    };
    let options = PackOptions {
        outer_diameter_mm: d_o,
        inner_diameter_mm: d_i,
        surfaces: z,
        min_surfaces,
        parity,
        series,
        groove_allowance_pct: s.f64_or("groove_allowance_pct", 0.0, Range::ge_le(0.0, 100.0)),
        min_inner_outer_ratio: min_ratio,
        max_inner_outer_ratio: max_ratio,
        pressure_model,
        max_envelope_diameter_mm: s.f64_opt("max_envelope_diameter_mm", Range::ge_le(1.0, 10000.0)),
        max_envelope_length_mm: s.f64_opt("max_envelope_length_mm", Range::ge_le(1.0, 10000.0)),
    };
    let fixed = match (d_o, d_i, z) {
        (Some(o), Some(i), Some(z)) if i < o => Some((o, i, z)),
        _ => None,
    };
    (fixed, options)
}

/// Clutch or brake.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DeviceKind {
    /// Joins two shafts (`kind = "clutch"`).
    Clutch,
    /// Holds or stops a shaft against the housing (`kind = "brake"`).
    Brake,
}

impl DeviceKind {
    /// The design-file name and section.
    pub fn as_str(self) -> &'static str {
        match self {
            DeviceKind::Clutch => "clutch",
            DeviceKind::Brake => "brake",
        }
    }
}

/// What a stand-alone clutch or brake must carry (`[duty]`).
#[derive(Debug, Clone, Serialize)]
pub struct DutySpec {
    /// Torque while slipping, before the service factor.
    pub dynamic_torque_nm: f64,
    /// Holding torque, before the service factor.
    pub static_torque_nm: f64,
    /// Highest speed of the device (of the driving side of a clutch, of the braked shaft).
    pub speed_rpm: f64,
    /// Where the torque comes from (given, or a power at the speed).
    pub torque_basis: String,
    /// Service life.
    pub life_h: f64,
    /// Engagements over the life: given, or engagements per hour × life.
    pub engagements_over_life: f64,
}

/// Return-spring and release data of a stand-alone device.
#[derive(Debug, Clone, Serialize)]
pub struct ReleaseSpec {
    /// Running clearance per friction surface when released.
    pub clearance_per_surface_mm: f64,
    /// Spring rate of the return springs together; None takes half the engaged spring force
    /// over the stroke (the released force is half the engaged one).
    pub spring_stiffness_n_mm: Option<f64>,
    /// Residual magnetic pull after switch-off, as a share of the magnet force.
    pub residual_magnetism_fraction: f64,
    /// Dynamic viscosity of the oil in a wet pack, for the drag torque.
    pub oil_viscosity_pa_s: f64,
}

/// A clutch or brake as a design of its own.
#[derive(Debug, Clone, Serialize)]
pub struct DeviceDesign {
    /// `design.name`.
    pub name: String,
    /// `design.description`.
    pub description: String,
    /// Clutch or brake.
    pub kind: DeviceKind,
    /// `[duty]`.
    pub duty: DutySpec,
    /// `[clutch]` or `[brake]`: the same keys as a drivetrain device.
    pub device: DeviceSpec,
    /// Return spring and release.
    pub release: ReleaseSpec,
    /// Keys that took their defaults.
    pub defaulted: Vec<String>,
}

fn read_release(s: &Section, wet: bool) -> ReleaseSpec {
    ReleaseSpec {
        clearance_per_surface_mm: s.f64_or(
            "release_clearance_mm",
            if wet { 0.15 } else { 0.3 },
            Range::ge_le(0.01, 5.0),
        ),
        spring_stiffness_n_mm: s.f64_opt("spring_stiffness_n_mm", Range::ge_le(0.001, 1.0e7)),
        residual_magnetism_fraction: s.f64_or("residual_magnetism_fraction", 0.05, Range::ge_lt(0.0, 1.0)),
        oil_viscosity_pa_s: s.f64_or("oil_viscosity_pa_s", 0.02, Range::ge_le(1e-4, 10.0)),
    }
}

fn read_duty(s: &Section, engagements_per_hour: Option<f64>) -> Option<DutySpec> {
    let t_dyn = s.f64_opt("dynamic_torque_nm", Range::ge_le(0.01, 1.0e7));
    let power = s.f64_opt("power_kw", Range::ge_le(0.001, 1.0e5));
    let speed = s.f64_req("speed_rpm", Range::ge_le(0.1, 1.0e5));
    let (t, basis) = match (t_dyn, power, speed) {
        (Some(_), Some(_), _) => {
            s.reader().problem(
                s.key("power_kw"),
                s.raw("power_kw"),
                format!("give {} or {}, not both", s.key("dynamic_torque_nm"), s.key("power_kw")),
            );
            (None, String::new())
        }
        (Some(t), None, _) => (Some(t), "given".to_string()),
        (None, Some(p), Some(n)) => {
            (Some(crate::units::torque_from_power_nm(p, n)), format!("{p} kW at {n} 1/min: T = P/ω"))
        }
        (None, None, _) => {
            if !s.has("dynamic_torque_nm") && !s.has("power_kw") {
                s.reader().problem_of(
                    crate::error::ProblemKind::Missing,
                    s.key("dynamic_torque_nm"),
                    None,
                    format!("missing; give the required torque (N·m, > 0) or {} with speed_rpm", s.key("power_kw")),
                );
            }
            (None, String::new())
        }
        _ => (None, String::new()),
    };
    let t_st = s.f64_opt("static_torque_nm", Range::ge_le(0.01, 1.0e7));
    let life_h = s.f64_or("life_h", 10000.0, Range::ge_le(0.0, 1.0e6));
    let given = s.f64_opt("engagements", Range::ge_le(0.0, 1.0e12));
    s.finish();
    let t = t?;
    Some(DutySpec {
        dynamic_torque_nm: t,
        static_torque_nm: t_st.unwrap_or(t),
        speed_rpm: speed?,
        torque_basis: basis,
        life_h,
        engagements_over_life: given.unwrap_or(engagements_per_hour.unwrap_or(0.0) * life_h),
    })
}

/// Reads a stand-alone clutch or brake (`[design] kind = "clutch"` or `"brake"`) from the root.
pub(super) fn read(root: &Section, name: String, description: String, kind: DeviceKind) -> Option<DeviceDesign> {
    let s = root.table(match kind {
        DeviceKind::Clutch => "clutch",
        DeviceKind::Brake => "brake",
    });
    // The release keys are read on the device table before `read_device` finishes it.
    let wet_guess = match s.raw("kind").and_then(|v| v.as_str()) {
        Some(k) => super::PackKind::parse(k) != Some(super::PackKind::DrySingleFace),
        None => kind == DeviceKind::Clutch,
    };
    let release = read_release(&s, wet_guess);
    let device = read_device(&s, if kind == DeviceKind::Brake { Device::Brake } else { Device::Clutch });
    // A stand-alone device has no drivetrain to estimate its engagement from.
    if let Some(d) = &device {
        for (key, missing) in
            [("slip_speed_rpm", d.slip_speed_rpm.is_none()), ("driven_inertia_kgm2", d.driven_inertia_kgm2.is_none())]
        {
            if missing {
                s.reader().problem_of(
                    crate::error::ProblemKind::Missing,
                    s.key(key),
                    None,
                    "missing; a stand-alone device needs it (the drivetrain estimates it from the coupling stage)",
                );
            }
        }
    }
    let duty = read_duty(&root.table("duty"), device.as_ref().map(|d| d.engagements_per_hour));
    let device = device?;
    if device.slip_speed_rpm.is_none() || device.driven_inertia_kgm2.is_none() {
        return None;
    }
    Some(DeviceDesign { name, description, kind, duty: duty?, device, release, defaulted: Vec::new() })
}

/// The kind of a stand-alone device file, when it is one.
pub fn kind_of(table: &toml::Table) -> Option<DeviceKind> {
    match super::kind_of(table) {
        super::Kind::Clutch => Some(DeviceKind::Clutch),
        super::Kind::Brake => Some(DeviceKind::Brake),
        _ => None,
    }
}

/// The error of a command that needs a drivetrain given a clutch or brake design.
pub(super) fn not_a_drivetrain(path: &str, table: &toml::Table) -> Option<super::DesignError> {
    let kind = kind_of(table)?;
    Some(super::DesignError::Invalid {
        path: path.to_string(),
        problems: vec![crate::error::Problem {
            key: "design.kind".into(),
            value: Some(format!("\"{}\"", kind.as_str())),
            kind: crate::error::ProblemKind::Other,
            message: "a clutch or brake design runs with `coupler-design check`, `report` and `whatif`; this command needs a drivetrain design".into(),
        }],
    })
}

/// Validates a stand-alone clutch or brake table; `path` names it in messages, relative file
/// names (a catalogue) resolve against `base`.
pub fn from_table(path: &str, table: &toml::Table, base: &std::path::Path) -> Result<DeviceDesign, super::DesignError> {
    let reader = super::reader::Reader::with_base(base);
    let root = reader.section("", Some(table));
    let meta = root.table("design");
    let name = meta.string_or("name", "unnamed device");
    let description = meta.string_or("description", "");
    let kind = match meta.choice("kind", super::KINDS, None) {
        Some("brake") => DeviceKind::Brake,
        _ => DeviceKind::Clutch,
    };
    meta.finish();
    let d = read(&root, name, description, kind);
    root.finish();
    let (problems, defaulted) = reader.into_parts();
    match d {
        Some(mut d) if problems.is_empty() => {
            d.defaulted = defaulted;
            Ok(d)
        }
        _ => Err(super::DesignError::Invalid { path: path.to_string(), problems }),
    }
}

/// [`from_table`] boxed, for `load_any`.
pub(super) fn load(
    path: &str,
    table: &toml::Table,
    base: &std::path::Path,
) -> Result<Box<DeviceDesign>, super::DesignError> {
    from_table(path, table, base).map(Box::new)
}
