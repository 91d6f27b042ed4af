//! A sweep's store of scuffing results, one mesh at one load case (issue 14): both methods'
//! result by the exact mesh input and settings it is computed from ([`super::ScuffingMesh`],
//! [`super::Settings`]) and the quiet switch. Within `rating::reuse::within` a variant takes
//! the result an earlier variant of its worker made for the same input; outside one (every
//! `check`, every test that does not ask for it) each result is computed.
//!
//! A ratio sweep asks for 16 cases a variant, of which about three are new (the cases whose
//! loads move with the ratio), and the ones it asks for again were made by many different
//! variants before it: the store finds them by a fingerprint of the input in a hash index
//! (the whole input is then compared, so a fingerprint shared by two inputs only misses),
//! not by a walk from the last hit. It keeps [`KEPT`] results, the oldest overwritten, so its
//! memory is flat in the variant count.
//!
//! Quiet (a sweep's variants, [`crate::quiet()`]), a result carries no notes, made or taken:
//! a quiet run reads none (the checks read the governing cases, the audit the numbers), and a
//! result without texts costs a taken copy no text. The key holds the switch, so a run that
//! is not quiet never takes such a result.

use std::cell::RefCell;
use std::collections::HashMap;

use super::{ScuffingMesh, ScuffingResult, Settings};

/// How many results a thread keeps (a stage has two meshes at up to a few dozen load points).
pub(crate) const KEPT: usize = 256;

/// What a result is computed from: the mesh, the settings and the quiet switch.
type Key = (ScuffingMesh, Settings, bool);

/// A fingerprint of `key`: equal keys have equal fingerprints (the bits of their numbers: only
/// +0 and −0 are equal numbers of other bits, and they merely miss). It decides only where a
/// result is looked for, never whether it is taken. It reads every field of the key (the
/// destructuring is exhaustive, so a field added to the mesh or the settings must be added
/// here): a fingerprint of part of the key gave two inputs that differ only in the rest the
/// same slot of the index, so that a sweep alternating between them (`--vary
/// scuffing.fzg_load_stage=10,12` beside a ratio) evicted one with the other and computed
/// both again each variant (review-16 F1).
fn fingerprint((m, s, quiet): &Key) -> u64 {
    let ScuffingMesh {
        mesh,
        teeth,
        alpha_t,
        alpha_wt,
        beta,
        beta_b,
        center_distance_mm,
        base_diameters_mm,
        tip_diameters_mm,
        face_width_mm,
        eps_beta,
        v_m_s,
        f_t_n,
        k,
        c_gamma_alpha,
        tip_relief_um,
        e_r_mpa,
        b_m,
        ra_um,
        rz_um,
        pinion_drives,
        pinion_meshes,
    } = *m;
    let Settings { edition, lubricant, x_s, x_w, x_w_rel, min_safety_flash, min_safety_integral } = *s;
    let super::Lubricant {
        nu40_mm2_s,
        nu100_mm2_s,
        density_15c_kg_m3,
        oil_temperature_c,
        fzg_load_stage,
        base_factor_x_l,
    } = lubricant;
    let mesh = match mesh {
        crate::ids::RatedMesh::Pair => 0u64,
        crate::ids::RatedMesh::Stage(crate::ids::MeshId::SunPlanet) => 1,
        crate::ids::RatedMesh::Stage(crate::ids::MeshId::PlanetRing) => 2,
    };
    let flags = u64::from(*quiet)
        | (u64::from(pinion_drives) << 1)
        | (mesh << 2)
        | ((edition as u64) << 4)
        | (u64::from(fzg_load_stage) << 8)
        | (u64::from(pinion_meshes) << 32);
    let numbers = [
        f_t_n,
        v_m_s,
        teeth[0],
        teeth[1],
        alpha_t,
        alpha_wt,
        beta,
        beta_b,
        center_distance_mm,
        base_diameters_mm[0],
        base_diameters_mm[1],
        tip_diameters_mm[0],
        tip_diameters_mm[1],
        face_width_mm,
        eps_beta,
        k[0],
        k[1],
        k[2],
        k[3],
        k[4],
        c_gamma_alpha,
        tip_relief_um,
        e_r_mpa,
        b_m[0],
        b_m[1],
        ra_um,
        rz_um,
        nu40_mm2_s,
        nu100_mm2_s,
        density_15c_kg_m3,
        oil_temperature_c,
        base_factor_x_l,
        x_s,
        x_w,
        x_w_rel,
        min_safety_flash,
        min_safety_integral,
    ];
    numbers
        .into_iter()
        .map(f64::to_bits)
        .chain(std::iter::once(flags))
        .fold(0x243f_6a88_85a3_08d3, |h, w| (h.rotate_left(23) ^ w).wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

/// A hasher that passes a fingerprint through (the index's keys are already mixed).
#[derive(Default)]
struct PassThrough(u64);

impl std::hash::Hasher for PassThrough {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0 << 8) ^ u64::from(*b);
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = x;
    }
}

