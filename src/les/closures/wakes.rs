//! The grains' wakes below the grid scale as subgrid mixing. A grain's form drag takes the work
//! `P = -f . u` [W/kg] from the resolved flow; in a bed of grains about one cell across that
//! work feeds wakes the grid cannot resolve, whose turbulence mixes momentum between the grains.
//! Canopy LES carries it as a source in the subgrid energy equation (Shaw & Schumann 1992,
//! Boundary-Layer Meteorol. 61:47); in local equilibrium of Deardorff's (1980,
//! Boundary-Layer Meteorol. 18:495) equation, source = dissipation `C_eps e^(3/2) / l`, so
//! `e = (P l / C_eps)^(2/3)` and `nu_w = C_k l e^(1/2)`, with l the wakes' size, the grain
//! diameter.

/// Deardorff's (1980) eddy-viscosity constant C_k (dimensionless).
pub const WAKE_C_K: f64 = 0.1;
/// Deardorff's (1980) dissipation constant `0.19 + 0.51 l / Delta` at `l = Delta`
/// (dimensionless): the wakes of grains about one cell across.
pub const WAKE_C_EPS: f64 = 0.70;

/// Eddy viscosity [m^2/s] of wakes of size `length` [m] fed by the drag work `work` [W/kg]
/// (none where the drag does no work on the flow: `work <= 0`).
#[inline]
pub fn wake_viscosity(work: f64, length: f64) -> f64 {
    if work <= 0.0 {
        return 0.0;
    }
    let e = (work * length / WAKE_C_EPS).powf(2.0 / 3.0);
    WAKE_C_K * length * e.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wake_energy_in_equilibrium_dissipates_the_drag_work() {
        // Deardorff's dissipation C_eps e^(3/2) / l of the energy behind nu_w equals P.
        let l = 5e-4;
        for p in [1e-4, 0.1, 30.0] {
            let e = (wake_viscosity(p, l) / (WAKE_C_K * l)).powi(2);
            let dissipation = WAKE_C_EPS * e.powf(1.5) / l;
            assert!((dissipation / p - 1.0).abs() < 1e-12, "P {p}: {dissipation}");
        }
    }

    #[test]
    fn wake_viscosity_grows_as_the_cube_root_of_the_work_and_vanishes_without_it() {
        let l = 5e-4;
        let ratio = wake_viscosity(8.0, l) / wake_viscosity(1.0, l);
        assert!((ratio - 2.0).abs() < 1e-12, "{ratio}");
        assert_eq!(wake_viscosity(0.0, l), 0.0);
        assert_eq!(wake_viscosity(-1.0, l), 0.0);
        // Length: nu_w ~ l^(4/3).
        let r = wake_viscosity(1.0, 8.0 * l) / wake_viscosity(1.0, l);
        assert!((r - 16.0).abs() < 1e-10, "{r}");
    }
}
