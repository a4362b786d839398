//! What the baselines' parameter types share beyond [`auv_core::ParamVector`]: the mapping
//! of its [`ParamError`] into [`BaselineError`] (messages unchanged), and the DOF-major
//! vector layout of ANFSGA and ANFSMC (`{stem}_{dof}`, six DOF of [`DofParams::STEMS`]).

use crate::BaselineError;
use auv_core::{ParamBound, ParamError};
use std::borrow::Cow;

impl From<ParamError> for BaselineError {
    /// Bound, setting and length errors keep their shared types; a table's other errors are
    /// [`BaselineError::ParamsFile`].
    fn from(e: ParamError) -> Self {
        match e {
            ParamError::OutOfBounds(b) => Self::OutOfBounds(b),
            ParamError::Invalid(v) => Self::Invalid(v),
            ParamError::Length(l) => Self::Length(l),
            other => Self::ParamsFile(other),
        }
    }
}

/// One DOF's parameters of a DOF-major vector: `N` values named by `STEMS`, bounded by
/// `BOUNDS`. The `ParamVector` impl of a `{ dof: [Self; 6] }` type calls the functions
/// below.
pub(crate) trait DofParams<const N: usize>: Copy {
    /// Parameter stems in vector order.
    const STEMS: [&'static str; N];
    /// Bounds and encodings in vector order.
    const BOUNDS: [ParamBound; N];
    /// The values in vector order.
    fn to_array(self) -> [f64; N];
    /// From values in vector order (unchecked).
    fn from_array(v: [f64; N]) -> Self;
}

/// The name of parameter `i`: `{stem}_{dof}`, DOF-major.
pub(crate) fn name<D: DofParams<N>, const N: usize>(i: usize) -> Cow<'static, str> {
    auv_core::dof_major_name(&D::STEMS, i).into()
}

/// The bound of parameter `i` (that of its stem).
pub(crate) fn bound<D: DofParams<N>, const N: usize>(i: usize) -> ParamBound {
    D::BOUNDS[i % N]
}

/// The six DOF's values, DOF-major.
pub(crate) fn to_vector<D: DofParams<N>, const N: usize>(dof: &[D; 6]) -> Vec<f64> {
    dof.iter().flat_map(|d| d.to_array()).collect()
}

/// The six DOF of a DOF-major vector of `6 N` values (unchecked).
pub(crate) fn from_vector<D: DofParams<N>, const N: usize>(v: &[f64]) -> [D; 6] {
    std::array::from_fn(|j| D::from_array(std::array::from_fn(|k| v[j * N + k])))
}
