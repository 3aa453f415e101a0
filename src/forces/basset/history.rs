//! Per-particle history of slip increments and the quadrature weights shared by all particles.

use super::BassetMethod;
use super::grunwald::{exact_weight_table, stirling_ratio};
use super::window_tail::{TAIL_COEFFICIENTS, TAIL_TIMES};
use crate::math::Vec3;
use std::collections::VecDeque;

/// Weights of one method at one step size, shared by every particle.
#[derive(Clone, Debug, PartialEq)]
pub struct BassetKernel {
    pub method: BassetMethod,
    /// Step [s].
    pub h: f64,
    /// `c_k` for k = 0..len: the history length (Grünwald) or the window (window_tail), in steps.
    weights: Vec<f64>,
    /// Per tail term: decay per step, weight of an increment entering the tail, scale, and
    /// weight of the initial jump entering the tail.
    tail: [(f64, f64, f64, f64); 10],
}

impl BassetKernel {
    /// Weights for `method` with step `h` [s] and `length` steps of history (Grünwald: older
    /// increments are dropped) or of window (window_tail: older increments go to the tail).
    pub fn new(method: BassetMethod, h: f64, length: usize) -> Self {
        let length = length.max(1);
        let weights = match method {
            BassetMethod::GrunwaldExact => exact_weight_table(length),
            BassetMethod::GrunwaldStirling => (0..length).map(|k| stirling_ratio(k as f64)).collect(),
            BassetMethod::WindowTail => {
                (0..length).map(|k| 2.0 * ((k as f64 + 1.0).sqrt() - (k as f64).sqrt())).collect()
            }
        };
        let t_win = length as f64 * h;
        let tail = std::array::from_fn(|i| {
            let ti = TAIL_TIMES[i] * t_win;
            let q = (-h / (2.0 * ti)).exp();
            // An increment entering the tail sits k = length steps back.
            let entry = 2.0 * ti / h * (-(length as f64) * h / (2.0 * ti)).exp() * (1.0 - q);
            let scale = TAIL_COEFFICIENTS[i] * (std::f64::consts::E / ti).sqrt();
            // A ramp entering is averaged over its step; the jump is a point `length` steps back.
            let jump = (-(length as f64) * h / (2.0 * ti)).exp();
            (q, entry, scale, jump)
        });
        Self { method, h, weights, tail }
    }

    /// Weight `beta` on the sum at `t_n+1` (against the one at `t_n`) that centres the history
    /// force at the time level `t_n + alpha h` of the particle update. The window weights integrate
    /// piecewise-linear slip exactly, so their sum is the integral at `t_n+1`: `beta = alpha`. The
    /// Grünwald sums of backward slip differences are second-order approximations of the integral
    /// a quarter step earlier, at `t_n+1 - h/4` (the shifted Grünwald evaluation for `q = -1/2`):
    /// `beta = alpha + 1/4`, at most 1.
    pub fn blend(&self, alpha: f64) -> f64 {
        match self.method {
            BassetMethod::WindowTail => alpha,
            _ => (alpha + 0.25).min(1.0),
        }
    }

    /// Steps of history (Grünwald) or window (window_tail).
    pub fn length(&self) -> usize {
        self.weights.len()
    }

    /// Weight of the newest, still unknown slip increment: the integral holds
    /// `implicit_weight() * (w_{n+1} - w_n)` [s^-1/2].
    pub fn implicit_weight(&self) -> f64 {
        self.weights[0] / self.h.sqrt()
    }
}

/// One particle's slip history.
///
/// The initial slip `w(0)` is a jump at t = 0 (the `w(0)/sqrt(t)` term of eq. 17). It is carried
/// like any increment, with the kernel the increments of its age see: inside the window or history
/// exactly, then through the exponential tail (window_tail) or dropped with them (a truncated
/// Grünwald history). Only then do the jump and the slip changes that later undo it cancel as they
/// must once the grain has relaxed; an exact `w(0)/sqrt(t)` beside a fitted tail leaves the fit's
/// error times `w(0)` (a few per cent of `w(0)/sqrt(t)` after hundreds of windows), which
/// outgrows the true late force, decaying as `t^-3/2`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BassetHistory {
    /// Slip at the first record [m/s], for the initial-slip term.
    initial_slip: Option<Vec3>,
    /// Latest recorded slip [m/s].
    last: Vec3,
    /// Slip increments, newest first [m/s].
    increments: VecDeque<Vec3>,
    /// Tail sums of the window_tail method, one per exponential [m s^-1/2 per unit kernel scale].
    tail: [Vec3; 10],
    /// Records so far.
    records: u64,
}

