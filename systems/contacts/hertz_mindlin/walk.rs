//! The walk through the candidate list: which grain pairs touch, the touching ones to the law
//! four at a time, each contact's sums added in list order.

use super::*;

/// Force and torque sums of one walk through (part of) the candidate list.
#[derive(Default)]
pub(super) struct Sums {
    /// By grain.
    pub(super) acc: Vec<Accumulated>,
    /// A block's candidates the walk's second pass takes: slots, [`TOUCHES`] set for grain
    /// pairs that touch.
    pub(super) near: Vec<u32>,
    /// The walk's contacts, when a [`ContactLog`] is kept.
    pub(super) log: Vec<ContactRecord>,
    /// The first contact deeper than the model allows.
    pub(super) too_deep: Option<Contact>,
    /// Lowest partner by grain, when a [`ContactTally`] is kept.
    pub(super) lowest: Vec<f64>,
    /// Contacts of which each grain is the first, when a [`ContactTally`] is kept.
    pub(super) firsts: Vec<u32>,
    /// Touching contacts, and the deepest overlap over the smaller radius [-], when a
    /// [`ContactTally`] is kept.
    pub(super) touching: u64,
    pub(super) deepest: f64,
}

impl Sums {
    /// Walks the candidates of `blocks`, adding each contact's force and torques into the sums,
    /// which are zero: the last step's hand-off took them (see [`Accumulated::take_summed`]).
    pub(super) fn walk(&mut self, blocks: &mut [&mut [Candidate]], grains: Grains, set: &Setting, step: u64) {
        let n = grains.bodies.len() + 1;
        if self.acc.len() != n {
            self.acc.clear();
            self.acc.resize(n, Accumulated::default());
        }
        self.log.clear();
        self.too_deep = None;
        self.lowest.clear();
        self.firsts.clear();
        self.touching = 0;
        self.deepest = 0.0;
        if set.tally {
            self.lowest.resize(grains.bodies.len(), f64::INFINITY);
            self.firsts.resize(grains.bodies.len(), 0);
        }
        // First, with no branch on it (which way it goes is a coin toss in a bed), which grain
        // pairs touch, and which of the rest still hold a history to forget; then those go in
        // list order, the touching ones to the law four at a time (see
        // `saltus_kernels::contact::lanes`). A batch is flushed before a wall's contact, so every
        // contact's sums are added in list order.
        let mut batch = Batch::default();
        let mut near = std::mem::take(&mut self.near);
        for block in blocks.iter_mut() {
            let block: &mut [Candidate] = block;
            near.resize(block.len(), 0);
            let mut n = 0;
            for (k, pair) in block.iter().enumerate() {
                let (mark, keep) = match pair.key {
                    PairKey::Grains(i, j) => {
                        let touches = close(i, j, grains, set);
                        ((touches as u32) << 31, touches | pair.held)
                    }
                    PairKey::Wall { .. } => (0, true),
                };
                near[n] = k as u32 | mark;
                n += keep as usize;
            }
            for &entry in &near[..n] {
                let (k, touches) = (entry & !TOUCHES, entry & TOUCHES != 0);
                let pair = &mut block[k as usize];
                if let PairKey::Grains(i, j) = pair.key {
                    if !touches {
                        pair.part();
                        continue;
                    }
                    pair.held = true;
                    if let Some(p) = touching(pair, k, i, j, grains, set) {
                        batch.pending[batch.len] = p;
                        batch.len += 1;
                        if batch.len == LANES {
                            self.flush(&mut batch, block, grains, set, step);
                        }
                    }
                    continue;
                }
                self.flush(&mut batch, block, grains, set, step);
                let pair = &mut block[k as usize];
                let Some(r) = wall_ready(pair, grains, set) else { continue };
                let f = set.law.pair_force_damped(&r.props, &r.state, &mut pair.spring, set.dt, r.beta);
                self.take(&r.contact(f), grains, set, step);
            }
            self.flush(&mut batch, block, grains, set, step);
        }
        self.near = near;
    }

