//! ISO 6336:2006 method B (ISO 6336-1:2006, ISO 6336-2:2006, ISO 6336-3:2006) in steps: a mesh
//! is prepared once ([`Mesh::new`]: its geometry, stiffness, tolerances, tooth forms, the
//! load-independent factors and the design's overrides resolved into per-symbol slots), then
//! each load case is rated by the steps in the order of the standard: the load factors
//! ([`load_factors`]: K_v, K_Hβ, K_Fβ, K_Hα, K_Fα), pitting ([`pitting`]: the Z factors, σ_H),
//! the life factors ([`life_factors`]: Z_NT, Y_NT and the limited-life interpolation of
//! clause 10) and bending ([`bending`]: Y_F, Y_S and the Y factors, σ_F). The equations
//! themselves are in `rating::iso6336_1`, `iso6336_2`, `iso6336_3` and `rating::life`.

pub mod bending;
pub mod life_factors;
pub mod load_factors;
pub mod pitting;

use std::borrow::Cow;

use crate::rating::iso6336_3::RootForm;
use crate::rating::{Again, Factors, GearRating, Overrides, PairInput, PairLoad, PairRating, Symbol};
use crate::units::DEG_PER_RAD;

/// The scalars of a mesh's geometry the steps share, each computed once (angles in radians).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Geometry {
    pub internal: bool,
    pub m_n: f64,
    pub alpha_n: f64,
    pub beta: f64,
    pub z1: f64,
    pub z2: f64,
    /// u = z2/z1, negative for an internal wheel (ISO 6336-2: (u + 1)/u).
    pub u: f64,
    pub d1: f64,
    pub b: f64,
    pub eps_a: f64,
    pub eps_b: f64,
    pub eps_g: f64,
    pub tan_beta: f64,
    pub tan_alpha_t: f64,
    /// π d1, for the pitch line velocity.
    pub pi_d1: f64,
    /// d1 b, for σ_H0.
    pub d1_b: f64,
    /// b m_n, for σ_F0.
    pub b_m_n: f64,
    /// Virtual numbers of teeth z_n of pinion and wheel (ISO 6336-3:2006 Eq. (7)), once.
    pub z_n: [f64; 2],
    /// cos α_t, cos β, cos β_b and (sin α_n, cos α_n): each found once for the steps that take
    /// them (the tolerances, the stiffness, both tooth forms).
    pub cos_alpha_t: f64,
    pub cos_beta: f64,
    pub cos_beta_b: f64,
    pub sin_cos_alpha_n: (f64, f64),
    /// (sin α_wt, cos α_wt) and tan α_wt, once for Z_H, M_1, M_2 and ρ_red.
    pub sin_cos_alpha_wt: (f64, f64),
    pub tan_alpha_wt: f64,
}

impl Geometry {
    fn of(p: &PairInput) -> Self {
        let i1 = &p.g1.gear.involute;
        let i2 = &p.g2.gear.involute;
        let (z1, z2) = (f64::from(i1.spec.teeth), f64::from(i2.spec.teeth));
        let d1 = i1.reference_diameter_mm;
        let b = p.mesh.face_width_mm;
        let m_n = i1.spec.normal_module_mm;
        let (alpha_t, beta) = (i1.alpha_t(), i1.beta());
        let beta_b = i1.base_helix_angle_deg / DEG_PER_RAD;
        let alpha_n = i1.spec.normal_pressure_angle_deg / DEG_PER_RAD;
        let (cos_beta, cos_beta_b) = (beta.cos(), beta_b.cos());
        let alpha_wt = p.mesh.working_pressure_angle_deg / DEG_PER_RAD;
        Geometry {
            internal: i2.spec.teeth < 0,
            m_n,
            alpha_n,
            beta,
            z1,
            z2,
            u: z2 / z1,
            d1,
            b,
            eps_a: p.mesh.contact_ratio_alpha,
            eps_b: p.mesh.contact_ratio_beta,
            eps_g: p.mesh.contact_ratio_gamma,
            tan_beta: beta.tan(),
            tan_alpha_t: alpha_t.tan(),
            pi_d1: std::f64::consts::PI * d1,
            d1_b: d1 * b,
            b_m_n: b * m_n,
            z_n: [i1.virtual_teeth_with(cos_beta_b, cos_beta), wheel_virtual_teeth(i1, i2, cos_beta_b, cos_beta)],
            cos_alpha_t: alpha_t.cos(),
            cos_beta,
            cos_beta_b,
            sin_cos_alpha_n: alpha_n.sin_cos(),
            sin_cos_alpha_wt: alpha_wt.sin_cos(),
            tan_alpha_wt: alpha_wt.tan(),
        }
    }
}

/// The wheel's virtual number of teeth (ISO 6336-3:2006 Eq. (7)), with the pinion's cos β_b and
/// cos β where the wheel's helix and base helix angles are the pinion's up to their sign, as in
/// every mesh (cos is even, so the bits are those of [`Involute::virtual_teeth`]); else its own.
///
/// [`Involute::virtual_teeth`]: crate::gears::involute::Involute::virtual_teeth
fn wheel_virtual_teeth(
    i1: &crate::gears::involute::Involute,
    i2: &crate::gears::involute::Involute,
    cos_beta_b: f64,
    cos_beta: f64,
) -> f64 {
    if i2.base_helix_angle_deg.abs() == i1.base_helix_angle_deg.abs() && i2.beta() == i1.beta() {
        i2.virtual_teeth_with(cos_beta_b, cos_beta)
    } else {
        i2.virtual_teeth()
    }
}

