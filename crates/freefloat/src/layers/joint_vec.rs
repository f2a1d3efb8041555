//! Fixed-capacity, `Copy` vectors sized by the arm: joint angles, per-joint and per-body values
//! of a planar serial arm of at most [`MAX_JOINTS`] joints. They keep the layers' per-sample
//! values on the stack (the inverse kinematics runs millions of times per plan) while the arm
//! decides their length at run time.

use std::fmt;
use std::ops::{Deref, DerefMut};

/// Most joints a capture arm may have (the capture pipeline plans for 2 to 7).
pub const MAX_JOINTS: usize = 7;
/// Most bodies of a capture arm: the base and one link per joint.
pub const MAX_BODIES: usize = MAX_JOINTS + 1;

/// A vector of at most [`MAX_BODIES`] values; dereferences to the slice of its `len` values.
#[derive(Clone, Copy)]
pub struct ArmVec<T: Copy + Default> {
    len: usize,
    items: [T; MAX_BODIES],
}

/// Joint angles, rates or torques of an arm (one value per joint).
pub type Joints = ArmVec<f64>;

impl<T: Copy + Default> ArmVec<T> {
    /// `len` copies of `value`; panics above [`MAX_BODIES`] (a bug: arms are validated to have
    /// at most [`MAX_JOINTS`] joints when they are built).
    pub fn filled(len: usize, value: T) -> Self {
        assert!(len <= MAX_BODIES, "ArmVec of {len} > {MAX_BODIES} values");
        let mut items = [T::default(); MAX_BODIES];
        items[..len].fill(value);
        ArmVec { len, items }
    }

    /// `len` default values (zeros for numbers).
    pub fn zeros(len: usize) -> Self {
        Self::filled(len, T::default())
    }

    /// `[f(0), …, f(len − 1)]`.
    pub fn from_fn(len: usize, mut f: impl FnMut(usize) -> T) -> Self {
        let mut out = Self::zeros(len);
        for (k, x) in out.iter_mut().enumerate() {
            *x = f(k);
        }
        out
    }

    /// A copy of `values`.
    pub fn from_slice(values: &[T]) -> Self {
        let mut out = Self::zeros(values.len());
        out.copy_from_slice(values);
        out
    }

    /// `[f(x) for x in self]`.
    pub fn map(&self, mut f: impl FnMut(T) -> T) -> Self {
        Self::from_fn(self.len, |k| f(self.items[k]))
    }
}

impl<T: Copy + Default> Deref for ArmVec<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        &self.items[..self.len]
    }
}

impl<T: Copy + Default> DerefMut for ArmVec<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        &mut self.items[..self.len]
    }
}

impl<T: Copy + Default> AsRef<[T]> for ArmVec<T> {
    fn as_ref(&self) -> &[T] {
        self
    }
}

impl<T: Copy + Default + PartialEq> PartialEq for ArmVec<T> {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

impl<T: Copy + Default + fmt::Debug> fmt::Debug for ArmVec<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        (**self).fmt(f)
    }
}

impl<T: Copy + Default> Default for ArmVec<T> {
    fn default() -> Self {
        Self::zeros(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn length_and_values_follow_the_constructor() {
        let v = Joints::from_fn(3, |k| k as f64);
        assert_eq!(&*v, &[0.0, 1.0, 2.0]);
        assert_eq!(v.len(), 3);
        assert_eq!(v.map(|x| 2.0 * x), Joints::from_slice(&[0.0, 2.0, 4.0]));
        // Equality looks at the used values only.
        assert_ne!(Joints::zeros(2), Joints::zeros(3));
    }
}
