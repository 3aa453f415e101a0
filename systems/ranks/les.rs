//! The resolved flow over MPI ranks: each rank advances its brick of the channel
//! ([`DistributedChannel`]) and couples it to the grains it owns. A grain samples the flow on
//! its rank's brick and returns its reaction there in order-free sums ([`ExactSum`]), its
//! stencil crossing the brick's faces into the halo where it straddles them; at the interval's
//! end the halo's sums go to the ranks whose cells they are ([`HaloBrick::fold`]), become the
//! source, and the bricks advance together. The one-process flow spreads in the same sums, so
//! the flow and the grains are the same to the bit on any process grid.
//!
//! Rank 0 keeps the whole flow (the `LesFlow` resource's) for what is written: it is gathered
//! from the bricks for each frame, snapshot and the end of the run. The mean profiles are kept on every
//! rank from plane sums reduced over the ranks.
//!
//! The halo is as wide as a grain owned here can reach from outside its brick: between two
//! migrations an owned grain moves at most the contact list's skin (half of it triggers the
//! rebuild, and the one step that passes it moves a grain far less than the other half), and
//! its stencil reaches the kernel's radius (a cell for trilinear weights) beyond it.
//!
//! [`HaloBrick::fold`]: saltus_kernels::les::distributed_halo::HaloBrick

use crate::contacts::Periodic;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use saltus_kernels::fluid::FluidSample;
use saltus_kernels::les::ChannelFlow;
use saltus_kernels::les::Velocity;
use saltus_kernels::les::channel::Blowup;
use saltus_kernels::les::distributed_channel::DistributedChannel;
use saltus_kernels::les::distributed_coupling::{placed_stencil, sample_on_brick, spread_exact};
use saltus_kernels::les::exact_sum::{ExactSum, drain_scaled};
use saltus_kernels::les::interpolation::{Entry, Kernel, Location, VelocityStencils as Stencils};
use saltus_kernels::les::sample::Derived;
use saltus_kernels::les::statistics::Profiles;
use saltus_kernels::math::Vec3;

/// This rank's brick of the flow and its coupling (a non-send resource: it holds the
/// communicator, and every system that reads it runs on the thread that stepped the world).
pub struct LesBricks {
    comm: SimpleCommunicator,
    pub flow: DistributedChannel,
    /// What grains sample, on the brick and its halo.
    derived: Derived,
    /// The interval's reaction impulses [m/s] on the brick and its halo, by velocity component.
    impulse: [Vec<ExactSum>; 3],
    /// The grains' sampling kernel and the fluid's density [kg/m^3].
    kernel: Kernel,
    density: f64,
}

impl LesBricks {
    /// Shares `whole` (the flow every rank built, or read from the same snapshot), sampled with
    /// `kernel` in a fluid of `density` [kg/m^3], over the ranks of `comm` in bricks `px x py`
    /// of the grains' `periodic` box, for grains that drift at most `drift` [m] out of their
    /// brick between migrations. Collective. An error names what this path cannot take.
    pub fn share(
        whole: &ChannelFlow,
        (kernel, density): (Kernel, f64),
        periodic: Periodic,
        comm: SimpleCommunicator,
        [px, py]: [usize; 2],
        drift: f64,
    ) -> Result<LesBricks, String> {
        if whole.resolved_fraction().is_some() {
            return Err(
                "fluid.les.fluid_fraction = \"resolved\": the cells' fluid fraction is not shared over ranks yet (\"plane_averaged\" is, or run on one process)".into(),
            );
        }
        let g = &whole.grid;
        let box_of = [periodic.x, periodic.y];
        for (d, (axis, length)) in ["x", "y"].into_iter().zip(g.lengths()).enumerate() {
            // The grains' bricks follow the flow's cells only where both span the same box.
            let same =
                box_of[d].is_some_and(|(a, b)| a.abs() <= 1e-12 * length && ((b - a) - length).abs() <= 1e-12 * length);
            if !same {
                return Err(format!(
                    "domain.periodic_{axis}: over ranks the grains' periodic box must be the LES box, 0 to {length:e} m along {axis}"
                ));
            }
        }
        let halo = kernel.halo_layers(g.dx, drift).max(kernel.halo_layers(g.dy, drift));
        let rank = comm.rank() as usize;
        let mut flow =
            DistributedChannel::with_halo(g, whole.walls, whole.closure, whole.driving, whole.nu, [px, py, rank], halo)
                .map_err(|e| {
                    format!("the LES over {px} x {py} bricks with a halo of {halo} cells (the coupling's reach): {e}")
                })?;
        flow.set_from(whole);
        let derived = flow.derived(&comm);
        let [cells, faces] = flow.halo_bricks();
        let size = |b: &saltus_kernels::les::distributed_halo::HaloBrick| b.dims().iter().product::<usize>();
        let impulse = [size(cells), size(cells), size(faces)].map(|n| vec![ExactSum::default(); n]);
        Ok(LesBricks { comm, flow, derived, impulse, kernel, density })
    }

