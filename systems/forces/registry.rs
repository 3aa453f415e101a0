//! The one description of each fluid force, from which the schedule, the grains' components,
//! the forces' resources, the case validator's fluid check and `saltus check` are all derived.
//! Each force's [`ForceModel`] lives in its system's file; this list orders them. Adding a
//! force: its kernel in `src/forces/`, its system and model in `systems/forces/`, its table in
//! `ForcesSpec` (its parameters, typed), and one line here (the README's key table is checked
//! against this list by a test).

use crate::case::{Case, ForcesSpec, GrainSpec};
use crate::fluid::FluidSample;
use crate::math::Vec3;
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::SystemSet;

/// Slot of a force in the fixed order of [`FORCES`]: forces are summed in that order on every
/// run, so the same case gives the same result to the bit.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ForceSlot(pub usize);

/// What `saltus check` knows of a grain at the start: the case, the grain, the fluid sampled at
/// its centre and its slip `U_f - u_p` [m/s].
pub struct Start<'a> {
    pub case: &'a Case,
    pub grain: &'a GrainSpec,
    pub sample: &'a FluidSample,
    pub slip: Vec3,
}

/// One fluid force.
pub struct ForceModel {
    /// Its table under `[forces]`, e.g. `drag` for `[forces.drag]`.
    pub key: &'static str,
    /// Whether it needs the fluid sampled at the grains (every force but buoyancy + gravity).
    pub samples_fluid: bool,
    /// Whether its force goes back to a two-way coupled flow (the forces of the disturbance the
    /// grain makes; the undisturbed flow's own pressure and stress forces do not).
    pub reactive: bool,
    /// Whether the case switches it on.
    pub on: fn(&ForcesSpec) -> bool,
    /// Adds its system to the step, in its slot.
    pub system: fn(&mut Schedule, ForceSlot),
    /// Inserts the resources it needs (once per world).
    pub resources: fn(&mut World, &Case),
    /// Inserts the components a moving grain needs for it.
    pub components: fn(&mut EntityWorldMut, &Case, &GrainSpec),
    /// Its magnitude at the start [N] (a torque is reported over the radius), for `saltus check`.
    pub initial: fn(&Start) -> f64,
}

/// Every fluid force, in the order their systems add into the accumulators.
pub const FORCES: [&ForceModel; 8] = [
    &super::drag::MODEL,
    &super::pressure_gradient::MODEL,
    &super::viscous_stress::MODEL,
    &super::buoyancy_gravity::MODEL,
    &super::lift::MODEL,
    &super::added_mass::MODEL,
    &super::basset::MODEL,
    &super::rotational_drag::MODEL,
];

/// The forces `forces` switches on, in schedule order.
pub fn enabled(forces: &ForcesSpec) -> impl Iterator<Item = &'static ForceModel> + '_ {
    FORCES.into_iter().filter(move |m| (m.on)(forces))
}

/// Whether any force that is on needs the fluid sampled at the grains.
pub fn needs_fluid_sample(forces: &ForcesSpec) -> bool {
    enabled(forces).any(|m| m.samples_fluid)
}

/// Whether any force that is on returns its reaction to a two-way coupled flow.
pub fn returns_reaction(forces: &ForcesSpec) -> bool {
    enabled(forces).any(|m| m.reactive)
}

/// Adds the systems of the forces that are on, each in its slot, the slots chained in order
/// inside `parent`.
pub fn add_force_systems(s: &mut Schedule, forces: &ForcesSpec, parent: impl SystemSet + Copy) {
    for k in 0..FORCES.len() {
        s.configure_sets(ForceSlot(k).in_set(parent));
        if k > 0 {
            s.configure_sets(ForceSlot(k).after(ForceSlot(k - 1)));
        }
    }
    for (k, m) in FORCES.iter().enumerate() {
        if (m.on)(forces) {
            (m.system)(s, ForceSlot(k));
        }
    }
}

/// No resources.
pub fn no_resources(_: &mut World, _: &Case) {}

/// No components.
pub fn no_components(_: &mut EntityWorldMut, _: &Case, _: &GrainSpec) {}

#[cfg(test)]
mod tests {
    use super::*;

    /// A case with `[forces.KEY]` alone (defaults, and the one required key of Basset's).
    fn forces_with(key: &str) -> ForcesSpec {
        let required = if key == "basset" { "method = \"window_tail\"\n" } else { "" };
        let text = format!(
            "name = \"one\"\n[fluid]\nkind = \"quiescent\"\ndensity = 1000.0\nkinematic_viscosity = 1e-6\n[forces.{key}]\n{required}[[particles.grains]]\ndiameter = 1e-3\ndensity = 2650.0\nposition = [0.0, 0.0, 0.0]\n[time]\nstep = 1e-4\nend = 1e-3\noutput_interval = 1e-3\n"
        );
        Case::from_toml_str(&text, "one").unwrap_or_else(|e| panic!("[forces.{key}]: {e}")).forces
    }

    #[test]
    fn each_force_key_is_a_forces_table_that_switches_on_that_force_alone() {
        for m in FORCES {
            let spec = forces_with(m.key);
            let on: Vec<_> = enabled(&spec).map(|m| m.key).collect();
            assert_eq!(on, vec![m.key], "[forces.{}] switches on {on:?}", m.key);
        }
    }

    #[test]
    fn keys_are_unique_and_only_buoyancy_gravity_needs_no_fluid_sample() {
        for (i, a) in FORCES.iter().enumerate() {
            assert!(FORCES[i + 1..].iter().all(|b| b.key != a.key), "{} twice", a.key);
            assert_eq!(a.samples_fluid, a.key != "buoyancy_gravity", "{}", a.key);
        }
    }

    #[test]
    fn the_readme_key_table_lists_every_force() {
        let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
        for m in FORCES {
            assert!(readme.contains(&format!("`[forces.{}]`", m.key)), "README lacks `[forces.{}]`", m.key);
        }
    }
}
