//! The plant: a planar rigid vehicle on two tracks, each track's ground force from the
//! Janosi–Hanamoto shear law over its contact patch, and each side's drivetrain (propulsion
//! motor, NGW stage, sprocket) with the shared steering motor and the friction elements
//! (EM clutch 1, EM clutch 2, brake 1) that stick or slip.
//!
//! References: Wong, *Theory of Ground Vehicles*, ch. 7 (skid steering: the shear displacement
//! of a track element is the time integral of its sliding velocity over the ground, τ = μ p
//! (1 − e^(−j/K)) against the sliding velocity, uniform pressure p); the paper, Fig. 3 (the coupler:
//! ring held by brake 1, EM clutch 2 joining the steering shaft to the sun through gear pair 2,
//! EM clutch 1 joining it to the ring through gear pair 1), Table 9 (inertias).
//!
//! Frames: body x forward, y to the left, yaw positive anticlockwise. Side 0 is the left track
//! (y = +B/2), side 1 the right. The shear field j(x) of each patch is a state: track elements
//! enter at the front (belt running rearward) or the rear and move at the belt speed V_t, so
//! ∂j/∂t = v_slide + V_t ∂j/∂x, solved by first-order upwinding on the segments.
//!
//! Drivetrain: generalised speeds q = [ω_c0, ω_r0, ω_c1, ω_r1, ω_st] (carrier = sprocket, ring,
//! steering shaft); the sun follows from Willis, ω_s = (1 + k) ω_c − k ω_r. A stuck friction
//! element is a constraint G q̇ = 0 whose torque λ comes from the saddle-point system
//! M q̇ = Q − Gᵀ λ; a slipping one applies its dynamic capacity against its sliding speed.

#![allow(clippy::needless_range_loop)] // small fixed-size matrices read best with indices

use crate::vehicle::motor::Envelope;

/// Index of the body states.
pub const X: usize = 0;
/// y position.
pub const Y: usize = 1;
/// Heading.
pub const PSI: usize = 2;
/// Longitudinal speed (body).
pub const U: usize = 3;
/// Lateral speed (body).
pub const V: usize = 4;
/// Yaw rate.
pub const R: usize = 5;
/// First drivetrain speed (`q[0]`).
pub const Q0: usize = 6;
/// Energy accumulators: motor 0, motor 1, steering motor, ground shear work, rolling
/// resistance, transmission loss, friction-element slip.
pub const E0: usize = 11;
/// Number of energy accumulators.
pub const NE: usize = 7;
/// First shear-displacement state.
pub const J0: usize = E0 + NE;

/// Friction element of a side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Element {
    /// EM clutch 1: steering shaft to ring through gear pair 1.
    Clutch1,
    /// EM clutch 2: steering shaft to sun through gear pair 2.
    Clutch2,
    /// Brake 1: ring to housing.
    Brake1,
}

/// All elements, in index order.
pub const ELEMENTS: [Element; 3] = [Element::Clutch1, Element::Clutch2, Element::Brake1];

/// The state of one friction element.
#[derive(Debug, Clone, Copy, Default)]
pub struct ElementState {
    /// Commanded closed.
    pub engaged: bool,
    /// Closed and not slipping (a constraint).
    pub stuck: bool,
    /// Torque while slipping (signed like its sliding speed).
    pub slip_torque_nm: f64,
    /// Sliding speed at the last step start, for the stick test.
    pub prev_rel: f64,
    /// Torque it carried at the last step start (constraint torque or slip torque).
    pub torque_nm: f64,
}

