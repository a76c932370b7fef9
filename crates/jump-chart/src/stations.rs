//! Choosing the stations (distances d from the time-averaged toe) to draw.

use std::path::Path;

use crate::error::{Error, Result};
use crate::paper::STATIONS;
use crate::table::{same_station, station_name};

/// The stations to draw of a signal available at `available` \[m\]:
/// `requested` ones (each must exist), else the paper's 7, 10, 20 and
/// 100 cm where present, else all.
pub fn select_stations(path: &Path, signal: &str, available: &[f64], requested: Option<&[f64]>) -> Result<Vec<f64>> {
    if let Some(requested) = requested {
        return requested
            .iter()
            .map(|&want| {
                available
                    .iter()
                    .copied()
                    .find(|&d| same_station(Some(d), Some(want)))
                    .ok_or_else(|| Error::NoData {
                        path: path.to_path_buf(),
                        what: format!(
                            "no `{signal}` at {} (stations: {})",
                            station_name(Some(want)),
                            list(available)
                        ),
                    })
            })
            .collect();
    }
    let paper: Vec<f64> = available
        .iter()
        .copied()
        .filter(|&d| STATIONS.iter().any(|&s| same_station(Some(d), Some(s))))
        .collect();
    Ok(if paper.is_empty() { available.to_vec() } else { paper })
}

fn list(stations: &[f64]) -> String {
    if stations.is_empty() {
        return "none".to_string();
    }
    stations.iter().map(|d| format!("{d}")).collect::<Vec<_>>().join(", ")
}

/// A station as a panel caption, in cm like the paper.
pub fn station_caption(d: f64) -> String {
    format!("d = {} cm", crate::svg::short_number(d * 100.0))
}
