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