/// The design's overrides of one scope, resolved once per mesh: a mask of the symbols given and
/// their values in the symbols' order, so that a rating tests one bit per factor and a prepared
/// mesh holds a few values rather than a [`Factors`] array of every symbol per scope (three of
/// them were 1.7 kB of the prepared mesh, copied when it was built).
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Given {
    mask: u128,
    values: Box<[f64]>,
}

impl Given {
    /// The overrides `o` of one scope.
    fn of(o: &Overrides) -> Self {
        // Most scopes give nothing: no walk and no collecting of an empty map (~145
        // instructions a scope).
        if o.is_empty() {
            return Given::default();
        }
        // The map holds each symbol once and visits them in their order (`Symbol`'s `Ord` is its
        // declaration order, which is its index), the order of the slots.
        let mask = o.keys().fold(0u128, |m, s| m | 1u128 << s.index());
        Given { mask, values: o.values().copied().collect() }
    }

    /// The value given for `s`, if any: its slot is the number of given symbols before it.
    #[inline(always)]
    pub fn value(&self, s: Symbol) -> Option<f64> {
        let bit = 1u128 << s.index();
        (self.mask & bit != 0).then(|| self.values[(self.mask & (bit - 1)).count_ones() as usize])
    }

    /// The given symbols and their values, in the symbols' order (the set bits of the mask).
    fn entries(&self) -> impl Iterator<Item = (Symbol, f64)> + '_ {
        let mut bits = self.mask;
        std::iter::from_fn(move || {
            (bits != 0).then(|| {
                let i = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                Symbol::ALL[i]
            })
        })
        .zip(self.values.iter().copied())
    }
}

/// Records a rating's factors and notes; a factor the design gives takes its value, with a
/// note saying so.
///
/// The symbols recorded are gathered in `present` and marked in the factors once, when the
/// recorder is dropped, and the mask of the symbols given is read once: the recorder lives in
/// registers across the inlined steps, so that recording a factor is one store rather than a
/// load, an `or` and a store of the factors' mask and a test of the given mask in memory
/// (about 1.5 and 1 instructions a factor, ~90 factors and ~30 given tests a load case).
/// `G` is false for a mesh whose design gives no factor (of the mesh or either gear): its
/// rating then tests nothing per factor.
pub(crate) struct Rec<'a, const G: bool> {
    factors: &'a mut Factors,
    pub notes: &'a mut Vec<crate::check::Note>,
    over: &'a Given,
    /// `over.mask`, read once.
    over_mask: u128,
    which: Option<&'static str>,
    /// The load-independent head of each given factor's note (see [`given_heads`]).
    heads: &'a [(Symbol, String)],
    /// The symbols recorded so far, marked in `factors` on drop.
    present: u128,
}

impl<const G: bool> Drop for Rec<'_, G> {
    #[inline(always)]
    fn drop(&mut self) {
        self.factors.mark(self.present);
    }
}

/// The head of the note of each factor `over` gives, `{which}: {s} = {o} given (computed `, made
/// once per mesh: a load case only appends the computed value.
fn given_heads(over: &Given, which: Option<&'static str>) -> Vec<(Symbol, String)> {
    if over.mask == 0 {
        return Vec::new();
    }
    over.entries().map(|(s, o)| (s, given_head(s, o, which))).collect()
}

/// `{which}: {s} = {o} given (computed `.
fn given_head(s: Symbol, o: f64, which: Option<&'static str>) -> String {
    use std::fmt::Write;
    let mut n = String::with_capacity(64);
    if let Some(w) = which {
        n.push_str(w);
        n.push_str(": ");
    }
    let _ = write!(n, "{s} = {o} given (computed ");
    n
}

impl<'a, const G: bool> Rec<'a, G> {
    /// A recorder into `factors` and `notes`, with the design's values `over` of the gear
    /// `which` (None for the mesh) and their notes' heads.
    #[inline(always)]
    pub(crate) fn new(
        factors: &'a mut Factors,
        notes: &'a mut Vec<crate::check::Note>,
        over: &'a Given,
        which: Option<&'static str>,
        heads: &'a [(Symbol, String)],
    ) -> Self {
        debug_assert!(G || over.mask == 0, "a recorder without given factors for a scope that gives some");
        Rec { factors, notes, over, over_mask: over.mask, which, heads, present: 0 }
    }

    /// Records `computed`, or the design's value of `s` with its note.
    #[inline(always)]
    pub fn put(&mut self, s: Symbol, computed: f64) -> f64 {
        let bit = 1u128 << s.index();
        let v = if !G || self.over_mask & bit == 0 {
            computed
        } else {
            let o = self.over.values[(self.over_mask & (bit - 1)).count_ones() as usize];
            given(self.notes, self.heads, self.which, s, o, computed);
            o
        };
        self.set(s, v);
        v
    }

    /// Records a value that is not a factor the design may give.
    #[inline(always)]
    pub fn set(&mut self, s: Symbol, v: f64) {
        self.present |= 1u128 << s.index();
        self.factors.put_value(s, v);
    }

