//! The time-domain stage: the paper's sections 4 (control strategy) and 5 (manoeuvres), run on
//! the plant of [`plant`] with fixed-step RK4.
//!
//! Why fixed-step RK4 and no crate: the controllers are sampled (zero-order hold at the step),
//! the friction elements switch between stick and slip at step boundaries, and the energy
//! accumulators must be integrated by the same scheme as the state; an adaptive crate would
//! step across those discontinuities or need event handling, while ten lines of RK4 on a
//! state of ~130 numbers meet the speed target. The step is `simulation.step_s`, checked
//! against the scheme's stability limit when the design is read.
//!
//! References: the paper, Eq. (9) (pedal coefficient), Eq. (10) (ideal vehicle model),
//! Figs. 6–10 (speed-based distribution, fuzzy PID, coupling judgement, slip-ratio
//! controller), Eqs. (11)–(13); Wong, *Theory of Ground Vehicles*, ch. 7.

pub mod cases;
pub mod control;
pub mod plant;
mod step;

use serde::Serialize;

use crate::design::manoeuvre::{Manoeuvre, SimulationSpec};
use crate::design::{Design, LoadCaseSpec, Regime};
use crate::units::{KMH_PER_M_S, M_S_PER_KMH};
use crate::vehicle::coupling::Mode;
use crate::vehicle::motor::Envelope;
use crate::vehicle::steering;
use plant::Params;

/// Errors of a simulation run live with the others (`error.rs`).
pub use crate::error::SimError;

/// The device capacities the simulation takes from the device stage: (static, dynamic) N·m, and
/// the discs of each pack, whose inertia the simulation adds to the shafts they turn with.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Capacities {
    /// EM clutch 1 (steering shaft side).
    pub clutch_1_nm: (f64, f64),
    /// EM clutch 2 (steering shaft side).
    pub clutch_2_nm: (f64, f64),
    /// Brake 1 (ring).
    pub brake_1_nm: (f64, f64),
    /// The discs of EM clutch 1, EM clutch 2 and brake 1 (None where no pack was designed: no
    /// inertia is added for it).
    pub packs: [Option<DiscPack>; 3],
}

/// The discs of a designed pack, for their inertia.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct DiscPack {
    /// Friction face outer diameter (every disc taken at the face's size).
    pub outer_diameter_mm: f64,
    /// Friction face inner diameter.
    pub inner_diameter_mm: f64,
    /// Discs on the outer member (drum, housing side).
    pub outer_discs: u32,
    /// Discs on the inner member (hub).
    pub inner_discs: u32,
}

impl DiscPack {
    /// Inertia of one member's discs: steel annuli of the face's diameters and the device's plate
    /// thickness, J = ρ π t (r_o⁴ − r_i⁴) / 2 each (a thin annulus; the clutch stage takes the
    /// discs' mass the same way for its temperature rise).
    pub(crate) fn member_inertia_kgm2(&self, discs: u32, plate_thickness_mm: f64) -> f64 {
        let r_o = 0.5 * self.outer_diameter_mm / crate::units::MM_PER_M;
        let r_i = 0.5 * self.inner_diameter_mm / crate::units::MM_PER_M;
        let t = plate_thickness_mm / crate::units::MM_PER_M;
        f64::from(discs) * crate::clutch::STEEL_DENSITY_KG_M3 * std::f64::consts::PI * t * (r_o.powi(4) - r_i.powi(4))
            / 2.0
    }
}

