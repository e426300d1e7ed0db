//! The derived quantities of a configured system, as JSON and as text tables (`check`, `modes`).

use crate::output::{matrix_json, matrix_table};
use rotordyn::analysis::modes::{ModalResult, Mode};
use rotordyn::model::bearing::ContactAngleInterpretation;
use rotordyn::model::pair::{Cage, LinearSupport, PreloadedPair};
use rotordyn::model::system::{RotorBearingSystem, Support};
use serde_json::{json, Value};

/// The larger Hertz pressure of the inner and outer contacts under the preload (Pa).
fn max_contact_pressure_pa(
    b: &rotordyn::model::bearing::BallBearing,
    p: &rotordyn::model::pair::PreloadState,
) -> f64 {
    let (i, o) = b.contact_ellipses_at(p.contact_angle_rad, p.ball_load_n);
    i.max_pressure_pa.max(o.max_pressure_pa)
}

/// Text naming the contact-angle interpretation in force.
pub fn interpretation_text(system: &RotorBearingSystem) -> &'static str {
    match system.ball_bearing().map(|b| b.interpretation()) {
        Some(ContactAngleInterpretation::FreeAngleFromGeometry) => {
            "A: free contact angle from the race data; the configured preload sets the loaded angle"
        }
        Some(ContactAngleInterpretation::GivenFreeAngleOuterRadiusAdjusted) => {
            "B: bearing.free_contact_angle_deg taken as the free angle; R2 recomputed from it"
        }
        None => "linear springs: no contact angle",
    }
}

/// The JSON object printed by `check` and `modes` (and embedded in reports).
pub fn summary_json(
    system: &RotorBearingSystem,
    modes: &ModalResult,
    source: &str,
    inputs: &toml::Table,
) -> Value {
    let rotor = system.rotor();
    let statics = system.statics();
    let (geometry, preload) = match system.support() {
        Support::Ball(pair) => {
            let b = pair.bearing();
            let p = pair.preload();
            let h = b.hertz_at(p.contact_angle_rad);
            (
                json!({
                    "model": "ball",
                    "pitch_diameter_m": b.pitch_diameter_m(),
                    "outer_race_radius_m": b.outer_race_radius_m(),
                    "groove_centre_distance_a0_m": b.a0_m(),
                    "diametral_clearance_m": b.diametral_clearance_m(),
                    "free_contact_angle_deg": b.free_contact_angle_rad().to_degrees(),
                    "kn_inner_n_per_m1_5": h.inner,
                    "kn_outer_n_per_m1_5": h.outer,
                    "kn_hertz_n_per_m1_5": h.combined,
                    "kn_n_per_m1_5": b.kn(),
                    "kn_source": if b.kn_overridden() { "bearing.kn_n_per_m1_5" } else { "Hertz theory at the loaded contact angle" },
                    "ellipticity_inner": h.inner_ellipticity,
                    "ellipticity_outer": h.outer_ellipticity,
                    "ball_count": b.ball_count(),
                    "contact_angle_interpretation": interpretation_text(system),
                    "tilt": pair.tilt(),
                    "cage": match pair.cage() { Cage::Fixed => "fixed", Cage::Rotating => "rotating" },
                    "cage_speed_ratio": pair.cage_speed_ratio(),
                }),
                json!({
                    "force_n": p.force_n,
                    "axial_approach_m": p.axial_approach_m,
                    "contact_angle_deg": p.contact_angle_rad.to_degrees(),
                    "ball_load_n": p.ball_load_n,
                    "deformation_m": p.deformation_m,
                    "max_contact_pressure_pa": max_contact_pressure_pa(b, p),
                    "max_contact_pressure_limit_pa": rotordyn::model::limits::MAX_CONTACT_PRESSURE_PA,
                }),
            )
        }
        Support::Linear(s) => (
            json!({
                "model": "linear",
                "radial_stiffness_n_m": s.radial_stiffness_n_m,
                "axial_stiffness_n_m": s.axial_stiffness_n_m,
                "contact_angle_interpretation": interpretation_text(system),
            }),
            Value::Null,
        ),
    };
    json!({
        "config": source,
        "inputs": serde_json::to_value(inputs).unwrap_or(Value::Null),
        "geometry": geometry,
        "preload": preload,
        "rotor": {
            "total_mass_kg": rotor.total_mass_kg(),
            "shaft_mass_kg": rotor.shaft_mass_kg(),
            "centre_of_mass_m": rotor.centre_of_mass_m(),
            "polar_inertia_kg_m2": rotor.polar_inertia_kg_m2(),
        },
        "static_displacement_m": statics.displacement_m.to_vec(),
        "reference_length_m": system.reference_length_m(),
        "mass_matrix_kg": matrix_json(system.mass_matrix()),
        "gyroscopic_matrix_kg": matrix_json(system.gyroscopic_matrix()),
        "stiffness_n_per_m": matrix_json(&statics.stiffness_n_m),
        "damping_n_s_m": system.damping(),
        "omega1_rad_s": system.omega1(),
        "spin_rad_s": modes.spin_rad_s,
        "spin_bar": modes.spin_rad_s / system.omega1(),
        "modes": modes.modes.iter().map(mode_json).collect::<Vec<_>>(),
        "overdamped_eigenvalues": modes.overdamped_eigenvalues,
    })
}