/// Fixed parameters of the plant.
#[derive(Debug, Clone)]
pub struct Params {
    /// m.
    pub mass_kg: f64,
    /// J.
    pub yaw_inertia_kgm2: f64,
    /// B.
    pub tread_m: f64,
    /// r_z.
    pub sprocket_radius_m: f64,
    /// k = z_ring / z_sun.
    pub k: f64,
    /// Normal load of one track.
    pub track_load_n: f64,
    /// μ.
    pub mu: f64,
    /// K.
    pub shear_k_m: f64,
    /// 1 / K.
    pub inv_shear_k: f64,
    /// ε², the sliding-direction regularisation squared.
    pub eps2: f64,
    /// Segment centres from front to rear.
    pub xs: Vec<f64>,
    /// L / segments.
    pub dx_m: f64,
    /// Inertias: sun (motor rotor), ring, carrier (sprocket and running gear), steering shaft.
    pub j_sun: f64,
    /// Ring.
    pub j_ring: f64,
    /// Carrier.
    pub j_carrier: f64,
    /// Steering shaft.
    pub j_steer: f64,
    /// Gear pair 1, steering shaft / ring.
    pub i1: f64,
    /// Gear pair 2, steering shaft / sun.
    pub i2: f64,
    /// f.
    pub rolling_coefficient: f64,
    /// 1 − η.
    pub loss_share: f64,
    /// Propulsion motor peak envelope.
    pub prop: Envelope,
    /// Steering motor peak envelope.
    pub steer: Envelope,
    /// (static, dynamic) capacity of clutch 1, clutch 2, brake 1.
    pub caps: [(f64, f64); 3],
}

impl Params {
    /// Number of states.
    pub fn len(&self) -> usize {
        J0 + 4 * self.xs.len()
    }

    /// Whether the patch has no segment (never: the reader asks for at least 2).
    pub fn is_empty(&self) -> bool {
        self.xs.is_empty()
    }

    /// y of a side's track.
    pub(crate) fn side_y(&self, side: usize) -> f64 {
        if side == 0 { 0.5 * self.tread_m } else { -0.5 * self.tread_m }
    }

    /// Sun speed of a side.
    pub(crate) fn sun_speed(&self, s: &[f64], side: usize) -> f64 {
        (1.0 + self.k) * s[Q0 + 2 * side] - self.k * s[Q0 + 2 * side + 1]
    }

    /// The Jacobian row of an element: its sliding speed is row · q.
    pub fn row(&self, side: usize, e: Element, sigma: f64) -> [f64; 5] {
        let (c, r) = (2 * side, 2 * side + 1);
        let mut g = [0.0; 5];
        match e {
            Element::Clutch1 => {
                g[r] = -self.i1;
                g[4] = sigma;
            }
            Element::Clutch2 => {
                g[c] = -self.i2 * (1.0 + self.k);
                g[r] = self.i2 * self.k;
                g[4] = sigma;
            }
            Element::Brake1 => g[r] = 1.0,
        }
        g
    }

    /// M⁻¹ v for the block-diagonal mass matrix.
    pub(crate) fn m_inv(&self, v: &[f64; 5]) -> [f64; 5] {
        let a = 1.0 + self.k;
        let mcc = self.j_carrier + a * a * self.j_sun;
        let mrr = self.j_ring + self.k * self.k * self.j_sun;
        let mcr = -a * self.k * self.j_sun;
        let det = mcc * mrr - mcr * mcr;
        let mut out = [0.0; 5];
        for side in 0..2 {
            let (c, r) = (2 * side, 2 * side + 1);
            out[c] = (mrr * v[c] - mcr * v[r]) / det;
            out[r] = (-mcr * v[c] + mcc * v[r]) / det;
        }
        out[4] = v[4] / self.j_steer;
        out
    }

    /// Kinetic energy of body and drivetrain.
    pub(crate) fn kinetic_energy(&self, s: &[f64]) -> f64 {
        let mut e = 0.5 * self.mass_kg * (s[U] * s[U] + s[V] * s[V]) + 0.5 * self.yaw_inertia_kgm2 * s[R] * s[R];
        for side in 0..2 {
            let ws = self.sun_speed(s, side);
            let (wc, wr) = (s[Q0 + 2 * side], s[Q0 + 2 * side + 1]);
            e += 0.5 * (self.j_sun * ws * ws + self.j_ring * wr * wr + self.j_carrier * wc * wc);
        }
        e + 0.5 * self.j_steer * s[Q0 + 4] * s[Q0 + 4]
    }
}

/// What the controllers hold over one step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Inputs {
    /// Propulsion motor torques (at the sun, signed along the sun's positive sense).
    pub motor_nm: [f64; 2],
    /// Steering motor torque on its shaft.
    pub steer_nm: f64,
    /// Reverse-mechanism sense of each side's output end (±1).
    pub sigma: [f64; 2],
    /// Friction elements, [side][clutch 1, clutch 2, brake 1].
    pub elements: [[ElementState; 3]; 2],
}

