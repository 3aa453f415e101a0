//! Divergence of the deviatoric stress `div(nu_e (grad u + grad u^T))` on the staggered grid,
//! with the effective (molecular + eddy) kinematic viscosity `nu_e` given at cell centres. The
//! stresses live where their derivatives are centred: normal stresses at cell centres, shear
//! stresses on cell edges (viscosity averaged from the four neighbouring centres), so that with a
//! constant viscosity the operator is the standard seven-point Laplacian of each component plus
//! `grad(div u)`, which vanishes to round-off for a projected field.

use super::grid::{Grid, Neighbours, along_x};
use super::parallel::by_levels;
use super::projection::Velocity;
use super::walls::Walls;

/// Stress components of one evaluation [m^2/s^2], kept so that the allocation is reused.
#[derive(Clone, Debug, Default)]
pub struct StressWork {
    xx: Vec<f64>,
    yy: Vec<f64>,
    zz: Vec<f64>,
    xy: Vec<f64>,
    /// On the (x, z) edges at every z face, walls included (n_z + 1 levels).
    xz: Vec<f64>,
    yz: Vec<f64>,
}

/// Writes `div(nu_e (grad u + grad u^T))` [m/s^2] into `out` (zero on the wall faces of w).
pub fn stress_divergence(
    g: &Grid,
    nb: &Neighbours,
    walls: &Walls,
    vel: &Velocity,
    nu_e: &[f64],
    work: &mut StressWork,
    out: &mut Velocity,
    threads: usize,
) {
    let [nx, ny, nz] = g.n;
    let plane = g.plane();
    let (u, v, w) = (&vel.u[..], &vel.v[..], &vel.w[..]);
    for a in [&mut work.xx, &mut work.yy, &mut work.zz, &mut work.xy] {
        a.resize(g.cells(), 0.0);
    }
    work.xz.resize(plane * (nz + 1), 0.0);
    work.yz.resize(plane * (nz + 1), 0.0);
    let (idx, idy) = (1.0 / g.dx, 1.0 / g.dy);

    let StressWork { xx, yy, zz, xy, xz, yz } = work;
    by_levels(
        nz,
        plane,
        threads,
        [&mut xx[..], &mut yy[..], &mut zz[..], &mut xy[..]],
        |k0, k1, [txx, tyy, tzz, txy]| {
            let base = k0 * plane;
            for k in k0..k1 {
                let idz = 1.0 / g.dz(k);
                for j in 0..ny {
                    let row = |j: usize| nx * (j + ny * k)..nx * (j + ny * k) + nx;
                    let (r, rs) = (row(j), row(nb.ym[j]));
                    let (uc, vc, wc, nuc) = (&u[r.clone()], &v[r.clone()], &w[r.clone()], &nu_e[r.clone()]);
                    let (wu, vn) = (&w[r.start + plane..r.end + plane], &v[row(nb.yp[j])]);
                    let (us, nus) = (&u[rs.clone()], &nu_e[rs]);
                    let o = r.start - base..r.end - base;
                    let (txx, tyy, tzz, txy) =
                        (&mut txx[o.clone()], &mut tyy[o.clone()], &mut tzz[o.clone()], &mut txy[o]);
                    along_x!(nx, |i, ie, iw| {
                        txx[i] = 2.0 * nuc[i] * (uc[ie] - uc[i]) * idx;
                        tyy[i] = 2.0 * nuc[i] * (vn[i] - vc[i]) * idy;
                        tzz[i] = 2.0 * nuc[i] * (wu[i] - wc[i]) * idz;
                        let nu_xy = 0.25 * (nuc[i] + nuc[iw] + nus[i] + nus[iw]);
                        txy[i] = nu_xy * ((uc[i] - us[i]) * idy + (vc[i] - vc[iw]) * idx);
                    });
                }
            }
        },
    );
    // Shear stresses on the z faces: interior faces from the two layers, walls from the ghosts.
    let face = |k: usize, j: usize, i: usize| -> (f64, f64) {
        let js = nb.ym[j];
        let iw = nb.xm[i];
        let f = i + nx * (j + ny * k);
        if k == 0 || k == nz {
            let (wall, kc, sign) = if k == 0 { (&walls.bottom, 0, 1.0) } else { (&walls.top, nz - 1, -1.0) };
            let c = i + nx * (j + ny * kc);
            let cw = iw + nx * (j + ny * kc);
            let cs = i + nx * (js + ny * kc);
            let h = g.dz(kc);
            // (inner - ghost) / h, oriented upwards.
            let dudz = sign * (u[c] - wall.ghost(0, u[c])) / h;
            let dvdz = sign * (v[c] - wall.ghost(1, v[c])) / h;
            (0.5 * (nu_e[c] + nu_e[cw]) * dudz, 0.5 * (nu_e[c] + nu_e[cs]) * dvdz)
        } else {
            let c = f;
            let (cw, cs) = (iw + nx * (j + ny * k), i + nx * (js + ny * k));
            let idzc = 1.0 / g.dz_centres(k);
            let nu_xz = 0.25 * (nu_e[c] + nu_e[cw] + nu_e[c - plane] + nu_e[cw - plane]);
            let nu_yz = 0.25 * (nu_e[c] + nu_e[cs] + nu_e[c - plane] + nu_e[cs - plane]);
            (
                nu_xz * ((u[c] - u[c - plane]) * idzc + (w[f] - w[cw]) * idx),
                nu_yz * ((v[c] - v[c - plane]) * idzc + (w[f] - w[cs]) * idy),
            )
        }
    };
    by_levels(nz, plane, threads, [&mut xz[..], &mut yz[..]], |k0, k1, [txz, tyz]| {
        for k in k0..k1 {
            for j in 0..ny {
                let o = nx * (j + ny * (k - k0))..nx * (j + ny * (k - k0)) + nx;
                let (txz, tyz) = (&mut txz[o.clone()], &mut tyz[o]);
                if k == 0 {
                    for i in 0..nx {
                        (txz[i], tyz[i]) = face(k, j, i);
                    }
                    continue;
                }
                // The interior faces of `face`, row by row.
                let idzc = 1.0 / g.dz_centres(k);
                let row = |j: usize, k: usize| nx * (j + ny * k)..nx * (j + ny * k) + nx;
                let js = nb.ym[j];
                let (r, rd, rs, rsd) = (row(j, k), row(j, k - 1), row(js, k), row(js, k - 1));
                let (nu_c, nu_d, nu_s, nu_sd) = (&nu_e[r.clone()], &nu_e[rd.clone()], &nu_e[rs.clone()], &nu_e[rsd]);
                let (u_c, u_d, v_c, v_d) = (&u[r.clone()], &u[rd.clone()], &v[r.clone()], &v[rd]);
                let (w_c, w_s) = (&w[r], &w[rs]);
                along_x!(nx, |i, _ie, iw| {
                    let nu_xz = 0.25 * (nu_c[i] + nu_c[iw] + nu_d[i] + nu_d[iw]);
                    let nu_yz = 0.25 * (nu_c[i] + nu_s[i] + nu_d[i] + nu_sd[i]);
                    txz[i] = nu_xz * ((u_c[i] - u_d[i]) * idzc + (w_c[i] - w_c[iw]) * idx);
                    tyz[i] = nu_yz * ((v_c[i] - v_d[i]) * idzc + (w_c[i] - w_s[i]) * idy);
                });
            }
        }
    });
    for j in 0..ny {
        for i in 0..nx {
            let f = i + nx * (j + ny * nz);
            (xz[f], yz[f]) = face(nz, j, i);
        }
    }
    let (xx, yy, zz, xy, xz, yz) = (&xx[..], &yy[..], &zz[..], &xy[..], &xz[..], &yz[..]);
    let Velocity { u: out_u, v: out_v, w: out_w } = out;
    by_levels(nz, plane, threads, [&mut out_u[..], &mut out_v[..], &mut out_w[..]], |k0, k1, [ou, ov, ow]| {
        let base = k0 * plane;
        for k in k0..k1 {
            let idz = 1.0 / g.dz(k);
            // The wall level's w is zero (set below); its z-centre spacing is not defined.
            let dzc = if k > 0 { g.dz_centres(k) } else { 1.0 };
            for j in 0..ny {
                let row = |j: usize| nx * (j + ny * k)..nx * (j + ny * k) + nx;
                let (r, rn, rs) = (row(j), row(nb.yp[j]), row(nb.ym[j]));
                let up = r.start + plane..r.end + plane;
                let (xx_c, yy_c, zz_c, xy_c, xz_c, yz_c) =
                    (&xx[r.clone()], &yy[r.clone()], &zz[r.clone()], &xy[r.clone()], &xz[r.clone()], &yz[r.clone()]);
                let (xy_n, yz_n, yy_s) = (&xy[rn.clone()], &yz[rn], &yy[rs]);
                let (xz_u, yz_u) = (&xz[up.clone()], &yz[up]);
                let o = r.start - base..r.end - base;
                let (ou, ov, ow) = (&mut ou[o.clone()], &mut ov[o.clone()], &mut ow[o]);
                let zz_d = if k > 0 { &zz[r.start - plane..r.end - plane] } else { zz_c };
                along_x!(nx, |i, ie, iw| {
                    ou[i] = (xx_c[i] - xx_c[iw]) * idx + (xy_n[i] - xy_c[i]) * idy + (xz_u[i] - xz_c[i]) * idz;
                    ov[i] = (xy_c[ie] - xy_c[i]) * idx + (yy_c[i] - yy_s[i]) * idy + (yz_u[i] - yz_c[i]) * idz;
                    ow[i] = (xz_c[ie] - xz_c[i]) * idx + (yz_n[i] - yz_c[i]) * idy + (zz_c[i] - zz_d[i]) / dzc;
                });
                if k == 0 {
                    ow.iter_mut().for_each(|x| *x = 0.0);
                }
            }
        }
    });
    out_w[plane * nz..].iter_mut().for_each(|x| *x = 0.0);
}
