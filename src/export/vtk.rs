//! VTK's XML formats, written as ASCII: PolyData (`.vtp`) for the grains, RectilinearGrid
//! (`.vtr`) for the flow on its own (stretched) coordinates, and the ParaView collection
//! (`.pvd`) that makes each series a time series. Numbers are written in Rust's shortest form
//! that reads back to the same bits.

use std::fmt::Write as _;

/// One named array of point data: `components` numbers a point.
pub struct Array<'a> {
    pub name: &'a str,
    pub components: usize,
    pub values: Values<'a>,
}

pub enum Values<'a> {
    F64(&'a [f64]),
    F32(&'a [f32]),
    U32(&'a [u32]),
    U8(&'a [u8]),
}

fn data_array(out: &mut String, a: &Array) {
    let (ty, text): (&str, String) = match &a.values {
        Values::F64(v) => ("Float64", join(v.iter())),
        Values::F32(v) => ("Float32", join(v.iter())),
        Values::U32(v) => ("UInt32", join(v.iter())),
        Values::U8(v) => ("UInt8", join(v.iter())),
    };
    let _ = writeln!(
        out,
        "        <DataArray type=\"{ty}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">{text}</DataArray>",
        a.name, a.components
    );
}

fn join<T: std::fmt::Display>(v: impl Iterator<Item = T>) -> String {
    let mut s = String::new();
    for (k, x) in v.enumerate() {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{x}");
    }
    s
}

/// Points at `centres` [m] (x, y, z of each) with `arrays` of point data, as vertices.
pub fn poly_data(centres: &[f64], arrays: &[Array]) -> String {
    let n = centres.len() / 3;
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <PolyData>\n",
    );
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    s.push_str("      <PointData>\n");
    for a in arrays {
        data_array(&mut s, a);
    }
    s.push_str("      </PointData>\n      <Points>\n");
    data_array(&mut s, &Array { name: "Points", components: 3, values: Values::F64(centres) });
    s.push_str("      </Points>\n      <Verts>\n");
    let _ = writeln!(
        s,
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">{}</DataArray>",
        join(0..n)
    );
    let _ =
        writeln!(s, "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">{}</DataArray>", join(1..=n));
    s.push_str("      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}

/// A rectilinear grid of points at `x`, `y`, `z` [m] (x fastest in the arrays).
pub fn rectilinear(x: &[f64], y: &[f64], z: &[f64], arrays: &[Array]) -> String {
    let extent = format!("0 {} 0 {} 0 {}", x.len().max(1) - 1, y.len().max(1) - 1, z.len().max(1) - 1);
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n",
    );
    let _ =
        writeln!(s, "  <RectilinearGrid WholeExtent=\"{extent}\">\n    <Piece Extent=\"{extent}\">\n      <PointData>");
    for a in arrays {
        data_array(&mut s, a);
    }
    s.push_str("      </PointData>\n      <Coordinates>\n");
    for (name, c) in [("x", x), ("y", y), ("z", z)] {
        data_array(&mut s, &Array { name, components: 1, values: Values::F64(c) });
    }
    s.push_str("      </Coordinates>\n    </Piece>\n  </RectilinearGrid>\n</VTKFile>\n");
    s
}

/// The ParaView collection of `(time [s], file)` pairs.
pub fn collection(steps: &[(f64, String)]) -> String {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
    for (t, f) in steps {
        let _ = writeln!(s, "    <DataSet timestep=\"{t}\" part=\"0\" file=\"{f}\"/>");
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poly_data_lists_each_point_as_a_vertex_with_its_data() {
        let s = poly_data(
            &[0.0, 1.0, 2.0, 0.1, 0.2, 0.30000000000000004],
            &[Array { name: "id", components: 1, values: Values::U32(&[7, 9]) }],
        );
        assert!(s.contains("NumberOfPoints=\"2\" NumberOfVerts=\"2\""));
        assert!(s.contains("Name=\"id\" NumberOfComponents=\"1\" format=\"ascii\">7 9<"));
        assert!(s.contains(">0 1 2 0.1 0.2 0.30000000000000004<"), "shortest round-trip numbers");
        assert!(s.contains("Name=\"offsets\" format=\"ascii\">1 2<"));
    }

    #[test]
    fn rectilinear_extent_counts_points_along_each_axis() {
        let s = rectilinear(&[0.5, 1.5, 2.5], &[1.0], &[0.1, 0.3], &[]);
        assert!(s.contains("WholeExtent=\"0 2 0 0 0 1\""), "{s}");
        assert_eq!(collection(&[(0.5, "a.vtr".into())]).matches("<DataSet").count(), 1);
    }
}
