//! The flexhelix command line: one module per command, plus output, plots and the shipped cases.
//! Case files, their checks and the one path from a case to a report are `flexhelix_case`.

pub mod continuation;
pub mod fuzz;
pub mod output;
pub mod plot;
pub mod reproduce;
pub mod resistance;
pub mod shipped;
pub mod solve;
pub mod stiffness;
pub mod sweep;
