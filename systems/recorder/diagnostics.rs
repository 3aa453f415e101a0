//! `/diagnostics`: how the run is doing, one message per frame, for Foxglove's Plot panel (a
//! protobuf message whose descriptor the file holds; rerun reads its fields as scalars); and
//! `/diagnostics/wall_time`, the machine's speed, on a channel of its own so that every other
//! channel is the same from run to run. A quantity the scene does not have is NaN.

use saltus_kernels::les::ChannelFlow;
use saltus_kernels::math::Vec3;

/// The state of the run at one frame.
#[derive(foxglove::Encode, Clone, Debug, PartialEq)]
pub struct Diagnostics {
    /// Simulated time [s].
    pub time: f64,
    /// Translational plus rotational kinetic energy of the moving grains [J].
    pub kinetic_energy: f64,
    pub moving_grains: u32,
    /// Moving grains touching nothing this step (all of them without contacts).
    pub grains_airborne: u32,
    /// Volume transport rate per unit width, `sum V_p u_x / (L_x L_y)` over the moving grains
    /// [m^2/s] (NaN without a periodic box in x and y).
    pub transport_rate: f64,
    /// Touching contacts this step (NaN without contacts).
    pub contacts: f64,
    /// The deepest overlap over the smaller radius of its pair [-] (NaN without contacts).
    pub largest_overlap: f64,
    /// Bulk (volume-mean) streamwise velocity of the resolved flow [m/s].
    pub bulk_velocity: f64,
    /// Advective Courant number of the resolved flow's last step [-].
    pub courant_number: f64,
    /// Mean shear stress on the bed wall, `rho u_tau^2` [Pa].
    pub wall_shear_stress: f64,
    /// Streamwise fluid reaction (drag, lift, added mass, Basset) on the moving grains touching
    /// something, per unit bed area [Pa]: the flow's momentum the resting and rolling grains take
    /// (NaN without two-way coupling or a periodic box). With the wall's stress and the
    /// airborne and fixed grains' shares it closes the flow's momentum balance, `rho u*^2` once
    /// developed.
    pub grain_stress_touching: f64,
    /// The same for the moving grains touching nothing (in flight) [Pa].
    pub grain_stress_airborne: f64,
    /// The fixed bed grains' streamwise drag per unit bed area [Pa] (NaN as above; 0 where
    /// no fixed grain is in the flow).
    pub grain_stress_fixed: f64,
}

/// The machine's pace, beside the simulation's channels.
#[derive(foxglove::Encode, Clone, Debug, PartialEq)]
pub struct WallTime {
    /// Simulated time [s].
    pub time: f64,
    /// Wall time since the run (or its continuation) started [s].
    pub elapsed: f64,
    /// Wall seconds per simulated second over the last output interval [-].
    pub per_simulated_second: f64,
}

/// One grain as the diagnostics see it.
pub struct Grain {
    pub mass: f64,
    /// Moment of inertia [kg m^2].
    pub inertia: f64,
    /// Volume [m^3].
    pub volume: f64,
    pub velocity: Vec3,
    pub spin: Vec3,
    /// Whether it touched anything this step (None: no contacts in the scene).
    pub touching: Option<bool>,
    /// Streamwise fluid reaction on it, the force the flow feels back [N] (None: one-way).
    pub reaction: Option<f64>,
}

