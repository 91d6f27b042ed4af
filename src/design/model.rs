//! The design model: the typed structures a design file is read into (the drivetrain's, with
//! the per-kind ones in `pair`, `stage`, `device`, `duty`, `manoeuvre`, `manufacturing`), and
//! the types the rating and device stages take from the design (factor symbols and their
//! overrides, materials, friction materials, catalogues). Nothing here reads a file or
//! checks a value: `read` does.

use serde::Serialize;

pub use super::symbol::Symbol;
use super::{device, duty, manoeuvre, manufacturing, pair, stage};
use crate::ids::{GearId, MeshId};
pub use crate::standards::catalogues::{Catalogue, CatalogueSize};
pub use crate::standards::friction_materials::{FrictionMaterial, Lubrication};
pub use crate::standards::gear_materials::{IsoClass, Material, Quality, Treatment};

/// A whole design: vehicle, motors, manoeuvres, coupling device and planetary stage.
#[derive(Debug, Clone, Serialize)]
pub struct Design {
    /// Name shown in reports (`design.name`).
    pub name: String,
    /// Free text (`design.description`).
    pub description: String,
    /// Table 1 and the sprocket radius.
    pub vehicle: Vehicle,
    /// Table 2: each side's propulsion motor.
    pub propulsion_motor: Motor,
    /// Table 4: the central steering motor.
    pub steering_motor: Motor,
    /// Gear pairs 1 and 2 and how the steering motor serves the sides (section 3.2).
    pub coupling: CouplingSettings,
    /// Choices where the paper's model leaves room.
    pub model: ModelSettings,
    /// The steering manoeuvres to check.
    pub load_cases: Vec<LoadCaseSpec>,
    /// The NGW stage (section 3.3).
    #[serde(serialize_with = "crate::finite::audited")]
    pub planetary: PlanetarySpec,
    /// The tool's basic rack.
    pub basic_rack: BasicRack,
    /// Eq. (8) inputs.
    pub module_sizing: ModuleSizing,
    /// Materials of the three gears.
    #[serde(serialize_with = "crate::finite::audited")]
    pub materials: MaterialChoice,
    /// ISO 6336 rating settings.
    #[serde(serialize_with = "crate::finite::audited")]
    pub rating: RatingSettings,
    /// EM clutch 1 (power-coupling path).
    pub clutch_1: DeviceSpec,
    /// EM clutch 2 (torque-coupling path).
    pub clutch_2: DeviceSpec,
    /// Brake 1 (holds the ring).
    pub brake_1: DeviceSpec,
    /// The time-domain set-up (sections 4 and 5), when the file has one.
    pub simulation: Option<manoeuvre::SimulationSpec>,
    /// `load_cases_from`: whether `check` adds the simulated peaks to the file's load cases.
    pub load_cases_from: LoadCasesFrom,
    /// How the life is spent (`[duty]`), for the Miner summation.
    #[serde(serialize_with = "crate::finite::audited")]
    pub duty: duty::StageDuty,
    /// `[manufacturing]`: thickness allowances, balls, centre distance tolerance (sun, planet, ring).
    pub manufacturing: manufacturing::ManufacturingSpec,
    /// `[scuffing]`: the oil's FZG load stage and the scuffing settings.
    pub scuffing: crate::design::scuffing::Spec,
    /// `[efficiency]`: the friction coefficient of the stage's mesh power loss.
    pub efficiency: super::efficiency::EfficiencySpec,
    /// Keys that were absent and took their documented defaults, as `key = value`.
    pub defaulted: Vec<String>,
    /// Remarks on the inputs that are not errors (inconsistent motor data, ...).
    pub notes: Vec<String>,
}

/// Where `check`'s load cases come from (`load_cases_from`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadCasesFrom {
    /// The file's `[[load_cases]]` only (Eqs. (1)–(7)).
    File,
    /// The file's `[[load_cases]]` and the peaks of every `[[manoeuvres]]` entry simulated with
    /// the device (docs/simulation.md, "Closing the loop").
    Simulation,
}

/// Vehicle data (the paper's Table 1, and r_z from section 2.1).
#[derive(Debug, Clone, Serialize)]
pub struct Vehicle {
    /// B, distance between track centres.
    pub tread_m: f64,
    /// L, ground contact length of a track.
    pub ground_contact_length_m: f64,
    /// f, rolling resistance coefficient.
    pub rolling_resistance_coefficient: f64,
    /// η, from motor to track, used in Eq. (5).
    pub transmission_efficiency: f64,
    /// i_g, motor speed / sprocket speed.
    pub drive_ratio: f64,
    /// m.
    pub mass_kg: f64,
    /// δ, mass gain coefficient for rotating parts.
    pub mass_gain_coefficient: f64,
    /// J, yaw moment of inertia (Table 1 prints the unit as kg/m²; it is kg·m²).
    pub yaw_inertia_kgm2: f64,
    /// r_z (section 2.1: 150 mm).
    pub sprocket_radius_m: f64,
    /// μ_max of Eq. (1).
    pub max_steering_resistance_coefficient: f64,
    /// g.
    pub gravity_m_s2: f64,
}

/// A motor's data as in Tables 2 and 4.
#[derive(Debug, Clone, Serialize)]
pub struct Motor {
    /// Rated (continuous) power.
    pub rated_power_kw: f64,
    /// Rated torque.
    pub rated_torque_nm: f64,
    /// Rated speed.
    pub rated_speed_rpm: f64,
    /// Peak power.
    pub max_power_kw: f64,
    /// Peak torque.
    pub max_torque_nm: f64,
    /// Highest speed.
    pub max_speed_rpm: f64,
}

