//! The finiteness audit: walks any `Serialize` value and finds the first NaN or infinity, with
//! the dotted path of the field that holds it (`load_cases[2].outer.motor_torque_nm`).
//!
//! It is a serde `Serializer` that writes nothing: it visits every number the JSON document
//! would carry and stops at the first non-finite one. Every field a stage adds is audited
//! without the audit knowing it. A first walk keeps no path at all (no segment pushed, no map
//! key turned into text: a sweep audits every variant, and almost every one is finite); only
//! when it finds a non-finite number does a second walk record the path to it.

use std::fmt;

use serde::Serialize;
use serde::ser;

/// A result that can say whether every number it holds is finite without a walk through serde
/// (issue 14: a sweep audits every variant, and the serde walk of the duty's bins and the
/// stage's rating rows was most of the audit). An implementation names every field of the type
/// (`let T { a, b, label: _ } = self`), so that a field added to the type fails to compile
/// until it is checked or said to hold no number. The audit's first walk uses it, through
/// [`audited`] and the sweep's own checks (`whatif::audit`, `design::partial`); the second walk,
/// which names the field, always takes the serde form.
pub trait Finite {
    /// Whether every number in `self` is finite.
    fn is_finite(&self) -> bool;
}

impl Finite for f64 {
    #[inline]
    fn is_finite(&self) -> bool {
        f64::is_finite(*self)
    }
}

impl<T: Finite> Finite for Option<T> {
    #[inline]
    fn is_finite(&self) -> bool {
        self.as_ref().is_none_or(T::is_finite)
    }
}

impl<T: Finite> Finite for [T] {
    #[inline]
    fn is_finite(&self) -> bool {
        self.iter().all(T::is_finite)
    }
}

impl<T: Finite> Finite for Vec<T> {
    #[inline]
    fn is_finite(&self) -> bool {
        self.as_slice().is_finite()
    }
}

impl<T: Finite, const N: usize> Finite for [T; N] {
    #[inline]
    fn is_finite(&self) -> bool {
        self.as_slice().is_finite()
    }
}

impl<A: Finite, B: Finite> Finite for (A, B) {
    #[inline]
    fn is_finite(&self) -> bool {
        self.0.is_finite() && self.1.is_finite()
    }
}

/// A check holds no number: its name and detail are text, its verdict a bool (every field
/// named, so that a number added to it must be audited here).
impl Finite for crate::check::Check {
    fn is_finite(&self) -> bool {
        let crate::check::Check { name: _, pass: _, detail: _ } = self;
        true
    }
}

/// A note holds no number: a severity, its text and its clause.
impl Finite for crate::check::Note {
    fn is_finite(&self) -> bool {
        let crate::check::Note { severity, text: _, clause: _ } = self;
        match severity {
            crate::check::Severity::Error | crate::check::Severity::Warning | crate::check::Severity::Info => true,
        }
    }
}

/// Whether `value` was found finite when it was made: a result a sweep reuses from an earlier
/// variant ([`crate::rating::reuse`]) is audited once, when it is computed, and carries the
/// verdict, so the audit of each later variant that reuses it need not walk it again (issue
/// 14). The default, "not audited", makes the audit walk the value as any other; a value
/// holds a verdict only once it is final (nothing changes it after [`Verdict::of`], or after
/// `Verdict::from_finite`, the crate's own checks made without serde).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Verdict {
    finite: bool,
}

impl Verdict {
    /// The verdict of the audit's first walk over `value`.
    pub fn of<T: Serialize + ?Sized>(value: &T) -> Verdict {
        Verdict { finite: walk_is_finite(value) }
    }

    /// The verdict `finite` of a value's [`Finite`]-style check made without serde (its
    /// caller's word that the check reads every number the value serialises).
    pub(crate) fn from_finite(finite: bool) -> Verdict {
        Verdict { finite }
    }

    /// Whether the value was audited and every number in it was finite.
    pub fn finite(self) -> bool {
        self.finite
    }
}

/// The audit's first walk over `value`: whether every number in it is finite (a sum that
/// overflows, such as [`crate::rating::Factors`]' stand-in, counts as not).
pub fn walk_is_finite<T: Serialize + ?Sized>(value: &T) -> bool {
    let _on = FirstWalk::begin();
    value.serialize(&mut Audit { track: false, path: Vec::new(), found: None }).is_ok()
}

