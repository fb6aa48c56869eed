//! Running the audit's work: the scenes' relaxation batch and the measurements beside it
//! ([`data`]), the same batch in shards for a cluster ([`shard`]), and the second stage of
//! `--decide` on fresh packings ([`stage`]). Nothing here knows a claim: what to run is given.

pub mod data;
pub mod engine;
pub mod scenes;
pub mod shard;
pub mod stage;

pub use data::{
    collect, AuditData, ChainSegment, ForceChains, SceneFailure, SceneId, Switches, Variant,
    CHAINS_F2, FIG4A_SHARED, FIG4B_RINGS, SCALING_DPHI,
};
