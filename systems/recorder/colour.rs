//! The colour scale of the flow images: viridis (van der Walt & Smith, matplotlib 1.5),
//! sampled at five stops and interpolated linearly: perceptually ordered, readable in grey.

/// Viridis at 0, 1/4, 1/2, 3/4 and 1 (sRGB, 8 bits).
const STOPS: [[f64; 3]; 5] =
    [[68.0, 1.0, 84.0], [59.0, 82.0, 139.0], [33.0, 145.0, 140.0], [94.0, 201.0, 98.0], [253.0, 231.0, 37.0]];

/// The colour of `value` on the scale from `lo` to `hi` (clamped at both ends; a non-finite
/// value is black, so a bad cell shows).
pub fn viridis(value: f64, lo: f64, hi: f64) -> [u8; 3] {
    if !value.is_finite() {
        return [0, 0, 0];
    }
    let s = if hi > lo { ((value - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.0 };
    let x = s * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let c = |i: usize| ((1.0 - f) * STOPS[k][i] + f * STOPS[k + 1][i]).round() as u8;
    [c(0), c(1), c(2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_runs_from_purple_to_yellow_with_rising_luminance_and_clamps() {
        assert_eq!(viridis(0.0, 0.0, 1.0), [68, 1, 84]);
        assert_eq!(viridis(1.0, 0.0, 1.0), [253, 231, 37]);
        assert_eq!(viridis(-5.0, 0.0, 1.0), viridis(0.0, 0.0, 1.0));
        assert_eq!(viridis(7.0, 0.0, 1.0), viridis(1.0, 0.0, 1.0));
        assert_eq!(viridis(f64::NAN, 0.0, 1.0), [0, 0, 0]);
        // Rec. 709 luminance rises monotonically along the scale.
        let lum = |c: [u8; 3]| 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64;
        let l: Vec<f64> = (0..=100).map(|i| lum(viridis(i as f64 / 100.0, 0.0, 1.0))).collect();
        assert!(l.windows(2).all(|w| w[1] >= w[0]), "{l:?}");
    }
}
