//! The analysis of a planetary stage of its own (`[design] kind = "planetary_stage"`): the NGW
//! gear set built and checked as in the drivetrain (ISO 21771 geometry, assembly, clearances,
//! interference), its member speeds and torques from the input member and the held one (Willis:
//! n_s + k n_r = (1 + k) n_c, torques 1 : k : −(1 + k), k = z_r / z_s), and both meshes rated
//! by the drivetrain's ISO 6336:2006 method B code (`rate_point` of [`crate::rating::planetary`]).

use serde::Serialize;

use crate::check::{Check, safety_text};
use crate::design::stage::{Member, StageDesign};
use crate::gears::kinematics;
use crate::gears::stage::{ConditionKind, FaceWidths, GearSet, build};
use crate::rating::planetary::{Governing, KGammaNote, RatingRow, StageContext, governing_rows, rate_point};

/// The stage's analysis.
#[derive(Debug, Clone, Serialize)]
pub struct StageAnalysis {
    /// The design.
    pub design: StageDesign,
    /// The gear set, when it can be built.
    pub gear_set: Option<GearSet>,
    /// Member speeds (absolute and relative to the carrier), 1/min.
    pub speeds: Option<kinematics::Speeds>,
    /// Member torques (sun, ring, carrier), N·m, signed 1 : k : −(1 + k).
    pub torques_nm: [f64; 3],
    /// Every gear of both meshes.
    pub rows: Vec<RatingRow>,
    /// The lowest safeties per mesh and gear.
    pub governing: Vec<Governing>,
    /// Every check.
    pub checks: Vec<Check>,
    /// Notes of the geometry and the rating.
    pub notes: Vec<crate::check::Note>,
    /// Life over the input member's load spectrum (`[duty]`), when given.
    pub life: Option<crate::duty::DutyResult>,
    /// Drawing data of sun, planet and ring and both meshes' backlash, when the set is built.
    pub drawings: Option<crate::gears::measurement::Drawings>,
    /// Mesh power loss of both meshes of every planet and the stage's efficiency at the load.
    pub efficiency: Option<crate::rating::efficiency::Efficiency>,
    /// Scuffing of both meshes (ISO/TS 6336-20/-21:2017); None without a gear set.
    pub scuffing: Option<crate::rating::scuffing::ScuffingSummary>,
}

impl StageAnalysis {
    /// Whether every check passes.
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }

    /// A stage that is not rated: its checks say why (no gear set, or one that cannot be
    /// assembled); the set's geometry, when built, is kept for the report.
    fn unrated(
        design: StageDesign,
        gear_set: Option<GearSet>,
        checks: Vec<Check>,
        notes: Vec<crate::check::Note>,
    ) -> Self {
        StageAnalysis {
            design,
            gear_set,
            speeds: None,
            torques_nm: [0.0; 3],
            rows: Vec::new(),
            governing: Vec::new(),
            checks,
            notes,
            life: None,
            drawings: None,
            efficiency: None,
            scuffing: None,
        }
    }
}

/// Sun and ring speeds (1/min) of a stage whose `held` member stands while `input` turns at
/// `n_in`, by the Willis equation n_s + k n_r = (1 + k) n_c.
pub(crate) fn member_speeds(k: f64, input: Member, held: Member, n_in: f64) -> (f64, f64) {
    match (held, input) {
        (Member::Ring, Member::Sun) => (n_in, 0.0),
        (Member::Ring, _) => ((1.0 + k) * n_in, 0.0), // carrier drives
        (Member::Sun, Member::Ring) => (0.0, n_in),
        (Member::Sun, _) => (0.0, (1.0 + k) * n_in / k), // carrier drives
        (Member::Carrier, Member::Sun) => (n_in, -n_in / k),
        (Member::Carrier, _) => (-k * n_in, n_in), // ring drives
    }
}

/// The sun torque (magnitude) for `t_in` on the input member: T_s : T_r : T_c = 1 : k : −(1 + k).
pub fn sun_torque_nm(k: f64, input: Member, t_in: f64) -> f64 {
    match input {
        Member::Sun => t_in,
        Member::Ring => t_in / k,
        Member::Carrier => t_in / (1.0 + k),
    }
}

