//! The command-line tool end to end, as a user runs it: one module per subject, in one test
//! binary (one link of the engine and the tool instead of one per file); what they share is in
//! [`support`].

mod support;

mod end_to_end;
mod folder_safety;
mod folders;
mod frc;
mod frc_errors;
mod frc_qp;
mod hostile_input;
mod poincare;
mod report;
mod report_light;
mod resonances;
mod study;
mod sweep;
mod untrusted_files;
