//! The observables of a scene, measured on one run.

use saltus::case::{Case, FluidKind};
use saltus::math::vec3;
use saltus::systems::run::Simulation;
use std::time::Instant;

/// What a case is, for what to measure on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scene {
    /// One grain, no contacts: its approach to terminal velocity.
    Settling,
    /// One moving grain and a wall: the rebound.
    Impact,
    /// A case with `[statistics]`: the hop statistics and the transport rate.
    Saltation,
    /// A resolved flow without grains: the channel's friction and bulk velocity.
    Channel,
}

impl Scene {
    pub fn of(case: &Case) -> Result<Scene, String> {
        let grains = case.grains();
        let moving = grains.iter().filter(|g| !g.fixed).count();
        if case.statistics.is_some() {
            Ok(Scene::Saltation)
        } else if case.fluid.kind == FluidKind::Les && grains.is_empty() {
            Ok(Scene::Channel)
        } else if moving == 1 && case.contacts.is_some() && !case.walls.is_empty() {
            Ok(Scene::Impact)
        } else if moving == 1 && case.contacts.is_none() {
            Ok(Scene::Settling)
        } else {
            Err(format!(
                "case {}: no observables for this scene ({moving} moving grains); tradeoff measures a settling grain (one grain, no contacts), an impact (one grain, contacts, a wall), saltation ([statistics]) or a channel (an LES without grains)",
                case.name
            ))
        }
    }

    /// The observables' names and units, in the order [`measure`] gives them.
    pub fn names(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Scene::Settling => &[("w_t", "m/s"), ("t_63", "s")],
            Scene::Impact => &[("e", "-"), ("t_c", "s")],
            Scene::Saltation => &[("Hs/D", "-"), ("Ls/D", "-"), ("Up/sqrt(RgD)", "-"), ("q*", "-")],
            Scene::Channel => &[("C_f", "-"), ("U_b+", "-")],
        }
    }
}

/// One measured observable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observed {
    pub value: f64,
    /// Half width of its 95 % confidence interval (0 for a deterministic quantity).
    pub half_width: f64,
}

/// One run of a setting: its observables (in [`Scene::names`] order) and its cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    pub observed: Vec<Observed>,
    /// Wall seconds per simulated second.
    pub cost: f64,
}

/// MKM at Re_tau = 178 (anchors section 5): C_f and the bulk velocity in wall units.
pub fn channel_reference() -> Vec<Observed> {
    let ub = (2.0 / saltus::validation::MKM_SKIN_FRICTION).sqrt();
    vec![
        Observed { value: saltus::validation::MKM_SKIN_FRICTION, half_width: 0.0 },
        Observed { value: ub, half_width: 0.0 },
    ]
}

/// Runs `case` and measures `scene`'s observables.
pub fn measure(case: &Case, scene: Scene) -> Result<Measured, String> {
    let mut sim = Simulation::new(case, None).map_err(|e| e.to_string())?;
    let started = Instant::now();
    let exact = |value| Observed { value, half_width: 0.0 };
    // Particle ids are the grains' places in the case; the one moving grain of a single-grain scene.
    let id = case.grains().iter().position(|g| !g.fixed).unwrap_or(0);
    let speed = |sim: &mut Simulation| sim.particles()[id].velocity.norm();
    let observed = match scene {
        Scene::Settling => {
            let mut history = vec![(0.0, speed(&mut sim))];
            step_all(&mut sim, |sim| history.push((sim.clock().time, speed(sim))))?;
            let w_t = history.last().expect("one point at least").1;
            let t63 =
                crossing(&history, 0.632 * w_t).ok_or("settling: the grain never reached 63 % of its final speed")?;
            vec![exact(w_t), exact(t63)]
        }
        Scene::Impact => {
            let wall = &case.walls[0];
            let (p, n) = (vec3(wall.point), vec3(wall.normal).normalize());
            let radius = 0.5 * case.grains()[id].diameter;
            let moving = |sim: &mut Simulation| {
                let g = sim.particles()[id];
                ((g.position - p).dot(&n) - radius, g.velocity.dot(&n))
            };
            let mut track = vec![(0.0, moving(&mut sim))];
            step_all(&mut sim, |sim| track.push((sim.clock().time, moving(sim))))?;
            rebound(&track).map(|(e, t_c)| vec![exact(e), exact(t_c)])?
        }
        Scene::Saltation => {
            step_all(&mut sim, |_| {})?;
            let wall = started.elapsed().as_secs_f64();
            let stats = sim.world().get_resource::<saltus::systems::statistics::Saltation>().ok_or("no statistics")?;
            let s = stats.summary(wall);
            [s.height_centroid, s.length, s.velocity, s.einstein_number]
                .iter()
                // Fewer than two hops or batches: the interval is unknown, so no verdict.
                .map(|st| Observed {
                    value: st.mean,
                    half_width: if st.count >= 2 && st.std_error.is_finite() {
                        1.96 * st.std_error
                    } else {
                        f64::INFINITY
                    },
                })
                .collect()
        }
        Scene::Channel => {
            step_all(&mut sim, |_| {})?;
            let les = sim.world().resource::<saltus::systems::les_flow::LesFlow>();
            let none = "no channel statistics: time.end is before fluid.les.statistics_from";
            // Ten batches of the averaging window (4 h/u* each in the Re_tau 180 cases).
            let (cf, ub) = les.statistics.skin_friction_intervals(10).ok_or(none)?;
            vec![
                Observed { value: cf.mean, half_width: cf.half_width },
                Observed { value: ub.mean, half_width: ub.half_width },
            ]
        }
    };
    Ok(Measured { observed, cost: started.elapsed().as_secs_f64() / case.time.end })
}