/// Analyses a planetary-stage design: the gear set built and checked, then (when it can be
/// assembled) the load point rated, scuffing, the rim, the life over the duty, the drawings
/// and the efficiency, each a step below.
pub fn analyse_stage(d: StageDesign) -> StageAnalysis {
    let mut checks = Vec::new();
    let mut notes: Vec<crate::check::Note> = Vec::new();
    let (t, g) = match built_set(&d, &mut checks, &mut notes) {
        Built::Rateable(t, g) => (t, *g),
        Built::Unrated(g) => return StageAnalysis::unrated(d, g.map(|g| *g), checks, notes),
    };
    let k = f64::from(t.ring) / f64::from(t.sun);
    let l = d.load;
    let (n_s, n_r) = member_speeds(k, l.input_member, l.held_member, l.input_speed_rpm);
    let sp = kinematics::speeds(t, n_s, n_r);
    let t_s = sun_torque_nm(k, l.input_member, l.input_torque_nm);
    let ctx = StageContext {
        rating: &d.rating,
        materials: &d.materials,
        basic_rack: &d.basic_rack,
        planetary: &d.planetary,
        gears: d.gears,
    };
    let (rows, rating_notes, resonance) = rate_point(ctx, &g, t_s, &sp, d.rating.life_h, "load", None);
    notes.extend(rating_notes);
    notes.extend(KGammaNote::of(d.rating.load_sharing_factor, g.planets).map(|k| k.note()));
    checks.extend(resonance.iter().map(|m| m.check()));
    let governing = governing_rows(&rows);
    let scuffing = scuffing_checked(&d, &g, &rows, &mut checks, &mut notes);
    let min = (d.rating.min_safety_contact, d.rating.min_safety_bending);
    checks.extend(governing.iter().flat_map(|gv| governing_checks(gv, min, false)));
    if let Some(c) = ring_rim_check(&d, &g) {
        if !c.pass {
            notes.push(thin_rim_note(&c));
        }
        checks.push(c);
    }
    let torques_nm = [t_s, k * t_s, -(1.0 + k) * t_s];
    let life = d.duty.as_ref().map(|duty| duty_life(&d, ctx, &g, k, duty));
    if let Some(r) = &life {
        checks.extend(crate::duty::checks(r));
    }
    let drawings = drawings_checked(&d, &g, &mut checks, &mut notes);
    let efficiency = efficiency_at_load(&d, &g, &sp, t_s);
    notes.extend(crate::check::info_notes(&efficiency.notes));
    StageAnalysis {
        design: d,
        gear_set: Some(g),
        speeds: Some(sp),
        torques_nm,
        rows,
        governing,
        checks,
        notes,
        life,
        drawings: Some(drawings),
        efficiency: Some(efficiency),
        scuffing: Some(scuffing),
    }
}

/// What [`built_set`] gives.
enum Built {
    /// The teeth and a set that can be rated.
    Rateable(crate::design::Teeth, Box<GearSet>),
    /// Not rated: the set when it was built.
    Unrated(Option<Box<GearSet>>),
}

/// The gear set of the design with its checks: rateable, or unrated with the set (when built)
/// when it cannot be rated (a missing input, a set that cannot be built or assembled, a bore
/// beyond a root circle), its checks saying why.
fn built_set(d: &StageDesign, checks: &mut Vec<Check>, notes: &mut Vec<crate::check::Note>) -> Built {
    let p = &d.planetary;
    let (Some(t), Some(m_n), Some(b_s), Some(b_p), Some(b_r)) =
        (p.teeth, p.normal_module_mm, p.face_width_sun_mm, p.face_width_planet_mm, p.face_width_ring_mm)
    else {
        // The reader requires all of them; an analysis without them has nothing to rate.
        checks.push(Check {
            name: "gear set: built".into(),
            pass: false,
            detail: "teeth, module or face widths missing".into(),
        });
        return Built::Unrated(None);
    };
    let widths = FaceWidths { sun_mm: b_s, planet_mm: b_p, ring_mm: b_r };
    let g = match build(p, &d.basic_rack, t, p.planets, m_n, widths) {
        Ok(g) => g,
        Err(why) => {
            checks.push(Check { name: "gear set: built".into(), pass: false, detail: why.to_string() });
            return Built::Unrated(None);
        }
    };
    // A bore at or beyond its gear's root circle leaves no rim under the teeth: a failed check
    // naming the key, its value and d_f, and nothing is rated (the masses would not be physical).
    let bores: Vec<String> = [("sun.bore_diameter_mm", &g.sun.cut, 0), ("planet.bore_diameter_mm", &g.planet.cut, 1)]
        .iter()
        .filter_map(|(key, cut, k)| crate::gears::body::bore_problem(key, cut, d.gears[*k].blank.bore_diameter_mm))
        .collect();
    for b in &bores {
        checks.push(Check { name: "gear blank: bore inside the root circle".into(), pass: false, detail: b.clone() });
    }
    let blocking = g.blocking_failure().cloned();
    checks.push(Check {
        name: "gear set: built".into(),
        pass: blocking.is_none(),
        detail: match &blocking {
            Some(b) => {
                crate::detail!("cannot be assembled: the {} condition fails ({}); not rated or drawn", b.name, b.detail)
            }
            None => crate::detail!("{}/{}/{}, {} planets", t.sun, t.planet, t.ring, g.planets),
        },
    });
    for c in &g.conditions {
        // The ratio condition compares with the target the design did not state: skipped.
        if c.kind == ConditionKind::Ratio {
            continue;
        }
        checks.push(c.within("gear set"));
    }
    notes.extend(crate::check::info_notes(&g.notes));
    if blocking.is_some() || !bores.is_empty() {
        // Planets that collide or meshes without a common centre distance: the geometry is shown,
        // nothing is rated, drawn or costed as if the stage could be assembled.
        return Built::Unrated(Some(Box::new(g)));
    }
    Built::Rateable(t, Box::new(g))
}