    /// The flow a grain at `x` [m] owned here samples; `None` where its stencil reaches past
    /// the halo (a grain further out of its brick than the halo was sized for).
    pub fn sample(&self, x: Vec3) -> Option<FluidSample> {
        sample_on_brick(&self.flow, &self.derived, x, self.kernel, self.density)
    }

    /// The stencils of a grain at `x` [m] at the u, v and w locations, placed on the brick.
    pub fn stencils(&self, x: Vec3) -> Option<Stencils> {
        let place = |loc: Location| placed_stencil(&self.flow, loc, x, self.kernel);
        Some([place(Location::U)?, place(Location::V)?, place(Location::W)?])
    }

    /// The brick's velocity fields, which the placed stencils read.
    pub fn velocity(&self) -> &Velocity {
        &self.flow.vel
    }

    /// Adds a grain's reaction impulse over density `p` [m^4/s] with its placed stencils;
    /// returns the momentum over density added, by component.
    pub fn spread(&mut self, stencils: &[Vec<Entry>; 3], p: Vec3) -> [f64; 3] {
        let mut added = [0.0; 3];
        for (d, (s, field)) in stencils.iter().zip(&mut self.impulse).enumerate() {
            added[d] = spread_exact(s, field, p[d]);
        }
        added
    }

    /// Ends a fluid interval of `interval` [s]: with two-way coupling the reactions folded
    /// into their owners' cells become the source; the bricks advance together at the
    /// Courant number `cfl`, and what grains sample is refreshed. Returns the LES steps taken.
    /// Collective.
    pub fn advance(&mut self, interval: f64, cfl: f64, two_way: bool) -> Result<u64, Blowup> {
        if two_way {
            let [cells, faces] = self.flow.halo_bricks();
            let [u, v, w] = &mut self.impulse;
            cells.fold(&self.comm, u);
            cells.fold(&self.comm, v);
            faces.fold(&self.comm, w);
            if self.flow.source.u.is_empty() {
                self.flow.source = Velocity::zeros(self.flow.local_grid());
            }
            let inv = 1.0 / interval;
            let s = &mut self.flow.source;
            for (sums, out) in self.impulse.iter_mut().zip([&mut s.u, &mut s.v, &mut s.w]) {
                drain_scaled(sums, inv, out);
            }
            self.flow.share_source(&self.comm);
        }
        let n = self.flow.advance(&self.comm, interval, cfl)?;
        self.derived = self.flow.derived(&self.comm);
        Ok(n)
    }

    /// Adds the flow as it stands to the mean profiles, on every rank: plane sums, walls' shear
    /// and bulk velocity reduced over the ranks in order-free sums, the one process's bits.
    /// Collective.
    pub fn add_profiles(&self, statistics: &mut Profiles) {
        let sums = self.flow.profile_sums(&self.comm);
        let (u_tau, bulk) = (self.flow.friction_velocities(&self.comm), self.flow.bulk_velocity(&self.comm));
        statistics.add_sample(&sums, self.flow.grid.plane(), u_tau, bulk, self.flow.time);
    }

    /// Makes rank 0's `whole` flow the bricks' as they stand. Collective.
    pub fn gather(&self, whole: &mut ChannelFlow) {
        self.flow.gather(&self.comm, whole);
    }
}