fn step_all(sim: &mut Simulation, mut each: impl FnMut(&mut Simulation) + Send) -> Result<(), String> {
    sim.in_step_pool(|sim| {
        for _ in 0..sim.total_steps() {
            if let Some(fault) = sim.step_once() {
                return Err(format!("the run stopped at t = {:.6e} s: {fault}", sim.clock().time));
            }
            each(sim);
        }
        Ok(())
    })
}

/// First time [s] `history` (t, value) reaches `level`, linearly interpolated.
fn crossing(history: &[(f64, f64)], level: f64) -> Option<f64> {
    history.windows(2).find(|w| (w[0].1 - level) * (w[1].1 - level) <= 0.0 && w[0].1 != w[1].1).map(|w| {
        let f = (level - w[0].1) / (w[1].1 - w[0].1);
        w[0].0 + f * (w[1].0 - w[0].0)
    })
}

/// Restitution and contact time of the first touch in `track` (t, (gap [m], normal velocity
/// [m/s])): the gap's crossings of zero, interpolated, and the normal velocities just before
/// and after.
fn rebound(track: &[(f64, (f64, f64))]) -> Result<(f64, f64), String> {
    let touch = track.iter().position(|s| s.1.0 < 0.0).ok_or("impact: the grain never touched the wall")?;
    let leave =
        touch + track[touch..].iter().position(|s| s.1.0 >= 0.0).ok_or("impact: still in contact at the end")?;
    let at_zero = |a: &(f64, (f64, f64)), b: &(f64, (f64, f64))| a.0 + (b.0 - a.0) * a.1.0 / (a.1.0 - b.1.0);
    let (t_in, t_out) = (at_zero(&track[touch - 1], &track[touch]), at_zero(&track[leave - 1], &track[leave]));
    let (v_in, v_out) = (track[touch - 1].1.1, track[leave].1.1);
    Ok((-v_out / v_in, t_out - t_in))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rebound_reads_the_touch_and_the_leave_from_the_gap() {
        // Gap 1, 0.5, then contact, out at a third of the speed: e = 1/3, contact 1 .. 3.
        let track =
            [(0.0, (1.0, -1.0)), (1.0, (0.0, -1.0)), (1.5, (-0.2, 0.0)), (2.5, (-0.1, 0.2)), (3.5, (0.1, 1.0 / 3.0))];
        let (e, t_c) = rebound(&track).unwrap();
        assert!((e - 1.0 / 3.0).abs() < 1e-12, "{e}");
        // Touch: the gap reaches 0 at t = 1 (exactly on a sample, so between 0 and 1.5: 1.0 + 0);
        // leave between 2.5 and 3.5 at 3.0.
        assert!((t_c - 2.0).abs() < 1e-12, "{t_c}");
    }

    #[test]
    fn crossing_interpolates_linearly() {
        let h = [(0.0, 0.0), (1.0, 0.5), (2.0, 1.0)];
        assert!((crossing(&h, 0.632).unwrap() - 1.264).abs() < 1e-12);
    }
}
