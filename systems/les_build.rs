//! The channel flow a case's `[fluid.les]` table describes, built here in the ECS layer so
//! that the LES kernels know nothing of the case schema: grid, walls, closure, driving and
//! the start field (at rest, laminar, perturbed, or loaded from a saved run).

use saltus_kernels::les::closures::{SMAGORINSKY_CONSTANT, VAN_DRIEST_A_PLUS, WALE_CONSTANT, WallDamping};
use saltus_kernels::les::initial::{laminar_profile, perturbed, reichardt_u_plus};
use saltus_kernels::les::{ChannelFlow, Closure, Driving, Grid, Wall, Walls};
use saltus_scene::case::{ClosureKind, DampingKind, InitialKind, LesSpec, TopKind};

/// Spanwise spacing of the perturbation's streaks in wall units, `100 nu / u*`: the spacing of
/// the near-wall streaks of wall turbulence (Kline, Reynolds, Schraub & Runstadler 1967), so
/// the transition starts from the structures it would grow.
pub const STREAK_SPACING_WALL_UNITS: f64 = 100.0;

/// Streak spacing as a fraction of the span when the flow is driven by a bulk velocity (no
/// friction velocity to scale by): four streaks across.
pub const LAMINAR_SPACING_OF_SPAN: f64 = 0.25;