/// Quantities a derivative evaluation also yields, for the outputs.
#[derive(Debug, Clone, Copy, Default)]
pub struct Diagnostics {
    /// Longitudinal ground force on each track (body x).
    pub track_fx_n: [f64; 2],
    /// Lateral ground force on each track.
    pub track_fy_n: [f64; 2],
    /// Yaw moment of each track's ground forces about the centre.
    pub track_mz_nm: [f64; 2],
    /// Torque the sprocket delivers to the track (ground force and rolling resistance).
    pub sprocket_nm: [f64; 2],
    /// Constraint torque of each stuck element (element order), 0 otherwise.
    pub lambda: [[f64; 3]; 2],
}

/// 1/k! for k = 2 … 13, the Taylor coefficients of e^z − 1 after the first.
const INV_FACTORIAL: [f64; 12] = [
    0.5,
    0.166_666_666_666_666_66,
    0.041_666_666_666_666_664,
    0.008_333_333_333_333_333,
    0.001_388_888_888_888_889,
    0.000_198_412_698_412_698_4,
    2.480_158_730_158_73e-5,
    2.755_731_922_398_589_3e-6,
    2.755_731_922_398_589e-7,
    2.505_210_838_544_172e-8,
    2.087_675_698_786_81e-9,
    1.605_904_383_682_161_3e-10,
];

/// 1 − e^(−x) for x ≥ 0, the Janosi–Hanamoto saturation, without a library call (the shear
/// law's exponential was a fifth of a run's instructions as `exp_m1`).
///
/// Cody–Waite reduction x = n ln 2 + r, |r| ≤ ln 2 / 2 (Muller, *Elementary Functions*, 3rd ed.
/// 2016, sec. 11.2), e^(−r) − 1 by its Taylor series to r¹³ (truncation below 0.347¹⁴/14! ≈
/// 4e-18, relative), then 1 − e^(−x) = (1 − 2^(−n)) − 2^(−n) (e^(−r) − 1): exact for n = 0
/// (no cancellation for small x, as with `exp_m1`), and for n ≥ 1 the result is above 0.29,
/// so both terms are exact or rounded once. Beyond x = 37.5, e^(−x) < 2^(−54): the result
/// rounds to 1.
#[inline(always)]
pub(crate) fn one_minus_exp_neg(x: f64) -> f64 {
    const LN2_HI: f64 = 0.693_147_180_369_123_8; // ln 2 to 32 bits (fdlibm's ln2_hi, 0x3fe62e42fee00000)
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10; // ln 2 − LN2_HI (fdlibm's ln2_lo, 0x3dea39ef35793c76)
    if x >= 37.5 {
        return 1.0;
    }
    // n = round(x / ln 2) by the shifter 1.5 · 2^52: adding it leaves n in the low bits of
    // the sum's mantissa (x / ln 2 < 2^51), without a rounding or conversion call.
    const SHIFTER: f64 = 6_755_399_441_055_744.0;
    let shifted = x * std::f64::consts::LOG2_E + SHIFTER;
    let n = shifted - SHIFTER;
    let z = -((x - n * LN2_HI) - n * LN2_LO); // −r
    // e^z − 1 = z (1 + z (1/2! + z (1/3! + … + z / 13!))), Horner.
    let c = &INV_FACTORIAL;
    let q = c[9] + z * (c[10] + z * c[11]);
    let q = c[6] + z * (c[7] + z * (c[8] + z * q));
    let q = c[3] + z * (c[4] + z * (c[5] + z * q));
    let q = c[0] + z * (c[1] + z * (c[2] + z * q));
    let q = 1.0 + z * q;
    let em1 = z * q;
    // 2^(−n), 0 ≤ n ≤ 55: the exponent field 1023 − n.
    let scale = f64::from_bits((1023 - (shifted.to_bits() - SHIFTER.to_bits())) << 52);
    (1.0 - scale) - scale * em1
}

/// Smooth sign for the dissipative terms: tanh(x / scale).
fn smooth_sign(x: f64, scale: f64) -> f64 {
    (x / scale).tanh()
}

