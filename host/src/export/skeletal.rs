//! Skeletal animation out of a clip: BVH (motion capture's plain text, read
//! by Blender, Maya, MotionBuilder) and glTF 2.0 (a node hierarchy with
//! rotation and translation samplers, a skin and a stick mesh, so an
//! importer builds an armature with something to see on it).
//!
//! Both come from the species' own skeleton and poses: joint `j`'s place in
//! the world is its parent's place plus its parent's world rotation applied
//! to its offset, its world rotation its parent's times its own
//! ([`forward_kinematics`]); the root's place is the pose's root position.

use std::fmt::Write as _;

use glam::{EulerRot, Mat4, Quat, Vec3};
use phenotype_api::{Joint, Point3, Rotation, NO_PARENT};

use super::clip::Clip;

fn vec3(p: Point3) -> Vec3 {
    Vec3::new(p.x, p.y, p.z)
}

fn quat(r: Rotation) -> Quat {
    Quat::from_xyzw(r.x, r.y, r.z, r.w).normalize()
}

/// Every joint's position and rotation in the world for one pose.
pub fn forward_kinematics(
    joints: &[Joint],
    root: Point3,
    rotations: &[Rotation],
) -> Vec<(Vec3, Quat)> {
    let mut out: Vec<(Vec3, Quat)> = Vec::with_capacity(joints.len());
    for (j, joint) in joints.iter().enumerate() {
        let local = rotations.get(j).map_or(Quat::IDENTITY, |r| quat(*r));
        let placed = match out.get(joint.parent as usize) {
            Some(&(p, r)) if joint.parent != NO_PARENT => (p + r * vec3(joint.offset), r * local),
            _ => (vec3(root), local),
        };
        out.push(placed);
    }
    out
}

/// A pose: the root's place and every joint's rotation.
type Pose<'a> = (Point3, &'a [Rotation]);

/// The skeleton and poses of a clip recorded with poses, or why not.
fn rig(clip: &Clip) -> Result<(&[Joint], Vec<Pose<'_>>), String> {
    let joints = clip
        .skeleton
        .as_deref()
        .ok_or("the species has no skeleton")?;
    let poses = clip
        .frames
        .iter()
        .map(|f| {
            f.pose
                .as_ref()
                .map(|(root, rot)| (*root, rot.as_slice()))
                .ok_or_else(|| "a frame has no pose".to_owned())
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((joints, poses))
}

/// Children of each joint, in order.
fn children(joints: &[Joint]) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new(); joints.len()];
    for (j, joint) in joints.iter().enumerate() {
        if let Some(list) = out.get_mut(joint.parent as usize) {
            list.push(j);
        }
    }
    out
}

/// The clip as a BVH file. Joints with children are BVH joints (the root
/// with position channels, every joint with `Zrotation Xrotation Yrotation`
/// in degrees); a joint without children is its parent's `End Site`. Angles
/// are unwrapped from frame to frame, so curves have no 360-degree jumps.
pub fn bvh(clip: &Clip) -> Result<String, String> {
    let (joints, poses) = rig(clip)?;
    let kids = children(joints);
    let mut out = String::from("HIERARCHY\n");
    // The joints that get channels, in the order their channels are written.
    let mut channelled = Vec::new();
    write_joint(&mut out, joints, &kids, 0, 0, &mut channelled);
    let _ = writeln!(out, "MOTION\nFrames: {}", poses.len());
    let _ = writeln!(out, "Frame Time: {:.6}", 1.0 / clip.timing.fps);
    let mut previous: Vec<[f32; 3]> = vec![[0.0; 3]; joints.len()];
    for (k, (root, rotations)) in poses.iter().enumerate() {
        let mut line = format!("{:.6} {:.6} {:.6}", root.x, root.y, root.z);
        for &j in &channelled {
            let q = rotations.get(j).map_or(Quat::IDENTITY, |r| quat(*r));
            let (z, x, y) = q.to_euler(EulerRot::ZXY);
            let mut angles = [z.to_degrees(), x.to_degrees(), y.to_degrees()];
            if k > 0 {
                for (a, prev) in angles.iter_mut().zip(previous[j]) {
                    *a += ((prev - *a) / 360.0).round() * 360.0;
                }
            }
            previous[j] = angles;
            let _ = write!(line, " {:.4} {:.4} {:.4}", angles[0], angles[1], angles[2]);
        }
        out.push_str(&line);
        out.push('\n');
    }
    Ok(out)
}