/// The level (from the floor) whose centre lies nearest to `height` [m] above the floor; the
/// first without one.
pub fn wall_model_level(grid: &Grid, height: Option<f64>) -> usize {
    let Some(h) = height else { return 0 };
    let floor = grid.floor();
    (0..grid.n[2])
        .min_by(|&a, &b| {
            let d = |k: usize| (grid.z_centre(k) - floor - h).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap_or(0)
}

/// The flow of `spec` in a fluid of kinematic viscosity `nu` [m^2/s]; an error names
/// `fluid.les.load` when the saved field cannot be read or does not fit the grid.
pub fn channel_flow(spec: &LesSpec, nu: f64) -> Result<ChannelFlow, String> {
    let grid = spec.grid();
    let floor = grid.floor();
    let walls = Walls {
        bottom: if spec.bed_is_wall() {
            Wall::Rough {
                roughness: spec.roughness.unwrap_or(0.0),
                nu,
                sample: wall_model_level(&grid, spec.wall_model_height),
            }
        } else {
            Wall::RESTING
        },
        top: match spec.top {
            TopKind::FreeSlip => Wall::FreeSlip,
            TopKind::NoSlip => Wall::RESTING,
        },
    };
    let closure = match spec.closure {
        ClosureKind::None => Closure::None,
        ClosureKind::Smagorinsky => Closure::Smagorinsky {
            constant: spec.closure_constant.unwrap_or(SMAGORINSKY_CONSTANT),
            a_plus: VAN_DRIEST_A_PLUS,
        },
        ClosureKind::Wale => Closure::Wale { constant: spec.closure_constant.unwrap_or(WALE_CONSTANT) },
        ClosureKind::MixingLength => Closure::MixingLength {
            packing: spec.packing.unwrap_or(f64::NAN),
            damping: match (spec.damping, spec.friction_velocity, spec.roughness) {
                (DampingKind::VanDriest, Some(u), _) => Some(WallDamping::smooth(nu / u)),
                (DampingKind::CebeciChang, Some(u), Some(ks)) => Some(WallDamping::sand(nu / u, ks)),
                _ => None,
            },
        },
    };
    let h_shear = spec.shear_height();
    let driving = match (spec.friction_velocity, spec.bulk_velocity) {
        (Some(u), _) => Driving::PressureGradient(u * u / h_shear),
        (None, Some(ub)) => Driving::BulkVelocity(ub),
        _ => Driving::None,
    };
    let mut flow = ChannelFlow::new(grid.clone(), walls, closure, driving, nu);
    flow.threads = saltus_scene::case::Case::thread_count(spec.threads);
    flow.wake_length = spec.wake_length;
    let h = grid.height();
    if let Some(path) = &spec.load {
        let snap = saltus_kernels::les::restart::load(std::path::Path::new(path))
            .map_err(|e| format!("`fluid.les.load` = {path}: {e}"))?;
        if snap.grid.n != grid.n {
            return Err(format!(
                "`fluid.les.load` = {path}: its grid {:?} is not the case's {:?}",
                snap.grid.n, grid.n
            ));
        }
        flow.vel = snap.vel;
        flow.pressure = snap.pressure;
        flow.time = 0.0;
    } else {
        // Mean profile: the turbulent one for a friction velocity, the laminar one for a bulk.
        let mean: Box<dyn Fn(f64) -> f64> = match (spec.friction_velocity, spec.bulk_velocity) {
            (Some(ut), _) if spec.initial == InitialKind::RoughWall => {
                let law = saltus_kernels::fluid::LogLaw::rough_wall(
                    ut,
                    spec.roughness.unwrap_or(0.0),
                    spec.zero_plane.unwrap_or(0.0),
                    nu,
                );
                Box::new(move |z: f64| law.profile(z - law.bed_level).0)
            }
            (Some(ut), _) => Box::new(move |z: f64| ut * reichardt_u_plus(walls.wall_distance(z - floor, h) * ut / nu)),
            (None, Some(ub)) => Box::new(move |z: f64| laminar_profile(&walls, z, h, ub)),
            _ => Box::new(|_| 0.0),
        };
        match spec.initial {
            InitialKind::Rest => {}
            InitialKind::Laminar => {
                let bulk = spec.bulk_velocity.unwrap_or_else(|| {
                    // The laminar flow under this pressure gradient.
                    let g = spec.friction_velocity.unwrap_or(0.0).powi(2) / h_shear;
                    g * h_shear * h_shear / (3.0 * nu)
                });
                for c in 0..grid.cells() {
                    flow.vel.u[c] = laminar_profile(&walls, grid.z_centre(c / grid.plane()) - floor, h, bulk);
                }
            }
            InitialKind::Perturbed | InitialKind::RoughWall => {
                let bulk = (0..grid.n[2]).map(|k| mean(grid.z_centre(k)) * grid.dz(k)).sum::<f64>() / h;
                let spacing = spec
                    .friction_velocity
                    .map_or(LAMINAR_SPACING_OF_SPAN * spec.size[1], |ut| STREAK_SPACING_WALL_UNITS * nu / ut);
                flow.vel = perturbed(&grid, &walls, &*mean, bulk, spec.perturbation, spacing, spec.seed);
                flow.make_solenoidal();
            }
        }
    }
    Ok(flow)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An open channel of 8 mm over a bed whose zero plane is at 2 mm, ks 1.25 mm, u* 0.03 m/s.
    fn bed_channel(extra: &str) -> LesSpec {
        let text = format!(
            "cells = [8, 4, 16]\nsize = [4.0e-3, 2.0e-3, 8.0e-3]\nfriction_velocity = 0.03\n\
             zero_plane = 2.0e-3\nroughness = 1.25e-3\n{extra}"
        );
        toml::from_str(&text).expect("a valid [fluid.les] table")
    }

    #[test]
    fn rough_wall_start_is_the_log_law_over_the_zero_plane() {
        let nu = 1.0e-6;
        let spec = bed_channel("initial = \"rough_wall\"\nperturbation = 0.0");
        let flow = channel_flow(&spec, nu).unwrap();
        let law = saltus_kernels::fluid::LogLaw::rough_wall(0.03, 1.25e-3, 2.0e-3, nu);
        let g = &flow.grid;
        for k in 0..g.n[2] {
            let z = g.z_centre(k);
            let expected = law.profile(z - 2.0e-3).0;
            let u = flow.vel.u[g.idx(3, 1, k)];
            assert!((u - expected).abs() <= 1e-12 * expected.max(1e-3), "z {z}: {u} vs {expected}");
            if z < 2.0e-3 {
                assert_eq!(u, 0.0, "no flow below the zero plane");
            }
        }
    }

    #[test]
    fn the_wall_model_reads_the_level_whose_centre_lies_nearest_its_height() {
        // 16 uniform levels over the 6 mm above the floor: centres at (k + 1/2) 0.375 mm.
        let spec = bed_channel("bottom = \"rough_wall\"");
        let grid = channel_flow(&spec, 1.0e-6).unwrap().grid;
        assert_eq!(wall_model_level(&grid, None), 0);
        assert_eq!(wall_model_level(&grid, Some(0.6e-3)), 1, "centres 0.5625 and 0.9375 mm");
        assert_eq!(wall_model_level(&grid, Some(1.3e-3)), 3);
        let flow = channel_flow(&bed_channel("bottom = \"rough_wall\"\nwall_model_height = 1.3e-3"), 1.0e-6).unwrap();
        assert!(matches!(flow.walls.bottom, Wall::Rough { sample: 3, .. }));
    }

    #[test]
    fn a_zero_plane_drives_the_fluid_above_it_with_the_bed_stress() {
        // The gradient over the depth above the zero plane, h - zp = 6 mm, gives the bed rho u*^2.
        let flow = channel_flow(&bed_channel(""), 1.0e-6).unwrap();
        assert_eq!(flow.driving, Driving::PressureGradient(0.03 * 0.03 / 6.0e-3));
        let wall: LesSpec =
            toml::from_str("cells = [8, 4, 16]\nsize = [4.0e-3, 2.0e-3, 8.0e-3]\nfriction_velocity = 0.03").unwrap();
        assert_eq!(channel_flow(&wall, 1.0e-6).unwrap().driving, Driving::PressureGradient(0.03 * 0.03 / 8.0e-3));
    }
}
