//! What a step keeps of its contacts for tests, statistics and diagnostics.

use super::*;

/// One contact in one step, for tests and diagnostics (recorded only when the resource exists).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRecord {
    pub step: u64,
    pub i: u32,
    /// The partner grain, or `None` for a wall.
    pub j: Option<u32>,
    /// Overlap [m].
    pub overlap: f64,
    /// Normal force, positive repulsive [N].
    pub normal_force: f64,
    /// Force on i [N].
    pub force_on_i: Vec3,
}

#[derive(Resource, Default, Debug)]
pub struct ContactLog(pub Vec<ContactRecord>);

/// What each grain touched this step, kept only when a case takes saltation statistics or
/// records diagnostics: the centre height [m] of the lowest partner by grain id, minus infinity
/// for a wall or a fixed grain, plus infinity for none. Hop detection tells bed contacts from
/// mid-air collisions by it.
#[derive(Resource, Default, Debug, Clone, PartialEq)]
pub struct ContactTally {
    pub lowest_partner: Vec<f64>,
    /// Touching contacts this step.
    pub touching: u64,
    /// Touching contacts this step whose first grain (the lower id of two, a wall's grain) each
    /// grain is, by grain: over MPI ranks, the owners' counts add up to `touching` once each
    /// (a pair across a brick face is a contact on both ranks).
    pub firsts: Vec<u32>,
    /// The deepest overlap this step over the smaller radius of its pair [-].
    pub deepest: f64,
}

/// The fault of contact `c`, deeper than the model allows: the grain, the step and the likely
/// cause of the overlap (`saltus_kernels::contact::deep_overlap_cause`), with the grains' `bodies` and
/// `motion` by id.
pub(super) fn overlap_fault(
    c: &Contact,
    bodies: &[Body],
    motion: &[Motion],
    model: &ContactModel,
    clock: &Clock,
) -> FaultKind {
    let a = &bodies[c.i as usize];
    let b = c.j.map(|j| bodies[j as usize]);
    let moving = b.filter(|b| !b.fixed);
    // A fixed grain's motion is zero, as a wall's.
    let closing = (motion[c.i as usize].u - c.j.map_or(Vec3::zeros(), |j| motion[j as usize].u)).norm();
    let m_star = harmonic(a.m, moving.map(|b| b.m));
    let r_star = harmonic(a.r, b.map(|b| b.r));
    // A wall's contact does not say which wall: the first one's modulus stands for all.
    let e_star = if b.is_some() { model.moduli.0 } else { model.walls.first().map_or(model.moduli.0, |w| w.moduli.0) };
    let cause = deep_overlap_cause(clock.dt, m_star, r_star, e_star, closing, c.r_min, model.max_overlap_ratio);
    FaultKind::Unstable {
        particle: c.i,
        step: clock.step,
        time: clock.time,
        cause: format!(
            "contact overlap {:.3e} m is {:.0} % of the radius {:.3e} m (with {}), beyond the watchdog's {:.0} %; likely cause: {cause}",
            c.overlap,
            100.0 * c.overlap / c.r_min,
            c.r_min,
            c.j.map_or("a wall or surface".to_string(), |j| format!("particle {j}")),
            100.0 * model.max_overlap_ratio
        ),
    }
}