/// The coupling device's gear pairs (Fig. 3) and the steering motor's service of both sides.
#[derive(Debug, Clone, Serialize)]
pub struct CouplingSettings {
    /// Gear pair 1 (gear 1 on the steering motor shaft, gear 2 on the ring): steering motor
    /// speed / ring speed. Power-coupling path through EM clutch 1.
    pub gear_pair_1_ratio: f64,
    /// Gear pair 2 (gear 3 on the steering motor shaft, gear 4 on the sun shaft): steering motor
    /// speed / sun speed. Torque-coupling path through EM clutch 2.
    pub gear_pair_2_ratio: f64,
    /// Efficiency of gear pair 1.
    pub gear_pair_1_efficiency: f64,
    /// Efficiency of gear pair 2.
    pub gear_pair_2_efficiency: f64,
    /// Section 3.1: the steering motor's reverse mechanism lets each output end turn either way,
    /// so both sides can be served when their shaft speeds agree in magnitude. Without it they
    /// must agree in sign as well.
    pub reverse_mechanism: bool,
    /// How far apart (relative to the larger) two sides' steering-shaft speeds may be for one
    /// motor to serve both at once.
    pub speed_match_tolerance_pct: f64,
}

/// How motor torque is taken from track force when the motor brakes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BrakingEfficiency {
    /// The paper's Eq. (5) as printed: T = F r_z / (i_g η) on both sides (conservative).
    Eq5,
    /// Power flows from track to motor: T = F r_z η / i_g on a braking side.
    PowerFlow,
}

/// Model choices where the paper leaves room.
#[derive(Debug, Clone, Serialize)]
pub struct ModelSettings {
    /// Eq. (1)'s constant a in μ = μ_max / (a + b R/B).
    pub steering_resistance_a: f64,
    /// Eq. (1)'s constant b in μ = μ_max / (a + b R/B).
    pub steering_resistance_b: f64,
    /// Eq. (5) on braking sides.
    pub braking_efficiency: BrakingEfficiency,
}

/// Dynamic (from rest, with yaw acceleration) or steady steering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// Table 3's "dynamic": inertia terms of Eqs. (3) and (6) included.
    Dynamic,
    /// Table 3's "stationary": steady turning, dv/dt = dω/dt = 0.
    Steady,
}

impl Regime {
    /// The JSON and table name.
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::Dynamic => "dynamic",
            Regime::Steady => "steady",
        }
    }
}

/// One steering manoeuvre.
#[derive(Debug, Clone, Serialize)]
pub struct LoadCaseSpec {
    /// Unique name.
    pub name: String,
    /// Dynamic or steady.
    pub regime: Regime,
    /// R, steering radius of the vehicle centre.
    pub radius_m: f64,
    /// ω, yaw rate.
    pub yaw_rate_rad_s: f64,
    /// dω/dt, yaw acceleration (zero for steady cases).
    pub yaw_acceleration_rad_s2: f64,
    /// Share of the service life spent in this manoeuvre (0: a peak, rated statically).
    pub life_share_pct: f64,
}

/// Fixed tooth counts of the NGW stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Teeth {
    /// z_sun (the paper's Z_a).
    pub sun: u32,
    /// z_planet (Z_c).
    pub planet: u32,
    /// z_ring (Z_b), internal.
    pub ring: u32,
}

/// How the ring's tip diameter is set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RingTip {
    /// d_a = d + 2 m_n (h_a + x − Δh_a), Δh_a = h_a² / (|z| tan² α_t): the Chinese Mechanical
    /// Design Handbook's correction of an internal gear's addendum against involute interference.
    Handbook,
    /// d_a = d + 2 m_n (h_a + x), no correction.
    None,
}

/// Which module series the size is rounded up to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SeriesChoice {
    /// ISO 54 series I only.
    First,
    /// ISO 54 series I and II.
    FirstAndSecond,
}

/// Which planet spacings the design accepts (`planetary.spacing`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpacingChoice {
    /// Only equal spacing, 360°/N.
    Equal,
    /// Equal spacing, else planets in diametrically opposed pairs (N even).
    OpposedPairs,
    /// Equal spacing, else the assembly positions nearest to equal spacing.
    Any,
}

impl SpacingChoice {
    /// The design-file name.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Equal => "equal",
            Self::OpposedPairs => "opposed_pairs",
            Self::Any => "any",
        }
    }
}

/// What ranks the tooth-count search (`planetary.search_objective`, `teeth --objective`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SearchObjective {
    /// Smallest |ratio error|.
    RatioError,
    /// Smallest ring root diameter (the outer diameter of the ring's teeth).
    Size,
    /// Largest strength margin min(S_H/S_Hmin, S_F/S_Fmin) of a rating over every load case.
    Strength,
    /// Smallest mesh excitation at the mesh frequency (rotational plus translational).
    Phasing,
    /// Hunting teeth in both meshes (no common factor of the tooth counts).
    HuntingTooth,
}

