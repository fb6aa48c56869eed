//! `isojam contacts`: the contact table of a packing.

use clap::Args;
use std::path::PathBuf;

/// Write one row per contact (header i,j,nx,ny,overlap,force; j = -1 for the wall).
#[derive(Debug, Args)]
pub struct ContactsArgs {
    /// Packing folder (disks.csv + packing.json).
    #[arg(long)]
    pub packing: PathBuf,
    /// Output CSV file.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `isojam contacts`.
pub fn run(a: &ContactsArgs, json: bool) -> anyhow::Result<()> {
    use super::args::{refuse_output_over_input, Place, PACKING_FILES};
    refuse_output_over_input(
        &[Place::File("out", &a.out)],
        &[Place::Folder("packing", &a.packing, PACKING_FILES)],
    )?;
    let p = isojam::packing::read_packing(&a.packing)?;
    let contacts = p.contacts();
    isojam::io::write_atomic(&a.out, isojam::contact::contacts_csv(&contacts).as_bytes())?;
    let n_wall = contacts
        .iter()
        .filter(|c| c.j == isojam::contact::WALL)
        .count();
    if json {
        println!(
            "{}",
            serde_json::json!({
                "n_contacts": contacts.len() - n_wall,
                "n_wall_contacts": n_wall,
                "law": p.meta.spec.law.name(),
                "wall": p.meta.spec.wall.name(),
                "out": a.out.display().to_string(),
            })
        );
    } else {
        println!(
            "{} disk-disk and {} wall contacts -> {}",
            contacts.len() - n_wall,
            n_wall,
            a.out.display()
        );
    }
    Ok(())
}
