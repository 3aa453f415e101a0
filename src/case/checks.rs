//! The list of problems a case's checks collect: each names the key, the value and the
//! allowed range.

use super::error::Invalid;

#[derive(Default)]
pub(super) struct Checks(Vec<Invalid>);

impl Checks {
    /// Whether every check so far passed.
    pub(super) fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The problems found, in the order the checks ran.
    pub(super) fn into_problems(self) -> Vec<Invalid> {
        self.0
    }

    pub(super) fn fail(&mut self, key: impl Into<String>, value: impl std::fmt::Display, allowed: &str) {
        self.0.push(Invalid { key: key.into(), value: value.to_string(), allowed: allowed.into() });
    }

    pub(super) fn positive(&mut self, key: impl Into<String>, v: f64, unit: &str) {
        if !(v.is_finite() && v > 0.0) {
            self.fail(key, v, &format!("a finite number > 0 {unit}"));
        }
    }

    pub(super) fn within(&mut self, key: impl Into<String>, v: f64, lo: f64, hi: f64, unit: &str) {
        if !(v.is_finite() && v >= lo && v <= hi) {
            self.fail(key, v, &format!("{lo} <= value <= {hi} {unit}"));
        }
    }

    pub(super) fn finite(&mut self, key: impl Into<String>, v: f64, unit: &str) {
        if !v.is_finite() {
            self.fail(key, v, &format!("a finite number {unit}"));
        }
    }

    pub(super) fn non_negative(&mut self, key: impl Into<String>, v: f64, unit: &str) {
        if !(v.is_finite() && v >= 0.0) {
            self.fail(key, v, &format!("a finite number >= 0 {unit}"));
        }
    }

    /// The elastic material of a wall or surface under `prefix`: both moduli or neither (rigid).
    pub(super) fn material(&mut self, prefix: &str, youngs: Option<f64>, poisson: Option<f64>) {
        match (youngs, poisson) {
            (Some(e), Some(nu)) => {
                self.positive(format!("{prefix}.youngs_modulus"), e, "[Pa]");
                self.within(format!("{prefix}.poisson_ratio"), nu, -1.0, 0.5, "");
            }
            (None, None) => {}
            _ => self.fail(
                format!("{prefix}.youngs_modulus"),
                "given without the other",
                "both youngs_modulus and poisson_ratio, or neither (rigid)",
            ),
        }
    }

    pub(super) fn finite_vec(&mut self, key: impl Into<String>, v: [f64; 3], unit: &str) {
        if v.iter().any(|c| !c.is_finite()) {
            self.fail(key, format!("{v:?}"), &format!("three finite numbers {unit}"));
        }
    }
}