impl SearchObjective {
    /// Every name, as the design file and the command line spell them.
    pub const NAMES: [&'static str; 5] = ["ratio_error", "size", "strength", "phasing", "hunting_tooth"];

    /// The objective of a name.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "ratio_error" => Self::RatioError,
            "size" => Self::Size,
            "strength" => Self::Strength,
            "phasing" => Self::Phasing,
            "hunting_tooth" => Self::HuntingTooth,
            _ => return None,
        })
    }

    /// The name.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::RatioError => "ratio_error",
            Self::Size => "size",
            Self::Strength => "strength",
            Self::Phasing => "phasing",
            Self::HuntingTooth => "hunting_tooth",
        }
    }
}

/// What the `phasing` objective prefers (`planetary.phasing_preference`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PhasingPreference {
    /// The least mesh excitation left at the mesh frequency (rotational plus translational).
    LeastExcitation,
    /// In-phase sets first (they cancel the translational excitation, Parker and Lin 2004).
    InPhase,
    /// Counter-phase sets first.
    CounterPhase,
    /// Sequential sets first (they cancel the rotational excitation).
    Sequential,
}

impl PhasingPreference {
    /// Every name, as the design file and the command line spell them.
    pub const NAMES: [&'static str; 4] = ["least_excitation", "in_phase", "counter_phase", "sequential"];

    /// The preference of a name.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "least_excitation" => Self::LeastExcitation,
            "in_phase" => Self::InPhase,
            "counter_phase" => Self::CounterPhase,
            "sequential" => Self::Sequential,
            _ => return None,
        })
    }

    /// The name.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::LeastExcitation => "least_excitation",
            Self::InPhase => "in_phase",
            Self::CounterPhase => "counter_phase",
            Self::Sequential => "sequential",
        }
    }
}

/// Which ring diameter a target module is derived from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RingDiameterKind {
    /// The ring's reference diameter d = z m_n / cos β.
    Reference,
    /// The ring's root diameter d_f, the outer diameter of its teeth.
    Root,
}

/// A target ring diameter from which each candidate's module is derived.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RingDiameterTarget {
    /// The diameter.
    pub diameter_mm: f64,
    /// Which diameter it is.
    pub kind: RingDiameterKind,
}

/// The NGW stage as designed or to be designed (section 3.3).
#[derive(Debug, Clone, Serialize)]
pub struct PlanetarySpec {
    /// Ratio sun / carrier with the ring held, i = 1 + z_ring / z_sun.
    pub target_ratio: f64,
    /// Allowed ratio error for the tooth-count search.
    pub ratio_tolerance_pct: f64,
    /// Number of planets (the smallest of the range searched).
    pub planets: u32,
    /// The largest number of planets searched.
    pub planets_max: u32,
    /// Fixed tooth counts, when the design gives them.
    pub teeth: Option<Teeth>,
    /// Smallest sun tooth count searched.
    pub min_sun_teeth: u32,
    /// Largest sun tooth count searched.
    pub max_sun_teeth: u32,
    /// Largest ring reference diameter allowed.
    pub max_ring_reference_diameter_mm: Option<f64>,
    /// Smallest gap between neighbouring planets' tip circles.
    pub min_planet_tip_gap_mm: f64,
    /// Fixed normal module; None sizes it by Eq. (8).
    pub normal_module_mm: Option<f64>,
    /// Series the Eq. (8) size is rounded up to.
    pub module_series: SeriesChoice,
    /// Helix angle; None derives it from the centre distance (or 0 when neither is given).
    pub helix_angle_deg: Option<f64>,
    /// Centre distance of both meshes; None takes it from the geometry.
    pub center_distance_mm: Option<f64>,
    /// Largest helix angle a centre distance may call for.
    pub max_helix_angle_deg: f64,
    /// α_n.
    pub normal_pressure_angle_deg: f64,
    /// x of the sun (None: 0, or distributed to meet the centre distance).
    pub profile_shift_sun: Option<f64>,
    /// x of the planet.
    pub profile_shift_planet: f64,
    /// x of the ring (ISO 21771 convention; None: 0, or distributed).
    pub profile_shift_ring: Option<f64>,
    /// Largest |x| the search and the distribution accept.
    pub max_profile_shift: f64,
    /// Face widths; None takes φ_d · d_sun.
    pub face_width_sun_mm: Option<f64>,
    /// Planet face width.
    pub face_width_planet_mm: Option<f64>,
    /// Ring face width.
    pub face_width_ring_mm: Option<f64>,
    /// How the ring's tip diameter is set.
    pub ring_tip: RingTip,
    /// Teeth of the pinion-type cutter that cuts the ring (for its root form diameter).
    pub ring_cutter_teeth: Option<u32>,
    /// Profile shift of that cutter.
    pub ring_cutter_shift: f64,
    /// Tip radius of that cutter ρ_a0 / m_n; None takes the basic rack's ρ_fP / m_n.
    pub ring_cutter_tip_radius_coefficient: Option<f64>,
    /// The ring's Y_F and Y_S from the rack substitute instead of its cutter
    /// (`planetary.ring_tooth_form = "rack"`).
    pub ring_tooth_form_rack: bool,
    /// Smallest normal tooth thickness at the tip, in modules.
    pub min_tip_thickness_modules: f64,
    /// Which planet spacings are accepted.
    pub spacing: SpacingChoice,
    /// Largest difference of the two meshes' working centre distances accepted as concentric.
    pub concentricity_tolerance_mm: f64,
    /// What ranks the search.
    pub search_objective: SearchObjective,
    /// What the `phasing` objective prefers.
    pub phasing_preference: PhasingPreference,
    /// A ring diameter each candidate's module is derived from (instead of Eq. (8)).
    pub ring_diameter_target: Option<RingDiameterTarget>,
}