    /// The forces of the batch's grain pairs, four side by side (a short batch padded with
    /// copies of its first pair, whose results are dropped), added into the sums in order; the
    /// batch is left empty.
    // One copy of the batch's code, not one per place that flushes: the loop then fits the
    // processor's cache of decoded instructions.
    #[inline(never)]
    pub(super) fn flush(&mut self, batch: &mut Batch, block: &mut [Candidate], g: Grains, set: &Setting, step: u64) {
        let n = batch.len;
        if n == 0 {
            return;
        }
        for l in n..LANES {
            batch.pending[l] = batch.pending[0];
        }
        let p = &batch.pending;
        let (ci, cj) = (|p: &Pending| &g.centres[p.i as usize], |p: &Pending| &g.centres[p.j as usize]);
        let (ri, rj) = (lanes(p, |p| ci(p)[3]), lanes(p, |p| cj(p)[3]));
        let d = V3::new(
            lanes(p, |p| cj(p)[0] - ci(p)[0]),
            lanes(p, |p| cj(p)[1] - ci(p)[1]),
            lanes(p, |p| cj(p)[2] - ci(p)[2]),
        );
        let d = set.periodic.nearest_lanes(d);
        let (mi, mj) = (|p: &Pending| &g.motion[p.i as usize], |p: &Pending| &g.motion[p.j as usize]);
        let state = sphere_sphere_lanes(
            d,
            d.norm_squared().sqrt(),
            ri,
            vectors(p, |p| mi(p).u),
            vectors(p, |p| mi(p).w),
            rj,
            vectors(p, |p| mj(p).u),
            vectors(p, |p| mj(p).w),
        );
        let (youngs, shear) = set.model.moduli;
        let props = PairLanes {
            youngs: F64x4::splat(youngs),
            shear: F64x4::splat(shear),
            radius: lanes(p, |p| block[p.slot as usize].pair[0]),
            mass: lanes(p, |p| block[p.slot as usize].pair[1]),
        };
        let beta = match set.model.wet {
            None => F64x4::splat(set.law.beta()),
            Some(_) => lanes(p, |p| block[p.slot as usize].damping),
        };
        // Dashpots are linear in beta: scaling beta scales both (see `saltus_kernels::contact::stable_damping`).
        let scale = dashpot_scale_lanes(lanes(p, |p| mi(p).rate), lanes(p, |p| mj(p).rate));
        let mut springs = vectors(p, |p| block[p.slot as usize].spring);
        let f = set.law.hertz_mindlin(&props, &state, &mut springs, set.dt, beta * scale);
        for (l, p) in p.iter().enumerate().take(n) {
            block[p.slot as usize].spring = springs.lane(l);
            let force = PairForce {
                on_i: f.on_i.lane(l),
                torque_i: f.torque_i.lane(l),
                torque_j: f.torque_j.lane(l),
                normal: f.normal.0[l],
                dashpots: (f.dashpots.0.0[l], f.dashpots.1.0[l]),
            };
            let contact = Contact {
                i: p.i,
                j: Some(p.j),
                overlap: state.overlap.0[l],
                r_min: ri.0[l].min(rj.0[l]),
                force,
                dashpots: unscaled(force.dashpots, scale.0[l]),
            };
            self.take(&contact, g, set, step);
        }
        batch.len = 0;
    }

