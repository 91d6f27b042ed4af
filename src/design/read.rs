//! Reading a drivetrain design: every key's default, allowed range and cross-check, written
//! once. Each read records the key as known and files a problem instead of stopping (see
//! `reader`); the ranges are those of `docs/design-file.md`.

use super::model::*;
use super::reader::{self, Range, Section};
use super::{device, duty, manoeuvre, manufacturing, read_text_file};

/// An EM clutch's or brake's section (`clutch_1`, `clutch_2`, `brake_1`, or a stand-alone
/// device's): its pack kind, friction material, catalogue and sizing limits.
pub(crate) fn read_device(s: &Section, device: Device) -> Option<DeviceSpec> {
    let brake = matches!(device, Device::Brake1 | Device::Brake);
    let default = if brake { PackKind::DrySingleFace } else { PackKind::WetMultiPlate };
    let kind = s.choice("kind", PackKind::NAMES, Some(default.as_str())).and_then(PackKind::parse).unwrap_or(default);
    let mut material = read_friction_material(s, kind);
    let catalogue = read_catalogue(s);
    let wet = kind == PackKind::WetMultiPlate;
    read_friction_overrides(s, material.as_mut());
    let (fixed_pack, pack) = device::read_pack_options(s);
    let spec = DeviceSpec {
        device,
        kind,
        friction_material: material
            .clone()
            .unwrap_or_else(|| crate::standards::friction_materials::friction_materials()[0].clone()),
        service_factor: s.f64_or("service_factor", 1.5, Range::ge_le(1.0, 5.0)),
        engagements_per_hour: s.f64_or("engagements_per_hour", 60.0, Range::ge_le(0.0, 3600.0)),
        inner_outer_ratio: s.f64_or("inner_outer_ratio", 0.6, Range::ge_le(0.3, 0.9)),
        max_friction_diameter_mm: s.f64_opt("max_friction_diameter_mm", Range::ge_le(5.0, 2000.0)),
        max_surfaces: s.u32_or("max_surfaces", if wet { 16 } else { 2 }, 1, 40),
        flux_density_t: s.f64_or("flux_density_t", 1.0, Range::ge_le(0.1, 2.0)),
        spring_force_fraction: s.f64_or("spring_force_fraction", 0.15, Range::ge_le(0.0, 1.0)),
        plate_thickness_mm: s.f64_or("plate_thickness_mm", if wet { 1.6 } else { 8.0 }, Range::ge_le(0.5, 20.0)),
        armature_thickness_mm: s.f64_or("armature_thickness_mm", 8.0, Range::ge_le(1.0, 50.0)),
        coil_length_mm: s.f64_or("coil_length_mm", 25.0, Range::ge_le(5.0, 200.0)),
        housing_wall_mm: s.f64_or("housing_wall_mm", 8.0, Range::ge_le(1.0, 50.0)),
        ambient_temperature_c: s.f64_or("ambient_temperature_c", 80.0, Range::ge_le(-50.0, 300.0)),
        slip_speed_rpm: s.f64_opt("slip_speed_rpm", Range::ge_le(0.0, 50000.0)),
        driven_inertia_kgm2: s.f64_opt("driven_inertia_kgm2", Range::ge_le(1e-6, 1e4)),
        input_inertia_kgm2: s.f64_opt("input_inertia_kgm2", Range::ge_le(1e-6, 1e4)),
        load_torque_nm: s.f64_opt("load_torque_nm", Range::ge_le(0.0, 1e6)),
        allowed_wear_mm: s.f64_or("allowed_wear_mm", 0.5, Range::ge_le(0.01, 10.0)),
        catalogue,
        fixed_pack,
        pack,
    };
    s.finish();
    material.map(|_| spec)
}

/// `friction_material` by name from the bundled table, suited to the pack (wet or dry).
fn read_friction_material(s: &Section, kind: PackKind) -> Option<FrictionMaterial> {
    let mats = crate::standards::friction_materials::friction_materials();
    let names: Vec<&str> = mats.iter().map(|m| m.name.as_str()).collect();
    let default_mat = if kind == PackKind::WetMultiPlate { "sintered_bronze_wet" } else { "sintered_metal_dry" };
    let mat_name = s.string_or("friction_material", default_mat);
    match mats.iter().find(|m| m.name == mat_name) {
        Some(m) => {
            if m.lubrication != kind.lubrication() {
                s.reader().problem(
                    s.key("friction_material"),
                    s.raw("friction_material"),
                    format!(
                        "a {} material does not suit a {} pack",
                        m.lubrication,
                        if kind == PackKind::WetMultiPlate { "wet multi-plate" } else { "dry" }
                    ),
                );
            }
            Some(m.clone())
        }
        None => {
            s.reader().problem_of(
                crate::error::ProblemKind::Value,
                s.key("friction_material"),
                s.raw("friction_material"),
                format!("unknown friction material; known: {}", names.join(", ")),
            );
            None
        }
    }
}

/// `catalogue`: the generic one, none, or a file beside the design.
fn read_catalogue(s: &Section) -> CatalogueChoice {
    match s.string_opt("catalogue").as_deref() {
        None | Some("generic") => CatalogueChoice::Generic,
        Some("none") => CatalogueChoice::None,
        Some(f) => {
            let path = s.reader().base_dir().join(f);
            match read_text_file(&path)
                .map_err(|e| e.to_string())
                .and_then(|t| crate::standards::catalogues::parse_catalogue(&t).map_err(|e| e.to_string()))
            {
                Ok(c) => CatalogueChoice::File(c),
                Err(e) => {
                    s.reader().problem(s.key("catalogue"), s.raw("catalogue"), format!("{}: {e}", path.display()));
                    CatalogueChoice::None
                }
            }
        }
    }
}