/// The most tooth-count candidates one search may evaluate. Each costs some 26 µs in release
/// (the issue-9 measurement: 244 464 candidates in 6.4 s), so a search stays under about half a
/// second and its alternatives (searched within the same budget again) under another; the
/// ranked list it keeps is bounded separately (`gears::teeth::KEPT_CANDIDATES`).
pub const MAX_SEARCH_CANDIDATES: u64 = 20_000;

impl PlanetarySpec {
    /// How many candidates the tooth-count search of `planets_max - planets + 1` planet counts
    /// evaluates at ratio tolerance `tolerance_pct`: for each sun count z_s, every ring count
    /// z_r with z_s (i (1 − tol) − 1) <= z_r <= z_s (i (1 + tol) − 1) and z_r >= z_s + 6, and
    /// one planet count for an even z_r − z_s, two for an odd one (the enumeration of
    /// `gears::teeth::candidates`, counted in closed form).
    pub(crate) fn search_size_at(&self, tolerance_pct: f64, planet_counts: u32) -> u64 {
        let i = self.target_ratio;
        let tol = tolerance_pct / 100.0;
        let mut per_planet: u64 = 0;
        for zs in self.min_sun_teeth..=self.max_sun_teeth {
            let zsf = f64::from(zs);
            let lo = (zsf * (i * (1.0 - tol) - 1.0)).ceil().max(f64::from(zs + 6));
            let hi = (zsf * (i * (1.0 + tol) - 1.0)).floor();
            if !(lo.is_finite() && hi.is_finite()) || hi < lo {
                continue;
            }
            // Differences z_r − z_s run over [a, b], a >= 6; odd ones give two planet counts.
            let (a, b) = ((lo - zsf) as u64, (hi - zsf) as u64);
            let odd = b.div_ceil(2) - a / 2;
            per_planet += (b - a + 1) + odd;
        }
        per_planet.saturating_mul(u64::from(planet_counts))
    }

    /// `search_size_at` for the design's own tolerance and planets.
    pub fn search_size(&self) -> u64 {
        self.search_size_at(self.ratio_tolerance_pct, self.planets_max.saturating_sub(self.planets) + 1)
    }

    /// A bound that [`Self::search_size`] never exceeds, in closed form (no walk over the sun
    /// counts): for sun count z_s the ring counts lie in an interval of length z_s·i·2·tol, so
    /// there are at most z_s·i·2·tol + 1 of them, and the odd differences add at most half as
    /// many again plus one: 3·z_s·i·tol + 2 sets a planet count; summed over z_s, with one set
    /// more a sun count for the rounding of the interval's ends. NaN or infinity when the
    /// inputs are not finite.
    pub(crate) fn search_size_bound(&self) -> f64 {
        if self.max_sun_teeth < self.min_sun_teeth {
            return 0.0;
        }
        let (lo, hi) = (f64::from(self.min_sun_teeth), f64::from(self.max_sun_teeth));
        let suns = hi - lo + 1.0;
        let sum_suns = suns * (lo + hi) / 2.0;
        let tol = self.ratio_tolerance_pct / 100.0;
        let counts = f64::from(self.planets_max.saturating_sub(self.planets) + 1);
        (3.0 * self.target_ratio * tol * sum_suns + 3.0 * suns) * counts
    }

    /// k = z_ring / z_sun of the fixed teeth, else target_ratio - 1.
    pub fn k(&self) -> f64 {
        match self.teeth {
            Some(t) => f64::from(t.ring) / f64::from(t.sun),
            None => self.target_ratio - 1.0,
        }
    }
}

/// The basic rack of the tool (ISO 53:1998), in modules.
#[derive(Debug, Clone, Serialize)]
pub struct BasicRack {
    /// h_aP* (tooth addendum of the gear).
    pub addendum_coefficient: f64,
    /// h_fP* (tooth dedendum of the gear).
    pub dedendum_coefficient: f64,
    /// ρ_fP* (root radius of the rack).
    pub root_radius_coefficient: f64,
}

/// Inputs of the preliminary module formula, the paper's Eq. (8).
#[derive(Debug, Clone, Serialize)]
pub struct ModuleSizing {
    /// K_m, the formula coefficient.
    pub k_m: f64,
    /// K_A.
    pub application_factor: f64,
    /// K_FΣ, the comprehensive factor.
    pub k_f_sigma: f64,
    /// K_Fp, the load-sharing factor for bending.
    pub k_fp: f64,
    /// Y_Fa1 given; None interpolates the sun's from `standards/tooth_form_factor.toml`.
    pub y_fa1: Option<f64>,
    /// φ_d = b / d_sun given; None takes the design's face width over d_sun (0.8 without one).
    pub phi_d: Option<f64>,
    /// σ_Flim of the sun's material.
    pub sigma_flim_mpa: f64,
}

/// Materials chosen by name (`standards/materials.toml`, or the user's `extra_file`).
#[derive(Debug, Clone, Serialize)]
pub struct MaterialChoice {
    /// Sun material.
    pub sun: Material,
    /// Planet material.
    pub planet: Material,
    /// Ring material.
    pub ring: Material,
    /// ISO 6336-5 quality.
    pub quality: Quality,
}