/// Solves A λ = b (n <= 6) by Gaussian elimination with partial pivoting; a (near) zero pivot
/// marks a redundant constraint, whose λ is set to 0.
fn solve_small(a: &mut [[f64; 6]; 6], b: &mut [f64; 6], n: usize) -> [f64; 6] {
    let scale = (0..n).map(|i| a[i][i].abs()).fold(0.0, f64::max).max(1e-300);
    let mut skip = [false; 6];
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs())).unwrap_or(col);
        if a[piv][col].abs() <= 1e-12 * scale {
            skip[col] = true;
            continue;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            for k in col..n {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 6];
    for col in (0..n).rev() {
        if skip[col] {
            continue;
        }
        let mut s = b[col];
        for k in col + 1..n {
            s -= a[col][k] * x[k];
        }
        x[col] = s / a[col][col];
    }
    x
}

/// The stuck constraints' rows, and which (side, element) each belongs to.
fn stuck_rows(p: &Params, inp: &Inputs) -> (usize, [[f64; 5]; 6], [(usize, usize); 6]) {
    let mut rows = [[0.0; 5]; 6];
    let mut who = [(0, 0); 6];
    let mut n = 0;
    for side in 0..2 {
        for (e, el) in ELEMENTS.iter().enumerate() {
            if inp.elements[side][e].engaged && inp.elements[side][e].stuck {
                rows[n] = p.row(side, *el, inp.sigma[side]);
                who[n] = (side, e);
                n += 1;
            }
        }
    }
    (n, rows, who)
}

/// The stuck elements' constraints over one step, solved once: their rows G, M⁻¹ Gᵀ, and the
/// matrix S with λ = S G M⁻¹ Q (S = (G M⁻¹ Gᵀ)⁻¹, a redundant constraint's λ set to 0, from
/// `solve_small` on the unit vectors: its pivots depend on G M⁻¹ Gᵀ only, so it is linear in
/// its right-hand side). The controllers and the stick–slip logic change the constraints only
/// between steps, so the four RK4 evaluations share one solve.
#[derive(Debug, Clone, Copy, Default)]
pub struct Constraints {
    n: usize,
    rows: [[f64; 5]; 6],
    who: [(usize, usize); 6],
    minv_gt: [[f64; 5]; 6],
    solve: [[f64; 6]; 6],
}

impl Constraints {
    /// The constraints of the elements `inp` holds stuck.
    pub fn new(p: &Params, inp: &Inputs) -> Self {
        let (n, rows, who) = stuck_rows(p, inp);
        let mut minv_gt = [[0.0; 5]; 6];
        for i in 0..n {
            minv_gt[i] = p.m_inv(&rows[i]);
        }
        let mut a = [[0.0; 6]; 6];
        for i in 0..n {
            for j in 0..n {
                a[i][j] = (0..5).map(|k| rows[i][k] * minv_gt[j][k]).sum();
            }
        }
        let mut solve = [[0.0; 6]; 6];
        for j in 0..n {
            let mut e = [0.0; 6];
            e[j] = 1.0;
            let col = solve_small(&mut a.clone(), &mut e, n);
            for i in 0..n {
                solve[i][j] = col[i];
            }
        }
        Constraints { n, rows, who, minv_gt, solve }
    }
}

/// The last [`Constraints`] solved, kept while the same elements are stuck with the same
/// reverse-mechanism senses (most steps of a run: the elements lock and break loose rarely).
#[derive(Debug, Clone, Default)]
pub struct ConstraintCache {
    key: Option<(u8, [u64; 2])>,
    solved: Constraints,
}

impl ConstraintCache {
    /// The constraints of the elements `inp` holds stuck, solved again only when they changed.
    pub fn get(&mut self, p: &Params, inp: &Inputs) -> &Constraints {
        let mut mask = 0_u8;
        for side in 0..2 {
            for e in 0..3 {
                if inp.elements[side][e].engaged && inp.elements[side][e].stuck {
                    mask |= 1 << (3 * side + e);
                }
            }
        }
        let key = (mask, inp.sigma.map(f64::to_bits));
        if self.key != Some(key) {
            self.key = Some(key);
            self.solved = Constraints::new(p, inp);
        }
        &self.solved
    }
}