thread_local! {
    /// Whether this thread is in the audit's first walk ([`walk_is_finite`]).
    static FIRST_WALK: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// The first walk marked on while it lasts (and the mark as it was restored after, should a
/// walk ever start inside another).
struct FirstWalk(bool);

impl FirstWalk {
    fn begin() -> FirstWalk {
        FirstWalk(FIRST_WALK.replace(true))
    }
}

impl Drop for FirstWalk {
    fn drop(&mut self) {
        FIRST_WALK.set(self.0);
    }
}

/// Whether the serializer `s` is the audit's first walk, to which a type may give a one-number
/// stand-in for its fields ([`audited`], `rating::Factors`): the audit's serializer is the one
/// that is not human-readable, and it says so only while [`walk_is_finite`] runs on this thread.
/// Any other compact serializer (bincode, postcard, CBOR: none is the crate's, but a library
/// caller may use one) is not human-readable either, and gets every field as the JSON has it.
#[inline]
pub(crate) fn is_first_walk<S: ser::Serializer>(s: &S) -> bool {
    !s.is_human_readable() && FIRST_WALK.get()
}

/// Whether every number of `value`'s serde form is finite, walked as the audit's second walk
/// walks it (every field as the JSON has it, no [`audited`] stand-in and no compact form): the
/// named source that the tests of a [`Finite`] impl compare it with, where the first walk
/// would read the impl itself.
#[cfg(test)]
pub(crate) fn serde_form_is_finite<T: Serialize + ?Sized>(value: &T) -> bool {
    value.serialize(&mut Audit { track: true, path: Vec::new(), found: None }).is_ok()
}

/// A field's serializer (`#[serde(serialize_with = "crate::finite::audited")]`): the field's
/// own serde form for every serializer but the audit's first walk (`is_first_walk`), which
/// gets one number, NaN when [`Finite::is_finite`] says some number is not finite and 0
/// otherwise. The second walk then names the field from the serde form.
pub fn audited<T: Serialize + Finite + ?Sized, S: ser::Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
    if is_first_walk(&s) { s.serialize_f64(if value.is_finite() { 0.0 } else { f64::NAN }) } else { value.serialize(s) }
}

/// The first non-finite number found: where, and what it was.
#[derive(Debug, Clone, PartialEq)]
pub struct NonFinite {
    /// Dotted path of the field, such as `rating.meshes[0].cases[3].sigma_h_mpa`.
    pub path: String,
    /// The value (NaN, inf or -inf).
    pub value: f64,
}

/// The first non-finite number in `value`, if any.
pub(crate) fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<NonFinite> {
    if walk_is_finite(value) {
        return None;
    }
    let mut a = Audit { track: true, path: Vec::new(), found: None };
    match value.serialize(&mut a) {
        Ok(()) | Err(Stop::Found) => a.found,
        Err(Stop::Custom) => None,
    }
}

/// Why the walk stopped early.
#[derive(Debug)]
enum Stop {
    /// A non-finite number was found.
    Found,
    /// A type's own `Serialize` failed (not a number problem).
    Custom,
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("finiteness audit stopped")
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<T: fmt::Display>(_: T) -> Self {
        Stop::Custom
    }
}

enum Seg {
    Field(&'static str),
    Key(String),
    Index(usize),
}

struct Audit {
    /// Whether the path is recorded (the second walk) or not (the first).
    track: bool,
    path: Vec<Seg>,
    found: Option<NonFinite>,
}

impl Audit {
    #[inline]
    fn number(&mut self, v: f64) -> Result<(), Stop> {
        if v.is_finite() { Ok(()) } else { self.non_finite(v) }
    }

    #[cold]
    #[inline(never)]
    fn non_finite(&mut self, v: f64) -> Result<(), Stop> {
        if !self.track {
            return Err(Stop::Found);
        }
        let mut path = String::new();
        for s in &self.path {
            match s {
                Seg::Field(f) => {
                    if !path.is_empty() {
                        path.push('.');
                    }
                    path.push_str(f);
                }
                Seg::Key(k) => {
                    if !path.is_empty() {
                        path.push('.');
                    }
                    path.push_str(k);
                }
                Seg::Index(i) => path.push_str(&format!("[{i}]")),
            }
        }
        self.found = Some(NonFinite { path, value: v });
        Err(Stop::Found)
    }