/// The kept results: a ring of at most [`KEPT`] entries and an index from fingerprint to slot.
#[derive(Default)]
struct Store {
    ring: Vec<(u64, Key, ScuffingResult)>,
    /// The slot the next result overwrites once the ring is full.
    next: usize,
    index: HashMap<u64, usize, std::hash::BuildHasherDefault<PassThrough>>,
}

impl Store {
    /// A copy of the result kept for `key`.
    fn find(&self, print: u64, key: &Key) -> Option<ScuffingResult> {
        let &at = self.index.get(&print)?;
        let (p, k, r) = &self.ring[at];
        (*p == print && k == key).then(|| r.clone())
    }

    /// Keeps `result` under `key`, over the oldest entry when full.
    fn keep(&mut self, print: u64, key: Key, result: ScuffingResult) {
        let at = if self.ring.len() < KEPT {
            self.ring.push((print, key, result));
            self.ring.len() - 1
        } else {
            let at = self.next;
            let old = self.ring[at].0;
            if self.index.get(&old) == Some(&at) {
                self.index.remove(&old);
            }
            self.ring[at] = (print, key, result);
            self.next = (at + 1) % KEPT;
            at
        };
        self.index.insert(print, at);
    }
}

thread_local! {
    static STORE: RefCell<Store> = RefCell::new(Store::default());
}

/// [`super::rate`], reused in a sweep when the mesh, the settings and the quiet switch are
/// those of an earlier variant of this thread (both methods' walks along the path of contact
/// were most of a drivetrain variant otherwise); quiet, without notes. A result made in a
/// sweep carries its audit verdict (the audit of each variant takes it).
pub(crate) fn rate(m: &ScuffingMesh, s: &Settings) -> ScuffingResult {
    if !crate::rating::reuse::on() {
        return super::rate(m, s);
    }
    let key = (*m, *s, crate::quiet());
    let print = fingerprint(&key);
    if let Some(r) = STORE.with_borrow(|st| st.find(print, &key)) {
        return r;
    }
    let mut r = super::rate(m, s);
    if key.2 {
        r.notes = Vec::new();
    }
    // The audit's verdict by the check made without serde (every number of `r`, tested
    // against the serde walk number by number).
    r.audit = crate::finite::Verdict::from_finite(all_finite(&r));
    STORE.with_borrow_mut(|st| st.keep(print, key, r.clone()));
    r
}

