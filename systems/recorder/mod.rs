//! Trajectories to MCAP, at the output interval. Log time is simulated time in nanoseconds.
//!
//! Channels (all protobuf, each schema record carrying its descriptor set, so a reader needs
//! nothing but the file):
//! - `/particles`: `foxglove.SceneUpdate`, one entity whose spheres have the grains' true
//!   diameters (Foxglove's 3D panel);
//! - `/particles/cloud`: `foxglove.PointCloud` of the centres with each grain's speed and its
//!   colour on a viridis scale (rerun shows this one, as coloured points);
//! - `/particles/state`: `particlestates.ParticleStates` (the name foxglove's derive gives the
//!   type), per particle id: position [m], velocity [m/s], spin [rad/s], diameter [m], fixed;
//! - `/diagnostics` and `/diagnostics/wall_time` (see [`diagnostics`]);
//! - with a resolved flow, `/fluid/u_wall_parallel` and `/fluid/u_cross_section`:
//!   `foxglove.Grid` slices of the streamwise velocity, and each as a colour-mapped
//!   `foxglove.RawImage` (`.../image`, see [`fluid_slices`]); with `fluid.les.field_interval`,
//!   the whole field at that interval (see [`field`]).
//!
//! The file is chunked and zstd-compressed, and each chunk is written out when it fills or when
//! [`FLUSH_AFTER`] of wall time has passed since the last one, whichever comes first, so a run
//! that is killed (SIGKILL, power loss) still leaves every complete chunk readable and loses at
//! most the last few seconds of output.

mod colour;
pub mod diagnostics;
pub mod field;
mod fluid_slices;
mod messages;

pub use colour::viridis;
pub use fluid_slices::colour_top;
pub use saltus_scene::export::messages::{FlowField, ParticleState, ParticleStates};

use super::components::{Fixed, FluidReaction, ParticleId, Position, Sphere, Spin, Velocity};
use super::contacts::{ContactTally, Periodic};
use super::les_flow::LesFlow;
use super::resources::{Clock, Fault, FaultKind, FluidProperties};
use bevy_ecs::prelude::*;
use foxglove::Encode;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Bytes of uncompressed messages per chunk: small enough that a killed run loses little.
const CHUNK_SIZE: u64 = 1 << 20;

/// Wall time after which a partly filled chunk is closed and written [s]: bounds what a killed
/// run loses when frames are small or far apart. Chunk boundaries then depend on the machine's
/// speed; the messages do not.
pub const FLUSH_AFTER: std::time::Duration = std::time::Duration::from_secs(2);

type McapWriter = mcap::Writer<BufWriter<File>>;

struct Channels {
    scene: u16,
    cloud: u16,
    state: u16,
    diagnostics: u16,
    wall_time: u16,
    fluid: Option<FluidChannels>,
}

/// Slices as grids and images, and the whole field at its own interval.
struct FluidChannels {
    plane: u16,
    section: u16,
    plane_image: u16,
    section_image: u16,
    /// Rectilinear and voxel field, with `field_interval`.
    field: Option<(u16, u16)>,
}

/// What a run with a resolved flow records of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowOutput {
    /// Top of the images' and the grains' colour scale [m/s] (see [`colour_top`]).
    pub colour_top: f64,
    /// Interval of the whole field's frames [s] (`fluid.les.field_interval`), if any.
    pub field_interval: Option<f64>,
}

/// The open output file and when the next frame is due.
#[derive(Resource)]
pub struct Recorder {
    writer: Mutex<Option<McapWriter>>,
    channels: Channels,
    path: PathBuf,
    interval: f64,
    flow: Option<FlowOutput>,
    /// Frames written.
    pub frames: u32,
    /// Frames of the whole field written.
    pub field_frames: u32,
    scratch: Vec<u8>,
    /// When the last chunk was closed.
    flushed: std::time::Instant,
    /// When the run started, and the simulated and wall time of the last frame.
    began: std::time::Instant,
    last_frame: Option<(f64, std::time::Instant)>,
}

fn schema_of<T: Encode>() -> foxglove::Schema {
    T::get_schema().expect("protobuf message types carry a schema")
}

