//! Trajectories to MCAP, at the output interval. Log time is simulated time in nanoseconds.
//!
//! Channels (all protobuf, each schema record carrying its descriptor set, so a reader needs
//! nothing but the file):
//! - `/particles`: `foxglove.SceneUpdate`, one entity whose spheres have the grains' true
//!   diameters (Foxglove's 3D panel);
//! - `/particles/cloud`: `foxglove.PointCloud` of the centres (rerun shows this one);
//! - `/particles/state`: `particlestates.ParticleStates` (the name foxglove's derive gives the
//!   type), per particle id: position [m], velocity [m/s],
//!   spin [rad/s];
//! - with a resolved flow, `/fluid/u_wall_parallel` and `/fluid/u_cross_section`:
//!   `foxglove.Grid` slices of the streamwise velocity (see [`fluid_slices`]).
//!
//! The file is chunked and zstd-compressed, and each chunk is written out when it fills or when
//! [`FLUSH_AFTER`] of wall time has passed since the last one, whichever comes first, so a run
//! that is killed (SIGKILL, power loss) still leaves every complete chunk readable and loses at
//! most the last few seconds of output.

mod fluid_slices;
mod messages;

pub use messages::{ParticleState, ParticleStates};

use super::components::{ParticleId, Position, Sphere, Spin, Velocity};
use super::les_flow::LesFlow;
use super::resources::{Clock, Fault, FaultKind};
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
    /// Wall-parallel and cross-stream slices, when the case has a resolved flow.
    fluid: Option<(u16, u16)>,
}

/// The open output file and when the next frame is due.
#[derive(Resource)]
pub struct Recorder {
    writer: Mutex<Option<McapWriter>>,
    channels: Channels,
    path: PathBuf,
    interval: f64,
    /// Frames written.
    pub frames: u32,
    scratch: Vec<u8>,
    /// When the last chunk was closed.
    flushed: std::time::Instant,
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
        fluid_slices: bool,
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
        let mut channel = |topic: &str, schema: foxglove::Schema| -> Result<u16, String> {
            let id = w.add_schema(&schema.name, &schema.encoding, &schema.data).map_err(|e| fail(&e))?;
            w.add_channel(id, topic, "protobuf", &BTreeMap::new()).map_err(|e| fail(&e))
        };
        let channels = Channels {
            scene: channel("/particles", schema_of::<foxglove::messages::SceneUpdate>())?,
            cloud: channel("/particles/cloud", schema_of::<foxglove::messages::PointCloud>())?,
            state: channel("/particles/state", schema_of::<ParticleStates>())?,
            fluid: if fluid_slices {
                let grid = schema_of::<foxglove::messages::Grid>();
                Some((channel("/fluid/u_wall_parallel", grid.clone())?, channel("/fluid/u_cross_section", grid)?))
            } else {
                None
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
        Ok(Recorder {
            writer: Mutex::new(Some(w)),
            channels,
            path: path.to_path_buf(),
            interval,
            frames: 0,
            scratch: Vec::new(),
            flushed: std::time::Instant::now(),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Whether a frame is due at simulated time `t` [s] (frame k is due at k * interval).
    pub fn due(&self, t: f64, dt: f64) -> bool {
        t + 0.5 * dt >= self.frames as f64 * self.interval
    }

    fn write<T: Encode>(&mut self, channel: u16, t_ns: u64, msg: &T) -> Result<(), String> {
        self.scratch.clear();
        msg.encode(&mut self.scratch).map_err(|e| format!("cannot encode a message: {e}"))?;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.frames,
            log_time: t_ns,
            publish_time: t_ns,
        };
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

/// Writes one frame on every channel.
pub fn record_frame(
    clock: Res<Clock>,
    mut recorder: ResMut<Recorder>,
    mut fault: ResMut<Fault>,
    les: Option<Res<LesFlow>>,
    q: Query<(&ParticleId, &Sphere, &Position, &Velocity, &Spin)>,
) {
    let mut grains: Vec<_> = q.iter().collect();
    grains.sort_unstable_by_key(|g| *g.0);
    let t_ns = (clock.time * 1e9).round() as u64;
    let scene = messages::scene_update(clock.time, grains.iter().map(|g| (g.2.0, g.1.diameter)));
    let cloud = messages::point_cloud(clock.time, grains.iter().map(|g| g.2.0));
    let state = ParticleStates {
        time: clock.time,
        particles: grains.iter().map(|g| ParticleState::new(g.0.0, g.2.0, g.3.0, g.4.0)).collect(),
    };
    let ch = (recorder.channels.scene, recorder.channels.cloud, recorder.channels.state);
    let result = recorder
        .write(ch.0, t_ns, &scene)
        .and_then(|_| recorder.write(ch.1, t_ns, &cloud))
        .and_then(|_| recorder.write(ch.2, t_ns, &state))
        .and_then(|_| match (recorder.channels.fluid, &les) {
            (Some((plane, section)), Some(les)) => {
                let k = fluid_slices::slice_level(&les.flow, les.slice_height);
                recorder
                    .write(plane, t_ns, &fluid_slices::wall_parallel(clock.time, &les.flow, k))
                    .and_then(|_| recorder.write(section, t_ns, &fluid_slices::cross_section(clock.time, &les.flow)))
            }
            _ => Ok(()),
        })
        .and_then(|_| recorder.flush_if_stale());
    match result {
        Ok(()) => recorder.frames += 1,
        Err(e) => fault.raise(FaultKind::Output(e)),
    }
}
