//! Time- and plane-averaged profiles of the resolved flow, in physical and wall units, written
//! as CSV for comparison with reference data (anchors section 5).

use super::channel::ChannelFlow;
use super::exact_sum::ExactSum;
use super::projection::Velocity;
use std::fmt::Write as _;

/// One sample's plane sums at a level: u, v, w, u u, v v, w w, u w (u and w at the cell centre)
/// and the eddy viscosity `nu_e - nu`, each an order-free sum, so that bricks of the plane
/// summed apart and merged give the whole plane's bits.
pub type LevelSums = [ExactSum; 8];

/// The plane sums of every level `k < nz` of a field laid out with `plane` values a level
/// (`w` at level `k + 1` one plane on), over the cells `columns(k)` gives: each cell's index and
/// that of its neighbour in +x (for the u at the cell centre).
pub fn level_sums<I: Iterator<Item = (usize, usize)>>(
    vel: &Velocity,
    nu_e: &[f64],
    nu: f64,
    nz: usize,
    plane: usize,
    columns: impl Fn(usize) -> I,
) -> Vec<LevelSums> {
    (0..nz)
        .map(|k| {
            let mut s = LevelSums::default();
            for (c, east) in columns(k) {
                let (u, v) = (vel.u[c], vel.v[c]);
                let uc = 0.5 * (u + vel.u[east]);
                let wc = 0.5 * (vel.w[c] + vel.w[c + plane]);
                for (sum, x) in s.iter_mut().zip([u, v, wc, u * u, v * v, wc * wc, uc * wc, nu_e[c] - nu]) {
                    sum.add(x);
                }
            }
            s
        })
        .collect()
}

/// Running sums per z level (cell centres).
#[derive(Clone, Debug, Default)]
pub struct Profiles {
    pub samples: u64,
    /// Time of the first and last sample [s].
    pub span: (f64, f64),
    u: Vec<f64>,
    v: Vec<f64>,
    w: Vec<f64>,
    uu: Vec<f64>,
    vv: Vec<f64>,
    ww: Vec<f64>,
    uw: Vec<f64>,
    nu_t: Vec<f64>,
    u_tau: [f64; 2],
    bulk: f64,
    /// Per sample: the walls' shear u_tau^2 [m^2/s^2] and the bulk velocity [m/s], for batch
    /// means of the skin friction (24 bytes a sample).
    series: Vec<[f64; 3]>,
}

/// Mean and 95 % half width [same units] of one observable from batch means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub mean: f64,
    /// `1.96 s / sqrt(b)` over `b` batch means of standard deviation `s`; infinite with fewer
    /// than two batches.
    pub half_width: f64,
}

