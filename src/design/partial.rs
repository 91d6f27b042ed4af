//! The sweep's re-read rule, written once: which top-level sections of a drivetrain design are
//! read together, so that a variant that edits some sections re-reads exactly those and the
//! sections read against them, and takes every other section from the base design.
//!
//! A section is read against another when its reading needs the other's values:
//! `load_cases` needs `vehicle` (`radius_in_treads` multiplies `vehicle.tread_m`), `rating`
//! needs `planetary` (K_γ's default follows the planet count), the time-domain set-up
//! (`simulation`, `terrain`, `control`, `manoeuvres`) is read as one, and `duty` names the load
//! cases and the manoeuvres and defaults to the rating's life. [`DEPENDS_ON`] states this and
//! [`Reread`] closes it over chains (a vehicle edit re-reads the load cases and so the duty).
//!
//! Three users share it: [`from_table_partial`] (which sections to read), [`variant_table`]
//! (which sections of the base table a variant must carry) and the sweep's stage reuse
//! (a stage whose inputs lie only in sections a variant does not re-read can be reused from the
//! base: ask [`Reread::section`] per section, or [`Reread::sections`]).

use std::path::Path;

use super::model::*;
use super::read::{
    motor_notes, read_basic_rack, read_coupling, read_device, read_duty, read_load_cases, read_materials, read_model,
    read_module_sizing, read_motor, read_planetary, read_rating, read_vehicle,
};
use super::reader::{Reader, Section};
use super::{manoeuvre, manufacturing};
use crate::error::DesignError;
use crate::finite::Finite;

/// Top-level sections of a drivetrain design in the order the reader visits them (the order of
/// problems and of the defaulted keys).
pub const TOP_SECTIONS: &[&str] = &[
    "design",
    "vehicle",
    "propulsion_motor",
    "steering_motor",
    "coupling",
    "model",
    // A root key, not a section: read against the time-domain sections it needs.
    "load_cases_from",
    "load_cases",
    "planetary",
    "basic_rack",
    "module_sizing",
    "materials",
    "rating",
    "clutch_1",
    "clutch_2",
    "brake_1",
    "simulation",
    "terrain",
    "control",
    "manoeuvres",
    "manufacturing",
    "scuffing",
    "efficiency",
    "duty",
];

/// The time-domain set-up: `design::manoeuvre::read` reads these four as one.
const SIMULATION_GROUP: &[&str] = &["simulation", "terrain", "control", "manoeuvres"];

/// Each section with the sections it is read against: it is re-read when any of them is.
pub const DEPENDS_ON: &[(&str, &[&str])] = &[
    // `radius_in_treads` is a multiple of `vehicle.tread_m`.
    ("load_cases", &["vehicle"]),
    // K_γ's default follows `planetary.planets` (AGMA 6123-B06 Table 5).
    ("rating", &["planetary"]),
    ("simulation", SIMULATION_GROUP),
    ("terrain", SIMULATION_GROUP),
    ("control", SIMULATION_GROUP),
    ("manoeuvres", SIMULATION_GROUP),
    // "simulation" needs the time-domain sections (`read::load_cases_from`).
    ("load_cases_from", SIMULATION_GROUP),
    // The duty names load cases and manoeuvres and defaults to `rating.life_h`.
    ("duty", &["load_cases", "rating", "simulation", "terrain", "control", "manoeuvres"]),
];

/// The top-level sections a variant re-reads: the ones it edits, with every section read
/// against them (closed over chains: `vehicle` → `load_cases` → `duty`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reread {
    /// Re-read or not, by [`TOP_SECTIONS`] index; names outside it are kept in `other`.
    known: [bool; TOP_SECTIONS.len()],
    other: Vec<String>,
}

impl Reread {
    /// The sections re-read when the top-level sections `changed` are edited (a name outside
    /// [`TOP_SECTIONS`] is kept as given and pulls nothing in).
    pub fn of<S: AsRef<str>>(changed: &[S]) -> Self {
        let mut r = Reread { known: [false; TOP_SECTIONS.len()], other: Vec::new() };
        for c in changed {
            match TOP_SECTIONS.iter().position(|s| *s == c.as_ref()) {
                Some(i) => r.known[i] = true,
                None => r.other.push(c.as_ref().to_string()),
            }
        }
        // Close over the dependencies; the chains are short, so a few passes suffice.
        loop {
            let mut grew = false;
            for (section, on) in DEPENDS_ON {
                let i = index(section);
                if !r.known[i] && on.iter().any(|o| r.known[index(o)]) {
                    r.known[i] = true;
                    grew = true;
                }
            }
            if !grew {
                return r;
            }
        }
    }

