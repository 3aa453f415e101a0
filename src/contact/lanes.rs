//! Numbers the contact law is written over: one contact's `f64`, or four contacts' [`F64x4`].
//!
//! A contact's force is a chain of square roots and divisions, each waiting on the last, so one
//! contact at a time leaves the processor idle for most of each: the law written once over
//! [`Lane`] runs on four contacts side by side (one vector instruction per step of the chain
//! where the processor has them). Every lane operation is the scalar one, in the same order,
//! with the same IEEE rounding: four contacts computed together give the bits each gives alone.

use crate::math::Vec3;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A number the law computes with: one value, or one per contact of a batch.
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    /// Which lanes a comparison held in.
    type Mask: Copy;
    fn splat(v: f64) -> Self;
    fn sqrt(self) -> Self;
    /// Per lane the larger, `other` where `self` is NaN, and `self` where the two are equal: as
    /// `f64::max`, but with the sign of a zero defined (which `f64::max` leaves to the
    /// compiler, and a scalar and a vector build could then differ in).
    fn max(self, other: Self) -> Self;
    /// Per lane, whether `self > other`.
    fn gt(self, other: Self) -> Self::Mask;
    /// Per lane, whether `self <= other`.
    fn le(self, other: Self) -> Self::Mask;
    /// Per lane, `a` where `mask` holds, else `b`.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
    /// Whether `mask` holds in any lane: the law skips work that no lane's result selects.
    fn any(mask: Self::Mask) -> bool;
    /// Whether `mask` holds in every lane.
    fn all(mask: Self::Mask) -> bool;
}

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        if other > self || self.is_nan() { other } else { self }
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask { a } else { b }
    }
    #[inline(always)]
    fn any(mask: bool) -> bool {
        mask
    }
    #[inline(always)]
    fn all(mask: bool) -> bool {
        mask
    }
}

/// Four contacts' values of one quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; 4]);

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt, $assign:ident, $assign_method:ident) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, o: F64x4) -> F64x4 {
                F64x4(std::array::from_fn(|l| self.0[l] $op o.0[l]))
            }
        }
        impl $assign for F64x4 {
            #[inline(always)]
            fn $assign_method(&mut self, o: F64x4) {
                *self = *self $op o;
            }
        }
    };
}
lanewise!(Add, add, +, AddAssign, add_assign);
lanewise!(Sub, sub, -, SubAssign, sub_assign);
lanewise!(Mul, mul, *, MulAssign, mul_assign);
lanewise!(Div, div, /, DivAssign, div_assign);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        F64x4(self.0.map(|v| -v))
    }
}

impl Lane for F64x4 {
    type Mask = [bool; 4];
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F64x4([v; 4])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F64x4(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F64x4(std::array::from_fn(|l| Lane::max(self.0[l], o.0[l])))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> [bool; 4] {
        std::array::from_fn(|l| self.0[l] > o.0[l])
    }
    #[inline(always)]
    fn le(self, o: Self) -> [bool; 4] {
        std::array::from_fn(|l| self.0[l] <= o.0[l])
    }
    #[inline(always)]
    fn select(mask: [bool; 4], a: Self, b: Self) -> Self {
        F64x4(std::array::from_fn(|l| if mask[l] { a.0[l] } else { b.0[l] }))
    }
    #[inline(always)]
    fn any(mask: [bool; 4]) -> bool {
        mask.iter().any(|&m| m)
    }
    #[inline(always)]
    fn all(mask: [bool; 4]) -> bool {
        mask.iter().all(|&m| m)
    }
}

/// A 3-vector of lanes, with [`Vec3`]'s arithmetic in [`Vec3`]'s order of operations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V3<T> {
    pub x: T,
    pub y: T,
    pub z: T,
}

impl<T: Lane> V3<T> {
    #[inline(always)]
    pub fn new(x: T, y: T, z: T) -> Self {
        V3 { x, y, z }
    }
    #[inline(always)]
    pub fn zeros() -> Self {
        let z = T::splat(0.0);
        V3 { x: z, y: z, z }
    }
    /// `(x a_x + y a_y) + z a_z`, as `Vec3::dot`.
    #[inline(always)]
    pub fn dot(&self, o: &Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[inline(always)]
    pub fn norm_squared(&self) -> T {
        self.dot(self)
    }
    #[inline(always)]
    pub fn cross(&self, o: &Self) -> Self {
        V3 { x: self.y * o.z - self.z * o.y, y: self.z * o.x - self.x * o.z, z: self.x * o.y - self.y * o.x }
    }
    #[inline(always)]
    pub fn scale(&self, s: T) -> Self {
        V3 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
    /// Per lane, `a` where `mask` holds, else `b`.
    #[inline(always)]
    pub fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        V3 { x: T::select(mask, a.x, b.x), y: T::select(mask, a.y, b.y), z: T::select(mask, a.z, b.z) }
    }
}

impl<T: Lane> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V3 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl<T: Lane> Sub for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        V3 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl<T: Lane> Neg for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        V3 { x: -self.x, y: -self.y, z: -self.z }
    }
}

