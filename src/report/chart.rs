//! SVG charts (STUB: being written).
