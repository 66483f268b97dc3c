//! The state vector y of a system: a fixed-size array `[f64; N]` (the fast path: a whole
//! integration runs without allocating, and the kernels unroll over N) or a `Vec<f64>`
//! whose length is chosen at run time (for systems such as the Lagrangian engine's, whose
//! size comes from the user).

/// A state vector the integrator can work on: implemented by `[f64; N]` and `Vec<f64>`
/// (sealed). Every vector of one integration has the length of the initial state.
pub trait State: Clone + sealed::Sealed {
    /// The components.
    fn as_slice(&self) -> &[f64];

    /// The components, mutable.
    fn as_mut_slice(&mut self) -> &mut [f64];

    /// A vector of zeros of the same length.
    fn zeros_like(&self) -> Self;

    /// Brings a vector returned by the system to length `len`: a `Vec` that came back
    /// with another length becomes `len` NaNs, which the step controller then rejects
    /// as non-finite (an array always has the right length).
    #[doc(hidden)]
    fn conform(&mut self, len: usize);
}

mod sealed {
    pub trait Sealed {}
    impl<const N: usize> Sealed for [f64; N] {}
    impl Sealed for Vec<f64> {}
}

impl<const N: usize> State for [f64; N] {
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        self
    }

    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }

    #[inline(always)]
    fn zeros_like(&self) -> Self {
        [0.0; N]
    }

    #[inline(always)]
    fn conform(&mut self, _len: usize) {}
}

impl State for Vec<f64> {
    #[inline]
    fn as_slice(&self) -> &[f64] {
        self
    }

    #[inline]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }

    #[inline]
    fn zeros_like(&self) -> Self {
        vec![0.0; self.len()]
    }

    #[inline]
    fn conform(&mut self, len: usize) {
        if self.len() != len {
            self.resize(len, f64::NAN);
            self.iter_mut().for_each(|v| *v = f64::NAN);
        }
    }
}

/// Whether every component is finite.
#[inline(always)]
pub(crate) fn all_finite<Y: State>(y: &Y) -> bool {
    y.as_slice().iter().all(|v| v.is_finite())
}
