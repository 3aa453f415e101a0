//! Divergence of the deviatoric stress `div(nu_e (grad u + grad u^T))` on the staggered grid,
//! with the effective (molecular + eddy) kinematic viscosity `nu_e` given at cell centres. The
//! stresses live where their derivatives are centred: normal stresses at cell centres, shear
//! stresses on cell edges (viscosity averaged from the four neighbouring centres), so that with a
//! constant viscosity the operator is the standard seven-point Laplacian of each component plus
//! `grad(div u)`, which vanishes to round-off for a projected field.

use super::grid::{Grid, Neighbours};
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
                    let js = nb.ym[j];
                    for i in 0..nx {
                        let iw = nb.xm[i];
                        let c = i + nx * (j + ny * k);
                        let l = c - base;
                        let ie = nb.xp[i];
                        let jn = nb.yp[j];
                        txx[l] = 2.0 * nu_e[c] * (u[ie + nx * (j + ny * k)] - u[c]) * idx;
                        tyy[l] = 2.0 * nu_e[c] * (v[i + nx * (jn + ny * k)] - v[c]) * idy;
                        tzz[l] = 2.0 * nu_e[c] * (w[c + plane] - w[c]) * idz;
                        let nu_xy = 0.25
                            * (nu_e[c]
                                + nu_e[iw + nx * (j + ny * k)]
                                + nu_e[i + nx * (js + ny * k)]
                                + nu_e[iw + nx * (js + ny * k)]);
                        txy[l] = nu_xy
                            * ((u[c] - u[i + nx * (js + ny * k)]) * idy + (v[c] - v[iw + nx * (j + ny * k)]) * idx);
                    }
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
                for i in 0..nx {
                    let l = i + nx * (j + ny * (k - k0));
                    (txz[l], tyz[l]) = face(k, j, i);
                }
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
            for j in 0..ny {
                let jn = nb.yp[j];
                let js = nb.ym[j];
                for i in 0..nx {
                    let (ie, iw) = (nb.xp[i], nb.xm[i]);
                    let c = i + nx * (j + ny * k);
                    let r = |i: usize, j: usize| i + nx * (j + ny * k);
                    ou[c - base] =
                        (xx[c] - xx[r(iw, j)]) * idx + (xy[r(i, jn)] - xy[c]) * idy + (xz[c + plane] - xz[c]) * idz;
                    ov[c - base] =
                        (xy[r(ie, j)] - xy[c]) * idx + (yy[c] - yy[r(i, js)]) * idy + (yz[c + plane] - yz[c]) * idz;
                    ow[c - base] = if k > 0 {
                        (xz[r(ie, j)] - xz[c]) * idx
                            + (yz[r(i, jn)] - yz[c]) * idy
                            + (zz[c] - zz[c - plane]) / g.dz_centres(k)
                    } else {
                        0.0
                    };
                }
            }
        }
    });
    out_w[plane * nz..].iter_mut().for_each(|x| *x = 0.0);
}
