//! The channel description carried by `frames.parquet`.
//!
//! sph-run writes the scene geometry as JSON under the key-value metadata
//! key [`GEOMETRY_KEY`]; a channel-flow scene has a `channel` object in it:
//!
//! ```json
//! {"walls": [...], "bounds": [[-0.2,-0.1],[2.2,0.5]], "reference_length": 0.035,
//!  "channel": {"x_inflow":0.045,"x_outflow":1.955,"bed_lower":0.0,"step_x":0.5,
//!              "step_height":0.032,"y1":0.035,"v1":1.93,"yt":0.1663,"vt":0.406,
//!              "spacing":0.01,"h":0.015}}
//! ```
//!
//! Only `channel` is read. The bed is `bed_lower + step_height` for
//! `x < step_x` and `bed_lower` for `x >= step_x`; a null (or absent)
//! `step_x` means a flat bed at `bed_lower` (then `step_height` may be
//! absent). `vt` is optional. Flow is from left to right, gravity along -y.

use serde_json::Value;

/// Metadata key holding the scene geometry JSON.
pub const GEOMETRY_KEY: &str = "geometry";

/// Gravitational acceleration \[m/s^2\] used for the jet trajectory below
/// the drop and the hydrostatic extrapolation of pressure to the bed.
pub const GRAVITY: f64 = 9.81;

/// Geometry and nominal flow of an open-channel scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Upstream end of the fluid region (downstream edge of the inflow layer) \[m\].
    pub x_inflow: f64,
    /// Downstream end of the fluid region (upstream edge of the outflow layer) \[m\].
    pub x_outflow: f64,
    /// Elevation of the bed downstream of the drop \[m\].
    pub bed_lower: f64,
    /// Position of the drop's face \[m\]; `None`: flat bed.
    pub step_x: Option<f64>,
    /// Height of the drop \[m\] (0 for a flat bed).
    pub step_height: f64,
    /// Supercritical inflow depth \[m\].
    pub y1: f64,
    /// Inflow velocity \[m/s\].
    pub v1: f64,
    /// Tailwater depth above the lower bed \[m\].
    pub yt: f64,
    /// Tailwater velocity \[m/s\], if given.
    pub vt: Option<f64>,
    /// Initial particle spacing \[m\].
    pub spacing: f64,
    /// Smoothing length \[m\] (kernel support `2h`).
    pub h: f64,
}

/// Why the geometry could not be read: the offending key (dotted path) and
/// what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GeometryError {
    pub key: String,
    pub message: String,
}

impl GeometryError {
    fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }
}

fn number(channel: &serde_json::Map<String, Value>, name: &str) -> Result<Option<f64>, GeometryError> {
    let key = format!("{GEOMETRY_KEY}.channel.{name}");
    match channel.get(name) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Number(n)) => match n.as_f64() {
            Some(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(GeometryError::new(key, format!("{n} is not a finite number"))),
        },
        Some(other) => Err(GeometryError::new(key, format!("expected a number, found {other}"))),
    }
}

fn required(channel: &serde_json::Map<String, Value>, name: &str) -> Result<f64, GeometryError> {
    number(channel, name)?.ok_or_else(|| GeometryError::new(format!("{GEOMETRY_KEY}.channel.{name}"), "missing"))
}

