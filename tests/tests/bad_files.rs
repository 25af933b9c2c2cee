//! Bad files never crash, hang or eat memory: images whose headers lie about their size,
//! MTL lines tobj would panic on, devices and FIFOs where a file should be, files over
//! their cap; and writes that fail leave nothing behind and report the failure.

use std::fs;
use std::path::{Path, PathBuf};

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::texture;
use lab_render::Lab;
use lab_scene::files::{self, Kind};
use lab_scene::obj::load_obj;
use tests::{scratch_dir, step};

/// A PNG of a few dozen bytes whose header declares `width`×`height` RGBA texels.
fn png_claiming(width: u32, height: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &byte in bytes {
            crc ^= byte as u32;
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }
    let chunk = |kind: &[u8], data: &[u8]| {
        let mut out = (data.len() as u32).to_be_bytes().to_vec();
        let body = [kind, data].concat();
        out.extend(&body);
        out.extend(crc32(&body).to_be_bytes());
        out
    };
    let mut header = width.to_be_bytes().to_vec();
    header.extend(height.to_be_bytes());
    header.extend([8, 6, 0, 0, 0]);
    let idat = [0x78, 0x9c, 0x63, 0x00, 0x00, 0x00, 0x01, 0x00, 0x01];
    [
        b"\x89PNG\r\n\x1a\n".to_vec(),
        chunk(b"IHDR", &header),
        chunk(b"IDAT", &idat),
        chunk(b"IEND", &[]),
    ]
    .concat()
}

/// A small JPEG whose frame header is changed to declare `side`×`side`.
fn jpeg_claiming(side: u16) -> Vec<u8> {
    let image = image::RgbImage::from_pixel(16, 16, image::Rgb([200, 100, 50]));
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Jpeg)
        .unwrap();
    let mut bytes = bytes.into_inner();
    let sof = bytes.windows(2).position(|w| w == [0xFF, 0xC0]).unwrap();
    bytes[sof + 5..sof + 7].copy_from_slice(&side.to_be_bytes());
    bytes[sof + 7..sof + 9].copy_from_slice(&side.to_be_bytes());
    bytes
}

const QUAD: &str = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";

fn textured_quad(dir: &Path, mtl: &str) -> PathBuf {
    fs::write(dir.join("quad.mtl"), mtl).unwrap();
    let path = dir.join("quad.obj");
    let obj = format!("mtllib quad.mtl\nusemtl m\n{QUAD}f 1/1 2/2 3/3 4/4\n");
    fs::write(&path, obj).unwrap();
    path
}

fn model_options(path: &Path) -> Options {
    Options {
        model: Some(path.to_path_buf()),
        ..Options::with_size(64, 48)
    }
}

#[test]
fn images_that_claim_a_huge_size_are_refused_before_allocating() {
    let dir = scratch_dir("huge_images");
    let png = dir.join("huge.png");
    fs::write(&png, png_claiming(100_000, 100_000)).unwrap();
    let jpeg = dir.join("huge.jpg");
    fs::write(&jpeg, jpeg_claiming(65_000)).unwrap();
    for path in [&png, &jpeg] {
        let error = format!("{:#}", texture::read_rgba(path).unwrap_err());
        assert!(error.contains(&*path.to_string_lossy()), "{error}");
        assert!(error.contains("larger than"), "{error}");
    }

    // As a model's texture: a warning, and the default texture.
    let context = HeadlessContext::new().unwrap();
    let model = textured_quad(&dir, "newmtl m\nmap_Kd huge.png\n");
    let mut lab = Lab::new(&context.gl, step(1), &model_options(&model)).unwrap();
    assert!(
        lab.messages
            .iter()
            .any(|m| m.contains("huge.png") && m.contains("default texture")),
        "{:?}",
        lab.messages
    );
    tests::render_float(&context, &mut lab, 64, 48).unwrap();

    // As cube-map faces: an error naming the first face.
    let cube = dir.join("cube");
    fs::create_dir_all(&cube).unwrap();
    for face in texture::CUBE_FACES {
        fs::write(
            cube.join(format!("{face}.png")),
            png_claiming(100_000, 100_000),
        )
        .unwrap();
    }
    let error = format!(
        "{:#}",
        texture::load_cube_map(&context.gl, &cube).unwrap_err()
    );
    assert!(error.contains("posx.png"), "{error}");
}

