//! FFI bindings for Embree 4.4 as shipped by the `embreex==4.4.0.post1` wheel.
//!
//! Why a patched copy of `embree4-sys` 0.0.12: that crate runs bindgen at build
//! time (libclang, absent on a fresh machine) over Embree **4.2** headers. Embree
//! 4.4 built with `RTC_GEOMETRY_INSTANCE_ARRAY` adds `instPrimID` to `RTCHit`,
//! `RTCHitN` and the query contexts, so the 4.2 `RTCRayHit` (80 bytes) is 16 bytes
//! too small and `rtcIntersect1` writes past it. Here the headers in `include/`
//! are the 4.2 ones patched to the 4.4 layout (see `include/embree4/rtcore_config.h`),
//! bindgen ran once (`--features regenerate-bindings`) and `src/bindings.rs` is
//! committed; its layout tests pin the sizes.
//!
//! Also here: Rust versions of the C inline initialisers bindgen cannot emit.

#![allow(non_camel_case_types)]
#![allow(non_snake_case)]
#![allow(non_upper_case_globals)]
#![allow(clippy::all)]

#[cfg(not(feature = "regenerate-bindings"))]
include!("bindings.rs");
#[cfg(feature = "regenerate-bindings")]
include!(concat!(env!("OUT_DIR"), "/bindings.rs"));

pub const RTC_INVALID_GEOMETRY_ID: u32 = u32::MAX;

/// `RTCHitN` is structure-of-arrays: field k of lane i is at `[k * N + i]`.
/// With one instance level and instance arrays: Ng xyz 0..3, u 3, v 4, primID 5,
/// geomID 6, instID 7, instPrimID 8.
pub mod hitn {
    pub const NG_X: usize = 0;
    pub const NG_Y: usize = 1;
    pub const NG_Z: usize = 2;
    pub const U: usize = 3;
    pub const V: usize = 4;
    pub const PRIM_ID: usize = 5;
    pub const GEOM_ID: usize = 6;
    pub const INST_ID: usize = 7;
    pub const INST_PRIM_ID: usize = 8;
}

/// `RTCRayN` fields, structure-of-arrays like [`hitn`]; the hit follows at `12 * N`.
pub mod rayn {
    pub const ORG_X: usize = 0;
    pub const ORG_Y: usize = 1;
    pub const ORG_Z: usize = 2;
    pub const TNEAR: usize = 3;
    pub const DIR_X: usize = 4;
    pub const DIR_Y: usize = 5;
    pub const DIR_Z: usize = 6;
    pub const TIME: usize = 7;
    pub const TFAR: usize = 8;
    pub const MASK: usize = 9;
    pub const ID: usize = 10;
    pub const FLAGS: usize = 11;
    pub const HIT_OFFSET: usize = 12;
}

/// `rtcInitRayQueryContext` (inline in C).
pub fn rtc_init_ray_query_context() -> RTCRayQueryContext {
    RTCRayQueryContext {
        instID: [RTC_INVALID_GEOMETRY_ID; RTC_MAX_INSTANCE_LEVEL_COUNT as usize],
        instPrimID: [RTC_INVALID_GEOMETRY_ID; RTC_MAX_INSTANCE_LEVEL_COUNT as usize],
    }
}

/// `rtcInitIntersectArguments` (inline in C).
pub fn rtc_init_intersect_arguments() -> RTCIntersectArguments {
    RTCIntersectArguments {
        flags: RTCRayQueryFlags::INCOHERENT,
        feature_mask: RTCFeatureFlags::ALL,
        context: std::ptr::null_mut(),
        filter: None,
        intersect: None,
    }
}

/// `rtcInitOccludedArguments` (inline in C).
pub fn rtc_init_occluded_arguments() -> RTCOccludedArguments {
    RTCOccludedArguments {
        flags: RTCRayQueryFlags::INCOHERENT,
        feature_mask: RTCFeatureFlags::ALL,
        context: std::ptr::null_mut(),
        filter: None,
        occluded: None,
    }
}