    /// Whether the top-level section `name` is re-read.
    pub fn section(&self, name: &str) -> bool {
        match TOP_SECTIONS.iter().position(|s| *s == name) {
            Some(i) => self.known[i],
            None => self.other.iter().any(|o| o == name),
        }
    }

    /// Whether a dotted key (`load_cases[2].radius_m`, a defaulted entry `rating.life_h = 10000`)
    /// lies in a re-read section.
    pub fn key(&self, dotted: &str) -> bool {
        self.section(dotted.split(['.', '[', ' ']).next().unwrap_or(""))
    }

    /// The re-read sections of [`TOP_SECTIONS`], in its order.
    pub fn sections(&self) -> impl Iterator<Item = &'static str> + '_ {
        TOP_SECTIONS.iter().zip(self.known).filter(|(_, on)| *on).map(|(s, _)| *s)
    }

    /// Whether any of `names` is re-read.
    pub fn any(&self, names: &[&str]) -> bool {
        names.iter().any(|n| self.section(n))
    }
}

fn index(section: &str) -> usize {
    // DEPENDS_ON names only sections of TOP_SECTIONS (a test checks it).
    TOP_SECTIONS.iter().position(|s| *s == section).unwrap_or(0)
}

/// The part of the base table that a variant re-reading `reread` must hold for
/// [`from_table_partial`]: exactly its re-read sections. Cloning this part rather than the
/// whole file is what a variant costs before it is read.
pub fn variant_table(base: &toml::Table, reread: &Reread) -> toml::Table {
    base.iter().filter(|(k, _)| reread.section(k)).map(|(k, v)| (k.clone(), v.clone())).collect()
}

/// Re-reads only the top-level sections named in `changed`, with the sections read against
/// them ([`Reread`]), and takes every other section from `base`, a design read from the same
/// file. The what-if sweep uses it: a variant differs from the base only where it varies, and
/// the base was validated whole. Unknown keys are not looked for here (the sweep checks its
/// keys once, against the whole file).
pub fn from_table_partial(
    path: &str,
    table: &toml::Table,
    base_dir: &Path,
    base: &Design,
    changed: &[String],
) -> Result<Design, DesignError> {
    reread_into(path, table, base_dir, base, changed, base.clone())
}

/// [`from_table_partial`] into `d`, a design that equals `base` in every section `changed`
/// does not re-read: an earlier result of it, which a sweep's worker keeps from one variant to
/// the next instead of cloning the base for each (issue 14). Every re-read section is read
/// whole into `d`, so nothing of the earlier variant's is left in a design returned; on an
/// error `d` is dropped.
pub fn reread_into(
    path: &str,
    table: &toml::Table,
    base_dir: &Path,
    base: &Design,
    changed: &[String],
    mut d: Design,
) -> Result<Design, DesignError> {
    let again = Reread::of(changed);
    let reader = Reader::with_base(base_dir);
    let root = reader.section("", Some(table));
    let ok = reread(&root, &again, &mut d);
    let (problems, defaulted) = reader.into_parts();
    // The re-read sections' defaults replace theirs in the base's list, in file order.
    if !crate::quiet::quiet() {
        let mut all: Vec<String> = base.defaulted.iter().filter(|k| !again.key(k)).cloned().collect();
        all.extend(defaulted);
        let order = |k: &String| TOP_SECTIONS.iter().position(|s| k.starts_with(s)).unwrap_or(usize::MAX);
        all.sort_by_key(order);
        d.defaulted = all;
    }
    if ok && problems.is_empty() { Ok(d) } else { Err(DesignError::Invalid { path: path.to_string(), problems }) }
}

