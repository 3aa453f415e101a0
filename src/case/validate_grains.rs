//! Checks of the grains a case's sources give together: a lattice placed inside the periodic
//! box, and no grain of one source overlapping a grain of another (each source keeps its own
//! rule: a lattice's spacing, a settled bed's contacts). Without them such a case passes
//! `check` and stops at its first step with the overlap as an unstable contact.

use super::checks::Checks;
use super::schema::{Case, GrainSpec};

/// Overlaps of centres closer than the sum of radii by more than this fraction of it: a bed
/// file written from a settled run carries its own contacts' overlaps, far below it.
const OVERLAP_TOLERANCE: f64 = 1e-6;

pub(super) fn grain_checks(c: &mut Checks, case: &Case) {
    let p = &case.particles;
    let bounds = [case.domain.periodic_x, case.domain.periodic_y];
    if let Some(l) = &p.lattice {
        for (k, b) in bounds.iter().enumerate() {
            if let Some([lo, hi]) = *b {
                if !(l.origin[k] >= lo && l.origin[k] < hi) {
                    c.fail(
                        format!("particles.lattice.origin[{k}]"),
                        l.origin[k],
                        &format!(
                            "inside the periodic box, {lo} <= value < {hi} [m] (domain.periodic_{})",
                            ["x", "y"][k]
                        ),
                    );
                }
            }
        }
    }
    // The generated sources first, so that a listed grain is the one named.
    let mut sources: Vec<(String, Vec<GrainSpec>)> = Vec::new();
    if let Some(l) = &p.lattice {
        sources.push(("particles.lattice".into(), crate::bed::lattice_grains(l)));
    }
    if let Some(h) = &p.hex_bed {
        sources.push(("particles.hex_bed".into(), crate::bed::hex_bed_grains(h)));
    }
    if !p.loaded_bed.is_empty() {
        sources.push(("particles.bed_file".into(), p.loaded_bed.clone()));
    }
    for (i, g) in p.grains.iter().enumerate() {
        sources.push((format!("particles.grains[{i}]"), vec![g.clone()]));
    }
    let periods = bounds.map(|b| b.map(|[lo, hi]| hi - lo));
    for b in 1..sources.len() {
        for a in 0..b {
            if let Some((ga, gb, d)) = first_overlap(&sources[a].1, &sources[b].1, periods) {
                c.fail(
                    sources[b].0.clone(),
                    format!("a grain at {:?} m", gb.position),
                    &format!(
                        "clear of every grain of {}: its grain at {:?} m is {d:.3e} m away, within the sum of radii {:.3e} m (periodic images included)",
                        sources[a].0,
                        ga.position,
                        0.5 * (ga.diameter + gb.diameter)
                    ),
                );
            }
        }
    }
}

/// The first pair of grains, one from each list, closer than the sum of their radii, with
/// their distance [m]; x and y wrap by `periods` [m] where periodic.
fn first_overlap<'a>(
    a: &'a [GrainSpec],
    b: &'a [GrainSpec],
    periods: [Option<f64>; 2],
) -> Option<(&'a GrainSpec, &'a GrainSpec, f64)> {
    let wrap = |d: f64, p: Option<f64>| p.map_or(d, |p| d - p * (d / p).round());
    for gb in b {
        for ga in a {
            let dx = wrap(gb.position[0] - ga.position[0], periods[0]);
            let dy = wrap(gb.position[1] - ga.position[1], periods[1]);
            let dz = gb.position[2] - ga.position[2];
            let reach = 0.5 * (ga.diameter + gb.diameter) * (1.0 - OVERLAP_TOLERANCE);
            let d2 = dx * dx + dy * dy + dz * dz;
            if d2 < reach * reach {
                return Some((ga, gb, d2.sqrt()));
            }
        }
    }
    None
}