fn write_joint(
    out: &mut String,
    joints: &[Joint],
    kids: &[Vec<usize>],
    j: usize,
    depth: usize,
    channelled: &mut Vec<usize>,
) {
    let pad = "  ".repeat(depth);
    let joint = &joints[j];
    let o = joint.offset;
    if j == 0 {
        let _ = writeln!(out, "{pad}ROOT {}\n{pad}{{", joint.name);
        // The root's place is in its position channels.
        let _ = writeln!(out, "{pad}  OFFSET 0.000000 0.000000 0.000000");
        let _ = writeln!(
            out,
            "{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
        );
    } else {
        let _ = writeln!(out, "{pad}JOINT {}\n{pad}{{", joint.name);
        let _ = writeln!(out, "{pad}  OFFSET {:.6} {:.6} {:.6}", o.x, o.y, o.z);
        let _ = writeln!(out, "{pad}  CHANNELS 3 Zrotation Xrotation Yrotation");
    }
    channelled.push(j);
    for &c in &kids[j] {
        if kids[c].is_empty() {
            let e = joints[c].offset;
            let _ = writeln!(
                out,
                "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {:.6} {:.6} {:.6}\n{pad}  }}",
                e.x, e.y, e.z
            );
        } else {
            write_joint(out, joints, kids, c, depth + 1, channelled);
        }
    }
    if kids[j].is_empty() {
        // A root alone: BVH wants an end site under every chain.
        let _ = writeln!(
            out,
            "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET 0.000000 0.100000 0.000000\n{pad}  }}"
        );
    }
    let _ = writeln!(out, "{pad}}}");
}

/// A glTF buffer being filled: bytes, buffer views and accessors.
#[derive(Default)]
struct Buffer {
    bytes: Vec<u8>,
    views: Vec<serde_json::Value>,
    accessors: Vec<serde_json::Value>,
}

impl Buffer {
    /// Appends `data` (4-byte aligned) as a view and an accessor; returns
    /// the accessor's index.
    fn push(
        &mut self,
        data: &[u8],
        component: u32,
        kind: &str,
        count: usize,
        bounds: Option<(Vec<f32>, Vec<f32>)>,
        target: Option<u32>,
    ) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        let mut view = serde_json::json!({
            "buffer": 0,
            "byteOffset": self.bytes.len(),
            "byteLength": data.len(),
        });
        if let Some(t) = target {
            view["target"] = t.into();
        }
        self.bytes.extend_from_slice(data);
        self.views.push(view);
        let mut accessor = serde_json::json!({
            "bufferView": self.views.len() - 1,
            "componentType": component,
            "count": count,
            "type": kind,
        });
        if let Some((min, max)) = bounds {
            accessor["min"] = min.into();
            accessor["max"] = max.into();
        }
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    fn floats(
        &mut self,
        values: &[f32],
        width: usize,
        kind: &str,
        bounds: bool,
        target: Option<u32>,
    ) -> usize {
        let count = values.len() / width;
        let b = bounds.then(|| {
            let mut min = vec![f32::INFINITY; width];
            let mut max = vec![f32::NEG_INFINITY; width];
            for chunk in values.chunks(width) {
                for (i, v) in chunk.iter().enumerate() {
                    min[i] = min[i].min(*v);
                    max[i] = max[i].max(*v);
                }
            }
            (min, max)
        });
        let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.push(&data, FLOAT, kind, count, b, target)
    }
}