/// One mode as JSON.
pub fn mode_json(m: &Mode) -> Value {
    json!({
        "index": m.index,
        "omega_rad_s": m.omega_rad_s,
        "freq_hz": m.freq_hz,
        "omega_bar": m.omega_bar,
        "damping_ratio": m.damping_ratio,
        "shape": m.shape.as_str(),
        "whirl": m.whirl.as_str(),
        "forward_fraction": m.forward_fraction,
        "eigenvalue": [m.eigenvalue.0, m.eigenvalue.1],
        "shape_amplitude": m.shape_vector.iter().map(|c| c.norm()).collect::<Vec<_>>(),
        "shape_phase_deg": m.shape_vector.iter().map(|c| c.arg().to_degrees()).collect::<Vec<_>>(),
    })
}

/// The modes as a text table.
pub fn modes_table(system: &RotorBearingSystem, modes: &ModalResult) -> String {
    let mut s = format!(
        "Natural frequencies at Ω = {:.2} rad/s (Ω̄ = {:.4}), linearised about the static state; ω₁ = {:.3} rad/s ({:.3} Hz)\n",
        modes.spin_rad_s,
        modes.spin_rad_s / system.omega1(),
        system.omega1(),
        system.omega1() / (2.0 * std::f64::consts::PI)
    );
    s.push_str(&format!(
        "{:>4} {:>12} {:>10} {:>9} {:>9}  {:<12} {:<9} {}\n",
        "mode",
        "ω (rad/s)",
        "f (Hz)",
        "ω̄",
        "ζ",
        "shape",
        "whirl",
        "|x1| |y1| |x2| |y2| |z| (max = 1)"
    ));
    for m in &modes.modes {
        let amp: Vec<String> = m
            .shape_vector
            .iter()
            .map(|c| format!("{:.2}", c.norm()))
            .collect();
        s.push_str(&format!(
            "{:>4} {:>12.3} {:>10.3} {:>9.4} {:>9.5}  {:<12} {:<9} {}\n",
            m.index,
            m.omega_rad_s,
            m.freq_hz,
            m.omega_bar,
            m.damping_ratio,
            m.shape.as_str(),
            m.whirl.as_str(),
            amp.join(" ")
        ));
    }
    if modes.overdamped_eigenvalues > 0 {
        s.push_str(&format!(
            "({} real, overdamped eigenvalues not listed)\n",
            modes.overdamped_eigenvalues
        ));
    }
    s
}

/// The derived quantities as a text report.
pub fn check_table(system: &RotorBearingSystem, source: &str) -> String {
    let mut s = format!("rotordyn check — configuration: {source}\n\n");
    s.push_str(&rotor_text(system));
    match system.support() {
        Support::Ball(pair) => s.push_str(&ball_pair_text(system, pair)),
        Support::Linear(l) => s.push_str(&linear_text(l)),
    }
    s.push_str(&state_text(system));
    s
}

/// `check`'s rotor: masses, centre of mass, polar inertia.
fn rotor_text(system: &RotorBearingSystem) -> String {
    let mut s = String::new();
    let rotor = system.rotor();
    s.push_str("Rotor\n");
    s.push_str(&format!(
        "  total mass                     {:.4} kg (shaft {:.4} kg)\n",
        rotor.total_mass_kg(),
        rotor.shaft_mass_kg()
    ));
    s.push_str(&format!(
        "  centre of mass from bearing A  {:.4} m\n",
        rotor.centre_of_mass_m()
    ));
    s.push_str(&format!(
        "  polar inertia 2ρIl + I0        {:.5} kg·m²\n\n",
        rotor.polar_inertia_kg_m2()
    ));
    s
}

