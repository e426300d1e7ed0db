//! Small dense linear algebra: the stack-allocated 5×5 helpers of the rotor model ([`mat5`]),
//! symmetric eigenproblems ([`eigen`]), LU factorisation on row-major slices backed by faer
//! ([`lu`]), vector norms ([`vector`]) and the harmonic-balance engines' Newton loop
//! ([`newton()`]).
//!
//! All matrices here are square, row-major (`a[i·m + j]` is row `i`, column `j`), the
//! convention of [`crate::numerics::SecondOrderSystem`] and of the Jacobians of this crate.

pub mod eigen;
pub mod lu;
pub mod mat5;
pub mod newton;
pub mod vector;

pub use eigen::{generalized_symmetric_eigenvalues, symmetric_eigen};
pub use lu::{inverse, row_major, DenseLu};
pub use mat5::{
    flatten_into, mat_vec, max_abs, max_abs_diff, solve5, transpose, Mat5, Vec5, ZERO5,
};
pub use newton::{newton, NewtonFailure};
pub use vector::{dot, norm2};