impl<T: Lane> AddAssign for V3<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Lane> SubAssign for V3<T> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl From<Vec3> for V3<f64> {
    #[inline(always)]
    fn from(v: Vec3) -> Self {
        V3 { x: v.x, y: v.y, z: v.z }
    }
}

impl From<V3<f64>> for Vec3 {
    #[inline(always)]
    fn from(v: V3<f64>) -> Self {
        Vec3::new(v.x, v.y, v.z)
    }
}

impl V3<F64x4> {
    /// Four vectors side by side, one per lane.
    #[inline(always)]
    pub fn gather(v: [Vec3; 4]) -> Self {
        V3 { x: F64x4(v.map(|v| v.x)), y: F64x4(v.map(|v| v.y)), z: F64x4(v.map(|v| v.z)) }
    }
    /// Lane `l`'s vector.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vec3 {
        Vec3::new(self.x.0[l], self.y.0[l], self.z.0[l])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Awkward values: signed zeros, subnormals, huge and tiny magnitudes, NaN.
    fn awkward() -> [f64; 8] {
        [-0.0, 0.0, 5e-324, -1.7e308, 3.1e-12, -2.5, f64::NAN, 1.0 / 3.0]
    }

    #[test]
    fn each_lane_gives_the_bits_of_the_scalar_operation() {
        let v = awkward();
        for a in v {
            for b in v {
                let (x, y) = (F64x4([a, b, a, b]), F64x4([b, a, b, a]));
                let same = |four: F64x4, one: [f64; 4]| {
                    for (l, (x, y)) in four.0.iter().zip(one).enumerate() {
                        assert_eq!(x.to_bits(), y.to_bits(), "{a} {b} lane {l}");
                    }
                };
                same(x + y, [a + b, b + a, a + b, b + a]);
                same(x - y, [a - b, b - a, a - b, b - a]);
                same(x * y, [a * b, b * a, a * b, b * a]);
                same(x / y, [a / b, b / a, a / b, b / a]);
                let max = <f64 as Lane>::max;
                same(x.max(y), [max(a, b), max(b, a), max(a, b), max(b, a)]);
                // f64::max's value, the sign of a zero aside.
                assert!(max(a, b) == a.max(b) || (a.is_nan() && b.is_nan()), "{a} {b}");
                same(x.sqrt(), [a.sqrt(), b.sqrt(), a.sqrt(), b.sqrt()]);
                same(-x, [-a, -b, -a, -b]);
                assert_eq!(x.gt(y), [a > b, b > a, a > b, b > a]);
                assert_eq!(x.le(y), [a <= b, b <= a, a <= b, b <= a]);
                let picked = F64x4::select(x.gt(y), x, y);
                same(picked, std::array::from_fn(|l| if x.0[l] > y.0[l] { x.0[l] } else { y.0[l] }));
                // Lanes 0 and 2 hold a > b, lanes 1 and 3 b > a: any lane when either does.
                assert_eq!(F64x4::any(x.gt(y)), a > b || b > a);
                assert_eq!(F64x4::all(x.le(y)), a <= b && b <= a);
            }
        }
    }

    #[test]
    fn lane_vectors_give_the_bits_of_vec3() {
        let a = Vec3::new(0.1, -2.7e-5, 3.3e4);
        let b = Vec3::new(-1.0 / 7.0, 9.9, 1e-300);
        let (va, vb) = (V3::<f64>::from(a), V3::<f64>::from(b));
        assert_eq!(va.dot(&vb).to_bits(), a.dot(&b).to_bits());
        assert_eq!(va.norm_squared().to_bits(), a.norm_squared().to_bits());
        assert_eq!(Vec3::from(va.cross(&vb)), a.cross(&b));
        assert_eq!(Vec3::from(va.scale(0.3)), a * 0.3);
        let four = V3::gather([a, b, b, a]);
        assert_eq!(four.cross(&V3::gather([b, a, a, b])).lane(2), b.cross(&a));
    }
}
