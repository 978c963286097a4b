//! Library side of the flexhelix command-line tool: case files, commands, output.

pub mod case;
pub mod fuzz;
pub mod output;
pub mod plot;
pub mod reference;
pub mod reproduce;
pub mod resistance;
pub mod solve;
pub mod stiffness;
pub mod sweep;
