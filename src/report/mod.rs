//! Reports: terminal tables ([`table`]) and SVG charts ([`chart`]).

pub mod chart;
pub mod table;

pub use table::{asymptotics_table, bifurcation_table, claims_table, critical_table, spectrum_table};
