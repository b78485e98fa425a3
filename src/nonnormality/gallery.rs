//! Committed figures (filled in below).
