//! The one vector type of the kernels. Rapier's glam types meet it only in the contact bridge.

/// A 3-vector of f64; unit given by whoever holds it.
pub type Vec3 = nalgebra::Vector3<f64>;

/// Builds a [`Vec3`] from the `[x, y, z]` arrays that case files use.
pub fn vec3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// Volume of a sphere of diameter `d` [m], in m^3.
pub fn sphere_volume(d: f64) -> f64 {
    std::f64::consts::PI * d * d * d / 6.0
}