/// Mean and interval of `values` (batch means).
fn interval(values: &[f64]) -> Interval {
    let b = values.len() as f64;
    let mean = values.iter().sum::<f64>() / b;
    if values.len() < 2 {
        return Interval { mean, half_width: f64::INFINITY };
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (b - 1.0);
    Interval { mean, half_width: 1.96 * (var / b).sqrt() }
}

/// Friction velocity over the walls with shear (both for a closed channel, the bottom for an
/// open one) from their mean shears [m^2/s^2].
fn wall_friction_velocity(shear: [f64; 2]) -> f64 {
    let walls: Vec<f64> = shear.iter().copied().filter(|s| *s > 0.0).collect();
    if walls.is_empty() { 0.0 } else { (walls.iter().sum::<f64>() / walls.len() as f64).sqrt() }
}

/// Means over the samples, per level.
#[derive(Clone, Debug)]
pub struct MeanProfiles {
    pub z: Vec<f64>,
    /// Mean velocities [m/s].
    pub u: Vec<f64>,
    /// Reynolds stresses [m^2/s^2].
    pub uu: Vec<f64>,
    pub vv: Vec<f64>,
    pub ww: Vec<f64>,
    pub uw: Vec<f64>,
    /// Mean eddy viscosity [m^2/s].
    pub nu_t: Vec<f64>,
    /// Friction velocities of bottom and top walls [m/s] (time mean of the wall shear).
    pub u_tau: [f64; 2],
    /// Bulk velocity [m/s].
    pub bulk: f64,
}

impl Profiles {
    /// Adds the current field.
    pub fn accumulate(&mut self, flow: &ChannelFlow) {
        let [nx, ny, nz] = flow.grid.n;
        let plane = flow.grid.plane();
        let columns = |k: usize| {
            (0..ny).flat_map(move |j| (0..nx).map(move |i| (i + nx * (j + ny * k), (i + 1) % nx + nx * (j + ny * k))))
        };
        let sums = level_sums(&flow.vel, &flow.nu_e, flow.nu, nz, plane, columns);
        self.add_sample(&sums, plane, flow.friction_velocities(), flow.bulk_velocity(), flow.time);
    }

    /// Adds one sample from its plane sums at each level (over `plane` cells a level, as
    /// [`level_sums`] gives them, reduced over ranks where the field is shared), the walls'
    /// friction velocities `u_tau` [m/s] and the bulk velocity [m/s] at time `time` [s].
    pub fn add_sample(&mut self, sums: &[LevelSums], plane: usize, u_tau: [f64; 2], bulk: f64, time: f64) {
        let nz = sums.len();
        if self.u.is_empty() {
            for a in self.sums_mut() {
                *a = vec![0.0; nz];
            }
            self.span.0 = time;
        }
        let inv = 1.0 / plane as f64;
        for (k, s) in sums.iter().enumerate() {
            for (a, sum) in self.sums_mut().into_iter().zip(s) {
                a[k] += sum.value() * inv;
            }
        }
        let ut = u_tau;
        // Average the wall shear (u_tau^2), not u_tau.
        self.u_tau[0] += ut[0] * ut[0];
        self.u_tau[1] += ut[1] * ut[1];
        self.bulk += bulk;
        self.series.push([ut[0] * ut[0], ut[1] * ut[1], bulk]);
        self.samples += 1;
        self.span.1 = time;
    }

    /// The per-level running sums, in the order of [`LevelSums`].
    fn sums_mut(&mut self) -> [&mut Vec<f64>; 8] {
        [&mut self.u, &mut self.v, &mut self.w, &mut self.uu, &mut self.vv, &mut self.ww, &mut self.uw, &mut self.nu_t]
    }

    /// Skin friction `C_f` and bulk velocity in wall units `U_b+` with 95 % intervals from
    /// `batches` consecutive batches of the samples (each batch's C_f from its own mean shear
    /// and bulk velocity); `None` before the first sample. Batches of a few h/u* each are
    /// nearly independent in a channel (the wall shear decorrelates in about one h/u*).
    pub fn skin_friction_intervals(&self, batches: usize) -> Option<(Interval, Interval)> {
        if self.series.is_empty() || batches == 0 {
            return None;
        }
        let per = (self.series.len() / batches).max(1);
        let (mut cf, mut ub) = (vec![], vec![]);
        for chunk in self.series.chunks(per).filter(|c| c.len() == per) {
            let n = chunk.len() as f64;
            let shear = [chunk.iter().map(|s| s[0]).sum::<f64>() / n, chunk.iter().map(|s| s[1]).sum::<f64>() / n];
            let bulk = chunk.iter().map(|s| s[2]).sum::<f64>() / n;
            let ut = wall_friction_velocity(shear);
            cf.push(2.0 * (ut / bulk).powi(2));
            ub.push(bulk / ut);
        }
        Some((interval(&cf), interval(&ub)))
    }

    /// The means so far; `None` before the first sample.
    pub fn means(&self, flow: &ChannelFlow) -> Option<MeanProfiles> {
        if self.samples == 0 {
            return None;
        }
        let n = self.samples as f64;
        let m = |a: &Vec<f64>| a.iter().map(|x| x / n).collect::<Vec<_>>();
        let (u, v, w) = (m(&self.u), m(&self.v), m(&self.w));
        let sub = |a: &Vec<f64>, b: &[f64], c: &[f64]| {
            a.iter().zip(b.iter().zip(c)).map(|(x, (p, q))| x / n - p * q).collect()
        };
        Some(MeanProfiles {
            z: (0..flow.grid.n[2]).map(|k| flow.grid.z_centre(k)).collect(),
            uu: sub(&self.uu, &u, &u),
            vv: sub(&self.vv, &v, &v),
            ww: sub(&self.ww, &w, &w),
            // The mean w is zero to round-off in a channel; the covariance is the stress.
            uw: sub(&self.uw, &u, &w),
            nu_t: m(&self.nu_t),
            u_tau: [(self.u_tau[0] / n).sqrt(), (self.u_tau[1] / n).sqrt()],
            bulk: self.bulk / n,
            u,
        })
    }
}

impl MeanProfiles {
    /// Friction velocity used for wall units [m/s]: the mean over the no-slip walls.
    pub fn friction_velocity(&self) -> f64 {
        let walls: Vec<f64> = self.u_tau.iter().copied().filter(|u| *u > 0.0).collect();
        if walls.is_empty() { 0.0 } else { (walls.iter().map(|u| u * u).sum::<f64>() / walls.len() as f64).sqrt() }
    }

    /// Skin friction `C_f = 2 (u_tau / U_b)^2`.
    pub fn skin_friction(&self) -> f64 {
        2.0 * (self.friction_velocity() / self.bulk).powi(2)
    }

    /// Mean velocity in wall units against the distance from the bottom wall in wall units,
    /// folding the two halves of a closed channel together (`closed`).
    pub fn wall_units(&self, nu: f64, closed: bool) -> Vec<(f64, f64)> {
        let ut = self.friction_velocity();
        let nz = self.z.len();
        if closed {
            (0..nz / 2).map(|k| (self.z[k] * ut / nu, 0.5 * (self.u[k] + self.u[nz - 1 - k]) / ut)).collect()
        } else {
            (0..nz).map(|k| (self.z[k] * ut / nu, self.u[k] / ut)).collect()
        }
    }

    /// The CSV text: one row per level, with a commented header giving the global figures.
    pub fn csv(&self, nu: f64, span: (f64, f64), samples: u64) -> String {
        let ut = self.friction_velocity();
        let mut s = String::new();
        let _ = writeln!(s, "# saltus mean profiles: {samples} samples from t = {:.6e} s to {:.6e} s", span.0, span.1);
        let _ = writeln!(
            s,
            "# u_tau = {ut:.6e} m/s (bottom {:.6e}, top {:.6e}), U_b = {:.6e} m/s, C_f = {:.6e}, nu = {nu:.6e} m^2/s",
            self.u_tau[0],
            self.u_tau[1],
            self.bulk,
            self.skin_friction()
        );
        let _ = writeln!(s, "z_m,z_plus,U_m_per_s,U_plus,u_rms_plus,v_rms_plus,w_rms_plus,uw_plus,nu_t_over_nu");
        for k in 0..self.z.len() {
            let _ = writeln!(
                s,
                "{:.9e},{:.6e},{:.9e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                self.z[k],
                self.z[k] * ut / nu,
                self.u[k],
                self.u[k] / ut,
                self.uu[k].max(0.0).sqrt() / ut,
                self.vv[k].max(0.0).sqrt() / ut,
                self.ww[k].max(0.0).sqrt() / ut,
                self.uw[k] / (ut * ut),
                self.nu_t[k] / nu
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_intervals_vanish_for_a_steady_flow_and_follow_the_spread_of_batches() {
        // Shear 1e-4 on both walls, bulk 0.5: C_f = 2 (0.01 / 0.5)^2 = 8e-4 in every batch.
        let mut p = Profiles { series: vec![[1e-4, 1e-4, 0.5]; 100], samples: 100, ..Default::default() };
        let (cf, ub) = p.skin_friction_intervals(10).unwrap();
        assert!((cf.mean - 8e-4).abs() < 1e-15 && cf.half_width < 1e-15, "{cf:?}");
        assert!((ub.mean - 50.0).abs() < 1e-12, "{ub:?}");
        // Two alternating batch levels of the bulk velocity (bottom wall only: an open channel):
        // the interval is 1.96 s / sqrt(b).
        p.series = (0..100).map(|i| [1e-4, 0.0, if (i / 10) % 2 == 0 { 0.4 } else { 0.6 }]).collect();
        let (_, ub) = p.skin_friction_intervals(10).unwrap();
        let s = (10.0f64 / 9.0).sqrt() * 10.0; // batch values 40 and 60, five of each
        assert!((ub.mean - 50.0).abs() < 1e-12 && (ub.half_width - 1.96 * s / 10f64.sqrt()).abs() < 1e-9, "{ub:?}");
        assert!(p.skin_friction_intervals(1).unwrap().0.half_width.is_infinite());
    }
}

impl Profiles {
    /// Whether restored sums fit a grid of `nz` levels: empty before the first sample, else one
    /// per level (a snapshot may be altered).
    pub fn fits(&self, nz: usize) -> bool {
        [&self.u, &self.v, &self.w, &self.uu, &self.vv, &self.ww, &self.uw, &self.nu_t]
            .iter()
            .all(|a| a.len() == nz || (a.is_empty() && self.samples == 0))
    }
}

crate::persist_fields!(Profiles { samples, span, u, v, w, uu, vv, ww, uw, nu_t, u_tau, bulk, series });
