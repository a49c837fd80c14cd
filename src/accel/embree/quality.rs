//! [`BuildOptions`] in Embree's terms.

use embree4_sys as sys;

use crate::accel::{BuildOptions, EmbreeQuality};

pub(crate) fn scene_flags(options: &BuildOptions) -> sys::RTCSceneFlags {
    if options.robust {
        sys::RTCSceneFlags::ROBUST
    } else {
        sys::RTCSceneFlags::NONE
    }
}

pub(crate) fn build_quality(quality: EmbreeQuality) -> sys::RTCBuildQuality {
    match quality {
        EmbreeQuality::Low => sys::RTCBuildQuality::LOW,
        EmbreeQuality::Medium => sys::RTCBuildQuality::MEDIUM,
        EmbreeQuality::High => sys::RTCBuildQuality::HIGH,
    }
}
