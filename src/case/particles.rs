//! The `[particles]` table: grains listed, drawn, on a lattice, in a hex bed or from a bed
//! file; its keys, their reference rows and each source's own checks (the sources are checked
//! against each other in `validate_grains.rs`).

use super::checks::Checks;
use super::fluid::FluidKind;
use super::key::Key;
use crate::bed::{GrainSpec, HexBedSpec, LatticeSpec};
use serde::Deserialize;

/// The reference rows of `[particles]`.
#[rustfmt::skip]
pub(super) const KEYS: &[Key] = &[
    Key { name: "`[[particles.grains]]`", unit: "", default: "at least one grain or a generator (none with `les`)", allowed: "", meaning: "one grain per entry" },
    Key { name: "`particles.grains[i].diameter`", unit: "m", default: "required", allowed: "> 0", meaning: "" },
    Key { name: "`particles.grains[i].density`", unit: "kg/m³", default: "required", allowed: "> 0", meaning: "" },
    Key { name: "`particles.grains[i].position`", unit: "m", default: "required", allowed: "finite", meaning: "initial centre" },
    Key { name: "`particles.grains[i].velocity`", unit: "m/s", default: "`[0, 0, 0]`", allowed: "finite", meaning: "initial velocity" },
    Key { name: "`particles.grains[i].spin`", unit: "rad/s", default: "`[0, 0, 0]`", allowed: "finite", meaning: "initial angular velocity" },
    Key { name: "`particles.grains[i].fixed`", unit: "–", default: "`false`", allowed: "bool", meaning: "a fixed grain takes part in contacts but never moves" },
    Key { name: "`particles.generator.count`", unit: "–", default: "required", allowed: ">= 1", meaning: "grains drawn uniformly in a box" },
    Key { name: "`particles.generator.seed`", unit: "–", default: "`0`", allowed: "u64", meaning: "same seed, same grains" },
    Key { name: "`particles.generator.diameter`, `.density`", unit: "m, kg/m³", default: "required", allowed: "> 0", meaning: "" },
    Key { name: "`particles.generator.region_min`, `.region_max`", unit: "m", default: "required", allowed: "min <= max", meaning: "the box" },
    Key { name: "`particles.generator.velocity`", unit: "m/s", default: "`[0, 0, 0]`", allowed: "finite", meaning: "initial velocity of each" },
    Key { name: "`particles.lattice.counts`", unit: "–", default: "required", allowed: "each >= 1", meaning: "simple cubic lattice, grains along x, y, z" },
    Key { name: "`particles.lattice.spacing`, `.origin`, `.jitter`", unit: "m", default: "required, required, `0`", allowed: "> 0, finite, >= 0", meaning: "each coordinate jittered uniformly by +-jitter" },
    Key { name: "`particles.lattice.seed`, `.diameter`, `.density`", unit: "–, m, kg/m³", default: "`0`, required, required", allowed: "", meaning: "" },
    Key { name: "`particles.hex_bed.layers`", unit: "–", default: "required", allowed: ">= 1", meaning: "close-packed (ABAB) layers of fixed grains" },
    Key { name: "`particles.hex_bed.extent`", unit: "m", default: "required", allowed: "each >= 2 D", meaning: "bed size in x, y (the periodic box)" },
    Key { name: "`particles.hex_bed.base`", unit: "m", default: "required", allowed: "finite", meaning: "height of the lowest layer's centres" },
    Key { name: "`particles.hex_bed.jitter`", unit: "fraction of D", default: "`0`", allowed: "0 to 0.2", meaning: "" },
    Key { name: "`particles.hex_bed.seed`, `.diameter`, `.density`", unit: "–, m, kg/m³", default: "`0`, required, required", allowed: "", meaning: "" },
    Key { name: "`particles.bed_file.path`", unit: "–", default: "required", allowed: "a CSV from `saltus bed`", meaning: "grains loaded from a saved bed; a relative path is taken from the working directory, or else from the case file's folder" },
    Key { name: "`particles.bed_file.fixed_below`", unit: "m", default: "none", allowed: "finite", meaning: "grains with centres below this are fixed" },
    Key { name: "`particles.bed_file.tiles`", unit: "–", default: "`[1, 1]`", allowed: "1 to 64 each; above 1 only along a periodic direction", meaning: "copies of the bed along x and y, each shifted by the periodic box's length over the count (the box is that many of the bed's own boxes: a wider span without a bigger file)" },
];

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSpec {
    /// Grains listed one by one (`[[particles.grains]]`).
    #[serde(default)]
    pub grains: Vec<GrainSpec>,
    /// Grains drawn at random in a box.
    pub generator: Option<GeneratorSpec>,
    /// Grains on a simple cubic lattice with seeded jitter.
    pub lattice: Option<LatticeSpec>,
    /// Jittered hexagonal (close-packed) layers of fixed bed grains.
    pub hex_bed: Option<HexBedSpec>,
    /// A bed saved by `saltus bed` (CSV), loaded as grains.
    pub bed_file: Option<BedFileSpec>,
    /// The grains read from `bed_file` when the case was loaded.
    #[serde(skip)]
    pub loaded_bed: Vec<GrainSpec>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BedFileSpec {
    /// CSV written by `saltus bed` (relative to the working directory, or else to the case
    /// file's folder).
    pub path: String,
    /// Grains whose centres lie below this height [m] are loaded as fixed.
    pub fixed_below: Option<f64>,
    /// Copies of the bed along x and y, each shifted by the periodic box's length over the
    /// count: the case's box is that many of the box the bed was built in.
    #[serde(default = "one_tile")]
    pub tiles: [usize; 2],
}

fn one_tile() -> [usize; 2] {
    [1, 1]
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorSpec {
    /// Number of grains.
    pub count: u32,
    /// Seed of the position draw: the same seed gives the same grains.
    #[serde(default)]
    pub seed: u64,
    /// Diameter [m].
    pub diameter: f64,
    /// Density [kg/m^3].
    pub density: f64,
    /// Lower corner of the box the centres are drawn in [m].
    pub region_min: [f64; 3],
    /// Upper corner [m].
    pub region_max: [f64; 3],
    /// Initial velocity of every grain [m/s].
    #[serde(default)]
    pub velocity: [f64; 3],
}

/// The `[particles]` sources: each one's values, and at least one grain unless the scene is flow alone.
/// Most copies of a bed file along one direction (`particles.bed_file.tiles`).
pub const MAX_BED_TILES: usize = 64;

/// The bed file's tiles: each count in range, above 1 only along a periodic direction.
pub(super) fn bed_tiles_problems(p: &ParticlesSpec, domain: &super::domain::DomainSpec) -> Vec<super::Invalid> {
    let mut c = Checks::default();
    if let Some(bed) = &p.bed_file {
        for (d, (&n, periodic)) in bed.tiles.iter().zip([domain.periodic_x, domain.periodic_y]).enumerate() {
            let key = format!("particles.bed_file.tiles[{d}]");
            if !(1..=MAX_BED_TILES).contains(&n) {
                c.fail(key, n, &format!("an integer in 1..={MAX_BED_TILES}"));
            } else if n > 1 && periodic.is_none() {
                c.fail(
                    key,
                    n,
                    &format!("1 unless domain.periodic_{} is given (copies tile a periodic box)", ["x", "y"][d]),
                );
            }
        }
    }
    c.into_problems()
}

pub(super) fn particles_checks(c: &mut Checks, p: &ParticlesSpec, fluid: FluidKind) {
    for (i, g) in p.grains.iter().enumerate() {
        let key = |k: &str| format!("particles.grains[{i}].{k}");
        c.positive(key("diameter"), g.diameter, "[m]");
        c.positive(key("density"), g.density, "[kg/m^3]");
        c.finite_vec(key("position"), g.position, "[m]");
        c.finite_vec(key("velocity"), g.velocity, "[m/s]");
        c.finite_vec(key("spin"), g.spin, "[rad/s]");
    }
    if let Some(gn) = &p.generator {
        if gn.count == 0 {
            c.fail("particles.generator.count", 0, "an integer >= 1");
        }
        c.positive("particles.generator.diameter", gn.diameter, "[m]");
        c.positive("particles.generator.density", gn.density, "[kg/m^3]");
        c.finite_vec("particles.generator.region_min", gn.region_min, "[m]");
        c.finite_vec("particles.generator.region_max", gn.region_max, "[m]");
        c.finite_vec("particles.generator.velocity", gn.velocity, "[m/s]");
        if (0..3).any(|k| gn.region_max[k] < gn.region_min[k]) {
            c.fail(
                "particles.generator.region_max",
                format!("{:?}", gn.region_max),
                "each component >= the same component of region_min [m]",
            );
        }
    }
    if let Some(l) = &p.lattice {
        if l.counts.contains(&0) {
            c.fail("particles.lattice.counts", format!("{:?}", l.counts), "three integers >= 1");
        }
        c.positive("particles.lattice.spacing", l.spacing, "[m]");
        c.positive("particles.lattice.diameter", l.diameter, "[m]");
        c.positive("particles.lattice.density", l.density, "[kg/m^3]");
        c.non_negative("particles.lattice.jitter", l.jitter, "[m]");
        c.finite_vec("particles.lattice.origin", l.origin, "[m]");
        // Neighbours along an axis come closest when both are jittered toward each other.
        let closest = l.spacing - 2.0 * l.jitter;
        if l.counts.iter().any(|&n| n > 1) && l.spacing > 0.0 && closest < l.diameter {
            c.fail(
                "particles.lattice.spacing",
                l.spacing,
                &format!(
                    ">= diameter + 2 x jitter = {:e} m: neighbours would overlap (particles.lattice.diameter = {:e} m, particles.lattice.jitter = {:e} m)",
                    l.diameter + 2.0 * l.jitter,
                    l.diameter,
                    l.jitter
                ),
            );
        }
    }
    if let Some(h) = &p.hex_bed {
        if h.layers == 0 {
            c.fail("particles.hex_bed.layers", 0, "an integer >= 1");
        }
        c.positive("particles.hex_bed.diameter", h.diameter, "[m]");
        c.positive("particles.hex_bed.density", h.density, "[kg/m^3]");
        c.within("particles.hex_bed.jitter", h.jitter, 0.0, 0.2, "(fraction of the diameter)");
        c.finite("particles.hex_bed.base", h.base, "[m]");
        for (k, v) in h.extent.iter().enumerate() {
            if !(v.is_finite() && *v >= 2.0 * h.diameter) {
                c.fail(format!("particles.hex_bed.extent[{k}]"), v, "a length >= 2 diameters [m]");
            }
        }
    }
    let any_grain = !p.grains.is_empty()
        || p.generator.is_some()
        || p.lattice.is_some()
        || p.hex_bed.is_some()
        || !p.loaded_bed.is_empty();
    if !any_grain && fluid != FluidKind::Les {
        c.fail(
            "particles",
            "no grains",
            "at least one [[particles.grains]] entry, a generator, lattice, hex_bed or bed_file",
        );
    }
}