impl Capacities {
    /// The capacities of the packs the device stage designed (their required ratings where no
    /// pack could be designed).
    pub fn from_devices(r: &crate::clutch::DeviceResults) -> Self {
        let cap = |d: &crate::clutch::DeviceResult| match &d.design {
            Some(p) => (p.static_capacity_nm, p.dynamic_capacity_nm),
            None => (d.required_static_nm, d.required_dynamic_nm),
        };
        let discs = |d: &crate::clutch::DeviceResult| {
            d.design.as_ref().map(|p| DiscPack {
                outer_diameter_mm: p.outer_diameter_mm,
                inner_diameter_mm: p.inner_diameter_mm,
                outer_discs: p.outer_discs,
                inner_discs: p.inner_discs,
            })
        };
        Capacities {
            clutch_1_nm: cap(&r.clutch_1),
            clutch_2_nm: cap(&r.clutch_2),
            brake_1_nm: cap(&r.brake_1),
            packs: [discs(&r.clutch_1), discs(&r.clutch_2), discs(&r.brake_1)],
        }
    }

    /// The packs' disc inertia each side's shafts carry: [sun, ring, steering shaft], kg·m², at
    /// the shaft's own speed. Assumed layout (the paper draws none): each clutch's hub (inner
    /// discs) on the steering shaft, its drum (outer discs) on the gear it joins — gear 1,
    /// turning at i_1 ω_ring, and gear 3, turning at i_2 ω_sun (Fig. 3: both ride the shaft
    /// without a spline) — so a drum counts i_1² on the ring and i_2² on the sun; brake 1's
    /// rotor (its one disc) on the ring. The steering shaft carries both sides' hubs.
    pub(crate) fn added_inertia_kgm2(&self, d: &Design) -> [f64; 3] {
        let j = |e: usize, outer: bool, t: f64| {
            self.packs[e].map_or(0.0, |p| p.member_inertia_kgm2(if outer { p.outer_discs } else { p.inner_discs }, t))
        };
        let (t1, t2, tb) = (d.clutch_1.plate_thickness_mm, d.clutch_2.plate_thickness_mm, d.brake_1.plate_thickness_mm);
        let (i1, i2) = (d.coupling.gear_pair_1_ratio, d.coupling.gear_pair_2_ratio);
        [
            i2 * i2 * j(1, true, t2),
            i1 * i1 * j(0, true, t1) + j(2, false, tb),
            2.0 * (j(0, false, t1) + j(1, false, t2)),
        ]
    }

    /// The largest relative change of a capacity or an added inertia from `self` to `next`,
    /// with what changed (`clutch_2 dynamic capacity`, …).
    pub fn largest_change(&self, next: &Capacities, d: &Design) -> (f64, String) {
        let rel = |a: f64, b: f64| if a.abs().max(b.abs()) > 0.0 { (b - a).abs() / a.abs().max(b.abs()) } else { 0.0 };
        let mut worst = (0.0, String::new());
        let mut see = |what: String, a: f64, b: f64| {
            let r = rel(a, b);
            if r > worst.0 || worst.1.is_empty() {
                worst = (r, what);
            }
        };
        let names = ["clutch_1", "clutch_2", "brake_1"];
        let (a, b) = (
            [self.clutch_1_nm, self.clutch_2_nm, self.brake_1_nm],
            [next.clutch_1_nm, next.clutch_2_nm, next.brake_1_nm],
        );
        for e in 0..3 {
            see(format!("{} static capacity", names[e]), a[e].0, b[e].0);
            see(format!("{} dynamic capacity", names[e]), a[e].1, b[e].1);
        }
        let (ja, jb) = (self.added_inertia_kgm2(d), next.added_inertia_kgm2(d));
        for (k, shaft) in ["sun", "ring", "steering shaft"].iter().enumerate() {
            // Relative to the shaft's whole inertia: a pack's share of it is what moves the run.
            let base = match k {
                0 => d.simulation.as_ref().map_or(0.0, |s| s.propulsion_rotor_inertia_kgm2),
                1 => d.simulation.as_ref().map_or(0.0, |s| s.ring_inertia_kgm2),
                _ => d.simulation.as_ref().map_or(0.0, |s| s.steering_rotor_inertia_kgm2),
            };
            see(format!("pack inertia on the {shaft}"), base + ja[k], base + jb[k]);
        }
        worst
    }
}