/// Reads the sections `again` names into `d`, in the full reader's order; false when one of
/// them does not read (its problems are filed).
fn reread(root: &Section, again: &Reread, d: &mut Design) -> bool {
    let has = |s: &str| again.section(s);
    let mut ok = true;
    let mut take = |x: Option<()>| ok &= x.is_some();
    if has("design") {
        let meta = root.table("design");
        d.name = meta.string_or("name", "unnamed design");
        d.description = meta.string_or("description", "");
        meta.choice("kind", KINDS, Some("drivetrain"));
        meta.finish();
    }
    if has("vehicle") {
        take(read_vehicle(&root.table("vehicle")).map(|v| d.vehicle = v));
    }
    if has("propulsion_motor") {
        take(read_motor(&root.table("propulsion_motor")).map(|m| d.propulsion_motor = m));
    }
    if has("steering_motor") {
        take(read_motor(&root.table("steering_motor")).map(|m| d.steering_motor = m));
    }
    if has("coupling") {
        take(read_coupling(&root.table("coupling")).map(|c| d.coupling = c));
    }
    if has("model") {
        d.model = read_model(&root.table("model"));
    }
    if has("load_cases") {
        take(read_load_cases(root, Some(&d.vehicle)).map(|l| d.load_cases = l));
    }
    if has("planetary") {
        take(read_planetary(&root.table("planetary")).map(|p| d.planetary = p));
    }
    if has("basic_rack") {
        d.basic_rack = read_basic_rack(&root.table("basic_rack"));
    }
    if has("module_sizing") {
        take(read_module_sizing(&root.table("module_sizing")).map(|m| d.module_sizing = m));
    }
    if has("materials") {
        take(read_materials(&root.table("materials")).map(|m| d.materials = m));
    }
    if has("rating") {
        take(read_rating(&root.table("rating"), d.planetary.planets).map(|r| d.rating = r));
    }
    for (name, dev) in [("clutch_1", Device::Clutch1), ("clutch_2", Device::Clutch2), ("brake_1", Device::Brake1)] {
        if has(name) {
            let slot = match dev {
                Device::Clutch1 => &mut d.clutch_1,
                Device::Clutch2 => &mut d.clutch_2,
                _ => &mut d.brake_1,
            };
            take(read_device(&root.table(name), dev).map(|x| *slot = x));
        }
    }
    if again.any(SIMULATION_GROUP) {
        take(manoeuvre::read(root).map(|s| d.simulation = s));
    }
    if has("load_cases_from") {
        // Not re-read before: a sweep of it kept the base's value in every variant (review-14).
        let from = root.choice("load_cases_from", &["file", "simulation"], Some("file"));
        d.load_cases_from = super::read::load_cases_from(root, from, d.simulation.is_none());
    }
    if has("manufacturing") {
        d.manufacturing = manufacturing::read(&root.table("manufacturing"), &["sun", "planet", "ring"]);
    }
    if has("scuffing") {
        d.scuffing = super::scuffing::read(&root.table("scuffing"));
    }
    if has("efficiency") {
        d.efficiency = super::efficiency::read(&root.table("efficiency"));
    }
    if has("duty") {
        take(read_duty(root, &d.load_cases, &d.rating, d.simulation.as_ref()).map(|x| d.duty = x));
    }
    if has("propulsion_motor") || has("steering_motor") {
        d.notes = [("propulsion_motor", &d.propulsion_motor), ("steering_motor", &d.steering_motor)]
            .iter()
            .flat_map(|(n, m)| motor_notes(n, m))
            .collect();
    }
    ok
}

// The sections a sweep varies most, checked without the serde walk (issue 14: the walk of
// [rating], [duty] and [materials] was 3 k instructions of a `rating.life_h` × `materials.sun`
// variant), as the crate's other results are (`crate::finite::Finite`): every field named, so
// that a field added fails to compile until it is checked or said to hold no number (counts,
// texts and choices hold none). `reread_is_finite` reads them for a variant's re-read
// sections, and any serde first walk of a design (the base's, once a sweep; an analysis's
// outside one) through `crate::finite::audited`.

