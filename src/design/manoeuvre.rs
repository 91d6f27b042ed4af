//! The design file's time-domain sections: `[simulation]` (step, inertias, patch segments),
//! `[terrain]` (the Janosi–Hanamoto parameters with their source), `[control]` (the section-4
//! controllers' gains) and `[[manoeuvres]]` (the paper's section 5).
//!
//! References: the paper, sections 4 and 5, Table 9 (sprocket and road-wheel inertias);
//! Wong, *Theory of Ground Vehicles*, ch. 7 (shear-displacement law over the track patch).

use serde::Serialize;

use super::reader::{Range, Section};
use super::{Motor, Vehicle};

/// Which way a manoeuvre turns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TurnDirection {
    /// Counter-clockwise seen from above (positive yaw); the right track is outer.
    Left,
    /// Clockwise; the left track is outer.
    Right,
}

impl TurnDirection {
    /// +1 for left, −1 for right (the sign of the yaw rate).
    pub fn sign(self) -> f64 {
        match self {
            TurnDirection::Left => 1.0,
            TurnDirection::Right => -1.0,
        }
    }
}

/// One manoeuvre of section 5.
#[derive(Debug, Clone, Serialize)]
pub struct Manoeuvre {
    /// Unique name (`--manoeuvre NAME`).
    pub name: String,
    /// R_des of Eq. (10) as written (in treads or metres); None drives straight.
    pub radius: Option<Radius>,
    /// Left or right.
    pub direction: TurnDirection,
    /// Length of the run.
    pub duration_s: f64,
    /// A of Eq. (9) once the pedal is down (0–1).
    pub pedal: f64,
    /// Desired speed at full pedal: the vehicle speed v_des of Eq. (10), or for R = 0 the track
    /// speed v_LR of Eq. (10).
    pub speed_kmh: f64,
    /// Time the pedal takes from 0 to `pedal` (0: at once).
    pub pedal_ramp_s: f64,
    /// Time the steering wheel takes from centre to its final angle (Fig. 5).
    pub steer_ramp_s: f64,
}

/// A turn radius as the file gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Radius {
    /// `radius_in_treads`: R / B.
    InTreads(f64),
    /// `radius_m`.
    Metres(f64),
}

impl Manoeuvre {
    /// R_des in metres for the vehicle's tread; None drives straight.
    pub fn radius_m(&self, tread_m: f64) -> Option<f64> {
        self.radius.map(|r| match r {
            Radius::InTreads(x) => x * tread_m,
            Radius::Metres(x) => x,
        })
    }
}

/// Asphalt (or another firm surface) as the shear-displacement law sees it.
#[derive(Debug, Clone, Serialize)]
pub struct Terrain {
    /// Name shown in reports.
    pub name: String,
    /// μ: τ_max = μ p (no cohesion on a firm surface).
    pub friction_coefficient: f64,
    /// K of τ = τ_max (1 − e^(−j/K)).
    pub shear_deformation_modulus_m: f64,
    /// Where the two values come from.
    pub source: String,
}

