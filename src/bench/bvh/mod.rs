//! `rootray bench bvh`: the acceleration structures under every build
//! setting — Embree's build quality and robust flag, obvhs's presets in
//! both its layouts — on the same rays ([`rays`]): build time, bytes, and
//! rays per second for primary, shadow (any hit) and incoherent rays on one
//! thread and on all of rayon's. Beside each, the library alone on the same
//! triangles ([`raw`]), so the renderer's cost over the library is a ratio:
//! the two take turns within every timed repeat, and single-thread passes
//! are timed by the caller's clock (the CLI's: process CPU time), so the
//! load of other processes on a shared machine stays out of the ratio.
//!
//! Before anything is timed, every setting's answers are compared with the
//! reference setting's (the default build on the default backend): the
//! renderer promises the same hits on every backend and setting, so a
//! differing ray is a finding, counted and listed. Settings that do not
//! promise it — Embree without its robust flag, and the raw library paths
//! with their f32 triangle tests — are compared and reported, not judged.

pub mod raw;
#[cfg(feature = "embree")]
pub mod raw_embree;
pub mod raw_obvhs;
pub mod rays;
pub mod scenes;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::CwBvh;
use rayon::prelude::*;

use crate::accel::{
    self, Accel, AccelError, Backend, BuildOptions, BvhLayout, BvhPreset, EmbreeQuality,
};
use crate::bench::table::Table;
use crate::scene::{Scene, SceneError};
use crate::world::{GeometryKind, PrimRef, World};
use raw::RawTracer;
use rays::{Kind, Query, RaySets};

#[derive(Debug, thiserror::Error)]
pub enum BvhBenchError {
    #[error("{0}")]
    Scene(#[from] SceneError),
    #[error("{0}")]
    Accel(#[from] AccelError),
    #[error("unknown builtin scene `{0}` (builtin: {1})")]
    UnknownBuiltin(String, String),
    #[error("{}: no bounded geometry to frame", .0.display())]
    Unframeable(PathBuf),
    #[error("{}: {message}", path.display())]
    Io { path: PathBuf, message: String },
    #[error("{0}: the camera has no view (position at look-at, or up along the view)")]
    Camera(String),
}

/// One build setting of one backend.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Candidate {
    pub backend: Backend,
    pub options: BuildOptions,
}

impl Candidate {
    /// The reference: the default build on the default backend.
    pub fn reference() -> Self {
        Self {
            backend: Backend::default_available(),
            options: BuildOptions::default(),
        }
    }

    /// Every setting of every backend this build has: Embree's three
    /// qualities with and without the robust flag, obvhs's presets in both
    /// layouts.
    pub fn all() -> Vec<Self> {
        let mut v = Vec::new();
        if Backend::available().contains(&Backend::Embree) {
            for robust in [true, false] {
                for q in EmbreeQuality::ALL {
                    v.push(Self {
                        backend: Backend::Embree,
                        options: BuildOptions {
                            embree_quality: q,
                            robust,
                            ..BuildOptions::default()
                        },
                    });
                }
            }
        }
        for layout in BvhLayout::ALL {
            for preset in BvhPreset::ALL {
                v.push(Self {
                    backend: Backend::Bvh,
                    options: BuildOptions {
                        bvh_preset: preset,
                        bvh_layout: layout,
                        ..BuildOptions::default()
                    },
                });
            }
        }
        v
    }

    /// The family (one plot series): `embree robust`, `embree`, `cwbvh`,
    /// `bvh2`.
    pub fn family(&self) -> &'static str {
        match (self.backend, self.options.robust, self.options.bvh_layout) {
            (Backend::Embree, true, _) => "embree robust",
            (Backend::Embree, false, _) => "embree",
            (Backend::Bvh, _, BvhLayout::Cwbvh) => "obvhs cwbvh",
            (Backend::Bvh, _, BvhLayout::Bvh2) => "obvhs bvh2",
        }
    }

    /// The setting within the family: quality or preset.
    pub fn setting(&self) -> &'static str {
        match self.backend {
            Backend::Embree => self.options.embree_quality.name(),
            Backend::Bvh => self.options.bvh_preset.name(),
        }
    }

    pub fn label(&self) -> String {
        format!("{} {}", self.family(), self.setting())
    }

    /// Whether the renderer promises this setting the reference's hits.
    pub fn promises_same_hits(&self) -> bool {
        self.backend == Backend::Bvh || self.options.robust
    }
}

