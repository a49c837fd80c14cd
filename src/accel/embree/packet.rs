//! Ray packets: several world rays through one `rtcIntersect4/8/16` call, so
//! that Embree's per-query entry and its walk down the top levels of the
//! BVH are paid once for the packet, not once per ray.
//!
//! Every lane keeps its own f64 state ([`LaneQuery`]); the Embree ray's `id`
//! names its lane, so the callbacks find the right state whatever lane
//! Embree hands them a ray in (its packet traversal keeps lanes, its
//! single-ray fallback inside a packet call may not). Each lane's hit is
//! therefore the one [`EmbreeAccel::intersect`] finds for that ray alone:
//! the same candidates reach the same f64 code, and [`crate::world::ClosestHit`]'s choice
//! does not depend on their order.

use std::mem::MaybeUninit;

use embree4_sys as sys;
use sys::{hitn, rayn};

use super::{EmbreeAccel, LaneQuery, QueryContext};
use crate::math::float::{next_down_f32, next_up_f32};
use crate::math::Ray;
use crate::world::Hit;

/// Rays per packet. Of Embree's widths 4, 8 and 16, 8 took the fewest
/// instructions per pixel on the race scenes (docs/benchmarks.md "Ray
/// packets").
pub(super) const PACKET_WIDTH: usize = 8;

/// `RTCRayHitN` for `N` lanes: every field is 4 bytes, structure of arrays
/// (ray fields `rayn::*`, then the hit fields `hitn::*`), the alignment
/// Embree asks of the widest packet.
#[repr(C, align(64))]
struct RayHitPacket<const N: usize> {
    fields: [[u32; N]; rayn::HIT_OFFSET + HIT_FIELDS],
}

/// Fields of `RTCHitN` with one instance level and instance arrays.
const HIT_FIELDS: usize = hitn::INST_PRIM_ID + 1;

/// The valid mask of a packet: -1 for an active lane, 0 for an idle one.
#[repr(C, align(64))]
struct ValidMask<const N: usize>([i32; N]);

// The layouts Embree's headers give (the bindings pin those sizes); the
// alignment here is at least theirs.
const _: () = {
    assert!(std::mem::size_of::<[[u32; 4]; 21]>() == std::mem::size_of::<sys::RTCRayHit4>());
    assert!(std::mem::size_of::<[[u32; 8]; 21]>() == std::mem::size_of::<sys::RTCRayHit8>());
    assert!(std::mem::size_of::<[[u32; 16]; 21]>() == std::mem::size_of::<sys::RTCRayHit16>());
    assert!(rayn::HIT_OFFSET + HIT_FIELDS == 21);
};

impl<const N: usize> RayHitPacket<N> {
    /// A packet with no lane written: Embree reads only the active lanes'
    /// values, so the idle ones are never set (zeroing the packet cost more
    /// than the rest of its setup).
    fn uninit() -> MaybeUninit<Self> {
        MaybeUninit::uninit()
    }

    /// Lane `lane` of `packet` as the f32 copy of `ray` over `[t_min,
    /// t_max]`, widened outward as the single-ray query does
    /// ([`super::embree_ray`]), with no hit yet and `id` naming its
    /// [`LaneQuery`].
    #[inline(always)]
    fn set(packet: &mut MaybeUninit<Self>, lane: usize, ray: &Ray, t_min: f64, t_max: f64) {
        debug_assert!(lane < N);
        let f = packet.as_mut_ptr() as *mut u32;
        // SAFETY: `field * N + lane` is inside the packet's fields.
        let put = |field: usize, v: u32| unsafe { f.add(field * N + lane).write(v) };
        let bits = |v: f64| (v as f32).to_bits();
        put(rayn::ORG_X, bits(ray.origin.x));
        put(rayn::ORG_Y, bits(ray.origin.y));
        put(rayn::ORG_Z, bits(ray.origin.z));
        put(rayn::TNEAR, next_down_f32(t_min).max(0.0).to_bits());
        put(rayn::DIR_X, bits(ray.dir.x));
        put(rayn::DIR_Y, bits(ray.dir.y));
        put(rayn::DIR_Z, bits(ray.dir.z));
        put(rayn::TIME, 0f32.to_bits());
        put(rayn::TFAR, next_up_f32(t_max).to_bits());
        put(rayn::MASK, u32::MAX);
        put(rayn::ID, lane as u32);
        put(rayn::FLAGS, 0);
        let hit = rayn::HIT_OFFSET;
        put(hit + hitn::PRIM_ID, sys::RTC_INVALID_GEOMETRY_ID);
        put(hit + hitn::GEOM_ID, sys::RTC_INVALID_GEOMETRY_ID);
        put(hit + hitn::INST_ID, sys::RTC_INVALID_GEOMETRY_ID);
        put(hit + hitn::INST_PRIM_ID, sys::RTC_INVALID_GEOMETRY_ID);
    }