/// Drivetrain accelerations for generalised forces `q_force`; returns q̇ and the constraint
/// torques of the stuck elements.
pub(crate) fn drivetrain_accel(p: &Params, c: &Constraints, q_force: &[f64; 5]) -> ([f64; 5], [[f64; 3]; 2]) {
    let y = p.m_inv(q_force);
    let mut lam = [[0.0; 3]; 2];
    let n = c.n;
    if n == 0 {
        return (y, lam);
    }
    let mut b = [0.0; 6];
    for i in 0..n {
        b[i] = (0..5).map(|k| c.rows[i][k] * y[k]).sum();
    }
    let mut qd = y;
    for i in 0..n {
        let l: f64 = (0..n).map(|j| c.solve[i][j] * b[j]).sum();
        for k in 0..5 {
            qd[k] -= c.minv_gt[i][k] * l;
        }
        lam[c.who[i].0][c.who[i].1] = l;
    }
    (qd, lam)
}

/// Projects the drivetrain speeds onto the stuck constraints in the mass metric (an inelastic
/// lock-up); returns the kinetic energy it dissipates.
pub fn project(p: &Params, inp: &Inputs, s: &mut [f64]) -> f64 {
    let before = p.kinetic_energy(s);
    let (n, rows, _) = stuck_rows(p, inp);
    if n == 0 {
        return 0.0;
    }
    let mut q = [0.0; 5];
    q.copy_from_slice(&s[Q0..Q0 + 5]);
    let mut minv_gt = [[0.0; 5]; 6];
    for i in 0..n {
        minv_gt[i] = p.m_inv(&rows[i]);
    }
    let mut a = [[0.0; 6]; 6];
    let mut b = [0.0; 6];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = (0..5).map(|k| rows[i][k] * minv_gt[j][k]).sum();
        }
        b[i] = (0..5).map(|k| rows[i][k] * q[k]).sum();
    }
    let l = solve_small(&mut a, &mut b, n);
    for i in 0..n {
        for k in 0..5 {
            q[k] -= minv_gt[i][k] * l[i];
        }
    }
    s[Q0..Q0 + 5].copy_from_slice(&q);
    before - p.kinetic_energy(s)
}

/// Speed scale of the smooth signs (rolling resistance, transmission loss).
const V_SMOOTH_M_S: f64 = 0.02;

/// One track's ground forces on the body (x, y and the yaw moment about the centre).
#[derive(Clone, Copy)]
struct TrackForces {
    fx: f64,
    fy: f64,
    mz: f64,
}

/// The state derivative; fills `diag` with the outputs of this evaluation. `stuck` holds the
/// constraints of the elements `inp` holds stuck ([`Constraints::new`]).
pub fn derivative(p: &Params, inp: &Inputs, stuck: &Constraints, s: &[f64], ds: &mut [f64], diag: &mut Diagnostics) {
    let (u, v, r, psi) = (s[U], s[V], s[R], s[PSI]);
    let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
    let mut ground_power = 0.0;
    let (mut rr_power, mut loss_power) = (0.0, 0.0);
    let mut q_force = [0.0; 5];
    for side in 0..2 {
        let f = track_forces(p, s, ds, side, &mut ground_power);
        fx += f.fx;
        fy += f.fy;
        mz += f.mz;
        diag.track_fx_n[side] = f.fx;
        diag.track_fy_n[side] = f.fy;
        diag.track_mz_nm[side] = f.mz;
        // Rolling resistance f W (Eq. (2)) and the transmission loss (1 − η) of the sprocket's
        // ground torque, both against the sprocket's rotation.
        let wc = s[Q0 + 2 * side];
        let vt = p.sprocket_radius_m * wc;
        let t_rr = p.rolling_coefficient * p.track_load_n * p.sprocket_radius_m * smooth_sign(vt, V_SMOOTH_M_S);
        let t_ground = f.fx * p.sprocket_radius_m;
        let t_loss = p.loss_share * t_ground.abs() * smooth_sign(vt, V_SMOOTH_M_S);
        diag.sprocket_nm[side] = t_ground + t_rr;
        let tm = inp.motor_nm[side];
        q_force[2 * side] += (1.0 + p.k) * tm - t_ground - t_rr - t_loss;
        q_force[2 * side + 1] += -p.k * tm;
        ds[E0 + side] = tm * p.sun_speed(s, side);
        rr_power += t_rr * wc;
        loss_power += t_loss * wc;
    }
    ds[E0 + 4] = rr_power;
    ds[E0 + 5] = loss_power;
    q_force[4] += inp.steer_nm;
    let slip_power = slip_forces(p, inp, s, &mut q_force);
    let (qd, lam) = drivetrain_accel(p, stuck, &q_force);
    diag.lambda = lam;
    ds[Q0..Q0 + 5].copy_from_slice(&qd);
    ds[X] = u * psi.cos() - v * psi.sin();
    ds[Y] = u * psi.sin() + v * psi.cos();
    ds[PSI] = r;
    ds[U] = fx / p.mass_kg + v * r;
    ds[V] = fy / p.mass_kg - u * r;
    ds[R] = mz / p.yaw_inertia_kgm2;
    ds[E0 + 2] = inp.steer_nm * s[Q0 + 4];
    ds[E0 + 3] = ground_power;
    ds[E0 + 6] = slip_power;
}

