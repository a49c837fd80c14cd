//! The layers of an EXR file: the beauty as linear radiance and the AOVs as
//! raw numbers, all from one pass over the pixels. Channels are named
//! `layer.channel` (OpenEXR's convention for layers in one part), the
//! beauty plain `R`, `G`, `B`:
//!
//! | AOV | channels | value (type) |
//! |---|---|---|
//! | color | `R` `G` `B` | linear radiance, mean of `spp` samples (f32) |
//! | depth | `depth.Z` | distance from the camera in scene units, +inf on a miss (f32) |
//! | normal | `normal.X` `.Y` `.Z` | unit world-space geometric normal facing the camera, 0 on a miss (f32) |
//! | position | `position.X` `.Y` `.Z` | world-space hit point, 0 on a miss (f32) |
//! | error | `error.Y` | bound on the absolute error of the hit point per component (the root finder's and the transforms'), 0 on a miss (f32) |
//! | id | `id.instance` `id.geometry` | the object, `u32::MAX` on a miss (u32) |
//! | hit | `hit.Y` | 1 where the ray hits, 0 elsewhere (f32) |
//! | cost | `cost.Y` | units of work along the ray ([`crate::render::cost`]), 0 where it enters no primitive's box (u32, saturating) |
//!
//! The AOVs come from the ray through the pixel center (as
//! [`crate::render::gbuffer`] traces it); the beauty from the pixel's
//! samples.

use crate::accel::Accel;
use crate::math::DVec3;
use crate::render::aov::Aov;
use crate::render::cost::{CostProbe, CostTotals};
use crate::render::driver::{
    pixel_cost, trace_window, PixelShader, RenderError, RenderRequest, RenderStats,
};
use crate::render::gbuffer::{surfel, Surfel};
use crate::render::tiles::PixelBounds;
use crate::scene::Scene;

/// One channel's samples, row-major over the window.
#[derive(Clone, Debug, PartialEq)]
pub enum Samples {
    F32(Vec<f32>),
    U32(Vec<u32>),
}

impl Samples {
    pub fn len(&self) -> usize {
        match self {
            Samples::F32(v) => v.len(),
            Samples::U32(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub name: String,
    pub samples: Samples,
}

/// The channels of a window of an image, sorted by name.
#[derive(Clone, Debug, PartialEq)]
pub struct Layers {
    pub window: PixelBounds,
    pub channels: Vec<Channel>,
}

impl Layers {
    pub fn channel(&self, name: &str) -> Option<&Samples> {
        self.channels
            .iter()
            .find(|c| c.name == name)
            .map(|c| &c.samples)
    }
}

/// What [`render_layers`] computes for one pixel.
#[derive(Default)]
struct PixelLayers {
    color: DVec3,
    surfel: Option<Surfel>,
    cost: u64,
}

/// Renders `aovs` (color among them for the beauty) over `window` of the
/// `req.width` x `req.height` image; `req.aov` is not used.
pub fn render_layers(
    scene: &Scene,
    accel: &dyn Accel,
    req: &RenderRequest,
    window: PixelBounds,
    aovs: &[Aov],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Layers, RenderStats), RenderError> {
    let shader = PixelShader::new(scene, accel, req)?;
    let color = aovs.contains(&Aov::Color);
    let hits = aovs.iter().any(|&a| a != Aov::Color && a != Aov::Cost);
    let probe = aovs
        .contains(&Aov::Cost)
        .then(|| CostProbe::new(scene.world.clone()));
    let (pixels, mut stats) =
        trace_window(req.threads, window, progress, &|x, y, count| PixelLayers {
            color: if color {
                shader.color((x, y), count)
            } else {
                DVec3::ZERO
            },
            surfel: if hits {
                count.primary += 1;
                surfel(scene, accel, &shader.frame, x, y)
            } else {
                None
            },
            cost: probe.as_ref().map_or(0, |probe| {
                if !hits && !color {
                    count.primary += 1;
                }
                pixel_cost(probe, &shader.frame, x, y)
            }),
        })?;
    if let Some(probe) = &probe {
        stats.cost = Some(CostTotals::of(probe, pixels.iter().map(|p| p.cost)));
    }
    let f32s = |name: &str, f: &dyn Fn(&PixelLayers) -> f64| Channel {
        name: name.to_string(),
        samples: Samples::F32(pixels.iter().map(|p| f(p) as f32).collect()),
    };
    let u32s = |name: &str, f: &dyn Fn(&PixelLayers) -> u32| Channel {
        name: name.to_string(),
        samples: Samples::U32(pixels.iter().map(f).collect()),
    };
    let on_hit =
        |f: fn(&Surfel) -> f64, miss: f64| move |p: &PixelLayers| p.surfel.as_ref().map_or(miss, f);
    let mut channels = Vec::new();
    for aov in Aov::ALL.into_iter().filter(|a| aovs.contains(a)) {
        match aov {
            Aov::Color => {
                channels.push(f32s("R", &|p| p.color.x));
                channels.push(f32s("G", &|p| p.color.y));
                channels.push(f32s("B", &|p| p.color.z));
            }
            Aov::Depth => channels.push(f32s("depth.Z", &on_hit(|s| s.t, f64::INFINITY))),
            Aov::Normal => {
                channels.push(f32s("normal.X", &on_hit(|s| s.normal.x, 0.0)));
                channels.push(f32s("normal.Y", &on_hit(|s| s.normal.y, 0.0)));
                channels.push(f32s("normal.Z", &on_hit(|s| s.normal.z, 0.0)));
            }
            Aov::Position => {
                channels.push(f32s("position.X", &on_hit(|s| s.position.x, 0.0)));
                channels.push(f32s("position.Y", &on_hit(|s| s.position.y, 0.0)));
                channels.push(f32s("position.Z", &on_hit(|s| s.position.z, 0.0)));
            }
            Aov::Error => channels.push(f32s("error.Y", &on_hit(|s| s.error, 0.0))),
            Aov::Id => {
                channels.push(u32s("id.instance", &|p| {
                    p.surfel.map_or(u32::MAX, |s| s.id.0)
                }));
                channels.push(u32s("id.geometry", &|p| {
                    p.surfel.map_or(u32::MAX, |s| s.id.1)
                }));
            }
            Aov::Hit => channels.push(f32s("hit.Y", &on_hit(|_| 1.0, 0.0))),
            Aov::Cost => channels.push(u32s("cost.Y", &|p| {
                u32::try_from(p.cost).unwrap_or(u32::MAX)
            })),
        }
    }
    channels.sort_by(|a, b| a.name.cmp(&b.name));
    Ok((Layers { window, channels }, stats))
}