#[derive(Clone, Debug)]
pub struct BvhBenchConfig {
    pub width: u32,
    pub height: u32,
    /// Timed passes over each ray set; the fastest is kept.
    pub repeats: usize,
    pub candidates: Vec<Candidate>,
    /// Also time the raw library traversals.
    pub raw: bool,
}

impl Default for BvhBenchConfig {
    fn default() -> Self {
        Self {
            width: 320,
            height: 240,
            repeats: 3,
            candidates: Candidate::all(),
            raw: true,
        }
    }
}

/// Rays per second on one thread and on all of rayon's; NaN for an empty
/// ray set.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rates {
    pub one: f64,
    pub all: f64,
}

/// The rays of one set whose answers differ from those compared with.
#[derive(Clone, Debug, Default)]
pub struct Differences {
    pub count: usize,
    /// The first few ray indices.
    pub first: Vec<usize>,
}

/// How many differing ray indices a [`Differences`] keeps.
const LISTED: usize = 8;

impl Differences {
    fn of<A: PartialEq + Sync>(a: &[A], b: &[A]) -> Self {
        let mut d = Differences::default();
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            if x != y {
                d.count += 1;
                if d.first.len() < LISTED {
                    d.first.push(i);
                }
            }
        }
        d
    }
}

/// The library alone on the same triangles and rays.
#[derive(Clone, Debug)]
pub struct RawResult {
    pub build_seconds: f64,
    pub bytes: usize,
    pub rates: [Rates; 3],
    /// Against the renderer's answers of the same setting (which triangle,
    /// or whether blocked; t is not compared, raw t is f32).
    pub vs_ours: [Differences; 3],
}

#[derive(Clone, Debug)]
pub struct Measurement {
    pub candidate: Candidate,
    pub build_seconds: f64,
    /// [`Accel::memory_bytes`].
    pub bytes: Option<usize>,
    pub rates: [Rates; 3],
    /// Against the reference's answers (primitive and bit-exact t).
    pub vs_reference: [Differences; 3],
    pub raw: Option<RawResult>,
}

#[derive(Clone, Debug)]
pub struct SceneResult {
    pub name: String,
    /// Instanced triangles and user geometries (placed).
    pub triangles: usize,
    pub user_geometries: usize,
    pub rays: [usize; 3],
    pub measurements: Vec<Measurement>,
    /// Why there is no raw library path, if there is none.
    pub no_raw: Option<&'static str>,
}

#[derive(Clone, Debug)]
pub struct BvhReport {
    pub scenes: Vec<SceneResult>,
    /// rayon's threads for the "all threads" rates.
    pub threads: usize,
    pub reference: Candidate,
}

/// A closest hit as compared: primitive and the bits of t.
type Answer = Option<(PrimRef, u64)>;

/// The answer recorded for a blocked shadow ray.
const BLOCKED: PrimRef = PrimRef {
    instance: 0,
    geometry: 0,
    prim: 0,
};

fn answers(accel: &dyn Accel, kind: Kind, queries: &[Query]) -> Vec<Answer> {
    queries
        .par_iter()
        .map(|q| {
            if kind.any_hit() {
                accel
                    .occluded(&q.ray, q.t_min, q.t_max)
                    .then_some((BLOCKED, 0))
            } else {
                accel
                    .intersect(&q.ray, q.t_min, q.t_max)
                    .map(|h| (h.prim, h.t().to_bits()))
            }
        })
        .collect()
}

fn raw_answers(raw: &dyn RawTracer, kind: Kind, queries: &[Query]) -> Vec<Option<PrimRef>> {
    queries
        .par_iter()
        .map(|q| {
            if kind.any_hit() {
                raw.occluded(q).then_some(BLOCKED)
            } else {
                raw.intersect(q)
            }
        })
        .collect()
}

/// What a timed pass runs: whether each query hit.
type Trace<'a> = &'a (dyn Fn(&Query) -> bool + Sync);

/// The clocks of the timed passes: `one` (seconds) for the single-thread
/// passes, where the process's CPU time keeps other processes' load out of
/// the figure; the wall clock for the passes on all threads.
pub struct Clocks<'a> {
    pub one: &'a dyn Fn() -> f64,
}