/// One track's contact patch: its ground forces, the shear displacements' derivatives (the
/// patch's slots of `ds`), its shear power added to `ground_power`.
#[inline(always)]
fn track_forces(p: &Params, s: &[f64], ds: &mut [f64], side: usize, ground_power: &mut f64) -> TrackForces {
    let (u, v, r) = (s[U], s[V], s[R]);
    let n = p.xs.len();
    let per_segment = p.mu * p.track_load_n / n as f64;
    let ys = p.side_y(side);
    let wc = s[Q0 + 2 * side];
    let vt = p.sprocket_radius_m * wc;
    let vx = u - r * ys - vt;
    let base = J0 + 2 * n * side;
    let (mut tfx, mut tfy, mut tmz) = (0.0, 0.0, 0.0);
    let js = &s[base..base + 2 * n];
    let dj = &mut ds[base..base + 2 * n];
    let xs = &p.xs[..n];
    // Janosi–Hanamoto (Wong, ch. 7): |τ| = μ p (1 − e^(−j/K)) from the shear displacement
    // j, directed against the element's sliding velocity (Coulomb friction on a firm
    // surface); the direction is regularised below ε so that a standing element carries no
    // discontinuity (j = 0 gives τ = 0). Segment k's force is −f_k (v_x, v_y,k). The first
    // pass has no running sums, so that it vectorises: it leaves (f_k, f_k v_y,k) in the
    // patch's derivative slots, which the transport below overwrites.
    for k in 0..n {
        let (jx, jy) = (js[2 * k], js[2 * k + 1]);
        let vy = v + r * xs[k];
        let sat = one_minus_exp_neg((jx * jx + jy * jy).sqrt() * p.inv_shear_k);
        let speed = (vx * vx + vy * vy + p.eps2).sqrt();
        let f = per_segment * sat / speed;
        dj[2 * k] = f;
        dj[2 * k + 1] = f * vy;
    }
    // Σ f_k: the longitudinal forces −f_k v_x share the side's v_x.
    let mut f_sum = 0.0;
    for k in 0..n {
        let (f, fvy) = (dj[2 * k], dj[2 * k + 1]);
        let vy = v + r * xs[k];
        f_sum += f;
        tfy -= fvy;
        tmz -= xs[k] * fvy;
        *ground_power += fvy * vy;
    }
    tfx -= f_sum * vx;
    tmz += ys * f_sum * vx;
    *ground_power += f_sum * vx * vx;
    transport(js, dj, xs, vt / p.dx_m, vt >= 0.0, (vx, v, r));
    TrackForces { fx: tfx, fy: tfy, mz: tmz }
}

