//! Decoders of the scene-wide nodes: `settings`, `background`, `camera`,
//! the lights and `material`.

use super::fields::Fields;
use super::source::Source;
use super::Result;
use crate::math::DVec3;
use crate::scene::camera::{Camera, FovAxis};
use crate::scene::kdl::Node;
use crate::scene::light::Light;
use crate::scene::material::Material;
use crate::scene::RenderOptions;

/// At most 2^28 pixels (16k x 16k): beyond that the film alone would take
/// gigabytes.
pub const MAX_PIXELS: u64 = 1 << 28;
pub const MAX_SIDE: u32 = 1 << 16;
pub const MAX_SPP: u32 = 1 << 16;
pub const MAX_DEPTH: u32 = 1024;

pub fn settings(src: &Source, node: &Node) -> Result<RenderOptions> {
    let o = Fields::decode(src, node, |f| {
        let d = RenderOptions::default();
        let o = RenderOptions {
            width: f.integer("width", 1, MAX_SIDE)?.unwrap_or(d.width),
            height: f.integer("height", 1, MAX_SIDE)?.unwrap_or(d.height),
            spp: f.integer("spp", 1, MAX_SPP)?.unwrap_or(d.spp),
            max_depth: f.integer("max-depth", 0, MAX_DEPTH)?.unwrap_or(d.max_depth),
            fps: f.number("fps")?.unwrap_or(d.fps),
        };
        f.check("fps", o.fps > 0.0 && o.fps <= 1000.0, "in (0, 1000]")?;
        Ok(o)
    })?;
    if o.width as u64 * o.height as u64 > MAX_PIXELS {
        return Err(src.error(
            node.span.start,
            "settings",
            format!("{}x{} is more than {MAX_PIXELS} pixels", o.width, o.height),
        ));
    }
    Ok(o)
}

/// `background r g b`: the node itself is the value.
pub fn background(src: &Source, node: &Node) -> Result<DVec3> {
    let c = DVec3::from_array(super::fields::Field::Child(node).array::<3>(src, "background")?);
    if c.min_element() < 0.0 {
        return Err(src.error(
            node.span.start,
            "background",
            "`background` must be a color with non-negative components",
        ));
    }
    Ok(c)
}

pub fn camera(src: &Source, node: &Node) -> Result<Camera> {
    let cam = Fields::decode(src, node, |f| {
        let d = Camera::default();
        Ok(Camera {
            position: f.vec3("position")?.unwrap_or(d.position),
            look_at: f.vec3("look-at")?.unwrap_or(d.look_at),
            up: f.direction("up")?.unwrap_or(d.up),
            fov: fov(f, d.fov)?,
            fov_axis: fov_axis(f, d.fov_axis)?,
        })
    })?;
    if cam.frame(1, 1).is_none() {
        return Err(src.error(
            node.span.start,
            "camera",
            "`position` equals `look-at`, or `up` is parallel to the view direction",
        ));
    }
    Ok(cam)
}

fn fov(f: &Fields, default: f64) -> Result<f64> {
    let fov = f.number("fov")?.unwrap_or(default);
    f.check(
        "fov",
        fov > 0.0 && fov < 180.0,
        "between 0 and 180 degrees (exclusive)",
    )?;
    Ok(fov)
}

fn fov_axis(f: &Fields, default: FovAxis) -> Result<FovAxis> {
    match f.string("fov-axis")? {
        None => Ok(default),
        Some("vertical") => Ok(FovAxis::Vertical),
        Some("horizontal") => Ok(FovAxis::Horizontal),
        Some(other) => Err(f.error(
            "fov-axis",
            format!("`fov-axis` must be \"vertical\" or \"horizontal\", found \"{other}\""),
        )),
    }
}

/// `color` times `intensity` (default white, 1).
fn light_color(f: &Fields) -> Result<DVec3> {
    let color = f.color("color")?.unwrap_or(DVec3::ONE);
    Ok(color * f.non_negative("intensity", 1.0)?)
}

pub fn point_light(src: &Source, node: &Node) -> Result<Light> {
    Fields::decode(src, node, |f| {
        Ok(Light::Point {
            position: f.required("position", f.vec3("position")?)?,
            color: light_color(f)?,
            falloff: f.boolean("falloff")?.unwrap_or(false),
        })
    })
}

pub fn directional_light(src: &Source, node: &Node) -> Result<Light> {
    Fields::decode(src, node, |f| {
        Ok(Light::Directional {
            direction: f.required("direction", f.direction("direction")?)?,
            color: light_color(f)?,
        })
    })
}

/// `material "name" { ... }`: the name and the material.
pub fn material<'a>(src: &'a Source, node: &'a Node<'a>) -> Result<(&'a str, Material)> {
    Fields::decode(src, node, |f| {
        let d = Material::default();
        let m = Material {
            color: f.color("color")?.unwrap_or(d.color),
            ambient: f.non_negative("ambient", d.ambient)?,
            diffuse: f.non_negative("diffuse", d.diffuse)?,
            specular: f.non_negative("specular", d.specular)?,
            shininess: f.non_negative("shininess", d.shininess)?,
            reflect: f.non_negative("reflect", d.reflect)?,
        };
        f.check("reflect", m.reflect <= 1.0, "in [0, 1]")?;
        Ok((f.argument(0, "name")?, m))
    })
}