    /// The gear this records for (`pinion`, `wheel`), or None for the mesh.
    pub fn which(&self) -> Option<&'static str> {
        self.which
    }

    /// Adds a note.
    #[inline(always)]
    pub fn note(&mut self, n: Cow<'static, str>) {
        self.notes.push(crate::check::Note::info(n));
    }

    /// Adds a warning: the result stands, but the engineer must look at it.
    #[inline(always)]
    pub(crate) fn warn(&mut self, n: Cow<'static, str>) {
        self.notes.push(crate::check::Note::warning(n));
    }
}

/// The note of a given factor `s` = `o`, computed `computed`, of the gear `which` (None for the
/// mesh). Kept out of line: most ratings give nothing, and `put` stays a test and a store.
#[cold]
#[inline(never)]
fn given(
    notes: &mut Vec<crate::check::Note>,
    heads: &[(Symbol, String)],
    which: Option<&'static str>,
    s: Symbol,
    o: f64,
    computed: f64,
) {
    // The head made once per mesh, then the computed value by the fixed-point writer (byte
    // for byte `{computed:.5}`, without core::fmt's exact mode): the note is made per load
    // case.
    let head = match heads.iter().find(|(h, _)| *h == s) {
        Some((_, head)) => Cow::Borrowed(head.as_str()),
        // Every factor `over` gives has its head; this keeps the note right regardless.
        None => Cow::Owned(given_head(s, o, which)),
    };
    let mut n = String::with_capacity(head.len() + 24);
    n.push_str(&head);
    crate::format::push_fixed(&mut n, computed, 5);
    n.push(')');
    notes.push(n.into());
}

/// The resolved value of `s` (the design's, else `computed`), for a prepared step.
pub(crate) fn resolved(over: &Given, s: Symbol, computed: f64) -> f64 {
    over.value(s).unwrap_or(computed)
}

/// A mesh prepared for ISO 6336:2006 method B: everything its load cases share.
#[derive(Debug, Clone)]
pub struct Mesh {
    geo: Geometry,
    /// Resolved overrides: the mesh's, the pinion's, the wheel's.
    over: [Given; 3],
    /// Whether any of them gives a factor: a rating of a mesh that gives none tests no factor
    /// against them.
    any_given: bool,
    /// The heads of their notes, in the same order.
    heads: [Vec<(Symbol, String)>; 3],
    loads: load_factors::Prepared,
    pitting: pitting::Prepared,
    gears: [GearPrep; 2],
    y_beta: f64,
    s_min: (f64, f64),
}

/// One gear of a prepared mesh.
#[derive(Debug, Clone)]
pub(crate) struct GearPrep {
    pub which: &'static str,
    pub pitting: pitting::GearPrepared,
    pub life: life_factors::Prepared,
    pub bending: bending::Prepared,
}

/// The mesh-level results of one load case that each gear's steps take.
pub(crate) struct MeshState {
    pub loads: load_factors::LoadFactors,
    pub pitting: pitting::MeshPitting,
    pub y_beta: f64,
}

impl Mesh {
    /// Prepares the mesh of `p` (its load-case part, [`PairInput::load`], is not used).
    pub fn new(p: &PairInput) -> Self {
        let geo = Geometry::of(p);
        let over = [Given::of(p.overrides), Given::of(p.g1.overrides), Given::of(p.g2.overrides)];
        let forms = match p.root_forms {
            Some(f) => f,
            None => [bending::form(p, &geo, 0), bending::form(p, &geo, 1)],
        };
        let y_r = bending::y_r_rel_t_ref(p);
        let gear = |i: usize| {
            let (g, mate) = if i == 0 { (&p.g1, &p.g2) } else { (&p.g2, &p.g1) };
            let which = if i == 0 { "pinion" } else { "wheel" };
            let o = &over[1 + i];
            GearPrep {
                which,
                pitting: pitting::GearPrepared::new(g, mate, &geo, o),
                life: life_factors::Prepared::new(g.material.iso_class, p.beyond),
                bending: bending::Prepared::new(p, g, forms[i], y_r[i], &geo, o, which),
            }
        };
        let gears = [gear(0), gear(1)];
        Mesh {
            any_given: over.iter().any(|o| o.mask != 0),
            loads: load_factors::Prepared::new(p, &geo),
            pitting: pitting::Prepared::new(p, &geo, &over[0]),
            y_beta: resolved(
                &over[0],
                Symbol::YBeta,
                crate::rating::iso6336_3::y_beta(geo.eps_b, geo.beta * DEG_PER_RAD),
            ),
            geo,
            heads: [
                given_heads(&over[0], None),
                given_heads(&over[1], Some(gears[0].which)),
                given_heads(&over[2], Some(gears[1].which)),
            ],
            over,
            gears,
            s_min: p.s_min,
        }
    }

    /// Whether the design gives K_v.
    pub(crate) fn k_v_given(&self) -> bool {
        self.over[0].value(Symbol::KV).is_some()
    }

    /// Y_F, Y_S and the root geometry of both gears.
    pub fn root_forms(&self) -> [RootForm; 2] {
        [self.gears[0].bending.form, self.gears[1].bending.form]
    }

    /// Rates one load case; `k_v` replaces the computed K_v (no note) when given. The result is
    /// written in place (each gear's factors start as a copy of the mesh's), so that the
    /// factor arrays are not moved about.
    #[inline]
    pub fn rate(&self, load: &PairLoad, k_v: Option<f64>) -> PairRating {
        // Made here and filled by pointer, so that the result is built where the caller
        // receives it rather than built on this frame and copied out (1.9 kB).
        let mut out = PairRating::default();
        self.rate_into(load, k_v, &mut out);
        out
    }

