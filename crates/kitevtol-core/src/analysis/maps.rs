//! Equilibrium maps over a grid, the data of the paper's figures 4 (parking: pitch Θ_t × wind
//! v_w), 5 and 6 (reel speed v_ro × wind v_w at fixed pitch). Rows are wind speeds, columns
//! the other axis, row-major. Each cell is solved independently by the same solver as
//! [`super::equilibrium::equilibria`] (bit-identical values), rows in parallel with rayon; the
//! result does not depend on the number of threads.
//!
//! **Which root is shown**: the highest elevation (the last of the sorted roots). For the
//! paper's kite, wherever there are two roots the higher one is the statically stable one
//! (tested), so the map shows the equilibrium a parked kite would settle into. The number of
//! roots of every cell is returned alongside. Cells without a feasible root hold NaN.

use super::equilibrium::{Equilibrium, check_pitch, check_reel_speed, check_wind};
use crate::error::{Error, Result};
use crate::model::point_kite::PointKite;
use crate::model::point_kite_equilibria::Scan;
use rayon::prelude::*;

/// Largest number of cells of one map.
pub const MAX_CELLS: usize = 50_000_000;

/// An equilibrium map: `rows` wind speeds × `cols` values of the other axis, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumMap {
    /// Number of rows (wind speeds).
    pub rows: usize,
    /// Number of columns (pitch angles or reel speeds).
    pub cols: usize,
    /// Highest feasible elevation β [rad] of each cell, NaN where there is none.
    pub elevation: Vec<f64>,
    /// Number of feasible equilibria of each cell (0, 1, 2, …).
    pub root_count: Vec<u8>,
}

fn check_axis(field: &str, values: &[f64], check: fn(&str, f64) -> Result<()>) -> Result<()> {
    values
        .iter()
        .enumerate()
        .try_for_each(|(i, &v)| check(&format!("{field}[{i}]"), v))
}

fn check_size(rows: usize, cols: usize) -> Result<()> {
    if rows.saturating_mul(cols) > MAX_CELLS {
        return Err(Error::config(
            "grid",
            format!("{rows} x {cols}"),
            format!("at most {MAX_CELLS} cells"),
        ));
    }
    Ok(())
}

/// Solves every cell; `cell(row, col, out)` fills the roots of one cell.
fn fill(
    rows: usize,
    cols: usize,
    cell: impl Fn(usize, usize, &mut Vec<Equilibrium>) + Sync,
) -> EquilibriumMap {
    let mut elevation = vec![f64::NAN; rows * cols];
    let mut root_count = vec![0u8; rows * cols];
    if cols > 0 {
        elevation
            .par_chunks_mut(cols)
            .zip(root_count.par_chunks_mut(cols))
            .enumerate()
            .for_each_init(
                || Vec::with_capacity(2),
                |out, (row, (elev_row, count_row))| {
                    for col in 0..cols {
                        cell(row, col, out);
                        count_row[col] = out.len().min(u8::MAX as usize) as u8;
                        if let Some(e) = out.last() {
                            elev_row[col] = e.elevation;
                        }
                    }
                },
            );
    }
    EquilibriumMap {
        rows,
        cols,
        elevation,
        root_count,
    }
}

/// Parking map (figure 4): rows `winds` v_w [m/s], columns `pitches` Θ_t [rad], v_ro = 0.
pub fn parking_map(kite: &PointKite, winds: &[f64], pitches: &[f64]) -> Result<EquilibriumMap> {
    check_axis("v_w", winds, check_wind)?;
    check_axis("pitch", pitches, check_pitch)?;
    check_size(winds.len(), pitches.len())?;
    let scans: Vec<Scan> = pitches.par_iter().map(|&p| Scan::new(kite, p)).collect();
    Ok(fill(winds.len(), pitches.len(), |row, col, out| {
        scans[col].solve(&kite.flow(winds[row], 0.0), out)
    }))
}

/// Reel map (figures 5, 6): rows `winds` v_w [m/s], columns `reel_speeds` v_ro [m/s], at
/// pitch Θ_t = `pitch` [rad].
pub fn reel_map(
    kite: &PointKite,
    winds: &[f64],
    reel_speeds: &[f64],
    pitch: f64,
) -> Result<EquilibriumMap> {
    check_axis("v_w", winds, check_wind)?;
    check_axis("v_ro", reel_speeds, check_reel_speed)?;
    check_pitch("pitch", pitch)?;
    check_size(winds.len(), reel_speeds.len())?;
    let scan = Scan::new(kite, pitch);
    Ok(fill(winds.len(), reel_speeds.len(), |row, col, out| {
        scan.solve(&kite.flow(winds[row], reel_speeds[col]), out)
    }))
}
