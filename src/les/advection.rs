//! The advective term `div(u u)` on the staggered grid, in divergence form with velocities
//! averaged to the faces of each velocity's control volume (Harlow & Welch 1965; the second-order
//! scheme of CaNS, Costa 2018). On a uniform grid it conserves momentum and, for a solenoidal
//! field, kinetic energy, up to the time-stepping error.

use super::grid::{Grid, Neighbours, along_x};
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
        // The wall ghosts of the first and last level's rows, where the column ends. Filled by
        // the loops below rather than `Wall::ghost_row`: with it the advection measured 10 to
        // 20 % slower (its main loop compiled differently), for the same values.
        let (mut top_u, mut top_v, mut bottom_u, mut bottom_v) =
            (vec![0.0; nx], vec![0.0; nx], vec![0.0; nx], vec![0.0; nx]);
        for k in k0..k1 {
            let idz = 1.0 / g.dz(k);
            // The wall level's w is zero (set below): its rows below stand in for the missing ones.
            let idzc = if k > 0 { 1.0 / g.dz_centres(k) } else { 0.0 };
            let below = k.saturating_sub(1);
            for j in 0..ny {
                let row = |j: usize, k: usize| nx * (j + ny * k)..nx * (j + ny * k) + nx;
                let (jn, js) = (nb.yp[j], nb.ym[j]);
                let (r, rn, rs) = (row(j, k), row(jn, k), row(js, k));
                let (u_c, u_n, u_s) = (&u[r.clone()], &u[rn.clone()], &u[rs.clone()]);
                let (v_c, v_n, v_s) = (&v[r.clone()], &v[rn], &v[rs.clone()]);
                let (w_c, w_n, w_s) = (&w[r.clone()], &w[row(jn, k)], &w[rs]);
                let (w_up, w_sup) = (&w[row(j, k + 1)], &w[row(js, k + 1)]);
                let (u_d, v_d, v_nd, w_dn) =
                    (&u[row(j, below)], &v[row(j, below)], &v[row(jn, below)], &w[row(j, below)]);
                let (u_up, v_up) = if k + 1 < nz {
                    (&u[row(j, k + 1)], &v[row(j, k + 1)])
                } else {
                    for i in 0..nx {
                        (top_u[i], top_v[i]) = (walls.top.ghost(0, u_c[i]), walls.top.ghost(1, v_c[i]));
                    }
                    (&top_u[..], &top_v[..])
                };
                let (u_dn, v_dn) = if k > 0 {
                    (u_d, v_d)
                } else {
                    for i in 0..nx {
                        (bottom_u[i], bottom_v[i]) = (walls.bottom.ghost(0, u_c[i]), walls.bottom.ghost(1, v_c[i]));
                    }
                    (&bottom_u[..], &bottom_v[..])
                };
                let o = r.start - base..r.end - base;
                let (ou, ov, ow) = (&mut ou[o.clone()], &mut ov[o.clone()], &mut ow[o]);
                along_x!(nx, |i, ie, iw| {
                    // u at the low-x face of cell i.
                    let ue = 0.5 * (u_c[i] + u_c[ie]);
                    let uw = 0.5 * (u_c[iw] + u_c[i]);
                    let vn = 0.5 * (v_n[i] + v_n[iw]);
                    let vs = 0.5 * (v_c[i] + v_c[iw]);
                    let wt = 0.5 * (w_up[i] + w_up[iw]);
                    let wb = 0.5 * (w_c[i] + w_c[iw]);
                    ou[i] = (ue * ue - uw * uw) * idx_dx
                        + (vn * 0.5 * (u_c[i] + u_n[i]) - vs * 0.5 * (u_c[i] + u_s[i])) * idx_dy
                        + (wt * 0.5 * (u_c[i] + u_up[i]) - wb * 0.5 * (u_c[i] + u_dn[i])) * idz;

                    // v at the low-y face of cell j.
                    let vn2 = 0.5 * (v_c[i] + v_n[i]);
                    let vs2 = 0.5 * (v_s[i] + v_c[i]);
                    let ue2 = 0.5 * (u_c[ie] + u_s[ie]);
                    let uw2 = 0.5 * (u_c[i] + u_s[i]);
                    let wt2 = 0.5 * (w_up[i] + w_sup[i]);
                    let wb2 = 0.5 * (w_c[i] + w_s[i]);
                    ov[i] = (ue2 * 0.5 * (v_c[i] + v_c[ie]) - uw2 * 0.5 * (v_c[i] + v_c[iw])) * idx_dx
                        + (vn2 * vn2 - vs2 * vs2) * idx_dy
                        + (wt2 * 0.5 * (v_c[i] + v_up[i]) - wb2 * 0.5 * (v_c[i] + v_dn[i])) * idz;

                    // w at the low-z face of cell k (interior faces only).
                    let ue3 = 0.5 * (u_c[ie] + u_d[ie]);
                    let uw3 = 0.5 * (u_c[i] + u_d[i]);
                    let vn3 = 0.5 * (v_n[i] + v_nd[i]);
                    let vs3 = 0.5 * (v_c[i] + v_d[i]);
                    let we = 0.5 * (w_c[i] + w_c[ie]);
                    let ww = 0.5 * (w_c[i] + w_c[iw]);
                    let wn = 0.5 * (w_c[i] + w_n[i]);
                    let ws = 0.5 * (w_c[i] + w_s[i]);
                    let wc_up = 0.5 * (w_c[i] + w_up[i]);
                    let wc_dn = 0.5 * (w_dn[i] + w_c[i]);
                    ow[i] = (ue3 * we - uw3 * ww) * idx_dx
                        + (vn3 * wn - vs3 * ws) * idx_dy
                        + (wc_up * wc_up - wc_dn * wc_dn) * idzc;
                });
                if k == 0 {
                    ow.iter_mut().for_each(|x| *x = 0.0);
                }
            }
        }
    });
    out_w[plane * nz..].iter_mut().for_each(|x| *x = 0.0);
}