/// Scuffing of both meshes at the rated rows, with its checks and notes.
fn scuffing_checked(
    d: &StageDesign,
    g: &GearSet,
    rows: &[RatingRow],
    checks: &mut Vec<Check>,
    notes: &mut Vec<crate::check::Note>,
) -> crate::rating::scuffing::ScuffingSummary {
    let eff = d.efficiency.inputs(d.rating.lubricant_viscosity_40c_mm2_s, d.rating.flank_roughness_rz_um).0;
    let s = stage_scuffing(
        &d.scuffing,
        &d.materials,
        g,
        rows,
        d.rating.lubricant_viscosity_40c_mm2_s,
        eff.flank_roughness_ra_um,
        d.rating.flank_roughness_rz_um,
    );
    for (name, pass, detail) in crate::rating::scuffing::checks(&s) {
        checks.push(Check { name: crate::detail!("{name}"), pass, detail: crate::detail!("{detail}") });
    }
    notes.extend(s.notes.iter().cloned());
    s
}

/// The contact and the bending check of one gear's governing row against `min` (S_Hmin,
/// S_Fmin); `with_case` names the load case and side in the detail (the drivetrain has many,
/// a stage of its own one). Shared by the drivetrain and the planetary-stage pipelines.
pub(crate) fn governing_checks(gv: &Governing, min: (f64, f64), with_case: bool) -> [Check; 2] {
    let mesh = gv.mesh.label();
    let case = |c: &str| if with_case { crate::detail!("{c}; ") } else { String::new() };
    [
        Check {
            name: crate::detail!("contact: {} in {mesh}", gv.gear),
            pass: gv.s_h >= min.0,
            detail: crate::detail!(
                "{} ({}σ_H = {:.1}, σ_HP = {:.1} N/mm²)",
                safety_text("S_H", gv.s_h, min.0, 3),
                case(&gv.s_h_case),
                gv.sigma_h_mpa,
                gv.sigma_hp_mpa
            ),
        },
        Check {
            name: crate::detail!("bending: {} in {mesh}", gv.gear),
            pass: gv.s_f >= min.1,
            detail: crate::detail!(
                "{} ({}σ_F = {:.1}, σ_FP = {:.1} N/mm²)",
                safety_text("S_F", gv.s_f, min.1, 3),
                case(&gv.s_f_case),
                gv.sigma_f_mpa,
                gv.sigma_fp_mpa
            ),
        },
    ]
}

/// The warning of a ring rim thinner than 3.5 m_n (its check failed).
fn thin_rim_note(c: &Check) -> crate::check::Note {
    crate::check::Note::warning(crate::detail!(
        "thin ring rim: {}; ISO 6336-3:2006 has no rim factor Y_B, so its root stress does not include the rim's bending: rate this ring by another method (e.g. ISO 6336-3:2019 Y_B or a finite-element analysis)",
        c.detail
    ))
    .citing("ISO 6336-3:2006 (no rim factor Y_B)")
}