#[test]
fn cube_maps_the_driver_cannot_hold_are_an_error_with_the_size() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("cube_too_big");
    // Only the header of the first face is read before the driver is asked.
    let limit = texture::gl_limit(&context.gl, common::glow::MAX_CUBE_MAP_TEXTURE_SIZE);
    for side in [8192, limit] {
        for face in texture::CUBE_FACES {
            fs::write(dir.join(format!("{face}.png")), png_claiming(side, side)).unwrap();
        }
        match texture::load_cube_map(&context.gl, &dir) {
            // A driver with the memory for it: the tiny files then fail to decode.
            Err(e)
                if format!("{e:#}").contains("decod")
                    || format!("{e:#}").contains("load image") => {}
            Err(e) => {
                let error = format!("{e:#}");
                assert!(error.contains(&format!("{side}×{side}")), "{error}");
                assert!(error.contains(&*dir.to_string_lossy()), "{error}");
            }
            Ok(_) => panic!("{side}² faces of a few bytes were taken"),
        }
    }
}

#[test]
fn legal_mtl_lines_are_read_as_the_format_means_them() {
    let dir = scratch_dir("mtl_lines");
    let model = textured_quad(&dir, "newmtl m\nKd 0.5\nKs 1 1\nKe 0.25\nNs nan\nd 0.5\n");
    let data = load_obj(&model).unwrap();
    let m = &data.materials[0];
    use common::glam::Vec3;
    assert_eq!(m.diffuse, Vec3::splat(0.5), "`Kd r` is r r r");
    assert_eq!(m.specular, Vec3::splat(1.0));
    assert_eq!(m.emissive, Vec3::splat(0.25));
    assert_eq!(m.specular_exponent, 22.0, "`Ns nan` leaves the default");
    assert_eq!(m.alpha, 0.5, "the lines after a bad one are read");
    let warnings = data.warnings.join("\n");
    assert!(warnings.contains("quad.mtl:3:"), "{warnings}");
    assert!(warnings.contains("quad.mtl:5:"), "{warnings}");
}

#[test]
fn devices_fifos_and_oversized_files_are_errors_not_hangs() {
    let dir = scratch_dir("not_regular");
    let fifo = dir.join("pipe.png");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.unwrap().success(), "mkfifo");
    let zero = Path::new("/dev/zero");
    for kind in [
        Kind::Shader,
        Kind::Settings,
        Kind::Model,
        Kind::Materials,
        Kind::Image,
    ] {
        for path in [zero, fifo.as_path(), dir.as_path()] {
            let error = format!("{:#}", files::read(path, kind).unwrap_err());
            assert!(error.contains(&*path.to_string_lossy()), "{error}");
        }
    }
    let big = dir.join("big.toml");
    let file = fs::File::create(&big).unwrap();
    file.set_len(Kind::Settings.cap() + 1).unwrap(); // sparse: no disk used
    let error = format!("{:#}", files::read(&big, Kind::Settings).unwrap_err());
    assert!(error.contains("MiB"), "{error}");

    let context = HeadlessContext::new().unwrap();
    let settings = Options {
        settings: Some(zero.into()),
        ..Options::with_size(64, 48)
    };
    let shader = Options {
        fragment_shader: Some(zero.into()),
        ..Options::with_size(64, 48)
    };
    for options in [settings, shader] {
        let error = format!(
            "{:#}",
            Lab::new(&context.gl, step(1), &options).err().unwrap()
        );
        assert!(error.contains("/dev/zero"), "{error}");
    }
    // A material library that is a device, a texture that is a FIFO: warnings.
    let obj = dir.join("zero.obj");
    fs::write(&obj, format!("mtllib /dev/zero\n{QUAD}f 1 2 3\n")).unwrap();
    let data = load_obj(&obj).unwrap();
    assert!(
        data.warnings[0].contains("/dev/zero"),
        "{:?}",
        data.warnings
    );
    let model = textured_quad(&dir, "newmtl m\nmap_Kd pipe.png\n");
    let lab = Lab::new(&context.gl, step(1), &model_options(&model)).unwrap();
    assert!(
        lab.messages.iter().any(|m| m.contains("pipe.png")),
        "{:?}",
        lab.messages
    );
}