/// Gains of the section-4 controllers (the fuzzy rule base is `standards/fuzzy_pid.toml`).
#[derive(Debug, Clone, Serialize)]
pub struct ControlSpec {
    /// Base K_p of the speed loop (Fig. 7): motor torque per sprocket speed error.
    pub speed_kp_nm_s_rad: f64,
    /// Base K_i.
    pub speed_ki_nm_rad: f64,
    /// Base K_d.
    pub speed_kd_nm_s2_rad: f64,
    /// Error at which the fuzzy input saturates (the "big" error).
    pub speed_error_scale_rad_s: f64,
    /// Error rate at which the fuzzy input saturates.
    pub speed_error_rate_scale_rad_s2: f64,
    /// Largest fuzzy change of each gain as a share of its base value.
    pub fuzzy_gain_range: f64,
    /// s_des of the slip-ratio controller (section 4.2.3: 0.15 on asphalt).
    pub slip_desired: f64,
    /// K_p of the slip-ratio controller: torque removed per unit slip above s_des.
    pub slip_kp_nm: f64,
    /// K_d of the slip-ratio controller.
    pub slip_kd_nm_s: f64,
    /// Whether the driver closes the loop on the yaw rate (raises the set-points on the yaw
    /// error, as a driver does by turning the wheel further).
    pub yaw_feedback: bool,
    /// K_p of the yaw loop (share of the set-points per rad/s of yaw error).
    pub yaw_kp_s_rad: f64,
    /// K_i of the yaw loop.
    pub yaw_ki_rad: f64,
    /// Largest raise of the set-points by the yaw loop, as a share of Eq. (10)'s values.
    pub yaw_max_raise: f64,
    /// Whether the yaw loop's integral holds while a sprocket speed loop is saturated
    /// (conditional integration in the cascade; docs/simulation.md, "The yaw loops").
    pub yaw_conditional_integration: bool,
    /// The yaw loop's integral grows only while the yaw error is within this share of the
    /// desired yaw rate (None: always; conditional integration on a small error, Åström &
    /// Hägglund 2006, sec. 3.5; docs/simulation.md, "The yaw loops").
    pub yaw_integration_band: Option<f64>,
    /// A coupled side returns to no coupling when its demand falls below this share of the
    /// propulsion motor's envelope (hysteresis against chattering).
    pub mode_exit_fraction: f64,
}

/// Default of `simulation.sizing_tolerance`: the fixed point of `simulate::cases::fixed_point` holds when no
/// capacity and no added pack inertia changes by more than this share from one pass to the
/// next (1 %: finer than the 25 N·m classes of the load spectra; a pack 1 % off its duty moves
/// its pressure and p·v by 1 %).
pub const SIZING_TOLERANCE: f64 = 0.01;

/// Default of `simulation.sizing_max_passes`: at most this many passes (simulate, resize) are
/// run before the sizing is declared not converged.
pub const SIZING_MAX_PASSES: u32 = 8;

/// The whole time-domain set-up.
#[derive(Debug, Clone, Serialize)]
pub struct SimulationSpec {
    /// Fixed RK4 step.
    pub step_s: f64,
    /// Segments each contact patch is cut into.
    pub segments_per_track: u32,
    /// ε: below this sliding speed the shear stress's direction is regularised,
    /// τ ∝ v / sqrt(v² + ε²).
    pub sliding_regularisation_m_s: f64,
    /// Propulsion motor rotor (with the sun gear).
    pub propulsion_rotor_inertia_kgm2: f64,
    /// Steering motor rotor (with gears 1 and 3).
    pub steering_rotor_inertia_kgm2: f64,
    /// Ring gear with gear 2.
    pub ring_inertia_kgm2: f64,
    /// Sprocket (Table 9).
    pub sprocket_inertia_kgm2: f64,
    /// One road wheel (Table 9).
    pub road_wheel_inertia_kgm2: f64,
    /// Road wheels per side (Table 9: 10 in all).
    pub road_wheels_per_side: u32,
    /// Road wheel radius (turns the road wheels at v_track / r_w).
    pub road_wheel_radius_m: f64,
    /// `load_cases_from = "simulation"`: the device sizing against the simulation has converged
    /// when no capacity and no pack inertia changes by more than this share in a pass.
    pub sizing_tolerance: f64,
    /// The most passes (simulate, resize) before the sizing is declared not converged.
    pub sizing_max_passes: u32,
    /// The terrain.
    pub terrain: Terrain,
    /// Controller gains.
    pub control: ControlSpec,
    /// The manoeuvres, in file order.
    pub manoeuvres: Vec<Manoeuvre>,
}

impl SimulationSpec {
    /// Rotating inertia carried by one sprocket shaft: sprocket and road wheels reduced to it.
    pub(crate) fn carrier_inertia_kgm2(&self, v: &Vehicle) -> f64 {
        let ratio = v.sprocket_radius_m / self.road_wheel_radius_m;
        self.sprocket_inertia_kgm2 + f64::from(self.road_wheels_per_side) * self.road_wheel_inertia_kgm2 * ratio * ratio
    }
}