/// Rays per second of each of `traces` over `queries`, the fastest of
/// `repeats` passes each, on this thread and on all of rayon's. The traces
/// take turns within every repeat, so a change of the machine's load
/// reaches all of them alike and their ratio holds.
fn rates(queries: &[Query], repeats: usize, clocks: &Clocks, traces: &[Trace]) -> Vec<Rates> {
    let n = queries.len() as f64;
    if queries.is_empty() {
        return vec![
            Rates {
                one: f64::NAN,
                all: f64::NAN
            };
            traces.len()
        ];
    }
    let mut one = vec![f64::INFINITY; traces.len()];
    let mut all = vec![f64::INFINITY; traces.len()];
    for _ in 0..repeats.max(1) {
        for (k, trace) in traces.iter().enumerate() {
            let t0 = (clocks.one)();
            std::hint::black_box(queries.iter().filter(|q| trace(q)).count());
            one[k] = one[k].min((clocks.one)() - t0);
        }
    }
    for _ in 0..repeats.max(1) {
        for (k, trace) in traces.iter().enumerate() {
            let start = Instant::now();
            std::hint::black_box(
                queries
                    .par_chunks(256)
                    .map(|c| c.iter().filter(|q| trace(q)).count())
                    .sum::<usize>(),
            );
            all[k] = all[k].min(start.elapsed().as_secs_f64());
        }
    }
    one.iter()
        .zip(&all)
        .map(|(o, a)| Rates {
            one: n / o,
            all: n / a,
        })
        .collect()
}

fn accel_trace(accel: &dyn Accel, kind: Kind) -> Box<dyn Fn(&Query) -> bool + Sync + '_> {
    if kind.any_hit() {
        Box::new(move |q| accel.occluded(&q.ray, q.t_min, q.t_max))
    } else {
        Box::new(move |q| accel.intersect(&q.ray, q.t_min, q.t_max).is_some())
    }
}

fn raw_trace(raw: &dyn RawTracer, kind: Kind) -> Box<dyn Fn(&Query) -> bool + Sync + '_> {
    if kind.any_hit() {
        Box::new(move |q| raw.occluded(q))
    } else {
        Box::new(move |q| raw.intersect(q).is_some())
    }
}

/// The raw tracer of a setting over the world's meshes.
fn build_raw(
    meshes: &[raw::WorldMesh],
    c: &Candidate,
) -> Result<Box<dyn RawTracer>, BvhBenchError> {
    let params = c.options.bvh_preset.params();
    Ok(match (c.backend, c.options.bvh_layout) {
        #[cfg(feature = "embree")]
        (Backend::Embree, _) => Box::new(raw_embree::RawEmbree::build(meshes, &c.options)?),
        #[cfg(not(feature = "embree"))]
        (Backend::Embree, _) => return Err(AccelError::EmbreeNotBuilt.into()),
        (Backend::Bvh, BvhLayout::Cwbvh) => {
            Box::new(raw_obvhs::RawObvhs::<CwBvh>::build(meshes, params))
        }
        (Backend::Bvh, BvhLayout::Bvh2) => {
            Box::new(raw_obvhs::RawObvhs::<Bvh2>::build(meshes, params))
        }
    })
}

fn user_geometries(world: &World) -> usize {
    world
        .instances
        .iter()
        .map(|i| {
            world.prototypes[i.prototype as usize]
                .geometries
                .iter()
                .filter(|g| matches!(g.kind, GeometryKind::Shape(_)))
                .count()
        })
        .sum()
}

