//! Shared test inputs.

/// A tiny scene: one 300-disk quenched packing, ratio 2, dipolar and isotropic sweeps.
pub const MINI: &str = r#"
version = 2
name = "mini"
paper = "test"
description = "tiny"
[packing]
n = [300]
dphi = [0.04]
protocol = "quench"
seeds = [1]
[ring]
ratio = [2.0]
[forcing]
dipolar = [1e-5, 2e-5]
isotropic = [1e-5, 2e-5]
"#;
