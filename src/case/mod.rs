//! The case file: a declarative description of one scene (TOML). Parsing refuses unknown keys;
//! [`validate`] then checks every value against its allowed range before any work is done.

mod checks;
mod contacts;
mod domain;
mod error;
mod extends;
mod fluid;
mod forces;
mod key;
pub mod keys;
mod les;
mod particles;
mod schema;
mod statistics;
mod surfaces;
mod time;
mod validate;
mod validate_grains;

pub use contacts::{ContactsSpec, Detection, WallSpec};
pub use domain::DomainSpec;
pub use error::{CaseError, Invalid};
pub use fluid::{FluidKind, FluidSpec, GrainSample};
pub use forces::{AddedMassSpec, BassetSpec, DragSpec, ForcesSpec, LiftSpec, NoKeys};
pub use les::*;
pub use particles::{BedFileSpec, GeneratorSpec, MAX_BED_TILES, ParticlesSpec};
pub use schema::*;
pub use statistics::StatisticsSpec;
pub use surfaces::{SurfaceShape, SurfaceSpec};
pub use time::{IntegratorSpec, OutputSpec, TimeSpec};

use saltus_kernels::rng::SplitMix64;
use std::path::Path;

/// The case `saltus run` uses when given none: the same file as `cases/saltation_demo.toml`.
pub const DEFAULT_CASE: &str = include_str!("../../cases/saltation_demo.toml");
/// Name under which [`DEFAULT_CASE`] is reported.
pub const DEFAULT_CASE_ORIGIN: &str = "cases/saltation_demo.toml (embedded)";

impl Case {
    /// Parses and validates a case from TOML text; `origin` names it in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Case, CaseError> {
        let merged = extends::resolve(text, origin)?;
        let text = merged.as_deref().unwrap_or(text);
        let mut case: Case = toml::from_str(text).map_err(|e| CaseError::Parse {
            origin: origin.to_string(),
            message: error::with_suggestion(&e.to_string()),
        })?;
        if let Some(bed) = &case.particles.bed_file {
            // A relative path is taken from the working directory, or else from the case
            // file's folder (so that a case and its bed can sit side by side in `cases/`).
            let beside = Path::new(origin).parent().map(|d| d.join(&bed.path));
            let path = match beside {
                Some(b) if !Path::new(&bed.path).exists() && b.exists() => b,
                _ => Path::new(&bed.path).to_path_buf(),
            };
            let text = std::fs::read_to_string(&path).map_err(|e| CaseError::Io {
                path: bed.path.clone(),
                message: format!("particles.bed_file.path: {e}"),
            })?;
            let grains = crate::bed::read_bed_csv(&text, bed.fixed_below).map_err(|e| {
                CaseError::Invalid(vec![Invalid {
                    key: "particles.bed_file.path".into(),
                    value: bed.path.clone(),
                    allowed: format!("a bed CSV written by `saltus bed` ({e})"),
                }])
            })?;
            // Out-of-range counts are refused by the checks below, untiled.
            let tiles = if bed.tiles.iter().all(|t| (1..=MAX_BED_TILES).contains(t)) { bed.tiles } else { [1, 1] };
            let d = &case.domain;
            let periods = [d.periodic_x.map(|[a, b]| b - a), d.periodic_y.map(|[a, b]| b - a)];
            case.particles.loaded_bed = crate::bed::tile_bed(grains, tiles, periods);
        }
        let mut problems = surfaces::load_surfaces(&mut case.surfaces, origin);
        problems.extend(particles::bed_tiles_problems(&case.particles, &case.domain));
        problems.extend(validate::problems(&case));
        if !problems.is_empty() {
            return Err(CaseError::Invalid(problems));
        }
        Ok(case)
    }

    /// Reads, parses and validates a case file.
    pub fn load(path: &Path) -> Result<Case, CaseError> {
        Case::load_with_text(path).map(|(case, _)| case)
    }

    /// Reads, parses and validates a case file; returns the case and the text it was read from
    /// (attached to the run's output), with its base merged in where it `extends` one, so that
    /// the attachment is the whole case.
    pub fn load_with_text(path: &Path) -> Result<(Case, String), CaseError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CaseError::Io { path: path.display().to_string(), message: e.to_string() })?;
        let origin = path.display().to_string();
        let text = extends::resolve(&text, &origin)?.unwrap_or(text);
        Ok((Case::from_toml_str(&text, &origin)?, text))
    }

    /// Threads a `threads` key asks for: 0 means every core.
    pub fn thread_count(threads: usize) -> usize {
        match threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        }
    }

    /// The case's flow over its bed alone: every grain of the bed fixed, the released grains
    /// (the lattice) left out, no statistics, one DEM step per fluid step (nothing moves for
    /// the DEM to resolve). How a flow is developed over, or measured above, a frozen bed.
    pub fn bed_alone(&self) -> Case {
        let mut case = self.clone();
        case.particles.lattice = None;
        case.particles.loaded_bed.iter_mut().for_each(|g| g.fixed = true);
        case.statistics = None;
        case.time.dem_substeps = 1;
        case
    }

    /// The embedded default case.
    pub fn default_case() -> Case {
        Case::from_toml_str(DEFAULT_CASE, DEFAULT_CASE_ORIGIN).expect("the embedded default case is valid")
    }

    /// Every grain of the case: listed ones, generated ones in draw order, lattice, hexagonal bed,
    /// then those of the bed file.
    pub fn grains(&self) -> Vec<GrainSpec> {
        let case = self;
        let mut out = case.particles.grains.clone();
        if let Some(g) = &case.particles.generator {
            let mut rng = SplitMix64::new(g.seed);
            for _ in 0..g.count {
                let position = [0, 1, 2].map(|k| rng.uniform(g.region_min[k], g.region_max[k]));
                out.push(GrainSpec {
                    velocity: g.velocity,
                    ..GrainSpec::at_rest(g.diameter, g.density, position, false)
                });
            }
        }
        if let Some(l) = &case.particles.lattice {
            out.extend(crate::bed::lattice_grains(l));
        }
        if let Some(h) = &case.particles.hex_bed {
            out.extend(crate::bed::hex_bed_grains(h));
        }
        out.extend(case.particles.loaded_bed.iter().cloned());
        out
    }

    /// Checks every value against its allowed range, reporting all offending keys at once.
    pub fn validate(&self) -> Result<(), CaseError> {
        let problems = validate::problems(self);
        if problems.is_empty() { Ok(()) } else { Err(CaseError::Invalid(problems)) }
    }
}