/// Whether every number of `r` is finite, as the audit's walk of its serde form finds it
/// (every field named, so that a field added to a result fails to compile here until it is
/// checked or said to hold no number): the walk through serde was a third of a new result's
/// cost to the store beyond the methods themselves.
fn all_finite(r: &ScuffingResult) -> bool {
    let ScuffingResult { mesh: _, edition: _, common, flash, integral, notes, audit: _ } = r;
    let super::Common {
        u,
        rho_c1_mm,
        rho_red_c_mm,
        eps,
        eps_alpha,
        gamma_a_e,
        w_bt_n_mm,
        k_b_gamma,
        x_m,
        x_alpha_beta,
        v_sum_c_m_s,
        x_r,
        eta_oil_mpa_s,
        internal: _,
    } = common;
    let super::flash::Flash {
        mu_m,
        x_r: flash_x_r,
        x_l,
        x_j,
        c_eff_um,
        x_mp,
        theta_flm_k,
        theta_m_c,
        theta_b_max_c,
        gamma_of_max,
        theta_s_c,
        s_b,
        s_b_min,
        points,
    } = flash;
    let super::integral::Integral {
        mu_mc,
        x_l: integral_x_l,
        x_be,
        x_eps,
        x_ca,
        c_eff_um: integral_c_eff_um,
        x_q,
        x_e,
        theta_fla_e_k,
        theta_flaint_k,
        theta_m_c: integral_theta_m_c,
        theta_int_c,
        t_1t_nm,
        theta_int_s_c,
        s_int,
        s_sl,
        s_int_min,
    } = integral;
    let numbers = [
        u,
        rho_c1_mm,
        rho_red_c_mm,
        &eps[0],
        &eps[1],
        eps_alpha,
        &gamma_a_e[0],
        &gamma_a_e[1],
        w_bt_n_mm,
        k_b_gamma,
        x_m,
        x_alpha_beta,
        v_sum_c_m_s,
        x_r,
        eta_oil_mpa_s,
        mu_m,
        flash_x_r,
        x_l,
        x_j,
        c_eff_um,
        x_mp,
        theta_flm_k,
        theta_m_c,
        theta_b_max_c,
        gamma_of_max,
        theta_s_c,
        s_b,
        s_b_min,
        mu_mc,
        integral_x_l,
        x_be,
        x_eps,
        x_ca,
        integral_c_eff_um,
        x_q,
        x_e,
        theta_fla_e_k,
        theta_flaint_k,
        integral_theta_m_c,
        theta_int_c,
        t_1t_nm,
        theta_int_s_c,
        s_int,
        s_sl,
        s_int_min,
    ];
    let point_finite = |p: &super::flash::PathPoint| {
        let super::flash::PathPoint { gamma, x_gamma, x_j, x_g, theta_fl_c, theta_b_c } = p;
        [gamma, x_gamma, x_j, x_g, theta_fl_c, theta_b_c].iter().all(|v| v.is_finite())
    };
    numbers.iter().all(|v| v.is_finite())
        && points.iter().all(point_finite)
        && crate::finite::Finite::is_finite(notes.as_slice())
}

/// The inputs of the result in the ring's first slot (the oldest until the ring wraps), for
/// tests that need a real mesh.
#[cfg(test)]
pub(crate) fn a_key() -> Option<(ScuffingMesh, Settings)> {
    STORE.with_borrow(|st| st.ring.first().map(|(_, (m, s, _), _)| (*m, *s)))
}

/// How many results this thread keeps (for tests).
#[cfg(test)]
pub(crate) fn len() -> usize {
    STORE.with_borrow(|st| st.ring.len())
}

