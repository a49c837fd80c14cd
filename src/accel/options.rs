//! How an acceleration structure is built: Embree's build quality and
//! robust flag, obvhs's build preset and node layout. The default is what
//! [`crate::accel::build`] uses; `rootray bench bvh` sweeps the rest.

use std::fmt;
use std::str::FromStr;

use obvhs::BvhBuildParams;

/// Embree's `RTCBuildQuality` for a committed scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EmbreeQuality {
    Low,
    Medium,
    High,
}

/// One of obvhs's `BvhBuildParams` constructors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BvhPreset {
    Fastest,
    VeryFast,
    Fast,
    Medium,
    Slow,
    VerySlow,
}

/// The obvhs tree the BVH backend traverses: the compressed 8-wide CWBVH or
/// the binary BVH2 it is collapsed from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BvhLayout {
    Cwbvh,
    Bvh2,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BuildOptions {
    /// Of every Embree scene, except that `Low` is not given to a top scene
    /// holding instances ([`BuildOptions::embree_top_quality`]).
    pub embree_quality: EmbreeQuality,
    /// `RTC_SCENE_FLAG_ROBUST` on every Embree scene: traversal that never
    /// misses a box edge at the price of some speed.
    pub robust: bool,
    /// Embree answers [`crate::accel::Accel::intersect_packet`] with ray
    /// packets in a world holding any shape that is not a triangle mesh
    /// (where they measured faster, docs/benchmarks.md "Ray packets"); off,
    /// or in a world of meshes only, it asks one ray at a time. The hits
    /// are the same either way.
    pub packets: bool,
    /// Of the BVH backend's prototype trees (BLAS); its top level is
    /// always a CWBVH at `medium` ([`crate::accel::bvh`]).
    pub bvh_preset: BvhPreset,
    pub bvh_layout: BvhLayout,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            embree_quality: EmbreeQuality::Medium,
            robust: true,
            packets: true,
            bvh_preset: BvhPreset::Medium,
            bvh_layout: BvhLayout::Cwbvh,
        }
    }
}

impl BuildOptions {
    /// The quality of a top scene: Embree 4.4.0 crashes building instance
    /// arrays at `Low` (Embree issue #539, fixed after 4.4.0), so a top
    /// scene that holds instances is built at `Medium` instead; a top scene
    /// of directly attached geometry only (one unplaced mesh) takes the
    /// chosen quality.
    pub fn embree_top_quality(&self, holds_instances: bool) -> EmbreeQuality {
        match self.embree_quality {
            EmbreeQuality::Low if holds_instances => EmbreeQuality::Medium,
            q => q,
        }
    }
}

impl EmbreeQuality {
    pub const ALL: [EmbreeQuality; 3] = [Self::Low, Self::Medium, Self::High];

    pub fn name(self) -> &'static str {
        match self {
            Self::Low => "low",
            Self::Medium => "medium",
            Self::High => "high",
        }
    }
}

impl BvhPreset {
    pub const ALL: [BvhPreset; 6] = [
        Self::Fastest,
        Self::VeryFast,
        Self::Fast,
        Self::Medium,
        Self::Slow,
        Self::VerySlow,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Self::Fastest => "fastest",
            Self::VeryFast => "very-fast",
            Self::Fast => "fast",
            Self::Medium => "medium",
            Self::Slow => "slow",
            Self::VerySlow => "very-slow",
        }
    }

    /// obvhs's parameters. `pre_split` (of `slow` and `very-slow`) only
    /// acts when obvhs builds from its own triangles; the backend builds
    /// from boxes.
    pub fn params(self) -> BvhBuildParams {
        match self {
            Self::Fastest => BvhBuildParams::fastest_build(),
            Self::VeryFast => BvhBuildParams::very_fast_build(),
            Self::Fast => BvhBuildParams::fast_build(),
            Self::Medium => BvhBuildParams::medium_build(),
            Self::Slow => BvhBuildParams::slow_build(),
            Self::VerySlow => BvhBuildParams::very_slow_build(),
        }
    }
}

impl BvhLayout {
    pub const ALL: [BvhLayout; 2] = [Self::Cwbvh, Self::Bvh2];

    pub fn name(self) -> &'static str {
        match self {
            Self::Cwbvh => "cwbvh",
            Self::Bvh2 => "bvh2",
        }
    }
}

/// `FromStr` and `Display` by the names above.
macro_rules! named {
    ($t:ty, $what:literal) => {
        impl FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                <$t>::ALL
                    .into_iter()
                    .find(|v| v.name() == s)
                    .ok_or_else(|| {
                        let names: Vec<&str> = <$t>::ALL.iter().map(|v| v.name()).collect();
                        format!("unknown {} `{s}` ({})", $what, names.join(", "))
                    })
            }
        }
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}
named!(EmbreeQuality, "Embree build quality");
named!(BvhPreset, "obvhs build preset");
named!(BvhLayout, "obvhs layout");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_low_stays_off_instanced_top_scenes() {
        for p in BvhPreset::ALL {
            assert_eq!(p.name().parse::<BvhPreset>(), Ok(p));
        }
        assert!("slowest".parse::<BvhPreset>().is_err());
        let low = BuildOptions {
            embree_quality: EmbreeQuality::Low,
            ..BuildOptions::default()
        };
        assert_eq!(low.embree_top_quality(true), EmbreeQuality::Medium);
        assert_eq!(low.embree_top_quality(false), EmbreeQuality::Low);
    }
}
