//! Comparison of a channel run's mean profile with the direct simulation of Moser, Kim &
//! Mansour (1999, Phys. Fluids 11:943) at Re_tau = 178 (anchors section 5).

/// MKM mean velocity: (y+, U+).
pub const MKM_U_PLUS: [(f64, f64); 11] = [
    (1.0, 0.997),
    (2.0, 1.985),
    (5.0, 4.81),
    (10.0, 8.52),
    (15.0, 10.86),
    (20.0, 12.29),
    (30.0, 13.87),
    (50.0, 15.31),
    (100.0, 17.15),
    (150.0, 18.13),
    (178.0, 18.30),
];
/// MKM skin friction `2 / U_b+^2` with U_b+ = 15.68.
pub const MKM_SKIN_FRICTION: f64 = 8.14e-3;

/// One row of the comparison.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub y_plus: f64,
    pub reference: f64,
    /// Ours, interpolated linearly in y+ between cell centres (None outside the resolved range).
    pub ours: Option<f64>,
}

impl Row {
    pub fn relative_error(&self) -> Option<f64> {
        self.ours.map(|u| u / self.reference - 1.0)
    }
}

/// `profile`: (y+, U+) at the cell centres, increasing in y+.
pub fn compare(profile: &[(f64, f64)]) -> Vec<Row> {
    MKM_U_PLUS
        .iter()
        .map(|&(y, r)| {
            let ours = if y < profile[0].0 {
                // Below the first centre: the sublayer's linear profile through the wall.
                Some(profile[0].1 * y / profile[0].0)
            } else {
                // Linear in y+: exact in the sublayer, and the centres are close enough in the
                // log layer (interpolating in ln y+ overshoots by 7 % at y+ = 1).
                profile.windows(2).find(|w| w[0].0 <= y && y <= w[1].0).map(|w| {
                    let f = (y - w[0].0) / (w[1].0 - w[0].0);
                    w[0].1 + f * (w[1].1 - w[0].1)
                })
            };
            Row { y_plus: y, reference: r, ours }
        })
        .collect()
}

/// Reads the wall-unit profile `(z+, U+)` and the header's C_f from a profile CSV written by
/// [`crate::les::statistics::MeanProfiles::csv`]; `closed` folds the two halves together.
pub fn read_profile_csv(text: &str, closed: bool) -> Result<(Vec<(f64, f64)>, f64), String> {
    let cf = text
        .lines()
        .find_map(|l| l.split("C_f = ").nth(1))
        .and_then(|r| r.split(',').next())
        .and_then(|v| v.trim().parse::<f64>().ok())
        .ok_or("no C_f in the header")?;
    let rows: Vec<(f64, f64)> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("z_m"))
        .map(|l| {
            let c: Vec<f64> = l.split(',').filter_map(|v| v.parse().ok()).collect();
            if c.len() < 4 { Err(format!("short row: {l}")) } else { Ok((c[1], c[3])) }
        })
        .collect::<Result<_, _>>()?;
    if rows.is_empty() {
        return Err("no rows".into());
    }
    let n = rows.len();
    let profile =
        if closed { (0..n / 2).map(|k| (rows[k].0, 0.5 * (rows[k].1 + rows[n - 1 - k].1))).collect() } else { rows };
    Ok((profile, cf))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparison_of_the_reference_with_itself_has_no_error() {
        let rows = compare(&MKM_U_PLUS);
        for r in rows {
            assert!(r.relative_error().unwrap().abs() < 1e-12, "{r:?}");
        }
    }
}
