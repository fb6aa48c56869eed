//! Parsers of shared command-line values, with messages naming the parameter and its range.

use isojam::contact::Law;
use isojam::forcing::EdgeRule;
use isojam::geometry::WallCurvature;
use isojam::packing::Protocol;

/// `--law hertz|harmonic`.
pub fn law(s: &str) -> Result<Law, String> {
    Law::parse(s).map_err(|e| e.to_string())
}

/// `--wall lammps|concave|flat`.
pub fn wall(s: &str) -> Result<WallCurvature, String> {
    WallCurvature::parse(s).map_err(|e| e.to_string())
}

/// `--protocol quench|anneal`.
pub fn protocol(s: &str) -> Result<Protocol, String> {
    Protocol::parse(s).map_err(|e| e.to_string())
}

/// `--forcing dynamic|frozen|dynamic-then-frozen[:N]`.
pub fn edge(s: &str) -> Result<EdgeRule, String> {
    EdgeRule::parse(s).map_err(|e| e.to_string())
}
