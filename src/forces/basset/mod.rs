//! Basset history force, supplement eq. 17 (Basset 1888; Maxey & Riley 1983):
//!
//! `F_B = (3/2) D^2 sqrt(pi rho_f mu) [ int_0^t (dw/dtau) / sqrt(t - tau) dtau + w(0)/sqrt(t) ]`,
//!
//! with `w = U_f - u_p` the slip along the particle's path. The last term is the initial-slip
//! term of Maxey & Riley, absent from the supplement; it matters when a particle starts with slip.
//!
//! Every method here writes the integral as a weighted sum of the slip increments of the past
//! steps, `sum_k c_k (w_{n+1-k} - w_{n-k}) / sqrt(h)`. The `k = 0` term holds the unknown new
//! velocity; it acts as extra inertia `C_B c_0 sqrt(h)` (like added mass) and is treated
//! implicitly, the rest is an explicit force. Methods differ in the weights `c_k`:
//!
//! - [`BassetMethod::GrunwaldStirling`]: the supplement's Grünwald–Letnikov sum (eq. 19) with the
//!   Stirling ratio of eq. 21, `c_k = exp[1/2 + k ln(k + 1/2) - (k + 1/2) ln(k + 1)]`. Kept to
//!   reproduce the supplement's Figure 1; it converges only like `N^-1/2` (anchors section 3).
//! - [`BassetMethod::GrunwaldExact`]: the same sum with exact weights
//!   `c_k = Gamma(k + 1/2)/Gamma(k + 1)` by recurrence (never overflows); first order.
//! - [`BassetMethod::WindowTail`]: van Hinsberg, ten Thije Boonkkamp & Clercx (2011): the last
//!   `m` steps with the weights `c_k = 2 (sqrt(k+1) - sqrt(k))` (piecewise-linear slip integrated
//!   exactly against the kernel), older history by a ten-term sum of exponentials whose sums are
//!   updated recursively, so cost and memory per step are constant in time.

pub mod exact;
mod grunwald;
mod history;
mod window_tail;

pub use grunwald::{exact_weight_table, grunwald_semi_integral, stirling_ratio};
pub use history::{BassetHistory, BassetKernel};
pub use window_tail::{TAIL_COEFFICIENTS, TAIL_TIMES, tail_kernel};

use serde::Deserialize;

/// Quadrature of the history integral.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BassetMethod {
    GrunwaldStirling,
    GrunwaldExact,
    WindowTail,
}

/// Prefactor `C_B = (3/2) D^2 sqrt(pi rho mu)` [kg s^-1/2] of eq. 17, for `diameter` [m], fluid
/// density `rho` [kg/m^3] and kinematic viscosity `nu` [m^2/s] (`mu = rho nu`).
pub fn basset_prefactor(diameter: f64, rho: f64, nu: f64) -> f64 {
    1.5 * diameter * diameter * rho * (std::f64::consts::PI * nu).sqrt()
}
