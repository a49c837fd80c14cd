//! A structure-aware generator: inputs that pass the parsers' syntax and
//! reach the code behind them, with extreme numbers (0, subnormals, the
//! 1e30 limit and past it), deep nesting (CSG, transforms, blob trees,
//! parentheses), long equations and huge counts. Blind mutation of the
//! shipped scenes stops at the syntax checks; these do not.

/// Choices from the fuzzer's bytes while they last (so libFuzzer's
/// mutations stay local), then from SplitMix64 seeded by them.
pub struct Rng {
    bytes: Vec<u8>,
    pos: usize,
    state: u64,
}

impl Rng {
    pub fn from_bytes(bytes: &[u8]) -> Self {
        let state = bytes.iter().fold(0x9e37_79b9_7f4a_7c15u64, |h, &b| {
            (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
        });
        Self {
            bytes: bytes.to_vec(),
            pos: 0,
            state,
        }
    }

    pub fn seeded(seed: u64) -> Self {
        Self {
            bytes: Vec::new(),
            pos: 0,
            state: seed,
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        if self.pos + 8 <= self.bytes.len() {
            let v = u64::from_le_bytes(self.bytes[self.pos..self.pos + 8].try_into().unwrap());
            self.pos += 8;
            return v;
        }
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    pub fn chance(&mut self, one_in: usize) -> bool {
        self.below(one_in) == 0
    }

    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// A size, mostly small, sometimes large: 2^(0..=bits) scaled.
    pub fn size(&mut self, bits: u32) -> usize {
        let b = self.below(bits as usize + 1) as u32;
        self.below(1usize << b) + 1
    }
}

/// A number as KDL text: ordinary values and the extremes the format
/// accepts (to 1e30, subnormals, huge integers); rarely one it refuses
/// (`#nan`, past 1e30), since one refused number stops the whole scene.
pub fn number(r: &mut Rng) -> String {
    if r.chance(400) {
        return r
            .pick(&["#nan", "#inf", "#-inf", "1e31", "1.0000001e30"])
            .to_string();
    }
    match r.below(11) {
        0..=3 => format!("{:.3}", (r.next_u64() % 2000) as f64 / 100.0 - 10.0),
        4 => r.pick(&["0", "-0.0", "1", "-1", "0.5", "2"]).to_string(),
        5 => r
            .pick(&["1e30", "-1e30", "9.99e29", "-9.99e29"])
            .to_string(),
        6 => r
            .pick(&["1e-300", "5e-324", "2.2250738585072014e-308", "-1e-300"])
            .to_string(),
        7 => r
            .pick(&["1e15", "1e-15", "65536", "4294967296", "1e20"])
            .to_string(),
        8 => format!("{}", r.next_u64() as i64),
        9 => {
            let v = f64::from_bits(r.next_u64()) % 1e30;
            if v.is_finite() {
                format!("{v:e}")
            } else {
                "0".into()
            }
        }
        _ => format!("{}", r.below(100)),
    }
}

/// An integer: small, at a documented limit, past it, or negative.
pub fn integer(r: &mut Rng) -> String {
    match r.below(6) {
        0..=2 => format!("{}", r.below(8)),
        3 => r
            .pick(&["0", "1", "65536", "65537", "1024", "1025"])
            .to_string(),
        4 => r
            .pick(&[
                "134217728",
                "2147483648",
                "4294967296",
                "18446744073709551615",
                "512",
            ])
            .to_string(),
        _ => format!("-{}", r.below(10)),
    }
}

fn vec3(r: &mut Rng) -> String {
    format!("{} {} {}", number(r), number(r), number(r))
}

/// An equation in x, y, z: random trees, deep parentheses or minus signs,
/// long flat sums, high powers.
pub fn equation(r: &mut Rng, implicit: bool) -> String {
    match r.below(8) {
        0 => {
            let n = r.size(15);
            format!("{}x{}", "(".repeat(n), ")".repeat(n))
        }
        1 => format!("{}x", "-".repeat(r.size(15))),
        2 => {
            let n = r.size(14);
            vec!["x"; n].join("+")
        }
        3 => {
            let n = r.size(10);
            let term = r.pick(&["+0*(x+y+z+1)^16", "+x^2*y^2", "-z^3", "+(x-y)^4"]);
            format!("x^2+y^2+z^2-1{}", term.repeat(n))
        }
        4 => format!("(x^2+y^2+z^2)^{} - 1", integer(r)),
        _ => {
            let depth = r.size(5);
            let mut s = expr(r, depth, implicit);
            if r.chance(3) {
                s.push_str(" = ");
                s.push_str(&expr(r, 2, implicit));
            }
            s
        }
    }
}

fn expr(r: &mut Rng, depth: usize, implicit: bool) -> String {
    if depth == 0 || r.chance(4) {
        return match r.below(5) {
            0 => "x".into(),
            1 => "y".into(),
            2 => "z".into(),
            3 => r.pick(&["a", "k", "pi", "q"]).to_string(),
            _ => number(r).trim_start_matches('#').to_string(),
        };
    }
    let a = expr(r, depth - 1, implicit);
    let b = expr(r, depth - 1, implicit);
    match r.below(if implicit { 9 } else { 6 }) {
        0 => format!("({a}+{b})"),
        1 => format!("({a}-{b})"),
        2 => format!("{a}*{b}"),
        3 => format!("({a})/({b})"),
        4 => format!("({a})^{}", r.below(20)),
        5 => format!("-({a})"),
        6 => format!(
            "{}({a})",
            r.pick(&["sin", "cos", "sqrt", "abs", "exp", "log", "tan"])
        ),
        7 => format!("{}({a},{b})", r.pick(&["min", "max", "pow", "atan2"])),
        _ => format!("({a})^({b})"),
    }
}

/// Scene text past which the generator adds only leaves: deep trees stay
/// deep, but their fan-out cannot grow the text exponentially.
const BUDGET: usize = 1 << 20;

/// One primitive node, nested up to `depth` more levels.
fn primitive(r: &mut Rng, depth: usize, out: &mut String) {
    // Below the top few levels every node nests, so deep trees are reached
    // (a chance per level would make depth 200 vanishingly rare).
    let leaf = depth == 0 || out.len() > BUDGET || (depth < 8 && r.chance(3));
    let choice = if leaf { r.below(9) } else { 9 + r.below(3) };
    match choice {
        0 => out.push_str(&format!(
            "sphere {{ center {}; radius {} }}\n",
            vec3(r),
            number(r)
        )),
        1 => out.push_str(&format!("box {{ min {}; max {} }}\n", vec3(r), vec3(r))),
        2 => out.push_str(&format!(
            "plane {{ point {}; normal {}; size {} }}\n",
            vec3(r),
            vec3(r),
            number(r)
        )),
        3 => out.push_str(&format!(
            "torus {{ major-radius {}; minor-radius {} }}\n",
            number(r),
            number(r)
        )),
        4 => out.push_str(&format!(
            "algebraic {{ equation \"{}\"; params a=0.5 k=2; bounds {} {} }}\n",
            equation(r, false),
            vec3(r),
            vec3(r)
        )),
        5 => out.push_str(&format!(
            "implicit {{ equation \"{}\"; bounds {} {} }}\n",
            equation(r, true),
            vec3(r),
            vec3(r)
        )),
        6 => out.push_str(&format!(
            "superellipsoid {{ e1 {}; e2 {} }}\n",
            number(r),
            number(r)
        )),
        7 => blob(r, depth, out),
        8 => out.push_str("mesh \"meshes/icosphere.obj\"\n"),
        9 | 10 => {
            let op: &&str = r.pick(&["union", "intersection", "difference"]);
            out.push_str(op);
            out.push_str(" {\n");
            for _ in 0..2 + r.below(2) {
                primitive(r, depth - 1, out);
            }
            out.push_str("}\n");
        }
        _ => {
            out.push_str("transform {\n");
            for _ in 0..r.below(3) {
                let op = r.pick(&["scale", "translate", "rotate-x", "rotate-y", "rotate-z"]);
                if *op == "translate" {
                    out.push_str(&format!("{op} {}\n", vec3(r)));
                } else {
                    out.push_str(&format!("{op} {}\n", number(r)));
                }
            }
            primitive(r, depth - 1, out);
            out.push_str("}\n");
        }
    }
}

fn blob(r: &mut Rng, depth: usize, out: &mut String) {
    out.push_str(&format!(
        "blob {{ kernel \"{}\"; radius {}; threshold {}\n",
        r.pick(&["soft-object", "wyvill", "rational", "gaussian"]),
        number(r),
        number(r)
    ));
    blob_members(r, depth, out);
    out.push_str("}\n");
}

fn blob_members(r: &mut Rng, depth: usize, out: &mut String) {
    // Wide at the leaves, narrow where it nests.
    let members = if depth > 0 { 1 + r.below(2) } else { r.size(6) };
    for _ in 0..members {
        let nest = depth > 0 && out.len() <= BUDGET;
        match r.below(if nest { 6 } else { 4 }) {
            0 | 1 => out.push_str(&format!("point {{ center {} }}\n", vec3(r))),
            2 => out.push_str(&format!("segment {{ from {}; to {} }}\n", vec3(r), vec3(r))),
            3 => out.push_str(&format!(
                "point {{ center {}; radius {}; weight {} }}\n",
                vec3(r),
                number(r),
                number(r)
            )),
            _ => {
                let op: &&str = r.pick(&["sum", "max", "min", "difference"]);
                out.push_str(op);
                out.push_str(" {\n");
                blob_members(r, depth - 1, out);
                out.push_str("}\n");
            }
        }
    }
}

/// A whole scene: settings, camera, lights, materials, primitives, objects
/// and instances (arrays with huge counts among them).
pub fn scene(r: &mut Rng) -> String {
    let mut s = String::new();
    if r.chance(2) {
        s.push_str(&format!(
            "settings width={} height={} spp={} max-depth={}\n",
            integer(r),
            integer(r),
            integer(r),
            integer(r)
        ));
    }
    s.push_str(&format!(
        "camera {{ position {}; look-at {}; fov {} }}\n",
        vec3(r),
        vec3(r),
        number(r)
    ));
    s.push_str(&format!("point-light {{ position {} }}\n", vec3(r)));
    s.push_str(&format!(
        "material \"m\" {{ color {}; reflect {} }}\n",
        vec3(r),
        number(r)
    ));
    let depth = match r.below(4) {
        0 => r.size(9),
        _ => r.below(4),
    };
    for _ in 0..r.size(3) {
        primitive(r, depth, &mut s);
    }
    if r.chance(2) {
        s.push_str("object \"o\" {\n");
        primitive(r, depth.min(3), &mut s);
        s.push_str("}\n");
        for _ in 0..r.size(2) {
            if r.chance(2) {
                s.push_str(&format!(
                    "instance \"o\" {{ translate {}; scale {} }}\n",
                    vec3(r),
                    number(r)
                ));
            } else {
                s.push_str(&format!(
                    "instance-array \"o\" {{ count {} {} {}; spacing {} }}\n",
                    integer(r),
                    integer(r),
                    integer(r),
                    vec3(r)
                ));
            }
        }
    }
    s
}

/// Polynomial lines for `rootray roots`: up to and past the degree limit,
/// extreme coefficients, comments.
pub fn roots(r: &mut Rng) -> String {
    let mut s = String::new();
    for _ in 0..r.size(3) {
        let n = r.size(5);
        let coeffs: Vec<String> = (0..n)
            .map(|_| number(r).trim_start_matches('#').replace("nan", "NaN"))
            .collect();
        s.push_str(&coeffs.join(" "));
        if r.chance(4) {
            s.push_str(" # c");
        }
        s.push('\n');
    }
    s
}

/// An OBJ file: vertices (some extreme), faces of 3 to thousands of
/// corners, negative and out-of-range indices, materials.
pub fn obj(r: &mut Rng) -> String {
    let mut s = String::from("o m\n");
    let nv = r.size(10);
    for _ in 0..nv {
        s.push_str(&format!("v {}\n", vec3(r).replace('#', "")));
    }
    for _ in 0..r.size(4) {
        if r.chance(5) {
            s.push_str(&format!("usemtl {}\n", r.pick(&["", "a", "\u{e6}"])));
        }
        let corners = if r.chance(4) {
            r.size(11)
        } else {
            3 + r.below(4)
        };
        s.push('f');
        for _ in 0..corners {
            let i = match r.below(10) {
                0 => -(r.below(nv) as i64 + 1),
                1 => (nv + r.below(3)) as i64,
                2 => 0,
                _ => r.below(nv) as i64 + 1,
            };
            s.push_str(&format!(" {i}"));
        }
        s.push('\n');
    }
    s
}

/// A glTF 2.0 file with one triangle primitive whose buffer (a data URI)
/// and accessors carry extreme counts, offsets, strides and values.
pub fn gltf(r: &mut Rng) -> String {
    let count = match r.below(4) {
        0 => r.pick(&[0usize, 1, 4294967295, 1 << 40]).to_string(),
        _ => format!("{}", 3 * r.size(3)),
    };
    let vals: Vec<f32> = (0..9 * 4)
        .map(|_| {
            number(r)
                .trim_start_matches('#')
                .parse::<f32>()
                .unwrap_or(f32::MAX)
        })
        .collect();
    let bytes: Vec<u8> = vals.iter().flat_map(|v| v.to_le_bytes()).collect();
    let uri = format!("data:application/octet-stream;base64,{}", base64(&bytes));
    let depth = r.size(5);
    let mut nodes = Vec::new();
    for k in 0..depth {
        let child = if k + 1 < depth {
            format!(",\"children\":[{}]", k + 1)
        } else {
            String::new()
        };
        nodes.push(format!(
            "{{\"mesh\":0,\"scale\":[{},{},{}]{child}}}",
            number(r).trim_start_matches('#').replace("nan", "0"),
            1,
            1
        ));
    }
    format!(
        concat!(
            "{{\"asset\":{{\"version\":\"{ver}\"}},\"scene\":0,\"scenes\":[{{\"nodes\":[0]}}],",
            "\"nodes\":[{nodes}],",
            "\"meshes\":[{{\"primitives\":[{{\"attributes\":{{\"POSITION\":0}},\"mode\":{mode}}}]}}],",
            "\"buffers\":[{{\"byteLength\":{blen},\"uri\":\"{uri}\"}}],",
            "\"bufferViews\":[{{\"buffer\":0,\"byteOffset\":{off},\"byteLength\":{vlen}{stride}}}],",
            "\"accessors\":[{{\"bufferView\":0,\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\"}}]}}"
        ),
        ver = r.pick(&["2.0", "2.1", "1.0", "3.0"]),
        nodes = nodes.join(","),
        mode = r.pick(&[4, 4, 4, 0, 5, 6, 7]),
        blen = if r.chance(4) { integer(r) } else { bytes.len().to_string() },
        uri = uri,
        off = r.pick(&["0", "0", "4", "4294967295"]),
        vlen = if r.chance(4) { integer(r) } else { bytes.len().to_string() },
        stride = if r.chance(4) { format!(",\"byteStride\":{}", integer(r)) } else { String::new() },
        count = count,
    )
}

fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// The generator of a target, by name.
pub fn for_target(name: &str) -> fn(&mut Rng) -> String {
    match name {
        "scene" => scene,
        "equation" => |r: &mut Rng| {
            let implicit = r.chance(2);
            equation(r, implicit)
        },
        "roots" => roots,
        "obj" => obj,
        _ => gltf,
    }
}
