//! What-if sweeps over ratio and material: the ranking, the failures' reasons, the Pareto
//! front, the variant limit and bad keys.

mod common;

use common::{root, run_in};

fn sweep(args: &[&str]) -> (i32, serde_json::Value, String) {
    let mut all = vec!["whatif", "designs/ngw-study.toml", "--format", "json"];
    all.extend_from_slice(args);
    let (code, out, err) = run_in(&root(), &all);
    (code, serde_json::from_str(&out).unwrap_or(serde_json::Value::Null), err)
}

#[test]
fn ratio_and_material_sweep_ranks_by_mass_and_keeps_failures_with_reasons() {
    let (code, v, err) = sweep(&[
        "--vary",
        "planetary.target_ratio=5.5..7.5:0.5",
        "--vary",
        "materials.sun=20CrMnTi,18CrNiMo7-6",
        "--objective",
        "min_mass",
        "--top",
        "20",
    ]);
    assert_eq!(code, 0, "{err}");
    // 5 ratios × 2 materials.
    assert_eq!(v["total"], 10);
    let top = v["top"].as_array().unwrap();
    assert_eq!(top.len() as u64, v["passed"].as_u64().unwrap());
    let masses: Vec<f64> = top.iter().map(|o| o["stage_mass_kg"].as_f64().unwrap()).collect();
    assert!(masses.windows(2).all(|w| w[0] <= w[1]), "ranked by mass: {masses:?}");
    assert!(top.iter().all(|o| o["pass"] == true));
    // A smaller ratio needs a smaller ring (z_ring = (i − 1) z_sun), so the lightest stage is
    // at i = 5.5.
    assert_eq!(top[0]["values"][0], 5.5);
    // Failing variants name their first failing check.
    let fails = v["failures"].as_array().unwrap();
    assert_eq!(fails.len() as u64, 10 - v["passed"].as_u64().unwrap());
    for f in fails {
        assert_eq!(f["pass"], false);
        assert!(!f["reason"].as_str().unwrap().is_empty());
    }
    // With the design's drive ratio at 6.35, i = 7.5 leaves the 8 B turn short of power.
    assert!(
        fails
            .iter()
            .any(|f| f["values"][0] == 7.5
                && f["reason"].as_str().unwrap().starts_with("traction demand met: 8 B steady"))
    );
    // The front is ordered by mass with safety rising.
    let front = v["pareto_front"].as_array().unwrap();
    let s: Vec<f64> = front.iter().map(|o| o["min_safety_ratio"].as_f64().unwrap()).collect();
    assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
    // The study design searches its teeth already: nothing to unfix.
    assert!(v["notes"].as_array().unwrap().is_empty());
}

#[test]
fn the_sweep_limit_asks_for_max_variants() {
    let (code, out, err) = run_in(
        &root(),
        &[
            "whatif",
            "designs/ngw-study.toml",
            "--vary",
            "rating.life_h=1000..30000:1",
            "--vary",
            "materials.sun=20CrMnTi,16MnCr5",
        ],
    );
    assert_eq!(code, 2);
    assert_eq!(out, "");
    assert_eq!(
        err,
        "error: --vary 58002 variants: more than the limit of 20000; pass --max-variants 58002 to run them\n"
    );
}

#[test]
fn an_unknown_key_is_bad_input() {
    let (code, _, err) = run_in(&root(), &["whatif", "designs/ngw-study.toml", "--vary", "rating.life=1,2"]);
    assert_eq!(code, 2);
    assert_eq!(err, "error: --vary rating.life: unknown key; did you mean rating.life_h?\n");
    let (code, _, err) = run_in(&root(), &["whatif", "designs/ngw-study.toml", "--vary", "rating.life_h=1..2"]);
    assert_eq!(code, 2);
    assert_eq!(err, "error: --vary rating.life_h=1..2: a range needs a step: a..b:step\n");
}

