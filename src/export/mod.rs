//! `saltus export FILE.mcap --vtk DIR`: a run's file as ParaView time series, from the file
//! alone — the grains (`grains.pvd` of `.vtp` points: diameter, velocity, spin, speed, id,
//! fixed), the flow slices (`u_wall_parallel.pvd`, `u_cross_section.pvd`) and, with
//! `fluid.les.field_interval`, the whole field (`field.pvd`): `.vtr` rectilinear grids on the
//! coordinates the file holds (the field's stretched z centres; the cross-section's uniform
//! rows, as recorded).

pub mod messages;
pub mod protobuf;
pub mod vtk;

use foxglove::Decode;
use messages::{FlowField, ParticleState, ParticleStates};
use protobuf::{double, doubles, fields, floats, messages, uint};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use vtk::{Array, Values};

/// Why an export failed: the input (exit code 2) or the output.
#[derive(Debug)]
pub enum ExportError {
    Input(String),
    Output(String),
}

impl std::fmt::Display for ExportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExportError::Input(e) | ExportError::Output(e) => f.write_str(e),
        }
    }
}

fn three(v: Vec<f64>) -> [f64; 3] {
    [v.first().copied().unwrap_or(0.0), v.get(1).copied().unwrap_or(0.0), v.get(2).copied().unwrap_or(0.0)]
}

/// A `/particles/state` message.
pub fn particle_states(b: &[u8]) -> Result<ParticleStates, String> {
    let f = fields(b)?;
    let mut particles = Vec::new();
    for m in messages(&f, 2) {
        let g = fields(m)?;
        particles.push(ParticleState {
            id: uint(&g, 1) as u32,
            position: three(doubles(&g, 2)),
            velocity: three(doubles(&g, 3)),
            spin: three(doubles(&g, 4)),
            diameter: double(&g, 5),
            fixed: uint(&g, 6) != 0,
        });
    }
    Ok(ParticleStates { time: double(&f, 1), particles })
}

/// A `/fluid/field` message.
pub fn flow_field(b: &[u8]) -> Result<FlowField, String> {
    let f = fields(b)?;
    let field = FlowField {
        time: double(&f, 1),
        x: doubles(&f, 2),
        y: doubles(&f, 3),
        z: doubles(&f, 4),
        u: floats(&f, 5),
        v: floats(&f, 6),
        w: floats(&f, 7),
        p: floats(&f, 8),
    };
    let n = field.x.len() * field.y.len() * field.z.len();
    if [&field.u, &field.v, &field.w, &field.p].iter().any(|a| a.len() != n) {
        return Err(format!("a field of {n} cells with arrays of other lengths"));
    }
    Ok(field)
}

/// Rotates `v` by the unit quaternion `q` = (x, y, z, w).
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let (u, s) = ([q[0], q[1], q[2]], q[3]);
    let cross =
        |a: [f64; 3], b: [f64; 3]| [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    let uv = cross(u, v);
    let uuv = cross(u, uv);
    [0, 1, 2].map(|k| v[k] + 2.0 * (s * uv[k] + uuv[k]))
}

/// A `foxglove.Grid` slice as coordinates along x, y, z [m] and its values, x fastest. (Its
/// time is the message's log time.)
fn slice(b: &[u8]) -> Result<([Vec<f64>; 3], Vec<f32>), String> {
    let g = foxglove::messages::Grid::decode(b).map_err(|e| format!("a slice that does not decode: {e}"))?;
    let pose = g.pose.unwrap_or_default();
    let o = pose.position.unwrap_or_default();
    let q = pose.orientation.map_or([0.0, 0.0, 0.0, 1.0], |q| [q.x, q.y, q.z, q.w]);
    let cell = g.cell_size.unwrap_or_default();
    let columns = g.column_count as usize;
    let stride = g.cell_stride.max(4) as usize;
    let values: Vec<f32> =
        g.data.chunks_exact(stride).map(|c| f32::from_le_bytes(c[..4].try_into().expect("four bytes"))).collect();
    let rows = values.len().checked_div(columns).unwrap_or(0);
    let (ex, ey) = (rotate(q, [1.0, 0.0, 0.0]), rotate(q, [0.0, 1.0, 0.0]));
    let axis = |e: [f64; 3]| (0..3).find(|&a| e[a].abs() > 0.5).unwrap_or(0);
    let (ac, ar) = (axis(ex), axis(ey));
    if ac >= ar {
        return Err("a slice whose columns do not run along a lower axis than its rows".into());
    }
    let origin = [o.x, o.y, o.z];
    let coords = [0, 1, 2].map(|a| {
        if a == ac {
            (0..columns).map(|i| origin[a] + (i as f64 + 0.5) * cell.x * ex[a].signum()).collect()
        } else if a == ar {
            (0..rows).map(|r| origin[a] + (r as f64 + 0.5) * cell.y * ey[a].signum()).collect()
        } else {
            vec![origin[a]]
        }
    });
    Ok((coords, values))
}

/// What an export wrote: the files of each series and its collection.
#[derive(Debug, Default)]
pub struct Exported {
    pub series: BTreeMap<String, (PathBuf, usize)>,
}