/// ISO 6336 rating settings.
#[derive(Debug, Clone, Serialize)]
pub struct RatingSettings {
    /// Service life.
    pub life_h: f64,
    /// K_A.
    pub application_factor: f64,
    /// K_γ.
    pub load_sharing_factor: f64,
    /// S_Hmin.
    pub min_safety_contact: f64,
    /// S_Fmin.
    pub min_safety_bending: f64,
    /// ν40.
    pub lubricant_viscosity_40c_mm2_s: f64,
    /// Flank R_z.
    pub flank_roughness_rz_um: f64,
    /// Root R_z.
    pub root_roughness_rz_um: f64,
    /// ISO 1328 grades of sun, planet, ring.
    pub accuracy_grades: [u32; 3],
    /// C_a; None takes C_ay.
    pub tip_relief_um: Option<f64>,
    /// F_βx; None takes F_β of ISO 1328.
    pub misalignment_um: Option<f64>,
    /// Beyond the endurance knee.
    pub beyond_endurance: BeyondEndurance,
    /// Mean-stress factor of the planet's alternating bending.
    pub idler_bending_factor: f64,
    /// How the two meshes of a planetary stage take K_v.
    pub planetary_k_v: PlanetaryKv,
    /// Overrides by scope (`sun_planet`, `planet_ring`, `sun`, `planet`, `ring`) and symbol;
    /// only the scopes the design gives.
    pub overrides: std::collections::BTreeMap<StageScope, Overrides>,
}

/// How the sun–planet and planet–ring meshes of a stage take the dynamic factor K_v
/// (`rating.planetary_k_v`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanetaryKv {
    /// Each mesh its own K_v by method B (ISO 6336-1:2006 6.5, reduced masses of 6.5.9).
    #[default]
    PerMesh,
    /// Both meshes the larger of the two meshes' K_v (as a commercial tool rates a stage).
    LargerOfMeshes,
}

/// Which device a `[clutch_1]`, `[clutch_2]` or `[brake_1]` table sets up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Device {
    /// EM clutch 1.
    Clutch1,
    /// EM clutch 2.
    Clutch2,
    /// Brake 1.
    Brake1,
    /// A stand-alone clutch (`[design] kind = "clutch"`).
    Clutch,
    /// A stand-alone brake (`[design] kind = "brake"`).
    Brake,
}

/// Friction pack arrangement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PackKind {
    /// Wet multi-plate pack.
    WetMultiPlate,
    /// Dry single disc (one or two faces).
    DrySingleFace,
}

impl PackKind {
    /// The values a device's `kind` allows.
    pub const NAMES: &'static [&'static str] = &["wet_multi_plate", "dry_single_face"];

    /// The name: `wet_multi_plate`, `dry_single_face`.
    pub fn as_str(self) -> &'static str {
        match self {
            PackKind::WetMultiPlate => "wet_multi_plate",
            PackKind::DrySingleFace => "dry_single_face",
        }
    }

    /// The kind a design names, if any.
    pub fn parse(name: &str) -> Option<PackKind> {
        match name {
            "wet_multi_plate" => Some(PackKind::WetMultiPlate),
            "dry_single_face" => Some(PackKind::DrySingleFace),
            _ => None,
        }
    }

    /// How the pack's friction material must run: in oil, or dry.
    pub fn lubrication(self) -> Lubrication {
        match self {
            PackKind::WetMultiPlate => Lubrication::Wet,
            PackKind::DrySingleFace => Lubrication::Dry,
        }
    }
}

/// A device's catalogue.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum CatalogueChoice {
    /// No catalogue selection.
    None,
    /// The bundled generic catalogue of the device's kind.
    Generic,
    /// A user file (already parsed).
    File(Catalogue),
}

/// Settings of one EM clutch or brake.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeviceSpec {
    /// Which device.
    pub device: Device,
    /// Pack arrangement.
    pub kind: PackKind,
    /// Friction material row.
    pub friction_material: FrictionMaterial,
    /// Factor on the duty torques for the required ratings.
    pub service_factor: f64,
    /// Engagements per hour.
    pub engagements_per_hour: f64,
    /// r_i / r_o of the friction face.
    pub inner_outer_ratio: f64,
    /// Largest friction outer diameter.
    pub max_friction_diameter_mm: Option<f64>,
    /// Largest number of friction surfaces.
    pub max_surfaces: u32,
    /// Air-gap flux density of the magnet.
    pub flux_density_t: f64,
    /// Return-spring force as a share of the pack's axial force.
    pub spring_force_fraction: f64,
    /// Thickness of one disc.
    pub plate_thickness_mm: f64,
    /// Armature thickness.
    pub armature_thickness_mm: f64,
    /// Coil body length.
    pub coil_length_mm: f64,
    /// Housing wall.
    pub housing_wall_mm: f64,
    /// Temperature of the pack before an engagement.
    pub ambient_temperature_c: f64,
    /// Slip speed at engagement; None takes it from the coupling cases.
    pub slip_speed_rpm: Option<f64>,
    /// Inertia brought up to speed, reduced to the device shaft; None estimates it.
    pub driven_inertia_kgm2: Option<f64>,
    /// Inertia of the driving side; given, the two-free-inertias model applies.
    pub input_inertia_kgm2: Option<f64>,
    /// Load torque during slip; None takes the device's holding torque for clutch 1, else 0.
    pub load_torque_nm: Option<f64>,
    /// Wear allowed on each friction face.
    pub allowed_wear_mm: f64,
    /// Catalogue to choose a size from.
    pub catalogue: CatalogueChoice,
    /// A given pack to check instead of designing one: (d_o, d_i, surfaces).
    pub fixed_pack: Option<(f64, f64, u32)>,
    /// The pack designer's options (fixed diameters, surface counts, series, grooves).
    pub pack: device::PackOptions,
}