/// `mu_dynamic`, `mu_static` and `max_pressure_mpa` given over the material's: read (and so
/// checked) whether or not the material is known; μ_static must not be below μ_dynamic.
fn read_friction_overrides(s: &Section, material: Option<&mut FrictionMaterial>) {
    let mu_dynamic = s.f64_opt("mu_dynamic", Range::ge_le(0.02, 1.0));
    let mu_static = s.f64_opt("mu_static", Range::ge_le(0.02, 1.0));
    let max_pressure = s.f64_opt("max_pressure_mpa", Range::ge_le(0.01, 50.0));
    if let Some(m) = material {
        if let Some(mu) = mu_dynamic {
            m.mu_dynamic = mu;
        }
        if let Some(mu) = mu_static {
            m.mu_static = mu;
        }
        if let Some(p) = max_pressure {
            m.max_pressure_mpa = p;
        }
        if m.mu_static < m.mu_dynamic {
            s.reader().problem(
                s.key("mu_static"),
                s.raw("mu_static"),
                format!("must be >= the dynamic coefficient {}", m.mu_dynamic),
            );
        }
    }
}

pub(crate) fn read_design(root: &Section) -> Option<Design> {
    let meta = root.table("design");
    let name = meta.string_or("name", "unnamed design");
    let description = meta.string_or("description", "");
    meta.choice("kind", KINDS, Some("drivetrain"));
    meta.finish();

    let vehicle = read_vehicle(&root.table("vehicle"));
    let propulsion_motor = read_motor(&root.table("propulsion_motor"));
    let steering_motor = read_motor(&root.table("steering_motor"));
    let coupling = read_coupling(&root.table("coupling"));
    let model = read_model(&root.table("model"));
    // Read just before the load cases (the order of the defaulted keys, which a partial re-read
    // sorts by section name), checked once the time-domain sections are read.
    let from = root.choice("load_cases_from", &["file", "simulation"], Some("file"));
    let load_cases = read_load_cases(root, vehicle.as_ref());
    let planetary = read_planetary(&root.table("planetary"));
    let basic_rack = read_basic_rack(&root.table("basic_rack"));
    let module_sizing = read_module_sizing(&root.table("module_sizing"));
    let materials = read_materials(&root.table("materials"));
    let rating = read_rating(&root.table("rating"), planetary.as_ref().map_or(3, |p| p.planets));
    let clutch_1 = read_device(&root.table("clutch_1"), Device::Clutch1);
    let clutch_2 = read_device(&root.table("clutch_2"), Device::Clutch2);
    let brake_1 = read_device(&root.table("brake_1"), Device::Brake1);
    let simulation = manoeuvre::read(root);
    let load_cases_from = load_cases_from(root, from, matches!(simulation, Some(None)));
    let manufacturing = manufacturing::read(&root.table("manufacturing"), &["sun", "planet", "ring"]);
    let scuffing = super::scuffing::read(&root.table("scuffing"));
    let efficiency = super::efficiency::read(&root.table("efficiency"));
    let duty = match (&load_cases, &rating, &simulation) {
        (Some(l), Some(r), Some(sim)) => read_duty(root, l, r, sim.as_ref()),
        _ => {
            // Read once the load cases and the rating are valid; known all the same.
            root.has("duty");
            None
        }
    };

    let mut notes = Vec::new();
    for (name, m) in [("propulsion_motor", &propulsion_motor), ("steering_motor", &steering_motor)] {
        if let Some(m) = m {
            notes.extend(motor_notes(name, m));
        }
    }
    Some(Design {
        name,
        description,
        vehicle: vehicle?,
        propulsion_motor: propulsion_motor?,
        steering_motor: steering_motor?,
        coupling: coupling?,
        model,
        load_cases: load_cases?,
        planetary: planetary?,
        basic_rack,
        module_sizing: module_sizing?,
        materials: materials?,
        rating: rating?,
        clutch_1: clutch_1?,
        clutch_2: clutch_2?,
        brake_1: brake_1?,
        simulation: simulation?,
        load_cases_from,
        duty: duty?,
        manufacturing,
        scuffing,
        efficiency,
        defaulted: Vec::new(),
        notes,
    })
}

/// `load_cases_from`: the file's load cases, or the simulation's, which needs its sections
/// (`no_simulation`: the file has none of them).
pub(super) fn load_cases_from(root: &Section, from: Option<&str>, no_simulation: bool) -> LoadCasesFrom {
    match from {
        Some("simulation") => {
            if no_simulation {
                root.reader().problem(
                    "load_cases_from",
                    root.raw("load_cases_from"),
                    "\"simulation\" needs the [simulation], [terrain] and [[manoeuvres]] sections (docs/simulation.md)",
                );
            }
            LoadCasesFrom::Simulation
        }
        _ => LoadCasesFrom::File,
    }
}

/// `[duty]` of a drivetrain, against its load cases and rating settings.
pub(crate) fn read_duty(
    root: &Section,
    cases: &[LoadCaseSpec],
    r: &RatingSettings,
    sim: Option<&manoeuvre::SimulationSpec>,
) -> Option<duty::StageDuty> {
    let names: Vec<String> = cases.iter().map(|c| c.name.clone()).collect();
    let shares: Vec<f64> = cases.iter().map(|c| c.life_share_pct).collect();
    let manoeuvres: Vec<String> = sim.map_or(Vec::new(), |s| s.manoeuvres.iter().map(|m| m.name.clone()).collect());
    duty::read_stage(&root.table("duty"), &names, &manoeuvres, &shares, r.life_h, r.beyond_endurance)
}