    /// [`Self::rate`] into `out`, a caller's buffer holding any rating (or
    /// [`PairRating::default`]): every part of it is written again, and its notes' and factors'
    /// storage is kept, so that a caller rating many load cases neither allocates the notes
    /// again nor moves the 1.9 kB result.
    #[inline]
    pub fn rate_over(&self, load: &PairLoad, k_v: Option<f64>, out: &mut PairRating) {
        out.mesh_factors.clear();
        out.notes.clear();
        self.rate_into(load, k_v, out);
    }

    /// `prior`, a rating of this mesh, at the load cycles `cycles` (see
    /// [`crate::rating::PreparedMesh::rate_at_cycles`]): the mesh's factors and notes, the
    /// stresses and the notes a caller added after are the prior's; each gear's permissible
    /// stresses are found again by the same steps as in a fresh rating.
    /// `None` when `prior` is not as [`Self::rate`] made it, as the record of its parts it carries
    /// (the crate-private `rating::Again`) tells.
    pub fn rate_at_cycles(&self, prior: &PairRating, cycles: [f64; 2]) -> Option<PairRating> {
        let a = prior.again;
        let (mesh_end, gear_end) = (a.mesh_notes as usize, a.gear_notes_end as usize);
        let whole = a.rerate && mesh_end <= gear_end && gear_end <= prior.notes.len();
        // Each part cloned into its place: the gears cloned through temporaries and moved into
        // the rating were two copies more of 0.6 and 1.2 kB (about 150 instructions a rating).
        let mut again = whole.then(PairRating::default);
        if let Some(out) = &mut again {
            self.again_into(prior, cycles, out);
        }
        again
    }

    /// [`Self::rate_at_cycles`] of a `prior` whose record of its parts was checked, into `out`
    /// (a default rating, whose empty notes hold no storage).
    #[inline(always)]
    fn again_into(&self, prior: &PairRating, cycles: [f64; 2], out: &mut PairRating) {
        let a = prior.again;
        let (mesh_end, gear_end) = (a.mesh_notes as usize, a.gear_notes_end as usize);
        out.mesh_factors.clone_from(&prior.mesh_factors);
        for (g, p) in out.gears.iter_mut().zip(&prior.gears) {
            g.clone_from(p);
        }
        out.notes = Vec::with_capacity(prior.notes.len());
        out.notes.extend_from_slice(&prior.notes[..mesh_end]);
        out.resonance = prior.resonance;
        out.again = a;
        if self.any_given {
            self.gears_at_cycles::<true>(out, cycles);
        } else {
            self.gears_at_cycles::<false>(out, cycles);
        }
        // The gears' notes at these cycles may be more or fewer than the prior's (N_L beyond
        // 10^10 cycles has one).
        out.again.gear_notes_end = out.notes.len() as u32;
        out.notes.extend_from_slice(&prior.notes[gear_end..]);
    }

    /// Each gear's permissible stresses of `again` (a copy of a prior rating with the mesh's
    /// notes) at `cycles`, for [`Self::rate_at_cycles`]; `G` as [`Mesh::any_given`].
    #[inline(always)]
    fn gears_at_cycles<const G: bool>(&self, again: &mut PairRating, cycles: [f64; 2]) {
        let z_lvr = again.again.z_lvr;
        for (i, out) in again.gears.iter_mut().enumerate() {
            let g = &self.gears[i];
            let mut rec =
                Rec::<G>::new(&mut out.factors, &mut again.notes, &self.over[1 + i], Some(g.which), &self.heads[1 + i]);
            let n = cycles[i];
            let h = g.pitting.permissible(&g.life, z_lvr, n, out.sigma_h_mpa, self.s_min.0, &mut rec);
            let (_, _, limit) = g.bending.permissible(&g.life, n, &mut rec);
            // σ_FP and S_F of ISO 6336-3:2006 Eq. (3) with the prior's σ_F, as `bending` forms them.
            (out.sigma_hp_mpa, out.s_h) = (h.permissible_mpa, h.safety);
            (out.sigma_fp_mpa, out.s_f) = (limit / self.s_min.1, limit / out.sigma_f_mpa);
        }
    }

    /// [`Mesh::rate`] into `out`, whose mesh factors and notes are empty (each gear's factors
    /// start as a copy of the mesh's; every other part is written).
    fn rate_into(&self, load: &PairLoad, k_v: Option<f64>, out: &mut PairRating) {
        if self.any_given {
            self.rate_load::<true>(load, k_v, out);
        } else {
            self.rate_load::<false>(load, k_v, out);
        }
    }