impl Channel {
    /// Reads the `channel` object of the geometry JSON and checks that it
    /// describes a usable channel.
    pub fn from_geometry_json(text: &str) -> Result<Self, GeometryError> {
        let value: Value =
            serde_json::from_str(text).map_err(|e| GeometryError::new(GEOMETRY_KEY, format!("not valid JSON: {e}")))?;
        let Value::Object(root) = value else {
            return Err(GeometryError::new(GEOMETRY_KEY, "expected a JSON object"));
        };
        let channel = match root.get("channel") {
            Some(Value::Object(c)) => c,
            None | Some(Value::Null) => {
                return Err(GeometryError::new(
                    format!("{GEOMETRY_KEY}.channel"),
                    "missing (the scene is not an open channel with inflow and outflow)",
                ))
            }
            Some(other) => {
                return Err(GeometryError::new(
                    format!("{GEOMETRY_KEY}.channel"),
                    format!("expected an object, found {other}"),
                ))
            }
        };
        let step_x = number(channel, "step_x")?;
        let step_height = match step_x {
            Some(_) => required(channel, "step_height")?,
            None => 0.0,
        };
        let c = Channel {
            x_inflow: required(channel, "x_inflow")?,
            x_outflow: required(channel, "x_outflow")?,
            bed_lower: required(channel, "bed_lower")?,
            step_x,
            step_height,
            y1: required(channel, "y1")?,
            v1: required(channel, "v1")?,
            yt: required(channel, "yt")?,
            vt: number(channel, "vt")?,
            spacing: required(channel, "spacing")?,
            h: required(channel, "h")?,
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks the relations the analysis relies on.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let key = |name: &str| format!("{GEOMETRY_KEY}.channel.{name}");
        let positive = [
            ("spacing", self.spacing),
            ("h", self.h),
            ("y1", self.y1),
            ("v1", self.v1),
            ("yt", self.yt),
        ];
        for (name, v) in positive {
            if v <= 0.0 {
                return Err(GeometryError::new(key(name), format!("{v} must be positive")));
            }
        }
        if self.step_height < 0.0 {
            return Err(GeometryError::new(
                key("step_height"),
                format!("{} must not be negative", self.step_height),
            ));
        }
        if self.yt <= self.y1 {
            return Err(GeometryError::new(
                key("yt"),
                format!(
                    "tailwater depth {} must exceed the inflow depth y1 = {}",
                    self.yt, self.y1
                ),
            ));
        }
        if self.x_outflow - self.x_inflow < 8.0 * self.h {
            return Err(GeometryError::new(
                key("x_outflow"),
                format!(
                    "fluid region {}..{} is shorter than 8 h = {}",
                    self.x_inflow,
                    self.x_outflow,
                    8.0 * self.h
                ),
            ));
        }
        Ok(())
    }

    /// Bed elevation at `x` \[m\].
    pub fn bed(&self, x: f64) -> f64 {
        match self.step_x {
            Some(sx) if x < sx => self.bed_lower + self.step_height,
            _ => self.bed_lower,
        }
    }

    /// Bed elevation upstream of the drop \[m\].
    pub fn upper_bed(&self) -> f64 {
        match self.step_x {
            Some(_) => self.bed_lower + self.step_height,
            None => self.bed_lower,
        }
    }

    /// Unit discharge of the inflow `q = v1 y1` \[m^2/s\].
    pub fn unit_discharge(&self) -> f64 {
        self.v1 * self.y1
    }

    /// Tailwater surface elevation `bed_lower + yt` \[m\].
    pub fn tailwater_surface(&self) -> f64 {
        self.bed_lower + self.yt
    }

    /// Elevation of the undisturbed supercritical surface at `x` \[m\]:
    /// `bed + y1` upstream of the drop; below it, the free-fall trajectory
    /// of the jet's surface `upper_bed + y1 - g (x - step_x)^2 / (2 v1^2)`,
    /// never lower than `bed_lower + y1`.
    pub fn supercritical_surface(&self, x: f64) -> f64 {
        match self.step_x {
            Some(sx) if x >= sx => {
                let dx = x - sx;
                let fall = GRAVITY * dx * dx / (2.0 * self.v1 * self.v1);
                (self.upper_bed() + self.y1 - fall).max(self.bed_lower + self.y1)
            }
            _ => self.bed(x) + self.y1,
        }
    }

    /// Number of surface columns of width `spacing` between inflow and outflow.
    pub fn column_count(&self) -> usize {
        ((self.x_outflow - self.x_inflow) / self.spacing + 1e-9).floor() as usize
    }

    /// Centre of surface column `i` \[m\].
    pub fn column_x(&self, i: usize) -> f64 {
        self.x_inflow + (i as f64 + 0.5) * self.spacing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T1: &str = r#"{"walls":[{"points":[[-0.1,0.032],[0.5,0.032],[0.5,0.0],[2.1,0.0]],"slip":"no_slip"}],
 "periodic_x":null,"periodic_y":null,"bounds":[[-0.2,-0.1],[2.2,0.5]],"reference_length":0.035,
 "channel":{"x_inflow":0.045,"x_outflow":1.955,"bed_lower":0.0,"step_x":0.5,"step_height":0.032,
            "y1":0.035,"v1":1.93,"yt":0.1663,"vt":0.406,"spacing":0.01,"h":0.015}}"#;

    #[test]
    fn reads_the_t1_geometry() {
        let c = Channel::from_geometry_json(T1).unwrap();
        assert_eq!(c.step_x, Some(0.5));
        assert_eq!(c.vt, Some(0.406));
        assert_eq!(c.bed(0.499), 0.032);
        assert_eq!(c.bed(0.5), 0.0);
        assert_eq!(c.upper_bed(), 0.032);
        assert!((c.unit_discharge() - 1.93 * 0.035).abs() < 1e-15);
        assert_eq!(c.column_count(), 191);
        assert!((c.column_x(0) - 0.05).abs() < 1e-15);
        // The jet's surface leaves the step at upper bed + y1 and falls to lower bed + y1.
        assert!((c.supercritical_surface(0.3) - 0.067).abs() < 1e-15);
        assert!((c.supercritical_surface(0.5) - 0.067).abs() < 1e-15);
        let dx: f64 = 0.1;
        let expected = 0.067 - GRAVITY * dx * dx / (2.0 * 1.93 * 1.93);
        assert!((c.supercritical_surface(0.6) - expected).abs() < 1e-15);
        assert!((c.supercritical_surface(1.5) - 0.035).abs() < 1e-15);
    }

    #[test]
    fn null_step_is_a_flat_bed() {
        let text = T1.replace(r#""step_x":0.5,"step_height":0.032,"#, r#""step_x":null,"#);
        let c = Channel::from_geometry_json(&text).unwrap();
        assert_eq!(c.step_x, None);
        assert_eq!(c.bed(0.1), 0.0);
        assert_eq!(c.bed(1.0), 0.0);
        assert!((c.supercritical_surface(0.7) - 0.035).abs() < 1e-15);
    }

    #[test]
    fn errors_name_the_key() {
        let no_channel = r#"{"walls":[],"channel":null}"#;
        let e = Channel::from_geometry_json(no_channel).unwrap_err();
        assert_eq!(e.key, "geometry.channel");

        let e = Channel::from_geometry_json(&T1.replace(r#""y1":0.035,"#, "")).unwrap_err();
        assert_eq!(e, GeometryError::new("geometry.channel.y1", "missing"));

        let e = Channel::from_geometry_json(&T1.replace(r#""h":0.015"#, r#""h":"0.015""#)).unwrap_err();
        assert_eq!(e.key, "geometry.channel.h");
        assert!(e.message.contains("expected a number"), "{}", e.message);

        let e = Channel::from_geometry_json(&T1.replace(r#""yt":0.1663"#, r#""yt":0.03"#)).unwrap_err();
        assert_eq!(e.key, "geometry.channel.yt");

        let e = Channel::from_geometry_json("{not json").unwrap_err();
        assert_eq!(e.key, "geometry");
        assert!(!e.message.contains('\n'));
    }
}