pub(crate) fn read_vehicle(s: &Section) -> Option<Vehicle> {
    let v = Vehicle {
        tread_m: s.f64_req("tread_m", Range::ge_le(0.1, 10.0)).unwrap_or(f64::NAN),
        ground_contact_length_m: s.f64_req("ground_contact_length_m", Range::ge_le(0.1, 20.0)).unwrap_or(f64::NAN),
        rolling_resistance_coefficient: s
            .f64_req("rolling_resistance_coefficient", Range::ge_le(0.0, 0.5))
            .unwrap_or(f64::NAN),
        transmission_efficiency: s.f64_req("transmission_efficiency", Range::ge_le(0.5, 1.0)).unwrap_or(f64::NAN),
        drive_ratio: s.f64_req("drive_ratio", Range::ge_le(1.0, 100.0)).unwrap_or(f64::NAN),
        mass_kg: s.f64_req("mass_kg", Range::ge_le(10.0, 1e6)).unwrap_or(f64::NAN),
        mass_gain_coefficient: s.f64_or("mass_gain_coefficient", 1.0, Range::ge_le(1.0, 5.0)),
        yaw_inertia_kgm2: s.f64_req("yaw_inertia_kgm2", Range::ge_le(0.01, 1e8)).unwrap_or(f64::NAN),
        sprocket_radius_m: s.f64_req("sprocket_radius_m", Range::ge_le(0.02, 2.0)).unwrap_or(f64::NAN),
        max_steering_resistance_coefficient: s
            .f64_req("max_steering_resistance_coefficient", Range::ge_le(0.05, 2.0))
            .unwrap_or(f64::NAN),
        gravity_m_s2: s.f64_or("gravity_m_s2", 9.81, Range::ge_le(1.0, 25.0)),
    };
    s.finish();
    let all_set = [
        v.tread_m,
        v.ground_contact_length_m,
        v.rolling_resistance_coefficient,
        v.transmission_efficiency,
        v.drive_ratio,
        v.mass_kg,
        v.yaw_inertia_kgm2,
        v.sprocket_radius_m,
        v.max_steering_resistance_coefficient,
    ]
    .iter()
    .all(|x| x.is_finite());
    all_set.then_some(v)
}

pub(crate) fn read_motor(s: &Section) -> Option<Motor> {
    let rated_power_kw = s.f64_req("rated_power_kw", Range::ge_le(0.01, 5000.0));
    let rated_torque_nm = s.f64_req("rated_torque_nm", Range::ge_le(0.01, 1e5));
    let rated_speed_rpm = s.f64_req("rated_speed_rpm", Range::ge_le(10.0, 50000.0));
    let max_power_kw = s.f64_req("max_power_kw", Range::ge_le(0.01, 5000.0));
    let max_torque_nm = s.f64_req("max_torque_nm", Range::ge_le(0.01, 1e5));
    let max_speed_rpm = s.f64_req("max_speed_rpm", Range::ge_le(10.0, 50000.0));
    s.finish();
    let m = Motor {
        rated_power_kw: rated_power_kw?,
        rated_torque_nm: rated_torque_nm?,
        rated_speed_rpm: rated_speed_rpm?,
        max_power_kw: max_power_kw?,
        max_torque_nm: max_torque_nm?,
        max_speed_rpm: max_speed_rpm?,
    };
    let mut ok = true;
    for (rated_key, max_key, rated, max, unit) in [
        ("rated_torque_nm", "max_torque_nm", m.rated_torque_nm, m.max_torque_nm, "N·m"),
        ("rated_power_kw", "max_power_kw", m.rated_power_kw, m.max_power_kw, "kW"),
        ("rated_speed_rpm", "max_speed_rpm", m.rated_speed_rpm, m.max_speed_rpm, "1/min"),
    ] {
        if rated > max {
            ok = false;
            s.reader().problem(
                s.key(rated_key),
                s.raw(rated_key),
                format!("exceeds {} = {max} {unit}; the rated value must not exceed the maximum", s.key(max_key)),
            );
        }
    }
    ok.then_some(m)
}

pub(crate) fn motor_notes(name: &str, m: &Motor) -> Vec<String> {
    let mut notes = Vec::new();
    let p = crate::units::power_kw(m.rated_torque_nm, m.rated_speed_rpm);
    if (p - m.rated_power_kw).abs() > 0.1 * m.rated_power_kw {
        notes.push(format!(
            "{name}: rated torque × rated speed = {p:.1} kW differs from rated_power_kw = {} kW by more than 10 %; the envelope uses torque and power limits as given",
            m.rated_power_kw
        ));
    }
    let base = crate::units::speed_from_power_rpm(m.max_power_kw, m.max_torque_nm);
    if base > m.max_speed_rpm {
        notes.push(format!(
            "{name}: max power is never reached (max_torque_nm × max_speed_rpm = {:.1} kW < max_power_kw = {} kW)",
            crate::units::power_kw(m.max_torque_nm, m.max_speed_rpm),
            m.max_power_kw
        ));
    }
    notes
}