/// The step limits of the explicit scheme: the patch transport (CFL 1 at the fastest belt the
/// motor allows) and the track–ground stiffness against the lightest sprocket shaft.
pub(crate) fn stability_limit_s(
    v: &Vehicle,
    prop: &Motor,
    k_ratio: f64,
    spec_inertia: (f64, f64),
    terrain: &Terrain,
    segments: u32,
    eps_m_s: f64,
) -> (f64, String) {
    let (j_carrier, j_rotor) = spec_inertia;
    let belt_max_m_s = crate::units::rpm_to_rad_s(prop.max_speed_rpm) / k_ratio * v.sprocket_radius_m;
    let dx = v.ground_contact_length_m / f64::from(segments);
    let cfl = dx / belt_max_m_s;
    // Linearised track force per unit shear displacement, μ W_side / K, on the sprocket shaft
    // with its motor (ring held): ω_n = sqrt(k r_z² / J); RK4 stays stable to ω_n dt = 2.78.
    let stiffness =
        terrain.friction_coefficient * 0.5 * v.mass_kg * v.gravity_m_s2 / terrain.shear_deformation_modulus_m;
    let j = j_carrier + k_ratio * k_ratio * j_rotor;
    let omega_n = (stiffness * v.sprocket_radius_m * v.sprocket_radius_m / j).sqrt();
    let stiff = 2.78 / omega_n;
    // The regularised friction is viscous below ε: μ W / ε against the belt's inertia.
    let viscous = 2.78 * eps_m_s * j
        / (terrain.friction_coefficient * 0.5 * v.mass_kg * v.gravity_m_s2 * v.sprocket_radius_m * v.sprocket_radius_m);
    let limits = [
        (cfl, format!("patch transport: L/segments = {dx:.4} m at the fastest belt {belt_max_m_s:.1} m/s")),
        (stiff, format!("track–ground stiffness: ω_n = {omega_n:.0} rad/s on the sprocket shaft")),
        (viscous, format!("friction below the regularisation speed {eps_m_s} m/s on the sprocket shaft")),
    ];
    limits.into_iter().min_by(|a, b| a.0.total_cmp(&b.0)).unwrap_or((cfl, String::new()))
}

fn read_manoeuvre(s: &Section) -> Option<Manoeuvre> {
    let name = s.string_opt("name");
    if name.is_none() && !s.has("name") {
        s.reader().problem_of(
            crate::error::ProblemKind::Missing,
            s.key("name"),
            None,
            "missing; every manoeuvre needs a name",
        );
    }
    let in_treads = s.f64_opt("radius_in_treads", Range::ge_le(0.0, 1000.0));
    let in_m = s.f64_opt("radius_m", Range::ge_le(0.0, 10000.0));
    if s.has("radius_in_treads") && s.has("radius_m") {
        s.reader().problem(s.key("radius_m"), s.raw("radius_m"), "give radius_in_treads or radius_m, not both");
    }
    let radius = match (in_treads, in_m) {
        (Some(r), _) => Some(Radius::InTreads(r)),
        (None, Some(r)) => Some(Radius::Metres(r)),
        _ => None,
    };
    let direction = match s.choice("direction", &["left", "right"], Some("left")) {
        Some("right") => TurnDirection::Right,
        _ => TurnDirection::Left,
    };
    let duration_s = s.f64_req("duration_s", Range::ge_le(0.01, 600.0));
    let pedal = s.f64_or("pedal", 1.0, Range::ge_le(0.0, 1.0));
    let speed_kmh = s.f64_req("speed_kmh", Range::ge_le(0.1, 200.0));
    let pedal_ramp_s = s.f64_or("pedal_ramp_s", 0.0, Range::ge_le(0.0, 600.0));
    let steer_ramp_s = s.f64_or("steer_ramp_s", 0.5, Range::ge_le(0.0, 600.0));
    if matches!(radius, Some(Radius::InTreads(0.0) | Radius::Metres(0.0))) && pedal_ramp_s > 0.0 {
        let key = if s.has("radius_m") { "radius_m" } else { "radius_in_treads" };
        s.reader().problem(
            s.key(key),
            s.raw(key),
            "a turn that accelerates the vehicle (pedal_ramp_s > 0) needs a radius above 0: a pivot turn (R = 0) has no vehicle speed to ramp",
        );
    }
    s.finish();
    Some(Manoeuvre {
        name: name?,
        radius,
        direction,
        duration_s: duration_s?,
        pedal,
        speed_kmh: speed_kmh?,
        pedal_ramp_s,
        steer_ramp_s,
    })
}

