//! The steps of one run of [`super::run`]: the controllers (yaw loop, speed loops, slip-ratio
//! controller), the coupling judgement and actuation, the friction elements, the outputs and
//! the RK4 step, each on the run's [`State`] and [`Tally`].
//!
//! The order of every floating-point operation is that of the single function these steps were
//! cut from (issue 10), so a run's figures are the same to the last bit.

use crate::design::Design;
use crate::design::manoeuvre::{ControlSpec, Manoeuvre};
use crate::units::{M_S_PER_KMH, power_kw, rad_s_to_rpm};
use crate::vehicle::coupling::{self, Mode, SideDemand, SideJudgement};

use super::control::{self, FuzzyPid, slip_ratio};
use super::plant::{self, ConstraintCache, Constraints, Diagnostics, ELEMENTS, Inputs, Params, Q0, R, U};
use super::{
    PeakPoint, PeakSide, SETTLING_BAND, SHARED_SHAFT_SYNC_RAD_S, STEERING_SPEED_LIMIT_BAND, STEERING_STOP_TIME_S,
    Sample, SidePeaks, SideSample, SimError, Summary, TimeAtLevel, feed_forward, mode_index, slip_control_weight,
};

/// Below this sliding speed, rad/s, an engaged friction element counts as stopped sliding and
/// locks (about 0.01 1/min: far below any slip the controllers hold, so it only catches a
/// sliding speed that a step brought to zero without crossing it exactly).
const LOCK_SLIP_RAD_S: f64 = 1e-3;

/// What a run holds fixed: the design, the manoeuvre, the plant, the step.
pub(super) struct Setup<'a> {
    pub d: &'a Design,
    pub m: &'a Manoeuvre,
    pub c: &'a ControlSpec,
    pub p: Params,
    pub dt: f64,
    pub with_device: bool,
}

/// The controllers' memory from step to step.
struct Controller {
    speed: [FuzzyPid; 2],
    slip: [FuzzyPid; 2],
    yaw_integral: f64,
    /// Whether a side's speed loop was at what its side can deliver at the last step, pushing
    /// further: the yaw loop's integral then holds (cascade wind-up).
    inner_saturated: bool,
    mode: [Mode; 2],
    prev_slip: [f64; 2],
}

impl Controller {
    fn new(c: &ControlSpec) -> Self {
        let pid = || {
            FuzzyPid::new(
                [c.speed_kp_nm_s_rad, c.speed_ki_nm_rad, c.speed_kd_nm_s2_rad],
                c.speed_error_scale_rad_s,
                c.speed_error_rate_scale_rad_s2,
                c.fuzzy_gain_range,
                control::RATE_FILTER_S,
            )
        };
        let slip_pid =
            || FuzzyPid::new([c.slip_kp_nm, 0.0, c.slip_kd_nm_s], 0.5, 5.0, c.fuzzy_gain_range, control::RATE_FILTER_S);
        Controller {
            speed: [pid(), pid()],
            slip: [slip_pid(), slip_pid()],
            yaw_integral: 0.0,
            inner_saturated: false,
            mode: [Mode::None; 2],
            prev_slip: [0.0; 2],
        }
    }

    /// The yaw loop: the factor that raises the desired yaw rate of Eq. (10) in the sprocket
    /// speed set-points, from the yaw-rate error `yaw_d` − `r` (1: no yaw feedback).
    #[inline]
    fn yaw_gain(&mut self, c: &ControlSpec, yaw_d: f64, r: f64, dt: f64) -> f64 {
        if !(c.yaw_feedback && yaw_d.abs() > 1e-9) {
            return 1.0;
        }
        let e = yaw_d.abs() - yaw_d.signum() * r;
        let raise = c.yaw_kp_s_rad * e + c.yaw_ki_rad * self.yaw_integral;
        // Conditional integration in the cascade: the yaw loop acts through the sprocket speed
        // loops, so while one of them is at what its side can deliver (and pushing further),
        // a larger set-point turns no faster and the integral holds, except to unwind
        // (Åström & Hägglund, *Advanced PID Control*, 2006, sec. 3.5, wind-up in cascade
        // control: the outer integrator is stopped while the inner loop saturates). Without
        // it the yaw integral grew over the whole torque-limited rise and the yaw rate
        // overshot Eq. (10)'s by 8–29 % (docs/simulation.md, "The yaw loops").
        let held = c.yaw_conditional_integration && self.inner_saturated && e > 0.0;
        // With `yaw_integration_band`, the integral grows only on a small error: the lag of
        // the turn-in, while the tracks slip 50–57 % and the yaw inertia is accelerated, is
        // left to the proportional part instead of being stored and released as overshoot
        // (it still unwinds on a negative error).
        let held = held || c.yaw_integration_band.is_some_and(|b| e > b * yaw_d.abs());
        if !held
            && ((0.0..c.yaw_max_raise).contains(&raise)
                || (raise <= 0.0 && e > 0.0)
                || (raise >= c.yaw_max_raise && e < 0.0))
        {
            self.yaw_integral += e * dt;
        }
        1.0 + raise.clamp(0.0, c.yaw_max_raise)
    }
}