pub(crate) fn read_coupling(s: &Section) -> Option<CouplingSettings> {
    let gear_pair_1_ratio = s.f64_req("gear_pair_1_ratio", Range::ge_le(0.1, 10.0));
    let gear_pair_2_ratio = s.f64_req("gear_pair_2_ratio", Range::ge_le(0.1, 10.0));
    let c = CouplingSettings {
        gear_pair_1_ratio: gear_pair_1_ratio.unwrap_or(f64::NAN),
        gear_pair_2_ratio: gear_pair_2_ratio.unwrap_or(f64::NAN),
        gear_pair_1_efficiency: s.f64_or("gear_pair_1_efficiency", 0.98, Range::ge_le(0.5, 1.0)),
        gear_pair_2_efficiency: s.f64_or("gear_pair_2_efficiency", 0.98, Range::ge_le(0.5, 1.0)),
        reverse_mechanism: s.bool_or("reverse_mechanism", true),
        speed_match_tolerance_pct: s.f64_or("speed_match_tolerance_pct", 2.0, Range::ge_le(0.0, 50.0)),
    };
    s.finish();
    (gear_pair_1_ratio.is_some() && gear_pair_2_ratio.is_some()).then_some(c)
}

pub(crate) fn read_model(s: &Section) -> ModelSettings {
    let m = ModelSettings {
        steering_resistance_a: s.f64_or("steering_resistance_a", 0.925, Range::ge_le(0.5, 2.0)),
        steering_resistance_b: s.f64_or("steering_resistance_b", 0.15, Range::ge_le(0.0, 1.0)),
        braking_efficiency: match s.choice("braking_efficiency", &["eq5", "power_flow"], Some("eq5")) {
            Some("power_flow") => BrakingEfficiency::PowerFlow,
            _ => BrakingEfficiency::Eq5,
        },
    };
    s.finish();
    m
}

/// The most load cases a design may hold. Each is judged on both sides and rated on both
/// meshes, and every report lists each; 200 is ten times the bins of a fine duty spectrum
/// (ISO 6336-6:2006 Annex A works with a few tens) and keeps a check well under a second and
/// 100 MiB (the issue-9 campaign measured 1.6 GB for 10 000 cases).
pub const MAX_LOAD_CASES: usize = 200;

pub(crate) fn read_load_cases(root: &Section, vehicle: Option<&Vehicle>) -> Option<Vec<LoadCaseSpec>> {
    let sections = root.tables("load_cases");
    if sections.is_empty() {
        let given = root.raw("load_cases");
        let (kind, why) = if given.is_some() {
            (crate::error::ProblemKind::Other, "no load case given; at least one [[load_cases]] table is required")
        } else {
            (crate::error::ProblemKind::Missing, "missing; at least one [[load_cases]] table is required")
        };
        root.reader().problem_of(kind, "load_cases", given, why);
        return None;
    }
    if sections.len() > MAX_LOAD_CASES {
        root.reader().problem(
            "load_cases",
            None,
            format!(
                "{} load cases; at most {MAX_LOAD_CASES} are allowed: merge similar manoeuvres or split the study into several files",
                sections.len()
            ),
        );
        return None;
    }
    let mut cases = Vec::new();
    let mut ok = true;
    let mut seen: Vec<String> = Vec::new();
    for s in &sections {
        match read_load_case(s, vehicle) {
            Some(c) => {
                if seen.contains(&c.name) {
                    let v = toml::Value::String(c.name.clone());
                    s.reader().problem(s.key("name"), Some(&v), "duplicate load case name; names must be unique");
                    ok = false;
                }
                seen.push(c.name.clone());
                cases.push(c);
            }
            None => ok = false,
        }
        s.finish();
    }
    let total: f64 = cases.iter().map(|c| c.life_share_pct).sum();
    if total > 100.0 + 1e-9 {
        root.reader().problem(
            "load_cases",
            None,
            format!("life_share_pct adds up to {total} %; at most 100 % is allowed"),
        );
        ok = false;
    }
    (ok && !cases.is_empty()).then_some(cases)
}

pub(crate) fn read_load_case(s: &Section, vehicle: Option<&Vehicle>) -> Option<LoadCaseSpec> {
    let name = s.string_opt("name");
    if name.is_none() && !s.has("name") {
        s.reader().problem_of(crate::error::ProblemKind::Missing, s.key("name"), None, "missing; a name is required");
    }
    let regime = match s.choice("regime", &["dynamic", "steady"], None) {
        Some("dynamic") => Some(Regime::Dynamic),
        Some(_) => Some(Regime::Steady),
        None => None,
    };
    let radius_m = read_radius(s, vehicle);
    let yaw_rate = read_yaw_rate(s, radius_m);
    let yaw_acc = read_yaw_acceleration(s, regime);
    let life_share_pct = s.f64_or("life_share_pct", 0.0, Range::ge_le(0.0, 100.0));
    Some(LoadCaseSpec {
        life_share_pct,
        name: name?,
        regime: regime?,
        radius_m: radius_m?,
        yaw_rate_rad_s: yaw_rate?,
        yaw_acceleration_rad_s2: yaw_acc?,
    })
}

/// A load case's turn radius, m: `radius_m` or `radius_in_treads` (multiples of
/// `vehicle.tread_m`), one of the two.
fn read_radius(s: &Section, vehicle: Option<&Vehicle>) -> Option<f64> {
    let r_m = s.f64_opt("radius_m", Range::ge_le(0.0, 10000.0));
    let r_b = s.f64_opt("radius_in_treads", Range::ge_le(0.0, 1000.0));
    match (s.has("radius_m"), s.has("radius_in_treads")) {
        (true, true) => {
            s.reader().problem(
                s.key("radius_in_treads"),
                s.raw("radius_in_treads"),
                format!("give either {} or this key, not both", s.key("radius_m")),
            );
            None
        }
        (false, false) => {
            s.reader().problem_of(
                crate::error::ProblemKind::Missing,
                s.key("radius_m"),
                None,
                "missing; give radius_m (>= 0) or radius_in_treads (>= 0, multiples of vehicle.tread_m)",
            );
            None
        }
        (true, false) => r_m,
        (false, true) => r_b.and_then(|b| vehicle.map(|v| b * v.tread_m)),
    }
}

