//! The engine's `FrcError` names its own types and fields (`FrcSweep::Locked`,
//! `FrcOptions::harmonics`); `rotordyn frc` words the same errors in the CLI's terms, its flags,
//! keys and commands, exactly as before the engine's messages changed, and exits 2.

use crate::support::{bin, stderr, tempdir};
use std::path::Path;

fn stderr_of(args: &[&str], dir: &Path) -> String {
    let out = bin()
        .args(["--quiet", "--out", "o"])
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run rotordyn");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    err
}

#[test]
fn the_cli_words_the_engines_frc_errors_with_its_flags_and_keys() {
    let dir = tempdir();
    let p = dir.path();
    let cases: [(&[&str], &str); 4] = [
        (
            &["frc"],
            "unbalance and support vibration together are not periodic unless their frequencies are locked: give --lock-ratio r (ω = r·Ω), or switch one off (--set excitation.unbalance_eccentricity_m=0); the quasi-periodic case is computed by `rotordyn sweep`",
        ),
        (
            &["frc", "--sweep", "spin"],
            "a spin sweep with support vibration is not periodic unless the frequencies are locked: give --lock-ratio r (ω = r·Ω), or switch the support vibration off (--set excitation.support_acceleration_m_s2=[0,0,0,0,0])",
        ),
        (
            &[
                "frc",
                "--set",
                "bearing.cage=\"rotating\"",
                "--set",
                "excitation.unbalance_eccentricity_m=0",
            ],
            "harmonic balance needs bearing.cage = \"fixed\": a rotating cage adds the incommensurate ball-pass excitation; use `rotordyn sweep` for it",
        ),
        (
            &["frc", "--lock-ratio", "5/2", "--harmonics", "4"],
            "--lock-ratio 5/2: the support vibration is harmonic 5 and the unbalance harmonic 2 of the base frequency Ω/2, so the harmonic balance needs --harmonics of at least 5 (H = 4)",
        ),
    ];
    for (args, message) in cases {
        let err = stderr_of(args, p);
        assert_eq!(err.trim_end(), format!("error: {message}"), "{args:?}");
        assert!(
            !err.contains("FrcSweep") && !err.contains("FrcOptions"),
            "{err}"
        );
    }
}