impl Recorder {
    /// Creates `path` and writes the header, schemas, channels and the case as an attachment.
    pub fn create(
        path: &Path,
        interval: f64,
        case_name: &str,
        case_text: &str,
        flow: Option<FlowOutput>,
    ) -> Result<Recorder, String> {
        let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| fail(&e))?;
        }
        let file = File::create(path).map_err(|e| fail(&e))?;
        let mut w = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .chunk_size(Some(CHUNK_SIZE))
            .profile("")
            .library(concat!("saltus ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| fail(&e))?;
        let mut channel = |topic: &str, schema: foxglove::Schema, meta: &[(&str, String)]| -> Result<u16, String> {
            let id = w.add_schema(&schema.name, &schema.encoding, &schema.data).map_err(|e| fail(&e))?;
            let meta: BTreeMap<String, String> = meta.iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
            w.add_channel(id, topic, "protobuf", &meta).map_err(|e| fail(&e))
        };
        let scale = |top: f64| {
            vec![
                ("colour_map", "viridis".to_string()),
                ("min", "0".into()),
                ("max", format!("{top:e}")),
                ("unit", "m/s".into()),
            ]
        };
        let cloud_scale = match flow {
            Some(f) => scale(f.colour_top),
            None => vec![
                ("colour_map", "viridis".to_string()),
                ("min", "0".into()),
                ("max", "the fastest grain of each frame".into()),
                ("unit", "m/s".into()),
            ],
        };
        let channels = Channels {
            scene: channel("/particles", schema_of::<foxglove::messages::SceneUpdate>(), &[])?,
            cloud: channel("/particles/cloud", schema_of::<foxglove::messages::PointCloud>(), &cloud_scale)?,
            state: channel("/particles/state", schema_of::<ParticleStates>(), &[])?,
            diagnostics: channel("/diagnostics", schema_of::<diagnostics::Diagnostics>(), &[])?,
            wall_time: channel("/diagnostics/wall_time", schema_of::<diagnostics::WallTime>(), &[])?,
            fluid: match flow {
                Some(f) => {
                    let grid = schema_of::<foxglove::messages::Grid>();
                    let image = schema_of::<foxglove::messages::RawImage>();
                    let u = [("quantity", "u".to_string()), ("unit", "m/s".into())];
                    Some(FluidChannels {
                        plane: channel("/fluid/u_wall_parallel", grid.clone(), &u)?,
                        section: channel("/fluid/u_cross_section", grid, &u)?,
                        plane_image: channel("/fluid/u_wall_parallel/image", image.clone(), &scale(f.colour_top))?,
                        section_image: channel("/fluid/u_cross_section/image", image, &scale(f.colour_top))?,
                        field: match f.field_interval {
                            Some(_) => Some((
                                channel("/fluid/field", schema_of::<FlowField>(), &[])?,
                                channel("/fluid/field/voxels", schema_of::<foxglove::messages::VoxelGrid>(), &[])?,
                            )),
                            None => None,
                        },
                    })
                }
                None => None,
            },
        };
        let mut metadata = BTreeMap::new();
        metadata.insert("case".to_string(), case_name.to_string());
        metadata.insert("saltus_version".to_string(), env!("CARGO_PKG_VERSION").to_string());
        w.write_metadata(&mcap::records::Metadata { name: "saltus".into(), metadata }).map_err(|e| fail(&e))?;
        w.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: format!("{case_name}.toml"),
            media_type: "application/toml".into(),
            data: std::borrow::Cow::Owned(case_text.as_bytes().to_vec()),
        })
        .map_err(|e| fail(&e))?;
        let now = std::time::Instant::now();
        Ok(Recorder {
            writer: Mutex::new(Some(w)),
            channels,
            path: path.to_path_buf(),
            interval,
            flow,
            frames: 0,
            field_frames: 0,
            scratch: Vec::new(),
            flushed: now,
            began: now,
            last_frame: None,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Whether a frame is due at simulated time `t` [s] (frame k is due at k * interval).
    pub fn frame_due(&self, t: f64, dt: f64) -> bool {
        frame_due(self.frames, self.interval, t, dt)
    }

    /// Whether a frame of the whole field is due (frame k at k * field_interval).
    pub fn field_due(&self, t: f64, dt: f64) -> bool {
        self.flow.and_then(|f| f.field_interval).is_some_and(|every| t + 0.5 * dt >= self.field_frames as f64 * every)
    }

    /// Whether anything is due at `t` [s].
    pub fn due(&self, t: f64, dt: f64) -> bool {
        self.frame_due(t, dt) || self.field_due(t, dt)
    }

    fn write<T: Encode>(&mut self, channel: u16, t_ns: u64, msg: &T) -> Result<(), String> {
        self.write_numbered(channel, t_ns, msg, self.frames)
    }

    fn write_numbered<T: Encode>(&mut self, channel: u16, t_ns: u64, msg: &T, sequence: u32) -> Result<(), String> {
        self.scratch.clear();
        msg.encode(&mut self.scratch).map_err(|e| format!("cannot encode a message: {e}"))?;
        let header = mcap::records::MessageHeader { channel_id: channel, sequence, log_time: t_ns, publish_time: t_ns };
        let mut guard = self.writer.lock().unwrap_or_else(|e| e.into_inner());
        let w = guard.as_mut().ok_or("the output file is already closed")?;
        w.write_to_known_channel(&header, &self.scratch)
            .map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }

    /// Closes the current chunk if it has been open longer than [`FLUSH_AFTER`].
    fn flush_if_stale(&mut self) -> Result<(), String> {
        if self.flushed.elapsed() < FLUSH_AFTER {
            return Ok(());
        }
        self.flushed = std::time::Instant::now();
        let mut guard = self.writer.lock().unwrap_or_else(|e| e.into_inner());
        let w = guard.as_mut().ok_or("the output file is already closed")?;
        w.flush().map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }

    /// Writes the summary and index and closes the file. Safe to call twice.
    pub fn finish(&mut self) -> Result<(), String> {
        let mut guard = self.writer.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(mut w) = guard.take() {
            w.finish().map_err(|e| format!("cannot finish {}: {e}", self.path.display()))?;
        }
        Ok(())
    }
}

/// Whether frame number `frames` (frame k at k * `interval` [s]) is due at `t` [s] of a step
/// `dt` [s]: for a recorder, and for ranks that gather a frame for rank 0's.
pub fn frame_due(frames: u32, interval: f64, t: f64, dt: f64) -> bool {
    t + 0.5 * dt >= frames as f64 * interval
}

type Grains<'a> =
    (&'a ParticleId, &'a Sphere, &'a Position, &'a Velocity, &'a Spin, Option<&'a Fixed>, Option<&'a FluidReaction>);

/// Writes what is due: a frame on every channel, and the whole field at its own interval.
#[allow(clippy::too_many_arguments)]
pub fn record_frame(
    clock: Res<Clock>,
    mut recorder: ResMut<Recorder>,
    mut fault: ResMut<Fault>,
    les: Option<Res<LesFlow>>,
    fluid: Option<Res<FluidProperties>>,
    periodic: Option<Res<Periodic>>,
    tally: Option<Res<ContactTally>>,
    q: Query<Grains>,
) {
    let t_ns = (clock.time * 1e9).round() as u64;
    let density = fluid.map_or(0.0, |f| f.density);
    let mut result = Ok(());
    if recorder.frame_due(clock.time, clock.dt) {
        result = write_frame(&clock, &mut recorder, les.as_deref(), density, periodic.as_deref(), tally.as_deref(), &q);
    }
    if result.is_ok() && recorder.field_due(clock.time, clock.dt) {
        result = match (recorder.channels.fluid.as_ref().and_then(|f| f.field), &les) {
            (Some((rect, voxels)), Some(les)) => {
                let n = recorder.field_frames;
                recorder.write_numbered(rect, t_ns, &field::flow_field(clock.time, &les.flow, density), n).and_then(
                    |_| recorder.write_numbered(voxels, t_ns, &field::voxel_grid(clock.time, &les.flow, density), n),
                )
            }
            _ => Ok(()),
        };
        if result.is_ok() {
            recorder.field_frames += 1;
        }
    }
    if let Err(e) = result.and_then(|_| recorder.flush_if_stale()) {
        fault.raise(FaultKind::Output(e));
    }
}

fn write_frame(
    clock: &Clock,
    recorder: &mut Recorder,
    les: Option<&LesFlow>,
    density: f64,
    periodic: Option<&Periodic>,
    tally: Option<&ContactTally>,
    q: &Query<Grains>,
) -> Result<(), String> {
    let mut grains: Vec<_> = q.iter().collect();
    grains.sort_unstable_by_key(|g| *g.0);
    let t_ns = (clock.time * 1e9).round() as u64;
    let top = match recorder.flow {
        Some(f) => f.colour_top,
        None => grains.iter().filter(|g| g.5.is_none()).map(|g| g.3.0.norm()).fold(1e-12, f64::max),
    };
    let scene = messages::scene_update(clock.time, grains.iter().map(|g| (g.2.0, g.1.diameter)));
    let cloud = messages::point_cloud(clock.time, grains.iter().map(|g| (g.2.0, g.3.0.norm())), top);
    let state = ParticleStates {
        time: clock.time,
        particles: grains
            .iter()
            .map(|g| ParticleState::new(g.0.0, g.2.0, g.3.0, g.4.0, g.1.diameter, g.5.is_some()))
            .collect(),
    };
    let moving = grains.iter().filter(|g| g.5.is_none()).map(|g| diagnostics::Grain {
        mass: g.1.mass,
        inertia: 0.1 * g.1.mass * g.1.diameter * g.1.diameter,
        volume: std::f64::consts::PI / 6.0 * g.1.diameter.powi(3),
        velocity: g.3.0,
        spin: g.4.0,
        touching: tally.map(|t| t.lowest_partner.get(g.0.0 as usize).is_some_and(|l| *l < f64::INFINITY)),
        reaction: g.6.map(|r| r.force.x),
    });
    // The fixed grains' drag in id order, as every rank count sums it; None one-way.
    let two_way = grains.iter().any(|g| g.6.is_some());
    let fixed_drag =
        two_way.then(|| grains.iter().filter(|g| g.5.is_some()).map(|g| g.6.map_or(0.0, |r| r.force.x)).sum::<f64>());
    let area = periodic.and_then(|p| Some((p.x?.1 - p.x?.0) * (p.y?.1 - p.y?.0)));
    let diag = diagnostics::diagnostics(
        clock.time,
        moving,
        tally.map(|t| (t.touching, t.deepest)),
        area,
        les.map(|l| (&l.flow, density, l.last_step)),
        fixed_drag,
    );
    let now = std::time::Instant::now();
    let wall = diagnostics::WallTime {
        time: clock.time,
        elapsed: (now - recorder.began).as_secs_f64(),
        per_simulated_second: match recorder.last_frame {
            Some((t0, w0)) if clock.time > t0 => (now - w0).as_secs_f64() / (clock.time - t0),
            _ => f64::NAN,
        },
    };
    let ch = (recorder.channels.scene, recorder.channels.cloud, recorder.channels.state);
    let (dc, wc) = (recorder.channels.diagnostics, recorder.channels.wall_time);
    recorder.write(ch.0, t_ns, &scene)?;
    recorder.write(ch.1, t_ns, &cloud)?;
    recorder.write(ch.2, t_ns, &state)?;
    recorder.write(dc, t_ns, &diag)?;
    recorder.write(wc, t_ns, &wall)?;
    if let (Some(f), Some(les), Some(out)) = (recorder.channels.fluid.as_ref(), les, recorder.flow) {
        let (plane, section, plane_image, section_image) = (f.plane, f.section, f.plane_image, f.section_image);
        let k = fluid_slices::slice_level(&les.flow, les.slice_height);
        let a = fluid_slices::wall_parallel(&les.flow, k);
        let b = fluid_slices::cross_section(&les.flow);
        let scale = (0.0, out.colour_top);
        recorder.write(plane, t_ns, &fluid_slices::grid(clock.time, &a))?;
        recorder.write(section, t_ns, &fluid_slices::grid(clock.time, &b))?;
        recorder.write(plane_image, t_ns, &fluid_slices::image(clock.time, &a, "u_wall_parallel", scale))?;
        recorder.write(section_image, t_ns, &fluid_slices::image(clock.time, &b, "u_cross_section", scale))?;
    }
    recorder.frames += 1;
    recorder.last_frame = Some((clock.time, now));
    Ok(())
}
