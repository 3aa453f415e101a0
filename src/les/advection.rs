//! The advective term `div(u u)` on the staggered grid, in divergence form with velocities
//! averaged to the faces of each velocity's control volume (Harlow & Welch 1965; the second-order
//! scheme of CaNS, Costa 2018). On a uniform grid it conserves momentum and, for a solenoidal
//! field, kinetic energy, up to the time-stepping error.

use super::grid::{Grid, Neighbours};
use super::parallel::by_levels;
use super::projection::Velocity;
use super::walls::Walls;

/// Writes `div(u u)` [m/s^2] of `vel` into `out` (zero on the wall faces of w), on `threads`
/// threads.
pub fn advection(g: &Grid, nb: &Neighbours, walls: &Walls, vel: &Velocity, out: &mut Velocity, threads: usize) {
    let [nx, ny, nz] = g.n;
    let plane = g.plane();
    let (u, v, w) = (&vel.u[..], &vel.v[..], &vel.w[..]);
    let (idx_dx, idx_dy) = (1.0 / g.dx, 1.0 / g.dy);
    let Velocity { u: out_u, v: out_v, w: out_w } = out;
    by_levels(nz, plane, threads, [&mut out_u[..], &mut out_v[..], &mut out_w[..]], |k0, k1, [ou, ov, ow]| {
        let base = k0 * plane;
        for k in k0..k1 {
            let idz = 1.0 / g.dz(k);
            for j in 0..ny {
                let (jn, js) = (nb.yp[j], nb.ym[j]);
                for i in 0..nx {
                    let (ie, iw) = (nb.xp[i], nb.xm[i]);
                    let c = i + nx * (j + ny * k);
                    let at = |a: &[f64], i: usize, j: usize| a[i + nx * (j + ny * k)];
                    // Neighbours in z, with the wall ghosts where the column ends.
                    let (u_up, v_up) = if k + 1 < nz {
                        (u[c + plane], v[c + plane])
                    } else {
                        (walls.top.ghost(0, u[c]), walls.top.ghost(1, v[c]))
                    };
                    let (u_dn, v_dn) = if k > 0 {
                        (u[c - plane], v[c - plane])
                    } else {
                        (walls.bottom.ghost(0, u[c]), walls.bottom.ghost(1, v[c]))
                    };

                    // u at the low-x face of cell i.
                    let ue = 0.5 * (u[c] + at(u, ie, j));
                    let uw = 0.5 * (at(u, iw, j) + u[c]);
                    let vn = 0.5 * (at(v, i, jn) + at(v, iw, jn));
                    let vs = 0.5 * (v[c] + at(v, iw, j));
                    let wt = 0.5 * (w[c + plane] + w[iw + nx * (j + ny * (k + 1))]);
                    let wb = 0.5 * (w[c] + w[iw + nx * (j + ny * k)]);
                    ou[c - base] = (ue * ue - uw * uw) * idx_dx
                        + (vn * 0.5 * (u[c] + at(u, i, jn)) - vs * 0.5 * (u[c] + at(u, i, js))) * idx_dy
                        + (wt * 0.5 * (u[c] + u_up) - wb * 0.5 * (u[c] + u_dn)) * idz;

                    // v at the low-y face of cell j.
                    let vn2 = 0.5 * (v[c] + at(v, i, jn));
                    let vs2 = 0.5 * (at(v, i, js) + v[c]);
                    let ue2 = 0.5 * (at(u, ie, j) + at(u, ie, js));
                    let uw2 = 0.5 * (u[c] + at(u, i, js));
                    let wt2 = 0.5 * (w[c + plane] + w[i + nx * (js + ny * (k + 1))]);
                    let wb2 = 0.5 * (w[c] + w[i + nx * (js + ny * k)]);
                    ov[c - base] = (ue2 * 0.5 * (v[c] + at(v, ie, j)) - uw2 * 0.5 * (v[c] + at(v, iw, j))) * idx_dx
                        + (vn2 * vn2 - vs2 * vs2) * idx_dy
                        + (wt2 * 0.5 * (v[c] + v_up) - wb2 * 0.5 * (v[c] + v_dn)) * idz;

                    // w at the low-z face of cell k (interior faces only).
                    if k > 0 {
                        let f = c;
                        let idzc = 1.0 / g.dz_centres(k);
                        let ue3 = 0.5 * (at(u, ie, j) + u[ie + nx * (j + ny * (k - 1))]);
                        let uw3 = 0.5 * (u[c] + u[c - plane]);
                        let vn3 = 0.5 * (at(v, i, jn) + v[i + nx * (jn + ny * (k - 1))]);
                        let vs3 = 0.5 * (v[c] + v[c - plane]);
                        let we = 0.5 * (w[f] + w[ie + nx * (j + ny * k)]);
                        let ww = 0.5 * (w[f] + w[iw + nx * (j + ny * k)]);
                        let wn = 0.5 * (w[f] + w[i + nx * (jn + ny * k)]);
                        let ws = 0.5 * (w[f] + w[i + nx * (js + ny * k)]);
                        let wc_up = 0.5 * (w[f] + w[f + plane]);
                        let wc_dn = 0.5 * (w[f - plane] + w[f]);
                        ow[f - base] = (ue3 * we - uw3 * ww) * idx_dx
                            + (vn3 * wn - vs3 * ws) * idx_dy
                            + (wc_up * wc_up - wc_dn * wc_dn) * idzc;
                    } else {
                        ow[c - base] = 0.0;
                    }
                }
            }
        }
    });
    out_w[plane * nz..].iter_mut().for_each(|x| *x = 0.0);
}
