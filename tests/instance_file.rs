//! `instance-file`: instance transforms read from a binary f32x12, PLY or
//! CSV file give the same records, after the node's transform lines, and
//! go through the same flattening as `instance-array` (nested objects,
//! forwarded groups); broken files are refused at the node's `file` key
//! with the file's own record and line.

use std::path::PathBuf;

use rootray::math::DVec3;
use rootray::scene::format::load_str;
use rootray::scene::{Scene, SceneError};
use rootray::world::Affine32;

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("rootray-instance-file-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(name: &str, bytes: &[u8]) {
    std::fs::write(dir().join(name), bytes).unwrap();
}

fn load(text: &str) -> Result<Scene, SceneError> {
    load_str(text, &dir().join("test.kdl"))
}

#[track_caller]
fn fails(text: &str, line: usize, col: usize, key: &str, fragments: &[&str]) {
    let e = match load(text) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    };
    assert_eq!(
        (e.line, e.col, e.key.as_deref()),
        (line, col, Some(key)),
        "{e}"
    );
    for f in fragments {
        assert!(e.message.contains(f), "`{f}` not in: {e}");
    }
}

/// Each record's world matrix, in the order stored.
fn records(s: &Scene) -> Vec<Affine32> {
    s.world
        .instances
        .iter()
        .map(|p| Affine32::from_transform(&p.transform))
        .collect()
}

/// Rows (3x4, row-major) of three placements: a move, a turn of 90 degrees
/// about y with scale 2, and a move with scale 0.5.
const ROWS: [[f32; 12]; 3] = [
    [1., 0., 0., 1., 0., 1., 0., 2., 0., 0., 1., 3.],
    [0., 0., 2., -4., 0., 2., 0., 0., -2., 0., 0., 5.],
    [0.5, 0., 0., 0., 0., 0.5, 0., 0., 0., 0., 0.5, -1.],
];

fn bin(rows: &[[f32; 12]]) -> Vec<u8> {
    rows.iter()
        .flat_map(|r| r.iter().flat_map(|v| v.to_le_bytes()))
        .collect()
}

const NAMES: [&str; 12] = [
    "m00", "m01", "m02", "m03", "m10", "m11", "m12", "m13", "m20", "m21", "m22", "m23",
];

#[test]
fn the_three_formats_give_the_same_records() {
    write("rows.bin", &bin(&ROWS));
    let csv: String = std::iter::once(NAMES.join(","))
        .chain(ROWS.iter().map(|r| r.map(|v| v.to_string()).join(", ")))
        .collect::<Vec<_>>()
        .join("\n");
    write(
        "rows.csv",
        format!("# three placements\n{csv}\n").as_bytes(),
    );
    // PLY: an element before `vertex`, an extra property, ascii and binary.
    let props: String = NAMES
        .iter()
        .map(|n| format!("property float {n}\n"))
        .collect();
    let header = |format: &str| {
        format!(
            "ply\nformat {format} 1.0\ncomment placements\nelement camera 1\nproperty float k\n\
             element vertex 3\n{props}property uchar red\nend_header\n"
        )
    };
    let mut ascii = header("ascii") + "7\n";
    for r in &ROWS {
        ascii += &format!("{} 255\n", r.map(|v| v.to_string()).join(" "));
    }
    write("rows-ascii.ply", ascii.as_bytes());
    let mut binary = header("binary_little_endian").into_bytes();
    binary.extend(7f32.to_le_bytes());
    for r in &ROWS {
        binary.extend(bin(&[*r]));
        binary.push(255);
    }
    write("rows-binary.ply", &binary);
    let mut big = header("binary_big_endian").into_bytes();
    big.extend(7f32.to_be_bytes());
    for r in &ROWS {
        big.extend(r.iter().flat_map(|v| v.to_be_bytes()));
        big.push(255);
    }
    write("rows-big.dat", &big);

    let load_file = |file: &str, format: &str| {
        let s = load(&format!(
            "object \"t\" {{ sphere }}\ninstance-file \"t\" {{ file \"{file}\"{format} }}"
        ))
        .unwrap_or_else(|e| panic!("{e}"));
        records(&s)
    };
    let expected: Vec<Affine32> = ROWS
        .iter()
        .map(|r| {
            Affine32([
                r[0], r[4], r[8], r[1], r[5], r[9], r[2], r[6], r[10], r[3], r[7], r[11],
            ])
        })
        .collect();
    assert_eq!(load_file("rows.bin", ""), expected);
    assert_eq!(load_file("rows.csv", ""), expected);
    assert_eq!(load_file("rows-ascii.ply", ""), expected);
    assert_eq!(load_file("rows-binary.ply", ""), expected);
    assert_eq!(load_file("rows-big.dat", "; format \"ply\""), expected);
}