/// The design kinds `[design] kind` takes.
pub const KINDS: &[&str] = &["drivetrain", "gear_pair", "planetary_stage", "clutch", "brake"];

/// The kind of a design file, `[design] kind` (one of [`KINDS`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `drivetrain` (also when the key is absent, or not a kind: its reader then says so).
    Drivetrain,
    /// `gear_pair`.
    GearPair,
    /// `planetary_stage`.
    PlanetaryStage,
    /// `clutch`.
    Clutch,
    /// `brake`.
    Brake,
}

impl Kind {
    /// As written in the design file.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Drivetrain => "drivetrain",
            Kind::GearPair => "gear_pair",
            Kind::PlanetaryStage => "planetary_stage",
            Kind::Clutch => "clutch",
            Kind::Brake => "brake",
        }
    }
}

/// The kind a parsed design table declares: the one place the raw `[design] kind` is read
/// before the kind's own reader runs.
pub fn kind_of(table: &toml::Table) -> Kind {
    match table.get("design").and_then(|d| d.get("kind")).and_then(|k| k.as_str()) {
        Some("gear_pair") => Kind::GearPair,
        Some("planetary_stage") => Kind::PlanetaryStage,
        Some("clutch") => Kind::Clutch,
        Some("brake") => Kind::Brake,
        _ => Kind::Drivetrain,
    }
}

/// Mesh-level factor symbols that `rating.overrides.sun_planet` / `.planet_ring` accept.
pub const MESH_FACTORS: &[Symbol] = Symbol::MESH;
/// Gear-level factor symbols that `rating.overrides.sun` / `.planet` / `.ring` accept.
pub const GEAR_FACTORS: &[Symbol] = Symbol::GEAR;

/// Factor values given by the design, by symbol (inputs).
pub type Overrides = std::collections::BTreeMap<Symbol, f64>;

/// Where a drivetrain's or planetary stage's `[rating.overrides.<scope>]` applies: one of the
/// two meshes or one of the three gears. Serialises, and orders, as its key text, as the map of
/// strings it replaces did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StageScope {
    /// `sun_planet`, `planet_ring`: mesh factors.
    Mesh(MeshId),
    /// `sun`, `planet`, `ring`: gear factors.
    Gear(GearId),
}

impl StageScope {
    /// Every scope, in the order the reader reads (and reports problems in).
    pub const ALL: [StageScope; 5] = [
        StageScope::Mesh(MeshId::SunPlanet),
        StageScope::Mesh(MeshId::PlanetRing),
        StageScope::Gear(GearId::Sun),
        StageScope::Gear(GearId::Planet),
        StageScope::Gear(GearId::Ring),
    ];

    /// The key under `[rating.overrides]`: `sun_planet`, `planet_ring`, `sun`, `planet`, `ring`.
    pub fn key(self) -> &'static str {
        match self {
            StageScope::Mesh(m) => m.as_str(),
            StageScope::Gear(g) => g.as_str(),
        }
    }

    /// The factor symbols the scope accepts.
    pub fn allowed(self) -> &'static [Symbol] {
        match self {
            StageScope::Mesh(_) => MESH_FACTORS,
            StageScope::Gear(_) => GEAR_FACTORS,
        }
    }
}

impl From<MeshId> for StageScope {
    fn from(m: MeshId) -> Self {
        StageScope::Mesh(m)
    }
}

impl From<GearId> for StageScope {
    fn from(g: GearId) -> Self {
        StageScope::Gear(g)
    }
}

impl Ord for StageScope {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.key().cmp(other.key())
    }
}

impl PartialOrd for StageScope {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Serialize for StageScope {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.key())
    }
}

/// Where a gear pair's `[rating.overrides.<scope>]` applies. Serialises as its key text; the
/// variants stand in the key text's order, as the map of strings it replaces did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PairScope {
    /// `mesh`: mesh factors.
    Mesh,
    /// `pinion`: the pinion's gear factors.
    Pinion,
    /// `wheel`: the wheel's gear factors.
    Wheel,
}

impl PairScope {
    /// Every scope, in the order the reader reads (and reports problems in).
    pub const ALL: [PairScope; 3] = [PairScope::Mesh, PairScope::Pinion, PairScope::Wheel];

    /// The key under `[rating.overrides]`: `mesh`, `pinion`, `wheel`.
    pub fn key(self) -> &'static str {
        match self {
            PairScope::Mesh => "mesh",
            PairScope::Pinion => "pinion",
            PairScope::Wheel => "wheel",
        }
    }

    /// The factor symbols the scope accepts.
    pub fn allowed(self) -> &'static [Symbol] {
        match self {
            PairScope::Mesh => MESH_FACTORS,
            PairScope::Pinion | PairScope::Wheel => GEAR_FACTORS,
        }
    }
}

/// Beyond the endurance knee (`rating.beyond_endurance`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BeyondEndurance {
    /// Descends to 0.85 at 10^10 cycles.
    Descending,
    /// Stays at 1.0.
    Flat,
}