/// Life over the input member's spectrum: each bin as the sun's torque and the members'
/// speeds, rated at its hours.
fn duty_life(
    d: &StageDesign,
    ctx: StageContext,
    g: &GearSet,
    k: f64,
    duty: &crate::design::duty::PairDuty,
) -> crate::duty::DutyResult {
    let l = d.load;
    let scale = duty.spectrum_h.map_or(1.0, |h| duty.settings.life_h / h);
    let points: Vec<crate::duty::stage::StagePoint> = duty
        .bins
        .iter()
        .map(|b| {
            let n = b.speed_rpm.unwrap_or(l.input_speed_rpm);
            let hours = match b.amount {
                crate::design::duty::BinAmount::Seconds(t) => t / crate::units::S_PER_H * scale,
                crate::design::duty::BinAmount::Cycles(c) => crate::units::hours_for_cycles(c * scale, n),
            };
            let (n_s, n_r) = member_speeds(k, l.input_member, l.held_member, n);
            crate::duty::stage::StagePoint {
                label: b.label.clone(),
                sun_torque_nm: sun_torque_nm(k, l.input_member, b.torque_nm),
                sun_speed_rpm: n_s,
                ring_speed_rpm: n_r,
                hours,
            }
        })
        .collect();
    crate::duty::stage::points_life(ctx, g, &points, &duty.settings)
}

/// The drawing data of sun, planet and ring, their masses and the meshes' backlash, with their
/// checks and notes.
fn drawings_checked(
    d: &StageDesign,
    g: &GearSet,
    checks: &mut Vec<Check>,
    notes: &mut Vec<crate::check::Note>,
) -> crate::gears::measurement::Drawings {
    let m = &d.manufacturing;
    let mut drawings =
        crate::gears::measurement::stage_drawings(g, d.rating.accuracy_grades, &m.gears, m.center_distance);
    let shape = |k: usize| {
        let b = &d.gears[k].blank;
        crate::gears::body::BlankShape {
            bore_diameter_mm: b.bore_diameter_mm,
            web_ratio: b.web_ratio,
            rim_modules: b.rim_ratio,
            outer_diameter_mm: d.gears[k].outer_diameter_mm,
        }
    };
    let mat = &d.materials;
    drawings.add_bodies(&[
        (crate::ids::GearId::Sun.into(), &g.sun.cut, shape(0), mat.sun.density_kg_m3),
        (crate::ids::GearId::Planet.into(), &g.planet.cut, shape(1), mat.planet.density_kg_m3),
        (crate::ids::GearId::Ring.into(), &g.ring.cut, shape(2), mat.ring.density_kg_m3),
    ]);
    for (name, pass, detail) in crate::gears::measurement::checks(&drawings) {
        checks.push(Check { name: crate::detail!("{name}"), pass, detail: crate::detail!("{detail}") });
    }
    notes.extend(crate::check::info_notes(&drawings.notes));
    drawings
}

/// The mesh power loss of both meshes of every planet and the stage's efficiency at the load:
/// each planet meshes with the sun and the ring; the losses follow the rolling power in the
/// carrier's frame, and the planet's torque in the ring mesh carries the sun mesh's force.
fn efficiency_at_load(
    d: &StageDesign,
    g: &GearSet,
    sp: &kinematics::Speeds,
    t_s: f64,
) -> crate::rating::efficiency::Efficiency {
    use crate::rating::efficiency::{LossGeometry, mesh_loss, total};
    let l = d.load;
    let (inputs, eff_notes) =
        d.efficiency.inputs(d.rating.lubricant_viscosity_40c_mm2_s, d.rating.flank_roughness_rz_um);
    let np = f64::from(g.planets);
    let sp_geo = LossGeometry::of(&g.sun.cut, &g.planet.cut, &g.sun_planet);
    let pr_geo = LossGeometry::of(&g.planet.cut, &g.ring.cut, &g.planet_ring);
    let f_wt = crate::units::N_PER_NM_PER_MM_DIAMETER * t_s / np / g.sun_planet.working_pitch_diameters_mm[0];
    let t_p = crate::units::torque_at_diameter_nm(f_wt, g.planet_ring.working_pitch_diameters_mm[0]);
    let meshes = vec![
        mesh_loss(crate::ids::MeshId::SunPlanet.into(), &sp_geo, t_s / np, sp.sun_relative_rpm, &inputs),
        mesh_loss(crate::ids::MeshId::PlanetRing.into(), &pr_geo, t_p, sp.planet_relative_rpm, &inputs),
    ];
    let p_in = l.input_torque_nm * l.input_speed_rpm / crate::units::RPM_PER_RAD_S / crate::units::W_PER_KW;
    total(meshes, np, p_in, eff_notes)
}