/// `[planetary]`: every number.
impl Finite for PlanetarySpec {
    fn is_finite(&self) -> bool {
        let PlanetarySpec {
            target_ratio,
            ratio_tolerance_pct,
            planets: _,
            planets_max: _,
            teeth: _,
            min_sun_teeth: _,
            max_sun_teeth: _,
            max_ring_reference_diameter_mm,
            min_planet_tip_gap_mm,
            normal_module_mm,
            module_series: _,
            helix_angle_deg,
            center_distance_mm,
            max_helix_angle_deg,
            normal_pressure_angle_deg,
            profile_shift_sun,
            profile_shift_planet,
            profile_shift_ring,
            max_profile_shift,
            face_width_sun_mm,
            face_width_planet_mm,
            face_width_ring_mm,
            ring_tip: _,
            ring_cutter_teeth: _,
            ring_cutter_shift,
            ring_cutter_tip_radius_coefficient,
            ring_tooth_form_rack: _,
            min_tip_thickness_modules,
            spacing: _,
            concentricity_tolerance_mm,
            search_objective: _,
            phasing_preference: _,
            ring_diameter_target,
        } = self;
        let given = [
            *max_ring_reference_diameter_mm,
            *normal_module_mm,
            *helix_angle_deg,
            *center_distance_mm,
            *profile_shift_sun,
            *profile_shift_ring,
            *face_width_sun_mm,
            *face_width_planet_mm,
            *face_width_ring_mm,
            *ring_cutter_tip_radius_coefficient,
            ring_diameter_target.map(|t| {
                let RingDiameterTarget { diameter_mm, kind: _ } = t;
                diameter_mm
            }),
        ];
        [
            target_ratio,
            ratio_tolerance_pct,
            min_planet_tip_gap_mm,
            max_helix_angle_deg,
            normal_pressure_angle_deg,
            profile_shift_planet,
            max_profile_shift,
            ring_cutter_shift,
            min_tip_thickness_modules,
            concentricity_tolerance_mm,
        ]
        .iter()
        .all(|v| v.is_finite())
            && given.iter().all(|v| v.is_none_or(f64::is_finite))
    }
}

/// `[materials]`: the three materials' numbers.
impl Finite for MaterialChoice {
    fn is_finite(&self) -> bool {
        let MaterialChoice { sun, planet, ring, quality: _ } = self;
        [sun, planet, ring].iter().all(|m| {
            let crate::standards::gear_materials::Material {
                name: _,
                treatment: _,
                iso_class: _,
                hardness: _,
                surface_hardness_hv,
                core_hardness_hb,
                yield_strength_mpa,
                sigma_hlim_mpa,
                sigma_flim_mpa,
                young_modulus_mpa,
                poisson_ratio,
                density_kg_m3,
                source: _,
            } = m;
            [
                *surface_hardness_hv,
                *core_hardness_hb,
                *yield_strength_mpa,
                *young_modulus_mpa,
                *poisson_ratio,
                *density_kg_m3,
            ]
            .iter()
            .chain(sigma_hlim_mpa)
            .chain(sigma_flim_mpa)
            .all(|v| v.is_finite())
        })
    }
}

/// `[rating]`: every number, the overrides' values among them.
impl Finite for RatingSettings {
    fn is_finite(&self) -> bool {
        let RatingSettings {
            life_h,
            application_factor,
            load_sharing_factor,
            min_safety_contact,
            min_safety_bending,
            lubricant_viscosity_40c_mm2_s,
            flank_roughness_rz_um,
            root_roughness_rz_um,
            accuracy_grades: _,
            tip_relief_um,
            misalignment_um,
            beyond_endurance: _,
            idler_bending_factor,
            planetary_k_v: _,
            overrides,
        } = self;
        [
            life_h,
            application_factor,
            load_sharing_factor,
            min_safety_contact,
            min_safety_bending,
            lubricant_viscosity_40c_mm2_s,
            flank_roughness_rz_um,
            root_roughness_rz_um,
            idler_bending_factor,
        ]
        .iter()
        .all(|v| v.is_finite())
            && tip_relief_um.is_none_or(f64::is_finite)
            && misalignment_um.is_none_or(f64::is_finite)
            && overrides.values().all(|o| o.values().all(|v| v.is_finite()))
    }
}