/// A load case's yaw rate, rad/s: `yaw_rate_rad_s`, or `speed_kmh` on a radius > 0, one of the
/// two.
fn read_yaw_rate(s: &Section, radius_m: Option<f64>) -> Option<f64> {
    let yaw = s.f64_opt("yaw_rate_rad_s", Range::ge_le(0.001, 10.0));
    let speed = s.f64_opt("speed_kmh", Range::ge_le(0.1, 150.0));
    match (s.has("yaw_rate_rad_s"), s.has("speed_kmh")) {
        (true, true) => {
            s.reader().problem(
                s.key("speed_kmh"),
                s.raw("speed_kmh"),
                format!("give either {} or this key, not both", s.key("yaw_rate_rad_s")),
            );
            None
        }
        (false, false) => {
            s.reader().problem_of(
                crate::error::ProblemKind::Missing,
                s.key("yaw_rate_rad_s"),
                None,
                "missing; give yaw_rate_rad_s (> 0) or, for a radius > 0, speed_kmh (> 0)",
            );
            None
        }
        (true, false) => yaw,
        (false, true) => match radius_m {
            Some(r) if r > 0.0 => speed.map(|v| v * crate::units::M_S_PER_KMH / r),
            Some(_) => {
                s.reader().problem(
                    s.key("speed_kmh"),
                    s.raw("speed_kmh"),
                    "a pivot turn (radius 0) has no vehicle speed; give yaw_rate_rad_s instead",
                );
                None
            }
            None => None,
        },
    }
}

/// A load case's yaw acceleration, rad/s²: required for a dynamic case, none (0) for a steady
/// one.
fn read_yaw_acceleration(s: &Section, regime: Option<Regime>) -> Option<f64> {
    let acc = s.f64_opt("yaw_acceleration_rad_s2", Range::ge_le(0.0, 20.0));
    match (regime, s.has("yaw_acceleration_rad_s2")) {
        (Some(Regime::Dynamic), false) => {
            s.reader().problem_of(
                crate::error::ProblemKind::Missing,
                s.key("yaw_acceleration_rad_s2"),
                None,
                "missing; a dynamic case needs a yaw acceleration >= 0",
            );
            None
        }
        (Some(Regime::Steady), true) => {
            if acc.is_some_and(|a| a != 0.0) {
                s.reader().problem(
                    s.key("yaw_acceleration_rad_s2"),
                    s.raw("yaw_acceleration_rad_s2"),
                    "a steady case has no yaw acceleration; remove the key or set regime = \"dynamic\"",
                );
                None
            } else {
                acc
            }
        }
        (Some(Regime::Steady), false) => Some(0.0),
        (_, _) => acc,
    }
}

