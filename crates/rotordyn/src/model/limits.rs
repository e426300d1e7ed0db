//! Where the model's theory holds: the limits that the configuration is checked against.
//!
//! The contact model is Hertz's elastic point contact with a quasi-static load distribution. It
//! describes small elastic deformations: the material must not yield, and the contact ellipse
//! must stay small compared with the ball.
//!
//! # References
//! - ISO 76:2006, *Rolling bearings — Static load ratings*, §4: the basic static load rating of
//!   a radial or angular-contact ball bearing (other than self-aligning) is the load that gives
//!   a calculated contact pressure of 4 200 MPa at the centre of the most heavily loaded
//!   contact, where the permanent deformation of ball and race reaches 0.0001 of the ball
//!   diameter. Above it the rings deform plastically: outside an elastic theory.
//! - T. A. Harris, M. N. Kotzalas, *Rolling Bearing Analysis*, 5th ed., CRC 2007, vol. 1,
//!   ch. 2 (groove conformity `f = RK/dB` between 0.515 and 0.58 in practice) and ch. 6
//!   (Hertz theory, valid while the contact dimensions are small against the radii of
//!   curvature).
//! - K. L. Johnson, *Contact Mechanics*, Cambridge University Press 1985, §4.1: the Hertz
//!   assumptions, in particular `a ≪ R`.

/// Maximum Hertz contact pressure (Pa) accepted at the preload: the ISO 76 static-capacity
/// pressure of bearing-steel ball bearings.
pub const MAX_CONTACT_PRESSURE_PA: f64 = 4.2e9;

/// Largest ratio of the contact ellipse's semi-minor axis (in the rolling direction, where the
/// curvatures are those of the ball and the race) to the ball radius accepted by the
/// small-contact assumption of Hertz theory (`b ≪ dB/2`).
pub const MAX_SEMI_MINOR_TO_BALL_RADIUS: f64 = 0.1;

/// Largest groove conformity `f = RK/dB` accepted: a groove much wider than the ball is not an
/// angular-contact bearing groove (bearings use 0.515 … 0.58).
pub const MAX_CONFORMITY: f64 = 1.0;

/// Densities of the solids a shaft can be made of (kg/m³): from light woods (≈ 500) to the
/// densest element, osmium (≈ 22 590). Outside it the value is a unit slip (g/cm³, t/m³), not a
/// material.
pub const SHAFT_DENSITY_KG_M3: (f64, f64) = (500.0, 23_000.0);

/// Relative tolerance of the rigid-body bound on the disk's inertias, `Ip ≤ 2 Id`
/// (perpendicular-axis theorem: `Ip = ∫ r² dm ≤ ∫ (r² + 2 z²) dm = 2 Id`, equal for a thin
/// disk). A thin disk given with rounded inertias, as the paper's `I0 = 2 I1`, is accepted.
pub const INERTIA_RATIO_TOLERANCE: f64 = 1e-9;

/// Thinnest wall of the inner ring between its bore (the shaft) and the bottom of its groove,
/// in ball diameters: the shaft radius must not exceed `R1 − 0.2 dB`. The wall under the
/// raceway carries the ball loads into the shaft; thin-section bearings, the thinnest made,
/// keep it at about a quarter to a third of the ball diameter (a 71805: 1 mm under 4 mm balls),
/// standard series more. The paper's bearing on its shaft (R1 = 16 mm, dB = 11.51 mm, shaft
/// d = 25 mm) has 3.5 mm = 0.30 dB, above the bound (2.30 mm) with 1.2 mm to spare.
pub const MIN_INNER_RING_WALL_TO_BALL_DIAMETER: f64 = 0.2;