    /// Adds contact `c`'s force, torques and rates into the sums, and notes what the step keeps
    /// of it.
    #[inline(always)]
    pub(super) fn take(&mut self, c: &Contact, grains: Grains, set: &Setting, step: u64) {
        if self.too_deep.is_none() && c.overlap > set.model.max_overlap_ratio * c.r_min {
            self.too_deep = Some(*c);
        }
        let f = c.force;
        let a = &mut self.acc[grains.sink[c.i as usize] as usize];
        a.force += f.on_i;
        a.torque += f.torque_i;
        a.dashpots.0 += c.dashpots.0;
        a.dashpots.1 += c.dashpots.1;
        if let Some(j) = c.j {
            let b = &mut self.acc[grains.sink[j as usize] as usize];
            b.force -= f.on_i;
            b.torque += f.torque_j;
            b.dashpots.0 += c.dashpots.0;
            b.dashpots.1 += c.dashpots.1;
        }
        if set.tally {
            self.touching += 1;
            self.deepest = self.deepest.max(c.overlap / c.r_min);
            let low = |k: Option<u32>| match k {
                Some(k) if !grains.bodies[k as usize].fixed => grains.centres[k as usize][2],
                _ => f64::NEG_INFINITY,
            };
            let i = c.i as usize;
            self.firsts[i] += 1;
            self.lowest[i] = self.lowest[i].min(low(c.j));
            if let Some(j) = c.j {
                self.lowest[j as usize] = self.lowest[j as usize].min(low(Some(c.i)));
            }
        }
        if set.logging {
            self.log.push(ContactRecord {
                step,
                i: c.i,
                j: c.j,
                overlap: c.overlap,
                normal_force: f.normal,
                force_on_i: f.on_i,
            });
        }
    }
}

/// Whether grains `i` and `j` overlap (their nearest periodic images).
#[inline(always)]
pub(super) fn close(i: u32, j: u32, g: Grains, set: &Setting) -> bool {
    let (ci, cj) = (&g.centres[i as usize], &g.centres[j as usize]);
    let d = set.periodic.nearest(Vec3::new(cj[0] - ci[0], cj[1] - ci[1], cj[2] - ci[2]));
    let reach = ci[3] + cj[3];
    d.norm_squared() < reach * reach
}

/// The bit of a [`Sums::near`] entry that says its grain pair touches (blocks are far shorter
/// than 2^31 candidates).
pub(super) const TOUCHES: u32 = 1 << 31;

/// Contacts the law computes side by side.
pub(super) const LANES: usize = 4;

/// A touching grain pair waiting for the law: its slot in its block and its grains.
#[derive(Clone, Copy, Default)]
pub(super) struct Pending {
    pub(super) slot: u32,
    pub(super) i: u32,
    pub(super) j: u32,
}

/// Grain pairs waiting for the law, at most [`LANES`].
#[derive(Default)]
pub(super) struct Batch {
    pub(super) pending: [Pending; LANES],
    pub(super) len: usize,
}

/// One quantity of each pending pair, side by side.
#[inline(always)]
pub(super) fn lanes(p: &[Pending; LANES], f: impl Fn(&Pending) -> f64) -> F64x4 {
    F64x4(std::array::from_fn(|l| f(&p[l])))
}

/// One vector of each pending pair, side by side.
#[inline(always)]
pub(super) fn vectors(p: &[Pending; LANES], f: impl Fn(&Pending) -> Vec3) -> V3<F64x4> {
    V3::gather(std::array::from_fn(|l| f(&p[l])))
}

/// Touching grain pair `pair` (grains `i < j`, at `slot` of its block) as the law will take it,
/// or `None` when both are fixed.
#[inline(always)]
pub(super) fn touching(pair: &mut Candidate, slot: u32, i: u32, j: u32, g: Grains, set: &Setting) -> Option<Pending> {
    if pair.pair[0].is_nan() {
        pair.pair = pair_constants(&g.bodies[i as usize], &g.bodies[j as usize]);
    }
    // Two fixed grains: neither moves, nothing to compute.
    if pair.pair[1] == 0.0 {
        return None;
    }
    if let Some(wet) = &set.model.wet
        && pair.damping.is_nan()
    {
        // Once per contact: the approach speed the wet restitution is set by.
        let (ci, cj) = (&g.centres[i as usize], &g.centres[j as usize]);
        let d = set.periodic.nearest(Vec3::new(cj[0] - ci[0], cj[1] - ci[1], cj[2] - ci[2]));
        let dist2 = d.norm_squared();
        let (mi, mj) = (&g.motion[i as usize], &g.motion[j as usize]);
        let state = geometry::sphere_sphere(d, dist2.sqrt(), ci[3], mi.u, mi.w, cj[3], mj.u, mj.w);
        wet.first_touch(&mut pair.damping, wet_pair_mass(g.bodies, i, Some(j)), &state, pair.pair[0]);
    }
    Some(Pending { slot, i, j })
}
