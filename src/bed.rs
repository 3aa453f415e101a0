//! Bed and packing generators, the grain and bed specifications they read (the case file's
//! `[[particles.grains]]`, `[particles.lattice]` and `[particles.hex_bed]`, re-exported by the
//! case schema), and the bed file format. Seeded: the same spec gives the same grains on every
//! machine.

use saltus_kernels::rng::SplitMix64;
use serde::Deserialize;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrainSpec {
    /// Diameter [m].
    pub diameter: f64,
    /// Density [kg/m^3].
    pub density: f64,
    /// Initial centre [m].
    pub position: [f64; 3],
    /// Initial velocity [m/s].
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Initial angular velocity [rad/s].
    #[serde(default)]
    pub spin: [f64; 3],
    /// A fixed grain takes part in contacts but never moves (bed grains).
    #[serde(default)]
    pub fixed: bool,
}

impl GrainSpec {
    /// A grain at rest (no velocity, no spin) of `diameter` [m] and `density` [kg/m^3] centred at
    /// `position` [m].
    pub fn at_rest(diameter: f64, density: f64, position: [f64; 3], fixed: bool) -> GrainSpec {
        GrainSpec { diameter, density, position, velocity: [0.0; 3], spin: [0.0; 3], fixed }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeSpec {
    /// Grains along x, y, z.
    pub counts: [u32; 3],
    /// Lattice spacing [m].
    pub spacing: f64,
    /// Centre of the first grain [m].
    pub origin: [f64; 3],
    /// Each coordinate jittered uniformly by +- this [m].
    #[serde(default)]
    pub jitter: f64,
    #[serde(default)]
    pub seed: u64,
    /// Diameter [m].
    pub diameter: f64,
    /// Density [kg/m^3].
    pub density: f64,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HexBedSpec {
    /// Number of close-packed layers.
    pub layers: u32,
    /// Extent of the bed in x and y [m]; with periodic directions, the box size.
    pub extent: [f64; 2],
    /// Height of the lowest layer's centres [m].
    pub base: f64,
    /// Diameter [m].
    pub diameter: f64,
    /// Density [kg/m^3].
    pub density: f64,
    /// Each coordinate jittered uniformly by +- this fraction of the diameter.
    #[serde(default)]
    pub jitter: f64,
    #[serde(default)]
    pub seed: u64,
}

/// Simple cubic lattice with each coordinate jittered uniformly by `+- jitter`.
pub fn lattice_grains(l: &LatticeSpec) -> Vec<GrainSpec> {
    let mut rng = SplitMix64::new(l.seed);
    let mut out = Vec::with_capacity((l.counts[0] * l.counts[1] * l.counts[2]) as usize);
    for k in 0..l.counts[2] {
        for j in 0..l.counts[1] {
            for i in 0..l.counts[0] {
                let ijk = [i, j, k];
                let position =
                    [0, 1, 2].map(|a| l.origin[a] + ijk[a] as f64 * l.spacing + rng.uniform(-l.jitter, l.jitter));
                out.push(GrainSpec::at_rest(l.diameter, l.density, position, false));
            }
        }
    }
    out
}

/// Close-packed layers (ABAB stacking) of fixed grains filling `extent` from the origin in x and
/// y; the row count is even so that the pattern tiles a periodic box of that size.
pub fn hex_bed_grains(h: &HexBedSpec) -> Vec<GrainSpec> {
    let d = h.diameter;
    let row = d * 3f64.sqrt() / 2.0;
    let nx = (h.extent[0] / d).floor().max(1.0) as u32;
    let ny = (((h.extent[1] / row).floor() as u32) / 2 * 2).max(2);
    let (dx, dy) = (h.extent[0] / nx as f64, h.extent[1] / ny as f64);
    let layer_gap = d * (2.0f64 / 3.0).sqrt();
    let mut rng = SplitMix64::new(h.seed);
    let mut out = Vec::new();
    for layer in 0..h.layers {
        let (sx, sy) = if layer % 2 == 1 { (0.5 * dx, dy / 3.0) } else { (0.0, 0.0) };
        for j in 0..ny {
            for i in 0..nx {
                let x = (i as f64 + if j % 2 == 1 { 0.5 } else { 0.0 }) * dx + sx;
                let y = j as f64 * dy + sy;
                let z = h.base + layer as f64 * layer_gap;
                let jit = h.jitter * d;
                let position = [
                    (x + rng.uniform(-jit, jit)).rem_euclid(h.extent[0]),
                    (y + rng.uniform(-jit, jit)).rem_euclid(h.extent[1]),
                    z + rng.uniform(-jit, jit),
                ];
                out.push(GrainSpec::at_rest(d, h.density, position, true));
            }
        }
    }
    out
}

const HEADER: &str = "x_m,y_m,z_m,diameter_m,density_kg_m3,fixed";

/// Writes grains as the bed CSV: one grain a line, SI units, full f64 precision.
pub fn write_bed_csv(grains: &[GrainSpec]) -> String {
    let mut s = String::from(HEADER);
    s.push('\n');
    for g in grains {
        s += &format!(
            "{:e},{:e},{:e},{:e},{:e},{}\n",
            g.position[0], g.position[1], g.position[2], g.diameter, g.density, g.fixed as u8
        );
    }
    s
}

/// Reads the bed CSV; grains below `fixed_below` [m] (if given) become fixed, the rest keep
/// their flag. Errors name the line.
pub fn read_bed_csv(text: &str, fixed_below: Option<f64>) -> Result<Vec<GrainSpec>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == HEADER => {}
        _ => return Err(format!("line 1: expected the header `{HEADER}`")),
    }
    let mut out = Vec::new();
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let v: Vec<&str> = line.split(',').collect();
        let num = |i: usize| -> Result<f64, String> {
            v.get(i)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("line {}: column {} is not a finite number", n + 1, i + 1))
        };
        if v.len() != 6 {
            return Err(format!("line {}: expected 6 columns, found {}", n + 1, v.len()));
        }
        let position = [num(0)?, num(1)?, num(2)?];
        let (diameter, density) = (num(3)?, num(4)?);
        if diameter <= 0.0 || density <= 0.0 {
            return Err(format!("line {}: diameter and density must be > 0", n + 1));
        }
        let fixed = v[5].trim() == "1" || fixed_below.is_some_and(|z| position[2] < z);
        out.push(GrainSpec::at_rest(diameter, density, position, fixed));
    }
    Ok(out)
}