/// A design file of either kind.
#[derive(Debug, Clone)]
pub enum AnyDesign {
    /// The coupling device of a tracked vehicle (the default kind).
    Drivetrain(Box<Design>),
    /// A plain gear pair (`[design] kind = "gear_pair"`).
    GearPair(Box<pair::PairDesign>),
    /// A planetary stage of its own (`[design] kind = "planetary_stage"`).
    PlanetaryStage(Box<stage::StageDesign>),
    /// A clutch or brake of its own (`[design] kind = "clutch"` or `"brake"`).
    Device(Box<device::DeviceDesign>),
}

/// A gear blank (ISO 6336-1:2006 clause 6.5.9 and Eq. (69)).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Blank {
    /// Bore (or rim inner) diameter d_i, mm; 0 for a solid disc.
    pub bore_diameter_mm: f64,
    /// Web thickness ratio b_s/b; None for a solid blank (C_R = 1).
    pub web_ratio: Option<f64>,
    /// Rim thickness ratio s_R/m_n; None for a solid blank.
    pub rim_ratio: Option<f64>,
}

/// Tolerances of one gear given as values (µm); None takes ISO 1328-1:1995 at the gear's grade.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct GivenTolerances {
    /// Single pitch deviation f_pt.
    pub f_pt_um: Option<f64>,
    /// Base pitch deviation f_pb.
    pub f_pb_um: Option<f64>,
    /// Profile form deviation f_fα.
    pub f_f_alpha_um: Option<f64>,
    /// Total helix deviation F_β.
    pub f_beta_um: Option<f64>,
}

/// A pinion-type (shaper) cutter that cuts an internal gear: teeth z_0, profile shift x_0 and
/// tip radius ρ_a0 (ISO 6336-3:2006 6.3: the internal gear's root is generated by this cutter).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShaperCutter {
    /// z_0.
    pub teeth: u32,
    /// x_0.
    pub profile_shift: f64,
    /// ρ_a0 / m_n.
    pub tip_radius_coefficient: f64,
}

impl ShaperCutter {
    /// The default cutter when the design names none: a disc-type shaper cutter of about
    /// 100 mm reference diameter (the middle nominal size of DIN 1825), z_0 = round(100 mm / m_n)
    /// but at least 10 teeth and no more than half the internal gear's, unshifted (x_0 = 0), its
    /// tip radius the basic rack's root radius coefficient ρ_fP / m_n.
    pub(crate) fn default_for(m_n: f64, internal_teeth: u32, rho_fp_coefficient: f64) -> ShaperCutter {
        let z = (100.0 / m_n).round().clamp(10.0, f64::from((internal_teeth / 2).max(10)));
        ShaperCutter { teeth: z as u32, profile_shift: 0.0, tip_radius_coefficient: rho_fp_coefficient }
    }
}

/// How the tooth form of an internal gear is found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InternalToothForm {
    /// From the pinion-type cutter that cuts it (ISO 6336-3:2006 6.3), the default.
    Cutter(ShaperCutter),
    /// The rack substitute with the basic rack's fillet radius, on request.
    Rack,
}

