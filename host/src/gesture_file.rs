//! The gesture file: a stroke written by hand or by [`save`], for
//! `cet evolve --gesture`. (The window's gesture tool does not save or load
//! these yet; [`save`] is the format it is to write.)
//!
//! ```toml
//! algorithm = "shape"   # or "direction-speed" or "distance"; optional
//!                       # (a file that names none means "direction-speed",
//!                       # the default before "shape" existed)
//! points = [[-0.5, 1.2, 0.0], [-0.4, 1.3, 0.05], [-0.3, 1.2, 0.1]]  # x, y, seconds
//! # 3D species only, optional: the view plane the stroke was drawn on
//! origin = [0.0, 0.0, 0.0]
//! right = [1.0, 0.0, 0.0]
//! up = [0.0, 1.0, 0.0]
//! ```
//!
//! Points are in the species' view coordinates (for plane species the picture
//! space, for 3D species the view plane given by `origin`, `right`, `up`;
//! without them, the world's x/y plane) and their times in seconds since the
//! stroke began, never decreasing.

use std::{fs, path::Path};

use phenotype_api::{Gesture, GestureAlgorithm, GesturePoint, Point3};
use serde::{Deserialize, Serialize};

/// The file's contents, as written.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GestureToml {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    algorithm: Option<String>,
    points: Vec<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    origin: Option<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    right: Option<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    up: Option<[f32; 3]>,
}

/// The algorithm's name in files and on the command line.
pub fn algorithm_name(a: GestureAlgorithm) -> &'static str {
    if a == GestureAlgorithm::ABSOLUTE_DISTANCE {
        "distance"
    } else if a == GestureAlgorithm::SHAPE {
        "shape"
    } else {
        "direction-speed"
    }
}

/// The algorithm a name stands for.
pub fn parse_algorithm(name: &str) -> Result<GestureAlgorithm, String> {
    match name {
        "direction-speed" => Ok(GestureAlgorithm::DIRECTION_SPEED),
        "distance" => Ok(GestureAlgorithm::ABSOLUTE_DISTANCE),
        "shape" => Ok(GestureAlgorithm::SHAPE),
        other => Err(format!(
            "unknown gesture algorithm `{other}`: expected `shape`, `direction-speed` or \
             `distance`"
        )),
    }
}

fn point(v: [f32; 3]) -> Point3 {
    Point3::new(v[0], v[1], v[2])
}

fn array(p: Point3) -> [f32; 3] {
    [p.x, p.y, p.z]
}

/// Reads and checks a gesture file; every error names the file and what is
/// wrong.
pub fn load(path: &Path) -> Result<Gesture, String> {
    let at = |what: String| format!("{}: {what}", path.display());
    let text = fs::read_to_string(path).map_err(|e| at(format!("cannot read it: {e}")))?;
    from_toml(&text).map_err(at)
}

/// Reads and checks a gesture file's text ([`to_toml`]'s); the error says
/// what is wrong.
pub fn from_toml(text: &str) -> Result<Gesture, String> {
    let at = |what: String| what;
    let file: GestureToml = toml::from_str(text).map_err(|e| at(e.to_string()))?;
    let algorithm = match &file.algorithm {
        Some(name) => parse_algorithm(name).map_err(at)?,
        // Files from before `shape` keep the meaning they were written with.
        None => GestureAlgorithm::DIRECTION_SPEED,
    };
    if file.points.len() < 2 {
        return Err(at(format!(
            "a gesture needs at least two points, this one has {}",
            file.points.len()
        )));
    }
    let mut last_t = f32::NEG_INFINITY;
    for (i, p) in file.points.iter().enumerate() {
        if p.iter().any(|v| !v.is_finite()) {
            return Err(at(format!("point {} is not finite: {p:?}", i + 1)));
        }
        if p[2] < last_t {
            return Err(at(format!(
                "point {}: time {} s comes before the previous point's {last_t} s",
                i + 1,
                p[2]
            )));
        }
        last_t = p[2];
    }
    let mut gesture = Gesture::on_plane(
        file.points.iter().map(|p| GesturePoint {
            x: p[0],
            y: p[1],
            t: p[2],
        }),
        algorithm,
    );
    for (name, value, slot) in [
        ("origin", file.origin, &mut gesture.origin),
        ("right", file.right, &mut gesture.right),
        ("up", file.up, &mut gesture.up),
    ] {
        if let Some(v) = value {
            if v.iter().any(|c| !c.is_finite()) {
                return Err(at(format!("`{name}` is not finite: {v:?}")));
            }
            *slot = point(v);
        }
    }
    let len = |p: Point3| (p.x * p.x + p.y * p.y + p.z * p.z).sqrt();
    let (r, u) = (gesture.right, gesture.up);
    for (name, v) in [("right", r), ("up", u)] {
        if (len(v) - 1.0).abs() > 1e-3 {
            return Err(at(format!(
                "`{name}` must be a unit vector, its length is {}",
                len(v)
            )));
        }
    }
    if (r.x * u.x + r.y * u.y + r.z * u.z).abs() > 1e-3 {
        return Err(at("`right` and `up` must be perpendicular".into()));
    }
    Ok(gesture)
}

