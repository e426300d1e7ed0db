//! Campbell diagram: natural frequencies against spin, with modes tracked by shape.
//!
//! Modes are followed from one spin to the next by the modal assurance criterion
//! `MAC(a, b) = |aᴴb|² / (aᴴa · bᴴb)` of their displacement vectors (greedy assignment of the
//! best pairs), not by their rank, so that crossing branches keep their identity. Each track is
//! labelled by the shape and whirl it has at the first spin of the range. Synchronous critical
//! speeds are the spins where a track crosses `ω = Ω` (linear interpolation between points).

use super::modes::{modal_analysis, ModalError, ModalResult, Mode, ModeShape, Whirl};
use super::observe::{Flow, Observer, Progress, Quiet};
use super::options::InvalidOption;
use crate::model::system::RotorBearingSystem;
use faer::c64;
use thiserror::Error;

/// One tracked branch of the diagram.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Track {
    /// 1-based track number (rank by frequency at the first spin).
    pub id: usize,
    /// Shape at the first spin.
    pub shape: ModeShape,
    /// Whirl at the first spin.
    pub whirl: Whirl,
    /// The mode of this track at each spin of the diagram.
    pub modes: Vec<Mode>,
}

/// A crossing of a track with the synchronous line `ω = Ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CriticalSpeed {
    /// Track number.
    pub track: usize,
    /// Spin at the crossing (rad/s).
    pub spin_rad_s: f64,
    /// `Ω / ω₁` at the crossing.
    pub spin_bar: f64,
}

/// The Campbell diagram.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Campbell {
    /// Reference frequency ω₁ (rad/s).
    pub omega1_rad_s: f64,
    /// Spins of the diagram (rad/s).
    pub spins_rad_s: Vec<f64>,
    /// The tracked branches.
    pub tracks: Vec<Track>,
    /// Synchronous critical speeds.
    pub critical_speeds: Vec<CriticalSpeed>,
}

fn mac(a: &[c64; 5], b: &[c64; 5]) -> f64 {
    let mut ab = c64::new(0.0, 0.0);
    let (mut aa, mut bb) = (0.0, 0.0);
    for i in 0..5 {
        ab += a[i].conj() * b[i];
        aa += a[i].norm_sqr();
        bb += b[i].norm_sqr();
    }
    ab.norm_sqr() / (aa * bb)
}

/// The Campbell diagram as a study: `points` spins evenly spaced over
/// `spin_bar_from..=spin_bar_to` (Ω̄ = Ω/ω₁).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CampbellOptions {
    /// First spin Ω̄ (≥ 0).
    pub spin_bar_from: f64,
    /// Last spin Ω̄ (> `spin_bar_from`).
    pub spin_bar_to: f64,
    /// Number of spins (≥ 2).
    pub points: usize,
}

impl CampbellOptions {
    /// Checks the ranges; the error names the field.
    pub fn validate(&self) -> Result<(), InvalidOption> {
        if !(self.spin_bar_from.is_finite() && self.spin_bar_from >= 0.0) {
            return Err(InvalidOption::new(
                "spin_bar_from",
                format!("must be a finite number ≥ 0, got {}", self.spin_bar_from),
            ));
        }
        if !(self.spin_bar_to.is_finite() && self.spin_bar_to > self.spin_bar_from) {
            return Err(InvalidOption::new(
                "spin_bar_to",
                format!(
                    "must be finite and above spin_bar_from = {}, got {}",
                    self.spin_bar_from, self.spin_bar_to
                ),
            ));
        }
        if self.points < 2 {
            return Err(InvalidOption::new(
                "points",
                format!("must be at least 2, got {}", self.points),
            ));
        }
        Ok(())
    }

    /// The spins (rad/s) for `system`'s ω₁.
    pub fn spins_rad_s(&self, system: &RotorBearingSystem) -> Vec<f64> {
        let (from, to, n) = (self.spin_bar_from, self.spin_bar_to, self.points);
        let w1 = system.omega1();
        (0..n)
            .map(|i| (from + (to - from) * i as f64 / (n - 1) as f64) * w1)
            .collect()
    }
}

/// Failure of the Campbell study.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CampbellError {
    /// An option out of range.
    #[error(transparent)]
    InvalidOption(#[from] InvalidOption),
    /// The modal analysis at one spin failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
}

/// The Campbell study: validates `opts` and computes the diagram at its spins
/// ([`campbell_observed`]).
///
/// ```
/// use rotordyn::analysis::campbell::{campbell_study, CampbellOptions};
/// use rotordyn::analysis::observe::Quiet;
/// use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
///
/// let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
/// let opts = CampbellOptions { spin_bar_from: 0.0, spin_bar_to: 2.0, points: 5 };
/// let diagram = campbell_study(&system, &opts, &mut Quiet).unwrap();
/// assert_eq!(diagram.spins_rad_s.len(), 5);
/// assert_eq!(diagram.tracks.len(), 5);
/// ```
///
/// # Errors
///
/// [`CampbellError::InvalidOption`] naming the field; [`CampbellError::Modal`].
pub fn campbell_study(
    system: &RotorBearingSystem,
    opts: &CampbellOptions,
    observer: &mut (impl Observer<ModalResult> + ?Sized),
) -> Result<Campbell, CampbellError> {
    opts.validate()?;
    Ok(campbell_observed(
        system,
        &opts.spins_rad_s(system),
        observer,
    )?)
}