/// Forgets every kept result on this thread.
pub(crate) fn clear() {
    STORE.with_borrow_mut(|st| {
        st.ring.clear();
        st.index.clear();
        st.next = 0;
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mesh and settings the store can rate: the pair of designs/ngw-study.toml's stage as a
    /// sweep first meets it.
    fn a_case() -> (ScuffingMesh, Settings) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw-study.toml");
        let d = crate::design::parse("designs/ngw-study.toml", &std::fs::read_to_string(path).unwrap()).unwrap();
        crate::rating::reuse::within(|| {
            clear();
            crate::analyse(d);
            let k = a_key().expect("the study's stage is checked for scuffing");
            clear();
            k
        })
    }

    /// Serialised with its notes (serde: every number's shortest round-trip form).
    fn text(r: &ScuffingResult) -> String {
        serde_json::to_string(r).unwrap()
    }

    #[test]
    fn a_kept_result_is_taken_only_for_the_same_input_and_is_the_fresh_one() {
        // Each input differs from the base in one field that the methods read; with a key that
        // missed it (a fingerprint that decided, or a comparison of part of the input) the
        // store would hand back the base's result, which differs from the fresh one.
        let (m, s) = a_case();
        let mut others: Vec<(&str, ScuffingMesh, Settings)> = Vec::new();
        let mut x = m;
        x.tip_relief_um += 5.0;
        others.push(("C_a", x, s));
        let mut x = m;
        x.b_m[1] *= 1.1;
        others.push(("B_M of gear 2", x, s));
        let mut x = m;
        x.c_gamma_alpha *= 0.8;
        others.push(("c_γα", x, s));
        let mut x = m;
        x.eps_beta *= 0.5;
        others.push(("ε_β", x, s));
        let mut x = m;
        x.tip_diameters_mm[0] *= 1.01;
        others.push(("d_a1", x, s));
        let mut x = m;
        x.pinion_drives = !x.pinion_drives;
        others.push(("which drives", x, s));
        let mut x = s;
        x.lubricant.fzg_load_stage -= 2;
        others.push(("FZG stage", m, x));
        let mut x = s;
        x.x_w *= 0.9;
        others.push(("X_W", m, x));
        let mut x = s;
        x.lubricant.nu100_mm2_s *= 1.1;
        others.push(("ν100", m, x));
        let fresh: Vec<String> = others.iter().map(|(_, m, s)| text(&super::super::rate(m, s))).collect();
        let base = text(&super::super::rate(&m, &s));
        crate::rating::reuse::within(|| {
            clear();
            // Not quiet: the notes are kept and taken.
            let first = rate(&m, &s);
            assert_eq!(text(&first), base);
            assert!(!first.notes.is_empty());
            assert!(first.audit.finite(), "made in a sweep, with its verdict");
            assert_eq!(text(&rate(&m, &s)), base, "taken");
            for ((what, m, s), fresh) in others.iter().zip(&fresh) {
                assert_ne!(fresh, &base, "{what} changes the result");
                assert_eq!(&text(&rate(m, s)), fresh, "{what}: computed, not the base's");
                assert_eq!(&text(&rate(m, s)), fresh, "{what}: taken");
            }
            assert_eq!(len(), 1 + others.len());
            // Each is still found by the index, not only kept in the ring: a fingerprint of
            // part of the key gave inputs that differ in the rest one slot of the index, the
            // later evicting the earlier (review-16 F1).
            STORE.with_borrow(|st| {
                for (what, m, s) in std::iter::once(&("the base", m, s)).chain(&others) {
                    let key = (*m, *s, false);
                    assert!(st.find(fingerprint(&key), &key).is_some(), "{what}: found by the index");
                }
            });
            // Quiet: no notes, and the same numbers; a quiet result is not taken by a run that
            // is not quiet.
            let quiet = crate::with_quiet(|| rate(&m, &s));
            assert!(quiet.notes.is_empty());
            assert_eq!(text(&ScuffingResult { notes: first.notes.clone(), ..quiet.clone() }), base);
            assert_eq!(len(), 2 + others.len(), "the quiet switch is part of the key");
            assert!(crate::with_quiet(|| rate(&m, &s)).notes.is_empty());
            assert_eq!(text(&rate(&m, &s)), base);
            clear();
        });
    }

    /// Every number of `r`, each once (a field forgotten here leaves a number of the serde
    /// form unmarked, which the test below finds).
    fn numbers_mut(r: &mut ScuffingResult) -> Vec<&mut f64> {
        let c = &mut r.common;
        let mut v: Vec<&mut f64> = vec![&mut c.u, &mut c.rho_c1_mm, &mut c.rho_red_c_mm, &mut c.eps_alpha];
        v.extend(c.eps.iter_mut().chain(c.gamma_a_e.iter_mut()));
        v.extend([
            &mut c.w_bt_n_mm,
            &mut c.k_b_gamma,
            &mut c.x_m,
            &mut c.x_alpha_beta,
            &mut c.v_sum_c_m_s,
            &mut c.x_r,
            &mut c.eta_oil_mpa_s,
        ]);
        let f = &mut r.flash;
        v.extend([
            &mut f.mu_m,
            &mut f.x_r,
            &mut f.x_l,
            &mut f.x_j,
            &mut f.c_eff_um,
            &mut f.x_mp,
            &mut f.theta_flm_k,
            &mut f.theta_m_c,
            &mut f.theta_b_max_c,
            &mut f.gamma_of_max,
            &mut f.theta_s_c,
            &mut f.s_b,
            &mut f.s_b_min,
        ]);
        for p in &mut f.points {
            v.extend([&mut p.gamma, &mut p.x_gamma, &mut p.x_j, &mut p.x_g, &mut p.theta_fl_c, &mut p.theta_b_c]);
        }
        let i = &mut r.integral;
        v.extend([
            &mut i.mu_mc,
            &mut i.x_l,
            &mut i.x_be,
            &mut i.x_eps,
            &mut i.x_ca,
            &mut i.c_eff_um,
            &mut i.x_q,
            &mut i.x_e,
            &mut i.theta_fla_e_k,
            &mut i.theta_flaint_k,
            &mut i.theta_m_c,
            &mut i.theta_int_c,
            &mut i.t_1t_nm,
            &mut i.theta_int_s_c,
            &mut i.s_int,
            &mut i.s_sl,
            &mut i.s_int_min,
        ]);
        v
    }

    /// Every number of a JSON value.
    fn json_numbers(v: &serde_json::Value, out: &mut Vec<f64>) {
        match v {
            serde_json::Value::Number(n) => out.push(n.as_f64().unwrap()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| json_numbers(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| json_numbers(x, out)),
            _ => {}
        }
    }

    #[test]
    fn a_result_s_verdict_is_the_audit_walk_s_number_by_number() {
        // The store's verdict of a new result (`all_finite`) against the audit's own walk
        // through serde (`finite::walk_is_finite`, the named source): first every number of
        // the serde form marked by its own value, to show `numbers_mut` holds each once; then
        // each in turn NaN or infinite, which both must call not finite. With a field left
        // out of `all_finite`, the result with that field NaN is called finite (tried).
        let (m, s) = a_case();
        let base = super::super::rate(&m, &s);
        assert!(all_finite(&base) && crate::finite::walk_is_finite(&base));
        let mut marked = base.clone();
        let n = {
            let v = numbers_mut(&mut marked);
            let n = v.len();
            for (k, x) in v.into_iter().enumerate() {
                *x = k as f64 + 0.5;
            }
            n
        };
        let mut seen = Vec::new();
        json_numbers(&serde_json::to_value(&marked).unwrap(), &mut seen);
        seen.sort_by(f64::total_cmp);
        assert_eq!(seen, (0..n).map(|k| k as f64 + 0.5).collect::<Vec<_>>(), "every number once");
        for k in 0..n {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut r = base.clone();
                *numbers_mut(&mut r).swap_remove(k) = bad;
                assert!(!crate::finite::walk_is_finite(&r), "number {k} is one the walk reads");
                assert!(!all_finite(&r), "number {k} = {bad}");
            }
        }
    }

    #[test]
    fn the_store_keeps_its_newest_results_and_finds_each() {
        // More inputs than it keeps: the oldest are overwritten, every newer one is found (a
        // result taken is the fresh one), and the index never points at an overwritten slot.
        let (m, s) = a_case();
        let input = |i: usize| {
            let mut x = m;
            x.f_t_n *= 1.0 + i as f64 * 1e-3;
            x
        };
        let n = KEPT + 40;
        crate::rating::reuse::within(|| {
            clear();
            for i in 0..n {
                rate(&input(i), &s);
            }
            assert_eq!(len(), KEPT);
            STORE.with_borrow(|st| {
                for i in 0..n {
                    let key = (input(i), s, false);
                    let kept = st.find(fingerprint(&key), &key);
                    assert_eq!(kept.is_some(), i >= n - KEPT, "input {i}");
                    if let Some(r) = kept {
                        assert_eq!(text(&r), text(&super::super::rate(&key.0, &s)), "input {i}");
                    }
                }
                assert_eq!(st.index.len(), KEPT);
            });
            clear();
        });
    }
}