#[test]
fn position_scale_and_turn_columns_after_the_transform_lines() {
    write(
        "trees.csv",
        b"x, y, z, scale, rot_y\n0,0,0,1,0\n\n10,0,5,2,90\n# a comment\n-3,1,0,0.5,180\n",
    );
    let s = load(
        "object \"t\" { sphere }\n\
         instance-file \"t\" { file \"trees.csv\"; translate 1 0 0; material \"m\" }\n\
         material \"m\" { color 1 0 0 }",
    )
    .unwrap();
    assert_eq!(s.world.instances.len(), 3);
    assert_eq!(s.world.instances.runs().len(), 1);
    assert_eq!(s.world.instances.runs()[0].material, Some(1));
    // Object point (0,0,0): moved by the line to (1,0,0), then the record.
    let p: Vec<DVec3> = s
        .world
        .instances
        .iter()
        .map(|i| i.transform.point(DVec3::ZERO))
        .collect();
    let close = |a: DVec3, b: [f64; 3]| (a - DVec3::from(b)).length() < 1e-6;
    assert!(close(p[0], [1., 0., 0.]), "{:?}", p[0]);
    // scale 2, then 90 degrees about y takes +x to -z.
    assert!(close(p[1], [10., 0., 3.]), "{:?}", p[1]);
    assert!(close(p[2], [-3.5, 1., 0.]), "{:?}", p[2]);
}

#[test]
fn placed_objects_nest_and_forward_as_with_instance_arrays() {
    write("two.csv", b"x,y,z\n0,0,0\n0,0,10\n");
    // An object that places an array of 4: 2 x 4 instances, one level.
    let s = load(
        "object \"leaf\" { sphere }\n\
         object \"row\" { instance-array \"leaf\" { count 4 } }\n\
         instance-file \"row\" { file \"two.csv\" }",
    )
    .unwrap();
    assert_eq!(s.world.instances.len(), 8);
    // Inside an object, and the object forwarded: one group, placed twice.
    let s = load(
        "object \"leaf\" { sphere }\n\
         object \"pair\" nesting=\"forward\" { instance-file \"leaf\" { file \"two.csv\" } }\n\
         instance \"pair\"\ninstance \"pair\" { translate 5 0 0 }",
    )
    .unwrap();
    assert_eq!(s.world.instances.len(), 2);
}

#[test]
fn broken_files_are_refused_with_their_record() {
    let scene = |file: &str| {
        format!("object \"t\" {{ sphere }}\ninstance-file \"t\" {{\n  file \"{file}\"\n}}")
    };
    write("short.bin", &bin(&ROWS)[..100]);
    fails(
        &scene("short.bin"),
        3,
        3,
        "file",
        &["short.bin", "100 bytes", "multiple of 48"],
    );
    let mut singular = ROWS;
    singular[1] = [0.; 12];
    write("singular.bin", &bin(&singular));
    fails(
        &scene("singular.bin"),
        3,
        3,
        "file",
        &["record 1", "singular"],
    );
    let mut nan = ROWS;
    nan[2][3] = f32::NAN;
    write("nan.bin", &bin(&nan));
    fails(&scene("nan.bin"), 3, 3, "file", &["record 2", "not finite"]);
    let broken: [(&str, &[u8], &[&str]); 7] = [
        (
            "bad.csv",
            b"x,y,z\n1,2,3\n1,two,3\n",
            &["record 1 (line 3)", "`y` is `two`"],
        ),
        (
            "short.csv",
            b"x,y,z\n1,2\n",
            &["line 2", "2 values for 3 columns"],
        ),
        (
            "typo.csv",
            b"x,y,z,scal\n1,2,3,4\n",
            &["line 1", "unknown column `scal`"],
        ),
        ("mixed.csv", b"x,y,z,m00\n1,2,3,4\n", &["not both"]),
        (
            "zero.csv",
            b"x,y,z,scale\n1,2,3,0\n",
            &["record 0 (line 2)", "singular"],
        ),
        (
            "lying.ply",
            b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n\
              property float x\nproperty float y\nproperty float z\nend_header\n",
            &["12000000000 bytes", "the file has 0"],
        ),
        (
            "ended.ply",
            b"ply\nformat ascii 1.0\nelement vertex 3\n\
              property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n",
            &["ends before vertex 1 of 3"],
        ),
    ];
    for (name, bytes, fragments) in broken {
        write(name, bytes);
        fails(&scene(name), 3, 3, "file", fragments);
    }
    fails(
        &scene("none.bin"),
        3,
        3,
        "file",
        &["none.bin", "cannot read"],
    );
    write("rows.txt", b"");
    fails(&scene("rows.txt"), 2, 1, "format", &["give `format`"]);
    fails(
        "object \"t\" { sphere }\ninstance-file \"t\" { file \"rows.bin\"; format \"f64\" }",
        2,
        38,
        "format",
        &["unknown format `f64`", "f32x12, ply, csv"],
    );
    fails(
        "object \"t\" { sphere }\ninstance-file \"t\"",
        2,
        1,
        "file",
        &["needs `file`"],
    );
}