const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The clip as glTF 2.0: the JSON document and its binary buffer (the
/// caller embeds the buffer or writes a GLB). One node per joint with its
/// rest offset as translation; one animation with a rotation sampler per
/// joint and a translation sampler for the root; a skin over the joints
/// and a mesh of one square stick per bone, skinned rigidly to the bone's
/// parent joint, so the armature has something to show.
pub fn gltf(clip: &Clip, name: &str) -> Result<(serde_json::Value, Vec<u8>), String> {
    let (joints, poses) = rig(clip)?;
    if joints.len() > usize::from(u16::MAX) {
        return Err(format!(
            "{} joints are too many for this export",
            joints.len()
        ));
    }
    let kids = children(joints);
    let mut buf = Buffer::default();
    // Rest pose: every rotation the identity, the root at its rest place.
    let rest = forward_kinematics(joints, joints[0].offset, &[]);

    // The stick mesh: a square tube along each bone, in rest position.
    let mut positions: Vec<f32> = Vec::new();
    let mut joint_ids: Vec<u16> = Vec::new();
    let mut indices: Vec<u16> = Vec::new();
    let bone_length: f32 = joints[1..]
        .iter()
        .map(|j| vec3(j.offset).length())
        .fold(0.0, f32::max);
    let radius = (bone_length * 0.04).max(1e-3);
    for (j, joint) in joints.iter().enumerate().skip(1) {
        let p = joint.parent as usize;
        let (a, b) = (rest[p].0, rest[j].0);
        let axis = b - a;
        if axis.length() < 1e-6 || positions.len() / 3 + 8 > usize::from(u16::MAX) {
            continue;
        }
        let (u, v) = axis.normalize().any_orthonormal_pair();
        let base = (positions.len() / 3) as u16;
        for end in [a, b] {
            for (su, sv) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
                let q = end + (u * su + v * sv) * radius;
                positions.extend_from_slice(&[q.x, q.y, q.z]);
                joint_ids.extend_from_slice(&[p as u16, 0, 0, 0]);
            }
        }
        for side in 0..4u16 {
            let (s0, s1) = (side, (side + 1) % 4);
            indices.extend_from_slice(&[
                base + s0,
                base + s1,
                base + 4 + s1,
                base + s0,
                base + 4 + s1,
                base + 4 + s0,
            ]);
        }
    }
    let mut primitives = Vec::new();
    if !indices.is_empty() {
        let vertex_count = positions.len() / 3;
        let pos = buf.floats(&positions, 3, "VEC3", true, Some(ARRAY_BUFFER));
        let ids: Vec<u8> = joint_ids.iter().flat_map(|v| v.to_le_bytes()).collect();
        let jid = buf.push(
            &ids,
            UNSIGNED_SHORT,
            "VEC4",
            vertex_count,
            None,
            Some(ARRAY_BUFFER),
        );
        let weights: Vec<f32> = (0..vertex_count)
            .flat_map(|_| [1.0, 0.0, 0.0, 0.0])
            .collect();
        let w = buf.floats(&weights, 4, "VEC4", false, Some(ARRAY_BUFFER));
        let idx: Vec<u8> = indices.iter().flat_map(|v| v.to_le_bytes()).collect();
        let ind = buf.push(
            &idx,
            UNSIGNED_SHORT,
            "SCALAR",
            indices.len(),
            None,
            Some(ELEMENT_ARRAY_BUFFER),
        );
        primitives.push(serde_json::json!({
            "attributes": { "POSITION": pos, "JOINTS_0": jid, "WEIGHTS_0": w },
            "indices": ind,
            "material": 0,
        }));
    }

    // Inverse bind matrices: the inverse of each joint's rest transform.
    let ibm: Vec<f32> = rest
        .iter()
        .flat_map(|(p, r)| {
            Mat4::from_rotation_translation(*r, *p)
                .inverse()
                .to_cols_array()
        })
        .collect();
    let ibm_accessor = buf.floats(&ibm, 16, "MAT4", false, None);

    // The animation.
    let times: Vec<f32> = clip.frames.iter().map(|f| f.time).collect();
    let time_accessor = buf.floats(&times, 1, "SCALAR", true, None);
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    let roots: Vec<f32> = poses.iter().flat_map(|(r, _)| [r.x, r.y, r.z]).collect();
    let root_accessor = buf.floats(&roots, 3, "VEC3", false, None);
    samplers.push(serde_json::json!({ "input": time_accessor, "output": root_accessor, "interpolation": "LINEAR" }));
    channels
        .push(serde_json::json!({ "sampler": 0, "target": { "node": 0, "path": "translation" } }));
    for j in 0..joints.len() {
        let mut values = Vec::with_capacity(poses.len() * 4);
        let mut previous = Quat::IDENTITY;
        for (_, rotations) in &poses {
            let mut q = rotations.get(j).map_or(Quat::IDENTITY, |r| quat(*r));
            // The same rotation on the near side, so interpolation takes the
            // short way round.
            if q.dot(previous) < 0.0 {
                q = -q;
            }
            previous = q;
            values.extend_from_slice(&[q.x, q.y, q.z, q.w]);
        }
        let output = buf.floats(&values, 4, "VEC4", false, None);
        samplers.push(serde_json::json!({ "input": time_accessor, "output": output, "interpolation": "LINEAR" }));
        channels.push(serde_json::json!({ "sampler": samplers.len() - 1, "target": { "node": j, "path": "rotation" } }));
    }

    let mut nodes: Vec<serde_json::Value> = joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let o = joint.offset;
            let mut node = serde_json::json!({
                "name": joint.name.as_str(),
                "translation": [o.x, o.y, o.z],
            });
            if !kids[j].is_empty() {
                node["children"] = kids[j].clone().into();
            }
            node
        })
        .collect();
    let mut scene_nodes = vec![0];
    let mut meshes = Vec::new();
    if !primitives.is_empty() {
        meshes.push(
            serde_json::json!({ "name": format!("{name} sticks"), "primitives": primitives }),
        );
        nodes.push(serde_json::json!({ "name": format!("{name} mesh"), "mesh": 0, "skin": 0 }));
        scene_nodes.push(nodes.len() - 1);
    }
    let mut doc = serde_json::json!({
        "asset": { "version": "2.0", "generator": concat!("cet ", env!("CARGO_PKG_VERSION")) },
        "scene": 0,
        "scenes": [{ "name": name, "nodes": scene_nodes }],
        "nodes": nodes,
        "skins": [{
            "name": name,
            "joints": (0..joints.len()).collect::<Vec<_>>(),
            "skeleton": 0,
            "inverseBindMatrices": ibm_accessor,
        }],
        "animations": [{ "name": format!("{name} motion"), "samplers": samplers, "channels": channels }],
        "accessors": buf.accessors,
        "bufferViews": buf.views,
        "buffers": [{ "byteLength": buf.bytes.len() }],
    });
    if !meshes.is_empty() {
        doc["meshes"] = meshes.into();
        doc["materials"] = serde_json::json!([{
            "name": "stick",
            "pbrMetallicRoughness": { "baseColorFactor": [0.55, 0.35, 0.8, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8 },
        }]);
    }
    Ok((doc, buf.bytes))
}

/// A glTF document and buffer as one `.gltf` file, the buffer embedded as a
/// base64 data URI.
pub fn gltf_embedded(mut doc: serde_json::Value, bytes: &[u8]) -> Result<Vec<u8>, String> {
    use base64::Engine as _;
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    );
    doc["buffers"][0]["uri"] = uri.into();
    serde_json::to_vec_pretty(&doc).map_err(|e| e.to_string())
}

/// A glTF document and buffer as a binary `.glb`.
pub fn glb(doc: &serde_json::Value, bytes: &[u8]) -> Result<Vec<u8>, String> {
    let mut json = serde_json::to_vec(doc).map_err(|e| e.to_string())?;
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bytes.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let total = u32::try_from(total).map_err(|_| "the glTF is larger than 4 GiB".to_owned())?;
    let mut out = Vec::with_capacity(total as usize);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total.to_le_bytes());
    for (chunk, kind) in [(&json, b"JSON"), (&bin, b"BIN\0")] {
        out.extend_from_slice(&(chunk.len() as u32).to_le_bytes());
        out.extend_from_slice(kind);
        out.extend_from_slice(chunk);
    }
    Ok(out)
}
