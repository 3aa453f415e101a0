//! The two file formats a surface can come from: a heightfield as CSV and a mesh as OBJ.

/// Heights [m] from CSV text: one line per row of constant y (the first line the smallest y),
/// values separated by commas; blank lines and lines starting with `#` are skipped.
pub fn read_heightfield_csv(text: &str) -> Result<Vec<Vec<f64>>, String> {
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let row = line
            .split(',')
            .map(|v| v.trim().parse::<f64>().map_err(|_| format!("line {}: {:?} is not a number", n + 1, v.trim())))
            .collect::<Result<Vec<_>, _>>()?;
        rows.push(row);
    }
    if rows.is_empty() {
        return Err("no rows of heights".into());
    }
    Ok(rows)
}

/// Vertices [m] and triangles from Wavefront OBJ text: `v x y z` and `f a b c ...` lines
/// (indices from 1, negative ones counted from the end, `a/b/c` forms taken by their first
/// number; a face of more than three corners is split into a fan). Other lines are skipped.
pub fn read_obj(text: &str) -> Result<(Vec<[f64; 3]>, Vec<[u32; 3]>), String> {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let at = |what: &str| format!("line {}: {what}", n + 1);
        match words.next() {
            Some("v") => {
                let c: Vec<f64> = words
                    .take(3)
                    .map(|w| w.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| at("a vertex coordinate is not a number"))?;
                if c.len() != 3 {
                    return Err(at("a vertex needs three coordinates"));
                }
                vertices.push([c[0], c[1], c[2]]);
            }
            Some("f") => {
                let mut corners = Vec::new();
                for w in words {
                    let first = w.split('/').next().unwrap_or("");
                    let i: i64 = first.parse().map_err(|_| at(&format!("face index {w:?} is not a number")))?;
                    let k = if i > 0 { i - 1 } else { vertices.len() as i64 + i };
                    if i == 0 || k < 0 || k >= vertices.len() as i64 {
                        return Err(at(&format!("face index {i} names no vertex defined before it")));
                    }
                    corners.push(k as u32);
                }
                if corners.len() < 3 {
                    return Err(at("a face needs three corners or more"));
                }
                for k in 1..corners.len() - 1 {
                    triangles.push([corners[0], corners[k], corners[k + 1]]);
                }
            }
            _ => {}
        }
    }
    if triangles.is_empty() {
        return Err("no faces".into());
    }
    Ok((vertices, triangles))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_heightfield_csv_reads_rows_in_order_and_names_a_bad_value() {
        let h = read_heightfield_csv("# z [m]\n0, 1e-3\n\n2e-3,3e-3\n").unwrap();
        assert_eq!(h, vec![vec![0.0, 1e-3], vec![2e-3, 3e-3]]);
        let e = read_heightfield_csv("0,1\n0,x\n").unwrap_err();
        assert!(e.contains("line 2") && e.contains("\"x\""), "{e}");
    }

    #[test]
    fn an_obj_quad_becomes_two_triangles_and_slash_forms_and_negative_indices_read() {
        let (v, t) = read_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1/1 2//2 3 -1\n").unwrap();
        assert_eq!(v.len(), 4);
        assert_eq!(t, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(read_obj("v 0 0 0\nf 1 2 3\n").unwrap_err().contains("line 2"));
    }
}