/// `[terrain]`: its friction coefficient and shear deformation modulus, with their source.
fn read_terrain(ter: &Section) -> Terrain {
    let terrain = Terrain {
        name: ter.string_or("name", "asphalt"),
        friction_coefficient: ter.f64_req("friction_coefficient", Range::ge_le(0.05, 2.0)).unwrap_or(f64::NAN),
        shear_deformation_modulus_m: ter
            .f64_req("shear_deformation_modulus_m", Range::ge_le(1e-5, 1.0))
            .unwrap_or(f64::NAN),
        source: ter.string_or("source", ""),
    };
    if ter.raw("source").is_none() {
        ter.reader().problem_of(
            crate::error::ProblemKind::Missing,
            ter.key("source"),
            None,
            "missing; say where friction_coefficient and shear_deformation_modulus_m come from",
        );
    }
    terrain
}

/// `[control]`: the gains of the speed, slip-ratio and yaw loops and the mode hysteresis.
fn read_control(con: &Section) -> ControlSpec {
    ControlSpec {
        speed_kp_nm_s_rad: con.f64_or("speed_kp_nm_s_rad", 30.0, Range::ge_le(0.0, 1e5)),
        speed_ki_nm_rad: con.f64_or("speed_ki_nm_rad", 120.0, Range::ge_le(0.0, 1e6)),
        speed_kd_nm_s2_rad: con.f64_or("speed_kd_nm_s2_rad", 0.1, Range::ge_le(0.0, 1e4)),
        speed_error_scale_rad_s: con.f64_or("speed_error_scale_rad_s", 2.0, Range::ge_le(1e-3, 1e4)),
        speed_error_rate_scale_rad_s2: con.f64_or("speed_error_rate_scale_rad_s2", 20.0, Range::ge_le(1e-3, 1e6)),
        fuzzy_gain_range: con.f64_or("fuzzy_gain_range", 0.5, Range::ge_le(0.0, 0.95)),
        slip_desired: con.f64_or("slip_desired", 0.15, Range::ge_lt(0.0, 1.0)),
        slip_kp_nm: con.f64_or("slip_kp_nm", 100.0, Range::ge_le(0.0, 1e5)),
        slip_kd_nm_s: con.f64_or("slip_kd_nm_s", 0.5, Range::ge_le(0.0, 1e4)),
        yaw_feedback: con.bool_or("yaw_feedback", true),
        yaw_kp_s_rad: con.f64_or("yaw_kp_s_rad", 0.5, Range::ge_le(0.0, 100.0)),
        yaw_ki_rad: con.f64_or("yaw_ki_rad", 2.0, Range::ge_le(0.0, 1000.0)),
        yaw_max_raise: con.f64_or("yaw_max_raise", 1.0, Range::ge_le(0.0, 10.0)),
        yaw_conditional_integration: con.bool_or("yaw_conditional_integration", true),
        yaw_integration_band: con.f64_opt("yaw_integration_band", Range::ge_le(0.01, 10.0)),
        mode_exit_fraction: con.f64_or("mode_exit_fraction", 0.9, Range::ge_le(0.05, 1.0)),
    }
}

