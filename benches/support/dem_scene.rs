//! The DEM benchmarks' scene (`contacts`, `mpi_contacts`): the peers' workload, from saltus's
//! own lattice or from the initial states the peers' harness wrote.

use saltus::case::Case;
use std::path::Path;

#[allow(dead_code)]
#[path = "../../tests/common/scene.rs"]
mod scene;
use scene::{Contacts, EARTH, Scene};

/// Grain centres [m] and the periodic box lengths in x and y [m] of a LAMMPS data file of the
/// peers' harness (`atom_style sphere`: id type diameter density x y z).
pub fn peer_state(path: &Path) -> Option<(Vec<[f64; 3]>, f64, f64)> {
    let text = std::fs::read_to_string(path).ok()?;
    let bound = |tag: &str| -> Option<f64> {
        let l = text.lines().find(|l| l.trim_end().ends_with(tag))?;
        l.split_whitespace().nth(1)?.parse().ok()
    };
    let (lx, ly) = (bound("xlo xhi")?, bound("ylo yhi")?);
    let mut lines = text.lines().skip_while(|l| !l.starts_with("Atoms")).skip(1);
    let mut out = Vec::new();
    for l in lines.by_ref() {
        let f: Vec<f64> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
        if f.len() >= 7 {
            out.push([f[4], f[5], f[6]]);
        } else if !out.is_empty() {
            break;
        }
    }
    Some((out, lx, ly))
}

/// The benchmark's scene with the grains of a peers' state file instead of saltus's lattice.
pub fn case_from_state(path: &Path, detection: &str, skin: f64) -> Option<Case> {
    let (centres, lx, ly) = peer_state(path)?;
    let mut c = case(1000, detection, skin);
    c.domain.periodic_x = Some([0.0, lx]);
    c.domain.periodic_y = Some([0.0, ly]);
    c.particles.lattice = None;
    c.particles.loaded_bed =
        centres.iter().map(|&x| saltus::case::GrainSpec::at_rest(1e-3, 2650.0, x, false)).collect();
    c.validate().ok()?;
    Some(c)
}

pub fn case(n: usize, detection: &str, skin: f64) -> Case {
    let side = (n as f64).cbrt().round() as u32;
    let (nx, ny) = (side, side);
    let nz = (n as u32).div_ceil(nx * ny);
    let d = 1e-3;
    let s = 1.2 * d;
    Scene::new("bench", EARTH)
        .forces(&["buoyancy_gravity"])
        .contacts(&Contacts {
            youngs_modulus: 5.0e6,
            poisson_ratio: 0.25,
            restitution: 0.95,
            friction: 0.9,
            extra: &format!("detection = \"{detection}\"\nskin = {skin:?}"),
        })
        .floor()
        .periodic(nx as f64 * s, ny as f64 * s)
        .lattice([nx as usize, ny as usize, nz as usize], s, [0.5 * s; 3], 0.09 * d, 1, d, 2650.0)
        .time(1.0e-5, 1.0, 1.0, "")
        .case()
}