/// The bed `grains` repeated `tiles` times along x and y, copy (a, b) shifted by a times the
/// period `periods[0]` [m] over `tiles[0]` and b times `periods[1]` over `tiles[1]`, the
/// original first: the bed of a box that is `tiles` of the bed's own. A direction without a
/// period is not tiled.
pub fn tile_bed(grains: Vec<GrainSpec>, tiles: [usize; 2], periods: [Option<f64>; 2]) -> Vec<GrainSpec> {
    let step = |d: usize| periods[d].map_or(0.0, |l| l / tiles[d].max(1) as f64);
    let counts = [0, 1].map(|d| if periods[d].is_some() { tiles[d].max(1) } else { 1 });
    let mut out = Vec::with_capacity(grains.len() * counts[0] * counts[1]);
    for b in 0..counts[1] {
        for a in 0..counts[0] {
            out.extend(grains.iter().map(|g| {
                let mut g = g.clone();
                g.position[0] += a as f64 * step(0);
                g.position[1] += b as f64 * step(1);
                g
            }));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tiled_bed_is_its_copies_shifted_by_the_period_over_the_count() {
        let bed = vec![
            GrainSpec::at_rest(5e-4, 2650.0, [1e-3, 2e-3, 3e-4], true),
            GrainSpec::at_rest(5e-4, 2650.0, [4e-3, 5e-3, 8e-4], false),
        ];
        // A 16 x 18 mm box of three 6 mm tiles across; x not periodic, so not tiled.
        let tiled = tile_bed(bed.clone(), [2, 3], [None, Some(18e-3)]);
        assert_eq!(tiled.len(), 6);
        for (b, chunk) in tiled.chunks(2).enumerate() {
            for (g, o) in chunk.iter().zip(&bed) {
                assert_eq!(g.position[0], o.position[0]);
                assert!((g.position[1] - o.position[1] - b as f64 * 6e-3).abs() < 1e-15);
                assert_eq!((g.position[2], g.fixed, g.diameter), (o.position[2], o.fixed, o.diameter));
            }
        }
        let both = tile_bed(bed.clone(), [2, 1], [Some(32e-3), Some(6e-3)]);
        assert_eq!(both.len(), 4);
        assert!((both[2].position[0] - 17e-3).abs() < 1e-15, "{}", both[2].position[0]);
        assert_eq!(tile_bed(bed.clone(), [1, 1], [Some(1.0), Some(1.0)]).len(), 2);
    }

    #[test]
    fn hex_bed_layers_touch_without_overlap_before_jitter() {
        let h = HexBedSpec {
            layers: 2,
            extent: [0.01, 0.01],
            base: 0.0,
            diameter: 1e-3,
            density: 2650.0,
            jitter: 0.0,
            seed: 1,
        };
        let g = hex_bed_grains(&h);
        let mut min_gap = f64::MAX;
        for (a, p) in g.iter().enumerate() {
            for q in &g[a + 1..] {
                let mut d2 = 0.0;
                for k in 0..3 {
                    let mut dk = p.position[k] - q.position[k];
                    if k < 2 {
                        dk -= h.extent[k] * (dk / h.extent[k]).round(); // periodic images
                    }
                    d2 += dk * dk;
                }
                min_gap = min_gap.min(d2.sqrt() - 1e-3);
            }
        }
        // Spacing stretched to fit the extent: never closer than one diameter.
        assert!(min_gap > -1e-12 && min_gap < 0.1e-3, "min gap {min_gap}");
        assert!(g.iter().all(|p| p.fixed));
    }

    #[test]
    fn bed_csv_round_trips_bit_exactly_and_names_bad_lines() {
        let l = LatticeSpec {
            counts: [3, 2, 2],
            spacing: 1.2e-3,
            origin: [0.0; 3],
            jitter: 0.09e-3,
            seed: 5,
            diameter: 1e-3,
            density: 2650.0,
        };
        let g = lattice_grains(&l);
        let back = read_bed_csv(&write_bed_csv(&g), None).unwrap();
        assert_eq!(g.len(), back.len());
        assert!(g.iter().zip(&back).all(|(a, b)| a.position == b.position && a.diameter == b.diameter));
        let err = read_bed_csv(&format!("{HEADER}\n1,2,x,1,1,0\n"), None).unwrap_err();
        assert!(err.contains("line 2") && err.contains("column 3"), "{err}");
    }
}