/// One sample of a run's time series.
#[derive(Debug, Clone, Serialize)]
pub struct Sample {
    /// Time.
    pub t_s: f64,
    /// Position.
    pub x_m: f64,
    /// Position.
    pub y_m: f64,
    /// Heading.
    pub heading_rad: f64,
    /// Speed of the centre.
    pub speed_kmh: f64,
    /// Yaw rate.
    pub yaw_rate_rad_s: f64,
    /// Desired yaw rate (Eq. (10) with the wheel signal).
    pub yaw_rate_desired_rad_s: f64,
    /// Left, right.
    pub sides: [SideSample; 2],
    /// Steering motor torque.
    pub steering_motor_torque_nm: f64,
    /// Steering motor speed.
    pub steering_motor_speed_rpm: f64,
}

/// One side of a sample.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SideSample {
    /// Sprocket speed.
    pub sprocket_speed_rpm: f64,
    /// Torque the sprocket delivers to the track.
    pub sprocket_torque_nm: f64,
    /// Its power.
    pub sprocket_power_kw: f64,
    /// Propulsion motor torque.
    pub motor_torque_nm: f64,
    /// Propulsion motor (sun) speed.
    pub motor_speed_rpm: f64,
    /// Its power.
    pub motor_power_kw: f64,
    /// Sun torque (motor plus clutch 2).
    pub sun_torque_nm: f64,
    /// Slip ratio of Eq. (13) (+ spinning, − skidding).
    pub slip_ratio: f64,
    /// Coupling mode.
    pub mode: Mode,
    /// Torque in EM clutch 1, EM clutch 2, brake 1.
    pub element_torque_nm: [f64; 3],
    /// Whether each slips (closed but sliding).
    pub element_slipping: [bool; 3],
    /// Whether each is closed.
    pub element_engaged: [bool; 3],
}

/// Peaks and totals of one side.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct SidePeaks {
    /// Largest |sprocket torque|.
    pub sprocket_torque_nm: f64,
    /// Largest |sprocket power|.
    pub sprocket_power_kw: f64,
    /// Largest |motor torque|.
    pub motor_torque_nm: f64,
    /// Largest |motor power|.
    pub motor_power_kw: f64,
    /// Largest |sun torque|.
    pub sun_torque_nm: f64,
    /// Largest slip ratio (spinning).
    pub slip_ratio: f64,
    /// Time in no coupling, torque coupling, power coupling.
    pub mode_time_s: [f64; 3],
}

/// Width of the sun-torque levels of [`Summary::sun_torque_time_at_level`].
pub const SPECTRUM_BIN_NM: f64 = 25.0;

/// Time spent at each sun-torque level of one side: a load spectrum by time at level (bins of
/// [`SPECTRUM_BIN_NM`], by |T_sun|, upper bin edge first at 25 N·m); with the sun speed it gives
/// the load cycles per level.
#[derive(Debug, Clone, Default, Serialize)]
pub struct TimeAtLevel {
    /// Upper edge of each level.
    pub level_nm: Vec<f64>,
    /// Time at that level.
    pub time_s: Vec<f64>,
    /// Sun revolutions at that level (load cycles of a sun tooth per planet mesh, divided by
    /// the number of planets).
    pub sun_revolutions: Vec<f64>,
}

impl TimeAtLevel {
    fn add(&mut self, torque_nm: f64, sun_rad_s: f64, dt: f64) {
        let bin = (torque_nm.abs() / SPECTRUM_BIN_NM).floor() as usize;
        while self.level_nm.len() <= bin {
            self.level_nm.push((self.level_nm.len() + 1) as f64 * SPECTRUM_BIN_NM);
            self.time_s.push(0.0);
            self.sun_revolutions.push(0.0);
        }
        self.time_s[bin] += dt;
        self.sun_revolutions[bin] += sun_rad_s.abs() * dt / std::f64::consts::TAU;
    }
}

