//! The channel flow over MPI ranks: each rank advances its brick of columns (the planner's
//! bricks in x and y, every level) with one layer of its neighbours' cells around it, by the
//! same step as [`ChannelFlow`](super::ChannelFlow) (Wray's RK3, a projection per substep).
//!
//! The operators are the one-process ones, run on the brick and its halo as a grid of their own:
//! their stencils reach one cell in x and y (diagonals included), so every cell of the brick
//! reads only itself, its halo and its brick, and the halo's own results (computed with the
//! small grid's wrap-around) are never used. The halos are refreshed ([`HaloBrick::exchange`])
//! before each stencil reads them: the velocity before the closure, each substep's right-hand
//! side and its divergence, the eddy viscosity before the stress, the pressure before its
//! gradient. The pressure is solved by [`DistributedPoisson`] through global transposes. Each
//! cell's arithmetic is the one-process flow's, so the field is the same to the bit on any
//! process grid.
//!
//! The bulk velocity and the walls' shear (the Smagorinsky closure's wall units) are reduced
//! over the ranks in order-free sums ([`super::exact_sum::ExactSum`]), as the one-process flow
//! sums them. Not yet: the fluid fraction. A momentum source (the grains'
//! reaction) is each brick's own, set by whoever spreads it.

use super::advection::advection;
use super::closures::{Closure, effective_viscosity};
use super::distributed_halo::HaloBrick;
use super::distributed_poisson::DistributedPoisson;
use super::exact_sum::ExactSum;
use super::gradient::Centred;
use super::grid::{Grid, Neighbours};
use super::pencils::FLOW_HALO;
use super::projection::{Velocity, divergence_into, subtract_gradient};
use super::stress::{StressWork, stress_divergence};
use super::walls::Walls;
use super::{Driving, channel};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;

/// One rank's part of a channel flow.
pub struct DistributedChannel {
    /// The whole channel's grid.
    pub grid: Grid,
    /// The brick with its halo, as a grid of its own (x and y wrap within it).
    local: Grid,
    nb: Neighbours,
    /// The brick's cells (n_z levels) and w faces (n_z + 1).
    cells: HaloBrick,
    faces: HaloBrick,
    pub walls: Walls,
    pub closure: Closure,
    pub driving: Driving,
    /// Kinematic viscosity [m^2/s].
    pub nu: f64,
    /// The brick's velocity with its halo [m/s], laid out as on [`Self::local_grid`].
    pub vel: Velocity,
    /// Kinematic pressure [m^2/s^2] of the last projection, the brick with its halo.
    pub pressure: Vec<f64>,
    /// Momentum source per unit mass on the brick's velocity faces [m/s^2], laid out as
    /// [`Self::vel`]; empty: none (as [`ChannelFlow::source`](super::ChannelFlow)).
    pub source: Velocity,
    nu_e: Vec<f64>,
    rhs: Velocity,
    rhs_prev: Velocity,
    adv: Velocity,
    work: StressWork,
    centred: Centred,
    divergence: Vec<f64>,
    columns: Vec<f64>,
    solver: DistributedPoisson,
    /// Simulated time [s].
    pub time: f64,
    pub steps: u64,
    /// Halo exchanges of cell-level and face fields so far (each one field's whole halo).
    pub exchanges: [u64; 2],
}

