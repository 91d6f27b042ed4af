//! The sweep's reuse of results whose inputs did not change (issue 14): a what-if worker runs
//! variant after variant of one design, and most stages see the same inputs in each (a sweep
//! of `rating.life_h` changes no force, speed or geometry, so no scuffing temperature). Within
//! [`within`] a stage asks [`Recent::get_or`] for its result by the exact values it is computed
//! from; outside it (every `check`, every test) nothing is kept and each result is computed.
//!
//! The key is the whole input, compared for equality, so a hit returns what the computation
//! would return: the rule of what depends on what needs no upkeep. A stage keeps its few
//! most recent entries, so memory stays flat in the variant count.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::thread::LocalKey;

/// Runs `f` with reuse switched on for this thread (a sweep's worker wraps its loop in it).
/// The switch is [`crate::quiet::with_reuse`]'s, which the tooth-count search reads too.
pub fn within<T>(f: impl FnOnce() -> T) -> T {
    crate::quiet::with_reuse(f)
}

/// Whether reuse is on for this thread.
pub fn on() -> bool {
    crate::quiet::reuse_on()
}

/// The most recent results of one stage, by their inputs.
pub struct Recent<K, V> {
    entries: VecDeque<(K, V)>,
    /// Where the next lookup starts: a variant asks in the same order as the one before it, so
    /// the entry after the last hit is almost always the one asked for.
    next: usize,
    capacity: usize,
}

impl<K: PartialEq, V: Clone> Recent<K, V> {
    /// An empty store keeping at most `capacity` entries.
    pub const fn new(capacity: usize) -> Recent<K, V> {
        Recent { entries: VecDeque::new(), next: 0, capacity }
    }

    fn find(&mut self, key: &K) -> Option<usize> {
        let n = self.entries.len();
        (0..n).map(|k| (self.next + k) % n).find(|&i| self.entries[i].0 == *key)
    }

    /// The result for `key` from `store` when reuse is on and it was computed before, else
    /// `compute()` (kept when reuse is on).
    pub(crate) fn get_or(store: &'static LocalKey<RefCell<Recent<K, V>>>, key: K, compute: impl FnOnce() -> V) -> V {
        if !on() {
            return compute();
        }
        let hit = store.with_borrow_mut(|s| {
            s.find(&key).map(|i| {
                s.next = i + 1;
                s.entries[i].1.clone()
            })
        });
        if let Some(v) = hit {
            return v;
        }
        let v = compute();
        store.with_borrow_mut(|s| {
            if s.entries.len() >= s.capacity {
                s.entries.pop_front();
            }
            s.entries.push_back((key, v.clone()));
            s.next = s.entries.len();
        });
        v
    }

    /// [`Recent::get_or`] for a key that is costly to build (it owns what the input
    /// borrows): `matches` compares an entry's key with the input, and `key` builds one only
    /// when the result is computed.
    pub fn get_or_by(
        store: &'static LocalKey<RefCell<Recent<K, V>>>,
        matches: impl Fn(&K) -> bool,
        key: impl FnOnce() -> K,
        compute: impl FnOnce() -> V,
    ) -> V {
        if !on() {
            return compute();
        }
        let hit = store.with_borrow_mut(|s| {
            let n = s.entries.len();
            (0..n).map(|k| (s.next + k) % n).find(|&i| matches(&s.entries[i].0)).map(|i| {
                s.next = i + 1;
                s.entries[i].1.clone()
            })
        });
        if let Some(v) = hit {
            return v;
        }
        let v = compute();
        let k = key();
        store.with_borrow_mut(|s| {
            if s.entries.len() >= s.capacity {
                s.entries.pop_front();
            }
            s.entries.push_back((k, v.clone()));
            s.next = s.entries.len();
        });
        v
    }

    /// How many entries are kept (for tests).
    #[cfg(test)]
    pub(crate) fn entries_len(&self) -> usize {
        self.entries.len()
    }

    /// Forgets every entry (after a panic in a worker, whose entries may be half made).
    pub fn clear(store: &'static LocalKey<RefCell<Recent<K, V>>>) {
        store.with_borrow_mut(|s| {
            s.entries.clear();
            s.next = 0;
        });
    }
}

/// A scuffing result's key: a fingerprint of the mesh first, then the mesh and the settings.
/// Equal meshes have equal fingerprints (the bits of a few of its numbers: only +0 and −0 are
/// equal numbers of other bits, and they merely miss), so the key still compares the whole
/// input; the fingerprint first makes a lookup that misses, as each of a new gear set's does
/// in a ratio sweep, one comparison per entry instead of a dozen fields.
type ScuffingKey = (u64, super::scuffing::ScuffingMesh, super::scuffing::Settings);

fn fingerprint(m: &super::scuffing::ScuffingMesh) -> u64 {
    m.f_t_n.to_bits()
        ^ m.v_m_s.to_bits().rotate_left(13)
        ^ m.teeth[0].to_bits().rotate_left(29)
        ^ m.teeth[1].to_bits().rotate_left(43)
        ^ m.center_distance_mm.to_bits().rotate_left(53)
}