/// One side at a [`PeakPoint`], signed along the vehicle's forward direction.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct PeakSide {
    /// Sun torque (propulsion motor plus EM clutch 2).
    pub sun_torque_nm: f64,
    /// Sun speed with the ring held, (1 + k) ω_carrier: the speed the coupling judgement takes.
    pub held_sun_speed_rpm: f64,
    /// Belt speed r_z ω_carrier.
    pub belt_speed_m_s: f64,
    /// Torque the sprocket delivers to the track.
    pub sprocket_torque_nm: f64,
    /// The sense the speed loop drives the track in (the sign of its set-point), which the
    /// coupling judgement took: a track starting to reverse still creeps forward.
    pub sense: f64,
}

/// An instant of a run kept as a load case.
#[derive(Debug, Clone, Serialize)]
pub struct PeakPoint {
    /// What peaks there: `sun torque` or `sprocket power`.
    pub what: &'static str,
    /// When.
    pub t_s: f64,
    /// Yaw rate (magnitude).
    pub yaw_rate_rad_s: f64,
    /// Speed of the centre.
    pub speed_kmh: f64,
    /// Left, right.
    pub sides: [PeakSide; 2],
}

/// The summary of one run.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Desired yaw rate at full wheel and pedal (Eq. (10)).
    pub yaw_rate_desired_rad_s: f64,
    /// Mean yaw rate over the last 0.5 s.
    pub final_yaw_rate_rad_s: f64,
    /// Largest |yaw rate|.
    pub peak_yaw_rate_rad_s: f64,
    /// Yaw-rate overshoot: (peak |ω| − ω_des) / ω_des, % of Eq. (10)'s final yaw rate (negative:
    /// it never reaches it).
    pub yaw_overshoot_pct: f64,
    /// Settling time: from the start until |ω| stays within ± [`SETTLING_BAND`] of Eq. (10)'s
    /// final yaw rate to the end of the run (None: outside the band at the end).
    pub yaw_settling_time_s: Option<f64>,
    /// First time the yaw rate reaches 90 % of the desired one (None: never).
    pub time_to_90pct_yaw_s: Option<f64>,
    /// ∫ max(0, |ω_des| − |ω|) dt over the run, ω_des with the wheel signal: how far the yaw
    /// rate lags the driver's wish.
    pub yaw_shortfall_rad: f64,
    /// Speed at the end.
    pub final_speed_kmh: f64,
    /// Left, right.
    pub sides: [SidePeaks; 2],
    /// Largest |steering motor torque|.
    pub steering_motor_torque_nm: f64,
    /// Largest |steering motor power|.
    pub steering_motor_power_kw: f64,
    /// Largest torque in EM clutch 1, EM clutch 2, brake 1 (either side).
    pub element_torque_nm: [f64; 3],
    /// Slip energy of EM clutch 1, EM clutch 2, brake 1 (both sides), lock-ups included.
    pub element_slip_energy_j: [f64; 3],
    /// Sun-torque spectra of the left and right sides (time at level).
    pub sun_torque_time_at_level: [TimeAtLevel; 2],
    /// Closings of EM clutch 1, EM clutch 2, brake 1 (both sides; the brake's initial hold is
    /// not one).
    pub element_engagements: [u32; 3],
    /// The largest slip energy of one closing of EM clutch 1, EM clutch 2, brake 1: from the
    /// closing until it locks or opens, the lock-up's dissipation included.
    pub element_engagement_energy_j: [f64; 3],
    /// The instants of the largest sun torque and the largest sprocket power (either side),
    /// which `load_cases_from = "simulation"` makes load cases.
    pub peak_points: Vec<PeakPoint>,
    /// Work of the propulsion motors and the steering motor.
    pub motor_work_j: f64,
    /// Energy balance: kinetic energy at the end, shear work on the ground, rolling resistance,
    /// transmission loss, friction-element slip.
    pub energy_j: [f64; 5],
    /// |work − (kinetic + losses)| / total work.
    pub energy_residual: f64,
}

