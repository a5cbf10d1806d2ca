//! A [`Scene`] as binary glTF 2.0 (`.glb`), written with `gltf-json`: one
//! node per part with its name, its transform in its parent's node (the
//! hand's links nest as the kinematic tree under a `hand` node at the palm
//! pose) and its own material (a PBR base colour; the friction cones are
//! translucent). Every mesh is a non-indexed triangle list with flat
//! normals, in metres.
//!
//! The container follows the glTF 2.0 specification's binary format: a
//! 12-byte header (`glTF`, version 2, total length), a JSON chunk padded
//! with spaces and a BIN chunk padded with zeros, each to 4 bytes.

use std::collections::BTreeMap;

use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;

use super::{Scene, Triangle};
use crate::error::GraspError;

/// The scene as the bytes of a `.glb` file.
pub fn to_glb(scene: &Scene) -> Result<Vec<u8>, GraspError> {
    let mut root = json::Root {
        asset: json::Asset {
            generator: Some(format!("mixcone-grasp {}", env!("CARGO_PKG_VERSION"))),
            ..Default::default()
        },
        ..Default::default()
    };
    let buffer = root.push(json::Buffer {
        byte_length: USize64(0),
        extensions: None,
        extras: Default::default(),
        name: None,
        uri: None,
    });
    let mut bin: Vec<u8> = Vec::new();
    let mut nodes: Vec<json::Index<json::Node>> = Vec::with_capacity(scene.parts.len());
    let mut children: Vec<Vec<json::Index<json::Node>>> = vec![Vec::new(); scene.parts.len()];
    for part in &scene.parts {
        let mesh = (!part.triangles.is_empty()).then(|| {
            mesh_of(
                &mut root,
                &mut bin,
                buffer,
                &part.name,
                &part.triangles,
                part.colour,
            )
        });
        let q = part.pose.rotation.coords;
        let t = part.pose.translation.vector;
        nodes.push(root.push(json::Node {
            name: Some(part.name.clone()),
            mesh,
            translation: Some([t.x as f32, t.y as f32, t.z as f32]),
            rotation: Some(json::scene::UnitQuaternion([
                q.x as f32, q.y as f32, q.z as f32, q.w as f32,
            ])),
            ..Default::default()
        }));
    }
    let mut top = Vec::new();
    for (k, part) in scene.parts.iter().enumerate() {
        match part.parent {
            Some(p) => children[p].push(nodes[k]),
            None => top.push(nodes[k]),
        }
    }
    for (k, kids) in children.into_iter().enumerate() {
        if !kids.is_empty() {
            root.nodes[nodes[k].value()].children = Some(kids);
        }
    }
    let scene_index = root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: Some("grasp".into()),
        nodes: top,
    });
    root.scene = Some(scene_index);
    root.buffers[buffer.value()].byte_length = USize64::from(bin.len());
    let text = json::serialize::to_string(&root).map_err(|e| GraspError::Input {
        what: "scene.glb".into(),
        message: format!("the scene does not serialise: {e}"),
    })?;
    Ok(container(text.into_bytes(), bin))
}

/// A mesh of `triangles` with its own material; its positions and flat
/// normals go to the end of `bin`.
fn mesh_of(
    root: &mut json::Root,
    bin: &mut Vec<u8>,
    buffer: json::Index<json::Buffer>,
    name: &str,
    triangles: &[Triangle],
    colour: [f32; 4],
) -> json::Index<json::Mesh> {
    let mut positions: Vec<[f32; 3]> = Vec::with_capacity(3 * triangles.len());
    let mut normals: Vec<[f32; 3]> = Vec::with_capacity(3 * triangles.len());
    for t in triangles {
        let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
        let n = n.try_normalize(1e-300).unwrap_or(nalgebra::Vector3::z());
        for p in t {
            positions.push([p.x as f32, p.y as f32, p.z as f32]);
            normals.push([n.x as f32, n.y as f32, n.z as f32]);
        }
    }
    let (lo, hi) = bounds(&positions);
    let position = accessor(root, bin, buffer, &positions, Some((lo, hi)));
    let normal = accessor(root, bin, buffer, &normals, None);
    let translucent = colour[3] < 1.0;
    let material = root.push(json::Material {
        name: Some(name.to_string()),
        alpha_mode: Valid(if translucent {
            json::material::AlphaMode::Blend
        } else {
            json::material::AlphaMode::Opaque
        }),
        double_sided: translucent,
        pbr_metallic_roughness: json::material::PbrMetallicRoughness {
            base_color_factor: json::material::PbrBaseColorFactor(colour),
            metallic_factor: json::material::StrengthFactor(0.0),
            roughness_factor: json::material::StrengthFactor(0.7),
            ..Default::default()
        },
        ..Default::default()
    });
    let attributes = BTreeMap::from([
        (Valid(json::mesh::Semantic::Positions), position),
        (Valid(json::mesh::Semantic::Normals), normal),
    ]);
    root.push(json::Mesh {
        extensions: None,
        extras: Default::default(),
        name: Some(name.to_string()),
        primitives: vec![json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices: None,
            material: Some(material),
            mode: Valid(json::mesh::Mode::Triangles),
            targets: None,
        }],
        weights: None,
    })
}

/// An accessor of `Vec3` floats in a buffer view of its own at the end of
/// `bin` (aligned to 4 bytes).
fn accessor(
    root: &mut json::Root,
    bin: &mut Vec<u8>,
    buffer: json::Index<json::Buffer>,
    values: &[[f32; 3]],
    bounds: Option<([f32; 3], [f32; 3])>,
) -> json::Index<json::Accessor> {
    let offset = bin.len();
    for v in values {
        for c in v {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let view = root.push(json::buffer::View {
        buffer,
        byte_length: USize64::from(bin.len() - offset),
        byte_offset: Some(USize64::from(offset)),
        byte_stride: None,
        extensions: None,
        extras: Default::default(),
        name: None,
        target: Some(Valid(json::buffer::Target::ArrayBuffer)),
    });
    root.push(json::Accessor {
        buffer_view: Some(view),
        byte_offset: None,
        count: USize64::from(values.len()),
        component_type: Valid(json::accessor::GenericComponentType(
            json::accessor::ComponentType::F32,
        )),
        extensions: None,
        extras: Default::default(),
        type_: Valid(json::accessor::Type::Vec3),
        min: bounds.map(|(lo, _)| json::Value::from(lo.to_vec())),
        max: bounds.map(|(_, hi)| json::Value::from(hi.to_vec())),
        name: None,
        normalized: false,
        sparse: None,
    })
}

fn bounds(points: &[[f32; 3]]) -> ([f32; 3], [f32; 3]) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in points {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    (lo, hi)
}

/// The binary container: header, JSON chunk, BIN chunk.
fn container(mut text: Vec<u8>, mut bin: Vec<u8>) -> Vec<u8> {
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