impl BassetHistory {
    /// Records the slip `w_n = U_f - u_p` [m/s] at the start of a step; returns its increment
    /// over the previous record (`None` at the first record).
    pub fn record(&mut self, kernel: &BassetKernel, slip: Vec3) -> Option<Vec3> {
        self.records += 1;
        let Some(_) = self.initial_slip else {
            self.initial_slip = Some(slip);
            self.last = slip;
            return None;
        };
        let increment = slip - self.last;
        self.increments.push_front(increment);
        self.last = slip;
        // The jump sits one step beyond the oldest increment; it leaves the window first.
        if self.records == kernel.length() as u64 && kernel.method == BassetMethod::WindowTail {
            let w0 = self.initial_slip.unwrap_or_default();
            for (s, (_, _, _, jump)) in self.tail.iter_mut().zip(kernel.tail) {
                *s += w0 * jump;
            }
        }
        // Known increments occupy k = 1.. ; k = 0 is the step being taken.
        while self.increments.len() > kernel.length() - 1 {
            let leaving = self.increments.pop_back().expect("non-empty");
            if kernel.method == BassetMethod::WindowTail {
                for (s, (q, entry, _, _)) in self.tail.iter_mut().zip(kernel.tail) {
                    *s = *s * q + leaving * entry;
                    // A decayed sum would sink into subnormal numbers, whose arithmetic is slow.
                    if s.norm_squared() < 1e-280 {
                        *s = Vec3::zeros();
                    }
                }
            }
        }
        Some(increment)
    }

    /// Slip at the latest record [m/s].
    pub fn last_slip(&self) -> Vec3 {
        self.last
    }

    /// Slip at the first record [m/s].
    pub fn initial_slip(&self) -> Option<Vec3> {
        self.initial_slip
    }

    /// Time since the first record [s] at the end of the step being taken.
    pub fn elapsed_after_step(&self, kernel: &BassetKernel) -> f64 {
        self.records as f64 * kernel.h
    }

    /// Whether the initial jump is still inside the window (or the Grünwald history) at the end
    /// of the step being taken.
    fn jump_in_window(&self, kernel: &BassetKernel) -> bool {
        self.records > 0 && self.records < kernel.length() as u64
    }

    /// Correction that turns the blended point values of the initial-slip term into its exact
    /// mean over the step being taken [m s^-3/2]: `w(0)/sqrt(t)` is singular at t = 0 and steep
    /// after, so no time level of a point value is right for it. Its mean over `[t_n, t_n+1]` is
    /// `2 w(0) (sqrt(t_n+1) - sqrt(t_n)) / h`; the blend `(1 - beta) F(t_n) + beta F(t_n+1)`
    /// (with nothing at t = 0) gives the rest. Without it the first step's impulse is off by
    /// `O(sqrt(h))` and the whole response converges only like `h^1/2` (an impulsive start,
    /// every collision's jump in slip). Zero once the jump has left the window.
    pub fn jump_correction(&self, kernel: &BassetKernel, beta: f64) -> Vec3 {
        let Some(w0) = self.initial_slip.filter(|_| self.jump_in_window(kernel)) else {
            return Vec3::zeros();
        };
        let h = kernel.h;
        let (t0, t1) = ((self.records - 1) as f64 * h, self.records as f64 * h);
        let mean = 2.0 * (t1.sqrt() - t0.sqrt()) / h;
        let before = if t0 > 0.0 { 1.0 / t0.sqrt() } else { 0.0 };
        w0 * (mean - (1.0 - beta) * before - beta / t1.sqrt())
    }

    /// The history integral at the end of the step being taken, without its implicit `k = 0`
    /// term, including the initial-slip term `w(0)/sqrt(t)` while the jump is in the window
    /// (after, it is in the tail or dropped) [m s^-3/2].
    pub fn explicit_integral(&self, kernel: &BassetKernel) -> Vec3 {
        let mut sum = Vec3::zeros();
        for (dw, c) in self.increments.iter().zip(&kernel.weights[1..]) {
            sum += dw * *c;
        }
        let mut total = sum / kernel.h.sqrt();
        if kernel.method == BassetMethod::WindowTail {
            for (s, (_, _, scale, _)) in self.tail.iter().zip(kernel.tail) {
                total += s * scale;
            }
        }
        if let Some(w0) = self.initial_slip.filter(|_| self.jump_in_window(kernel)) {
            total += w0 / self.elapsed_after_step(kernel).sqrt();
        }
        total
    }

    /// Most bytes one history holds on the heap over a run with `kernel` [B]: the increments
    /// of its window or history, in a deque that grows by doubling.
    pub fn heap_bound(kernel: &BassetKernel) -> usize {
        kernel.length().next_power_of_two() * std::mem::size_of::<Vec3>()
    }

    /// Bytes this history holds (for the memory column of the benchmark).
    pub fn heap_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.increments.capacity() * std::mem::size_of::<Vec3>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records the slip history `w(t)` at steps of `h` for `n` steps and returns the full
    /// integral at t = n h, with the implicit term filled in from the exact last increment.
    fn integral(method: BassetMethod, length: usize, h: f64, n: usize, w: impl Fn(f64) -> f64) -> f64 {
        let k = BassetKernel::new(method, h, length);
        let mut hist = BassetHistory::default();
        for j in 0..n {
            hist.record(&k, Vec3::new(w(j as f64 * h), 0.0, 0.0));
        }
        let implicit = k.implicit_weight() * (w(n as f64 * h) - w((n - 1) as f64 * h));
        hist.explicit_integral(&k).x + implicit
    }