pub(crate) fn read_planetary(s: &Section) -> Option<PlanetarySpec> {
    let target_ratio = s.f64_req("target_ratio", Range::gt_le(2.0, 20.0));
    let ratio_tolerance_pct = s.f64_or("ratio_tolerance_pct", 1.0, Range::gt_le(0.0, 20.0));
    let planets = s.u32_or("planets", 3, 1, 12);
    let planets_max = s.u32_opt("planets_max", 1, 12).unwrap_or(planets);
    not_below(s, "planets_max", planets_max, "planets", planets);
    let teeth = read_teeth(&s.table("teeth"));
    let min_sun_teeth = s.u32_or("min_sun_teeth", 12, 3, 500);
    let max_sun_teeth = s.u32_or("max_sun_teeth", 60, 3, 500);
    not_below(s, "max_sun_teeth", max_sun_teeth, "min_sun_teeth", min_sun_teeth);
    let max_ring = s.f64_opt("max_ring_reference_diameter_mm", Range::ge_le(10.0, 10000.0));
    let min_gap = s.f64_or("min_planet_tip_gap_mm", 2.0, Range::ge_le(0.0, 100.0));
    let module = s.f64_opt("normal_module_mm", Range::ge_le(0.5, 50.0));
    let series = read_series(s);
    let helix = s.f64_opt("helix_angle_deg", Range::ge_lt(0.0, 45.0));
    let center = s.f64_opt("center_distance_mm", Range::ge_le(5.0, 5000.0));
    let max_helix = s.f64_or("max_helix_angle_deg", 30.0, Range::ge_lt(0.0, 45.0));
    let alpha = s.f64_or("normal_pressure_angle_deg", 20.0, Range::ge_le(10.0, 35.0));
    let xs = s.f64_opt("profile_shift_sun", Range::ge_le(-1.0, 1.5));
    let xp = s.f64_or("profile_shift_planet", 0.0, Range::ge_le(-1.0, 1.5));
    let xr = s.f64_opt("profile_shift_ring", Range::ge_le(-1.0, 1.5));
    let max_shift = s.f64_or("max_profile_shift", 1.0, Range::gt_le(0.0, 1.5));
    shifts_given_twice(s, helix.is_some() && center.is_some());
    let b_s = s.f64_opt("face_width_sun_mm", Range::ge_le(4.0, 1000.0));
    let b_p = s.f64_opt("face_width_planet_mm", Range::ge_le(4.0, 1000.0));
    let b_r = s.f64_opt("face_width_ring_mm", Range::ge_le(4.0, 1000.0));
    let ring_tip = read_ring_tip(s);
    let cutter = s.u32_opt("ring_cutter_teeth", 8, 200);
    let cutter_shift = s.f64_or("ring_cutter_shift", 0.0, Range::ge_le(-1.0, 1.5));
    let cutter_rho = s.f64_opt("ring_cutter_tip_radius_coefficient", Range::ge_le(0.05, 0.6));
    let ring_rack = s.choice("ring_tooth_form", &["cutter", "rack"], Some("cutter")) == Some("rack");
    let min_tip = s.f64_or("min_tip_thickness_modules", 0.25, Range::ge_le(0.0, 1.0));
    let spacing = read_spacing(s);
    let conc_tol = s.f64_or("concentricity_tolerance_mm", 0.005, Range::ge_le(0.0, 0.1));
    let (objective, phasing_preference, ring_target) = read_search(s);
    s.finish();
    let spec = PlanetarySpec {
        target_ratio: target_ratio?,
        ratio_tolerance_pct,
        planets,
        planets_max: planets_max.max(planets),
        teeth: teeth?,
        min_sun_teeth,
        max_sun_teeth: max_sun_teeth.max(min_sun_teeth),
        max_ring_reference_diameter_mm: max_ring,
        min_planet_tip_gap_mm: min_gap,
        normal_module_mm: module,
        module_series: series,
        helix_angle_deg: helix,
        center_distance_mm: center,
        max_helix_angle_deg: max_helix,
        normal_pressure_angle_deg: alpha,
        profile_shift_sun: xs,
        profile_shift_planet: xp,
        profile_shift_ring: xr,
        max_profile_shift: max_shift,
        face_width_sun_mm: b_s,
        face_width_planet_mm: b_p,
        face_width_ring_mm: b_r,
        ring_tip,
        ring_cutter_teeth: cutter,
        ring_cutter_shift: cutter_shift,
        ring_cutter_tip_radius_coefficient: cutter_rho,
        ring_tooth_form_rack: ring_rack,
        min_tip_thickness_modules: min_tip,
        spacing,
        concentricity_tolerance_mm: conc_tol,
        search_objective: objective,
        phasing_preference,
        ring_diameter_target: ring_target,
    };
    // The count walks every sun count (issue 14: 4 k instructions of a ratio sweep's variant):
    // only when its closed-form bound does not show it within the limit.
    let surely_within = spec.search_size_bound() * (1.0 + 1e-9) < MAX_SEARCH_CANDIDATES as f64;
    if !surely_within {
        let size = spec.search_size();
        if size > MAX_SEARCH_CANDIDATES {
            s.reader().problem(s.key("max_sun_teeth"), s.raw("max_sun_teeth"), search_too_large(&spec, size));
        }
    }
    Some(spec)
}

/// `planetary.module_series`: ISO 54's first series, or the first and the second.
fn read_series(s: &Section) -> SeriesChoice {
    match s.choice("module_series", &["first", "first_and_second"], Some("first")) {
        Some("first_and_second") => SeriesChoice::FirstAndSecond,
        _ => SeriesChoice::First,
    }
}

/// `planetary.ring_tip_correction`: the handbook's ring tip correction, or none.
fn read_ring_tip(s: &Section) -> RingTip {
    match s.choice("ring_tip_correction", &["handbook", "none"], Some("handbook")) {
        Some("none") => RingTip::None,
        _ => RingTip::Handbook,
    }
}

/// `planetary.spacing`: equal planet spacing, opposed pairs, or any assembly position.
fn read_spacing(s: &Section) -> SpacingChoice {
    match s.choice("spacing", &["equal", "opposed_pairs", "any"], Some("equal")) {
        Some("opposed_pairs") => SpacingChoice::OpposedPairs,
        Some("any") => SpacingChoice::Any,
        _ => SpacingChoice::Equal,
    }
}

/// `planetary.teeth`: all three counts or none (Some(None): the search chooses them); None
/// after a problem.
fn read_teeth(t: &Section) -> Option<Option<Teeth>> {
    if t.present() {
        let sun = t.u32_opt("sun", 3, 500);
        let planet = t.u32_opt("planet", 3, 500);
        let ring = t.u32_opt("ring", 3, 2000);
        for k in ["sun", "planet", "ring"] {
            if !t.has(k) {
                t.reader().problem_of(
                    crate::error::ProblemKind::Missing,
                    t.key(k),
                    None,
                    "missing; give all three tooth counts or none",
                );
            }
        }
        t.finish();
        match (sun, planet, ring) {
            (Some(sun), Some(planet), Some(ring)) if ring > sun + 2 => Some(Some(Teeth { sun, planet, ring })),
            (Some(sun), Some(_), Some(_)) => {
                t.reader().problem(
                    t.key("ring"),
                    t.raw("ring"),
                    format!("must exceed {} = {sun} by more than 2", t.key("sun")),
                );
                None
            }
            _ => None,
        }
    } else {
        t.finish();
        Some(None)
    }
}

/// A problem on `key` when its value `v` is below `other`'s `min`.
fn not_below(s: &Section, key: &'static str, v: u32, other: &'static str, min: u32) {
    if v < min {
        s.reader().problem(s.key(key), s.raw(key), format!("must be >= {} = {min}", s.key(other)));
    }
}