thread_local! {
    static SCUFFING: RefCell<Recent<ScuffingKey, super::scuffing::ScuffingResult>> =
        const { RefCell::new(Recent::new(256)) };
}

/// [`super::scuffing::rate`], reused in a sweep when the mesh and settings are those of an
/// earlier variant (both methods' 400-point walks along the path of contact are most of a
/// drivetrain variant otherwise).
pub fn scuffing(m: &super::scuffing::ScuffingMesh, s: &super::scuffing::Settings) -> super::scuffing::ScuffingResult {
    Recent::get_or(&SCUFFING, (fingerprint(m), *m, *s), || {
        // In a sweep, audited once, when made: the audit of each variant takes the verdict
        // (outside one the result is not reused, and the audit walks it as before).
        let mut r = super::scuffing::rate(m, s);
        if on() {
            r.audit = crate::finite::Verdict::of(&r);
        }
        r
    })
}

// A reused scuffing result is walked by the audit only when its verdict does not say finite
// (outside a sweep, or when it held a NaN or an infinity when it was made).
impl crate::finite::Finite for super::scuffing::ScuffingResult {
    fn is_finite(&self) -> bool {
        self.audit.finite() || crate::finite::walk_is_finite(self)
    }
}

/// What a mesh's preparation reads of one gear's input: [`super::GearInput`] without its
/// load cycles, owned.
#[derive(Debug, Clone, PartialEq)]
struct GearKey {
    gear: crate::gears::mesh::CutGear,
    material: super::materials::Material,
    sigma_hlim_mpa: f64,
    sigma_flim_mpa: f64,
    accuracy_grade: u32,
    flank_rz_um: f64,
    root_rz_um: f64,
    alternating_bending: bool,
    overrides: super::Overrides,
    blank: super::Blank,
    tolerances: super::GivenTolerances,
}

impl GearKey {
    /// Whether `g` prepares as this key (every field named: a field added to the input fails
    /// to compile here until it is part of the key or said to be unused).
    fn matches(&self, g: &super::GearInput) -> bool {
        let super::GearInput {
            gear,
            material,
            sigma_hlim_mpa,
            sigma_flim_mpa,
            accuracy_grade,
            flank_rz_um,
            root_rz_um,
            load_cycles: _,
            alternating_bending,
            overrides,
            blank,
            tolerances,
        } = g;
        self.gear == *gear
            && self.sigma_hlim_mpa == *sigma_hlim_mpa
            && self.sigma_flim_mpa == *sigma_flim_mpa
            && self.accuracy_grade == *accuracy_grade
            && self.flank_rz_um == *flank_rz_um
            && self.root_rz_um == *root_rz_um
            && self.alternating_bending == *alternating_bending
            && self.blank == *blank
            && self.tolerances == *tolerances
            && self.overrides == **overrides
            && self.material == **material
    }

    fn of(g: &super::GearInput) -> GearKey {
        GearKey {
            gear: g.gear,
            material: g.material.clone(),
            sigma_hlim_mpa: g.sigma_hlim_mpa,
            sigma_flim_mpa: g.sigma_flim_mpa,
            accuracy_grade: g.accuracy_grade,
            flank_rz_um: g.flank_rz_um,
            root_rz_um: g.root_rz_um,
            alternating_bending: g.alternating_bending,
            overrides: g.overrides.clone(),
            blank: g.blank,
            tolerances: g.tolerances,
        }
    }
}

/// What [`super::Method::prepare`] reads of a pair's input: [`super::PairInput`] without its
/// load case ([`super::PairInput::load`]), owned.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PairKey {
    method: super::Method,
    gears: [GearKey; 2],
    mesh: crate::gears::mesh::Mesh,
    k_gamma: f64,
    dynamics: super::Dynamics,
    nu40_mm2_s: f64,
    tip_relief_um: Option<f64>,
    misalignment_um: Option<f64>,
    rack: (f64, f64),
    internal_form: super::iso6336_3::InternalToothForm,
    s_min: (f64, f64),
    beyond: super::life::BeyondEndurance,
    alternating_factor: f64,
    overrides: super::Overrides,
    root_forms: Option<[super::iso6336_3::RootForm; 2]>,
}

impl PairKey {
    /// Whether `p` prepares as this key (every field named, as in [`GearKey::matches`]).
    pub(crate) fn matches(&self, method: super::Method, p: &super::PairInput) -> bool {
        let super::PairInput {
            g1,
            g2,
            mesh,
            f_t_n: _,
            n1_rpm: _,
            k_a: _,
            k_gamma,
            dynamics,
            nu40_mm2_s,
            tip_relief_um,
            misalignment_um,
            rack,
            internal_form,
            s_min,
            beyond,
            alternating_factor,
            overrides,
            root_forms,
        } = p;
        self.method == method
            && self.k_gamma == *k_gamma
            && self.dynamics == *dynamics
            && self.nu40_mm2_s == *nu40_mm2_s
            && self.tip_relief_um == *tip_relief_um
            && self.misalignment_um == *misalignment_um
            && self.rack == *rack
            && self.internal_form == *internal_form
            && self.s_min == *s_min
            && self.beyond == *beyond
            && self.alternating_factor == *alternating_factor
            && self.root_forms == *root_forms
            && self.overrides == **overrides
            && self.mesh == *mesh
            && self.gears[0].matches(g1)
            && self.gears[1].matches(g2)
    }

