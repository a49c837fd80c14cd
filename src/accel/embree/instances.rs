//! Placements as Embree instance arrays (`INSTANCE_ARRAY`, Embree 4.3+):
//! one array geometry per prototype for the explicit instances, and one per
//! [`InstanceRun`](crate::world::InstanceRun) sharing the run's records, so an
//! instance costs Embree its 48-byte transform and its share of the top BVH
//! (one `INSTANCE` geometry per instance cost several hundred bytes).
//!
//! Embree reports a hit's array (`instID`, the array's `geomID`) and the
//! element within it (`instPrimID`); [`ArrayInstances`] turns the pair back
//! into our instance index.

use std::ffi::c_void;

use embree4_sys as sys;

use super::Device;
use crate::world::{Affine32, Slot, World};

/// Which of our instances an array's elements are.
pub(crate) enum ArrayInstances {
    /// Explicit instances of one prototype, by index.
    Listed { prototype: u32, instances: Vec<u32> },
    /// Run `run` of the world, whose elements are consecutive instances.
    Run { run: usize, start: u32 },
}

impl ArrayInstances {
    #[inline]
    pub fn instance(&self, element: u32) -> u32 {
        match self {
            ArrayInstances::Listed { instances, .. } => instances[element as usize],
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

/// The arrays the top scene gets, in `geomID` order: the explicit instances
/// not inlined, grouped by prototype, then one per run.
pub(crate) fn plan(world: &World, inline: &[Option<u32>]) -> Vec<ArrayInstances> {
    let mut listed: Vec<Vec<u32>> = vec![Vec::new(); world.prototypes.len()];
    for (ii, inst) in world.instances.explicit().iter().enumerate() {
        if inline[inst.prototype as usize].is_none() {
            listed[inst.prototype as usize].push(ii as u32);
        }
    }
    let mut arrays: Vec<ArrayInstances> = listed
        .into_iter()
        .enumerate()
        .filter(|(_, l)| !l.is_empty())
        .map(|(p, instances)| ArrayInstances::Listed {
            prototype: p as u32,
            instances,
        })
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
        let g = sys::rtcNewGeometry(device.raw(), sys::RTCGeometryType::INSTANCE_ARRAY);
        let stride = std::mem::size_of::<Affine32>();
        match array {
            ArrayInstances::Listed {
                prototype,
                instances,
            } => {
                sys::rtcSetGeometryInstancedScene(g, prototypes[*prototype as usize]);
                let buf = sys::rtcSetNewGeometryBuffer(
                    g,
                    sys::RTCBufferType::TRANSFORM,
                    0,
                    sys::RTCFormat::FLOAT3X4_COLUMN_MAJOR,
                    stride,
                    instances.len(),
                ) as *mut Affine32;
                if buf.is_null() {
                    sys::rtcReleaseGeometry(g);
                    continue;
                }
                for (k, &ii) in instances.iter().enumerate() {
                    let Slot::Explicit(inst) = world.instances.slot(ii as usize) else {
                        unreachable!("listed arrays hold explicit instances")
                    };
                    *buf.add(k) = Affine32::from_transform(&inst.transform);
                }
            }
            ArrayInstances::Run { run, .. } => {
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
            }
        }
        sys::rtcCommitGeometry(g);
        sys::rtcAttachGeometryByID(top, g, id as u32);
        sys::rtcReleaseGeometry(g);
    }
}
