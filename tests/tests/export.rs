//! `cet export` end to end: the real binary and real plugins write every
//! format, and independent readers (the gif, png, bvh_anim and gltf crates,
//! the Khronos glTF validator) read the files back. The skeletal formats
//! are checked against the phenotype itself: forward kinematics of the
//! parsed file must put a joint where the species says its head is, frame
//! by frame.

use std::{path::Path, process::Command};

use cet_e2e::{arg, cet, plugin_folder as plugins};
use glam::{Quat, Vec3};

/// Runs `cet export` over `dir`'s plugins with `args`; returns stderr and
/// whether it succeeded.
fn export(dir: &Path, args: &[&str]) -> (bool, String) {
    let mut all = vec!["--plugins-only", "--plugins", arg(dir), "export"];
    all.extend_from_slice(args);
    let out = cet(&all);
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn export_ok(dir: &Path, args: &[&str]) {
    let (ok, err) = export(dir, args);
    assert!(ok, "cet export {args:?} failed: {err}");
}

#[test]
fn gif_and_apng_have_the_frames_size_and_delays_asked_for_and_they_move() {
    let dir = plugins(&["species-figure2d"]);
    let gif_path = dir.path().join("walk.gif");
    export_ok(
        dir.path(),
        &[
            "--species",
            "figure2d",
            "--seed",
            "2",
            "--individual",
            "3",
            "--seconds",
            "2",
            "--fps",
            "10",
            "--size",
            "160x120",
            "--out",
            arg(&gif_path),
        ],
    );
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&gif_path).unwrap())
        .unwrap();
    assert_eq!((decoder.width(), decoder.height()), (160, 120));
    // Frames after the first hold only what changed: paint each over the
    // picture so far, as a viewer does.
    let (w, h) = (160usize, 120usize);
    let mut canvas = vec![0u8; w * h * 4];
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!(frame.delay, 10, "1/10 s per frame at 10 fps");
        let (fw, left, top) = (
            usize::from(frame.width),
            usize::from(frame.left),
            usize::from(frame.top),
        );
        for (row, line) in frame.buffer.chunks(fw * 4).enumerate() {
            let start = ((top + row) * w + left) * 4;
            canvas[start..start + fw * 4].copy_from_slice(line);
        }
        frames.push(canvas.clone());
    }
    assert_eq!(frames.len(), 20);
    assert!(
        frames.iter().any(|f| f != &frames[0]),
        "the figure moves: frames differ"
    );

    let apng_path = dir.path().join("walk.png");
    export_ok(
        dir.path(),
        &[
            "--species",
            "figure2d",
            "--seed",
            "2",
            "--individual",
            "3",
            "--seconds",
            "2",
            "--fps",
            "10",
            "--size",
            "160x120",
            "--format",
            "apng",
            "--out",
            arg(&apng_path),
        ],
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&apng_path).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let info = reader.info();
    assert_eq!((info.width, info.height), (160, 120));
    let control = info.animation_control.expect("an animated PNG");
    assert_eq!(control.num_frames, 20);
    assert_eq!(control.num_plays, 0, "loops for ever");
    let mut apng_frames = Vec::new();
    for _ in 0..20 {
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        let fc = reader.info().frame_control.expect("frame control");
        assert_eq!(f32::from(fc.delay_num) / f32::from(fc.delay_den), 0.1);
        apng_frames.push(buf);
    }
    assert!(apng_frames.iter().any(|f| f != &apng_frames[0]));
    // Same pictures in both formats, frame by frame (the GIF's composed
    // from its changed rectangles), within the GIF palette's error.
    for (k, (a, g)) in apng_frames.iter().zip(&frames).enumerate() {
        let diff: f64 = a
            .iter()
            .zip(g)
            .map(|(p, q)| f64::from(p.abs_diff(*q)))
            .sum::<f64>()
            / g.len() as f64;
        assert!(diff < 6.0, "frame {k}: mean channel difference {diff}");
    }
}

