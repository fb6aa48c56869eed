//! minimise layer.
