//! Save and load of a developed flow field, so that saltation runs start from developed
//! turbulence without re-spinning it. Little-endian binary: a magic line, the cell counts, the
//! z faces, x and y spacings and the time, then u, v, w and the kinematic pressure.

use super::grid::Grid;
use super::projection::Velocity;
use std::io::{Read, Write};

const MAGIC: &[u8; 16] = b"saltus-les-v1\n\0\0";

/// A saved field.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub grid: Grid,
    /// Time of the field [s].
    pub time: f64,
    pub vel: Velocity,
    /// Kinematic pressure [m^2/s^2].
    pub pressure: Vec<f64>,
}

fn put(out: &mut Vec<u8>, values: &[f64]) {
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// Writes `snap` to `path`.
pub fn save(path: &std::path::Path, snap: &Snapshot) -> std::io::Result<()> {
    let g = &snap.grid;
    let mut out = Vec::with_capacity(8 * (4 * g.cells() + g.plane() + g.n[2] + 16));
    out.extend_from_slice(MAGIC);
    for n in g.n {
        out.extend_from_slice(&(n as u64).to_le_bytes());
    }
    put(&mut out, &[g.dx, g.dy, snap.time]);
    put(&mut out, &g.z_faces);
    put(&mut out, &snap.vel.u);
    put(&mut out, &snap.vel.v);
    put(&mut out, &snap.vel.w);
    put(&mut out, &snap.pressure);
    let mut f = std::fs::File::create(path)?;
    f.write_all(&out)?;
    f.sync_all()
}

/// Reads a field written by [`save`].
pub fn load(path: &std::path::Path) -> Result<Snapshot, String> {
    let mut bytes = Vec::new();
    std::fs::File::open(path).and_then(|mut f| f.read_to_end(&mut bytes)).map_err(|e| e.to_string())?;
    if bytes.len() < 40 || &bytes[..16] != MAGIC {
        return Err("not a field saved by saltus (fluid.les.save)".into());
    }
    let mut at = 16;
    let next_u64 = |at: &mut usize| {
        let v = u64::from_le_bytes(bytes[*at..*at + 8].try_into().unwrap());
        *at += 8;
        v
    };
    let n = [next_u64(&mut at) as usize, next_u64(&mut at) as usize, next_u64(&mut at) as usize];
    let plane = n[0].saturating_mul(n[1]);
    let cells = plane.saturating_mul(n[2]);
    let count = 3 + (n[2] + 1) + 3 * cells + plane + cells;
    if bytes.len() != at + 8 * count {
        return Err(format!("truncated or corrupt: {} bytes for a {n:?} grid", bytes.len()));
    }
    let values: Vec<f64> = bytes[at..].chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    let mut rest = &values[..];
    let mut take = |k: usize| {
        let (head, tail) = rest.split_at(k);
        rest = tail;
        head.to_vec()
    };
    let head = take(3);
    let grid = Grid { n, dx: head[0], dy: head[1], z_faces: take(n[2] + 1) };
    let vel = Velocity { u: take(cells), v: take(cells), w: take(plane * (n[2] + 1)) };
    Ok(Snapshot { grid, time: head[2], vel, pressure: take(cells) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saved_field_loads_bit_exact() {
        let grid = Grid::channel([4, 3, 5], [0.4, 0.3, 0.1], 1.1);
        let mut rng = crate::rng::SplitMix64::new(5);
        let mut vel = Velocity::zeros(&grid);
        for x in vel.u.iter_mut().chain(vel.v.iter_mut()).chain(vel.w.iter_mut()) {
            *x = rng.uniform(-1.0, 1.0);
        }
        let pressure = (0..grid.cells()).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let snap = Snapshot { grid, time: 12.5, vel, pressure };
        let path = std::env::temp_dir().join(format!("saltus-restart-{}.bin", std::process::id()));
        save(&path, &snap).unwrap();
        let back = load(&path).unwrap();
        std::fs::remove_file(&path).ok();
        assert_eq!(back, snap);
    }
}
