//! The engine's integration tests, one module per subject, in one test binary (one link of the
//! engine instead of one per file); what they share is in [`support`]. The counting allocator
//! of `dop853_no_alloc` needs a binary of its own.

mod support;

mod contact;
mod curve_driver;
mod frc_coverage;
mod hbm_bifurcations;
mod hbm_duffing_frc;
mod hbm_floquet;
mod hbm_folds;
mod hbm_jacobian;
mod hbm_linear_frf;
mod hbm_stability;
mod hbm_superharmonic;
mod hbm_time_domain;
mod poincare;
mod qphbm;
mod report_pipeline;
mod rotor_hbm;
mod rotor_torus;
mod serde_results;
mod serde_roundtrip;
mod serde_spec;
mod shooting_duffing;
mod steady_state;
mod studies;
mod time_domain;