/// With both a helix angle and a centre distance the sun and ring shifts are distributed:
/// a problem on each of them given.
fn shifts_given_twice(s: &Section, both: bool) {
    if both {
        for key in ["profile_shift_sun", "profile_shift_ring"] {
            if s.has(key) {
                s.reader().problem(
                    s.key(key),
                    s.raw(key),
                    format!("with both {} and {} given, the sun and ring shifts are distributed to meet the centre distance; remove this key (the planet's shift stays yours)", s.key("helix_angle_deg"), s.key("center_distance_mm")),
                );
            }
        }
    }
}

/// The search's objective, the phasing preference and the ring diameter target, each read
/// only where it applies (so listed among the defaulted keys only there).
fn read_search(s: &Section) -> (SearchObjective, PhasingPreference, Option<RingDiameterTarget>) {
    let objective = s
        .choice("search_objective", &SearchObjective::NAMES, Some("ratio_error"))
        .and_then(SearchObjective::parse)
        .unwrap_or(SearchObjective::RatioError);
    // Read (and listed among the defaulted keys) only where the phasing objective is chosen.
    let phasing_preference = if objective == SearchObjective::Phasing || s.has("phasing_preference") {
        s.choice("phasing_preference", &PhasingPreference::NAMES, Some("least_excitation"))
            .and_then(PhasingPreference::parse)
            .unwrap_or(PhasingPreference::LeastExcitation)
    } else {
        PhasingPreference::LeastExcitation
    };
    let ring_target = s.f64_opt("ring_diameter_target_mm", Range::ge_le(5.0, 10_000.0));
    // Read (and listed among the defaulted keys) only where a target is given.
    let ring_target_kind = if ring_target.is_some() || s.has("ring_diameter_target_of") {
        match s.choice("ring_diameter_target_of", &["reference", "root"], Some("reference")) {
            Some("root") => RingDiameterKind::Root,
            _ => RingDiameterKind::Reference,
        }
    } else {
        RingDiameterKind::Reference
    };
    if ring_target.is_some() {
        for key in ["normal_module_mm", "center_distance_mm"] {
            if s.has(key) {
                s.reader().problem(
                    s.key(key),
                    s.raw(key),
                    format!(
                        "{} derives each candidate's module; remove this key or that one",
                        s.key("ring_diameter_target_mm")
                    ),
                );
            }
        }
    }
    (objective, phasing_preference, ring_target.map(|d| RingDiameterTarget { diameter_mm: d, kind: ring_target_kind }))
}

/// Why a tooth-count search is refused, and what to narrow.
pub fn search_too_large(p: &PlanetarySpec, size: u64) -> String {
    format!(
        "the tooth-count search spans {size} candidates (sun teeth {} to {}, i = {} ± {} %, {} to {} planets); \
         at most {MAX_SEARCH_CANDIDATES} are searched: narrow planetary.min_sun_teeth to max_sun_teeth, \
         planetary.ratio_tolerance_pct or planetary.planets to planets_max",
        p.min_sun_teeth, p.max_sun_teeth, p.target_ratio, p.ratio_tolerance_pct, p.planets, p.planets_max
    )
}

/// The user's materials of `extra_file` in section `s` (relative to the design file), empty
/// when the key is absent; a file that cannot be read or parsed is a problem of that key.
pub(crate) fn read_extra_materials(s: &Section) -> Vec<crate::standards::gear_materials::Material> {
    use crate::standards::gear_materials::parse;
    match s.string_opt("extra_file") {
        Some(f) => {
            let path = s.reader().base_dir().join(&f);
            match read_text_file(&path) {
                Ok(text) => match parse(&text) {
                    Ok(m) => m,
                    Err(e) => {
                        s.reader().problem(
                            s.key("extra_file"),
                            s.raw("extra_file"),
                            format!("{}: {e}", path.display()),
                        );
                        Vec::new()
                    }
                },
                Err(e) => {
                    s.reader().problem(
                        s.key("extra_file"),
                        s.raw("extra_file"),
                        format!("cannot read {}: {e}", path.display()),
                    );
                    Vec::new()
                }
            }
        }
        None => Vec::new(),
    }
}

pub(crate) fn read_materials(s: &Section) -> Option<MaterialChoice> {
    use crate::standards::gear_materials::{Quality, catalogue};
    let extra = read_extra_materials(s);
    let owned;
    let all: &[crate::standards::gear_materials::Material] = if extra.is_empty() {
        crate::standards::gear_materials::bundled()
    } else {
        owned = catalogue(&extra);
        &owned
    };
    let names: Vec<&str> = all.iter().map(|m| m.name.as_str()).collect();
    let pick = |key: &'static str| {
        let Some(name) = s.string_opt(key) else {
            if !s.has(key) {
                s.reader().problem_of(
                    crate::error::ProblemKind::Missing,
                    s.key(key),
                    None,
                    format!("missing; one of {} is required", names.join(", ")),
                );
            }
            return None;
        };
        match all.iter().find(|m| m.name == name) {
            Some(m) => Some(m.clone()),
            None => {
                let hint = reader::nearest(&name, names.iter().copied())
                    .map(|n| format!("did you mean \"{n}\"? "))
                    .unwrap_or_default();
                s.reader().problem_of(
                    crate::error::ProblemKind::Value,
                    s.key(key),
                    s.raw(key),
                    format!("unknown material; {hint}known: {}", names.join(", ")),
                );
                None
            }
        }
    };
    let sun = pick("sun");
    let planet = pick("planet");
    let ring = pick("ring");
    let quality = match s.choice("quality", &["ML", "MQ", "ME"], Some("MQ")) {
        Some("ML") => Quality::ML,
        Some("ME") => Quality::ME,
        _ => Quality::MQ,
    };
    s.finish();
    Some(MaterialChoice { sun: sun?, planet: planet?, ring: ring?, quality })
}

