//! Fixed boundaries that are not planes: their geometry as a case gives it, the files it is read
//! from, and how the touches Rapier reports become contacts for the Hertz–Mindlin law.

mod contacts;
mod files;

pub use contacts::{SPRING_MATCH_COS, SurfaceContact, SurfaceHit, carry_springs, distinct_contacts};
pub use files::{read_heightfield_csv, read_obj};

/// A surface's shape in its own frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// Heights `heights[j][i]` [m] at x = origin[0] + i spacing[0], y = origin[1] + j spacing[1],
    /// joined into two triangles per cell.
    Heightfield { origin: [f64; 2], spacing: [f64; 2], heights: Vec<Vec<f64>> },
    /// Vertices [m] and triangles (vertex indices from 0).
    Mesh { vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]> },
    /// Half-widths [m].
    Box { half_extents: [f64; 3] },
    /// Radius [m].
    Ball { radius: f64 },
    /// Radius [m] and half its length along local z [m].
    Cylinder { radius: f64, half_height: f64 },
}

/// A placed surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    pub geometry: Geometry,
    /// Where the local origin sits [m].
    pub translation: [f64; 3],
    /// Axis-angle rotation about the local origin [rad].
    pub rotation: [f64; 3],
}

impl Surface {
    /// The first key of this surface whose value cannot make a shape, with the value and what is
    /// allowed; `None` when it can.
    pub fn problem(&self) -> Option<(&'static str, String, String)> {
        let bad = |k: &'static str, v: String, a: &str| Some((k, v, a.to_string()));
        if self.rotation.iter().any(|c| !c.is_finite()) {
            return bad("rotation", format!("{:?}", self.rotation), "three finite numbers [rad]");
        }
        let pos = |v: f64| v.is_finite() && v > 0.0;
        match &self.geometry {
            Geometry::Heightfield { origin, spacing, heights } => {
                if origin.iter().any(|c| !c.is_finite()) {
                    return bad("origin", format!("{origin:?}"), "two finite numbers [m]");
                }
                if !spacing.iter().all(|&s| pos(s)) {
                    return bad("spacing", format!("{spacing:?}"), "two finite numbers > 0 [m]");
                }
                let cols = heights.first().map_or(0, |r| r.len());
                if heights.len() < 2 || cols < 2 {
                    return bad("heights", format!("{} x {cols} samples", heights.len()), "at least 2 x 2 samples");
                }
                if let Some(j) = heights.iter().position(|r| r.len() != cols) {
                    return bad(
                        "heights",
                        format!("row {j} has {} samples", heights[j].len()),
                        &format!("{cols} in every row, as in the first"),
                    );
                }
                if let Some(h) = heights.iter().flatten().find(|h| !h.is_finite()) {
                    return bad("heights", format!("{h}"), "finite heights [m]");
                }
            }
            Geometry::Mesh { vertices, triangles } => {
                if let Some(v) = vertices.iter().find(|v| v.iter().any(|c| !c.is_finite())) {
                    return bad("vertices", format!("{v:?}"), "finite coordinates [m]");
                }
                if triangles.is_empty() {
                    return bad("triangles", "none".into(), "at least one triangle");
                }
                let n = vertices.len();
                for (k, t) in triangles.iter().enumerate() {
                    if let Some(&i) = t.iter().find(|&&i| i as usize >= n) {
                        return bad(
                            "triangles",
                            format!("triangle {k} names vertex {i}"),
                            &format!("indices from 0 to {}", n.saturating_sub(1)),
                        );
                    }
                    let [a, b, c] = t.map(|i| crate::math::vec3(vertices[i as usize]));
                    let area2 = (b - a).cross(&(c - a)).norm();
                    let size = (b - a).norm().max((c - a).norm());
                    if !(area2 > 1e-12 * size * size) {
                        return bad(
                            "triangles",
                            format!("triangle {k} {t:?} has no area"),
                            "triangles whose corners are not on one line",
                        );
                    }
                }
            }
            Geometry::Box { half_extents } => {
                if !half_extents.iter().all(|&h| pos(h)) {
                    return bad("half_extents", format!("{half_extents:?}"), "three finite numbers > 0 [m]");
                }
            }
            Geometry::Ball { radius } => {
                if !pos(*radius) {
                    return bad("radius", format!("{radius}"), "a finite number > 0 [m]");
                }
            }
            Geometry::Cylinder { radius, half_height } => {
                if !pos(*radius) {
                    return bad("radius", format!("{radius}"), "a finite number > 0 [m]");
                }
                if !pos(*half_height) {
                    return bad("half_height", format!("{half_height}"), "a finite number > 0 [m]");
                }
            }
        }
        None
    }

    /// The height [m] of a heightfield at (x, y), on its triangles, or `None` outside it or for
    /// another shape. Each cell is split along the diagonal from its (i, j) corner to its
    /// (i + 1, j + 1) corner.
    pub fn height_at(&self, x: f64, y: f64) -> Option<f64> {
        let Geometry::Heightfield { origin, spacing, heights } = &self.geometry else { return None };
        let (u, v) = ((x - origin[0]) / spacing[0], (y - origin[1]) / spacing[1]);
        let (nx, ny) = (heights[0].len() - 1, heights.len() - 1);
        if !(u >= 0.0 && v >= 0.0 && u <= nx as f64 && v <= ny as f64) {
            return None;
        }
        let (i, j) = ((u.floor() as usize).min(nx - 1), (v.floor() as usize).min(ny - 1));
        let (s, t) = (u - i as f64, v - j as f64);
        let h = |di: usize, dj: usize| heights[j + dj][i + di];
        Some(if s >= t {
            h(0, 0) + s * (h(1, 0) - h(0, 0)) + t * (h(1, 1) - h(1, 0))
        } else {
            h(0, 0) + t * (h(0, 1) - h(0, 0)) + s * (h(1, 1) - h(0, 1))
        })
    }
}