    #[inline]
    fn nested<T: Serialize + ?Sized>(&mut self, seg: Seg, value: &T) -> Result<(), Stop> {
        if !self.track {
            return value.serialize(&mut *self);
        }
        self.path.push(seg);
        let r = value.serialize(&mut *self);
        self.path.pop();
        r
    }
}

/// The sequence, tuple and map walkers: they count elements for the path.
struct Items<'a> {
    audit: &'a mut Audit,
    index: usize,
    key: Option<String>,
}

macro_rules! ok_types {
    ($($f:ident: $t:ty),*) => {
        $(fn $f(self, _: $t) -> Result<(), Stop> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut Audit {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Items<'a>;
    type SerializeTuple = Items<'a>;
    type SerializeTupleStruct = Items<'a>;
    type SerializeTupleVariant = Items<'a>;
    type SerializeMap = Items<'a>;
    type SerializeStruct = Items<'a>;
    type SerializeStructVariant = Items<'a>;

    ok_types!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_i128: i128, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64,
        serialize_u128: u128, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);

    /// The first walk asks only whether some number is not finite: a type may give a compact
    /// stand-in (`rating::Factors` gives the sum of its values); the second walk, which names
    /// the field, takes the form the JSON has.
    fn is_human_readable(&self) -> bool {
        self.track
    }
    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.number(v)
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, value: &T) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        self.nested(Seg::Field(variant), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Items<'a>, Stop> {
        Ok(Items { audit: self, index: 0, key: None })
    }
    fn serialize_tuple(self, _: usize) -> Result<Items<'a>, Stop> {
        Ok(Items { audit: self, index: 0, key: None })
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Items<'a>, Stop> {
        Ok(Items { audit: self, index: 0, key: None })
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Items<'a>, Stop> {
        Ok(Items { audit: self, index: 0, key: None })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Items<'a>, Stop> {
        Ok(Items { audit: self, index: 0, key: None })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Items<'a>, Stop> {
        Ok(Items { audit: self, index: 0, key: None })
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Items<'a>, Stop> {
        Ok(Items { audit: self, index: 0, key: None })
    }
}

impl Items<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        let i = self.index;
        self.index += 1;
        self.audit.nested(Seg::Index(i), value)
    }
}

