//! Contact-network statistics: coordination numbers, rattlers, conserved contacts.
//!
//! Coordination counts constraints: `Z = 2 (N_dd + N_w)/N`, a disk–wall contact being one
//! constraint like a disk–disk one (the wall is a fixed partner). Isostaticity, one constraint
//! per degree of freedom, then gives `Z_c = 2d = 4` whatever the share of wall contacts;
//! counting a wall contact once in the sum would put `Z_c ≈ 4 − N_w/N` instead (≈ 3.9 at
//! N = 700). Over non-rattlers: contacts among non-rattlers and their wall contacts, over the
//! number of non-rattlers. (The rattler rule counts a wall contact as one contact of its disk.)

use super::rattlers::rattlers;
use crate::contact::{Contact, WALL};
use serde::Serialize;
use std::collections::BTreeSet;

/// Coordination statistics of one state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NetworkStats {
    /// Disk–disk contacts.
    pub n_contacts: usize,
    /// Disk–wall contacts.
    pub n_wall: usize,
    /// `Z` over all disks.
    pub z: f64,
    /// `Z` over non-rattlers (0 when every disk is a rattler).
    pub z_nonrattler: f64,
    /// Number of rattlers.
    pub n_rattlers: usize,
}

impl NetworkStats {
    /// Statistics of `n` disks with `contacts`.
    pub fn of(n: usize, contacts: &[Contact]) -> Self {
        let is_rattler = rattlers(n, contacts);
        let n_r = is_rattler.iter().filter(|&&r| r).count();
        let (mut dd, mut w, mut dd_nr, mut w_nr) = (0usize, 0usize, 0usize, 0usize);
        for c in contacts {
            if c.j == WALL {
                w += 1;
                w_nr += usize::from(!is_rattler[c.i]);
            } else {
                dd += 1;
                dd_nr += usize::from(!is_rattler[c.i] && !is_rattler[c.j as usize]);
            }
        }
        let n_nr = n - n_r;
        NetworkStats {
            n_contacts: dd,
            n_wall: w,
            z: (2 * (dd + w)) as f64 / n as f64,
            z_nonrattler: if n_nr > 0 {
                (2 * (dd_nr + w_nr)) as f64 / n_nr as f64
            } else {
                0.0
            },
            n_rattlers: n_r,
        }
    }
}

/// The load-bearing contacts of a state, as `(i, j)` (`j = `[`WALL`] for the wall): those
/// carrying a force above `min_force` among disks that are no rattlers of those contacts. A
/// contact at or below the force tolerance of a relaxation cannot be told from an open one at
/// that tolerance, and a rattler's position within its cage is not fixed by force balance.
pub fn load_bearing(n: usize, contacts: &[Contact], min_force: f64) -> BTreeSet<(usize, i64)> {
    let carrying: Vec<Contact> = contacts
        .iter()
        .filter(|c| c.force > min_force)
        .copied()
        .collect();
    let rattler = rattlers(n, &carrying);
    carrying
        .iter()
        .filter(|c| !rattler[c.i] && (c.j == WALL || !rattler[c.j as usize]))
        .map(|c| (c.i, c.j))
        .collect()
}

/// Number of contacts (disk–disk or wall) present in both `a` and `b`, identified by `(i, j)`.
/// `Z_cons = 2 (N_dd + N_w)/N` of these measures how much of the network survives a forcing.
pub fn conserved_contacts(a: &[Contact], b: &[Contact]) -> (usize, usize) {
    let key = |c: &Contact| {
        if c.j == WALL {
            (c.i, usize::MAX)
        } else {
            let j = c.j as usize;
            (c.i.min(j), c.i.max(j))
        }
    };
    let set: BTreeSet<(usize, usize)> = a.iter().map(key).collect();
    let (mut dd, mut w) = (0, 0);
    for c in b {
        if set.contains(&key(c)) {
            if c.j == WALL {
                w += 1;
            } else {
                dd += 1;
            }
        }
    }
    (dd, w)
}
