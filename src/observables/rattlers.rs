//! Rattlers: disks that carry no load in the contact network.
//!
//! A disk with fewer than `d + 1 = 3` contacts cannot be in stable mechanical equilibrium
//! (frictionless, 2D). Such disks are removed iteratively, each removal lowering its
//! neighbours' counts. A wall contact counts as one contact of its disk.

use crate::contact::{Contact, WALL};

/// Minimum number of contacts of a load-bearing disk in 2D.
pub const MIN_CONTACTS: usize = 3;

/// `true` for every rattler among `n` disks, given the contacts of the state.
pub fn rattlers(n: usize, contacts: &[Contact]) -> Vec<bool> {
    let mut count = vec![0usize; n];
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for c in contacts {
        count[c.i] += 1;
        if c.j != WALL {
            let j = c.j as usize;
            count[j] += 1;
            adj[c.i].push(j);
            adj[j].push(c.i);
        }
    }
    let mut rattler = vec![false; n];
    let mut stack: Vec<usize> = (0..n).filter(|&i| count[i] < MIN_CONTACTS).collect();
    while let Some(i) = stack.pop() {
        if rattler[i] {
            continue;
        }
        rattler[i] = true;
        for &j in &adj[i] {
            if !rattler[j] {
                count[j] -= 1;
                if count[j] < MIN_CONTACTS {
                    stack.push(j);
                }
            }
        }
    }
    rattler
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Vec2;

    fn c(i: usize, j: i64) -> Contact {
        Contact {
            i,
            j,
            normal: Vec2::x(),
            overlap: 0.01,
            force: 1.0,
        }
    }

    #[test]
    fn removal_cascades() {
        // 0,1,2 form a triangle each also touching the wall: 3 contacts each, stable.
        // 3 touches 0 and 4 only: rattler. 4 touches 3, 0, 1: loses 3, becomes a rattler.
        let cs = vec![
            c(0, 1),
            c(1, 2),
            c(0, 2),
            c(0, WALL),
            c(1, WALL),
            c(2, WALL),
            c(3, 0),
            c(4, 3),
            c(4, 0),
            c(4, 1),
        ];
        let r = rattlers(5, &cs);
        assert_eq!(r, vec![false, false, false, true, true]);
    }
}