/// Measures every candidate of `cfg` on one scene; `progress` hears each
/// step.
pub fn run_scene(
    name: &str,
    scene: &Scene,
    cfg: &BvhBenchConfig,
    clocks: &Clocks,
    progress: &dyn Fn(&str),
) -> Result<SceneResult, BvhBenchError> {
    let world: Arc<World> = scene.world.clone();
    let reference = accel::build_with(
        world.clone(),
        Candidate::reference().backend,
        &Candidate::reference().options,
    )?;
    let sets: RaySets = rays::make(scene, reference.as_ref(), cfg.width, cfg.height)
        .ok_or_else(|| BvhBenchError::Camera(name.to_string()))?;
    let expected: Vec<Vec<Answer>> = Kind::ALL
        .iter()
        .map(|&k| answers(reference.as_ref(), k, sets.get(k)))
        .collect();
    drop(reference);
    let meshes = if cfg.raw {
        raw::world_meshes(&world)
    } else {
        None
    };
    let no_raw = match (&meshes, cfg.raw) {
        (_, false) => Some("not asked for"),
        (None, true) => Some("user geometry has no raw library path"),
        (Some(_), true) => None,
    };
    let mut measurements = Vec::new();
    for c in &cfg.candidates {
        progress(&format!("{name}: {}", c.label()));
        let start = Instant::now();
        let built = accel::build_with(world.clone(), c.backend, &c.options)?;
        let build_seconds = start.elapsed().as_secs_f64();
        let ours: Vec<Vec<Answer>> = Kind::ALL
            .iter()
            .map(|&k| answers(built.as_ref(), k, sets.get(k)))
            .collect();
        let vs_reference = [0, 1, 2].map(|k| Differences::of(&ours[k], &expected[k]));
        let bytes = built.memory_bytes();
        let tracer = match &meshes {
            Some(meshes) => {
                let start = Instant::now();
                let tracer = build_raw(meshes, c)?;
                Some((tracer, start.elapsed().as_secs_f64()))
            }
            None => None,
        };
        let mut rates = [Rates::default(); 3];
        let mut raw_rates = [Rates::default(); 3];
        for (k, &kind) in Kind::ALL.iter().enumerate() {
            let ours_trace = accel_trace(built.as_ref(), kind);
            let mut traces: Vec<Trace> = vec![&*ours_trace];
            let raw_trace = tracer.as_ref().map(|(t, _)| raw_trace(t.as_ref(), kind));
            if let Some(t) = &raw_trace {
                traces.push(&**t);
            }
            let r = self::rates(sets.get(kind), cfg.repeats, clocks, &traces);
            rates[k] = r[0];
            if let Some(&raw) = r.get(1) {
                raw_rates[k] = raw;
            }
        }
        drop(built);
        let raw = tracer.map(|(tracer, build_seconds)| {
            let vs_ours = [0, 1, 2].map(|k| {
                let kind = Kind::ALL[k];
                let theirs = raw_answers(tracer.as_ref(), kind, sets.get(kind));
                let mine: Vec<Option<PrimRef>> =
                    ours[k].iter().map(|a| a.map(|(p, _)| p)).collect();
                Differences::of(&theirs, &mine)
            });
            RawResult {
                build_seconds,
                bytes: tracer.memory_bytes(),
                rates: raw_rates,
                vs_ours,
            }
        });
        measurements.push(Measurement {
            candidate: *c,
            build_seconds,
            bytes,
            rates,
            vs_reference,
            raw,
        });
    }
    Ok(SceneResult {
        name: name.to_string(),
        triangles: world.triangle_count().1,
        user_geometries: user_geometries(&world),
        rays: Kind::ALL.map(|k| sets.get(k).len()),
        measurements,
        no_raw,
    })
}

/// Millions of rays per second, three significant digits.
fn mrays(r: f64) -> String {
    if r.is_nan() {
        "–".into()
    } else {
        format!("{:.3}", r * 1e-6)
    }
}

fn ratio(a: f64, b: f64) -> String {
    if a.is_nan() || b.is_nan() || b == 0.0 {
        "–".into()
    } else {
        format!("{:.2}", a / b)
    }
}

fn mib(bytes: usize) -> String {
    format!("{:.2}", bytes as f64 / (1024.0 * 1024.0))
}

fn differences(d: &[Differences; 3]) -> String {
    if d.iter().all(|d| d.count == 0) {
        "same".into()
    } else {
        d.iter()
            .map(|d| d.count.to_string())
            .collect::<Vec<_>>()
            .join(" / ")
    }
}

impl BvhReport {
    /// Every setting that promises the reference's hits gave them.
    pub fn cross_check_passed(&self) -> bool {
        self.scenes.iter().all(|s| {
            s.measurements.iter().all(|m| {
                !m.candidate.promises_same_hits() || m.vs_reference.iter().all(|d| d.count == 0)
            })
        })
    }

    /// One row per scene and setting: build, bytes, rates, hits against the
    /// reference.
    pub fn table(&self) -> Table {
        let n = self.threads;
        let mut t = Table::new(&[
            ("scene", false),
            ("setting", false),
            ("build ms", true),
            ("MiB", true),
            ("primary 1T", true),
            (format!("primary {n}T").as_str(), true),
            ("shadow 1T", true),
            (format!("shadow {n}T").as_str(), true),
            ("incoherent 1T", true),
            (format!("incoherent {n}T").as_str(), true),
            ("hits vs reference (p / s / i)", false),
        ]);
        for s in &self.scenes {
            for m in &s.measurements {
                let mut row = vec![
                    s.name.clone(),
                    m.candidate.label(),
                    format!("{:.1}", m.build_seconds * 1e3),
                    m.bytes.map_or("–".into(), mib),
                ];
                for r in &m.rates {
                    row.push(mrays(r.one));
                    row.push(mrays(r.all));
                }
                row.push(differences(&m.vs_reference));
                t.push(row);
            }
        }
        t
    }

