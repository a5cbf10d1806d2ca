//! Three shaded orthographic views of a [`Scene`] (from above, the front
//! and the side of the object's frame) in one PNG, drawn far to near
//! (the painter's algorithm) with each triangle lit by its normal's angle
//! to the view; the object is see-through.

use std::path::Path;

use nalgebra::{Point3, Vector3};
use plotters::prelude::*;

use super::Scene;
use crate::error::GraspError;

/// Pixels per view.
const VIEW: u32 = 420;

/// A view: its title, the scene axes drawn right and up, and the direction
/// towards the viewer.
struct View {
    title: &'static str,
    right: Vector3<f64>,
    up: Vector3<f64>,
    towards: Vector3<f64>,
}

fn views() -> [View; 3] {
    [
        View {
            title: "from above (x right, y up)",
            right: Vector3::x(),
            up: Vector3::y(),
            towards: Vector3::z(),
        },
        View {
            title: "front (x right, z up)",
            right: Vector3::x(),
            up: Vector3::z(),
            towards: -Vector3::y(),
        },
        View {
            title: "side (y right, z up)",
            right: Vector3::y(),
            up: Vector3::z(),
            towards: Vector3::x(),
        },
    ]
}

/// Writes the three views of `scene` side by side to `path` (PNG).
pub fn write_png(scene: &Scene, title: &str, path: &Path) -> Result<(), GraspError> {
    crate::report::plots::register_fonts();
    draw(scene, title, path).map_err(|message| GraspError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(message),
    })
}

/// A triangle ready to draw: its corners in scene coordinates, colour and
/// opacity.
struct Flat {
    corners: [Point3<f64>; 3],
    colour: [f32; 4],
}

fn draw(scene: &Scene, title: &str, path: &Path) -> Result<(), String> {
    let poses = scene.world_poses();
    // the object (the first part) is drawn see-through, so that the
    // contacts and the fingers behind it show
    let flats: Vec<Flat> = scene
        .parts
        .iter()
        .zip(&poses)
        .enumerate()
        .flat_map(|(k, (part, pose))| {
            let mut colour = part.colour;
            if k == 0 {
                colour[3] = colour[3].min(0.55);
            }
            part.triangles.iter().map(move |t| Flat {
                corners: t.map(|p| pose * p),
                colour,
            })
        })
        .collect();
    let (centre, extent) = frame_of(&flats);
    let root = BitMapBackend::new(path, (3 * VIEW, VIEW + 60)).into_drawing_area();
    let e = |e: DrawingAreaErrorKind<_>| format!("{e}");
    root.fill(&WHITE).map_err(e)?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(e)?;
    for (k, view) in views().iter().enumerate() {
        let area = root
            .clone()
            .shrink(((k as u32 * VIEW) as i32, 0), (VIEW, VIEW + 30));
        area.draw(&Text::new(view.title, (10, 4), ("sans-serif", 15)))
            .map_err(e)?;
        let pixel = |p: &Point3<f64>| {
            let c = p - centre;
            let half = VIEW as f64 / 2.0;
            let scale = 0.92 * half / extent;
            (
                (half + c.dot(&view.right) * scale) as i32,
                (half + 25.0 - c.dot(&view.up) * scale) as i32,
            )
        };
        let mut order: Vec<(f64, &Flat)> = flats
            .iter()
            .map(|f| {
                let depth = f
                    .corners
                    .iter()
                    .map(|p| p.coords.dot(&view.towards))
                    .sum::<f64>();
                (depth, f)
            })
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, f) in order {
            let [a, b, c] = &f.corners;
            let Some(n) = (b - a).cross(&(c - a)).try_normalize(1e-300) else {
                continue;
            };
            let light = 0.35 + 0.65 * n.dot(&view.towards).abs();
            let shade = |c: f32| (255.0 * (c as f64 * light).clamp(0.0, 1.0)) as u8;
            let colour = RGBAColor(
                shade(f.colour[0]),
                shade(f.colour[1]),
                shade(f.colour[2]),
                f.colour[3] as f64,
            );
            area.draw(&Polygon::new(
                f.corners.iter().map(pixel).collect::<Vec<_>>(),
                colour.filled(),
            ))
            .map_err(e)?;
        }
    }
    root.present().map_err(e)
}

/// The centre and half-extent of everything drawn.
fn frame_of(flats: &[Flat]) -> (Point3<f64>, f64) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in flats.iter().flat_map(|f| f.corners.iter()) {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    if !lo.iter().all(|v| v.is_finite()) {
        return (Point3::origin(), 1.0);
    }
    let centre = Point3::from((lo + hi) / 2.0);
    let extent = ((hi - lo) / 2.0).max().max(1e-9);
    (centre, extent)
}