/// The diagnostics of the moving `grains` at time `t` [s]; `contacts` is (touching count,
/// deepest overlap ratio) with contacts on, `area` the periodic box's bed area [m^2], `flow`
/// the resolved flow (with the fluid density [kg/m^3] and its last step [s]), `fixed_drag`
/// the fixed grains' streamwise drag [N] in two-way coupling.
pub fn diagnostics(
    t: f64,
    grains: impl Iterator<Item = Grain>,
    contacts: Option<(u64, f64)>,
    area: Option<f64>,
    flow: Option<(&ChannelFlow, f64, f64)>,
    fixed_drag: Option<f64>,
) -> Diagnostics {
    let (mut energy, mut moving, mut airborne, mut flux) = (0.0, 0u32, 0u32, 0.0);
    let (mut on_touching, mut on_airborne) = (0.0, 0.0);
    for g in grains {
        energy += 0.5 * g.mass * g.velocity.norm_squared() + 0.5 * g.inertia * g.spin.norm_squared();
        moving += 1;
        let touching = g.touching.unwrap_or(false);
        airborne += u32::from(!touching);
        flux += g.volume * g.velocity.x;
        let r = g.reaction.unwrap_or(f64::NAN);
        if touching {
            on_touching += r;
        } else {
            on_airborne += r;
        }
    }
    // Per unit bed area, where the coupling is two-way and the box has one.
    let stress = |f: f64| match (area, fixed_drag) {
        (Some(a), Some(_)) => f / a,
        _ => f64::NAN,
    };
    let (bulk, courant, shear) = match flow {
        Some((f, density, dt)) => {
            let u_tau = f.friction_velocities()[0];
            (f.bulk_velocity(), f.courant_number(dt), density * u_tau * u_tau)
        }
        None => (f64::NAN, f64::NAN, f64::NAN),
    };
    Diagnostics {
        time: t,
        kinetic_energy: energy,
        moving_grains: moving,
        grains_airborne: airborne,
        transport_rate: area.map_or(f64::NAN, |a| flux / a),
        contacts: contacts.map_or(f64::NAN, |c| c.0 as f64),
        largest_overlap: contacts.map_or(f64::NAN, |c| c.1),
        bulk_velocity: bulk,
        courant_number: courant,
        wall_shear_stress: shear,
        grain_stress_touching: stress(on_touching),
        grain_stress_airborne: stress(on_airborne),
        grain_stress_fixed: stress(fixed_drag.unwrap_or(f64::NAN)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagnostics_of_two_grains_sum_their_energy_flux_and_count_the_airborne() {
        let g = |u: f64, w: f64, touching| Grain {
            mass: 2.0,
            inertia: 0.5,
            volume: 1e-3,
            velocity: Vec3::new(u, 0.0, 0.0),
            spin: Vec3::new(0.0, w, 0.0),
            touching,
            reaction: None,
        };
        let d = diagnostics(
            1.5,
            [g(3.0, 2.0, Some(true)), g(-1.0, 0.0, Some(false))].into_iter(),
            Some((4, 0.01)),
            Some(0.5),
            None,
            None,
        );
        // 1/2 2 9 + 1/2 0.5 4 + 1/2 2 1 = 11 J; flux (3 - 1) 1e-3 / 0.5 m^2.
        assert_eq!((d.kinetic_energy, d.moving_grains, d.grains_airborne), (11.0, 2, 1));
        assert!((d.transport_rate - 4e-3).abs() < 1e-15);
        assert_eq!((d.contacts, d.largest_overlap), (4.0, 0.01));
        assert!(d.bulk_velocity.is_nan() && d.courant_number.is_nan() && d.wall_shear_stress.is_nan());
        assert!(d.grain_stress_touching.is_nan() && d.grain_stress_fixed.is_nan(), "one-way: no reaction");
        let none = diagnostics(0.0, [g(1.0, 0.0, None)].into_iter(), None, None, None, None);
        assert_eq!(none.grains_airborne, 1, "without contacts every grain is airborne");
        assert!(none.transport_rate.is_nan() && none.contacts.is_nan());
    }

    #[test]
    fn grain_stresses_split_the_reaction_by_contact_and_divide_by_the_bed_area() {
        let g = |touching, fx| Grain {
            mass: 1.0,
            inertia: 0.1,
            volume: 1e-9,
            velocity: Vec3::zeros(),
            spin: Vec3::zeros(),
            touching: Some(touching),
            reaction: Some(fx),
        };
        let grains = [g(true, 2e-6), g(true, 1e-6), g(false, 5e-7)];
        let d = diagnostics(0.0, grains.into_iter(), Some((1, 0.0)), Some(1e-4), None, Some(4e-6));
        // (2 + 1) uN, 0.5 uN and 4 uN over 1 cm^2.
        assert!((d.grain_stress_touching - 3e-2).abs() < 1e-15);
        assert!((d.grain_stress_airborne - 5e-3).abs() < 1e-16);
        assert!((d.grain_stress_fixed - 4e-2).abs() < 1e-15);
    }
}