/// How μ_m is found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrictionInputs {
    /// μ_m given; None takes Niemann's.
    pub friction_coefficient: Option<f64>,
    /// Dynamic viscosity of the oil at its operating temperature, mPa·s.
    pub oil_dynamic_viscosity_mpa_s: f64,
    /// Mean flank roughness R_a of the pair, µm.
    pub flank_roughness_ra_um: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_search_size_bound_is_never_below_the_count() {
        // read_planetary counts the search only when search_size_bound does not show it within
        // MAX_SEARCH_CANDIDATES: the bound must hold for every ratio, tolerance, sun range and
        // planet range the reader accepts (a grid over them, with the largest tolerance and the
        // widest sun range), and it is tight enough to skip the count for the bundled study.
        let text = include_str!("../../designs/ngw-study.toml");
        let base = crate::design::parse("designs/ngw-study.toml", text).unwrap().planetary;
        assert!(base.search_size_bound() < MAX_SEARCH_CANDIDATES as f64 / 10.0);
        let mut worst: f64 = 0.0;
        for ratio in [2.0001, 2.5, 3.3, 4.75, 6.35, 7.123, 9.99, 13.7, 20.0] {
            for tol in [1e-6, 0.01, 0.3, 1.0, 2.5, 7.0, 19.99, 20.0] {
                for (min, max) in [(3, 3), (3, 500), (12, 60), (17, 60), (59, 61), (100, 400), (499, 500), (7, 5)] {
                    for (planets, planets_max) in [(1, 1), (3, 3), (2, 8), (1, 12)] {
                        let mut p = base.clone();
                        (p.target_ratio, p.ratio_tolerance_pct) = (ratio, tol);
                        (p.min_sun_teeth, p.max_sun_teeth, p.planets, p.planets_max) = (min, max, planets, planets_max);
                        let (count, bound) = (p.search_size() as f64, p.search_size_bound());
                        assert!(count <= bound, "i = {ratio} ± {tol} %, z_s {min}..{max}: {count} > {bound}");
                        if count > 0.0 {
                            worst = worst.max(count / bound);
                        }
                    }
                }
            }
        }
        assert!(worst > 0.3, "the bound is loose: {worst}");
    }

    #[test]
    fn every_kind_is_read_from_its_text() {
        // Each of KINDS is its own Kind; no key or an unknown word reads as the drivetrain,
        // whose reader then reports the unknown word.
        for k in KINDS {
            let t: toml::Table = toml::from_str(&format!("[design]\nkind = \"{k}\"")).unwrap();
            assert_eq!(kind_of(&t).as_str(), *k);
        }
        assert_eq!(kind_of(&toml::Table::new()), Kind::Drivetrain);
        let t: toml::Table = toml::from_str("[design]\nkind = \"gearbox\"").unwrap();
        assert_eq!(kind_of(&t), Kind::Drivetrain);
    }

    #[test]
    fn override_scopes_keep_the_key_text_of_docs_design_file() {
        // docs/design-file.md: `[rating.overrides.sun_planet]`, `[rating.overrides.planet_ring]`
        // (mesh factors), `[rating.overrides.sun]`, `.planet`, `.ring` (gear factors).
        let keys: Vec<_> = StageScope::ALL.iter().map(|s| s.key()).collect();
        assert_eq!(keys, ["sun_planet", "planet_ring", "sun", "planet", "ring"]);
        assert_eq!(StageScope::Mesh(MeshId::PlanetRing).allowed(), Symbol::MESH);
        assert_eq!(StageScope::Gear(GearId::Planet).allowed(), Symbol::GEAR);
        // docs/design-file.md, gear pairs: `[rating.overrides.mesh]`, `.pinion`, `.wheel`.
        let keys: Vec<_> = PairScope::ALL.iter().map(|s| s.key()).collect();
        assert_eq!(keys, ["mesh", "pinion", "wheel"]);
        assert_eq!(PairScope::Wheel.allowed(), Symbol::GEAR);
        assert_eq!(PairScope::Mesh.allowed(), Symbol::MESH);
    }

    #[test]
    fn override_maps_serialise_their_keys_as_text_in_the_order_of_the_text() {
        // The maps were keyed by the scope's text; a serialised design keeps those keys in that
        // (alphabetical) order.
        let one = Overrides::from([(Symbol::ZNT, 1.1)]);
        let stage: std::collections::BTreeMap<StageScope, Overrides> =
            StageScope::ALL.iter().rev().map(|s| (*s, one.clone())).collect();
        let expected = r#"{"planet":{"z_nt":1.1},"planet_ring":{"z_nt":1.1},"ring":{"z_nt":1.1},"sun":{"z_nt":1.1},"sun_planet":{"z_nt":1.1}}"#;
        assert_eq!(serde_json::to_string(&stage).unwrap(), expected);
        let pair: std::collections::BTreeMap<PairScope, Overrides> =
            PairScope::ALL.iter().rev().map(|s| (*s, Overrides::new())).collect();
        assert_eq!(serde_json::to_string(&pair).unwrap(), r#"{"mesh":{},"pinion":{},"wheel":{}}"#);
    }

    #[test]
    fn the_reader_files_each_override_under_its_scope() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
        let text = std::fs::read_to_string(dir.join("ngw.toml")).unwrap()
            + "\n[rating.overrides.ring]\nz_nt = 1.1\n[rating.overrides.planet_ring]\nk_h_beta = 1.2\n";
        let table: toml::Table = text.parse().unwrap();
        let d = super::super::from_table("designs/ngw.toml", &table, &dir).unwrap();
        let o = &d.rating.overrides;
        assert_eq!(o.len(), 2, "only the scopes given: {o:?}");
        assert_eq!(o[&StageScope::Gear(GearId::Ring)], Overrides::from([(Symbol::ZNT, 1.1)]));
        assert_eq!(o[&MeshId::PlanetRing.into()], Overrides::from([(Symbol::KHBeta, 1.2)]));
        // A gear factor under a mesh scope is an unknown key there.
        let text =
            std::fs::read_to_string(dir.join("ngw.toml")).unwrap() + "\n[rating.overrides.sun_planet]\nz_nt = 1.1\n";
        let table: toml::Table = text.parse().unwrap();
        let e = super::super::from_table("designs/ngw.toml", &table, &dir).unwrap_err().to_string();
        assert!(e.contains("rating.overrides.sun_planet.z_nt"), "{e}");
    }

    #[test]
    fn pack_kinds_by_name_and_the_lubrication_their_material_needs() {
        // docs/design-file.md: `kind` "wet_multi_plate" or "dry_single_face".
        for (k, name, lub) in [
            (PackKind::WetMultiPlate, "wet_multi_plate", Lubrication::Wet),
            (PackKind::DrySingleFace, "dry_single_face", Lubrication::Dry),
        ] {
            assert_eq!((k.as_str(), PackKind::parse(name), k.lubrication()), (name, Some(k), lub));
            assert_eq!(serde_json::to_string(&k).unwrap(), format!("\"{name}\""));
        }
        assert_eq!(PackKind::NAMES, ["wet_multi_plate", "dry_single_face"]);
        assert_eq!(PackKind::parse("wet"), None);
        // A dry material in a wet pack is refused, naming both.
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
        let mut table: toml::Table = std::fs::read_to_string(dir.join("ngw.toml")).unwrap().parse().unwrap();
        let c1 = table.get_mut("clutch_1").and_then(|c| c.as_table_mut()).unwrap();
        c1.insert("kind".into(), "wet_multi_plate".into());
        c1.insert("friction_material".into(), "sintered_metal_dry".into());
        let e = super::super::from_table("designs/ngw.toml", &table, &dir).unwrap_err().to_string();
        assert!(
            e.contains("clutch_1.friction_material = \"sintered_metal_dry\": a dry material does not suit a wet multi-plate pack"),
            "{e}"
        );
    }
}