/// One manoeuvre run with or without the device.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    /// The manoeuvre.
    pub manoeuvre: String,
    /// Whether the coupling device is fitted.
    pub with_device: bool,
    /// The terrain it ran on, with the source of its two values.
    pub terrain: crate::design::manoeuvre::Terrain,
    /// Peaks and totals.
    pub summary: Summary,
    /// Time series at the requested sampling.
    pub samples: Vec<Sample>,
}

/// Belt speed at which the slip-ratio controller has half its authority: it fades in linearly
/// over ± [`SLIP_CONTROL_FADE_M_S`] about this speed (idle below 0.1 m/s, whole from 0.3 m/s).
pub const SLIP_CONTROL_MIN_BELT_M_S: f64 = 0.2;

/// Half-width of the slip-ratio controller's fade-in.
pub const SLIP_CONTROL_FADE_M_S: f64 = 0.1;

/// The slip-ratio controller's authority at belt speed r ω: 0 below
/// [`SLIP_CONTROL_MIN_BELT_M_S`] − [`SLIP_CONTROL_FADE_M_S`], 1 above the sum, linear between.
/// Eq. (13) is ill-conditioned while the belt barely moves, and a hard switch at one speed made
/// the motor command chatter when a track settled near it (the inner track of a 0.5 B turn
/// runs at 0.19 m/s).
pub(crate) fn slip_control_weight(belt_m_s: f64) -> f64 {
    ((belt_m_s.abs() - (SLIP_CONTROL_MIN_BELT_M_S - SLIP_CONTROL_FADE_M_S)) / (2.0 * SLIP_CONTROL_FADE_M_S))
        .clamp(0.0, 1.0)
}

/// A side's clutch closes on the shared steering shaft only when the shaft stands (below this
/// speed, and no other clutch closed) or turns within this speed of the side's own. A lock-up at Δω dissipates ½ J_eff Δω² (the inelastic projection of
/// `plant::project`); with the steering shaft and one sun path, J_eff ≈ 0.05 kg·m² in
/// `designs/ngw.toml`, 5 rad/s gives about 0.6 J, under 1 % of the 78 J engagement the clutch
/// stage sizes EM clutch 2 for, while a pivot turn's two suns (mirror speeds) stay well inside.
pub const SHARED_SHAFT_SYNC_RAD_S: f64 = 5.0;

/// The band below the steering motor's top speed over which its drive fades a torque that
/// would speed its shaft up, to zero at the top speed (2 %: 24 1/min of Table 4's 1200; assumed,
/// a drive's speed limiter, which the paper does not describe).
pub const STEERING_SPEED_LIMIT_BAND: f64 = 0.02;

/// The time in which the steering motor, off with no clutch closed (Table 5), brings its free
/// shaft to rest: it applies −J ω / 50 ms, so that the next engagement starts from a standing
/// shaft. Assumed (no source: the paper does not describe the motor's behaviour when off; a
/// servo drive's stop ramp is of this order), and short beside a steering manoeuvre's seconds.
pub const STEERING_STOP_TIME_S: f64 = 0.05;

/// The band of the settling time, ± 2 % of the final value (the usual control-engineering
/// definition; Åström & Murray, *Feedback Systems*, 2008, sec. 5.3).
pub const SETTLING_BAND: f64 = 0.02;

/// Energy balance tolerance: |motor work − (kinetic energy + losses)| within 0.1 % of the work.
pub const ENERGY_TOLERANCE: f64 = 1e-3;