/// Upwind transport of the shear displacements through the patch at c = V_t / Δx segments per
/// second: elements enter at the front (k = 0) when the belt runs rearward (V_t ≥ 0), at the
/// rear otherwise, with j = 0. `(vx, v, r)`: the track's sliding speed and the body's v, r.
#[inline(always)]
fn transport(js: &[f64], dj: &mut [f64], xs: &[f64], c: f64, rearward: bool, (vx, v, r): (f64, f64, f64)) {
    let n = xs.len();
    if rearward {
        for k in 0..n {
            let (ux, uy) = if k == 0 { (0.0, 0.0) } else { (js[2 * k - 2], js[2 * k - 1]) };
            dj[2 * k] = vx + c * (ux - js[2 * k]);
            dj[2 * k + 1] = v + r * xs[k] + c * (uy - js[2 * k + 1]);
        }
    } else {
        for k in 0..n {
            let (ux, uy) = if k + 1 == n { (0.0, 0.0) } else { (js[2 * k + 2], js[2 * k + 3]) };
            dj[2 * k] = vx + c * (js[2 * k] - ux);
            dj[2 * k + 1] = v + r * xs[k] + c * (js[2 * k + 1] - uy);
        }
    }
}

/// The slipping elements' torques on the shafts (subtracted from `q_force`) and their slip
/// power Σ T_slip (g·q).
#[inline(always)]
fn slip_forces(p: &Params, inp: &Inputs, s: &[f64], q_force: &mut [f64; 5]) -> f64 {
    let q = [s[Q0], s[Q0 + 1], s[Q0 + 2], s[Q0 + 3], s[Q0 + 4]];
    let mut slip_power = 0.0;
    for side in 0..2 {
        for (e, el) in ELEMENTS.iter().enumerate() {
            let st = &inp.elements[side][e];
            if st.engaged && !st.stuck {
                let g = p.row(side, *el, inp.sigma[side]);
                let rel: f64 = (0..5).map(|k| g[k] * q[k]).sum();
                for k in 0..5 {
                    q_force[k] -= st.slip_torque_nm * g[k];
                }
                slip_power += st.slip_torque_nm * rel;
            }
        }
    }
    slip_power
}

#[cfg(test)]
mod tests {
    use super::one_minus_exp_neg;

    #[test]
    fn one_minus_exp_neg_against_known_values() {
        // 1 − e^(−1) = 0.632 120 558 828 557 678 4… (e = 2.718 281 828 459 045 235 36…).
        assert!((one_minus_exp_neg(1.0) - 0.632_120_558_828_557_7).abs() <= 1.2e-16);
        // 1 − e^(−ln 2) = 1/2, 1 − e^(−ln 4) = 3/4, 1 − e^(−ln 1024) = 1023/1024 (n = 1, 2, 10:
        // the reduction's r ≈ 0, only the 2^(−n) part left).
        for (x, want) in [(2.0_f64.ln(), 0.5), (4.0_f64.ln(), 0.75), (1024.0_f64.ln(), 1023.0 / 1024.0)] {
            assert!((one_minus_exp_neg(x) - want).abs() <= 2.3e-16, "{x}: {}", one_minus_exp_neg(x));
        }
        // x → 0: 1 − e^(−x) = x − x²/2 + x³/6 …, no cancellation: x = 1e-10 gives
        // 1e-10 − 5e-21 to the last bit.
        let x = 1e-10;
        assert!((one_minus_exp_neg(x) - (x - 0.5 * x * x)).abs() <= 1e-26);
        assert_eq!(one_minus_exp_neg(0.0), 0.0);
        // e^(−37.5) = 5.2e-17 < 2^(−54): rounds to 1; e^(−37) = 8.5e-17 > 2^(−54) just below.
        assert_eq!(one_minus_exp_neg(37.5), 1.0);
        assert_eq!(one_minus_exp_neg(1e300), 1.0);
        assert_eq!(one_minus_exp_neg(37.0), 1.0 - f64::EPSILON / 2.0);
    }

    #[test]
    fn one_minus_exp_neg_matches_the_library_to_two_ulp() {
        // Against the platform's −expm1(−x) (an independent implementation) over the range the
        // shear law uses, 0 … 37.5, on 200 000 points including both sides of each n ln 2.
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let x = 37.5 * f64::from(i) / 200_000.0;
            let (ours, lib) = (one_minus_exp_neg(x), -(-x).exp_m1());
            let ulp = f64::EPSILON * lib.abs().max(f64::MIN_POSITIVE);
            worst = worst.max((ours - lib).abs() / ulp);
        }
        assert!(worst <= 2.0, "{worst} ulp");
    }
}
