//! Acceleration backends. Both answer the same two questions about a world
//! ray, closest hit and occlusion, and both hand every primitive test to
//! [`World::intersect_primitive`], so they agree on every hit:
//!
//! - `embree` (feature `embree`): triangle meshes as native Embree
//!   triangles, every other shape as Embree user geometry, prototypes as
//!   Embree scenes placed by Embree instances (one instance level, which is
//!   all this Embree build allows).
//! - [`bvh`]: a two-level obvhs BVH (a BLAS per prototype, a TLAS over
//!   instances) that transforms the ray per instance itself, in either of
//!   obvhs's layouts ([`tree`]).
//!
//! [`BuildOptions`] choose how each is built ([`build_with`]).
//!
//! Rays given to either backend must have f32-representable origin and
//! direction ([`Ray::rounded_to_f32`]): Embree only takes f32.

pub mod bvh;
#[cfg(feature = "embree")]
pub mod embree;
pub mod group;
mod lbvh;
pub mod options;
mod tlas;
pub mod tree;

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use crate::math::Ray;
use crate::world::{Hit, World};

pub use options::{BuildOptions, BvhLayout, BvhPreset, EmbreeQuality};

/// A ray that is not [`Ray::is_defined`] (NaN or infinite parts, a zero
/// direction) gets an answer, never a hang: shapes whose searches would not
/// end on it check for it (a check per ray at this entry would cost every
/// ray of a render about 30 instructions).
pub trait Accel: Send + Sync {
    fn backend(&self) -> Backend;
    /// Closest hit with `t_min <= t <= t_max`.
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit>;
    /// Whether anything lies in `[t_min, t_max]` (shadow rays: any hit).
    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool;
    /// Whether [`Accel::intersect_packet`] traces rays together (else it
    /// loops over [`Accel::intersect`], and callers may as well ask one ray
    /// at a time).
    fn traces_packets(&self) -> bool {
        false
    }
    /// Whether [`Accel::occluded_packet`] traces rays together through
    /// shapes that trace groups in SIMD lanes
    /// ([`crate::shapes::Shape::traces_groups`]): only there has gathering
    /// a group's shadow rays measured worth its cost.
    fn traces_shadow_packets(&self) -> bool {
        false
    }
    /// The closest hits of several rays over one `t` range: `out[i]` is
    /// exactly [`Accel::intersect`] of `rays[i]` (`out` as long as `rays`).
    /// A backend that traces rays together (Embree's packets) overrides
    /// it; the default asks one ray at a time.
    fn intersect_packet(&self, rays: &[Ray], t_min: f64, t_max: f64, out: &mut [Option<Hit>]) {
        intersect_each(self, rays, t_min, t_max, out);
    }
    /// Occlusion of several rays: `out[i]` is exactly [`Accel::occluded`]
    /// of `rays[i]` over `[t_min, t_max[i]]` (`t_max` and `out` as long as
    /// `rays`). The default asks one ray at a time.
    fn occluded_packet(&self, rays: &[Ray], t_min: f64, t_max: &[f64], out: &mut [bool]) {
        occluded_each(self, rays, t_min, t_max, out);
    }
    /// Bytes the structure holds, where the backend can tell (see each
    /// backend's `memory_bytes`).
    fn memory_bytes(&self) -> Option<usize> {
        None
    }
}

/// [`Accel::intersect_packet`] one ray at a time.
pub(crate) fn intersect_each<A: Accel + ?Sized>(
    accel: &A,
    rays: &[Ray],
    t_min: f64,
    t_max: f64,
    out: &mut [Option<Hit>],
) {
    assert_eq!(rays.len(), out.len(), "one result per ray");
    for (ray, hit) in rays.iter().zip(out) {
        *hit = accel.intersect(ray, t_min, t_max);
    }
}

/// [`Accel::occluded_packet`] one ray at a time.
pub(crate) fn occluded_each<A: Accel + ?Sized>(
    accel: &A,
    rays: &[Ray],
    t_min: f64,
    t_max: &[f64],
    out: &mut [bool],
) {
    assert!(
        rays.len() == t_max.len() && rays.len() == out.len(),
        "one end and result per ray"
    );
    for ((ray, &end), blocked) in rays.iter().zip(t_max).zip(out) {
        *blocked = accel.occluded(ray, t_min, end);
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Backend {
    Embree,
    Bvh,
}

impl Backend {
    /// Embree when built in, the pure-Rust BVH otherwise.
    pub fn default_available() -> Self {
        if cfg!(feature = "embree") {
            Backend::Embree
        } else {
            Backend::Bvh
        }
    }

    pub fn available() -> &'static [Backend] {
        if cfg!(feature = "embree") {
            &[Backend::Embree, Backend::Bvh]
        } else {
            &[Backend::Bvh]
        }
    }
}

impl Backend {
    /// Every backend, built in or not.
    pub const ALL: [Backend; 2] = [Backend::Embree, Backend::Bvh];

    pub fn name(self) -> &'static str {
        match self {
            Backend::Embree => "embree",
            Backend::Bvh => "bvh",
        }
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Backend {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "embree" => Ok(Backend::Embree),
            "bvh" => Ok(Backend::Bvh),
            _ => Err(format!("unknown backend `{s}` (embree or bvh)")),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum AccelError {
    #[error(
        "this build has no Embree backend (built with --no-default-features); use --backend bvh"
    )]
    EmbreeNotBuilt,
    #[error("Embree: {0}")]
    Embree(String),
}

/// Builds the chosen backend over the world with the default options.
///
/// ```
/// use rootray::accel::{build, Backend};
/// use rootray::math::{DVec3, Ray};
/// use rootray::scene::SceneBuilder;
/// use rootray::shapes::sphere::Sphere;
///
/// let mut b = SceneBuilder::new();
/// b.shape(Sphere::new(DVec3::ZERO, 1.0), SceneBuilder::DEFAULT_MATERIAL);
/// let accel = build(b.build().world, Backend::Bvh).unwrap();
/// let ray = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, -1.0));
/// let hit = accel.intersect(&ray, 0.0, f64::INFINITY).unwrap();
/// assert!((hit.t() - 4.0).abs() < 1e-12);
/// assert!(!accel.occluded(&ray, 0.0, 3.9));
/// ```
pub fn build(world: Arc<World>, backend: Backend) -> Result<Box<dyn Accel>, AccelError> {
    build_with(world, backend, &BuildOptions::default())
}

/// Builds the chosen backend over the world; of `options`, Embree reads the
/// quality and robust flag, the BVH backend the preset and layout.
pub fn build_with(
    world: Arc<World>,
    backend: Backend,
    options: &BuildOptions,
) -> Result<Box<dyn Accel>, AccelError> {
    let params = options.bvh_preset.params();
    match backend {
        Backend::Bvh => Ok(match options.bvh_layout {
            BvhLayout::Cwbvh => Box::new(bvh::BvhAccel::<obvhs::cwbvh::CwBvh>::build_with(
                world, params,
            )),
            BvhLayout::Bvh2 => Box::new(bvh::BvhAccel::<obvhs::bvh2::Bvh2>::build_with(
                world, params,
            )),
        }),
        #[cfg(feature = "embree")]
        Backend::Embree => Ok(Box::new(embree::EmbreeAccel::build_with(world, options)?)),
        #[cfg(not(feature = "embree"))]
        Backend::Embree => {
            let _ = world;
            Err(AccelError::EmbreeNotBuilt)
        }
    }
}