/// `check`'s ball-bearing pair: the geometry, Hertz constants, tilt and cage, the preload.
fn ball_pair_text(system: &RotorBearingSystem, pair: &PreloadedPair) -> String {
    let mut s = String::new();
    let b = pair.bearing();
    let p = pair.preload();
    let h = b.hertz_at(p.contact_angle_rad);
    s.push_str("Bearing geometry (both bearings identical, back-to-back)\n");
    s.push_str(&format!(
        "  pitch diameter dm = R1 + R2    {:.4} mm\n",
        b.pitch_diameter_m() * 1e3
    ));
    s.push_str(&format!(
        "  outer race radius R2 in use    {:.4} mm\n",
        b.outer_race_radius_m() * 1e3
    ));
    s.push_str(&format!(
        "  A0 = 2RK − dB                  {:.4} mm\n",
        b.a0_m() * 1e3
    ));
    s.push_str(&format!(
        "  diametral clearance Pd         {:.3} µm\n",
        b.diametral_clearance_m() * 1e6
    ));
    s.push_str(&format!(
        "  free contact angle αf          {:.4}°\n",
        b.free_contact_angle_rad().to_degrees()
    ));
    s.push_str(&format!(
        "  interpretation                 {}\n",
        interpretation_text(system)
    ));
    s.push_str(&format!(
            "  Kn inner / outer / combined    {:.4e} / {:.4e} / {:.4e} N/m^1.5 (Hertz at α0; ellipticity {:.2} / {:.2})\n",
            h.inner, h.outer, h.combined, h.inner_ellipticity, h.outer_ellipticity
        ));
    if b.kn_overridden() {
        s.push_str(&format!(
            "  Kn in use                      {:.4e} N/m^1.5 (bearing.kn_n_per_m1_5)\n",
            b.kn()
        ));
    }
    s.push_str(&format!(
            "  ring tilt                      {}\n  cage                           {} (ω_c/Ω = {:.4})\n\n",
            if pair.tilt() { "yes (moment stiffness)" } else { "no (point bearings)" },
            match pair.cage() { Cage::Fixed => "fixed", Cage::Rotating => "rotating" },
            pair.cage_speed_ratio()
        ));
    s.push_str("Preload (each bearing)\n");
    s.push_str(&format!(
        "  axial force Fa0                {:.3} N\n",
        p.force_n
    ));
    s.push_str(&format!(
        "  axial approach z0              {:.4} µm (from the touching position)\n",
        p.axial_approach_m * 1e6
    ));
    s.push_str(&format!(
        "  contact angle α0               {:.4}°\n",
        p.contact_angle_rad.to_degrees()
    ));
    s.push_str(&format!(
        "  ball load Q0                   {:.3} N\n",
        p.ball_load_n
    ));
    s.push_str(&format!(
        "  ball deformation δ0            {:.4} µm\n",
        p.deformation_m * 1e6
    ));
    let (inner, outer) = pair
        .bearing()
        .contact_ellipses_at(p.contact_angle_rad, p.ball_load_n);
    s.push_str(&format!(
            "  max contact pressure p0        {:.3} GPa inner, {:.3} GPa outer (limit {:.1} GPa, ISO 76)\n\n",
            inner.max_pressure_pa / 1e9,
            outer.max_pressure_pa / 1e9,
            rotordyn::model::limits::MAX_CONTACT_PRESSURE_PA / 1e9
        ));
    s
}

/// `check`'s linear springs.
fn linear_text(l: &LinearSupport) -> String {
    let mut s = String::new();
    s.push_str("Bearings: isotropic linear springs\n");
    s.push_str(&format!(
        "  radial stiffness (each)        {:.4e} N/m\n",
        l.radial_stiffness_n_m
    ));
    s.push_str(&format!(
        "  axial stiffness (pair)         {:.4e} N/m\n\n",
        l.axial_stiffness_n_m
    ));
    s
}

/// `check`'s static state, matrices and reference frequencies.
fn state_text(system: &RotorBearingSystem) -> String {
    let mut s = String::new();
    let q = system.statics().displacement_m;
    s.push_str(&format!(
        "Static displacement q_s (µm)     [{}]\n\n",
        q.iter()
            .map(|v| format!("{:.4}", v * 1e6))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    s.push_str("Mass matrix M (kg)\n");
    s.push_str(&matrix_table(system.mass_matrix()));
    s.push_str("\nGyroscopic matrix G₁ (kg; G = Ω G₁)\n");
    s.push_str(&matrix_table(system.gyroscopic_matrix()));
    s.push_str("\nLinearised stiffness K at the static state (N/m)\n");
    s.push_str(&matrix_table(&system.statics().stiffness_n_m));
    s.push_str(&format!(
        "\nReference frequency ω₁ = {:.4} rad/s ({:.4} Hz); spin Ω = {:.4} rad/s (Ω̄ = {:.4}); damping C = {} N·s/m\n",
        system.omega1(),
        system.omega1() / (2.0 * std::f64::consts::PI),
        system.spin(),
        system.spin() / system.omega1(),
        system.damping()
    ));
    s
}

/// The modes as CSV: index, frequencies, damping ratio, shape, whirl and the mode-shape
/// amplitudes in q order (largest = 1).
pub fn modes_csv(modes: &ModalResult) -> anyhow::Result<String> {
    use crate::output::{csv_string, num};
    let rows: Vec<Vec<String>> = modes
        .modes
        .iter()
        .map(|m| {
            let mut r = vec![
                m.index.to_string(),
                num(m.omega_rad_s),
                num(m.freq_hz),
                num(m.omega_bar),
                num(m.damping_ratio),
                m.shape.as_str().to_string(),
                m.whirl.as_str().to_string(),
            ];
            r.extend(m.shape_vector.iter().map(|c| num(c.norm())));
            r
        })
        .collect();
    csv_string(
        &[
            "index",
            "omega_rad_s",
            "freq_hz",
            "omega_bar",
            "damping_ratio",
            "shape",
            "whirl",
            "amp_x1",
            "amp_y1",
            "amp_x2",
            "amp_y2",
            "amp_z",
        ],
        &rows,
    )
}