/// Computes the diagram at the given spins (rad/s, in the order given), watching nothing:
/// [`campbell_observed`] with [`Quiet`]. For a list of spins that need not be evenly spaced, which
/// [`campbell_study`] does not take; the study is the call with validated options.
pub fn campbell(system: &RotorBearingSystem, spins_rad_s: &[f64]) -> Result<Campbell, ModalError> {
    campbell_observed(system, spins_rad_s, &mut Quiet)
}

/// [`campbell`] with an [`Observer`] of the modal result at each spin (stage `campbell`);
/// [`Flow::Stop`] ends the diagram at the spins done.
pub fn campbell_observed(
    system: &RotorBearingSystem,
    spins_rad_s: &[f64],
    observer: &mut (impl Observer<ModalResult> + ?Sized),
) -> Result<Campbell, ModalError> {
    let mut tracks: Vec<Track> = Vec::new();
    let mut done = spins_rad_s.len();
    for (step, &spin) in spins_rad_s.iter().enumerate() {
        let modal = modal_analysis(system, spin, None)?;
        let progress = Progress {
            stage: "campbell",
            done: step + 1,
            total: Some(spins_rad_s.len()),
        };
        let stop = observer.item(&modal, progress) == Flow::Stop;
        let modes = modal.modes;
        if stop {
            done = step + 1;
        }
        if step == 0 {
            tracks = modes
                .into_iter()
                .enumerate()
                .map(|(i, m)| Track {
                    id: i + 1,
                    shape: m.shape,
                    whirl: m.whirl,
                    modes: vec![m],
                })
                .collect();
            if stop {
                break;
            }
            continue;
        }
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (ti, t) in tracks.iter().enumerate() {
            let prev = t.modes.last().expect("track has a mode");
            for (mi, m) in modes.iter().enumerate() {
                let same_class = prev.shape == m.shape && prev.whirl == m.whirl;
                pairs.push((
                    mac(&prev.shape_vector, &m.shape_vector) + if same_class { 1.0 } else { 0.0 },
                    ti,
                    mi,
                ));
            }
        }
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut track_done = vec![false; tracks.len()];
        let mut mode_done = vec![false; modes.len()];
        let mut assignment = vec![None; tracks.len()];
        for (_, ti, mi) in pairs {
            if !track_done[ti] && !mode_done[mi] {
                track_done[ti] = true;
                mode_done[mi] = true;
                assignment[ti] = Some(mi);
            }
        }
        for (ti, a) in assignment.into_iter().enumerate() {
            // a branch that vanished (overdamped) repeats its last mode to keep columns aligned
            let m = match a {
                Some(mi) => modes[mi].clone(),
                None => tracks[ti].modes.last().expect("track has a mode").clone(),
            };
            tracks[ti].modes.push(m);
        }
        if stop {
            break;
        }
    }
    let spins_rad_s = &spins_rad_s[..done];
    let omega1 = system.omega1();
    let mut critical_speeds = Vec::new();
    for t in &tracks {
        for i in 1..spins_rad_s.len() {
            let (s0, s1) = (spins_rad_s[i - 1], spins_rad_s[i]);
            let (g0, g1) = (t.modes[i - 1].omega_rad_s - s0, t.modes[i].omega_rad_s - s1);
            if g0 == 0.0 || g0 * g1 < 0.0 {
                let spin = s0 + (s1 - s0) * g0 / (g0 - g1);
                critical_speeds.push(CriticalSpeed {
                    track: t.id,
                    spin_rad_s: spin,
                    spin_bar: spin / omega1,
                });
            }
        }
    }
    critical_speeds.sort_by(|a, b| a.spin_rad_s.total_cmp(&b.spin_rad_s));
    Ok(Campbell {
        omega1_rad_s: omega1,
        spins_rad_s: spins_rad_s.to_vec(),
        tracks,
        critical_speeds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::system::SystemSpec;

    #[test]
    fn tracks_keep_their_class_and_split_with_spin() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let w1 = s.omega1();
        let spins: Vec<f64> = (0..=20).map(|i| i as f64 * 0.25 * w1).collect();
        let c = campbell(&s, &spins).unwrap();
        assert_eq!(c.tracks.len(), 5);
        for t in &c.tracks {
            assert_eq!(t.modes.len(), spins.len());
            for m in &t.modes[1..] {
                assert_eq!(
                    (m.shape, m.whirl),
                    (t.shape, t.whirl),
                    "track {} changed class",
                    t.id
                );
            }
        }
        // forward branches rise, backward branches fall with spin; axial is unaffected
        for t in &c.tracks {
            let (first, last) = (t.modes[0].omega_rad_s, t.modes.last().unwrap().omega_rad_s);
            match t.whirl {
                Whirl::Forward => assert!(last > first),
                Whirl::Backward => assert!(last < first),
                Whirl::None => assert!((last - first).abs() < 1e-9 * first),
            }
        }
    }

    #[test]
    fn synchronous_crossing_is_a_fixed_point_of_the_forward_branch() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let w1 = s.omega1();
        let spins: Vec<f64> = (0..=60).map(|i| i as f64 * 0.1 * w1).collect();
        let c = campbell(&s, &spins).unwrap();
        assert!(!c.critical_speeds.is_empty());
        for cs in &c.critical_speeds {
            // at the critical speed the tracked frequency equals the spin (to interpolation error)
            let m = modal_analysis(&s, cs.spin_rad_s, None).unwrap();
            let t = &c.tracks[cs.track - 1];
            let near = m
                .modes
                .iter()
                .filter(|x| x.shape == t.shape && x.whirl == t.whirl)
                .map(|x| (x.omega_rad_s - cs.spin_rad_s).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(near < 0.01 * cs.spin_rad_s, "track {}: {near}", cs.track);
        }
    }
}
