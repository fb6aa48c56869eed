//! `isojam audit --engine lammps [--scenes fig3b,s4-s6,…]`: which engine relaxes which of the
//! audit's scenes (the others keep isojam's own).

use super::scenes::{SceneId, Variant};
use crate::experiments::engine::Engine;
use crate::experiments::scene::Scene;
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// Every scene an audit can run, in [`SceneId`]'s order.
const ALL: [SceneId; 6] = [
    SceneId::Fig3b,
    SceneId::S4S6,
    SceneId::Fig4b,
    SceneId::S9,
    SceneId::Fig4a,
    SceneId::S7,
];

/// The engine of an audit's scenes: `engine` relaxes the scenes of `scenes` (every scene of
/// the audit when `None`), isojam the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct EngineSwitch {
    pub engine: Engine,
    /// A set of [`SceneId`]s (bit `k` for `ALL[k]`); `None`: every scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    scenes: Option<u8>,
}

impl EngineSwitch {
    /// `engine` on the scenes named in `scenes` (comma-separated embedded names, e.g.
    /// `fig3b,s4-s6`; `None`: every scene of the audit), each one the audit `variant` runs.
    pub fn new(engine: Engine, scenes: Option<&str>, variant: Variant) -> Result<EngineSwitch> {
        let Some(list) = scenes else {
            return Ok(EngineSwitch {
                engine,
                scenes: None,
            });
        };
        let mut set = 0u8;
        for name in list.split(',').map(str::trim) {
            let k = ALL
                .iter()
                .position(|id| id.name() == name)
                .filter(|&k| variant.scenes().contains(&ALL[k]))
                .ok_or_else(|| {
                    let names: Vec<&str> = variant.scenes().iter().map(|s| s.name()).collect();
                    IsojamError::invalid(
                        "scenes",
                        name,
                        format!(
                            "a comma-separated list of this audit's scenes ({})",
                            names.join(", ")
                        ),
                    )
                })?;
            set |= 1 << k;
        }
        Ok(EngineSwitch {
            engine,
            scenes: Some(set),
        })
    }

    /// Whether scene `id` is relaxed by [`EngineSwitch::engine`].
    pub fn covers(&self, id: SceneId) -> bool {
        let k = ALL
            .iter()
            .position(|&a| a == id)
            .expect("every scene listed");
        self.scenes.is_none_or(|set| set & (1 << k) != 0)
    }

    /// Sets the engine of `scene` (the audit's scene `id`).
    pub fn apply(&self, id: SceneId, scene: &mut Scene) {
        scene.relax.engine = if self.covers(id) {
            self.engine
        } else {
            Engine::Isojam
        };
    }

    /// Whether any scene runs on another engine than isojam's.
    pub fn is_default(&self) -> bool {
        self.engine == Engine::Isojam
    }
}

impl std::fmt::Display for EngineSwitch {
    /// `lammps` (every scene), `lammps on 2 ranks: fig3b, s4-s6`, or `isojam`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.engine)?;
        if self.scenes.is_some() && !self.is_default() {
            let names: Vec<&str> = ALL
                .iter()
                .filter(|&&id| self.covers(id))
                .map(|id| id.name())
                .collect();
            write!(f, ": {}", names.join(", "))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenes_name_the_audits_own_and_select_them() {
        let lmp = Engine::Lammps { ranks: 2 };
        let s = EngineSwitch::new(lmp, Some("fig3b, s4-s6"), Variant::Paper).unwrap();
        assert!(s.covers(SceneId::Fig3b) && s.covers(SceneId::S4S6));
        assert!(!s.covers(SceneId::S9));
        assert_eq!(s.to_string(), "lammps on 2 ranks: fig3b, s4-s6");
        let every = EngineSwitch::new(lmp, None, Variant::Paper).unwrap();
        assert!(ALL.iter().all(|&id| every.covers(id)));
        let e = EngineSwitch::new(lmp, Some("fig4a"), Variant::Paper)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`scenes` = fig4a") && e.contains("fig3b, s4-s6"),
            "{e}"
        );
        assert!(EngineSwitch::new(lmp, Some("fig4a"), Variant::Full).is_ok());
        // the record a shard keeps reads back
        let json = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<EngineSwitch>(&json).unwrap(), s);
    }
}