/// The ring's rim below its root, s_R = (D_o − |d_f|)/2, against 3.5 m_n, when its outer
/// diameter is given.
pub(crate) fn ring_rim_check(d: &StageDesign, g: &GearSet) -> Option<Check> {
    let outer = d.gears[2].outer_diameter_mm?;
    let m_n = g.normal_module_mm;
    let s_r = 0.5 * (outer - g.ring.root_diameter_mm);
    let rim = crate::gears::stage::MIN_RIM_MODULES;
    let ok = s_r >= rim * m_n;
    Some(Check {
        name: "ring rim thickness".into(),
        pass: ok,
        detail: crate::detail!(
            "s_R = (D_o − d_f)/2 = ({outer} − {:.3})/2 = {s_r:.3} mm = {:.2} m_n {} {rim} m_n",
            g.ring.root_diameter_mm,
            s_r / m_n,
            if ok { ">=" } else { "<" }
        ),
    })
}

/// Both meshes' scuffing over the rated rows of a stage (the drivetrain's and a planetary-stage
/// design's): materials give E and ν, `ra_um`/`rz_um` the flanks.
pub(crate) fn stage_scuffing(
    spec: &crate::rating::scuffing::Spec,
    materials: &crate::design::MaterialChoice,
    g: &GearSet,
    rows: &[RatingRow],
    nu40_mm2_s: f64,
    ra_um: f64,
    rz_um: f64,
) -> crate::rating::scuffing::ScuffingSummary {
    use crate::rating::scuffing;
    let e = |m: &crate::rating::materials::Material| (m.young_modulus_mpa, m.poisson_ratio);
    let fl = |a, b| scuffing::flanks_of([a, b], spec, ra_um, rz_um);
    let flanks = [fl(e(&materials.sun), e(&materials.planet)), fl(e(&materials.planet), e(&materials.ring))];
    let inputs = scuffing::stage_inputs(g, rows, flanks);
    // In a sweep, the whole summary of an earlier variant whose inputs these are.
    crate::rating::reuse::stage_scuffing(spec, nu40_mm2_s, &inputs, || {
        let (settings, mut notes) = spec.settings(nu40_mm2_s);
        let (cases, mut skipped) = scuffing::stage_cases(&inputs, &settings);
        notes.append(&mut skipped);
        let mut s = scuffing::summarise(settings.edition, cases);
        notes.push(crate::check::Note::info("scuffing: the sun is taken to drive the planets and the planets the ring in the carrier's frame (X_Q); X_mp counts the sun's planets"));
        notes.append(&mut s.notes);
        s.notes = notes;
        s
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_sweep_reuses_a_stage_scuffing_summary_only_for_the_same_inputs() {
        // designs/ngw-study.toml's stage, its scuffing over its rating rows (R_a, R_z, ν40 as
        // the drivetrain passes them). In a sweep the second call with the same inputs takes
        // the kept summary; a call with any input changed (ν40, a [scuffing] key, a material's
        // E, R_a, one factor of one row, a load case's name) is what it is computed afresh, to
        // the byte (serde: every number's shortest round-trip form), and differs from the
        // first: a key that missed one of them would return the first summary.
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw-study.toml");
        let a = crate::analyse(
            crate::design::parse("designs/ngw-study.toml", &std::fs::read_to_string(path).unwrap()).unwrap(),
        );
        let g = a.gear_stage.chosen.as_ref().unwrap().gear_set.as_ref().unwrap();
        let rows = &a.rating.as_ref().unwrap().rows;
        let d = &a.design;
        type Inputs = (crate::rating::scuffing::Spec, crate::design::MaterialChoice, Vec<RatingRow>, f64, f64);
        let run = |(spec, mats, rows, nu40, ra): &Inputs| {
            serde_json::to_string(&stage_scuffing(spec, mats, g, rows, *nu40, *ra, d.rating.flank_roughness_rz_um))
                .unwrap()
        };
        let base: Inputs =
            (d.scuffing.clone(), d.materials.clone(), rows.clone(), d.rating.lubricant_viscosity_40c_mm2_s, 0.5);
        let mut others: Vec<(&str, Inputs)> = Vec::new();
        let mut x = base.clone();
        x.3 *= 1.2;
        others.push(("ν40", x));
        let mut x = base.clone();
        x.0.oil_temperature_c = Some(95.0);
        others.push(("oil temperature", x));
        let mut x = base.clone();
        x.0.min_safety_flash += 0.5;
        others.push(("S_Bmin", x));
        let mut x = base.clone();
        x.1.ring.young_modulus_mpa *= 0.9;
        others.push(("the ring's E", x));
        let mut x = base.clone();
        x.4 = 0.8;
        others.push(("R_a", x));
        let mut x = base.clone();
        let kv = x.2[0].factors.value(crate::rating::Symbol::KV).unwrap();
        x.2[0].factors.insert(crate::rating::Symbol::KV, kv * 1.05);
        others.push(("K_v of the first row", x));
        let mut x = base.clone();
        for r in x.2.iter_mut().filter(|r| r.load_case == rows[0].load_case) {
            r.load_case.push_str(" renamed");
        }
        others.push(("a load case's name", x));
        let fresh_base = run(&base);
        let fresh: Vec<String> = others.iter().map(|(_, x)| run(x)).collect();
        let kept = crate::rating::reuse::stage_scuffing_entries;
        crate::rating::reuse::within(|| {
            crate::rating::reuse::clear();
            // Kept when its inputs come a second time, taken the third.
            assert!(run(&base) == fresh_base);
            assert_eq!(kept(), 0);
            assert!(run(&base) == fresh_base);
            assert_eq!(kept(), 1);
            assert!(run(&base) == fresh_base, "taken from the store");
            for ((what, x), want) in others.iter().zip(&fresh) {
                assert!(*want != fresh_base, "{what} changes the summary");
                // The first summary kept (again, when the store of four let it go).
                assert!(run(&base) == fresh_base && run(&base) == fresh_base);
                assert!(run(x) == *want, "{what}");
                assert!(run(x) == *want, "{what}, kept");
                assert!(run(&base) == fresh_base, "{what}: the first again");
                assert!(run(x) == *want, "{what}, taken");
            }
            assert_eq!(kept(), 4, "the last four kept");
            crate::rating::reuse::clear();
        });
        // Quiet, a summary is kept without its notes: taken, its numbers are the fresh ones
        // (every case, the governing cases), and a run that is not quiet is not given it.
        let summary = |x: &Inputs| stage_scuffing(&x.0, &x.1, g, &x.2, x.3, x.4, d.rating.flank_roughness_rz_um);
        // Quiet, the governing cases carry no label either (a quiet run reads none).
        let numbers = |mut s: crate::rating::scuffing::ScuffingSummary| {
            s.notes.clear();
            s.governing.iter_mut().for_each(|g| (g.s_b_case, g.s_int_case) = (String::new(), String::new()));
            s.cases.iter_mut().for_each(|c| c.result.notes.clear());
            serde_json::to_string(&s).unwrap()
        };
        let fresh_numbers = numbers(summary(&base));
        crate::rating::reuse::within(|| {
            crate::rating::reuse::clear();
            let taken = crate::with_quiet(|| [0, 1, 2].map(|_| summary(&base)));
            assert!(taken.iter().all(|s| numbers(s.clone()) == fresh_numbers));
            assert!(taken[2].notes.is_empty() && !taken[1].notes.is_empty(), "the third taken without notes");
            assert!(run(&base) == fresh_base, "not quiet: the notes");
            crate::rating::reuse::clear();
        });
    }

    #[test]
    fn willis_speeds_and_torques_by_hand() {
        // z_s = 17, z_r = 91: k = 5.352941. Ring held, sun in at 1000: carrier 1000/6.352941 = 157.41.
        let k = 91.0 / 17.0;
        let (s, r) = member_speeds(k, Member::Sun, Member::Ring, 1000.0);
        assert_eq!((s, r), (1000.0, 0.0));
        // Sun held, carrier in at 100: n_r = 6.352941 · 100 / 5.352941 = 118.681.
        let (s, r) = member_speeds(k, Member::Carrier, Member::Sun, 100.0);
        assert_eq!(s, 0.0);
        assert_relative_eq!(r, 118.681319, epsilon = 1e-6);
        // Carrier held, sun in at 1000: ring −1000/5.352941 = −186.813.
        let (_, r) = member_speeds(k, Member::Sun, Member::Carrier, 1000.0);
        assert_relative_eq!(r, -186.813187, epsilon = 1e-6);
        // Torques 1 : k : −(1 + k): 1000 N·m on the carrier is 1000 / 6.352941 = 157.407 on the sun.
        assert_relative_eq!(sun_torque_nm(k, Member::Carrier, 1000.0), 157.407407, epsilon = 1e-6);
        assert_relative_eq!(sun_torque_nm(k, Member::Ring, 1000.0), 186.813187, epsilon = 1e-6);
    }
}