/// What one step decides and measures, filled in as the step goes.
#[derive(Default)]
pub(super) struct Step {
    t: f64,
    /// The last step: outputs only, no integration and no accumulation over dt.
    last: bool,
    /// Desired yaw rate (signed) and speed of the centre, from the driver.
    yaw_d: f64,
    speed_d: f64,
    /// Sprocket speed set-points.
    set: [f64; 2],
    /// The torque each side's controllers ask of its sun (T_LL, Eqs. (11), (12)).
    t_ll: [f64; 2],
    /// The sense each speed loop drives its track in.
    senses: [f64; 2],
    /// The elements commanded closed, [side][clutch 1, clutch 2, brake 1].
    engaged: [[bool; 3]; 2],
    /// Shaft speeds and the steering shaft's speed at the step start, before any lock-up.
    q: [f64; 5],
    w_st: f64,
    /// Speed of the centre after the lock-ups.
    speed: f64,
}

impl Step {
    pub(super) fn new(t: f64, last: bool, yaw_d: f64, speed_d: f64) -> Self {
        Step { t, last, yaw_d, speed_d, ..Step::default() }
    }
}

/// The state of a run: the plant's state, what the controllers hold, their memory.
pub(super) struct State {
    s: Vec<f64>,
    inp: Inputs,
    ctl: Controller,
    ff_cache: (f64, [f64; 2]),
}

/// The RK4 stages and the evaluations' outputs.
pub(super) struct Rk4 {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
    /// The outputs of the step start's evaluation (k1).
    diag: Diagnostics,
    scratch: Diagnostics,
}

impl Rk4 {
    pub(super) fn new(n: usize) -> Self {
        Rk4 {
            k: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            tmp: vec![0.0; n],
            diag: Diagnostics::default(),
            scratch: Diagnostics::default(),
        }
    }