#[test]
fn stills_png_and_svg_and_text_species() {
    let dir = plugins(&["species-vertebrates", "species-sentences", "species-tree"]);
    let png_path = dir.path().join("v.png");
    export_ok(
        dir.path(),
        &[
            "--species",
            "vertebrates",
            "--seconds",
            "1",
            "--out",
            arg(&png_path),
        ],
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&png_path).unwrap(),
    ));
    let reader = decoder.read_info().unwrap();
    assert_eq!((reader.info().width, reader.info().height), (480, 360));
    assert!(reader.info().animation_control.is_none(), "a still");
    let picture = image::open(&png_path).unwrap().to_rgb8();
    let background = picture.get_pixel(0, 0).0;
    let drawn = picture.pixels().filter(|p| p.0 != background).count();
    assert!(
        drawn > 2000,
        "the figure and its ground are drawn ({drawn} pixels)"
    );

    let svg_path = dir.path().join("s.svg");
    export_ok(
        dir.path(),
        &["--species", "sentences", "--out", arg(&svg_path)],
    );
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(
        svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"480\" height=\"360\"")
    );
    assert!(svg.contains("<text "), "the sentence is text: {svg}");
    assert!(svg.trim_end().ends_with("</svg>"));

    let tree_svg = dir.path().join("t.svg");
    export_ok(
        dir.path(),
        &[
            "--species",
            "tree",
            "--individual",
            "5",
            "--out",
            arg(&tree_svg),
        ],
    );
    let tree = std::fs::read_to_string(&tree_svg).unwrap();
    assert!(
        tree.matches("<polyline ").count() >= 3,
        "branches as strokes"
    );
}

/// Individual `index` of `cet evolve --seed seed`'s random population at
/// each frame of a `seconds` x `fps` clip, straight from the species (in
/// this process, through the host library): its head, and every point it
/// draws.
fn trajectory(
    dir: &Path,
    species: &str,
    seed: u64,
    index: usize,
    seconds: f32,
    fps: f32,
) -> Vec<(Vec3, Vec<Vec3>)> {
    let catalog = cet::plugin::Catalog::load(&cet::plugin::PluginPath::only(&[dir.to_path_buf()]));
    let s = catalog.get(species).unwrap();
    let pop = cet::genotype::Population::random(
        s.manifest(),
        index + 1,
        &mut cet::seed::rng(seed, cet::seed::Stream::Init, 0),
    );
    let mut p = s
        .build(
            &pop.individuals[index].genes,
            cet::engine::phenotype_seed(seed, 0, index),
        )
        .unwrap();
    let mut steps = 0usize;
    let dt = cet::plugin::STEP_DT;
    let limits = cet::plugin::DrawLimits::default();
    (0..(seconds * fps).round() as usize)
        .map(|k| {
            let t = k as f32 / fps;
            while (steps as f32 + 0.5) * dt <= t {
                p.step(dt).unwrap();
                steps += 1;
            }
            let h = p.head().unwrap().expect("a head");
            let mut list = phenotype_api::DrawList::new();
            p.draw(&mut list, &limits).unwrap();
            let drawn = list
                .points()
                .iter()
                .map(|q| Vec3::new(q.x, q.y, q.z))
                .collect();
            (Vec3::new(h.x, h.y, h.z), drawn)
        })
        .collect()
}

fn head_trajectory(
    dir: &Path,
    species: &str,
    seed: u64,
    index: usize,
    seconds: f32,
    fps: f32,
) -> Vec<Vec3> {
    trajectory(dir, species, seed, index, seconds, fps)
        .into_iter()
        .map(|(h, _)| h)
        .collect()
}

/// The farthest any of `joints` is from the nearest point the phenotype
/// drew: 0 when the skeleton lies exactly on the drawn figure.
fn off_figure(joints: &[Vec3], drawn: &[Vec3]) -> f32 {
    joints
        .iter()
        .map(|j| nearest(drawn, *j).1)
        .fold(0.0, f32::max)
}

/// Every joint and end site of a parsed BVH in the world at `frame`, by
/// forward kinematics over its own offsets and channels (rotations composed
/// in channel order, as BVH defines).
fn bvh_positions(bvh: &bvh_anim::Bvh, frame: usize) -> Vec<Vec3> {
    let mut world: Vec<(Vec3, Quat)> = Vec::new();
    let mut out = Vec::new();
    for joint in bvh.joints() {
        let data = joint.data();
        let mut position = Vec3::ZERO;
        let mut rotation = Quat::IDENTITY;
        for c in data.channels() {
            let value = bvh.get_motion(frame, c);
            use bvh_anim::ChannelType::*;
            match c.channel_type() {
                PositionX => position.x = value,
                PositionY => position.y = value,
                PositionZ => position.z = value,
                RotationX => rotation *= Quat::from_rotation_x(value.to_radians()),
                RotationY => rotation *= Quat::from_rotation_y(value.to_radians()),
                RotationZ => rotation *= Quat::from_rotation_z(value.to_radians()),
            }
        }
        let placed = match data.parent_index() {
            Some(p) => {
                let (pp, pr) = world[p];
                let o = data.offset();
                (pp + pr * Vec3::new(o.x, o.y, o.z), pr * rotation)
            }
            None => {
                let o = data.offset();
                (Vec3::new(o.x, o.y, o.z) + position, rotation)
            }
        };
        world.push(placed);
        out.push(placed.0);
        if let Some(end) = data.end_site() {
            out.push(placed.0 + placed.1 * Vec3::new(end.x, end.y, end.z));
        }
    }
    out
}

