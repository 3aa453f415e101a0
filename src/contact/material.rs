//! Elastic properties and the effective quantities of a pair (anchors section 1, after LIGGGHTS
//! `global_properties` and LAMMPS `GRANULAR`).

/// An elastic solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticMaterial {
    /// Young's modulus [Pa].
    pub youngs_modulus: f64,
    /// Poisson's ratio (dimensionless).
    pub poisson_ratio: f64,
}

impl ElasticMaterial {
    /// `(1 - nu^2)/E` [1/Pa], this body's share of `1/E*`.
    fn normal_compliance(&self) -> f64 {
        (1.0 - self.poisson_ratio * self.poisson_ratio) / self.youngs_modulus
    }

    /// `2 (2 - nu)(1 + nu)/E` [1/Pa], this body's share of `1/G*`.
    fn shear_compliance(&self) -> f64 {
        2.0 * (2.0 - self.poisson_ratio) * (1.0 + self.poisson_ratio) / self.youngs_modulus
    }

    /// Shear modulus `E / (2 (1 + nu))` [Pa].
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// Effective Young's modulus `E*` [Pa] of a pair; `None` for a rigid partner, whose term drops.
pub fn effective_youngs(a: &ElasticMaterial, b: Option<&ElasticMaterial>) -> f64 {
    1.0 / (a.normal_compliance() + b.map_or(0.0, |b| b.normal_compliance()))
}

/// Effective shear modulus `G*` [Pa] of a pair; `None` for a rigid partner.
pub fn effective_shear(a: &ElasticMaterial, b: Option<&ElasticMaterial>) -> f64 {
    1.0 / (a.shear_compliance() + b.map_or(0.0, |b| b.shear_compliance()))
}

/// Harmonic combination `1/(1/a + 1/b)`, with `None` (infinite radius or mass) dropping out.
pub fn harmonic(a: f64, b: Option<f64>) -> f64 {
    match b {
        Some(b) => a * b / (a + b),
        None => a,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_materials_give_the_textbook_effective_moduli() {
        let m = ElasticMaterial { youngs_modulus: 48e9, poisson_ratio: 0.2 };
        let e = effective_youngs(&m, Some(&m));
        assert!((e - 48e9 / (2.0 * (1.0 - 0.04))).abs() < 1e-3);
        let g = effective_shear(&m, Some(&m));
        assert!((g / (48e9 / (4.0 * 1.8 * 1.2)) - 1.0).abs() < 1e-14);
        // A rigid wall: the wall's compliance drops out.
        assert!((effective_youngs(&m, None) - 48e9 / 0.96).abs() < 1e-3);
        assert_eq!(harmonic(2.0, Some(2.0)), 1.0);
        assert_eq!(harmonic(2.0, None), 2.0);
    }
}
