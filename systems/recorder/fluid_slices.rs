//! Slices of the resolved flow for the viewers: streamwise velocity on a wall-parallel plane
//! (`/fluid/u_wall_parallel`, at the cell level nearest the case's `slice_height`) and on the
//! cross-stream plane x = 0 (`/fluid/u_cross_section`, resampled onto uniform rows because a
//! `foxglove.Grid` has one cell size), both `foxglove.Grid` with one float32 field `u` [m/s].

use super::messages::{cross_stream_pose, pose_at_origin, scalar_grid};
use crate::les::ChannelFlow;
use crate::math::Vec3;

/// The level whose centre is nearest `height` [m].
pub fn slice_level(flow: &ChannelFlow, height: f64) -> usize {
    let g = &flow.grid;
    (0..g.n[2]).min_by(|&a, &b| (g.z_centre(a) - height).abs().total_cmp(&(g.z_centre(b) - height).abs())).unwrap_or(0)
}

/// Streamwise velocity averaged to the cell centres of level `k`.
fn centre_u(flow: &ChannelFlow, i: usize, j: usize, k: usize) -> f64 {
    let g = &flow.grid;
    0.5 * (flow.vel.u[g.idx(i, j, k)] + flow.vel.u[g.idx((i + 1) % g.n[0], j, k)])
}

pub fn wall_parallel(t: f64, flow: &ChannelFlow, k: usize) -> foxglove::messages::Grid {
    let g = &flow.grid;
    let [nx, ny, _] = g.n;
    let values: Vec<f32> =
        (0..ny).flat_map(|j| (0..nx).map(move |i| (j, i))).map(|(j, i)| centre_u(flow, i, j, k) as f32).collect();
    scalar_grid(t, pose_at_origin(Vec3::new(0.0, 0.0, g.z_centre(k))), "u", nx, [g.dx, g.dy], &values)
}

pub fn cross_section(t: f64, flow: &ChannelFlow) -> foxglove::messages::Grid {
    let g = &flow.grid;
    let [_, ny, nz] = g.n;
    let h = g.z_faces[nz];
    let dz = h / nz as f64;
    let mut values = Vec::with_capacity(ny * nz);
    for r in 0..nz {
        let z = (r as f64 + 0.5) * dz;
        // Linear between the stretched centres, clamped at the first and last.
        let k = (0..nz - 1).rev().find(|&k| g.z_centre(k) <= z).unwrap_or(0);
        let f = ((z - g.z_centre(k)) / (g.z_centre(k + 1) - g.z_centre(k))).clamp(0.0, 1.0);
        for j in 0..ny {
            let v = (1.0 - f) * centre_u(flow, 0, j, k) + f * centre_u(flow, 0, j, k + 1);
            values.push(v as f32);
        }
    }
    scalar_grid(t, cross_stream_pose(Vec3::zeros()), "u", ny, [g.dy, dz], &values)
}