/// Every manoeuvre's name must be unique.
fn check_unique_names(root: &Section, items: &[Section], manoeuvres: &[Option<Manoeuvre>]) {
    let mut seen: Vec<&str> = Vec::new();
    for (i, m) in manoeuvres.iter().enumerate() {
        if let Some(m) = m {
            if seen.contains(&m.name.as_str()) {
                root.reader().problem(
                    format!("manoeuvres[{i}].name"),
                    items[i].raw("name"),
                    "duplicate manoeuvre name; names must be unique",
                );
            }
            seen.push(&m.name);
        }
    }
}

/// Reads `[simulation]`, `[terrain]`, `[control]` and `[[manoeuvres]]`; None when the file has
/// none of them (a design without a time-domain part).
pub fn read(root: &Section) -> Option<Option<SimulationSpec>> {
    let has_any = ["simulation", "terrain", "control", "manoeuvres"].iter().any(|k| root.raw(k).is_some());
    // Mark the keys known even when absent.
    let sim = root.table("simulation");
    let ter = root.table("terrain");
    let con = root.table("control");
    let items = root.tables("manoeuvres");
    if !has_any {
        return Some(None);
    }
    let step_s = sim.f64_or("step_s", 0.002, Range::ge_le(1e-4, 0.1));
    let segments = sim.u32_or("segments_per_track", 10, 2, 400);
    let eps = sim.f64_or("sliding_regularisation_m_s", 0.1, Range::ge_le(1e-4, 1.0));
    let spec_j = (
        sim.f64_or("propulsion_rotor_inertia_kgm2", 0.015, Range::ge_le(1e-6, 100.0)),
        sim.f64_or(
            "steering_rotor_inertia_kgm2",
            crate::units::ASSUMED_STEERING_ROTOR_INERTIA_KGM2,
            Range::ge_le(1e-6, 100.0),
        ),
        sim.f64_or("ring_inertia_kgm2", 0.06, Range::ge_le(1e-6, 100.0)),
        sim.f64_or("sprocket_inertia_kgm2", 0.279379, Range::ge_le(1e-6, 1000.0)),
        sim.f64_or("road_wheel_inertia_kgm2", 0.685898, Range::ge_le(0.0, 1000.0)),
        sim.u32_or("road_wheels_per_side", 5, 0, 40),
        sim.f64_or("road_wheel_radius_m", 0.2, Range::gt_le(0.01, 5.0)),
    );
    let sizing_tolerance = sim.f64_or("sizing_tolerance", SIZING_TOLERANCE, Range::ge_le(1e-6, 0.5));
    let sizing_max_passes = sim.u32_or("sizing_max_passes", SIZING_MAX_PASSES, 1, 50);
    let terrain = read_terrain(&ter);
    let control = read_control(&con);
    let manoeuvres: Vec<Option<Manoeuvre>> = items.iter().map(read_manoeuvre).collect();
    check_unique_names(root, &items, &manoeuvres);
    sim.finish();
    ter.finish();
    con.finish();
    if items.is_empty() {
        root.reader().problem_of(
            crate::error::ProblemKind::Missing,
            "manoeuvres",
            None,
            "missing; a time-domain set-up needs at least one [[manoeuvres]]",
        );
    }
    let spec = SimulationSpec {
        step_s,
        segments_per_track: segments,
        sliding_regularisation_m_s: eps,
        propulsion_rotor_inertia_kgm2: spec_j.0,
        steering_rotor_inertia_kgm2: spec_j.1,
        ring_inertia_kgm2: spec_j.2,
        sprocket_inertia_kgm2: spec_j.3,
        road_wheel_inertia_kgm2: spec_j.4,
        road_wheels_per_side: spec_j.5,
        road_wheel_radius_m: spec_j.6,
        sizing_tolerance,
        sizing_max_passes,
        terrain,
        control,
        manoeuvres: manoeuvres.into_iter().collect::<Option<Vec<_>>>()?,
    };
    if !spec.terrain.friction_coefficient.is_finite() || !spec.terrain.shear_deformation_modulus_m.is_finite() {
        return None;
    }
    Some(Some(spec))
}