    pub(crate) fn of(method: super::Method, p: &super::PairInput) -> PairKey {
        PairKey {
            method,
            gears: [GearKey::of(&p.g1), GearKey::of(&p.g2)],
            mesh: p.mesh.clone(),
            k_gamma: p.k_gamma,
            dynamics: p.dynamics,
            nu40_mm2_s: p.nu40_mm2_s,
            tip_relief_um: p.tip_relief_um,
            misalignment_um: p.misalignment_um,
            rack: p.rack,
            internal_form: p.internal_form,
            s_min: p.s_min,
            beyond: p.beyond,
            alternating_factor: p.alternating_factor,
            overrides: p.overrides.clone(),
            root_forms: p.root_forms,
        }
    }
}

thread_local! {
    static PREPARED: RefCell<Recent<PairKey, super::PreparedMesh>> = const { RefCell::new(Recent::new(16)) };
}

/// A prepared mesh ([`super::Method::prepare`]: its tooth forms, tolerances and stiffness),
/// reused in a sweep when the pair's input but for its load case is that of an earlier
/// variant (the stage's two meshes and the duty's two, each variant).
pub fn prepared(
    method: super::Method,
    p: &super::PairInput,
    compute: impl FnOnce() -> super::PreparedMesh,
) -> super::PreparedMesh {
    Recent::get_or_by(&PREPARED, |k| k.matches(method, p), || PairKey::of(method, p), compute)
}

/// The inputs of a scuffing result kept on this thread (for tests that need a real mesh).
#[cfg(test)]
pub(crate) fn a_scuffing_key() -> Option<(super::scuffing::ScuffingMesh, super::scuffing::Settings)> {
    SCUFFING.with_borrow(|s| s.entries.front().map(|((_, m, s), _)| (*m, *s)))
}

/// Forgets every stage's entries on this thread.
pub fn clear() {
    Recent::clear(&SCUFFING);
    Recent::clear(&PREPARED);
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    thread_local! {
        static T: RefCell<Recent<u32, u32>> = const { RefCell::new(Recent::new(2)) };
    }

    #[test]
    fn computes_outside_a_sweep_and_reuses_inside() {
        let calls = Cell::new(0);
        let f = |k: u32| {
            Recent::get_or(&T, k, || {
                calls.set(calls.get() + 1);
                k * 10
            })
        };
        assert_eq!((f(1), f(1)), (10, 10));
        assert_eq!(calls.get(), 2, "outside `within` nothing is kept");
        within(|| {
            assert_eq!((f(1), f(1), f(2), f(1)), (10, 10, 20, 10));
            assert_eq!(calls.get(), 4, "1 and 2 computed once each");
            // A third key pushes out the oldest (capacity 2).
            assert_eq!(f(3), 30);
            assert_eq!(f(1), 10);
            assert_eq!(calls.get(), 6);
        });
        assert!(!on());
    }

    #[test]
    fn a_prepared_mesh_is_reused_for_another_load_and_not_for_another_gear() {
        use crate::rating::iso6336_2006::fixture::spur_18_37;
        use crate::rating::{Method, PairLoad};
        let p = spur_18_37(&[]);
        let load = PairLoad { f_t_n: 1500.0, n1_rpm: 700.0, k_a: 1.25, load_cycles: [2e5, 1e5] };
        let fresh = Method::default().prepare(&p).rate(&load);
        // Another load case of the same mesh, and a harder material of the pinion.
        let other = super::super::PairInput { f_t_n: 9000.0, n1_rpm: 3000.0, k_a: 1.5, ..spur_18_37(&[]) };
        let mut harder = spur_18_37(&[]);
        harder.g1.sigma_hlim_mpa = 1650.0;
        let fresh_harder = Method::default().prepare(&harder).rate(&load);
        assert_ne!(fresh_harder.gears[0].s_h, fresh.gears[0].s_h);
        within(|| {
            clear();
            let first = Method::default().prepare(&p);
            assert_eq!(PREPARED.with_borrow(|s| s.entries.len()), 1);
            // The load is no part of the key: the same entry, and the same rating.
            let again = Method::default().prepare(&other);
            assert_eq!(PREPARED.with_borrow(|s| s.entries.len()), 1);
            assert_eq!(again.rate(&load).gears[0].factors, fresh.gears[0].factors);
            assert_eq!(first.rate(&load).gears[1].s_f, fresh.gears[1].s_f);
            // σ_Hlim is: a second entry, rated as it would be afresh.
            let h = Method::default().prepare(&harder);
            assert_eq!(PREPARED.with_borrow(|s| s.entries.len()), 2);
            assert_eq!(h.rate(&load).gears[0].s_h, fresh_harder.gears[0].s_h);
            clear();
        });
    }
}
