//! Comparison of a channel run's mean profile with the direct simulation of Moser, Kim &
//! Mansour (1999, Phys. Fluids 11:943) at Re_tau = 178 (anchors section 5), and a plot of both.

use std::fmt::Write as _;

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

/// An SVG of U+ against log y+: the run as a line, MKM as points.
pub fn plot_svg(title: &str, profile: &[(f64, f64)]) -> String {
    let (w, h, m) = (640.0, 440.0, 60.0);
    let (x0, x1) = (0.5f64.ln(), 300.0f64.ln());
    let (y0, y1) = (0.0, 22.0);
    let px = |yp: f64| m + (yp.max(0.5).ln() - x0) / (x1 - x0) * (w - 1.5 * m);
    let py = |u: f64| h - m - (u - y0) / (y1 - y0) * (h - 1.8 * m);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"##
    );
    let _ = writeln!(
        s,
        r##"<rect width="100%" height="100%" fill="white"/><text x="{m}" y="24" font-size="14">{title}</text>"##
    );
    for d in [1.0, 10.0, 100.0] {
        let _ = writeln!(
            s,
            r##"<line x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="#ddd"/><text x="{0}" y="{3}" text-anchor="middle">{d}</text>"##,
            px(d),
            py(y0),
            py(y1),
            py(y0) + 16.0
        );
    }
    for u in [0.0, 5.0, 10.0, 15.0, 20.0] {
        let _ = writeln!(
            s,
            r##"<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="#ddd"/><text x="{3}" y="{4}" text-anchor="end">{u}</text>"##,
            px(0.5),
            py(u),
            px(300.0),
            px(0.5) - 6.0,
            py(u) + 4.0
        );
    }
    let _ = writeln!(
        s,
        r##"<text x="{}" y="{}" text-anchor="middle">y+</text><text x="16" y="{}" transform="rotate(-90 16 {})">U+</text>"##,
        w / 2.0,
        h - 14.0,
        h / 2.0,
        h / 2.0
    );
    let points: Vec<String> =
        profile.iter().filter(|p| p.0 <= 300.0).map(|(y, u)| format!("{:.1},{:.1}", px(*y), py(*u))).collect();
    let _ = writeln!(s, r##"<polyline fill="none" stroke="#1f77b4" stroke-width="2" points="{}"/>"##, points.join(" "));
    for (y, u) in MKM_U_PLUS {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.1}" cy="{:.1}" r="4" fill="none" stroke="#d62728" stroke-width="1.5"/>"##,
            px(y),
            py(u)
        );
    }
    let _ = writeln!(
        s,
        r##"<text x="{}" y="{}" fill="#1f77b4">saltus</text><text x="{}" y="{}" fill="#d62728">MKM 1999, Re_tau 178</text>"##,
        w - 2.8 * m,
        h - 2.2 * m,
        w - 2.8 * m,
        h - 2.2 * m + 16.0
    );
    s.push_str("</svg>\n");
    s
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