impl DistributedChannel {
    /// The flow at rest on `grid` over `px x py` ranks, this process `rank`. An error names what
    /// the decomposition or this path cannot take.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        grid: &Grid,
        walls: Walls,
        closure: Closure,
        driving: Driving,
        nu: f64,
        px: usize,
        py: usize,
        rank: usize,
    ) -> Result<Self, String> {
        let [nx, ny, nz] = grid.n;
        let solver = DistributedPoisson::new(grid, px, py, rank)?;
        let cells = HaloBrick::new([nx, ny], px, py, rank, FLOW_HALO, nz)?;
        let faces = HaloBrick::new([nx, ny], px, py, rank, FLOW_HALO, nz + 1)?;
        debug_assert_eq!([cells.x.clone(), cells.y.clone()], solver.brick(), "the halo's brick is the solver's");
        let [sx, sy, _] = cells.dims();
        let local = Grid { n: [sx, sy, nz], dx: grid.dx, dy: grid.dy, z_faces: grid.z_faces.clone() };
        let zeros = Velocity::zeros(&local);
        Ok(DistributedChannel {
            nb: local.neighbours(),
            pressure: vec![0.0; local.cells()],
            source: Velocity { u: Vec::new(), v: Vec::new(), w: Vec::new() },
            nu_e: vec![nu; local.cells()],
            rhs: zeros.clone(),
            rhs_prev: zeros.clone(),
            adv: zeros.clone(),
            vel: zeros,
            work: StressWork::default(),
            centred: Centred::default(),
            divergence: vec![0.0; local.cells()],
            columns: Vec::new(),
            solver,
            time: 0.0,
            steps: 0,
            exchanges: [0; 2],
            grid: grid.clone(),
            local,
            cells,
            faces,
            walls,
            closure,
            driving,
            nu,
        })
    }

    /// The brick with its halo as a grid (the layout of [`Self::vel`] and [`Self::pressure`]).
    pub fn local_grid(&self) -> &Grid {
        &self.local
    }

    /// The brick's global x and y cell ranges.
    pub fn brick(&self) -> [std::ops::Range<usize>; 2] {
        [self.cells.x.clone(), self.cells.y.clone()]
    }

    /// Storage place in the brick's arrays of the brick's column `(i, j)` at level `k`, `i` and
    /// `j` counted from its first cell (-1 and the brick's length: the halo).
    pub fn at(&self, i: isize, j: isize, k: usize) -> usize {
        self.cells.at(i, j, k)
    }

    /// Sets the brick and its halo from a whole field known on every rank (a start field).
    pub fn set_velocity(&mut self, global: &Velocity) {
        let [nx, ny, nz] = self.grid.n;
        let (h, bx, by) = (1isize, self.cells.x.len() as isize, self.cells.y.len() as isize);
        for k in 0..=nz {
            for j in -h..by + h {
                for i in -h..bx + h {
                    let gi = (self.cells.x.start as isize + i).rem_euclid(nx as isize) as usize;
                    let gj = (self.cells.y.start as isize + j).rem_euclid(ny as isize) as usize;
                    let (l, g) = (self.cells.at(i, j, k), gi + nx * (gj + ny * k));
                    if k < nz {
                        self.vel.u[l] = global.u[g];
                        self.vel.v[l] = global.v[g];
                    }
                    self.vel.w[l] = global.w[g];
                }
            }
        }
    }

    fn exchange_velocity(&mut self, world: &SimpleCommunicator) {
        self.cells.exchange(world, &mut self.vel.u);
        self.cells.exchange(world, &mut self.vel.v);
        self.faces.exchange(world, &mut self.vel.w);
        self.exchanges[0] += 2;
        self.exchanges[1] += 1;
    }

    /// Advances by `dt` [s] (one Runge–Kutta step). Collective: every rank calls it.
    pub fn step(&mut self, world: &SimpleCommunicator, dt: f64) {
        self.exchange_velocity(world);
        let u_tau = self.friction_velocities(world);
        effective_viscosity(
            &self.local,
            &self.nb,
            &self.walls,
            &self.vel,
            &self.closure,
            self.nu,
            u_tau,
            &mut self.nu_e,
            &mut self.centred,
            1,
        );
        self.cells.exchange(world, &mut self.nu_e);
        self.exchanges[0] += 1;
        for s in 0..3 {
            if s > 0 {
                self.exchange_velocity(world);
            }
            let g = &self.local;
            advection(g, &self.nb, &self.walls, &self.vel, &mut self.adv, 1);
            stress_divergence(g, &self.nb, &self.walls, &self.vel, &self.nu_e, &mut self.work, &mut self.rhs, 1);
            self.advance_substep(world, channel::GAMMA[s] * dt, channel::ZETA[s] * dt);
            // The one-process flow's product, not the sum of the two above: the same bits.
            self.project(world, (channel::GAMMA[s] + channel::ZETA[s]) * dt);
            std::mem::swap(&mut self.rhs, &mut self.rhs_prev);
        }
        self.time += dt;
        self.steps += 1;
    }

    /// The substep's update `u += gamma dt R + zeta dt R_prev`, `R = -div(u u) + div(tau) +
    /// driving + source`, in the one-process flow's arithmetic (over the halo too, whose values
    /// the next exchange replaces).
    fn advance_substep(&mut self, world: &SimpleCommunicator, gamma_dt: f64, zeta_dt: f64) {
        let body = self.driving.body_acceleration();
        let fields = channel::SubstepFields {
            vel: &mut self.vel,
            rhs: &mut self.rhs,
            rhs_prev: &self.rhs_prev,
            adv: &self.adv,
            source: &self.source,
        };
        channel::explicit_update(self.local.plane(), self.local.n[2], 1, fields, body, gamma_dt, zeta_dt);
        if let Driving::BulkVelocity(target) = self.driving {
            // A uniform shift keeps the field solenoidal, as in the one-process flow.
            let shift = target - self.bulk_velocity(world);
            self.vel.u.iter_mut().for_each(|x| *x += shift);
        }
    }

    /// Friction velocities of the bottom and top walls [m/s], the same bits as
    /// [`ChannelFlow::friction_velocities`](super::ChannelFlow::friction_velocities): the brick's
    /// columns (its halo read by a rough wall's stencil) summed, then the ranks' sums. Collective.
    pub fn friction_velocities(&self, world: &SimpleCommunicator) -> [f64; 2] {
        let (bx, by) = (self.cells.x.len(), self.cells.y.len());
        let columns = (1..=by).flat_map(|j| (1..=bx).map(move |i| (i, j)));
        let sums = channel::wall_shear_sums(&self.local, &self.nb, &self.walls, &self.vel, columns);
        let words: Vec<u64> = sums.iter().flatten().flat_map(|s| s.to_words()).collect();
        let mut all = vec![0u64; words.len() * world.size() as usize];
        world.all_gather_into(&words[..], &mut all[..]);
        let mut total = [[ExactSum::default(); 2]; 2];
        for rank in all.chunks_exact(words.len()) {
            for (n, w) in rank.chunks_exact(3).enumerate() {
                total[n / 2][n % 2].merge(ExactSum::from_words([w[0], w[1], w[2]]));
            }
        }
        channel::friction_from_sums(&self.walls, self.nu, total, self.grid.plane() as f64)
    }

    /// Volume-mean streamwise velocity of the whole channel [m/s], the same bits as
    /// [`ChannelFlow::bulk_velocity`](super::ChannelFlow::bulk_velocity). Collective.
    pub fn bulk_velocity(&self, world: &SimpleCommunicator) -> f64 {
        let g = &self.grid;
        let (bx, by) = (self.cells.x.len(), self.cells.y.len());
        let mut sum = ExactSum::default();
        for k in 0..g.n[2] {
            let dz = g.dz(k);
            for j in 0..by {
                let start = self.cells.at(0, j as isize, k);
                self.vel.u[start..start + bx].iter().for_each(|u| sum.add(u * dz));
            }
        }
        let mut all = vec![0u64; 3 * world.size() as usize];
        world.all_gather_into(&sum.to_words()[..], &mut all[..]);
        let mut total = ExactSum::default();
        for w in all.chunks_exact(3) {
            total.merge(ExactSum::from_words([w[0], w[1], w[2]]));
        }
        total.value() / (g.plane() as f64 * g.height())
    }

    /// Removes the divergence: the brick's divergence from the refreshed halo, the pressure
    /// solved over the ranks, its halo refreshed, its gradient subtracted.
    fn project(&mut self, world: &SimpleCommunicator, alpha_dt: f64) {
        self.exchange_velocity(world);
        let g = &self.local;
        divergence_into(g, &self.nb, &self.vel, 1.0 / alpha_dt, &mut self.divergence, 1);
        let (bx, by, nz) = (self.cells.x.len(), self.cells.y.len(), g.n[2]);
        self.columns.clear();
        for k in 0..nz {
            for j in 0..by {
                let start = self.cells.at(0, j as isize, k);
                self.columns.extend_from_slice(&self.divergence[start..start + bx]);
            }
        }
        let p = self.solver.solve(world, &self.columns);
        let mut values = p.iter();
        for k in 0..nz {
            for j in 0..by {
                let start = self.cells.at(0, j as isize, k);
                for x in &mut self.pressure[start..start + bx] {
                    *x = *values.next().expect("the solve returns the brick");
                }
            }
        }
        self.cells.exchange(world, &mut self.pressure);
        self.exchanges[0] += 1;
        subtract_gradient(&self.local, &self.nb, &self.pressure, alpha_dt, &mut self.vel, 1);
    }
}
