//! Contact mechanics: force laws (a small scalar trait), the loop that sums them, and their
//! Jacobian.

pub mod assembly;
#[cfg(target_arch = "x86_64")]
mod avx;
pub mod jacobian;
mod lanes;
pub mod law;

pub use assembly::{Contact, ForceField, ForceSummary, WALL};
pub use jacobian::{BlockJacobian, Mat2};
pub use law::{ContactLaw, Harmonic, Hertz, Law};

/// Contact table text: header `i,j,nx,ny,overlap,force`, `j = -1` for the wall.
pub fn contacts_csv(contacts: &[Contact]) -> String {
    let mut s = String::from("i,j,nx,ny,overlap,force\n");
    for c in contacts {
        s.push_str(&format!(
            "{},{},{:?},{:?},{:?},{:?}\n",
            c.i, c.j, c.normal.x, c.normal.y, c.overlap, c.force
        ));
    }
    s
}