/// The file's text for `gesture`.
pub fn to_toml(gesture: &Gesture) -> Result<String, String> {
    let file = GestureToml {
        algorithm: Some(algorithm_name(gesture.algorithm).to_owned()),
        points: gesture.points.iter().map(|p| [p.x, p.y, p.t]).collect(),
        origin: Some(array(gesture.origin)),
        right: Some(array(gesture.right)),
        up: Some(array(gesture.up)),
    };
    toml::to_string(&file).map_err(|e| e.to_string())
}

/// Writes `gesture` to `path` (through a temporary file and a rename, so a
/// failed save leaves any earlier file intact).
pub fn save(path: &Path, gesture: &Gesture) -> Result<(), String> {
    let text = to_toml(gesture).map_err(|e| format!("{}: {e}", path.display()))?;
    let tmp = path.with_extension("toml.tmp");
    fs::write(&tmp, text)
        .and_then(|()| fs::rename(&tmp, path))
        .map_err(|e| format!("{}: cannot write it: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        let dir = tempfile::tempdir().expect("a scratch folder");
        let path = dir.path().join("g.toml");
        fs::write(&path, text).expect("written");
        (dir, path)
    }

    #[test]
    fn a_saved_gesture_loads_back_the_same() {
        let g = Gesture {
            origin: Point3::new(1.0, 0.5, -2.0),
            right: Point3::new(0.0, 0.0, 1.0),
            ..Gesture::on_plane(
                [(0.0, 1.0, 0.0), (0.2, 1.1, 0.05), (0.4, 0.9, 0.1)]
                    .map(|(x, y, t)| GesturePoint { x, y, t }),
                GestureAlgorithm::ABSOLUTE_DISTANCE,
            )
        };
        let dir = tempfile::tempdir().expect("a scratch folder");
        let path = dir.path().join("stroke.toml");
        save(&path, &g).expect("saved");
        assert_eq!(load(&path), Ok(g));
    }

    #[test]
    fn every_algorithm_has_a_name_that_reads_back() {
        for a in [
            GestureAlgorithm::SHAPE,
            GestureAlgorithm::DIRECTION_SPEED,
            GestureAlgorithm::ABSOLUTE_DISTANCE,
        ] {
            assert_eq!(parse_algorithm(algorithm_name(a)), Ok(a));
        }
        let (_d, path) = write("algorithm = \"shape\"\npoints = [[0, 1, 0], [0.1, 1.2, 0.05]]\n");
        assert_eq!(
            load(&path).map(|g| g.algorithm),
            Ok(GestureAlgorithm::SHAPE)
        );
    }

    #[test]
    fn a_hand_written_plane_gesture_loads() {
        let (_d, path) = write("points = [[0, 1, 0], [0.1, 1.2, 0.05]]\n");
        let g = load(&path).expect("loads");
        assert_eq!(g.points.len(), 2);
        assert_eq!(g.algorithm, GestureAlgorithm::DIRECTION_SPEED);
        assert_eq!(g.up, Point3::new(0.0, 1.0, 0.0));
    }

    #[test]
    fn bad_gesture_files_say_what_is_wrong() {
        for (text, says) in [
            ("points = [[0, 1, 0]]", "at least two points"),
            ("points = [[0, 1, 0.5], [0, 1, 0.2]]", "point 2: time 0.2"),
            (
                "points = [[0, 1, 0], [0, 1, 1]]\nalgorithm = \"fast\"",
                "unknown gesture algorithm",
            ),
            (
                "points = [[0, 1, 0], [0, 1, 1]]\nright = [2, 0, 0]",
                "`right` must be a unit",
            ),
            (
                "points = [[0, 1, 0], [0, 1, 1]]\nright = [0, 1, 0]",
                "perpendicular",
            ),
            (
                "points = [[0, 1, 0], [0, 1, 1]]\nspeed = 3",
                "unknown field",
            ),
            ("points = \"none\"", "invalid type"),
        ] {
            let (_d, path) = write(text);
            let e = load(&path).expect_err(text);
            assert!(e.contains("g.toml") && e.contains(says), "{text}: {e}");
        }
        let e = load(Path::new("/no/such/gesture.toml")).expect_err("missing");
        assert!(e.contains("/no/such/gesture.toml: cannot read it"), "{e}");
    }
}