#[test]
fn writes_are_whole_or_nothing_and_failures_are_reported() {
    let dir = scratch_dir("atomic_writes");
    let leftovers = |dir: &Path| -> Vec<String> {
        fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains("partial"))
            .collect()
    };
    let target = dir.join("out.png");
    files::write_atomic(&target, b"first").unwrap();
    files::write_atomic(&target, b"second").unwrap();
    assert_eq!(fs::read(&target).unwrap(), b"second");
    // A link is replaced, never followed: what it named is left as it was.
    let link = dir.join("link.png");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    files::write_atomic(&link, b"third").unwrap();
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_file());
    assert_eq!(fs::read(&link).unwrap(), b"third");
    assert_eq!(fs::read(&target).unwrap(), b"second");
    // A device, a folder, a folder that does not exist: errors, nothing left.
    let full = std::path::PathBuf::from("/dev/full");
    for path in [full.clone(), dir.clone(), dir.join("no/such/out.png")] {
        let error = format!("{:#}", files::write_atomic(&path, b"x").unwrap_err());
        assert!(error.contains("cannot write"), "{error}");
    }
    assert_eq!(leftovers(&dir), Vec::<String>::new());

    // --screenshot: a .bmp is refused before any file is made; a pipe is an error.
    let made = std::process::Command::new("mkfifo")
        .arg(dir.join("pipe.png"))
        .status();
    assert!(made.unwrap().success(), "mkfifo");
    for (name, expected) in [("out.bmp", ".png"), ("pipe.png", "not a regular file")] {
        let path = dir.join(name);
        let options = Options {
            screenshot: Some(path.clone()),
            ..Options::with_size(32, 24)
        };
        let error = format!(
            "{:#}",
            common::run_with(step(1), options.clone()).unwrap_err()
        );
        assert!(error.contains(expected), "{error}");
    }
    assert!(!dir.join("out.bmp").exists());
    // And a good one is a whole PNG.
    let good = dir.join("good.png");
    let options = Options {
        screenshot: Some(good.clone()),
        ..Options::with_size(32, 24)
    };
    common::run_with(step(1), options.clone()).unwrap();
    assert_eq!(image::open(&good).unwrap().width(), 32);
    assert_eq!(leftovers(&dir), Vec::<String>::new());
    // Save settings goes the same way.
    let saved = dir.join("saved.toml");
    let settings = lab_scene::settings::Settings::for_model(
        common::glam::Vec3::ZERO,
        common::glam::Vec3::ONE,
        &[],
    );
    lab_scene::settings_file::save(&settings, &saved).unwrap();
    assert!(lab_scene::settings_file::save(&settings, &full).is_err());
    assert!(fs::read_to_string(&saved).unwrap().contains("[camera]"));
}

#[test]
fn saving_keeps_long_names_and_modes_and_says_what_is_in_the_way() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch_dir("saving");
    // A valid name near the limit: the temporary file's name must fit too.
    let long = dir.join(format!("{}.png", "a".repeat(240)));
    lab_scene::files::write_atomic(&long, b"first").unwrap();
    lab_scene::files::write_atomic(&long, b"second").unwrap();
    assert_eq!(fs::read(&long).unwrap(), b"second");
    let private = dir.join("private.toml");
    fs::write(&private, "old").unwrap();
    fs::set_permissions(&private, fs::Permissions::from_mode(0o600)).unwrap();
    lab_scene::files::write_atomic(&private, b"new").unwrap();
    let mode = fs::metadata(&private).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600, "the target's mode is kept");
    let leftovers: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");

    // A file where a folder is wanted (`--report FILE`, `handout --out FILE`).
    let error = lab_scene::files::make_folder(&private, "the report (--report)").unwrap_err();
    let error = format!("{error:#}");
    assert!(
        error.contains("private.toml") && error.contains("is a file"),
        "{error}"
    );
    let error = lab_scene::files::make_folder(&private.join("below"), "x").unwrap_err();
    assert!(
        format!("{error:#}").contains("is a file, not a folder"),
        "{error:#}"
    );

    // A report folder used again loses the old heat maps; a folder of the user's
    // (no report.txt) keeps everything.
    let heat = |name: &str| name.ends_with("-heat.png");
    let report = dir.join("report");
    fs::create_dir_all(&report).unwrap();
    fs::write(report.join("07-old-view-heat.png"), "old").unwrap();
    fs::write(report.join("notes.txt"), "mine").unwrap();
    assert!(!lab_scene::files::clear_own_files(&report, "report.txt", heat).unwrap());
    assert!(report.join("07-old-view-heat.png").exists());
    fs::write(report.join("report.txt"), "a report").unwrap();
    assert!(lab_scene::files::clear_own_files(&report, "report.txt", heat).unwrap());
    assert!(!report.join("07-old-view-heat.png").exists());
    assert!(report.join("notes.txt").exists());
}