impl ser::SerializeSeq for Items<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.element(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeTuple for Items<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.element(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Items<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.element(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Items<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.element(value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeMap for Items<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Stop> {
        // A map key is shown as JSON would print it; a number key is audited too.
        key.serialize(&mut *self.audit)?;
        if !self.audit.track {
            return Ok(());
        }
        self.key = Some(
            serde_json::to_value(key)
                .map_or_else(|_| "?".to_string(), |v| v.as_str().map_or_else(|| v.to_string(), str::to_string)),
        );
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        let k = self.key.take().unwrap_or_default();
        self.audit.nested(Seg::Key(k), value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStruct for Items<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Stop> {
        self.audit.nested(Seg::Field(key), value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Items<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Stop> {
        self.audit.nested(Seg::Field(key), value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Side {
        torque_nm: f64,
        label: String,
    }

    #[derive(Serialize)]
    struct Case {
        name: String,
        sides: Vec<Side>,
        pair: (f64, f64),
        limit: Option<f64>,
    }

    /// A field behind [`audited`] (review-21a F1).
    #[derive(Serialize)]
    struct Holder {
        #[serde(serialize_with = "audited")]
        inner: Inner,
    }

    #[derive(Serialize)]
    struct Inner {
        x_mm: f64,
    }

    impl Finite for Inner {
        fn is_finite(&self) -> bool {
            self.x_mm.is_finite()
        }
    }

    /// A compact serializer other than the audit's first walk (serde_test's `compact()`: not
    /// human-readable, as bincode, postcard and CBOR are) gets every field behind `audited` and
    /// every factor of a `Factors` as the JSON has them, not the first walk's one-number
    /// stand-in; inside the first walk the stand-in still stands (its verdict is the field's).
    #[test]
    fn only_the_first_walk_gets_the_one_number_stand_in() {
        use serde_test::{Configure, Token, assert_ser_tokens};
        let h = Holder { inner: Inner { x_mm: 1.5 } };
        let whole = [
            Token::Struct { name: "Holder", len: 1 },
            Token::Str("inner"),
            Token::Struct { name: "Inner", len: 1 },
            Token::Str("x_mm"),
            Token::F64(1.5),
            Token::StructEnd,
            Token::StructEnd,
        ];
        assert_ser_tokens(&(&h).compact(), &whole);
        assert_ser_tokens(&(&h).readable(), &whole);
        let mut f = crate::rating::Factors::new();
        f.insert(crate::rating::Symbol::KV, 1.25);
        f.insert(crate::rating::Symbol::ZE, 189.8);
        let map = [
            Token::Map { len: Some(2) },
            Token::Str(crate::rating::Symbol::KV.as_str()),
            Token::F64(1.25),
            Token::Str(crate::rating::Symbol::ZE.as_str()),
            Token::F64(189.8),
            Token::MapEnd,
        ];
        assert_ser_tokens(&(&f).compact(), &map);
        // The first walk's stand-ins say what the fields hold.
        assert!(walk_is_finite(&h) && walk_is_finite(&f));
        assert!(!walk_is_finite(&Holder { inner: Inner { x_mm: f64::NAN } }));
        f.insert(crate::rating::Symbol::ZE, f64::INFINITY);
        assert!(!walk_is_finite(&f));
        // And the mark is off again after the walk.
        assert!(!FIRST_WALK.get());
    }

    /// Factors whose values are finite but whose sum overflows: the first walk's stand-in (the
    /// sum) is not finite, the values are. So the first walk says "not finite" only if it gives
    /// the stand-in, and the second walk, which takes every value, finds nothing (review-21c
    /// F3: without the mark the first walk would see the values and say "finite").
    #[test]
    fn the_first_walk_takes_the_stand_in_and_a_nested_walk_keeps_the_mark() {
        let mut f = crate::rating::Factors::new();
        f.insert(crate::rating::Symbol::KV, 1e308);
        f.insert(crate::rating::Symbol::ZE, 1e308);
        assert!(!walk_is_finite(&f), "the first walk takes the sum");
        assert_eq!(first_non_finite(&f), None, "the second walk takes the values");
        // A walk inside a walk (a type's Serialize that asks for another value's verdict) leaves
        // the outer walk marked, so that what it serializes after still gets its stand-in.
        struct Nested(crate::rating::Factors);
        impl Serialize for Nested {
            fn serialize<S: ser::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let inner = walk_is_finite(&1.0);
                assert!(inner);
                self.0.serialize(s)
            }
        }
        assert!(!walk_is_finite(&Nested(f)), "still the stand-in after the nested walk");
        assert!(!FIRST_WALK.get());
    }

    #[test]
    fn finds_the_first_non_finite_with_its_path() {
        let side = |t| Side { torque_nm: t, label: "x".into() };
        let ok = Case { name: "a".into(), sides: vec![side(1.0), side(2.0)], pair: (0.0, 1e308), limit: None };
        assert_eq!(first_non_finite(&ok), None);
        let bad = Case { name: "a".into(), sides: vec![side(1.0), side(f64::NAN)], pair: (0.0, 1.0), limit: None };
        let f = first_non_finite(&bad).unwrap();
        assert_eq!(f.path, "sides[1].torque_nm");
        assert!(f.value.is_nan());
        let bad = Case { name: "a".into(), sides: vec![], pair: (0.0, f64::INFINITY), limit: None };
        assert_eq!(first_non_finite(&bad).unwrap().path, "pair[1]");
        let bad = Case { name: "a".into(), sides: vec![], pair: (0.0, 0.0), limit: Some(f64::NEG_INFINITY) };
        assert_eq!(first_non_finite(&bad).unwrap().path, "limit");
        let mut map = std::collections::BTreeMap::new();
        map.insert("k_v", vec![1.0, f64::NAN]);
        assert_eq!(first_non_finite(&map).unwrap().path, "k_v[1]");
        // Factors give their sum in the first walk and are named in the second; a sum that
        // overflows is no finding.
        let mut f = crate::rating::Factors::new();
        f.insert(crate::rating::Symbol::KV, 1.1);
        assert_eq!(first_non_finite(&f), None);
        f.insert(crate::rating::Symbol::KA, 1e308);
        f.insert(crate::rating::Symbol::KGamma, 1e308);
        assert_eq!(first_non_finite(&f), None);
        f.insert(crate::rating::Symbol::KHBeta, f64::INFINITY);
        assert_eq!(first_non_finite(&f).unwrap().path, "k_h_beta");
        f.insert(crate::rating::Symbol::KHBeta, f64::NAN);
        assert!(first_non_finite(&f).unwrap().value.is_nan());
    }

    #[test]
    fn a_factor_set_is_finite_unless_one_slot_is_not() {
        // `Factors::all_finite` sums v · 0 in four lanes: every slot, in any lane or in the
        // remainder, is seen; the largest finite values (whose sums would overflow) are finite.
        use crate::rating::{Factors, Symbol};
        let mut big = Factors::new();
        for s in Symbol::ALL {
            big.insert(s, if s.index() % 2 == 0 { f64::MAX } else { -f64::MAX });
        }
        assert!(big.all_finite());
        assert!(Factors::new().all_finite());
        for s in Symbol::ALL {
            for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN] {
                let mut f = big.clone();
                f.insert(s, bad);
                assert!(!f.all_finite(), "{s:?} = {bad}");
            }
        }
    }

    fn study() -> crate::Analysis {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw-study.toml");
        let d = crate::design::parse("designs/ngw-study.toml", &std::fs::read_to_string(path).unwrap()).unwrap();
        crate::analyse(d)
    }

    /// The path the audit names for `a`, None when it finds every number finite.
    fn named(a: &crate::Analysis) -> Option<String> {
        first_non_finite(a).map(|f| f.path)
    }

    #[test]
    fn the_duty_and_the_rating_rows_are_audited_field_by_field() {
        // The duty's bins and the stage's rating rows go through `Finite` in the first walk:
        // a NaN or an infinity in any kind of field of them is still found, and the second
        // walk names it as the JSON does.
        let a = study();
        assert_eq!(named(&a), None);
        type Spoil = fn(&mut crate::Analysis);
        let set: [(&str, Spoil); 12] = [
            ("life.gears[1].flank.bins[2].damage", |a| {
                a.life.as_mut().unwrap().gears[1].flank.bins[2].damage = f64::NAN
            }),
            ("life.gears[0].root.bins[0].permissible_cycles_at_safety", |a| {
                a.life.as_mut().unwrap().gears[0].root.bins[0].permissible_cycles_at_safety = Some(f64::INFINITY)
            }),
            // A flattened field of the bin's load, and its S-N curve.
            ("life.gears[2].flank.bins[1].stress_mpa", |a| {
                a.life.as_mut().unwrap().gears[2].flank.bins[1].load.stress_mpa = f64::NAN
            }),
            ("life.gears[3].root.bins[0].curve.sigma_far_mpa", |a| {
                a.life.as_mut().unwrap().gears[3].root.bins[0].load.curve.sigma_far_mpa = f64::NEG_INFINITY
            }),
            ("life.gears[0].flank.equivalent_safety", |a| {
                a.life.as_mut().unwrap().gears[0].flank.equivalent_safety = Some(f64::NAN)
            }),
            ("life.gears[1].static_check.min_safety[1]", |a| {
                a.life.as_mut().unwrap().gears[1].static_check.min_safety.1 = f64::NAN
            }),
            ("life.planet_root_both_meshes.life_h", |a| {
                a.life.as_mut().unwrap().planet_root_both_meshes.as_mut().unwrap().life_h = Some(f64::INFINITY)
            }),
            ("life.spectrum.bins[0].hours", |a| a.life.as_mut().unwrap().spectrum.bins[0].hours = f64::NAN),
            ("life.devices[0].energy_per_engagement_j", |a| {
                a.life.as_mut().unwrap().devices[0].energy_per_engagement_j = f64::NAN
            }),
            ("rating.rows[5].s_f", |a| a.rating.as_mut().unwrap().rows[5].s_f = f64::NAN),
            ("rating.rows[7].sigma_hp_mpa", |a| a.rating.as_mut().unwrap().rows[7].sigma_hp_mpa = f64::INFINITY),
            ("rating.rows[3].factors.k_v", |a| {
                a.rating.as_mut().unwrap().rows[3].factors.insert(crate::rating::Symbol::KV, f64::NAN)
            }),
        ];
        for (path, spoil) in set {
            let mut b = a.clone();
            spoil(&mut b);
            assert_eq!(named(&b).as_deref(), Some(path));
        }
    }

    #[test]
    fn a_reused_scuffing_result_carries_its_verdict_and_a_fresh_one_is_walked() {
        use crate::rating::reuse;
        let a = study();
        let s = a.scuffing.as_ref().unwrap();
        // Outside a sweep nothing carries a verdict: a NaN put into a result is found.
        assert!(!s.cases[0].result.audit.finite());
        let mut b = a.clone();
        b.scuffing.as_mut().unwrap().cases[1].result.flash.s_b = f64::NAN;
        assert_eq!(named(&b).as_deref(), Some("scuffing.cases[1].result.flash.s_b"));
        // In a sweep a result is audited when it is made: the second variant reuses it, verdict
        // and all, and the audit takes the verdict instead of walking it (a NaN put into it
        // after the verdict is not seen: nothing changes a reused result).
        let (first, second) = reuse::within(|| {
            reuse::clear();
            let first = study();
            let second = study();
            reuse::clear();
            (first, second)
        });
        let r = &second.scuffing.as_ref().unwrap().cases[1].result;
        assert!(r.audit.finite());
        assert_eq!(r.flash.s_b.to_bits(), s.cases[1].result.flash.s_b.to_bits());
        assert_eq!(named(&first), None);
        let mut c = second.clone();
        c.scuffing.as_mut().unwrap().cases[1].result.flash.s_b = f64::NAN;
        assert_eq!(named(&c), None, "the verdict stands in for the walk");
        // What the variant computed afresh is walked: its duty, its rating rows.
        c.life.as_mut().unwrap().gears[0].flank.damage_sum = f64::INFINITY;
        assert_eq!(named(&c).as_deref(), Some("life.gears[0].flank.damage_sum"));
        // A result that is not finite when made keeps no verdict, and the audit finds it.
        let bad = reuse::within(|| {
            reuse::clear();
            study();
            let (mut m, settings) = reuse::a_scuffing_key().unwrap();
            m.f_t_n = f64::NAN;
            reuse::clear();
            reuse::scuffing(&m, &settings)
        });
        assert!(!bad.audit.finite());
        let mut d = second.clone();
        d.scuffing.as_mut().unwrap().cases[0].result = bad;
        assert!(named(&d).is_some_and(|p| p.starts_with("scuffing.cases[0].result.")), "{:?}", named(&d));
    }

    #[test]
    fn a_reused_device_result_carries_its_verdict_and_a_fresh_one_is_walked() {
        use crate::rating::reuse;
        let a = study();
        // Outside a sweep: walked, and a NaN in any device is named.
        assert!(!a.device_results.brake_1.audit.finite());
        let mut b = a.clone();
        b.device_results.clutch_2.required_static_nm = f64::NAN;
        assert_eq!(named(&b).as_deref(), Some("device_results.clutch_2.required_static_nm"));
        let mut b = a.clone();
        b.device_results.brake_1.engagement.as_mut().unwrap().energy_j = f64::INFINITY;
        assert_eq!(named(&b).as_deref(), Some("device_results.brake_1.engagement.energy_j"));
        // In a sweep the second variant reuses the first's result with its verdict.
        let second = reuse::within(|| {
            reuse::clear();
            study();
            let second = study();
            reuse::clear();
            second
        });
        assert!(second.device_results.clutch_1.audit.finite());
        let mut c = second.clone();
        c.device_results.clutch_1.required_static_nm = f64::NAN;
        assert_eq!(named(&c), None, "the verdict stands in for the walk");
        // A result without a verdict next to it is still walked.
        let mut c = second.clone();
        c.device_results.clutch_2.audit = Verdict::default();
        c.device_results.clutch_2.service_factor = f64::NAN;
        assert_eq!(named(&c).as_deref(), Some("device_results.clutch_2.service_factor"));
    }
}