fn params(d: &Design, spec: &SimulationSpec, caps: &Capacities) -> Params {
    let v = &d.vehicle;
    let n = spec.segments_per_track as usize;
    let dx = v.ground_contact_length_m / n as f64;
    let added = caps.added_inertia_kgm2(d);
    Params {
        mass_kg: v.mass_kg,
        yaw_inertia_kgm2: v.yaw_inertia_kgm2,
        tread_m: v.tread_m,
        sprocket_radius_m: v.sprocket_radius_m,
        k: d.planetary.k(),
        track_load_n: 0.5 * v.mass_kg * v.gravity_m_s2,
        mu: spec.terrain.friction_coefficient,
        shear_k_m: spec.terrain.shear_deformation_modulus_m,
        inv_shear_k: 1.0 / spec.terrain.shear_deformation_modulus_m,
        eps2: spec.sliding_regularisation_m_s * spec.sliding_regularisation_m_s,
        xs: (0..n).map(|k| 0.5 * v.ground_contact_length_m - (k as f64 + 0.5) * dx).collect(),
        dx_m: dx,
        j_sun: spec.propulsion_rotor_inertia_kgm2 + added[0],
        j_ring: spec.ring_inertia_kgm2 + added[1],
        j_carrier: spec.carrier_inertia_kgm2(v),
        j_steer: spec.steering_rotor_inertia_kgm2 + added[2],
        i1: d.coupling.gear_pair_1_ratio,
        i2: d.coupling.gear_pair_2_ratio,
        rolling_coefficient: v.rolling_resistance_coefficient,
        loss_share: 1.0 - v.transmission_efficiency,
        prop: Envelope::peak(&d.propulsion_motor),
        steer: Envelope::peak(&d.steering_motor),
        caps: [caps.clutch_1_nm, caps.clutch_2_nm, caps.brake_1_nm],
    }
}

/// The driver and the ideal vehicle model at time t: (desired yaw rate, signed; desired speed of
/// the centre; the final desired yaw rate magnitude).
fn driver(d: &Design, m: &Manoeuvre, t: f64) -> (f64, f64, f64) {
    let ramp = |t: f64, len: f64| if len <= 0.0 { 1.0 } else { (t / len).min(1.0) };
    let pedal = m.pedal * ramp(t, m.pedal_ramp_s); // A of Eq. (9)
    let wheel = ramp(t, m.steer_ramp_s); // Fig. 5, normalised
    let speed = m.speed_kmh * pedal; // km/h
    let dir = m.direction.sign();
    match m.radius_m(d.vehicle.tread_m) {
        None => (0.0, speed * M_S_PER_KMH, 0.0),
        Some(r) if r <= 0.0 => {
            let w = speed / (1.8 * d.vehicle.tread_m); // Eq. (10), R_des = 0
            (dir * wheel * w, 0.0, m.speed_kmh * m.pedal / (1.8 * d.vehicle.tread_m))
        }
        Some(r) => {
            let w = speed / (KMH_PER_M_S * r); // Eq. (10), R_des ≠ 0
            (dir * wheel * w, speed * M_S_PER_KMH, m.speed_kmh * m.pedal / (KMH_PER_M_S * r))
        }
    }
}

/// Feed-forward motor torques [left, right] from the steady model (Eqs. (1)–(6)) at the desired
/// yaw rate and radius, signed along the vehicle's forward direction.
fn feed_forward(d: &Design, m: &Manoeuvre, yaw: f64) -> [f64; 2] {
    let v = &d.vehicle;
    match m.radius_m(v.tread_m) {
        Some(r) if yaw.abs() > 1e-9 => {
            let spec = LoadCaseSpec {
                name: String::new(),
                regime: Regime::Steady,
                radius_m: r,
                yaw_rate_rad_s: yaw.abs(),
                yaw_acceleration_rad_s2: 0.0,
                life_share_pct: 0.0,
            };
            let c = crate::quiet::with_quiet(|| steering::load_case(d, &spec));
            let outer = c.outer.motor_torque_nm * c.outer.direction.sign();
            let inner = c.inner.motor_torque_nm * c.inner.direction.sign();
            // A left turn (yaw > 0) has the right track outer.
            if yaw > 0.0 { [inner, outer] } else { [outer, inner] }
        }
        _ => {
            let t =
                steering::rolling_resistance_n(v) * v.sprocket_radius_m / (v.drive_ratio * v.transmission_efficiency);
            [t, t]
        }
    }
}