    /// [`Self::rate_into`] with `G` as [`Mesh::any_given`]: a mesh whose design gives no factor
    /// tests none per factor.
    fn rate_load<const G: bool>(&self, load: &PairLoad, k_v: Option<f64>, out: &mut PairRating) {
        let mut rec = Rec::<G>::new(&mut out.mesh_factors, &mut out.notes, &self.over[0], None, &self.heads[0]);
        let loads = self.loads.rate(&self.geo, load, k_v, &mut rec);
        let pitting = self.pitting.rate(&self.geo, load, &loads, &mut rec);
        // Method B has no contact ratio factor: Y_F is taken at the outer point of single tooth
        // contact, where the whole load acts (ISO 6336-3:2006 Eq. (2) carries no Y_ε).
        let y_beta = rec.put(Symbol::YBeta, self.y_beta);
        // The mesh's factors marked before the gears take them.
        drop(rec);
        out.resonance = loads.resonance;
        let mesh_notes = out.notes.len();
        let mesh = MeshState { loads, pitting, y_beta };
        for i in 0..2 {
            out.gears[i].factors.clone_from(&out.mesh_factors);
            self.rate_gear::<G>(i, &mesh, load, &mut out.gears[i], &mut out.notes);
        }
        // A rating has a few dozen notes at most (each a different limit or method).
        out.again = Again {
            mesh_notes: mesh_notes as u32,
            gear_notes_end: out.notes.len() as u32,
            z_lvr: mesh.pitting.z_lvr,
            rerate: true,
        };
    }

    /// One gear's contact and bending at this load case, into `out`. This and the steps' `rate`
    /// are inlined into the load case's rating: LLVM's choice of which to inline shifted with
    /// unrelated edits elsewhere in the crate, costing up to 270 instructions a load case.
    #[inline(always)]
    fn rate_gear<const G: bool>(
        &self,
        i: usize,
        mesh: &MeshState,
        load: &PairLoad,
        out: &mut GearRating,
        notes: &mut Vec<crate::check::Note>,
    ) {
        let g = &self.gears[i];
        let mut rec = Rec::<G>::new(&mut out.factors, notes, &self.over[1 + i], Some(g.which), &self.heads[1 + i]);
        let n = load.load_cycles[i];
        let zbd = if i == 0 { mesh.pitting.z_b } else { mesh.pitting.z_d };
        let h = g.pitting.rate(&g.life, zbd, mesh, n, self.s_min.0, &mut rec);
        let f = g.bending.rate(&g.life, &self.geo, mesh, load, n, self.s_min.1, &mut rec);
        (out.sigma_h_mpa, out.sigma_hp_mpa, out.s_h) = (h.sigma_mpa, h.permissible_mpa, h.safety);
        (out.sigma_f_mpa, out.sigma_fp_mpa, out.s_f) = (f.sigma_mpa, f.permissible_mpa, f.safety);
    }
}

/// A stress, its permissible value and the safety of one gear.
pub(crate) struct Stress {
    pub sigma_mpa: f64,
    pub permissible_mpa: f64,
    pub safety: f64,
}

/// A spur pair 18/37, m_n = 2 mm, b = 20 mm, x = 0, tips m_n (z + 2), roots with h_fP = 1.25 m_n,
/// both 18CrNiMo7-6 (case-carburized, σ_Hlim 1500, σ_Flim 500 N/mm²), grade 6, F_t = 5000 N at
/// 1500 1/min, 10^8 cycles: the pair the steps' hand calculations are worked on.
#[cfg(test)]
pub(crate) mod fixture {
    use crate::gears::involute::{GearSpec, Involute};
    use crate::gears::mesh::{CutGear, Mesh as GearMesh, rack_root_form_diameter_mm};
    use crate::rating::life::BeyondEndurance;
    use crate::rating::materials::{Material, catalogue};
    use crate::rating::{Dynamics, GearInput, Overrides, PairInput, Symbol};

    fn gear(z: i32) -> CutGear {
        let m = 2.0;
        let inv = Involute::new(GearSpec {
            teeth: z,
            normal_module_mm: m,
            normal_pressure_angle_deg: 20.0,
            helix_angle_deg: 0.0,
            profile_shift: 0.0,
        });
        CutGear {
            involute: inv,
            tip_diameter_mm: inv.reference_diameter_mm + 2.0 * m,
            root_diameter_mm: inv.reference_diameter_mm - 2.5 * m,
            root_form_diameter_mm: Some(rack_root_form_diameter_mm(&inv, 1.25 * m, 0.38 * m)),
            face_width_mm: 20.0,
        }
    }

