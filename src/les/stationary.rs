//! Whether a developing flow has settled: the trend of an observable (the bulk velocity) over a
//! trailing window against the scatter of its samples, which a spin-up ends on instead of a
//! fixed time.

/// The least-squares trend of a sampled observable over a window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trend {
    /// Mean over the window [the observable's unit].
    pub mean: f64,
    /// Change of the fitted line across the window [the observable's unit].
    pub change: f64,
    /// Standard error of that change, counting one independent sample per `correlation` time.
    pub change_error: f64,
    /// Standard error of the mean, from the scatter about the line, counted the same way.
    pub mean_error: f64,
}

impl Trend {
    /// Stationary: the change across the window within twice its standard error.
    pub fn stationary(&self) -> bool {
        self.change.abs() <= 2.0 * self.change_error
    }
}

/// The trend of `(t [s], value)` points (at least three, times increasing) whose samples are
/// correlated over `correlation` [s] (about h / u* for a channel's bulk velocity): the residuals'
/// variance about the fitted line, scaled from the points to the window's independent samples
/// (at least three), gives the slope's error.
pub fn trend(points: &[(f64, f64)], correlation: f64) -> Option<Trend> {
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let (mt, mv) = points.iter().fold((0.0, 0.0), |(a, b), (t, v)| (a + t / n, b + v / n));
    let (stv, stt) =
        points.iter().fold((0.0, 0.0), |(a, b), (t, v)| (a + (t - mt) * (v - mv), b + (t - mt) * (t - mt)));
    if stt <= 0.0 {
        return None;
    }
    let slope = stv / stt;
    let residual = points.iter().map(|(t, v)| (v - mv - slope * (t - mt)).powi(2)).sum::<f64>() / (n - 2.0);
    let span = points[points.len() - 1].0 - points[0].0;
    let independent = (span / correlation).max(3.0).min(n);
    let slope_error = (residual / stt * n / independent).sqrt();
    Some(Trend {
        mean: mv,
        change: slope * span,
        change_error: slope_error * span,
        mean_error: (residual / independent).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic noise in [-1, 1].
    fn noise(k: usize) -> f64 {
        ((k as f64 * 12.9898).sin() * 43758.5453).rem_euclid(1.0) * 2.0 - 1.0
    }

    #[test]
    fn a_level_series_with_noise_is_stationary_and_a_ramp_of_its_size_is_not() {
        let level: Vec<(f64, f64)> = (0..300).map(|k| (k as f64 * 0.01, 0.3 + 0.01 * noise(k))).collect();
        let t = trend(&level, 0.1).unwrap();
        assert!(t.stationary(), "{t:?}");
        assert!((t.mean - 0.3).abs() < 2e-3);
        // Uniform noise of half-width 0.01 has the standard deviation 0.01 / sqrt 3; the 2.99 s
        // window holds 29.9 independent samples of 0.1 s.
        let want = 0.01 / 3f64.sqrt() / (2.99f64 / 0.1).sqrt();
        assert!((t.mean_error / want - 1.0).abs() < 0.15, "{} against {want}", t.mean_error);
        // The same noise on a drift of 0.02 across the window (twice the noise's amplitude).
        let ramp: Vec<(f64, f64)> = level.iter().map(|&(t, v)| (t, v + 0.02 * t / 2.99)).collect();
        let r = trend(&ramp, 0.1).unwrap();
        assert!(!r.stationary() && (r.change - 0.02).abs() < 5e-3, "{r:?}");
        // An exact line has no scatter: its change is exact and never stationary.
        let line: Vec<(f64, f64)> = (0..10).map(|k| (k as f64, 2.0 * k as f64)).collect();
        let l = trend(&line, 1.0).unwrap();
        assert!((l.change - 18.0).abs() < 1e-12 && !l.stationary());
        assert!(trend(&line[..2], 1.0).is_none());
    }
}