fn mode_index(m: Mode) -> usize {
    match m {
        Mode::None => 0,
        Mode::Torque => 1,
        Mode::Power => 2,
    }
}

/// Runs one manoeuvre; `sample_s` sets the time-series spacing (0: no series). Each step: the
/// controllers at the step start, the coupling judgement and actuation, the friction elements,
/// the outputs, then one RK4 step (module `step`).
pub fn run(
    d: &Design,
    spec: &SimulationSpec,
    caps: &Capacities,
    m: &Manoeuvre,
    with_device: bool,
    sample_s: f64,
) -> Result<Run, SimError> {
    let x = step::Setup { d, m, c: &spec.control, p: params(d, spec, caps), dt: spec.step_s, with_device };
    let steps = (m.duration_s / x.dt).round().max(1.0) as usize;
    let mut state = step::State::new(&x);
    let (_, _, yaw_final) = driver(d, m, m.duration_s);
    let mut tally = step::Tally::new(yaw_final, sample_s);
    let mut rk = step::Rk4::new(state.len());
    let mut constraints = plant::ConstraintCache::default();
    for i in 0..=steps {
        let t = i as f64 * x.dt;
        let (yaw_d, speed_d, _) = driver(d, m, t);
        let mut k = step::Step::new(t, i == steps, yaw_d, speed_d);
        state.control(&x, &mut k);
        state.actuate(&x, &mut k);
        state.engage(&x, &mut k, &mut tally);
        let stuck = state.break_loose(&x, &mut constraints, &mut rk);
        state.record(&x, &mut k, &rk, &mut tally);
        if i == steps {
            break;
        }
        state.advance(&x, &k, stuck, &mut rk)?;
    }
    let (summary, samples) = state.summary(&x, tally);
    Ok(Run { manoeuvre: m.name.clone(), with_device, terrain: spec.terrain.clone(), summary, samples })
}

/// Every run a `simulate` command asks for: the named manoeuvre (or all), each with and without
/// the device.
pub fn run_all(
    d: &Design,
    path: &str,
    caps: &Capacities,
    which: Option<&str>,
    sample_s: f64,
) -> Result<Vec<Run>, SimError> {
    let spec = d.simulation.as_ref().ok_or_else(|| SimError::NoSimulation { path: path.to_string() })?;
    check_step(d, spec, path)?;
    let chosen: Vec<&Manoeuvre> = match which {
        None | Some("all") => spec.manoeuvres.iter().collect(),
        Some(name) => {
            let m = spec.manoeuvres.iter().find(|m| m.name == name).ok_or_else(|| SimError::UnknownManoeuvre {
                name: name.to_string(),
                known: spec.manoeuvres.iter().map(|m| format!("\"{}\"", m.name)).collect::<Vec<_>>().join(", "),
            })?;
            vec![m]
        }
    };
    let mut out = Vec::new();
    for m in chosen {
        for with in [true, false] {
            out.push(run(d, spec, caps, m, with, sample_s)?);
        }
    }
    Ok(out)
}

/// Refuses a step above the explicit scheme's stability limit.
pub(crate) fn check_step(d: &Design, spec: &SimulationSpec, path: &str) -> Result<(), SimError> {
    let (limit_s, why) = crate::design::manoeuvre::stability_limit_s(
        &d.vehicle,
        &d.propulsion_motor,
        1.0 + d.planetary.k(),
        (spec.carrier_inertia_kgm2(&d.vehicle), spec.propulsion_rotor_inertia_kgm2),
        &spec.terrain,
        spec.segments_per_track,
        spec.sliding_regularisation_m_s,
    );
    if spec.step_s > limit_s {
        return Err(SimError::Unstable { path: path.to_string(), step_s: spec.step_s, limit_s, why });
    }
    Ok(())
}
