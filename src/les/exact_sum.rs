//! Sums whose result does not depend on the order of their terms: each term is rounded once to
//! a fixed point of 2^-80 and added as an integer, so that a reduction over ranks (each rank's
//! partial sum, merged in any order) gives the same bits as the one-process sum over the whole
//! field. The range is what an i128 holds at that scale: terms below 2^46 (7e13) in size and
//! sums below 2^47, far beyond the velocities times heights [m^2/s] summed here; a term's bits
//! below 2^-80 (8e-25) are dropped.

/// The fixed point's unit, 2^80, and the largest term taken, 2^46.
const SCALE: f64 = (1u128 << 80) as f64;
const LARGEST: f64 = (1u64 << 46) as f64;

/// A running sum in fixed point; NaN once a term was not finite.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ExactSum {
    acc: i128,
    non_finite: bool,
}

impl ExactSum {
    /// Adds one term.
    #[inline]
    pub fn add(&mut self, x: f64) {
        if !x.is_finite() || x.abs() >= LARGEST {
            self.non_finite = true;
            return;
        }
        self.acc = self.acc.wrapping_add((x * SCALE).round() as i128);
    }

    /// Adds another partial sum.
    pub fn merge(&mut self, other: ExactSum) {
        self.acc = self.acc.wrapping_add(other.acc);
        self.non_finite |= other.non_finite;
    }

    /// The sum (NaN if a term was not finite or out of range).
    pub fn value(&self) -> f64 {
        if self.non_finite { f64::NAN } else { self.acc as f64 / SCALE }
    }

    /// The sum as two words and a flag, for a message.
    pub fn to_words(&self) -> [u64; 3] {
        [self.acc as u64, (self.acc >> 64) as u64, u64::from(self.non_finite)]
    }

    /// The sum of [`Self::to_words`].
    pub fn from_words(w: [u64; 3]) -> Self {
        ExactSum { acc: (w[0] as u128 | (w[1] as u128) << 64) as i128, non_finite: w[2] != 0 }
    }
}

/// Writes each sum times `scale` into `out` and empties the sums (an interval's impulse sums
/// into its source, `scale` one over the interval [1/s]).
pub fn drain_scaled(sums: &mut [ExactSum], scale: f64, out: &mut [f64]) {
    for (a, b) in out.iter_mut().zip(sums.iter_mut()) {
        *a = b.value() * scale;
        *b = ExactSum::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    #[test]
    fn any_order_and_any_split_give_the_same_bits_within_1e_minus_15_of_the_sum() {
        let mut rng = SplitMix64::new(3);
        let terms: Vec<f64> =
            (0..10_000).map(|_| rng.uniform(-1.0, 1.0) * 10f64.powi((rng.uniform(-6.0, 2.0)) as i32)).collect();
        let mut forward = ExactSum::default();
        terms.iter().for_each(|&x| forward.add(x));
        let mut backward = ExactSum::default();
        terms.iter().rev().for_each(|&x| backward.add(x));
        // Three partial sums merged in another order.
        let parts: Vec<ExactSum> = terms
            .chunks(3_333)
            .map(|c| {
                let mut s = ExactSum::default();
                c.iter().for_each(|&x| s.add(x));
                s
            })
            .collect();
        let mut merged = ExactSum::default();
        for p in parts.iter().rev() {
            merged.merge(ExactSum::from_words(p.to_words()));
        }
        assert_eq!(forward.value().to_bits(), backward.value().to_bits());
        assert_eq!(forward.value().to_bits(), merged.value().to_bits());
        let naive: f64 = terms.iter().sum();
        let scale: f64 = terms.iter().map(|x| x.abs()).sum();
        assert!((forward.value() - naive).abs() < 1e-15 * scale, "{} vs {naive}", forward.value());
        // Plain f64 sums in the two orders differ in their last bits: the test can tell.
        let reversed: f64 = terms.iter().rev().sum();
        assert_ne!(naive.to_bits(), reversed.to_bits());
    }

    #[test]
    fn a_non_finite_term_makes_the_sum_nan() {
        let mut s = ExactSum::default();
        s.add(1.0);
        s.add(f64::NAN);
        s.add(2.0);
        assert!(s.value().is_nan());
        let mut t = ExactSum::default();
        t.add(1.0);
        t.merge(ExactSum::from_words(s.to_words()));
        assert!(t.value().is_nan());
    }
}
