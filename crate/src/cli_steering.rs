//! `shieldpose solve ... --steering STEER.csv --rings RINGS.csv --ring-table RINGS_OUT.csv`
//! (formats.md 1.1 "Steering CSV", `docs/steering.md`): the options, the rings file, and the
//! observers that write the files through the writers the CLI opens.

use clap::Args;
use shieldpose::pipeline::{parse_rings, Pipeline, RingTableCsv, SteeringCsv};
use shieldpose::steering::rings::Ring;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The steering outputs of `solve`.
#[derive(Args, Debug, Clone, Default)]
pub struct SteeringArgs {
    /// The steering CSV: per solved cycle and ring ahead the predicted deviations of tail and
    /// head and the correction curve back to the axis (needs --design-axis).
    #[arg(long, requires = "design_axis")]
    pub steering: Option<PathBuf>,
    /// The rings file (`ring,chainage_m`) for the per-ring table of --ring-table, --json and
    /// --report (needs --design-axis; a `ring` column in the total-station log also names
    /// the rings).
    #[arg(long, requires = "design_axis")]
    pub rings: Option<PathBuf>,
    /// The per-ring table CSV to write (needs --design-axis, and --rings or a `ring` column in
    /// the total-station log; else it has the header only).
    #[arg(long, requires = "design_axis")]
    pub ring_table: Option<PathBuf>,
}

impl SteeringArgs {
    /// The files these options write.
    pub fn outputs(&self) -> impl Iterator<Item = &Path> {
        [self.steering.as_deref(), self.ring_table.as_deref()]
            .into_iter()
            .flatten()
    }

    /// Reads the rings file (`PATH:LINE:COLUMN: REASON` on a bad row), before anything is
    /// written.
    pub fn read_rings(&self) -> Result<Option<Vec<Ring>>, String> {
        let Some(path) = &self.rings else {
            return Ok(None);
        };
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| format!("{name}: {e}"))?;
        parse_rings(&bytes, &name)
            .map(Some)
            .map_err(|e| e.to_string())
    }

    /// Adds the steering CSV and the ring table to the run, written to the writers the CLI
    /// opened for [`Self::outputs`] (in that order).
    pub fn attach(
        &self,
        p: &mut Pipeline,
        rings: Option<Vec<Ring>>,
        steering: Option<Box<dyn Write + Send>>,
        ring_table: Option<Box<dyn Write + Send>>,
    ) -> Result<(), String> {
        let params = p.project().steering;
        let axis = p.design_axis();
        let need_axis = || "--steering and --rings need --design-axis".to_string();
        if let Some(out) = steering {
            let axis = axis.clone().ok_or_else(need_axis)?;
            let o = SteeringCsv::new(axis, params, out);
            p.observe(Box::new(o)).map_err(|e| e.to_string())?;
        }
        if rings.is_some() || ring_table.is_some() {
            axis.ok_or_else(need_axis)?;
            let table = p
                .ring_table(rings.unwrap_or_default())
                .map_err(|e| e.to_string())?;
            if let Some(out) = ring_table {
                let o = RingTableCsv::new(table, out);
                p.observe(Box::new(o)).map_err(|e| e.to_string())?;
            }
        }
        Ok(())
    }
}