    /// One classical RK4 step of `s` over dt; k1 is the evaluation of [`State::break_loose`].
    #[inline]
    fn advance(&mut self, p: &Params, inp: &Inputs, stuck: &Constraints, s: &mut [f64], dt: f64) {
        let n = s.len();
        let [k1, k2, k3, k4] = &mut self.k;
        let (k1, tmp) = (&k1[..n], &mut self.tmp[..n]);
        for i in 0..n {
            tmp[i] = s[i] + 0.5 * dt * k1[i];
        }
        plant::derivative(p, inp, stuck, tmp, k2, &mut self.scratch);
        let k2 = &k2[..n];
        for i in 0..n {
            tmp[i] = s[i] + 0.5 * dt * k2[i];
        }
        plant::derivative(p, inp, stuck, tmp, k3, &mut self.scratch);
        let k3 = &k3[..n];
        for i in 0..n {
            tmp[i] = s[i] + dt * k3[i];
        }
        plant::derivative(p, inp, stuck, tmp, k4, &mut self.scratch);
        let k4 = &k4[..n];
        for i in 0..n {
            s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

impl State {
    /// At rest, brake 1 holding each ring (Table 5, straight).
    pub(super) fn new(x: &Setup) -> Self {
        let mut inp = Inputs { sigma: [1.0, 1.0], ..Inputs::default() };
        for side in 0..2 {
            inp.elements[side][2].engaged = true;
            inp.elements[side][2].stuck = true;
        }
        State { s: vec![0.0; x.p.len()], inp, ctl: Controller::new(x.c), ff_cache: (f64::NAN, [0.0; 2]) }
    }

    /// The state's length.
    pub(super) fn len(&self) -> usize {
        self.s.len()
    }

    /// The controllers at the step start (sampled, held over the step): the yaw loop, then each
    /// side's speed loop and slip-ratio controller.
    #[inline]
    pub(super) fn control(&mut self, x: &Setup, k: &mut Step) {
        let yaw_ref = k.yaw_d * self.ctl.yaw_gain(x.c, k.yaw_d, self.s[R], x.dt);
        if self.ff_cache.0 != k.yaw_d {
            self.ff_cache = (k.yaw_d, feed_forward(x.d, x.m, k.yaw_d));
        }
        let ff = self.ff_cache.1;
        let mut saturated = false;
        for (side, &ff) in ff.iter().enumerate() {
            saturated |= self.speed_loop(x, k, side, yaw_ref, ff);
        }
        self.ctl.inner_saturated = saturated;
        k.senses = [k.set[0].signum(), k.set[1].signum()].map(|x| if x == 0.0 { 1.0 } else { x });
    }

    /// One side's speed loop (fuzzy PID, Fig. 8) and slip-ratio controller (Fig. 10): fills its
    /// set-point and T_LL; true when the side's actuators are at their limit with the loop
    /// asking for more.
    #[inline]
    fn speed_loop(&mut self, x: &Setup, k: &mut Step, side: usize, yaw_ref: f64, ff: f64) -> bool {
        let (p, c, s, dt) = (&x.p, x.c, &self.s, x.dt);
        let rz = p.sprocket_radius_m;
        let ys = p.side_y(side);
        k.set[side] = (k.speed_d - yaw_ref * ys) / rz; // sprocket speed set-point, Eq. (10)
        let wc = s[Q0 + 2 * side];
        let e = k.set[side] - wc;
        let avail = p.prop.torque_at(rad_s_to_rpm(p.sun_speed(s, side)));
        // What the side can deliver at the sun now: the motor's envelope, and with the
        // device the steering motor's through gear pair 2 at the speed clutch 2 would turn it.
        let ws = p.sun_speed(s, side);
        let steer_reach = p.i2 * p.steer.torque_at(rad_s_to_rpm(p.i2 * ws));
        let reach = if x.with_device { avail + steer_reach } else { avail };
        let t11 = self.ctl.speed[side].step_clamped(e, dt, ff, reach); // T_11, T_22
        // Slip-ratio controller (Fig. 10, Eq. (13)): removes torque when the track spins
        // beyond s_des.
        let belt = rz * wc;
        let ground = s[U] - s[R] * ys;
        let slip = slip_ratio(belt, ground);
        self.ctl.prev_slip[side] = slip;
        let es = slip - c.slip_desired;
        // Eq. (13) is ill-conditioned while the belt barely moves (s jumps between −1 and
        // +1 around r ω = 0): the controller acts from a belt speed of 0.2 m/s, and removes
        // at most half the motor's envelope.
        let fade = slip_control_weight(belt);
        let dts = if es > 0.0 && fade > 0.0 {
            let limit = 0.5 * p.prop.torque_at(rad_s_to_rpm(p.sun_speed(s, side)));
            -belt.signum() * fade * self.ctl.slip[side].step(es, dt, false).clamp(0.0, limit)
        } else {
            self.ctl.slip[side].step(0.0, dt, false);
            0.0
        };
        k.t_ll[side] = t11 + dts; // Eqs. (11), (12)
        // The side's actuators at their limit and the speed loop asking for more (the
        // slip controller's ΔT taking torque away is not saturation).
        k.t_ll[side].abs() >= reach * (1.0 - 1e-9) && k.t_ll[side] * e > 0.0
    }

    /// Fig. 9's coupling judgement of both sides' demands (with the device only).
    #[inline]
    fn judge(&self, x: &Setup, k: &Step) -> Option<[SideJudgement; 2]> {
        let demand = |side: usize| SideDemand {
            torque_nm: k.t_ll[side] * k.senses[side],
            // The sun speed with the ring held, (1 + k) ω_carrier, as the steady judgement
            // takes it: in power coupling the driven ring slows the sun, and judging on that
            // lower speed found the motor's envelope sufficient and left the mode at once.
            speed_rpm: rad_s_to_rpm(((1.0 + x.p.k) * self.s[Q0 + 2 * side]).abs()),
            sense: k.senses[side],
        };
        if !x.with_device {
            return None;
        }
        let outer = if k.set[1].abs() >= k.set[0].abs() { 1 } else { 0 };
        let (jo, ji) = coupling::judge(x.d, demand(outer), demand(1 - outer));
        let mut out = [jo; 2];
        out[1 - outer] = ji;
        Some(out)
    }

    /// The coupling judgement (Fig. 9) and the actuation: each side's mode, its motor torque
    /// and the elements it closes, then the steering motor's torque.
    #[inline]
    pub(super) fn actuate(&mut self, x: &Setup, k: &mut Step) {
        let judged = self.judge(x, k);
        let mut steer_cmd = 0.0;
        k.engaged = [[false, false, true]; 2];
        for side in 0..2 {
            let (mode, st) = self.side_mode(x, k, side, judged);
            self.ctl.mode[side] = mode;
            let (p, inp) = (&x.p, &mut self.inp);
            let avail = p.prop.torque_at(rad_s_to_rpm(p.sun_speed(&self.s, side)));
            let want = k.t_ll[side];
            let tm = want.clamp(-avail, avail);
            inp.motor_nm[side] = if mode == Mode::Torque { avail * want.signum() } else { tm };
            let sense = k.senses[side];
            let sigma = if x.d.coupling.reverse_mechanism { sense } else { 1.0 };
            let closed_before = inp.elements[side][0].engaged || inp.elements[side][1].engaged;
            if !closed_before {
                inp.sigma[side] = sigma;
            }
            match mode {
                Mode::None => {}
                Mode::Torque => {
                    k.engaged[side] = [false, true, true];
                    steer_cmd += inp.sigma[side] * sense * st;
                }
                Mode::Power => {
                    k.engaged[side] = [true, false, false];
                    steer_cmd += inp.sigma[side] * sense * st;
                }
            }
        }
        self.steer(x, k, steer_cmd);
    }

    /// One side's mode and steering-motor torque: Fig. 9's verdict, held by the hysteresis,
    /// refused where the shared steering shaft cannot take the side now.
    #[inline]
    fn side_mode(&self, x: &Setup, k: &Step, side: usize, judged: Option<[SideJudgement; 2]>) -> (Mode, f64) {
        let (p, c, s, d) = (&x.p, x.c, &self.s, x.d);
        let ws = p.sun_speed(s, side);
        let avail = p.prop.torque_at(rad_s_to_rpm(ws));
        let want = k.t_ll[side];
        let sense = k.senses[side];
        let mut mode = judged.map_or(Mode::None, |j| j[side].mode);
        let mut st = judged.map_or(0.0, |j| j[side].steering_torque_nm);
        // Hysteresis: a coupled side stays coupled until its demand falls well inside the
        // envelope — while the steering motor can still turn its shaft: at or beyond its
        // maximum speed it gives nothing (Table 4's envelope ends there), and a clutch held
        // closed let the sun drag the motor past it (the 2 B turn's outer sun to 1205 1/min
        // against 1200, i_2 = 1), the loop chattering on the envelope's edge with the sun
        // torque falling to the shaft's inertia torque every 16 ms. Fig. 9's judgement
        // itself serves no side there (the steering motor has no torque at that speed).
        let can_turn = |shaft_rad_s: f64| rad_s_to_rpm(shaft_rad_s).abs() < p.steer.max_speed_rpm;
        if x.with_device
            && mode == Mode::None
            && self.ctl.mode[side] == Mode::Torque
            && want * sense > c.mode_exit_fraction * avail
            && can_turn(p.i2 * ws)
            && judged.is_some_and(|j| j[1 - side].mode != Mode::Torque || d.coupling.reverse_mechanism)
        {
            mode = Mode::Torque;
            st = ((want.abs() - avail) / p.i2).max(0.0);
        }
        // The same for power coupling, on the envelope at the ring-held sun speed: the ring
        // keeps carrying k T_sun through gear pair 1 (Fig. 9's power branch).
        let held = p.prop.torque_at(rad_s_to_rpm((1.0 + p.k) * s[Q0 + 2 * side]));
        if x.with_device
            && mode == Mode::None
            && self.ctl.mode[side] == Mode::Power
            && want * sense > c.mode_exit_fraction * held
            && can_turn(p.i1 * s[Q0 + 2 * side + 1])
            && judged.is_some_and(|j| j[1 - side].mode == Mode::None)
        {
            mode = Mode::Power;
            st = p.k * want.abs().min(p.prop.torque_nm) / (p.i1 * d.coupling.gear_pair_1_efficiency);
        }
        if x.with_device && mode != Mode::None && !self.shaft_takes(x, k, side, mode) {
            return (Mode::None, 0.0);
        }
        (mode, st)
    }

    /// Whether `side` may couple in `mode` now. One steering shaft serves both sides (section
    /// 3.1's reverse mechanism). A side's clutch closes on it only as the clutch stage designs
    /// the engagement — onto a standing shaft (`clutch::duty`: a standing steering motor joined
    /// to the running sun or ring path) — or onto a shaft that already turns within
    /// SHARED_SHAFT_SYNC_RAD_S of the speed this side needs (the other side holding it at a
    /// mirror speed, as in a pivot turn). Otherwise the side waits, uncoupled, until the free
    /// shaft has been brought to rest (50 ms, [`State::steer`]). Closed against a shaft held by
    /// the other side at a large speed difference, or still running down from the other side's
    /// coupling, the clutch slipped at its full dynamic capacity, dragged both sides through the
    /// shaft and opened again: in the 0.5 B turn a 450 N·m spike on the inner sun each time (the
    /// inner sun stands while the shaft turns with the outer one at 840 1/min), none of it
    /// traction.
    #[inline]
    fn shaft_takes(&self, x: &Setup, k: &Step, side: usize, mode: Mode) -> bool {
        let (p, s, inp) = (&x.p, &self.s, &self.inp);
        let e = if mode == Mode::Torque { 1 } else { 0 };
        if inp.elements[side][e].engaged {
            return true;
        }
        let can_turn = |shaft_rad_s: f64| rad_s_to_rpm(shaft_rad_s).abs() < p.steer.max_speed_rpm;
        let closed = inp.elements[side][0].engaged || inp.elements[side][1].engaged;
        let sigma = if closed {
            inp.sigma[side]
        } else if x.d.coupling.reverse_mechanism {
            k.senses[side]
        } else {
            1.0
        };
        let g = p.row(side, ELEMENTS[e], sigma);
        let rel: f64 = (0..5).map(|i| g[i] * s[Q0 + i]).sum();
        let other = 1 - side;
        let shaft_free = !(inp.elements[other][0].engaged || inp.elements[other][1].engaged);
        let standing = shaft_free && s[Q0 + 4].abs() <= SHARED_SHAFT_SYNC_RAD_S;
        // Nor onto a shaft at or beyond the steering motor's top speed, or one the sun
        // would take there: the motor has nothing to give (Table 4).
        let joined = if mode == Mode::Torque { p.i2 * p.sun_speed(s, side) } else { p.i1 * s[Q0 + 2 * side + 1] };
        (standing || rel.abs() <= SHARED_SHAFT_SYNC_RAD_S) && can_turn(s[Q0 + 4]) && can_turn(joined)
    }

    /// The steering motor's torque from the sides' command, within its envelope and its speed
    /// limiter; with no clutch closed it brings its shaft to rest.
    #[inline]
    fn steer(&mut self, x: &Setup, k: &mut Step, mut steer_cmd: f64) {
        let p = &x.p;
        let w_st = self.s[Q0 + 4];
        let st_avail = p.steer.torque_at(rad_s_to_rpm(w_st));
        if k.engaged.iter().all(|e| !e[0] && !e[1]) {
            // No clutch closed: the steering motor is off (Table 5) and brings its shaft to
            // rest within 50 ms, so that the next engagement starts from a standing shaft.
            steer_cmd = -p.j_steer * w_st / STEERING_STOP_TIME_S;
        }
        // The steering motor's drive limits its speed: a torque that would speed the shaft up
        // fades to zero over the last STEERING_SPEED_LIMIT_BAND of its top speed, as a drive's
        // speed limiter does, instead of falling from 159 N·m to nothing at 1200 1/min (Table
        // 4's envelope). At that edge a torque-coupled side hunted: coupled below it, dropped
        // above it, every 2–4 ms (the 2 B turn-in, whose outer sun reaches 1200 1/min at i_2 =
        // 1). With the fade the shaft settles just below the top speed with the torque the
        // fade leaves.
        let fade = if steer_cmd * w_st > 0.0 {
            let top = p.steer.max_speed_rpm;
            ((top - rad_s_to_rpm(w_st).abs()) / (STEERING_SPEED_LIMIT_BAND * top)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        self.inp.steer_nm = fade * steer_cmd.clamp(-st_avail, st_avail);
        k.w_st = w_st;
    }

    /// The friction elements: open, close (counting the closing), lock; a lock-up projects the
    /// shaft speeds onto the new constraints, its energy going to the closings that lock now.
    #[inline]
    pub(super) fn engage(&mut self, x: &Setup, k: &mut Step, tally: &mut Tally) {
        let (p, dt) = (&x.p, x.dt);
        k.q = [self.s[Q0], self.s[Q0 + 1], self.s[Q0 + 2], self.s[Q0 + 3], self.s[Q0 + 4]];
        let mut locking: Vec<(usize, usize)> = Vec::new();
        for side in 0..2 {
            for (e, el) in ELEMENTS.iter().enumerate() {
                let g = p.row(side, *el, self.inp.sigma[side]);
                let rel: f64 = (0..5).map(|i| g[i] * k.q[i]).sum();
                let st = &mut self.inp.elements[side][e];
                if !k.engaged[side][e] {
                    *st = plant::ElementState { prev_rel: rel, ..Default::default() };
                    continue;
                }
                if !st.engaged {
                    tally.engagements[e] += 1;
                    tally.engagement_energy[side][e] = 0.0;
                    st.engaged = true;
                    st.stuck = false;
                    st.slip_torque_nm = p.caps[e].1 * rel.signum();
                    st.prev_rel = rel;
                }
                // It locks when its sliding speed passed through zero, or when its dynamic
                // torque alone would stop the sliding within this step (|rel| ≤ T_dyn g M⁻¹ gᵀ
                // dt): holding a slip torque over a step in which the sliding reverses drove
                // the shafts the wrong way (EM clutch 1 closing at −0.3 rad/s spun the ring
                // and steering shaft to −150 1/min at 8 B).
                let minv_g = p.m_inv(&g);
                let mobility: f64 = (0..5).map(|i| g[i] * minv_g[i]).sum();
                let stops = rel.abs() <= p.caps[e].1 * mobility * dt;
                if !st.stuck && (rel.abs() < LOCK_SLIP_RAD_S || rel * st.prev_rel <= 0.0 || stops) {
                    st.stuck = true;
                    locking.push((side, e));
                }
                if !st.stuck {
                    st.slip_torque_nm = p.caps[e].1 * rel.signum();
                }
                st.prev_rel = rel;
            }
        }
        if !locking.is_empty() {
            // The lock-up's energy (the inelastic projection) belongs to the closings that lock
            // now: part of their engagement's friction work (shared evenly when several lock in
            // one step), so that a clutch closing on a shaft at a small speed difference still
            // counts its ½ J_eff Δω².
            let w = plant::project(p, &self.inp, &mut self.s);
            tally.lock_loss += w;
            if !k.last {
                let share = w / locking.len() as f64;
                for &(side, e) in &locking {
                    tally.slip_energy[e] += share;
                    tally.add_engagement_energy(side, e, share);
                }
            }
        }
    }

    /// Breaks loose what the constraints cannot hold, the most overloaded first, evaluating the
    /// derivative (k1, with its outputs) each time; the constraints the step then runs with.
    #[inline]
    pub(super) fn break_loose<'c>(
        &mut self,
        x: &Setup,
        cache: &'c mut ConstraintCache,
        rk: &mut Rk4,
    ) -> &'c Constraints {
        let p = &x.p;
        for _ in 0..6 {
            let stuck = cache.get(p, &self.inp);
            plant::derivative(p, &self.inp, stuck, &self.s, &mut rk.k[0], &mut rk.diag);
            let mut worst: Option<(usize, usize, f64)> = None;
            for side in 0..2 {
                for e in 0..3 {
                    let st = &self.inp.elements[side][e];
                    if st.engaged && st.stuck {
                        let over = rk.diag.lambda[side][e].abs() / p.caps[e].0;
                        if over > 1.0 && worst.is_none_or(|w| over > w.2) {
                            worst = Some((side, e, over));
                        }
                    }
                }
            }
            let Some((side, e, _)) = worst else { break };
            let st = &mut self.inp.elements[side][e];
            st.stuck = false;
            st.slip_torque_nm = p.caps[e].1 * rk.diag.lambda[side][e].signum();
        }
        // The stages below see the elements as they slip now (k1 too, except after six
        // break-aways in one step, which leaves nothing stuck).
        cache.get(p, &self.inp)
    }

    /// One side's outputs at the step start, its elements' torques and slip energy into the
    /// tally.
    #[inline]
    fn side_sample(&self, x: &Setup, k: &Step, diag: &Diagnostics, side: usize, tally: &mut Tally) -> SideSample {
        let (p, s, dt) = (&x.p, &self.s, x.dt);
        let wc = s[Q0 + 2 * side];
        let ws = p.sun_speed(s, side);
        let tm = self.inp.motor_nm[side];
        let mut et = [0.0; 3];
        let mut slipping = [false; 3];
        let mut closed = [false; 3];
        for e in 0..3 {
            let st = &self.inp.elements[side][e];
            closed[e] = st.engaged;
            slipping[e] = st.engaged && !st.stuck;
            et[e] = if !st.engaged {
                0.0
            } else if st.stuck {
                diag.lambda[side][e]
            } else {
                st.slip_torque_nm
            };
            tally.elem_torque[e] = tally.elem_torque[e].max(et[e].abs());
            if slipping[e] {
                let g = p.row(side, ELEMENTS[e], self.inp.sigma[side]);
                let rel: f64 = (0..5).map(|i| g[i] * k.q[i]).sum();
                if !k.last {
                    tally.slip_energy[e] += (st.slip_torque_nm * rel).abs() * dt;
                    tally.add_engagement_energy(side, e, (st.slip_torque_nm * rel).abs() * dt);
                }
            }
        }
        SideSample {
            sprocket_speed_rpm: rad_s_to_rpm(wc),
            sprocket_torque_nm: diag.sprocket_nm[side],
            sprocket_power_kw: diag.sprocket_nm[side] * wc / crate::units::W_PER_KW,
            motor_torque_nm: tm,
            motor_speed_rpm: rad_s_to_rpm(ws),
            motor_power_kw: power_kw(tm, rad_s_to_rpm(ws)),
            sun_torque_nm: tm + p.i2 * et[1],
            slip_ratio: self.ctl.prev_slip[side],
            mode: self.ctl.mode[side],
            element_torque_nm: et,
            element_slipping: slipping,
            element_engaged: closed,
        }
    }

    /// The outputs at the step start into the tally (and the time series).
    #[inline]
    pub(super) fn record(&self, x: &Setup, k: &mut Step, rk: &Rk4, tally: &mut Tally) {
        let diag = &rk.diag;
        let (p, s) = (&x.p, &self.s);
        k.speed = (s[U] * s[U] + s[plant::V] * s[plant::V]).sqrt();
        tally.yaw(x, k, s[R]);
        let left = self.side_sample(x, k, diag, 0, tally);
        tally.side(x, k, 0, &left, p.sun_speed(s, 0));
        let right = self.side_sample(x, k, diag, 1, tally);
        tally.side(x, k, 1, &right, p.sun_speed(s, 1));
        let sides = [left, right];
        tally.peak_points(x, k, s[R], &sides);
        tally.st_torque = tally.st_torque.max(self.inp.steer_nm.abs());
        tally.st_power = tally.st_power.max(power_kw(self.inp.steer_nm, rad_s_to_rpm(k.w_st)).abs());
        if tally.sample_s > 0.0 && k.t + 1e-9 >= tally.next_sample {
            tally.next_sample += tally.sample_s;
            tally.samples.push(Sample {
                t_s: k.t,
                x_m: s[plant::X],
                y_m: s[plant::Y],
                heading_rad: s[plant::PSI],
                speed_kmh: k.speed / M_S_PER_KMH,
                yaw_rate_rad_s: s[R],
                yaw_rate_desired_rad_s: k.yaw_d,
                sides,
                steering_motor_torque_nm: self.inp.steer_nm,
                steering_motor_speed_rpm: rad_s_to_rpm(k.w_st),
            });
        }
    }

    /// One RK4 step, then the divergence check on the new state.
    #[inline]
    pub(super) fn advance(&mut self, x: &Setup, k: &Step, stuck: &Constraints, rk: &mut Rk4) -> Result<(), SimError> {
        rk.advance(&x.p, &self.inp, stuck, &mut self.s, x.dt);
        let (s, d) = (&self.s, x.d);
        let max_w =
            2.0 * crate::units::rpm_to_rad_s(d.propulsion_motor.max_speed_rpm.max(d.steering_motor.max_speed_rpm));
        let bad = if let Some(i) = s.iter().position(|x| !x.is_finite()) {
            Some(format!("state {i} is not finite"))
        } else if k.speed > 100.0 {
            Some(format!("vehicle speed {:.1} m/s", k.speed))
        } else if s[R].abs() > 20.0 {
            Some(format!("yaw rate {:.1} rad/s", s[R]))
        } else {
            (0..5).find(|i| s[Q0 + i].abs() > max_w).map(|i| format!("shaft {i} at {:.0} rad/s", s[Q0 + i]))
        };
        match bad {
            Some(what) => Err(SimError::Diverged {
                manoeuvre: x.m.name.clone(),
                variant: if x.with_device { "with the device" } else { "without the device" },
                t_s: k.t + x.dt,
                what,
                step_s: x.dt,
            }),
            None => Ok(()),
        }
    }

    /// The run's summary from the tally and the final state: peaks, the yaw figures, the energy
    /// balance.
    pub(super) fn summary(&self, x: &Setup, tally: Tally) -> (Summary, Vec<Sample>) {
        let (p, s, dt) = (&x.p, &self.s, x.dt);
        let e = |i: usize| s[plant::E0 + i];
        let work = e(0) + e(1) + e(2);
        let ke = p.kinetic_energy(s);
        let losses = e(3) + e(4) + e(5) + e(6) + tally.lock_loss;
        let scale = e(0).abs() + e(1).abs() + e(2).abs() + ke + e(3).abs() + e(4).abs() + e(5).abs() + e(6).abs();
        let residual = if scale > 0.0 { (work - ke - losses).abs() / scale } else { 0.0 };
        let yaw_final = tally.yaw_final;
        let summary = Summary {
            yaw_rate_desired_rad_s: yaw_final,
            final_yaw_rate_rad_s: if tally.tail_n > 0 { tally.tail_sum / tally.tail_n as f64 } else { s[R].abs() },
            peak_yaw_rate_rad_s: tally.peak_yaw,
            yaw_overshoot_pct: if yaw_final > 0.0 { 100.0 * (tally.peak_yaw - yaw_final) / yaw_final } else { 0.0 },
            yaw_settling_time_s: match tally.outside_band {
                None => Some(0.0),
                Some(t) if t + 0.5 * dt < x.m.duration_s => Some(t + dt),
                Some(_) => None,
            },
            time_to_90pct_yaw_s: tally.t90,
            yaw_shortfall_rad: tally.shortfall,
            final_speed_kmh: (s[U] * s[U] + s[plant::V] * s[plant::V]).sqrt() / M_S_PER_KMH,
            sides: tally.peaks,
            steering_motor_torque_nm: tally.st_torque,
            steering_motor_power_kw: tally.st_power,
            element_torque_nm: tally.elem_torque,
            element_slip_energy_j: tally.slip_energy,
            sun_torque_time_at_level: tally.spectra,
            element_engagements: tally.engagements,
            element_engagement_energy_j: tally.max_engagement_energy,
            peak_points: [tally.peak_sun.1, tally.peak_power.1].into_iter().flatten().collect(),
            motor_work_j: work,
            energy_j: [ke, e(3), e(4), e(5), e(6) + tally.lock_loss],
            energy_residual: residual,
        };
        (summary, tally.samples)
    }
}

/// What a run accumulates for its summary, step by step.
pub(super) struct Tally {
    /// Eq. (10)'s final yaw rate (magnitude).
    yaw_final: f64,
    peaks: [SidePeaks; 2],
    peak_yaw: f64,
    t90: Option<f64>,
    st_torque: f64,
    st_power: f64,
    /// The last step start outside the settling band.
    outside_band: Option<f64>,
    elem_torque: [f64; 3],
    slip_energy: [f64; 3],
    /// Σ |ω| and the count over the last 0.5 s.
    tail_sum: f64,
    tail_n: u32,
    lock_loss: f64,
    shortfall: f64,
    spectra: [TimeAtLevel; 2],
    engagements: [u32; 3],
    /// The slip energy of each element's current closing, `[side][element]`.
    engagement_energy: [[f64; 3]; 2],
    max_engagement_energy: [f64; 3],
    peak_sun: (f64, Option<PeakPoint>),
    peak_power: (f64, Option<PeakPoint>),
    sample_s: f64,
    next_sample: f64,
    /// The time series.
    samples: Vec<Sample>,
}

impl Tally {
    pub(super) fn new(yaw_final: f64, sample_s: f64) -> Self {
        Tally {
            yaw_final,
            peaks: [SidePeaks::default(); 2],
            peak_yaw: 0.0,
            t90: None,
            st_torque: 0.0,
            st_power: 0.0,
            outside_band: None,
            elem_torque: [0.0; 3],
            slip_energy: [0.0; 3],
            tail_sum: 0.0,
            tail_n: 0,
            lock_loss: 0.0,
            shortfall: 0.0,
            spectra: [TimeAtLevel::default(), TimeAtLevel::default()],
            engagements: [0; 3],
            engagement_energy: [[0.0; 3]; 2],
            max_engagement_energy: [0.0; 3],
            peak_sun: (0.0, None),
            peak_power: (0.0, None),
            sample_s,
            next_sample: 0.0,
            samples: Vec::new(),
        }
    }

    /// Adds slip energy to the current closing of element `e` of `side`.
    #[inline]
    fn add_engagement_energy(&mut self, side: usize, e: usize, w: f64) {
        self.engagement_energy[side][e] += w;
        self.max_engagement_energy[e] = self.max_engagement_energy[e].max(self.engagement_energy[side][e]);
    }

    /// The yaw figures at yaw rate `r`: peak, settling band (Åström & Murray, sec. 5.3), 90 %,
    /// shortfall, the final mean.
    #[inline]
    fn yaw(&mut self, x: &Setup, k: &Step, r: f64) {
        self.peak_yaw = self.peak_yaw.max(r.abs());
        if (r.abs() - self.yaw_final).abs() > SETTLING_BAND * self.yaw_final {
            self.outside_band = Some(k.t);
        }
        if self.t90.is_none() && self.yaw_final > 0.0 && r.abs() >= 0.9 * self.yaw_final {
            self.t90 = Some(k.t);
        }
        if !k.last {
            self.shortfall += (k.yaw_d.abs() - r.abs()).max(0.0) * x.dt;
        }
        if k.t >= x.m.duration_s - 0.5 - 1e-12 {
            self.tail_sum += r.abs();
            self.tail_n += 1;
        }
    }

    /// One side's peaks, time per mode and sun-torque spectrum (`ws`: its sun speed).
    #[inline]
    fn side(&mut self, x: &Setup, k: &Step, side: usize, sp: &SideSample, ws: f64) {
        let pk = &mut self.peaks[side];
        pk.sprocket_torque_nm = pk.sprocket_torque_nm.max(sp.sprocket_torque_nm.abs());
        pk.sprocket_power_kw = pk.sprocket_power_kw.max(sp.sprocket_power_kw.abs());
        pk.motor_torque_nm = pk.motor_torque_nm.max(sp.motor_torque_nm.abs());
        pk.motor_power_kw = pk.motor_power_kw.max(sp.motor_power_kw.abs());
        pk.sun_torque_nm = pk.sun_torque_nm.max(sp.sun_torque_nm.abs());
        pk.slip_ratio = pk.slip_ratio.max(sp.slip_ratio);
        if !k.last {
            pk.mode_time_s[mode_index(sp.mode)] += x.dt;
            self.spectra[side].add(sp.sun_torque_nm, ws, x.dt);
        }
    }

    /// The instants of the largest sun torque and the largest sprocket power so far.
    #[inline]
    fn peak_points(&mut self, x: &Setup, k: &Step, r: f64, sides: &[SideSample; 2]) {
        let [a, b] = sides;
        let (rz, k_ratio) = (x.p.sprocket_radius_m, x.p.k);
        let point = |what: &'static str| PeakPoint {
            what,
            t_s: k.t,
            yaw_rate_rad_s: r.abs(),
            speed_kmh: k.speed / M_S_PER_KMH,
            sides: [(a, k.senses[0]), (b, k.senses[1])].map(|(y, sense): (&SideSample, f64)| PeakSide {
                sun_torque_nm: y.sun_torque_nm,
                held_sun_speed_rpm: y.sprocket_speed_rpm * (1.0 + k_ratio),
                belt_speed_m_s: crate::units::rpm_to_rad_s(y.sprocket_speed_rpm) * rz,
                sprocket_torque_nm: y.sprocket_torque_nm,
                sense,
            }),
        };
        let sun = a.sun_torque_nm.abs().max(b.sun_torque_nm.abs());
        if sun > self.peak_sun.0 {
            self.peak_sun = (sun, Some(point("sun torque")));
        }
        let power = a.sprocket_power_kw.abs().max(b.sprocket_power_kw.abs());
        if power > self.peak_power.0 {
            self.peak_power = (power, Some(point("sprocket power")));
        }
    }
}
