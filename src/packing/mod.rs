//! packing layer.