pub(crate) fn read_rating(s: &Section, planets: u32) -> Option<RatingSettings> {
    // K_γ by the number of planets (AGMA 6123-B06 Table 5, application level 1: one home, in
    // standards::load_sharing, which the rating's warning takes too).
    let k_gamma_default = crate::standards::load_sharing::usual_k_gamma(planets);
    let r = RatingSettings {
        life_h: s.f64_or("life_h", 10000.0, Range::ge_le(0.0, 1e6)),
        application_factor: s.f64_or("application_factor", 1.0, Range::ge_le(1.0, 4.0)),
        load_sharing_factor: s.f64_or("load_sharing_factor", k_gamma_default, Range::ge_le(1.0, 3.0)),
        min_safety_contact: s.f64_or("min_safety_contact", 1.0, Range::ge_le(0.5, 5.0)),
        min_safety_bending: s.f64_or("min_safety_bending", 1.4, Range::ge_le(0.5, 5.0)),
        lubricant_viscosity_40c_mm2_s: s.f64_or("lubricant_viscosity_40c_mm2_s", 220.0, Range::ge_le(10.0, 3200.0)),
        flank_roughness_rz_um: s.f64_or("flank_roughness_rz_um", 3.0, Range::ge_le(0.1, 40.0)),
        root_roughness_rz_um: s.f64_or("root_roughness_rz_um", 10.0, Range::ge_le(0.1, 40.0)),
        accuracy_grades: [
            s.u32_or("accuracy_grade_sun", 6, 1, 12),
            s.u32_or("accuracy_grade_planet", 6, 1, 12),
            s.u32_or("accuracy_grade_ring", 7, 1, 12),
        ],
        tip_relief_um: s.f64_opt("tip_relief_um", Range::ge_le(0.0, 500.0)),
        misalignment_um: s.f64_opt("misalignment_um", Range::ge_le(0.0, 500.0)),
        beyond_endurance: match s.choice("beyond_endurance", &["descending", "flat"], Some("descending")) {
            Some("flat") => BeyondEndurance::Flat,
            _ => BeyondEndurance::Descending,
        },
        idler_bending_factor: s.f64_or(
            "idler_bending_factor",
            crate::units::IDLER_BENDING_FACTOR,
            Range::ge_le(0.5, 1.0),
        ),
        planetary_k_v: match s.choice("planetary_k_v", &["per_mesh", "larger_of_meshes"], Some("per_mesh")) {
            Some("larger_of_meshes") => PlanetaryKv::LargerOfMeshes,
            _ => PlanetaryKv::PerMesh,
        },
        overrides: read_overrides(&s.table("overrides")),
    };
    s.finish();
    Some(r)
}

pub(crate) fn read_overrides(s: &Section) -> std::collections::BTreeMap<StageScope, Overrides> {
    let mut out = std::collections::BTreeMap::new();
    // An absent table gives no override and no problem: its keys are not asked for (issue 14:
    // a sweep's variant re-reading [rating] asked for every symbol of every scope).
    if !s.present() {
        return out;
    }
    for scope in StageScope::ALL {
        let t = s.table(scope.key());
        if !t.present() {
            continue;
        }
        let mut f = Overrides::new();
        for k in scope.allowed() {
            if let Some(v) = t.f64_opt(k.as_str(), Range::ge_le(0.01, 10.0)) {
                f.insert(*k, v);
            }
        }
        t.finish();
        if !f.is_empty() {
            out.insert(scope, f);
        }
    }
    s.finish();
    out
}

pub(crate) fn read_basic_rack(s: &Section) -> BasicRack {
    let r = BasicRack {
        addendum_coefficient: s.f64_or("addendum_coefficient", 1.0, Range::ge_le(0.5, 1.5)),
        dedendum_coefficient: s.f64_or("dedendum_coefficient", 1.25, Range::ge_le(0.7, 2.0)),
        root_radius_coefficient: s.f64_or("root_radius_coefficient", 0.38, Range::ge_le(0.05, 1.0)),
    };
    if r.dedendum_coefficient <= r.addendum_coefficient {
        s.reader().problem(
            s.key("dedendum_coefficient"),
            s.raw("dedendum_coefficient"),
            format!(
                "must exceed {} = {} to leave tip clearance",
                s.key("addendum_coefficient"),
                r.addendum_coefficient
            ),
        );
    }
    s.finish();
    r
}

pub(crate) fn read_module_sizing(s: &Section) -> Option<ModuleSizing> {
    let sigma = s.f64_req("sigma_flim_mpa", Range::ge_le(50.0, 1000.0));
    let m = ModuleSizing {
        k_m: s.f64_or("k_m", 12.1, Range::ge_le(5.0, 20.0)),
        application_factor: s.f64_or("application_factor", 1.0, Range::ge_le(1.0, 4.0)),
        k_f_sigma: s.f64_or("k_f_sigma", 1.8, Range::ge_le(1.0, 4.0)),
        k_fp: s.f64_or("k_fp", 1.15, Range::ge_le(1.0, 3.0)),
        y_fa1: s.f64_opt("y_fa1", Range::gt_le(1.0, 5.0)),
        phi_d: s.f64_opt("phi_d", Range::ge_le(0.1, 3.0)),
        sigma_flim_mpa: sigma.unwrap_or(f64::NAN),
    };
    s.finish();
    sigma.map(|_| m)
}