    /// The pair, with `mesh` overrides (leaked, as a test may).
    pub fn spur_18_37(mesh: &[(Symbol, f64)]) -> PairInput<'static> {
        let mat: &'static Material =
            Box::leak(Box::new(catalogue(&[]).into_iter().find(|m| m.name == "18CrNiMo7-6").unwrap()));
        let none: &'static Overrides = Box::leak(Box::new(Overrides::new()));
        let given: &'static Overrides = Box::leak(Box::new(mesh.iter().copied().collect()));
        let gi = |g: CutGear| GearInput {
            gear: g,
            material: mat,
            sigma_hlim_mpa: 1500.0,
            sigma_flim_mpa: 500.0,
            accuracy_grade: 6,
            flank_rz_um: 3.0,
            root_rz_um: 10.0,
            load_cycles: 1e8,
            alternating_bending: false,
            overrides: none,
            blank: Default::default(),
            tolerances: Default::default(),
        };
        let (g1, g2) = (gear(18), gear(37));
        PairInput {
            g1: gi(g1),
            g2: gi(g2),
            mesh: GearMesh::new(&g1, &g2),
            f_t_n: 5000.0,
            n1_rpm: 1500.0,
            k_a: 1.0,
            k_gamma: 1.0,
            dynamics: Dynamics::Parallel,
            nu40_mm2_s: 220.0,
            tip_relief_um: None,
            misalignment_um: None,
            rack: (1.25, 0.38),
            internal_form: crate::rating::iso6336_3::InternalToothForm::Rack,
            s_min: (1.0, 1.4),
            beyond: BeyondEndurance::Descending,
            alternating_factor: crate::units::IDLER_BENDING_FACTOR,
            overrides: given,
            root_forms: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fixture::spur_18_37;
    use crate::rating::{Method, PairLoad, Symbol, rate_pair};

    /// Load cycles of pinion and wheel across the life curves of ISO 6336-2:2006 Table 2 and
    /// ISO 6336-3:2006 Table 3: static (none, and on the static limbs), the static knees of the
    /// bending curves (10^3 Eh and NV, 10^4 V) and the contact curves (10^5), the endurance knees
    /// (3·10^6 bending, 5·10^7 contact Eh and V, 2·10^6 contact NV), between them, beyond them on
    /// the descending line, at its end 10^10, and past it (where the factors are held at 0.85,
    /// with a note).
    const CYCLES: [[f64; 2]; 12] = [
        [0.0, 0.0],
        [500.0, 1e3],
        [1e4, 1e5],
        [4.2e4, 7.7e6],
        [3e6, 5e7],
        [2e6, 1e5],
        [5e7, 3e6],
        [3e8, 1.2e9],
        [1e10, 1e10],
        [2e10, 3e9],
        [1e9, 3e11],
        [1e8, 1e8],
    ];

    #[test]
    fn the_wheels_virtual_teeth_are_its_own_bit_for_bit() {
        // Geometry::of takes the pinion's cos β_b and cos β for the wheel's z_n when the wheel's
        // angles are the pinion's up to their sign: z_n of both gears is, bit for bit, what each
        // gear's own Involute::virtual_teeth gives, for helical external and internal wheels of
        // either hand, and for a wheel of another helix angle, which takes its own (a wheel
        // taking the pinion's cosines there fails).
        use crate::gears::involute::{GearSpec, Involute};
        let inv = |z: i32, beta: f64| {
            Involute::new(GearSpec {
                teeth: z,
                normal_module_mm: 2.0,
                normal_pressure_angle_deg: 20.0,
                helix_angle_deg: beta,
                profile_shift: 0.0,
            })
        };
        let mut compared = 0;
        for beta in [0.0, 8.0, 15.8, 23.1, 31.0] {
            for z2 in [37, -54] {
                for beta2 in [-beta, beta, beta + 1.5] {
                    let mut p = spur_18_37(&[]);
                    (p.g1.gear.involute, p.g2.gear.involute) = (inv(18, beta), inv(z2, beta2));
                    let g = super::Geometry::of(&p);
                    let own = [p.g1.gear.involute.virtual_teeth(), p.g2.gear.involute.virtual_teeth()];
                    assert_eq!(g.z_n.map(f64::to_bits), own.map(f64::to_bits), "{beta} {z2} {beta2}");
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 30);
    }

    #[test]
    fn resolved_overrides_take_each_given_value_by_its_symbol() {
        // Given::of keeps the values in the order of the map, which must be the order of the
        // symbols' slots: each given symbol reads back its own value, and a symbol not given
        // reads nothing (values in another order, or a wrong mask, fail).
        use super::Given;
        let given =
            [(Symbol::YX, 0.91), (Symbol::KA, 1.25), (Symbol::ZNT, 0.97), (Symbol::KHBeta, 1.16), (Symbol::YM, 0.7)];
        let o: crate::rating::Overrides = given.iter().copied().collect();
        let g = Given::of(&o);
        for s in Symbol::ALL {
            let want = given.iter().find(|(x, _)| *x == s).map(|(_, v)| *v);
            assert_eq!(g.value(s), want, "{s:?}");
        }
        assert_eq!(g.entries().collect::<Vec<_>>(), o.iter().map(|(s, v)| (*s, *v)).collect::<Vec<_>>());
        assert_eq!(Given::of(&crate::rating::Overrides::new()), Given::default());
    }

    #[test]
    fn a_rating_not_as_the_mesh_made_it_is_not_rated_again() {
        // review-11 R2: rate_at_cycles sliced the prior's notes at its recorded ends and took its
        // gears in the mesh's order, whatever the prior was. A rating with its gears' roles
        // exchanged (gear_pair::rate clears `rerate`), one with notes cut and one never made by
        // a mesh (default parts, Z_L Z_v Z_R = 0) are refused instead of rated wrong or panicking.
        let mesh = Method::default().prepare(&spur_18_37(&[]));
        let load = PairLoad { f_t_n: 4200.0, n1_rpm: 2100.0, k_a: 1.1, load_cycles: [3e11, 2e10] };
        let prior = mesh.rate(&load);
        assert!(
            prior.again.rerate && prior.notes.len() as u32 == prior.again.gear_notes_end && !prior.notes.is_empty()
        );
        assert!(mesh.rate_at_cycles(&prior, [1e8, 1e8]).is_some());
        let mut exchanged = prior.clone();
        exchanged.again.rerate = false;
        assert!(mesh.rate_at_cycles(&exchanged, [1e8, 1e8]).is_none());
        let mut cut = prior.clone();
        cut.notes.pop();
        assert!(mesh.rate_at_cycles(&cut, [1e8, 1e8]).is_none());
        let never = crate::rating::PairRating { again: Default::default(), ..prior };
        assert!(mesh.rate_at_cycles(&never, [1e8, 1e8]).is_none());
    }

    #[test]
    fn a_rating_at_other_cycles_is_the_fresh_rating_at_those_cycles() {
        use crate::design::BeyondEndurance;
        use crate::rating::Overrides;
        use crate::rating::materials::{Material, catalogue};
        // Each material pairing (case-hardened on both; a through-hardened pinion against a
        // case-hardened wheel, with Z_W and its notes; nitrided against through-hardened, whose
        // curves have other knees), with and without factors given (mesh K_v; the pinion's Z_NT
        // and Y_X; the wheel's Y_NT, Y_δrelT and Z_X, whose notes carry the computed value at the
        // cycles), both rules beyond the knee: a rating at other cycles from a prior rating is,
        // bit for bit, what rating the same load at those cycles gives (every factor, stress,
        // note with its severity and their order). The prior is at 10^8 cycles, and at 3·10^11
        // (past 10^10, with its note).
        let mat = |name: &str| -> &'static Material {
            Box::leak(Box::new(catalogue(&[]).into_iter().find(|m| m.name == name).unwrap()))
        };
        let leak = |o: &[(Symbol, f64)]| -> &'static Overrides { Box::leak(Box::new(o.iter().copied().collect())) };
        let pairings = [("18CrNiMo7-6", "18CrNiMo7-6"), ("42CrMo4", "18CrNiMo7-6"), ("42CrMo nitrided", "42CrMo4")];
        let load = PairLoad { f_t_n: 4200.0, n1_rpm: 2100.0, k_a: 1.1, load_cycles: [1e8, 1e8] };
        let mut compared = 0;
        for (m1, m2) in pairings {
            for given in [false, true] {
                for beyond in [BeyondEndurance::Descending, BeyondEndurance::Flat] {
                    let mut p = spur_18_37(if given { &[(Symbol::KV, 1.07)] } else { &[] });
                    (p.g1.material, p.g2.material, p.beyond) = (mat(m1), mat(m2), beyond);
                    (p.g1.sigma_hlim_mpa, p.g2.sigma_hlim_mpa) =
                        (p.g1.material.sigma_hlim_mpa[1], p.g2.material.sigma_hlim_mpa[1]);
                    if given {
                        p.g1.overrides = leak(&[(Symbol::ZNT, 0.97), (Symbol::YX, 0.99)]);
                        p.g2.overrides = leak(&[(Symbol::YNT, 0.95), (Symbol::YDeltaRelT, 1.01), (Symbol::ZX, 0.98)]);
                    }
                    let mesh = Method::default().prepare(&p);
                    let fresh = |c: [f64; 2]| mesh.rate(&PairLoad { load_cycles: c, ..load });
                    for prior_at in [[1e8, 1e8], [3e11, 2e10]] {
                        let prior = fresh(prior_at);
                        for c in CYCLES {
                            let again = mesh.rate_at_cycles(&prior, c).unwrap();
                            let want = fresh(c);
                            assert_eq!(format!("{again:?}"), format!("{want:?}"), "{m1}/{m2} {given} {beyond:?} {c:?}");
                            // Once more from that rating, at the prior's cycles.
                            let back = mesh.rate_at_cycles(&again, prior_at).unwrap();
                            assert_eq!(format!("{back:?}"), format!("{prior:?}"), "{m1}/{m2} {given} {beyond:?} {c:?}");
                            if c != prior_at {
                                // The cycles matter: the comparison is not of the prior with itself.
                                assert_ne!(format!("{want:?}"), format!("{prior:?}"), "{c:?}");
                            }
                            compared += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(compared, 3 * 2 * 2 * 2 * CYCLES.len());
    }

    #[test]
    fn a_gear_s_own_override_is_taken_when_the_mesh_gives_none() {
        // review-20a F2: a mesh rated with no factor given takes the recorder that tests no
        // given value (`Rec<'_, false>`); the switch must read the gears' overrides too. Each
        // gear alone gives one factor (the pinion Z_NT = 0.97, the wheel Y_F = 2.5), the mesh
        // none: that gear's factor is the given value, the other gear's is the computed one, and
        // the rating says so in a note, through `rate`, `rate_into` and `rate_at_cycles`. With
        // `any_given` reading only the mesh's overrides this fails (the computed value is kept).
        use crate::rating::Overrides;
        let leak = |o: &[(Symbol, f64)]| -> &'static Overrides { Box::leak(Box::new(o.iter().copied().collect())) };
        let load = PairLoad { f_t_n: 4200.0, n1_rpm: 2100.0, k_a: 1.1, load_cycles: [1e8, 1e8] };
        let plain = Method::default().prepare(&spur_18_37(&[])).rate(&load);
        for (gear, symbol, value) in [(0, Symbol::ZNT, 0.97), (1, Symbol::YF, 2.5)] {
            let mut p = spur_18_37(&[]);
            if gear == 0 {
                p.g1.overrides = leak(&[(symbol, value)]);
            } else {
                p.g2.overrides = leak(&[(symbol, value)]);
            }
            let mesh = Method::default().prepare(&p);
            let mut buf = crate::rating::PairRating::default();
            mesh.rate_into(&load, &mut buf);
            let at_other = mesh.rate(&PairLoad { load_cycles: [3e11, 2e10], ..load });
            let again = mesh.rate_at_cycles(&at_other, [1e8, 1e8]).unwrap();
            for r in [mesh.rate(&load), buf, again] {
                assert_eq!(r.gears[gear].factors.value(symbol), Some(value), "{symbol:?}");
                let computed = plain.gears[gear].factors.value(symbol).unwrap();
                assert!((computed - value).abs() > 1e-3, "the given value differs from the computed {computed}");
                assert_eq!(r.gears[1 - gear].factors.value(symbol), plain.gears[1 - gear].factors.value(symbol));
                assert!(r.notes.len() > plain.notes.len(), "a note says the factor was given: {:?}", r.notes);
            }
        }
    }

    #[test]
    fn a_rating_into_a_used_buffer_is_the_fresh_rating() {
        // PreparedMesh::rate_into writes into a buffer that held another rating: the result is,
        // bit for bit (factors, stresses, notes and their order, resonance, the record of its
        // parts), what `rate` returns. The buffer first holds a rating of another mesh with more
        // notes (K_v given; a light load below 100 N/mm), then stray factors, stresses and notes
        // no rating of this mesh makes (K_v,own in every factor set, a caller's note): without
        // the buffer's factors or notes cleared the comparison fails.
        let other = Method::default().prepare(&spur_18_37(&[(Symbol::KV, 1.3), (Symbol::ZR, 0.95)]));
        let mesh = Method::default().prepare(&spur_18_37(&[]));
        let light = PairLoad { f_t_n: 300.0, n1_rpm: 9000.0, k_a: 1.0, load_cycles: [3e11, 2e10] };
        let load = PairLoad { f_t_n: 4200.0, n1_rpm: 2100.0, k_a: 1.1, load_cycles: [1e8, 1e8] };
        let mut buf = crate::rating::PairRating::default();
        other.rate_into(&light, &mut buf);
        assert_eq!(format!("{buf:?}"), format!("{:?}", other.rate(&light)));
        let fresh = mesh.rate(&load);
        assert!(buf.notes.len() > fresh.notes.len(), "{:?} against {:?}", buf.notes, fresh.notes);
        mesh.rate_into(&load, &mut buf);
        assert_eq!(format!("{buf:?}"), format!("{fresh:?}"));
        buf.mesh_factors.insert(Symbol::KVOwn, 1.2);
        for g in &mut buf.gears {
            g.factors.insert(Symbol::KVOwn, 1.2);
            (g.s_h, g.sigma_f_mpa) = (f64::NAN, -1.0);
        }
        buf.notes.push(crate::check::Note::warning("a caller's note"));
        buf.resonance.ratio_n = 7.0;
        buf.again.rerate = false;
        mesh.rate_into(&load, &mut buf);
        assert_eq!(format!("{buf:?}"), format!("{fresh:?}"));
        // Through rate_pair_into as well.
        let mut q = spur_18_37(&[]);
        (q.f_t_n, q.n1_rpm, q.k_a, q.g1.load_cycles, q.g2.load_cycles) = (4200.0, 2100.0, 1.1, 1e8, 1e8);
        other.rate_into(&light, &mut buf);
        crate::rating::rate_pair_into(&q, &mut buf);
        assert_eq!(format!("{buf:?}"), format!("{fresh:?}"));
    }

    #[test]
    fn preparing_a_mesh_keeps_nothing_of_the_load() {
        // A mesh prepared at one load (p) and rated at another gives, bit for bit, what
        // preparing and rating an input with that other load (q) gives: nothing of p's load
        // stays in the prepared part. (rate_pair is prepare + rate, so this is no comparison
        // with an independent rating: the hand-worked tests of each module are.)
        let p = spur_18_37(&[]);
        let mesh = Method::default().prepare(&p);
        let load = PairLoad { f_t_n: 1500.0, n1_rpm: 700.0, k_a: 1.25, load_cycles: [2e5, 1e5] };
        let mut q = spur_18_37(&[]);
        (q.f_t_n, q.n1_rpm, q.k_a, q.g1.load_cycles, q.g2.load_cycles) = (1500.0, 700.0, 1.25, 2e5, 1e5);
        let (a, b) = (mesh.rate(&load), rate_pair(&q));
        assert_eq!(a.mesh_factors, b.mesh_factors);
        assert_eq!(a.notes, b.notes);
        for (x, y) in a.gears.iter().zip(&b.gears) {
            assert_eq!(x.factors, y.factors);
            assert_eq!((x.s_h, x.s_f), (y.s_h, y.s_f));
        }
        // The given K_v of a mesh is kept by rate_with_k_v, and its note with it; the note
        // carries the K_v computed at that load, which is not the given 1.3.
        let given = Method::default().prepare(&spur_18_37(&[(Symbol::KV, 1.3)]));
        assert!(given.k_v_given());
        let g = given.rate(&load);
        assert_eq!(g.mesh_factors[Symbol::KV], 1.3);
        let computed = a.mesh_factors[Symbol::KV];
        assert!((computed - 1.3).abs() > 1e-3, "computed K_v {computed}");
        let note = format!("k_v = 1.3 given (computed {computed:.5})");
        assert!(g.notes.iter().any(|n| *n == note), "{note} not in {:?}", g.notes);
        let lifted = mesh.rate_with_k_v(&load, 1.3);
        assert_eq!(lifted.mesh_factors[Symbol::KV], 1.3);
        assert!(lifted.notes.iter().all(|n| !n.starts_with("k_v")));
    }
}
