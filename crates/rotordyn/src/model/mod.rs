//! The physics of the rotor on its bearings. Knows nothing of solvers.
//!
//! Sign conventions are written down once, in the module that owns them:
//! - coordinates and inertia: [`rotor`];
//! - one bearing's local frame, contact geometry and force law: [`bearing`];
//! - how the shaft's coordinates load bearings A and B (back-to-back, mirrored frame): [`pair`];
//! - excitation signs: [`excitation`];
//! - the run state (spin, support frequency and phase) and the driven rotor: [`drive`].

pub mod bearing;
pub mod drive;
pub mod error;
pub mod excitation;
pub mod hertz;
pub mod limits;
pub mod pair;
pub mod rotor;
pub mod system;

pub use error::{Field, ModelError};

/// Names of the generalised coordinates `q = [x1, y1, x2, y2, z]` as the seed paper writes
/// them: the journal centres at bearings A and B, and the axial displacement.
pub const COORDINATE_NAMES: [&str; 5] = ["xA", "yA", "xB", "yB", "zA"];