fn nearest(points: &[Vec3], to: Vec3) -> (usize, f32) {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| (i, p.distance(to)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

#[test]
fn bvh_reparsed_reproduces_the_head_trajectory() {
    for (package, species) in [
        ("species-vertebrates", "vertebrates"),
        ("species-figure2d", "figure2d"),
    ] {
        let dir = plugins(&[package]);
        let out = dir.path().join("m.bvh");
        export_ok(
            dir.path(),
            &[
                "--species",
                species,
                "--seed",
                "4",
                "--individual",
                "1",
                "--seconds",
                "3",
                "--fps",
                "20",
                "--out",
                arg(&out),
            ],
        );
        let bvh = bvh_anim::from_bytes(std::fs::read(&out).unwrap()).unwrap();
        let joints: Vec<_> = bvh.joints().collect();
        assert!(joints.len() >= 3, "{species}: {} joints", joints.len());
        let root = joints[0].data();
        assert_eq!(root.channels().len(), 6, "the root moves and turns");
        assert!(joints[1..].iter().all(|j| j.data().channels().len() == 3));
        assert_eq!(bvh.frames().len(), 60, "3 s at 20 fps");
        assert!((bvh.frame_time().as_secs_f64() - 0.05).abs() < 1e-6);

        // A 2D figure reports its head in drawing coordinates, which follow
        // it along x; the skeleton travels in the world. So in 2D compare
        // heights (and check that the skeleton stays in its plane), in 3D
        // the whole position.
        let planar = species == "figure2d";
        let seen = |p: Vec3| if planar { Vec3::new(0.0, p.y, p.z) } else { p };
        let heads: Vec<Vec3> = head_trajectory(dir.path(), species, 4, 1, 3.0, 20.0)
            .into_iter()
            .map(seen)
            .collect();
        let at = |k: usize| {
            bvh_positions(&bvh, k)
                .into_iter()
                .map(seen)
                .collect::<Vec<_>>()
        };
        let (joint, d0) = nearest(&at(0), heads[0]);
        assert!(
            d0 < 1e-3,
            "{species}: no joint at the head at the start ({d0})"
        );
        let mut worst = 0.0f32;
        for (k, head) in heads.iter().enumerate() {
            worst = worst.max(at(k)[joint].distance(*head));
            if planar {
                assert!(bvh_positions(&bvh, k).iter().all(|p| p.z.abs() < 1e-4));
            }
        }
        assert!(
            worst < 2e-3,
            "{species}: the head's joint strays {worst} from the head"
        );
        if !planar {
            // Every joint and end site, frame by frame, lies on the figure
            // the species draws.
            for (k, (_, drawn)) in trajectory(dir.path(), species, 4, 1, 3.0, 20.0)
                .iter()
                .enumerate()
            {
                let off = off_figure(&bvh_positions(&bvh, k), drawn);
                assert!(
                    off < 2e-3,
                    "{species}: frame {k}: a joint is {off} off the figure"
                );
            }
        }
        let travelled = heads[0].distance(*heads.last().unwrap());
        assert!(
            travelled > 1e-3 || heads.windows(2).any(|w| w[0] != w[1]),
            "{species}: it moves"
        );
    }
}

#[test]
fn gltf_reads_back_validates_and_reproduces_the_head_trajectory() {
    let dir = plugins(&["species-vertebrates"]);
    let glb = dir.path().join("v.glb");
    export_ok(
        dir.path(),
        &[
            "--species",
            "vertebrates",
            "--seed",
            "4",
            "--individual",
            "1",
            "--seconds",
            "3",
            "--fps",
            "20",
            "--out",
            arg(&glb),
        ],
    );
    let (doc, buffers, _) = gltf::import(&glb).unwrap();
    let skin = doc.skins().next().expect("a skin");
    let joints = skin.joints().count();
    assert!(joints >= 3);
    assert_eq!(
        doc.nodes().count(),
        joints + 1,
        "a node per joint and the mesh's"
    );
    let anim = doc.animations().next().expect("an animation");
    assert_eq!(
        anim.channels().count(),
        joints + 1,
        "a rotation per joint and the root's translation"
    );
    let times = anim.samplers().next().unwrap().input();
    assert_eq!(times.count(), 60);
    let min = times.min().unwrap();
    let max = times.max().unwrap();
    assert_eq!(min.as_array().unwrap()[0].as_f64().unwrap(), 0.0);
    assert!((max.as_array().unwrap()[0].as_f64().unwrap() - 59.0 / 20.0).abs() < 0.02);
    let mesh = doc.meshes().next().expect("a stick mesh");
    let positions = mesh
        .primitives()
        .next()
        .unwrap()
        .get(&gltf::Semantic::Positions)
        .unwrap();
    assert!(positions.min().is_some() && positions.max().is_some());

    // Forward kinematics of the nodes, animated, frame by frame.
    let n = doc.nodes().count();
    let mut translation: Vec<Vec<Vec3>> = vec![Vec::new(); n];
    let mut rotation: Vec<Vec<Quat>> = vec![Vec::new(); n];
    for channel in anim.channels() {
        let node = channel.target().node().index();
        let reader = channel.reader(|b| Some(&buffers[b.index()]));
        match reader.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Translations(t) => {
                translation[node] = t.map(Vec3::from).collect()
            }
            gltf::animation::util::ReadOutputs::Rotations(r) => {
                rotation[node] = r.into_f32().map(Quat::from_array).collect()
            }
            _ => panic!("only translations and rotations"),
        }
    }
    let mut parent = vec![None; n];
    for node in doc.nodes() {
        for c in node.children() {
            parent[c.index()] = Some(node.index());
        }
    }
    let heads = head_trajectory(dir.path(), "vertebrates", 4, 1, 3.0, 20.0);
    let world = |k: usize| {
        let mut placed: Vec<(Vec3, Quat)> = Vec::with_capacity(joints);
        for node in doc.nodes().take(joints) {
            let i = node.index();
            let (t, r, _) = node.transform().decomposed();
            let t = translation[i].get(k).copied().unwrap_or(Vec3::from(t));
            let r = rotation[i].get(k).copied().unwrap_or(Quat::from_array(r));
            placed.push(match parent[i] {
                Some(p) => (placed[p].0 + placed[p].1 * t, placed[p].1 * r),
                None => (t, r),
            });
        }
        placed.into_iter().map(|(p, _)| p).collect::<Vec<_>>()
    };
    let (joint, d0) = nearest(&world(0), heads[0]);
    assert!(d0 < 1e-3, "no node at the head ({d0})");
    for (k, head) in heads.iter().enumerate() {
        let d = world(k)[joint].distance(*head);
        assert!(d < 2e-3, "frame {k}: the head's node is {d} from the head");
    }
    // Every node, frame by frame, lies on the figure the species draws.
    for (k, (_, drawn)) in trajectory(dir.path(), "vertebrates", 4, 1, 3.0, 20.0)
        .iter()
        .enumerate()
    {
        let off = off_figure(&world(k), drawn);
        assert!(off < 2e-3, "frame {k}: a node is {off} off the figure");
    }

    // The Khronos validator finds nothing wrong, in either container.
    let gltf_path = dir.path().join("v.gltf");
    export_ok(
        dir.path(),
        &[
            "--species",
            "vertebrates",
            "--seconds",
            "1",
            "--out",
            arg(&gltf_path),
        ],
    );
    for file in [&glb, &gltf_path] {
        let out = Command::new("node")
            .arg(cet_e2e::workspace_root().join("scripts/validate-gltf.js"))
            .arg(file)
            .output()
            .expect("node runs (scripts/install-gui-deps.sh installs it)");
        let report = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && report.contains("\"numErrors\":0"),
            "{}: {report}{}",
            file.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(report.contains("\"numWarnings\":0"), "{report}");
    }
}

#[test]
fn bad_arguments_get_clear_errors_and_leave_files_alone() {
    let dir = plugins(&["species-tree"]);
    let missing = dir.path().join("missing.toml");
    let cases: &[(&[&str], &str, &str)] = &[
        (&["--species", "nope"], "x.gif", "no species `nope`"),
        (
            &["--species", "tree", "--init", arg(&missing)],
            "x.gif",
            "missing.toml",
        ),
        (&["--species", "tree"], "x.jpeg", "cannot tell the format"),
        (
            &["--species", "tree", "--format", "mov"],
            "x.gif",
            "unknown format `mov`",
        ),
        (
            &["--species", "tree", "--format", "bvh"],
            "x.bvh",
            "has no skeleton",
        ),
        (
            &["--species", "tree", "--size", "0x10"],
            "x.gif",
            "outside 1x1",
        ),
        (
            &["--species", "tree", "--size", "big"],
            "x.gif",
            "WIDTHxHEIGHT",
        ),
        (&["--species", "tree", "--seconds=-1"], "x.gif", "seconds"),
        (
            &["--species", "tree", "--fps", "1000"],
            "x.gif",
            "frames per second",
        ),
    ];
    for (args, name, expected) in cases {
        // Whatever the case, the file it names must stay as it was.
        let out = dir.path().join(name);
        std::fs::write(&out, b"precious").unwrap();
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--out", arg(&out)]);
        let (ok, err) = export(dir.path(), &all);
        assert!(!ok, "{args:?} should fail");
        assert!(
            err.contains(expected),
            "{args:?}: expected `{expected}` in: {err}"
        );
        assert_eq!(std::fs::read(&out).unwrap(), b"precious", "{args:?}");
    }
    // An individual past the end of the file's population names the file.
    let pop = dir.path().join("pop.toml");
    cet_e2e::cet_ok(&[
        "--plugins-only",
        "--plugins",
        arg(dir.path()),
        "evolve",
        "--species",
        "tree",
        "--population",
        "4",
        "--generations",
        "0",
        "--out",
        arg(&pop),
    ]);
    let keep = dir.path().join("keep.gif");
    std::fs::write(&keep, b"precious").unwrap();
    let (ok, err) = export(
        dir.path(),
        &[
            "--species",
            "tree",
            "--init",
            arg(&pop),
            "--individual",
            "9",
            "--out",
            arg(&keep),
        ],
    );
    assert!(!ok);
    assert!(
        err.contains("--individual 9") && err.contains("4 individuals"),
        "{err}"
    );
    assert_eq!(std::fs::read(&keep).unwrap(), b"precious");
}

#[test]
fn exports_at_rates_the_step_does_not_divide_are_evenly_timed() {
    let dir = plugins(&["species-vertebrates"]);
    for fps in ["24", "25", "30"] {
        let rate: f64 = fps.parse().unwrap();
        let glb = dir.path().join(format!("v{fps}.glb"));
        let gif_path = dir.path().join(format!("v{fps}.gif"));
        for (out, size) in [(&glb, None), (&gif_path, Some("64x48"))] {
            let mut args = vec![
                "--species",
                "vertebrates",
                "--seed",
                "3",
                "--individual",
                "0",
                "--seconds",
                "2",
                "--fps",
                fps,
                "--out",
                arg(out),
            ];
            if let Some(s) = size {
                args.extend(["--size", s]);
            }
            export_ok(dir.path(), &args);
        }
        // glTF: every sampler's key times are k / fps.
        let (doc, buffers, _) = gltf::import(&glb).unwrap();
        let anim = doc.animations().next().expect("an animation");
        for channel in anim.channels() {
            let reader = channel.reader(|b| Some(&buffers[b.index()]));
            let times: Vec<f32> = reader.read_inputs().expect("key times").collect();
            assert_eq!(times.len(), 2 * rate as usize);
            for (k, t) in times.iter().enumerate() {
                let want = k as f64 / rate;
                assert!(
                    (f64::from(*t) - want).abs() < 1e-5,
                    "{fps} fps: key {k} at {t}, want {want}"
                );
            }
        }
        // GIF: whole hundredths, adding up to the frame times within one.
        let decoder = gif::DecodeOptions::new()
            .read_info(std::fs::File::open(&gif_path).unwrap())
            .unwrap();
        let mut shown = 0u32;
        let mut k = 0;
        for frame in decoder.into_iter() {
            let frame = frame.unwrap();
            let want = k as f64 / rate;
            assert!(
                (f64::from(shown) / 100.0 - want).abs() <= 0.01 + 1e-9,
                "{fps} fps: GIF frame {k} shown at {shown} cs, want {want} s"
            );
            shown += u32::from(frame.delay);
            k += 1;
        }
        assert_eq!(k, 2 * rate as usize);
        assert!((f64::from(shown) / 100.0 - 2.0).abs() <= 0.01);
    }
}