    /// Lane `lane`'s `tfar` after an occlusion query.
    ///
    /// # Safety
    /// The lane must have been [`RayHitPacket::set`].
    unsafe fn tfar(packet: &MaybeUninit<Self>, lane: usize) -> f32 {
        f32::from_bits(*(packet.as_ptr() as *const u32).add(rayn::TFAR * N + lane))
    }
}

impl EmbreeAccel {
    /// The closest hits of up to `N` rays in one packet query.
    pub(super) fn intersect_lanes<const N: usize>(
        &self,
        rays: &[Ray],
        t_min: f64,
        t_max: f64,
        out: &mut [Option<Hit>],
    ) {
        debug_assert!(!rays.is_empty() && rays.len() <= N && rays.len() == out.len());
        // Built in place, only for the active lanes (a lane's state is some
        // hundred bytes: building the whole array and moving it cost more
        // than Embree's entry that the packet saves).
        let mut lanes = [const { MaybeUninit::<LaneQuery>::uninit() }; N];
        let mut valid = ValidMask([0i32; N]);
        let mut packet = RayHitPacket::<N>::uninit();
        for (lane, ray) in rays.iter().enumerate() {
            lanes[lane].write(LaneQuery::new(ray, t_min, t_max));
            RayHitPacket::set(&mut packet, lane, ray, t_min, t_max);
            valid.0[lane] = -1;
        }
        let mut ctx = QueryContext::new(lanes.as_mut_ptr().cast());
        let mut args = sys::rtc_init_intersect_arguments();
        // `COHERENT` took more instructions than the default on every
        // scene measured.
        args.context = &mut ctx.base;
        let (v, p) = (valid.0.as_ptr(), packet.as_mut_ptr());
        // SAFETY: `packet` and `valid` have the layout and alignment of the
        // `N`-wide Embree types (checked above); the context outlives the
        // call, and the callbacks reach `lanes` only through it.
        unsafe {
            match N {
                4 => sys::rtcIntersect4(v, self.top, p.cast(), &mut args),
                8 => sys::rtcIntersect8(v, self.top, p.cast(), &mut args),
                16 => sys::rtcIntersect16(v, self.top, p.cast(), &mut args),
                _ => unreachable!("Embree packets are 4, 8 or 16 wide"),
            }
        }
        for (hit, lane) in out.iter_mut().zip(&mut lanes) {
            // SAFETY: the lanes of `out` are the active ones, written above.
            unsafe {
                *hit = lane.assume_init_ref().closest.finish();
                lane.assume_init_drop();
            }
        }
    }

    /// The occlusion of up to `N` rays, ray `i` over `[t_min, t_max[i]]`,
    /// in one packet query.
    pub(super) fn occluded_lanes<const N: usize>(
        &self,
        rays: &[Ray],
        t_min: f64,
        t_max: &[f64],
        out: &mut [bool],
    ) {
        debug_assert!(rays.len() <= N && rays.len() == out.len() && rays.len() == t_max.len());
        if rays.is_empty() {
            return;
        }
        let mut lanes = [const { MaybeUninit::<LaneQuery>::uninit() }; N];
        let mut valid = ValidMask([0i32; N]);
        // The ray fields come first in a ray-hit packet: its start is an
        // `RTCRayN`.
        let mut packet = RayHitPacket::<N>::uninit();
        for (lane, (ray, &end)) in rays.iter().zip(t_max).enumerate() {
            lanes[lane].write(LaneQuery::new(ray, t_min, end));
            RayHitPacket::set(&mut packet, lane, ray, t_min, end);
            valid.0[lane] = -1;
        }
        let mut ctx = QueryContext::new(lanes.as_mut_ptr().cast());
        let mut args = sys::rtc_init_occluded_arguments();
        args.context = &mut ctx.base;
        let (v, p) = (valid.0.as_ptr(), packet.as_mut_ptr());
        // SAFETY: as in `intersect_lanes`.
        unsafe {
            match N {
                4 => sys::rtcOccluded4(v, self.top, p.cast(), &mut args),
                8 => sys::rtcOccluded8(v, self.top, p.cast(), &mut args),
                16 => sys::rtcOccluded16(v, self.top, p.cast(), &mut args),
                _ => unreachable!("Embree packets are 4, 8 or 16 wide"),
            }
        }
        for (lane, blocked) in out.iter_mut().enumerate() {
            // SAFETY: the lanes of `out` are the active ones, written above.
            unsafe {
                *blocked = RayHitPacket::tfar(&packet, lane) == f32::NEG_INFINITY;
                lanes[lane].assume_init_drop();
            }
        }
    }
}
