//! geometry layer.