/// Writes the ParaView series of the MCAP file `input` into `dir`.
pub fn export_vtk(input: &Path, dir: &Path) -> Result<Exported, ExportError> {
    let bytes = std::fs::read(input).map_err(|e| ExportError::Input(format!("{}: {e}", input.display())))?;
    let not_mcap =
        |e: &dyn std::fmt::Display| ExportError::Input(format!("{}: not a readable MCAP file ({e})", input.display()));
    std::fs::create_dir_all(dir).map_err(|e| ExportError::Output(format!("{}: {e}", dir.display())))?;
    let mut steps: BTreeMap<&'static str, Vec<(f64, String)>> = BTreeMap::new();
    let write = |name: String, text: String| {
        std::fs::write(dir.join(&name), text)
            .map_err(|e| ExportError::Output(format!("{}: {e}", dir.join(&name).display())))
    };
    let stream = mcap::MessageStream::new(&bytes).map_err(|e| not_mcap(&e))?;
    for message in stream {
        let m = message.map_err(|e| not_mcap(&e))?;
        let topic = m.channel.topic.as_str();
        let bad = |e: String| ExportError::Input(format!("{}: {topic}: {e}", input.display()));
        match topic {
            "/particles/state" => {
                let ParticleStates { time: t, particles: grains } = particle_states(&m.data).map_err(bad)?;
                let list = steps.entry("grains").or_default();
                let name = format!("grains_{:06}.vtp", list.len());
                let flat = |f: fn(&ParticleState) -> [f64; 3]| grains.iter().flat_map(f).collect::<Vec<f64>>();
                let centres = flat(|g| g.position);
                let velocity = flat(|g| g.velocity);
                let spin = flat(|g| g.spin);
                let diameter: Vec<f64> = grains.iter().map(|g| g.diameter).collect();
                let speed: Vec<f64> =
                    velocity.chunks(3).map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()).collect();
                let id: Vec<u32> = grains.iter().map(|g| g.id).collect();
                let fixed: Vec<u8> = grains.iter().map(|g| g.fixed as u8).collect();
                let arrays = [
                    Array { name: "diameter", components: 1, values: Values::F64(&diameter) },
                    Array { name: "velocity", components: 3, values: Values::F64(&velocity) },
                    Array { name: "spin", components: 3, values: Values::F64(&spin) },
                    Array { name: "speed", components: 1, values: Values::F64(&speed) },
                    Array { name: "id", components: 1, values: Values::U32(&id) },
                    Array { name: "fixed", components: 1, values: Values::U8(&fixed) },
                ];
                write(name.clone(), vtk::poly_data(&centres, &arrays))?;
                list.push((t, name));
            }
            "/fluid/u_wall_parallel" | "/fluid/u_cross_section" => {
                let series = if topic.ends_with("parallel") { "u_wall_parallel" } else { "u_cross_section" };
                let ([x, y, z], u) = slice(&m.data).map_err(bad)?;
                let t = m.log_time as f64 * 1e-9;
                let list = steps.entry(series).or_default();
                let name = format!("{series}_{:06}.vtr", list.len());
                write(
                    name.clone(),
                    vtk::rectilinear(&x, &y, &z, &[Array { name: "u", components: 1, values: Values::F32(&u) }]),
                )?;
                list.push((t, name));
            }
            "/fluid/field" => {
                let f = flow_field(&m.data).map_err(bad)?;
                let list = steps.entry("field").or_default();
                let name = format!("field_{:06}.vtr", list.len());
                let velocity: Vec<f32> = (0..f.u.len()).flat_map(|c| [f.u[c], f.v[c], f.w[c]]).collect();
                let arrays = [
                    Array { name: "velocity", components: 3, values: Values::F32(&velocity) },
                    Array { name: "p", components: 1, values: Values::F32(&f.p) },
                ];
                write(name.clone(), vtk::rectilinear(&f.x, &f.y, &f.z, &arrays))?;
                list.push((f.time, name));
            }
            _ => {}
        }
    }
    let mut out = Exported::default();
    for (series, list) in steps {
        let pvd = format!("{series}.pvd");
        write(pvd.clone(), vtk::collection(&list))?;
        out.series.insert(series.to_string(), (dir.join(pvd), list.len()));
    }
    if out.series.is_empty() {
        return Err(ExportError::Input(format!(
            "{}: no saltus frames (no /particles/state or /fluid channels)",
            input.display()
        )));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use foxglove::Encode;

    #[test]
    fn saltus_messages_read_back_equal_to_what_foxgloves_encoder_wrote() {
        let states = ParticleStates {
            time: 0.125,
            particles: vec![
                ParticleState {
                    id: 3,
                    position: [1e-3, -2.5e-4, 0.0],
                    velocity: [0.1, 0.0, -1e-9],
                    spin: [0.0, 5.0, 0.0],
                    diameter: 5e-4,
                    fixed: false,
                },
                ParticleState {
                    id: 0,
                    position: [0.0; 3],
                    velocity: [0.0; 3],
                    spin: [0.0; 3],
                    diameter: 1e-3,
                    fixed: true,
                },
            ],
        };
        let mut b = Vec::new();
        states.encode(&mut b).unwrap();
        assert_eq!(particle_states(&b).unwrap(), states);
        let field = FlowField {
            time: 2.0,
            x: vec![0.5, 1.5],
            y: vec![1.0],
            z: vec![0.1, 0.30000000000000004],
            u: vec![1.0, -2.0, 3.5, 0.0],
            v: vec![0.0; 4],
            w: vec![f32::MIN_POSITIVE, 0.0, 0.0, 1.0],
            p: vec![-1.0, 2.0, 3.0, 4.0],
        };
        let mut b = Vec::new();
        field.encode(&mut b).unwrap();
        assert_eq!(flow_field(&b).unwrap(), field);
        assert!(flow_field(&b[..b.len() - 3]).is_err());
    }
}