    /// One row per scene and setting with a raw path: the library's build,
    /// bytes and rates, the ratio raw / ours on one thread, and the rays
    /// whose answer differs from the renderer's.
    pub fn raw_table(&self) -> Table {
        let n = self.threads;
        let mut t = Table::new(&[
            ("scene", false),
            ("setting", false),
            ("raw build ms", true),
            ("raw MiB", true),
            ("raw primary 1T", true),
            (format!("raw primary {n}T").as_str(), true),
            ("raw shadow 1T", true),
            ("raw incoherent 1T", true),
            ("raw/ours primary", true),
            ("raw/ours shadow", true),
            ("raw/ours incoherent", true),
            ("raw vs ours (p / s / i)", false),
        ]);
        for s in &self.scenes {
            for m in &s.measurements {
                let Some(raw) = &m.raw else { continue };
                let mut row = vec![
                    s.name.clone(),
                    m.candidate.label(),
                    format!("{:.1}", raw.build_seconds * 1e3),
                    mib(raw.bytes),
                    mrays(raw.rates[0].one),
                    mrays(raw.rates[0].all),
                    mrays(raw.rates[1].one),
                    mrays(raw.rates[2].one),
                ];
                for k in 0..3 {
                    row.push(ratio(raw.rates[k].one, m.rates[k].one));
                }
                row.push(differences(&raw.vs_ours));
                t.push(row);
            }
        }
        t
    }

    /// The scenes, the cross-check verdict and the rays that differ.
    pub fn summary_markdown(&self) -> String {
        let mut s = String::new();
        for sc in &self.scenes {
            s += &format!(
                "- {}: {} triangles, {} user geometries; rays: {} primary, {} shadow, {} incoherent{}\n",
                sc.name,
                sc.triangles,
                sc.user_geometries,
                sc.rays[0],
                sc.rays[1],
                sc.rays[2],
                sc.no_raw.map_or(String::new(), |w| format!(" (no raw path: {w})")),
            );
        }
        s += &format!(
            "\nReference: {} on {}. Cross-check: {}.\n",
            self.reference.label(),
            self.reference.backend,
            if self.cross_check_passed() {
                "every setting that promises the reference's hits gave them, bit for bit"
            } else {
                "FAILED: a setting that promises the reference's hits differs (listed below)"
            }
        );
        let mut listed = String::new();
        for sc in &self.scenes {
            for m in &sc.measurements {
                let lists = [("vs reference", &m.vs_reference)]
                    .into_iter()
                    .chain(m.raw.as_ref().map(|r| ("raw vs ours", &r.vs_ours)));
                for (what, diffs) in lists {
                    for (k, d) in Kind::ALL.iter().zip(diffs.iter()) {
                        if d.count > 0 {
                            listed += &format!(
                                "- {} / {} / {what}: {} {} rays differ (first: {:?})\n",
                                sc.name,
                                m.candidate.label(),
                                d.count,
                                k.name(),
                                d.first
                            );
                        }
                    }
                }
            }
        }
        if !listed.is_empty() {
            s += "\nDiffering rays (ray indices within each set):\n\n";
            s += &listed;
        }
        s
    }

    pub fn markdown(&self) -> String {
        format!(
            "# rootray bench bvh\n\nMrays/s; 1T one thread (CPU time), {n}T rayon's {n} threads \
             (wall time). Build: wall time. MiB: Embree's \
             allocations (memory monitor: its BVHs and its copies of the triangles), obvhs's nodes, \
             primitive indices and leaf table (raw: plus its triangles).\n\n{}\n## Renderer \
             (`Accel::intersect` / `occluded`)\n\n{}\n## Raw library traversal\n\n{}",
            self.summary_markdown(),
            self.table().markdown(),
            self.raw_table().markdown(),
            n = self.threads,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_count_and_list_the_differing_rays() {
        let d = Differences::of(&[1, 2, 3, 4], &[1, 0, 3, 5]);
        assert_eq!(d.count, 2);
        assert_eq!(d.first, vec![1, 3]);
        let many: Vec<u32> = (0..100).collect();
        let d = Differences::of(&many, &vec![u32::MAX; 100]);
        assert_eq!((d.count, d.first.len()), (100, LISTED));
    }

    #[test]
    fn every_setting_is_a_candidate_once_and_the_reference_is_the_default() {
        let all = Candidate::all();
        let embree = usize::from(Backend::available().contains(&Backend::Embree));
        assert_eq!(all.len(), 6 * embree + 12);
        assert!(all.contains(&Candidate::reference()));
        let labels: std::collections::HashSet<String> = all.iter().map(|c| c.label()).collect();
        assert_eq!(labels.len(), all.len());
    }
}
