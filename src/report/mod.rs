//! Reports: terminal tables ([`table`]), SVG charts ([`chart`]) and the charts of a
//! simulated beat ([`beat`]).

pub mod atlas;
pub mod beat;
pub mod chart;
pub mod nonnormality;
pub mod simulation_studies;
pub mod table;

pub use table::{
    assessed_table, asymptotics_table, bifurcation_csv, bifurcation_table, claims_table, critical_table, spectrum_table,
};