#[test]
fn item8_out_of_range_vary_values_exit_2_before_any_variant() {
    let (code, out, err) =
        run_in(&root(), &["whatif", "designs/ngw-study.toml", "--vary", "vehicle.transmission_efficiency=0.9,1.2"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert_eq!(err, "error: --vary vehicle.transmission_efficiency=1.2: out of range; allowed [0.5, 1]\n");
}

#[test]
fn item8_vary_values_are_checked_against_the_key() {
    let cases: [(&str, &str); 7] = [
        ("nosuch.key=1,2,3", "error: --vary nosuch.key: nosuch: unknown key; allowed keys here:"),
        ("design.name=1,2", "error: --vary design.name=1: expected a string, found an integer"),
        (
            "vehicle.mass_kg=heavy",
            "error: --vary vehicle.mass_kg=heavy: expected a number in [10, 1000000], found a string",
        ),
        (
            "planetary.planets=2.5",
            "error: --vary planetary.planets=2.5: expected a whole number from 1 to 12, found a float",
        ),
        ("design.kind=gear_pair", "error: --vary design.kind: the design kind cannot be varied"),
        ("rating.life_h=1000..2000000:1000", "error: --vary rating.life_h=2000000: out of range; allowed [0, 1000000]"),
        // A subnormal range: its values stay numbers (5e-324 is out of range, not NaN).
        (
            "vehicle.drive_ratio=5e-324..1e-323:5e-324",
            "error: --vary vehicle.drive_ratio=5e-324: out of range; allowed [1, 100]",
        ),
    ];
    for (vary, expected) in cases {
        let (code, out, err) = run_in(&root(), &["whatif", "designs/ngw-study.toml", "--vary", vary]);
        assert_eq!((code, out.as_str()), (2, ""), "{vary}: {err}");
        assert!(err.starts_with(expected), "{vary}:\n  {err}\n  expected {expected}");
    }
}

#[test]
fn item8_huge_ranges_are_refused_before_they_are_built() {
    // More steps than usize holds: said so, not "no values".
    let (code, _, err) =
        run_in(&root(), &["whatif", "designs/ngw-study.toml", "--vary", "rating.life_h=0..1e300:1e-300"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: --vary more than 1e308 variants: more than the limit of 20000"), "{err}");
    // Four ranges of 10^7 values: refused by their count, before any is built.
    let r = "rating.life_h=0..9999999:1";
    let (code, _, err) =
        run_in(&root(), &["whatif", "designs/ngw-study.toml", "--vary", r, "--vary", r, "--vary", r, "--vary", r]);
    assert_eq!(code, 2);
    assert_eq!(
        err,
        "error: --vary 1e28 variants: more than the limit of 20000; pass --max-variants 1e28 to run them\n"
    );
}

#[test]
fn item8_a_sweep_prints_the_same_on_every_run() {
    let args = ["whatif", "designs/ngw-study.toml", "--vary", "rating.life_h=1000,2000", "--format", "json"];
    let (_, a, _) = run_in(&root(), &args);
    let (_, b, _) = run_in(&root(), &args);
    assert_eq!(a, b);
    assert!(!a.contains("seconds"));
    let (_, a, err) = run_in(&root(), &args[..4]);
    let (_, b, _) = run_in(&root(), &args[..4]);
    assert_eq!(a, b);
    assert!(err.starts_with("2 variants in "), "{err}");
}

#[test]
fn varying_the_ratio_unfixes_the_teeth() {
    let (_, out, _) = run_in(
        &root(),
        &["whatif", "designs/ngw.toml", "--vary", "planetary.target_ratio=6.0,6.35", "--format", "json"],
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        v["notes"][0],
        "planetary.teeth removed: with the ratio varied, each variant searches its own tooth counts"
    );
}

#[test]
fn a_variant_read_in_part_equals_the_whole_file_read_again() {
    // The sweep re-reads only the varied sections; the analysis must not differ from reading
    // the whole varied file.
    use coupler_design::{
        analyse, design,
        report::json::document,
        whatif::{set_key, variant_table},
    };
    let text = common::ngw_text();
    let base_table = design::parse_toml("designs/ngw.toml", &text).unwrap();
    let dir = root().join("designs");
    let base = design::from_table("designs/ngw.toml", &base_table, &dir).unwrap();
    let cases: &[(&str, toml::Value)] = &[
        ("rating.life_h", toml::Value::Float(1234.0)),
        ("vehicle.mass_kg", toml::Value::Float(2300.0)),
        ("planetary.planets", toml::Value::Integer(4)),
        ("materials.ring", toml::Value::String("42CrMo nitrided".into())),
        ("load_cases[2].yaw_rate_rad_s", toml::Value::Float(1.1)),
        ("clutch_2.service_factor", toml::Value::Float(1.2)),
    ];
    for (key, value) in cases {
        let mut t = base_table.clone();
        set_key(&mut t, key, value.clone()).unwrap();
        let whole = design::from_table("designs/ngw.toml", &t, &dir).unwrap();
        let top = vec![key.split(['.', '[']).next().unwrap().to_string()];
        let part = design::from_table_partial("designs/ngw.toml", &t, &dir, &base, &top).unwrap();
        let whole_doc = document(&analyse(whole), "f");
        assert_eq!(document(&analyse(part), "f"), whole_doc, "{key}");
        // As the sweep does it: only the sections the variant re-reads are cloned and set
        // (the vehicle brings the load cases, the planetary stage the rating).
        let mut sub = variant_table(&base_table, &top);
        set_key(&mut sub, key, value.clone()).unwrap();
        let part = design::from_table_partial("designs/ngw.toml", &sub, &dir, &base, &top).unwrap();
        assert_eq!(document(&analyse(part), "f"), whole_doc, "{key} from the variant's sections");
    }
}

#[test]
fn a_quiet_run_gives_the_same_verdicts_without_the_texts() {
    // The sweep workers run quiet: every check must be judged the same way, on the same
    // numbers; a text (name, detail) is either the same or left empty, and the failures a
    // sweep reports are run again to name them.
    use coupler_design::{analyse, design, with_quiet};
    let text = common::ngw_text();
    let d = design::parse("designs/ngw.toml", &text).unwrap();
    let loud = analyse(d.clone());
    let quiet = with_quiet(|| analyse(d));
    assert_eq!(loud.checks.len(), quiet.checks.len());
    for (l, q) in loud.checks.iter().zip(&quiet.checks) {
        assert_eq!(l.pass, q.pass, "{}", l.name);
        assert!(!l.name.is_empty());
        // Every name is formatted from a load case, tooth condition, device or gear, and so
        // skipped, except the one fixed text "gear set: built".
        let expected = if l.name == "gear set: built" { l.name.as_str() } else { "" };
        assert_eq!(q.name, expected, "{}", l.name);
        assert!(q.detail.is_empty() || q.detail == l.detail, "{}: {:?}", l.name, q.detail);
    }
    // The paper's design fails some checks (docs/paper-differences.md), so the comparison above
    // covers failing verdicts too.
    assert!(!loud.pass() && !quiet.pass());
    let (lr, qr) = (loud.rating.unwrap(), quiet.rating.unwrap());
    assert_eq!(lr.governing.len(), qr.governing.len());
    for (l, q) in lr.governing.iter().zip(&qr.governing) {
        assert_eq!((l.s_h, l.s_f), (q.s_h, q.s_f));
    }
}

#[test]
fn the_sweeps_best_only_search_chooses_what_the_full_ranking_chooses() {
    // A sweep evaluates tooth-count sets in ranking order and stops at the first group holding
    // a feasible set whose rating passes (gears::teeth::Memo); `check` ranks every set. Both
    // must choose the same set, module and helix, for every objective and ratio, with one
    // planet count or several, and whether the memo is fresh or reused.
    use coupler_design::design::SearchObjective;
    use coupler_design::gears::teeth::Memo;
    use coupler_design::vehicle::{coupling, steering};
    let text = std::fs::read_to_string(root().join("designs/ngw-study.toml")).unwrap();
    let base = coupler_design::design::parse("designs/ngw-study.toml", &text).unwrap();
    use coupler_design::design::PhasingPreference;
    let (mut compared, mut weak_chosen, mut none_chosen) = (0, 0, 0);
    // Every objective (review-19 M1: strength and phasing were left out), phasing with each
    // preference.
    let objectives = [
        (SearchObjective::RatioError, PhasingPreference::LeastExcitation),
        (SearchObjective::HuntingTooth, PhasingPreference::LeastExcitation),
        (SearchObjective::Size, PhasingPreference::LeastExcitation),
        (SearchObjective::Strength, PhasingPreference::LeastExcitation),
        (SearchObjective::Phasing, PhasingPreference::LeastExcitation),
        (SearchObjective::Phasing, PhasingPreference::InPhase),
        (SearchObjective::Phasing, PhasingPreference::CounterPhase),
        (SearchObjective::Phasing, PhasingPreference::Sequential),
    ];
    for (objective, preference) in objectives {
        // Minimum contact safeties of 1.3 and 3 make some or all feasible sets miss their rating (ranked
        // after the others, and chosen only when no set passes); 4.2 with up to 6 planets and
        // 9.0 with 3 leave few or no feasible sets.
        for (ratio, planets_max, s_h_min) in
            [(5.5, 3, 1.0), (6.35, 3, 1.0), (7.0, 5, 1.0), (4.2, 6, 1.0), (6.35, 3, 1.3), (5.5, 3, 3.0), (9.0, 3, 1.0)]
        {
            let mut d = base.clone();
            d.rating.min_safety_contact = s_h_min;
            d.planetary.search_objective = objective;
            d.planetary.phasing_preference = preference;
            d.planetary.target_ratio = ratio;
            d.planetary.planets_max = planets_max;
            let couplings = coupling::couple(&d, &steering::load_cases(&d));
            let full = coupler_design::teeth_search(&d);
            let mut memo = Memo::new(&d);
            for pass in 0..2 {
                let (best, rating) =
                    coupler_design::with_quiet(|| coupler_design::select_teeth_memo(&d, &couplings, &mut memo));
                // The gate's rating of the chosen set is the rating stage's own.
                if let Some(g) = best.chosen.as_ref().and_then(|c| c.gear_set.as_ref()) {
                    let own = coupler_design::with_quiet(|| coupler_design::rating::planetary::rate(&d, g, &couplings));
                    let json = |r| serde_json::to_value(r).unwrap();
                    assert_eq!(json(rating.as_ref().expect("rated")), json(&own));
                }
                let show = |c: &Option<coupler_design::gears::teeth::Candidate>| {
                    c.as_ref().map(|c| {
                        let g = c.gear_set.as_ref().unwrap();
                        (c.teeth, c.planets, g.normal_module_mm, g.helix_angle_deg)
                    })
                };
                assert_eq!(
                    show(&best.chosen),
                    show(&full.chosen),
                    "{objective:?} ({preference:?}) i = {ratio}, S_Hmin = {s_h_min}, pass {pass}"
                );
                compared += usize::from(full.chosen.is_some());
                weak_chosen += usize::from(full.chosen.as_ref().is_some_and(|c| c.strength_ok() == Some(false)));
                none_chosen += usize::from(full.chosen.is_none());
            }
        }
    }
    assert!(compared >= 40, "{compared} searches chose a set");
    assert!(weak_chosen > 0 && none_chosen > 0, "weak {weak_chosen}, none {none_chosen}");
}

#[test]
fn a_load_points_bound_is_that_points_rows_of_the_whole_stage_rating() {
    // The sweep's search skips a set when the rating of one mesh at one load point alone
    // (coupler_design::strength_bound) shows it ranks after the best so far; that is sound only
    // if that margin is exactly that of its rows in the whole stage rating, so never below the
    // least over every row. Every mesh and point of every feasible set of three searches
    // (the study, with K_v of the larger mesh and other hours, and designs/ngw.toml, whose
    // pivot turns are symmetric cases: their inner rows are copies of the outer's), to the bit.
    use coupler_design::ids::{MeshId, Side};
    use coupler_design::vehicle::{coupling, steering};
    let read = |f: &str| {
        let text = std::fs::read_to_string(root().join(f)).unwrap();
        coupler_design::design::parse(f, &text).unwrap()
    };
    let study = read("designs/ngw-study.toml");
    let mut larger = study.clone();
    larger.rating.planetary_k_v = coupler_design::design::PlanetaryKv::LargerOfMeshes;
    larger.rating.life_h = 20_000.0;
    larger.planetary.target_ratio = 5.5;
    let mut ngw = read("designs/ngw.toml");
    ngw.planetary.teeth = None;
    let (mut points, mut tightest, mut symmetric) = (0, 0, 0);
    for d in [study, larger, ngw] {
        let couplings = coupling::couple(&d, &steering::load_cases(&d));
        let stage = coupler_design::teeth_search(&d);
        let sets: Vec<_> = stage.candidates.iter().filter(|c| c.feasible).filter_map(|c| c.gear_set.clone()).collect();
        assert!(sets.len() >= 2, "{}", d.name);
        for g in &sets {
            let r = coupler_design::with_quiet(|| coupler_design::rating::planetary::rate(&d, g, &couplings));
            let (s_h_min, s_f_min) = r.min_safety;
            let margin =
                |row: &coupler_design::rating::planetary::RatingRow| (row.s_h / s_h_min).min(row.s_f / s_f_min);
            for p in 0..4 * couplings.len() {
                let (case, side) = (&couplings[p / 4], if p % 4 >= 2 { Side::Inner } else { Side::Outer });
                let mesh = if p % 2 == 1 { MeshId::PlanetRing } else { MeshId::SunPlanet };
                let rows: Vec<f64> = r
                    .rows
                    .iter()
                    .filter(|x| x.load_case == case.name && x.side == Some(side) && x.mesh == mesh)
                    .map(margin)
                    .collect();
                let own = (!rows.is_empty()).then(|| rows.iter().copied().fold(f64::INFINITY, f64::min));
                let bound = coupler_design::with_quiet(|| coupler_design::strength_bound(&d, &couplings, g, p));
                assert_eq!(bound.map(f64::to_bits), own.map(f64::to_bits), "{} {:?} part {p}", d.name, g.teeth);
                points += usize::from(bound.is_some());
                symmetric += usize::from(side == Side::Inner && case.inner.sun_torque_nm == case.outer.sun_torque_nm);
            }
            // The tightest point's bound is the least margin of all rows, min(contact, bending).
            let least = r.rows.iter().map(margin).fold(f64::INFINITY, f64::min);
            let at = coupler_design::tightest_point(&couplings, &r).expect("rows");
            let bound = coupler_design::with_quiet(|| coupler_design::strength_bound(&d, &couplings, g, at));
            assert_eq!(bound.map(f64::to_bits), Some(least.to_bits()), "{:?}", g.teeth);
            tightest += 1;
        }
    }
    assert!(points > 400 && tightest >= 6 && symmetric > 0, "{points} {tightest} {symmetric}");
}

#[test]
fn a_sweeps_search_with_kept_sets_and_bounds_chooses_and_rates_as_afresh() {
    // Within a sweep's reuse the search keeps evaluated sets across ratios, rates the set
    // chosen last first, and skips sets whose one-point bound ranks them after the best; with a
    // memo kept across other hours and minimum safeties, as a sweep of those keys keeps it.
    // Each search chooses the full ranking's set, with the rating a fresh stage rating gives.
    use coupler_design::gears::teeth::Memo;
    use coupler_design::vehicle::{coupling, steering};
    let text = std::fs::read_to_string(root().join("designs/ngw-study.toml")).unwrap();
    let base = coupler_design::design::parse("designs/ngw-study.toml", &text).unwrap();
    let variants: Vec<(coupler_design::design::Design, Vec<coupling::CaseCoupling>)> = (0..12)
        .flat_map(|step| {
            [(3000.0, 1.0), (30_000.0, 1.0), (300.0, 1.2), (3000.0, 1.0)].map(|(life_h, s_h_min)| {
                let mut d = base.clone();
                d.planetary.target_ratio = 5.0 + 0.15 * f64::from(step);
                (d.rating.life_h, d.rating.min_safety_contact) = (life_h, s_h_min);
                let couplings = coupling::couple(&d, &steering::load_cases(&d));
                (d, couplings)
            })
        })
        .collect();
    let show = |c: &Option<coupler_design::gears::teeth::Candidate>| {
        c.as_ref().map(|c| {
            let g = c.gear_set.as_ref().unwrap();
            let m = c.strength.map(|m| (m.contact.to_bits(), m.bending.to_bits()));
            (c.teeth, c.planets, g.normal_module_mm.to_bits(), m)
        })
    };
    // Afresh, outside any reuse: the full ranking's choice and the stage rating of it.
    let fresh: Vec<_> = variants
        .iter()
        .map(|(d, couplings)| {
            let full = coupler_design::teeth_search(d);
            let rating = full.chosen.as_ref().and_then(|c| c.gear_set.as_ref()).map(|g| {
                let r = coupler_design::with_quiet(|| coupler_design::rating::planetary::rate(d, g, couplings));
                serde_json::to_string(&r).unwrap()
            });
            (show(&full.chosen), rating)
        })
        .collect();
    let mut compared = 0;
    coupler_design::quiet::with_reuse(|| {
        // One memo per ratio (the search's inputs), kept over the other keys' values.
        for (chunk, expected) in variants.chunks(4).zip(fresh.chunks(4)) {
            let mut memo = Memo::new(&chunk[0].0);
            for ((d, couplings), (chosen, rating)) in chunk.iter().zip(expected) {
                let (best, own) =
                    coupler_design::with_quiet(|| coupler_design::select_teeth_memo(d, couplings, &mut memo));
                let (i, life_h) = (d.planetary.target_ratio, d.rating.life_h);
                assert_eq!(&show(&best.chosen), chosen, "i = {i}, {life_h} h");
                assert_eq!(own.map(|r| serde_json::to_string(&r).unwrap()), *rating, "i = {i}, {life_h} h");
                compared += usize::from(rating.is_some());
            }
        }
    });
    assert!(compared >= 40, "{compared}");
}

#[test]
fn issue15_an_integer_range_sweeps_an_integer_key() {
    // planetary.planets=3..5:1 once made the floats 3.0, 4.0, 5.0, and every variant failed
    // with "found a float". Whole-number ends and step give whole values.
    let (code, v, err) = sweep(&["--vary", "planetary.planets=3..5:1"]);
    assert!(code == 0 || code == 1, "{err}");
    assert_eq!(v["total"], 3);
    let all: Vec<&serde_json::Value> = ["top", "failures"].iter().flat_map(|g| v[g].as_array().unwrap()).collect();
    let mut planets: Vec<i64> = all.iter().map(|o| o["values"][0].as_i64().expect("a whole number")).collect();
    planets.sort();
    planets.dedup();
    assert_eq!(planets, [3, 4, 5]);
    assert!(all.iter().all(|o| !o["reason"].as_str().unwrap().contains("found a float")), "{v}");
    // Three planets: the paper's 17/37/91 (section 3.3.1, Table 7) at m_n = 2 mm and the
    // study's fixed β = 15° (designs/ngw-study.toml), and every check passes.
    let best = &v["top"][0];
    assert_eq!(best["values"][0], 3);
    let c = &best["chosen"];
    assert_eq!((c["z_sun"].as_u64(), c["z_planet"].as_u64(), c["z_ring"].as_u64()), (Some(17), Some(37), Some(91)));
    assert_eq!((c["planets"].as_u64(), c["normal_module_mm"].as_f64()), (Some(3), Some(2.0)));
    assert_eq!(c["helix_angle_deg"].as_f64(), Some(15.0));
}

#[test]
fn issue15_values_are_typed_and_failures_carry_null_figures() {
    let (_, v, err) = sweep(&["--vary", "planetary.planets=3,4", "--vary", "rating.life_h=2000.5"]);
    assert!(v.is_object(), "{err}");
    // Typed as the design file takes them: an integer, a float.
    assert_eq!(v["variations"][0]["values"], serde_json::json!([3, 4]));
    assert_eq!(v["variations"][1]["values"], serde_json::json!([2000.5]));
    // Four planets: no 4-planet set of the study meets every condition (adjacency and
    // assembly), so no stage is built: no figures (null), not 0.
    let f = v["failures"].as_array().unwrap().iter().find(|f| f["values"][0] == 4).expect("the 4-planet variant fails");
    for key in ["min_safety_ratio", "ring_diameter_mm", "stage_mass_kg", "chosen"] {
        assert!(f[key].is_null(), "{key}: {f}");
    }
    assert!(f["reason"].as_str().unwrap().starts_with("gear set: tooth counts: no 4-planet set"), "{f}");
}

#[test]
fn issue15_bad_vary_values_are_refused_before_any_variant_runs() {
    let cases = [
        // A range written with a dash is one string, which a number key refuses.
        (
            "planetary.target_ratio=5.5-7.0",
            "error: --vary planetary.target_ratio=5.5-7.0: expected a number in (2, 20], found a string; a range is written a..b:step, such as 5.5..7.0:0.5\n",
        ),
        // An unknown material is refused with its name, before the known one runs.
        ("materials.sun=Foo,16MnCr5", "error: --vary materials.sun=Foo: unknown material; known: "),
    ];
    for (vary, expected) in cases {
        let (code, out, err) = run_in(&root(), &["whatif", "designs/ngw-study.toml", "--vary", vary]);
        assert_eq!((code, out.as_str()), (2, ""), "{vary}: {err}");
        assert!(err.starts_with(expected), "{vary}:\n  {err}\n  expected {expected}");
    }
}

#[test]
fn issue15_a_gear_pair_sweep_reads_no_vehicle() {
    // `whatif` on a gear_pair design once printed 35 errors about missing vehicle keys.
    let (code, out, err) = run_in(
        &root(),
        &["whatif", "designs/kisssoft-helical-pair-24-95.toml", "--vary", "rating.application_factor=1.0,1.25"],
    );
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("vehicle"), "{err}");
    assert!(out.starts_with("2 variants of the gear_pair design, 2 pass every check"), "{out}");
}

#[test]
fn issue15_emit_design_writes_the_variant_and_never_overwrites() {
    let dir = common::scratch("whatif-emit");
    let file = dir.join("variant.toml");
    let _ = std::fs::remove_file(&file);
    let args = |out: &str| {
        vec![
            "whatif".to_string(),
            "designs/ngw-study.toml".into(),
            "--vary".into(),
            "planetary.target_ratio=5.5..6.5:0.5".into(),
            "--vary".into(),
            "materials.sun=20CrMnTi,16MnCr5".into(),
            "--emit-design".into(),
            "3".into(),
            "-o".into(),
            out.into(),
        ]
    };
    let a = args(file.to_str().unwrap());
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    let (code, _, err) = run_in(&root(), &a);
    assert_eq!(code, 0, "{err}");
    // Variant 3: the last key changes fastest, so (i = 6.0, 16MnCr5).
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(
        text.starts_with(
            "# variant 3 of the sweep of designs/ngw-study.toml: planetary.target_ratio = 6, materials.sun = 16MnCr5\n"
        ),
        "{text}"
    );
    let t: toml::Table = text.parse().unwrap();
    assert_eq!(t["planetary"]["target_ratio"].as_float(), Some(6.0));
    assert_eq!(t["materials"]["sun"].as_str(), Some("16MnCr5"));
    // The file is a design: check runs it, with the tooth counts the header names.
    let (code, out, err) = run_in(&root(), &["check", file.to_str().unwrap()]);
    assert!(code == 0 || code == 1, "{err}");
    let chose = text.lines().nth(1).unwrap();
    let z = chose.strip_prefix("# the pipeline chose z = ").unwrap().split(' ').next().unwrap();
    assert!(out.contains(&format!("z = {z} (sun/planet/ring)")), "{z}\n{out}");
    // Never over an existing file.
    let (code, _, err) = run_in(&root(), &a);
    assert_eq!(code, 2);
    assert!(err.contains("the file exists; --emit-design never overwrites a file"), "{err}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), text);
    // An index beyond the sweep.
    let b = args("-");
    let mut b: Vec<&str> = b.iter().map(String::as_str).collect();
    b[7] = "6";
    let (code, _, err) = run_in(&root(), &b);
    assert_eq!(code, 2);
    assert_eq!(err, "error: --emit-design 6: the sweep has variants 0 to 5 (the index of its JSON and CSV)\n");
}

#[test]
fn issue14_shards_merged_equal_the_unsharded_sweep() {
    // 5 ratios × 2 materials, a kept list of 3 shorter than the passing ones, failures: cut
    // into 3 shards (variant i to shard i mod 3), merged, the result is byte for byte the
    // unsharded run's.
    let dir = common::scratch("whatif-shards");
    let vary =
        ["--vary", "planetary.target_ratio=5.5..7.5:0.5", "--vary", "materials.sun=20CrMnTi,16MnCr5", "--top", "3"];
    let with = |extra: &[&str]| {
        let mut a = vec!["whatif", "designs/ngw-study.toml", "--format", "json"];
        a.extend_from_slice(&vary);
        a.extend_from_slice(extra);
        run_in(&root(), &a)
    };
    let (_, whole, err) = with(&[]);
    let v: serde_json::Value = serde_json::from_str(&whole).unwrap_or_else(|_| panic!("{err}"));
    assert!(v["passed"].as_u64().unwrap() > 3 && !v["failures"].as_array().unwrap().is_empty(), "{v}");
    let mut files = Vec::new();
    for k in 0..3 {
        let (_, out, err) = with(&["--shard", &format!("{k}/3")]);
        let s: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|_| panic!("{err}"));
        // Shard k runs the variants k, k + 3, ...: 4, 3, 3 of 10.
        assert_eq!(s["total"], [4, 3, 3][k]);
        assert!(s["top"].as_array().unwrap().iter().all(|o| o["index"].as_u64().unwrap() % 3 == k as u64));
        let f = dir.join(format!("s{k}.json"));
        std::fs::write(&f, out).unwrap();
        files.push(f.to_str().unwrap().to_string());
    }
    // Merged in any order.
    let (code, merged, err) = run_in(&root(), &["whatif-merge", &files[2], &files[0], &files[1], "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(merged, whole);
    // A missing shard, or one given twice, is refused.
    let (code, _, err) = run_in(&root(), &["whatif-merge", &files[0], &files[1]]);
    assert_eq!(code, 2);
    assert!(err.ends_with("shards missing: 2/3\n"), "{err}");
    let (code, _, err) = run_in(&root(), &["whatif-merge", &files[0], &files[1], &files[1], &files[2]]);
    assert_eq!(code, 2);
    assert!(err.contains("shard 1/3 given twice"), "{err}");
    // The shard must be K/N with K < N.
    let (code, _, err) = with(&["--shard", "3/3"]);
    assert_eq!(code, 2);
    assert_eq!(err, "error: --shard 3/3: the shard K must lie in 0 to N − 1 = 2\n");
}

#[test]
fn a_broken_catalogue_is_named_with_its_cause_in_the_sweep() {
    // The sweep's workers run with the quiet switch on; an error's text must not go through it.
    // Before issue 10 this read `…clutch_1.catalogue = "bad.toml": bad.toml: ` with the cause
    // blank. bad.toml is the generic catalogue with its first size's rating made negative.
    let dir = common::scratch("whatif-bad-catalogue");
    std::fs::copy(root().join("designs/ngw.toml"), dir.join("ngw.toml")).unwrap();
    let good = std::fs::read_to_string(root().join("standards/catalogues/em_clutches_generic.toml")).unwrap();
    std::fs::write(dir.join("good.toml"), &good).unwrap();
    let bad = good.replacen("dynamic_torque_nm = 12.5", "dynamic_torque_nm = -12.5", 1);
    assert_ne!(bad, good, "the generic catalogue's first size changed; pick another line to break");
    std::fs::write(dir.join("bad.toml"), bad).unwrap();
    let (code, out, err) =
        run_in(&dir, &["whatif", "ngw.toml", "--vary", "clutch_1.catalogue=good.toml,bad.toml", "--format", "json"]);
    // A variant that cannot be read is a failing variant, not a bad input of the sweep (2).
    assert!(code == 0 || code == 1, "{code}: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let fails = v["failures"].as_array().unwrap();
    let bad = fails.iter().find(|f| f["values"][0] == "bad.toml").expect("bad.toml fails");
    assert_eq!(
        bad["reason"],
        "invalid design: ngw.toml: clutch_1.catalogue = \"bad.toml\": bad.toml: size \"G-1.25\": dynamic_torque_nm = -12.5: allowed a finite number > 0"
    );
    // The good catalogue reads: whatever its variant's verdict, its reason is not a read error.
    assert!(
        v["top"]
            .as_array()
            .unwrap()
            .iter()
            .chain(fails)
            .any(|f| f["values"][0] == "good.toml" && !f["reason"].as_str().unwrap_or("").starts_with("invalid"))
    );
}