    /// Dawson's integral for large x: F(x) = 1/(2x) (1 + 1/(2x^2) + 3/(4x^4) + 15/(8x^6) + 105/(16 x^8)).
    fn dawson_large(x: f64) -> f64 {
        let y = 1.0 / (x * x);
        0.5 / x * (1.0 + y * (0.5 + y * (0.75 + y * (1.875 + y * 6.5625))))
    }

    #[test]
    fn methods_integrate_a_linear_slip_exactly_in_the_window_and_first_order_beyond() {
        // w = t: int_0^t 1/sqrt(t - tau) dtau = 2 sqrt(t). Piecewise-linear slip is exact for the
        // window weights; Grünwald exact weights converge at first order.
        let t = 1.0;
        let wt = integral(BassetMethod::WindowTail, 2000, t / 1000.0, 1000, |s| s);
        assert!((wt / 2.0 - 1.0).abs() < 1e-12, "{wt}");
        let e1 = integral(BassetMethod::GrunwaldExact, 100_000, t / 100.0, 100, |s| s) / 2.0 - 1.0;
        let e2 = integral(BassetMethod::GrunwaldExact, 100_000, t / 200.0, 200, |s| s) / 2.0 - 1.0;
        assert!(((e1 / e2).log2() - 1.0).abs() < 0.05, "{e1} {e2}");
    }

    #[test]
    fn window_tail_over_a_million_steps_keeps_accuracy_with_constant_memory() {
        // w = 1 - exp(-t): int_0^t exp(-s)/sqrt(t - s) ds = 2 F(sqrt t) (Dawson). At t = 1000 with
        // h = 1e-3: 1e6 steps. Window 1e4 steps, so t/t_win = 100 where the fit errs 0.6 %.
        let (h, n) = (1e-3, 1_000_000);
        let exact = 2.0 * dawson_large((n as f64 * h).sqrt());
        let k = BassetKernel::new(BassetMethod::WindowTail, h, 10_000);
        let mut hist = BassetHistory::default();
        let w = |t: f64| 1.0 - (-t).exp();
        for j in 0..n {
            hist.record(&k, Vec3::new(w(j as f64 * h), 0.0, 0.0));
        }
        let got = hist.explicit_integral(&k).x + k.implicit_weight() * (w(n as f64 * h) - w((n - 1) as f64 * h));
        println!("window_tail after 1e6 steps: {got:.6e} vs exact {exact:.6e}");
        assert!(got.is_finite() && (got / exact - 1.0).abs() < 6e-3, "{got} vs {exact}");
        assert!(hist.increments.len() < 10_000, "memory bounded by the window");
    }

    #[test]
    fn initial_slip_term_is_w0_over_sqrt_t() {
        let k = BassetKernel::new(BassetMethod::GrunwaldExact, 0.01, 100);
        let mut hist = BassetHistory::default();
        hist.record(&k, Vec3::new(0.3, 0.0, 0.0));
        // Constant slip afterwards: only the initial-slip term remains, at t = h.
        let i = hist.explicit_integral(&k);
        assert!((i.x - 0.3 / 0.1).abs() < 1e-12, "{i:?}");
    }

    #[test]
    fn jump_correction_makes_the_blended_initial_term_its_exact_step_mean() {
        let (h, w0) = (0.01, 0.3);
        let k = BassetKernel::new(BassetMethod::GrunwaldExact, h, 100);
        let mut hist = BassetHistory::default();
        let beta = k.blend(0.5);
        let mut before = 0.0; // the blended force's point value at t_n (none at t = 0)
        for n in 0..5 {
            hist.record(&k, Vec3::new(w0, 0.0, 0.0));
            let after = hist.explicit_integral(&k).x;
            let blended = (1.0 - beta) * before + beta * after + hist.jump_correction(&k, beta).x;
            let mean = 2.0 * w0 * (((n + 1) as f64 * h).sqrt() - (n as f64 * h).sqrt()) / h;
            assert!((blended / mean - 1.0).abs() < 1e-14, "step {n}: {blended} vs {mean}");
            before = after;
        }
    }

    #[test]
    fn window_tail_carries_a_held_initial_slip_across_the_window_edge_within_the_fit() {
        // Constant slip w0 from t = 0: the force is w0/sqrt(t) for all t. The jump leaves the
        // 16-step window into the tail; the fit holds 1/sqrt(t) to 0.28 % up to 30 windows (its
        // worst, at 8 windows).
        let (h, w0) = (1e-3, 1.0);
        let k = BassetKernel::new(BassetMethod::WindowTail, h, 16);
        let mut hist = BassetHistory::default();
        for n in 1..=16 * 30 {
            hist.record(&k, Vec3::new(w0, 0.0, 0.0));
            let got = hist.explicit_integral(&k).x;
            let want = w0 / (n as f64 * h).sqrt();
            assert!((got / want - 1.0).abs() < 3e-3, "step {n}: {got} vs {want}");
        }
    }
}

crate::persist_fields!(BassetHistory { initial_slip, last, increments, tail, records });