/// `[duty]`: its settings' numbers and every share's hours.
impl Finite for super::duty::StageDuty {
    fn is_finite(&self) -> bool {
        let super::duty::StageDuty { settings, shares, unloaded_h, from_life_shares: _ } = self;
        let super::duty::DutySettings { life_h, application_factor, sn_curve: _, beyond_endurance: _, pitting: _ } =
            settings;
        life_h.is_finite()
            && application_factor.is_finite()
            && unloaded_h.is_finite()
            && shares.iter().all(|s| {
                let super::duty::DutyShare { load_case: _, of: _, hours, given_as: _ } = s;
                hours.is_finite()
            })
    }
}

/// Whether every number of the sections `again` re-reads is finite in `d`, a design that
/// [`from_table_partial`] made from a base (issue 14: the sweep's audit walks the base once and,
/// for each variant, only what the variant re-read). Each section names the fields `reread`
/// writes; every field of [`Design`] is named here, so that a field added fails to compile
/// until it is placed. A name outside [`TOP_SECTIONS`] re-reads nothing.
pub fn reread_is_finite(d: &Design, again: &Reread) -> bool {
    use crate::finite::walk_is_finite as walk;
    let Design {
        name: _,
        description: _,
        vehicle,
        propulsion_motor,
        steering_motor,
        coupling,
        model,
        load_cases,
        planetary,
        basic_rack,
        module_sizing,
        materials,
        rating,
        clutch_1,
        clutch_2,
        brake_1,
        simulation,
        load_cases_from: _,
        duty,
        manufacturing,
        scuffing,
        efficiency,
        defaulted: _,
        notes: _,
    } = d;
    again.sections().all(|s| match s {
        "design" => true,
        "vehicle" => walk(vehicle),
        "propulsion_motor" => walk(propulsion_motor),
        "steering_motor" => walk(steering_motor),
        "coupling" => walk(coupling),
        "model" => walk(model),
        "load_cases" => walk(load_cases),
        // A choice of two, no number (the field is named `load_cases_from: _` above).
        "load_cases_from" => true,
        "planetary" => planetary.is_finite(),
        "basic_rack" => walk(basic_rack),
        "module_sizing" => walk(module_sizing),
        "materials" => materials.is_finite(),
        "rating" => rating.is_finite(),
        "clutch_1" => walk(clutch_1),
        "clutch_2" => walk(clutch_2),
        "brake_1" => walk(brake_1),
        "simulation" | "terrain" | "control" | "manoeuvres" => walk(simulation),
        "manufacturing" => walk(manufacturing),
        "scuffing" => walk(scuffing),
        "efficiency" => walk(efficiency),
        "duty" => duty.is_finite(),
        // A section added to TOP_SECTIONS and not placed here is walked whole.
        _ => walk(d),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_section_s_own_finiteness_check_is_the_serde_walk_s() {
        // The Finite impls of [planetary], [materials], [rating] and [duty] replace the serde
        // walk of their sections in the sweep's audit: on the study's design they, the serde
        // form (`serde_form_is_finite`, every field as the JSON has it) and the first walk
        // (which reads them through `audited`) all say finite, and with a NaN or an infinity
        // put in any one number all three say not.
        use crate::finite::{serde_form_is_finite, walk_is_finite as walk};
        let text = include_str!("../../designs/ngw-study.toml");
        let d = crate::design::parse("designs/ngw-study.toml", text).unwrap();
        type Poke = fn(&mut Design);
        const NAN: f64 = f64::NAN;
        let pokes: &[(&str, Poke)] = &[
            ("planetary", |d| d.planetary.target_ratio = NAN),
            ("planetary", |d| d.planetary.ratio_tolerance_pct = NAN),
            ("planetary", |d| d.planetary.max_ring_reference_diameter_mm = Some(NAN)),
            ("planetary", |d| d.planetary.min_planet_tip_gap_mm = NAN),
            ("planetary", |d| d.planetary.normal_module_mm = Some(NAN)),
            ("planetary", |d| d.planetary.helix_angle_deg = Some(f64::INFINITY)),
            ("planetary", |d| d.planetary.center_distance_mm = Some(NAN)),
            ("planetary", |d| d.planetary.max_helix_angle_deg = NAN),
            ("planetary", |d| d.planetary.normal_pressure_angle_deg = NAN),
            ("planetary", |d| d.planetary.profile_shift_sun = Some(NAN)),
            ("planetary", |d| d.planetary.profile_shift_planet = NAN),
            ("planetary", |d| d.planetary.profile_shift_ring = Some(NAN)),
            ("planetary", |d| d.planetary.max_profile_shift = NAN),
            ("planetary", |d| d.planetary.face_width_sun_mm = Some(NAN)),
            ("planetary", |d| d.planetary.face_width_planet_mm = Some(NAN)),
            ("planetary", |d| d.planetary.face_width_ring_mm = Some(NAN)),
            ("planetary", |d| d.planetary.ring_cutter_shift = NAN),
            ("planetary", |d| d.planetary.ring_cutter_tip_radius_coefficient = Some(NAN)),
            ("planetary", |d| d.planetary.min_tip_thickness_modules = NAN),
            ("planetary", |d| d.planetary.concentricity_tolerance_mm = NAN),
            ("planetary", |d| {
                d.planetary.ring_diameter_target =
                    Some(RingDiameterTarget { diameter_mm: NAN, kind: RingDiameterKind::Root })
            }),
            ("materials", |d| d.materials.sun.surface_hardness_hv = NAN),
            ("materials", |d| d.materials.planet.core_hardness_hb = NAN),
            ("materials", |d| d.materials.ring.yield_strength_mpa = NAN),
            ("materials", |d| d.materials.sun.sigma_hlim_mpa[2] = NAN),
            ("materials", |d| d.materials.ring.sigma_flim_mpa[1] = NAN),
            ("materials", |d| d.materials.planet.young_modulus_mpa = NAN),
            ("materials", |d| d.materials.sun.poisson_ratio = NAN),
            ("materials", |d| d.materials.ring.density_kg_m3 = f64::NEG_INFINITY),
            ("rating", |d| d.rating.life_h = NAN),
            ("rating", |d| d.rating.application_factor = NAN),
            ("rating", |d| d.rating.load_sharing_factor = NAN),
            ("rating", |d| d.rating.min_safety_contact = NAN),
            ("rating", |d| d.rating.min_safety_bending = NAN),
            ("rating", |d| d.rating.lubricant_viscosity_40c_mm2_s = NAN),
            ("rating", |d| d.rating.flank_roughness_rz_um = NAN),
            ("rating", |d| d.rating.root_roughness_rz_um = NAN),
            ("rating", |d| d.rating.tip_relief_um = Some(NAN)),
            ("rating", |d| d.rating.misalignment_um = Some(NAN)),
            ("rating", |d| d.rating.idler_bending_factor = NAN),
            ("rating", |d| {
                let scope = StageScope::ALL[1];
                d.rating.overrides.entry(scope).or_default().insert(scope.allowed()[0], NAN);
            }),
            ("duty", |d| d.duty.settings.life_h = NAN),
            ("duty", |d| d.duty.settings.application_factor = NAN),
            ("duty", |d| d.duty.unloaded_h = NAN),
            ("duty", |d| d.duty.shares[1].hours = NAN),
        ];
        let own = |d: &Design, section: &str| match section {
            "planetary" => d.planetary.is_finite(),
            "materials" => d.materials.is_finite(),
            "rating" => d.rating.is_finite(),
            _ => d.duty.is_finite(),
        };
        let serde = |d: &Design, section: &str| match section {
            "planetary" => serde_form_is_finite(&d.planetary),
            "materials" => serde_form_is_finite(&d.materials),
            "rating" => serde_form_is_finite(&d.rating),
            _ => serde_form_is_finite(&d.duty),
        };
        for section in ["planetary", "materials", "rating", "duty"] {
            assert_eq!((own(&d, section), serde(&d, section)), (true, true), "{section}");
        }
        assert!(walk(&d) && serde_form_is_finite(&d));
        for (i, (section, poke)) in pokes.iter().enumerate() {
            let mut bad = d.clone();
            poke(&mut bad);
            assert_eq!((own(&bad, section), serde(&bad, section)), (false, false), "{section}, poke {i}");
            assert!(!walk(&bad), "{section}, poke {i}: the first walk of the design");
            assert!(!reread_is_finite(&bad, &Reread::of(&[*section])), "{section}");
        }
    }

    fn names(r: &Reread) -> Vec<&'static str> {
        r.sections().collect()
    }

    #[test]
    fn dependencies_name_known_sections() {
        for (s, on) in DEPENDS_ON {
            assert!(TOP_SECTIONS.contains(s), "{s}");
            assert!(on.iter().all(|o| TOP_SECTIONS.contains(o)), "{s}");
        }
    }

    #[test]
    fn the_rule_closes_over_chains() {
        // The vehicle's tread scales the load cases' radii, and the duty names the load cases.
        assert_eq!(names(&Reread::of(&["vehicle"])), ["vehicle", "load_cases", "duty"]);
        // The planet count sets K_γ's default, and the duty defaults to the rating's life.
        assert_eq!(names(&Reread::of(&["planetary"])), ["planetary", "rating", "duty"]);
        // The time-domain set-up is read as one, the duty names its manoeuvres, and
        // load_cases_from = "simulation" needs the set-up.
        assert_eq!(
            names(&Reread::of(&["terrain"])),
            ["load_cases_from", "simulation", "terrain", "control", "manoeuvres", "duty"]
        );
        assert_eq!(names(&Reread::of(&["load_cases_from"])), ["load_cases_from"]);
        // Sections nothing is read against stay alone.
        assert_eq!(names(&Reread::of(&["clutch_2"])), ["clutch_2"]);
        assert_eq!(names(&Reread::of(&["manufacturing"])), ["manufacturing"]);
        assert_eq!(names(&Reread::of(&["duty"])), ["duty"]);
        let r = Reread::of(&["vehicle"]);
        assert!(r.key("load_cases[3].radius_m") && r.key("duty.life_h = 3000") && !r.key("rating.life_h"));
    }

    #[test]
    fn a_re_read_section_is_audited_and_the_others_are_the_base_s() {
        // A NaN in a re-read section is found; one in a section the variant takes from the
        // base is not looked for (the base was walked whole once).
        let (_, base, _) = ngw();
        let again = Reread::of(&["rating"]);
        assert_eq!(names(&again), ["rating", "duty"]);
        assert!(reread_is_finite(&base, &again));
        let mut d = base.clone();
        d.rating.life_h = f64::NAN;
        assert!(!reread_is_finite(&d, &again));
        let mut d = base.clone();
        d.duty.unloaded_h = f64::INFINITY;
        assert!(!reread_is_finite(&d, &again));
        let mut d = base.clone();
        d.vehicle.mass_kg = f64::NAN;
        assert!(reread_is_finite(&d, &again), "the vehicle is the base's");
        assert!(!reread_is_finite(&d, &Reread::of(&["vehicle"])));
        let mut d = base.clone();
        d.load_cases[2].yaw_rate_rad_s = f64::NAN;
        assert!(!reread_is_finite(&d, &Reread::of(&["vehicle"])), "load_cases is read against the vehicle");
        assert!(reread_is_finite(&d, &Reread::of(&["load_cases_from"])), "load_cases_from holds no number");
        let mut d = base.clone();
        d.scuffing.oil_temperature_c = Some(f64::NAN);
        assert!(!reread_is_finite(&d, &Reread::of(&["scuffing"])));
    }

    fn ngw() -> (toml::Table, Design, std::path::PathBuf) {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
        let text = std::fs::read_to_string(dir.join("ngw.toml")).unwrap();
        let table: toml::Table = text.parse().unwrap();
        let base = super::super::from_table("designs/ngw.toml", &table, &dir).unwrap();
        (table, base, dir)
    }

    #[test]
    fn a_variant_of_load_cases_from_is_read_as_the_whole_file_reads_it() {
        // `load_cases_from` is a root key, not a section: a sweep of it kept the base's value in
        // every variant (review-14). designs/ngw.toml gives none (so "file") and has the
        // time-domain sections "simulation" needs.
        let (base_table, base, dir) = ngw();
        assert_eq!(base.load_cases_from, super::super::LoadCasesFrom::File);
        let changed = vec!["load_cases_from".to_string()];
        let mut whole_table = base_table.clone();
        whole_table.insert("load_cases_from".into(), toml::Value::String("simulation".into()));
        let whole = super::super::from_table("designs/ngw.toml", &whole_table, &dir).unwrap();
        assert_eq!(whole.load_cases_from, super::super::LoadCasesFrom::Simulation);
        let part_table = variant_table(&whole_table, &Reread::of(&changed));
        let part = from_table_partial("designs/ngw.toml", &part_table, &dir, &base, &changed).unwrap();
        assert_eq!(format!("{whole:?}"), format!("{part:?}"));
        // designs/ngw-study.toml has no [simulation]: both reads refuse "simulation" by its key.
        let text = std::fs::read_to_string(dir.join("ngw-study.toml")).unwrap();
        let study_table: toml::Table = text.parse().unwrap();
        let study = super::super::from_table("designs/ngw-study.toml", &study_table, &dir).unwrap();
        let mut t = study_table.clone();
        t.insert("load_cases_from".into(), toml::Value::String("simulation".into()));
        let whole = super::super::from_table("designs/ngw-study.toml", &t, &dir).unwrap_err().to_string();
        let part_table = variant_table(&t, &Reread::of(&changed));
        let part =
            from_table_partial("designs/ngw-study.toml", &part_table, &dir, &study, &changed).unwrap_err().to_string();
        for e in [&whole, &part] {
            assert!(e.contains("load_cases_from") && e.contains("needs the [simulation]"), "{e}");
        }
    }

    #[test]
    fn every_section_re_read_from_its_variant_table_equals_a_whole_read() {
        // For each top-level section: change one value in it (or, for a section the file lacks,
        // add one), read the variant whole, and read it partially from only the sections the
        // rule names; both designs must be the same, field by field.
        let (base_table, base, dir) = ngw();
        let edits: &[(&str, &str, toml::Value)] = &[
            ("design", "name", toml::Value::String("renamed".into())),
            ("vehicle", "mass_kg", toml::Value::Float(2300.0)),
            ("propulsion_motor", "max_torque_nm", toml::Value::Float(160.0)),
            ("steering_motor", "max_speed_rpm", toml::Value::Float(9500.0)),
            ("coupling", "speed_match_tolerance_pct", toml::Value::Float(3.0)),
            ("model", "steering_resistance_b", toml::Value::Float(0.2)),
            ("planetary", "planets", toml::Value::Integer(4)),
            ("basic_rack", "root_radius_coefficient", toml::Value::Float(0.3)),
            ("module_sizing", "k_m", toml::Value::Float(12.5)),
            ("materials", "quality", toml::Value::String("ME".into())),
            ("rating", "life_h", toml::Value::Float(4000.0)),
            ("clutch_1", "service_factor", toml::Value::Float(1.2)),
            ("clutch_2", "service_factor", toml::Value::Float(1.3)),
            ("brake_1", "service_factor", toml::Value::Float(1.4)),
            ("simulation", "step_s", toml::Value::Float(0.001)),
            ("terrain", "friction_coefficient", toml::Value::Float(0.8)),
            ("control", "slip_desired", toml::Value::Float(0.2)),
            ("manufacturing", "center_distance_tolerance", toml::Value::String("js7".into())),
            // Not re-read before (a sweep of either kept the base's value).
            ("scuffing", "fzg_load_stage", toml::Value::Integer(13)),
            ("efficiency", "friction_coefficient", toml::Value::Float(0.06)),
        ];
        for (section, key, value) in edits {
            let mut whole_table = base_table.clone();
            let t = whole_table.entry(section.to_string()).or_insert_with(|| toml::Value::Table(Default::default()));
            let mut applied = false;
            if let Some(t) = t.as_table_mut()
                && (t.contains_key(*key) || !base_table.contains_key(*section))
            {
                t.insert(key.to_string(), value.clone());
                applied = true;
            }
            assert!(applied, "{section}.{key} is not in designs/ngw.toml");
            let whole = super::super::from_table("designs/ngw.toml", &whole_table, &dir);
            let changed = vec![section.to_string()];
            let part_table = variant_table(&whole_table, &Reread::of(&changed));
            let part = from_table_partial("designs/ngw.toml", &part_table, &dir, &base, &changed);
            match (whole, part) {
                (Ok(w), Ok(p)) => {
                    assert_ne!(format!("{w:?}"), format!("{base:?}"), "{section}.{key} changed nothing");
                    assert_eq!(format!("{w:?}"), format!("{p:?}"), "{section}.{key}");
                }
                (w, p) => panic!("{section}.{key}: whole {:?}, partial {:?}", w.err(), p.err()),
            }
        }
    }
}
