//! Placements in Embree's top scene:
//!
//! - each explicit instance as one `INSTANCE` geometry: several hundred
//!   bytes each, but the fastest to traverse, and explicit instances are
//!   as few as the lines that write them;
//! - each [`InstanceRun`](crate::world::InstanceRun) as one instance array
//!   (`INSTANCE_ARRAY`, Embree 4.3+) reading the run's records in place, so
//!   a bulk instance costs Embree only its share of the top BVH. Traversing
//!   an array costs more per ray than an instance (docs/benchmarks.md).
//!
//! Embree reports a hit's geometry (`instID`, its `geomID`) and the element
//! within an array (`instPrimID`); [`ArrayInstances`] turns the pair back
//! into our instance index.

use std::ffi::c_void;

use embree4_sys as sys;

use super::Device;
use crate::world::{Affine32, Slot, World};

/// Which of our instances a top-scene instance geometry places.
pub(crate) enum ArrayInstances {
    /// One explicit instance.
    Single(u32),
    /// Run `run` of the world, whose elements are consecutive instances.
    Run { run: usize, start: u32 },
}

impl ArrayInstances {
    #[inline]
    pub fn instance(&self, element: u32) -> u32 {
        match self {
            ArrayInstances::Single(instance) => *instance,
            ArrayInstances::Run { start, .. } => start + element,
        }
    }
}

/// For each prototype, the instance that places it if that is its only
/// placement and it has no transform: such a prototype's geometry goes
/// straight into the top scene, where a ray meets it without an instance
/// step.
pub(crate) fn inline_instances(world: &World) -> Vec<Option<u32>> {
    let mut placements = vec![0u32; world.prototypes.len()];
    for p in world.instances.prototypes() {
        placements[p as usize] += 1;
    }
    let mut inline = vec![None; world.prototypes.len()];
    for (ii, inst) in world.instances.explicit().iter().enumerate() {
        let p = inst.prototype as usize;
        if placements[p] == 1 && inst.transform.is_identity() {
            inline[p] = Some(ii as u32);
        }
    }
    inline
}

/// The instance geometries the top scene gets, in `geomID` order: the
/// explicit instances not inlined, then one array per run.
pub(crate) fn plan(world: &World, inline: &[Option<u32>]) -> Vec<ArrayInstances> {
    let mut arrays: Vec<ArrayInstances> = world
        .instances
        .explicit()
        .iter()
        .enumerate()
        .filter(|(_, inst)| inline[inst.prototype as usize].is_none())
        .map(|(ii, _)| ArrayInstances::Single(ii as u32))
        .collect();
    arrays.extend(
        (0..world.instances.runs().len()).map(|run| ArrayInstances::Run {
            run,
            start: world.instances.run_start(run) as u32,
        }),
    );
    arrays
}

/// Attaches the planned arrays to `top` with `geomID` = their position in
/// `arrays`; a run's array reads the run's records in place.
///
/// # Safety
/// The prototype scenes must be committed and alive, and `world` must
/// outlive `top` (runs share their records with Embree).
pub(crate) unsafe fn attach(
    device: &Device,
    world: &World,
    prototypes: &[sys::RTCScene],
    arrays: &[ArrayInstances],
    top: sys::RTCScene,
) {
    for (id, array) in arrays.iter().enumerate() {
        let stride = std::mem::size_of::<Affine32>();
        let g = match array {
            ArrayInstances::Single(ii) => {
                let Slot::Explicit(inst) = world.instances.slot(*ii as usize) else {
                    unreachable!("single instances are explicit")
                };
                let g = sys::rtcNewGeometry(device.raw(), sys::RTCGeometryType::INSTANCE);
                sys::rtcSetGeometryInstancedScene(g, prototypes[inst.prototype as usize]);
                let m = Affine32::from_transform(&inst.transform);
                sys::rtcSetGeometryTransform(
                    g,
                    0,
                    sys::RTCFormat::FLOAT3X4_COLUMN_MAJOR,
                    m.0.as_ptr() as *const c_void,
                );
                g
            }
            ArrayInstances::Run { run, .. } => {
                let g = sys::rtcNewGeometry(device.raw(), sys::RTCGeometryType::INSTANCE_ARRAY);
                let run = &world.instances.runs()[*run];
                sys::rtcSetGeometryInstancedScene(g, prototypes[run.prototype as usize]);
                sys::rtcSetSharedGeometryBuffer(
                    g,
                    sys::RTCBufferType::TRANSFORM,
                    0,
                    sys::RTCFormat::FLOAT3X4_COLUMN_MAJOR,
                    run.placements.as_ptr() as *const c_void,
                    0,
                    stride,
                    run.placements.len(),
                );
                g
            }
        };
        sys::rtcCommitGeometry(g);
        sys::rtcAttachGeometryByID(top, g, id as u32);
        sys::rtcReleaseGeometry(g);
    }
}
