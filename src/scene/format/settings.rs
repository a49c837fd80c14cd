//! Decoders of the scene-wide nodes: `settings`, `background`, `camera`,
//! the lights and `material`.

use super::fields::Fields;
use super::source::Source;
use super::Result;
use crate::math::DVec3;
use crate::scene::camera::{Camera, FovAxis};
use crate::scene::kdl::Node;
use crate::scene::light::{AreaLight, AreaShape, Light};
use crate::scene::material::{Dielectric, Material};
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
            aperture: f.non_negative("aperture", d.aperture)?,
            focus_distance: match f.number("focus-distance")? {
                Some(v) => {
                    f.check("focus-distance", v > 0.0, "positive")?;
                    Some(v)
                }
                None => None,
            },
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

/// Most shadow rays per area light and shaded point.
pub const MAX_LIGHT_SAMPLES: u32 = 1024;

pub fn area_light(src: &Source, node: &Node) -> Result<Light> {
    Fields::decode(src, node, |f| {
        let center = f.required("center", f.vec3("center")?)?;
        let shape = match f.string("shape")?.unwrap_or("sphere") {
            "sphere" => {
                let radius = f.number("radius")?.unwrap_or(0.5);
                f.check("radius", radius > 0.0, "positive")?;
                AreaShape::Sphere { center, radius }
            }
            "rect" => {
                let edge_u = f.required("edge-u", f.direction("edge-u")?)?;
                let edge_v = f.required("edge-v", f.direction("edge-v")?)?;
                f.check(
                    "edge-v",
                    edge_u.cross(edge_v).try_normalize().is_some(),
                    "not parallel to `edge-u`",
                )?;
                AreaShape::Rect {
                    center,
                    edge_u,
                    edge_v,
                }
            }
            other => {
                return Err(f.error(
                    "shape",
                    format!("`shape` must be \"sphere\" or \"rect\", found \"{other}\""),
                ))
            }
        };
        let samples = f.integer("samples", 1, MAX_LIGHT_SAMPLES)?.unwrap_or(16);
        let k = (samples as f64).sqrt().round() as u32;
        f.check(
            "samples",
            k * k == samples,
            "a square number (1, 4, 9, 16, ...): the samples are a k x k grid",
        )?;
        Ok(Light::Area(AreaLight {
            shape,
            color: light_color(f)?,
            falloff: f.boolean("falloff")?.unwrap_or(false),
            samples,
        }))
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
            pigment: match f.field("pigment")? {
                Some(p) => Some(super::pigments::decode(src, p.node(src)?)?),
                None => None,
            },
            dielectric: dielectric(f)?,
        };
        f.check("reflect", m.reflect <= 1.0, "in [0, 1]")?;
        f.check(
            "reflect",
            m.reflect == 0.0 || m.dielectric.is_none(),
            "0 with `ior`: a dielectric reflects by its Fresnel term",
        )?;
        Ok((f.argument(0, "name")?, m))
    })
}

/// `ior` with optional `absorption r g b` (the colour light keeps after
/// `absorption-distance` inside, default 1).
fn dielectric(f: &Fields) -> Result<Option<Dielectric>> {
    let Some(ior) = f.number("ior")? else {
        for key in ["absorption", "absorption-distance"] {
            if f.has(key)? {
                return Err(f.error(key, format!("`{key}` needs `ior` (a dielectric)")));
            }
        }
        return Ok(None);
    };
    f.check("ior", (1e-3..=100.0).contains(&ior), "in [0.001, 100]")?;
    let color = f.color("absorption")?.unwrap_or(DVec3::ONE);
    f.check(
        "absorption",
        color.max_element() <= 1.0 && color.min_element() > 0.0,
        "a color in (0, 1]: what light keeps after `absorption-distance`",
    )?;
    let distance = f.number("absorption-distance")?.unwrap_or(1.0);
    f.check("absorption-distance", distance > 0.0, "positive")?;
    // exp(-sigma d) = color at d = distance.
    let sigma = -DVec3::new(color.x.ln(), color.y.ln(), color.z.ln()) / distance;
    Ok(Some(Dielectric {
        ior,
        sigma: sigma.max(DVec3::ZERO),
    }))
}
