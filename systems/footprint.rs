//! What each class of grain carries: its components and their memory, for `saltus check` and
//! the tests that a scene holds only what it switched on.

use crate::components::{Basset, BedStencils, Fixed, ParticleId, Position};
use crate::les_flow::{LesFlow, bed_stencils};
use crate::resources::BassetQuadrature;
use bevy_ecs::prelude::*;
use saltus_kernels::forces::basset::BassetHistory;

/// One component of a grain and its memory.
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentFootprint {
    /// The component's type name, without its path.
    pub name: String,
    /// Bytes in the component store [B].
    pub inline_bytes: usize,
    /// Most bytes it holds on the heap over a run [B]: the Basset history's increments, a bed
    /// grain's LES stencils.
    pub heap_bytes: usize,
}

/// The grains of one kind (moving or fixed) with one set of components.
#[derive(Clone, Debug, PartialEq)]
pub struct GrainClassFootprint {
    pub fixed: bool,
    /// Grains in the class.
    pub count: usize,
    pub components: Vec<ComponentFootprint>,
}

impl GrainClassFootprint {
    /// Bytes per grain, inline and heap at most [B].
    pub fn bytes_per_grain(&self) -> usize {
        self.components.iter().map(|c| c.inline_bytes + c.heap_bytes).sum()
    }

    /// Whether the class carries the component named `name`.
    pub fn carries(&self, name: &str) -> bool {
        self.components.iter().any(|c| c.name == name)
    }
}

/// The grain classes of `world`, moving first, each with its components in storage order.
pub fn grain_footprints(world: &mut World) -> Vec<GrainClassFootprint> {
    let heap_history = world.get_resource::<BassetQuadrature>().map_or(0, |q| BassetHistory::heap_bound(&q.kernel));
    let mut grains: Vec<(Entity, bool)> =
        world.query_filtered::<(Entity, Has<Fixed>), With<ParticleId>>().iter(world).collect();
    grains.sort_by_key(|g| g.1);
    let mut classes: Vec<GrainClassFootprint> = Vec::new();
    for (e, fixed) in grains {
        // The stencils are built on the first fluid step; build a copy to weigh them.
        let stencil_heap =
            match (world.get_resource::<LesFlow>(), world.get::<BedStencils>(e), world.get::<Position>(e)) {
                (Some(les), Some(cache), Some(x)) => {
                    let mut copy = cache.clone();
                    bed_stencils(
                        les,
                        #[cfg(feature = "mpi")]
                        None,
                        *x,
                        &mut copy,
                    );
                    copy.heap_bytes()
                }
                _ => 0,
            };
        let Ok(infos) = world.inspect_entity(e) else { continue };
        let mut components: Vec<ComponentFootprint> = infos
            .map(|(_, info)| {
                let name = info.name().shortname().to_string();
                let heap_bytes = match info.type_id() {
                    Some(t) if t == std::any::TypeId::of::<Basset>() => heap_history,
                    Some(t) if t == std::any::TypeId::of::<BedStencils>() => stencil_heap,
                    _ => 0,
                };
                ComponentFootprint { name, inline_bytes: info.layout().size(), heap_bytes }
            })
            .collect();
        components.sort_by(|a, b| a.name.cmp(&b.name));
        // A class is a set of components; its heap figures are the largest of its grains'.
        let same = |c: &GrainClassFootprint| {
            c.fixed == fixed
                && c.components.len() == components.len()
                && c.components.iter().zip(&components).all(|(a, b)| a.name == b.name)
        };
        match classes.iter_mut().find(|c| same(c)) {
            Some(c) => {
                c.count += 1;
                for (a, b) in c.components.iter_mut().zip(&components) {
                    a.heap_bytes = a.heap_bytes.max(b.heap_bytes);
                }
            }
            None => classes.push(GrainClassFootprint { fixed, count: 1, components }),
        }
    }
    classes
}
