//! The scene geometry sph-run records as JSON, under the `geometry` key
//! of the frames metadata and of `run.json`:
//!
//! ```json
//! {"walls": [{"points": [[0.0, 0.2], [0.0, 0.0], [0.5, 0.0]], "slip": "no_slip"}],
//!  "bounds": [[-0.02, -0.02], [2.02, 0.42]], "reference_length": 0.035,
//!  "channel": {"bed_lower": 0.0, "step_x": 0.5, "step_height": 0.032,
//!              "y1": 0.035, "yt": 0.1663, "spacing": 0.01, ...}}
//! ```
//!
//! Only `walls[].points` and a few `channel` numbers are read; other keys
//! are ignored, and `channel` may be absent (scenes other than a channel).

use std::path::Path;

use serde_json::Value;

use crate::error::{Error, Result};

/// Key of the geometry in the frames metadata and in run.json.
pub const GEOMETRY_KEY: &str = "geometry";

/// What the figures and the report need of a channel scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Channel {
    /// Bed elevation downstream of the drop \[m\].
    pub bed_lower: Option<f64>,
    /// Imposed tailwater depth above the lower bed \[m\].
    pub yt: Option<f64>,
    /// Depth and velocity of the supercritical stream at the inflow \[m\], \[m/s\].
    pub y1: Option<f64>,
    pub v1: Option<f64>,
    /// Height of the drop \[m\] (absent or 0 on a flat bed) and its station \[m\].
    pub step_height: Option<f64>,
    pub step_x: Option<f64>,
    /// Initial particle spacing \[m\].
    pub spacing: Option<f64>,
}

/// Walls (polylines, fluid on their left) and the channel numbers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Geometry {
    pub walls: Vec<Vec<(f64, f64)>>,
    pub channel: Option<Channel>,
}

fn bad(path: &Path, key: &str, message: impl Into<String>) -> Error {
    Error::BadKey {
        path: path.to_path_buf(),
        key: key.to_string(),
        message: message.into(),
    }
}

/// Parses the geometry JSON text found in `path` (for messages).
pub fn parse_geometry(path: &Path, text: &str) -> Result<Geometry> {
    let value: Value = serde_json::from_str(text).map_err(|e| bad(path, GEOMETRY_KEY, format!("not JSON: {e}")))?;
    from_value(path, &value)
}

/// Reads the geometry from an already parsed JSON value.
pub fn from_value(path: &Path, value: &Value) -> Result<Geometry> {
    let mut geometry = Geometry::default();
    if let Some(walls) = value.get("walls") {
        let walls = walls
            .as_array()
            .ok_or_else(|| bad(path, "geometry.walls", "expected an array"))?;
        for (k, wall) in walls.iter().enumerate() {
            let key = format!("geometry.walls[{k}].points");
            let points = wall
                .get("points")
                .and_then(Value::as_array)
                .ok_or_else(|| bad(path, &key, "expected an array of [x, y]"))?;
            let mut line = Vec::with_capacity(points.len());
            for p in points {
                match p.as_array().map(|a| a.as_slice()) {
                    Some([x, y]) => match (x.as_f64(), y.as_f64()) {
                        (Some(x), Some(y)) => line.push((x, y)),
                        _ => return Err(bad(path, &key, format!("{p} is not a pair of numbers"))),
                    },
                    _ => return Err(bad(path, &key, format!("{p} is not [x, y]"))),
                }
            }
            geometry.walls.push(line);
        }
    }
    if let Some(channel) = value.get("channel").filter(|c| !c.is_null()) {
        let number = |name: &str| -> Result<Option<f64>> {
            match channel.get(name) {
                None | Some(Value::Null) => Ok(None),
                Some(v) => v.as_f64().map(Some).ok_or_else(|| {
                    bad(
                        path,
                        &format!("geometry.channel.{name}"),
                        format!("{v} is not a number"),
                    )
                }),
            }
        };
        geometry.channel = Some(Channel {
            bed_lower: number("bed_lower")?,
            yt: number("yt")?,
            y1: number("y1")?,
            v1: number("v1")?,
            step_height: number("step_height")?,
            step_x: number("step_x")?,
            spacing: number("spacing")?,
        });
    }
    Ok(geometry)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_walls_and_channel_and_names_a_bad_key() {
        let p = Path::new("frames.parquet");
        let g = parse_geometry(
            p,
            r#"{"walls":[{"points":[[0,0.032],[0.5,0.032],[0.5,0],[2,0]],"slip":"no_slip"}],
                "periodic_x":null,"channel":{"bed_lower":0.0,"yt":0.1663,"spacing":0.01,"step_x":0.5,
                "step_height":0.032,"y1":0.035,"v1":1.93}}"#,
        )
        .unwrap();
        assert_eq!(g.walls, vec![vec![(0.0, 0.032), (0.5, 0.032), (0.5, 0.0), (2.0, 0.0)]]);
        let c = g.channel.unwrap();
        assert_eq!((c.bed_lower, c.yt, c.spacing), (Some(0.0), Some(0.1663), Some(0.01)));
        assert_eq!((c.y1, c.v1, c.step_height), (Some(0.035), Some(1.93), Some(0.032)));
        assert_eq!(c.step_x, Some(0.5));

        let err = parse_geometry(p, r#"{"walls":[{"points":[[0,"a"]]}]}"#).unwrap_err();
        assert_eq!(
            err.to_string(),
            "frames.parquet: key `geometry.walls[0].points`: [0,\"a\"] is not a pair of numbers"
        );
        assert!(parse_geometry(p, "{")
            .unwrap_err()
            .to_string()
            .contains("key `geometry`: not JSON"));
        assert_eq!(parse_geometry(p, "{}").unwrap(), Geometry::default());
    }
}
