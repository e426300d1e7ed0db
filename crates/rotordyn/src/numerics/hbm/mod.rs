//! Periodic harmonic balance: real-FFT alternating frequency–time transforms, the residual
//! with its analytic Jacobian, and post-processing (peak-to-peak, harmonic shares).

pub mod aft;
pub mod forced;
pub mod harmonic_balance;

pub use forced::PeriodicallyForced;
pub use harmonic_balance::{FrequencyDerivative, HarmonicBalance};
