//! Run time against error, per render: each scene is rendered under a matrix
//! of settings (scene-wide [`Overrides`] of primitive keys, and the sample
//! count), and every render is compared with a reference render of the same
//! scene at the most robust settings. Called by `rootray bench accuracy`
//! (which also draws the plot); the results are in `docs/accuracy.md`.
//!
//! The reference ([`reference_overrides`]) is Sturm sequences for every
//! polynomial, exact gradients and autodiff normals, the interval method
//! with a 16x larger evaluation budget, robust blob isolation, one sample
//! per pixel. The matrix ([`matrix`]) varies one key at a time from the
//! reference, so a row's error is that key's alone; a key whose primitive
//! kind the scene lacks is not rendered. The scene as written (its own keys,
//! the shipped defaults elsewhere) is one more row. Sample-count rows render
//! the scene as written at 1, 4 and 16 samples and are compared with the
//! reference at [`CONVERGED_SPP`] samples instead.
//!
//! Errors ([`Metrics::compare`]), from the primary hit of every pixel center
//! ([`GBuffer`]) and the shaded image:
//! - wrong pixels: holes (the reference hits, the render misses), speckles
//!   (the render hits where the reference misses) and pixels that hit
//!   another object;
//! - depth: relative distance error `|t - t_ref| / t_ref` on the pixels
//!   where both hit the same object, RMS and maximum;
//! - normals: the angle between the two unit normals there, mean and max;
//! - beauty: PSNR of the 8-bit sRGB images (infinite when they are equal).
//!
//! Timing: the shaded render on one thread, in [`AccuracyConfig::repeats`]
//! rounds over all settings of a scene, each setting keeping its least CPU
//! time (the caller's clock, [`Clock`]; the command line's counts the
//! process's user and system time): the minimum is the run least disturbed
//! by the other work of a shared machine, the rounds spread a slow spell
//! over all settings, and one thread keeps the pool's scheduling out of it.
//! Loading, building the acceleration structure and the primary-hit pass
//! are not timed; starting the one-thread pool is (tens of microseconds).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use super::pareto;
use super::table::{fmt_e, Table};
use crate::accel::{self, AccelError, Backend};
use crate::blob::March;
use crate::implicit::solve::{Method, MAX_EVALS};
use crate::implicit::NormalMode;
use crate::poly::Solver;
use crate::render::aov::Aov;
use crate::render::driver::{render, RenderError, RenderRequest};
use crate::render::film::Film;
use crate::render::gbuffer::{gbuffer, GBuffer};
use crate::scene::format::SceneFile;
use crate::scene::overrides::{AlgebraicNormal, Overrides};
use crate::scene::SceneError;

/// Samples per pixel of the converged reference of the sample-count rows.
pub const CONVERGED_SPP: u32 = 16;

/// Sample counts measured against [`CONVERGED_SPP`].
pub const SPP: [u32; 3] = [1, 4, CONVERGED_SPP];

/// The reference's implicit evaluation budget: 16 times the default.
pub const REFERENCE_BUDGET: u32 = 16 * MAX_EVALS;

/// Implicit evaluation budgets measured besides the default.
pub const BUDGETS: [u32; 3] = [1 << 8, 1 << 12, MAX_EVALS];

/// CPU seconds so far, read before and after a timed render.
pub type Clock<'a> = &'a dyn Fn() -> f64;

#[derive(Debug, thiserror::Error)]
pub enum AccuracyError {
    #[error("{0}")]
    Scene(#[from] SceneError),
    #[error("{0}")]
    Accel(#[from] AccelError),
    #[error("{scene}: {source}")]
    Render { scene: String, source: RenderError },
    #[error("image size {0}x{1}: width and height must be positive and at most 4096")]
    Size(u32, u32),
    #[error("no scenes given")]
    NoScenes,
    #[error("{0}")]
    Mismatch(#[from] SizeMismatch),
}

#[derive(Clone, Debug)]
pub struct AccuracyConfig {
    pub width: u32,
    pub height: u32,
    /// Timed renders per setting; the least CPU time is kept.
    pub repeats: usize,
    pub backend: Backend,
}

impl Default for AccuracyConfig {
    fn default() -> Self {
        Self {
            width: 160,
            height: 120,
            repeats: 3,
            backend: Backend::default_available(),
        }
    }
}

/// Which reference a row is compared with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Against {
    /// The robust settings at one sample per pixel.
    Reference,
    /// The robust settings at [`CONVERGED_SPP`] samples per pixel.
    Converged,
}

/// One point of the matrix: what is set (`key`, e.g. `torus solver`, and
/// its `value`), as overrides and a sample count.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    pub key: &'static str,
    pub value: String,
    pub overrides: Overrides,
    pub spp: u32,
    pub against: Against,
}

impl Setting {
    pub fn label(&self) -> String {
        if self.value.is_empty() {
            self.key.to_string()
        } else {
            format!("{}={}", self.key, self.value)
        }
    }

    /// The reference itself (compared with itself, its errors are zero).
    pub fn is_reference(&self) -> bool {
        self.key == REFERENCE
    }
}

/// Key of the reference rows.
pub const REFERENCE: &str = "reference";
/// Key of the row that renders the scene as written.
pub const AS_WRITTEN: &str = "as written";

/// The most robust settings: see the module docs.
pub fn reference_overrides() -> Overrides {
    Overrides {
        torus_solver: Some(Solver::Sturm),
        algebraic_solver: Some(Solver::Sturm),
        algebraic_normal: Some(AlgebraicNormal::Gradient),
        implicit_method: Some(Method::Interval),
        implicit_normal: Some(NormalMode::AutoDiff),
        implicit_budget: Some(REFERENCE_BUDGET),
        blob_march: Some(March::Robust),
    }
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Interval => "interval",
        Method::Lipschitz => "lipschitz",
    }
}

fn normal_mode_name(n: NormalMode) -> &'static str {
    match n {
        NormalMode::AutoDiff => "autodiff",
        NormalMode::Central => "central",
    }
}

fn march_name(m: March) -> String {
    match m {
        March::Auto => "auto".into(),
        March::Robust => "robust".into(),
        March::Sample(n) => format!("sample {n}"),
    }
}

/// The settings measured on a scene whose primitives are of `kinds` (node
/// names): the two references, the scene as written, then every value of
/// every key its kinds have, each on the reference, and the sample counts
/// on the scene as written.
pub fn matrix(kinds: &BTreeSet<&str>) -> Vec<Setting> {
    let one = |key, value: String, overrides| Setting {
        key,
        value,
        overrides,
        spp: 1,
        against: Against::Reference,
    };
    let mut m = vec![
        one(REFERENCE, String::new(), reference_overrides()),
        Setting {
            spp: CONVERGED_SPP,
            against: Against::Converged,
            ..one(
                REFERENCE,
                format!("{CONVERGED_SPP}spp"),
                reference_overrides(),
            )
        },
        one(AS_WRITTEN, String::new(), Overrides::default()),
    ];
    let o = reference_overrides;
    if kinds.contains("torus") {
        for s in Solver::ALL {
            let overrides = Overrides {
                torus_solver: Some(s),
                ..o()
            };
            m.push(one("torus solver", s.name().into(), overrides));
        }
    }
    if kinds.contains("algebraic") {
        for s in Solver::ALL {
            let overrides = Overrides {
                algebraic_solver: Some(s),
                ..o()
            };
            m.push(one("algebraic solver", s.name().into(), overrides));
        }
        for n in AlgebraicNormal::ALL {
            let overrides = Overrides {
                algebraic_normal: Some(n),
                ..o()
            };
            m.push(one("algebraic normal", n.name().into(), overrides));
        }
    }
    if kinds.contains("implicit") {
        for x in [Method::Interval, Method::Lipschitz] {
            let overrides = Overrides {
                implicit_method: Some(x),
                ..o()
            };
            m.push(one("implicit method", method_name(x).into(), overrides));
        }
        for n in [NormalMode::AutoDiff, NormalMode::Central] {
            let overrides = Overrides {
                implicit_normal: Some(n),
                ..o()
            };
            m.push(one(
                "implicit normal",
                normal_mode_name(n).into(),
                overrides,
            ));
        }
        for b in BUDGETS {
            let overrides = Overrides {
                implicit_budget: Some(b),
                ..o()
            };
            m.push(one("implicit budget", b.to_string(), overrides));
        }
    }
    if kinds.contains("blob") {
        for march in [March::Auto, March::Robust] {
            let overrides = Overrides {
                blob_march: Some(march),
                ..o()
            };
            m.push(one("blob march", march_name(march), overrides));
        }
    }
    for spp in SPP {
        m.push(Setting {
            spp,
            against: Against::Converged,
            ..one("spp", spp.to_string(), Overrides::default())
        });
    }
    m
}

/// The errors of one render against its reference (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    pub pixels: usize,
    pub holes: usize,
    pub speckles: usize,
    /// Both hit, different objects.
    pub other_object: usize,
    pub depth_rms_rel: f64,
    pub depth_max_rel: f64,
    pub normal_mean_deg: f64,
    pub normal_max_deg: f64,
    /// Infinite for identical images.
    pub psnr_db: f64,
}

/// Pixels, where the image sizes differ.
#[derive(Debug, PartialEq, Eq, thiserror::Error)]
#[error("images of {0} and {1} pixels cannot be compared")]
pub struct SizeMismatch(pub usize, pub usize);

impl Metrics {
    pub fn wrong_pixels(&self) -> usize {
        self.holes + self.speckles + self.other_object
    }

    /// `test` against `reference`: their primary hits and shaded images.
    pub fn compare(
        reference: (&GBuffer, &Film),
        test: (&GBuffer, &Film),
    ) -> Result<Metrics, SizeMismatch> {
        let (rg, rf) = reference;
        let (tg, tf) = test;
        for (a, b) in [
            (rg.pixels.len(), tg.pixels.len()),
            (rf.pixels.len(), tf.pixels.len()),
            (rg.pixels.len(), rf.pixels.len()),
        ] {
            if a != b {
                return Err(SizeMismatch(a, b));
            }
        }
        let mut m = Metrics {
            pixels: rg.pixels.len(),
            holes: 0,
            speckles: 0,
            other_object: 0,
            depth_rms_rel: 0.0,
            depth_max_rel: 0.0,
            normal_mean_deg: 0.0,
            normal_max_deg: 0.0,
            psnr_db: psnr(&rf.to_rgb8(), &tf.to_rgb8()),
        };
        let (mut both, mut sq, mut angles) = (0usize, 0.0f64, 0.0f64);
        for (r, t) in rg.pixels.iter().zip(&tg.pixels) {
            match (r, t) {
                (None, None) => {}
                (Some(_), None) => m.holes += 1,
                (None, Some(_)) => m.speckles += 1,
                (Some(r), Some(t)) if r.id != t.id => m.other_object += 1,
                (Some(r), Some(t)) => {
                    both += 1;
                    let e = if r.t == t.t {
                        0.0
                    } else {
                        (t.t - r.t).abs() / r.t.abs()
                    };
                    sq += e * e;
                    m.depth_max_rel = m.depth_max_rel.max(e);
                    // atan2 of |a x b| and a.b: accurate at small angles,
                    // where acos of the dot product loses half the digits.
                    let a = r
                        .normal
                        .cross(t.normal)
                        .length()
                        .atan2(r.normal.dot(t.normal))
                        .to_degrees();
                    angles += a;
                    m.normal_max_deg = m.normal_max_deg.max(a);
                }
            }
        }
        if both > 0 {
            m.depth_rms_rel = (sq / both as f64).sqrt();
            m.normal_mean_deg = angles / both as f64;
        }
        Ok(m)
    }
}

/// Peak signal-to-noise ratio of two 8-bit images of the same length, in
/// dB: `10 log10(255² / MSE)`, infinite when they are equal.
pub fn psnr(a: &[u8], b: &[u8]) -> f64 {
    crate::render::compare::from_bytes(a.len(), 1, 1, a, b, 0.0).psnr_db
}

/// RMS error in 8-bit levels of a PSNR (0 for an infinite one).
pub fn rms_levels(psnr_db: f64) -> f64 {
    255.0 * 10f64.powf(-psnr_db / 20.0)
}

/// One render of one scene, measured.
#[derive(Clone, Debug)]
pub struct Row {
    /// The scene's file stem.
    pub scene: String,
    pub setting: Setting,
    /// Least CPU seconds of the timed renders.
    pub cpu_seconds: f64,
    pub metrics: Metrics,
    /// On the scene's Pareto front among the rows with the same
    /// reference (see [`Row::objectives`]).
    pub pareto: bool,
}

impl Row {
    /// Minimised together: time, wrong pixels, depth RMS, mean normal
    /// angle, beauty RMS.
    pub fn objectives(&self) -> Vec<f64> {
        let m = &self.metrics;
        vec![
            self.cpu_seconds,
            m.wrong_pixels() as f64,
            m.depth_rms_rel,
            m.normal_mean_deg,
            rms_levels(m.psnr_db),
        ]
    }
}

/// A setting's scene, ready to render, and its primary hits.
struct Prepared {
    scene: crate::scene::Scene,
    accel: Box<dyn accel::Accel>,
    hits: GBuffer,
}

fn prepare(
    file: &mut SceneFile,
    name: &str,
    setting: &Setting,
    cfg: &AccuracyConfig,
) -> Result<Prepared, AccuracyError> {
    file.set_overrides(setting.overrides);
    let scene = file.at(0.0)?;
    let accel = accel::build(scene.world.clone(), cfg.backend)?;
    let hits = gbuffer(&scene, accel.as_ref(), cfg.width, cfg.height, 0).map_err(|source| {
        AccuracyError::Render {
            scene: name.to_string(),
            source,
        }
    })?;
    Ok(Prepared { scene, accel, hits })
}

/// Every setting of [`matrix`] that applies to the scene at `path`,
/// measured; `progress` hears each finished setting's label.
pub fn measure_scene(
    path: &Path,
    cfg: &AccuracyConfig,
    clock: Clock,
    progress: &dyn Fn(&str),
) -> Result<Vec<Row>, AccuracyError> {
    if cfg.width == 0 || cfg.height == 0 || cfg.width > 4096 || cfg.height > 4096 {
        return Err(AccuracyError::Size(cfg.width, cfg.height));
    }
    let name = path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into(),
    );
    let mut file = SceneFile::read(path)?;
    file.at(0.0)?;
    let kinds: BTreeSet<&str> = file.primitive_kinds().iter().copied().collect();
    let settings = matrix(&kinds);
    let prepared = settings
        .iter()
        .map(|s| prepare(&mut file, &name, s, cfg))
        .collect::<Result<Vec<_>, _>>()?;
    // Round after round over every setting, so that a slow spell of the
    // machine costs one round of every setting rather than all rounds of
    // one; each keeps its least time.
    let mut cpu = vec![f64::INFINITY; settings.len()];
    let mut films: Vec<Option<Film>> = vec![None; settings.len()];
    for round in 0..cfg.repeats.max(1) {
        for (i, (s, p)) in settings.iter().zip(&prepared).enumerate() {
            let req = RenderRequest {
                width: cfg.width,
                height: cfg.height,
                spp: s.spp,
                aov: Aov::Color,
                threads: 1,
            };
            let before = clock();
            let (film, _) = render(&p.scene, p.accel.as_ref(), &req).map_err(|source| {
                AccuracyError::Render {
                    scene: name.clone(),
                    source,
                }
            })?;
            cpu[i] = cpu[i].min(clock() - before);
            films[i] = Some(film);
            if round == 0 {
                progress(&s.label());
            }
        }
    }
    let done: Vec<(f64, Film, &GBuffer)> = prepared
        .iter()
        .zip(films)
        .zip(&cpu)
        .map(|((p, f), &t)| {
            let film = f.unwrap_or_else(|| Film::new(cfg.width, cfg.height, true));
            (t, film, &p.hits)
        })
        .collect();
    let reference_of = |a: Against| {
        settings
            .iter()
            .position(|s| s.is_reference() && s.against == a)
            .map(|i| &done[i])
    };
    let mut rows = Vec::with_capacity(settings.len());
    for (s, r) in settings.iter().zip(&done) {
        let Some(reference) = reference_of(s.against) else {
            continue;
        };
        let metrics = Metrics::compare((reference.2, &reference.1), (r.2, &r.1))?;
        rows.push(Row {
            scene: name.clone(),
            setting: s.clone(),
            cpu_seconds: r.0,
            metrics,
            pareto: true,
        });
    }
    let groups: Vec<Against> = rows.iter().map(|r| r.setting.against).collect();
    let points: Vec<Vec<f64>> = rows.iter().map(Row::objectives).collect();
    for (r, on) in rows
        .iter_mut()
        .zip(pareto::front_by_group(&groups, &points))
    {
        r.pareto = on;
    }
    Ok(rows)
}

/// One setting over every scene it applies to.
#[derive(Clone, Debug)]
pub struct Summary {
    pub key: &'static str,
    pub value: String,
    pub against: Against,
    pub scenes: usize,
    /// Geometric mean over the scenes of the CPU time over the time of
    /// the reference (of the sample-count row at 1 spp for the sample
    /// counts and the converged reference).
    pub time_ratio: f64,
    pub wrong_pixels: usize,
    /// Worst over the scenes.
    pub depth_max_rel: f64,
    pub normal_max_deg: f64,
    /// Means over the scenes.
    pub depth_rms_rel: f64,
    pub normal_mean_deg: f64,
    pub rms_levels: f64,
    /// Least over the scenes.
    pub psnr_db: f64,
    /// On the Pareto front of the values of its key (and reference).
    pub pareto: bool,
}

impl Summary {
    pub fn label(&self) -> String {
        if self.value.is_empty() {
            self.key.to_string()
        } else {
            format!("{}={}", self.key, self.value)
        }
    }

    pub fn objectives(&self) -> Vec<f64> {
        vec![
            self.time_ratio,
            self.wrong_pixels as f64,
            self.depth_rms_rel,
            self.normal_mean_deg,
            self.rms_levels,
        ]
    }
}

/// Every scene's rows.
#[derive(Clone, Debug, Default)]
pub struct AccuracyReport {
    pub config_width: u32,
    pub config_height: u32,
    pub rows: Vec<Row>,
}

/// Measures every scene in turn (see [`measure_scene`]).
pub fn run(
    scenes: &[PathBuf],
    cfg: &AccuracyConfig,
    clock: Clock,
    progress: &dyn Fn(&str, &str),
) -> Result<AccuracyReport, AccuracyError> {
    if scenes.is_empty() {
        return Err(AccuracyError::NoScenes);
    }
    let mut rows = Vec::new();
    for path in scenes {
        let shown = path.display().to_string();
        rows.extend(measure_scene(path, cfg, clock, &|s| progress(&shown, s))?);
    }
    Ok(AccuracyReport {
        config_width: cfg.width,
        config_height: cfg.height,
        rows,
    })
}

fn psnr_text(p: f64) -> String {
    if p.is_infinite() {
        "inf".into()
    } else {
        format!("{p:.1}")
    }
}

impl AccuracyReport {
    /// Per key and value, over the scenes the setting applies to; the
    /// Pareto front is marked within each key.
    pub fn summary(&self) -> Vec<Summary> {
        let mut out: Vec<Summary> = Vec::new();
        let base_of = |scene: &str, against: Against| {
            let (key, value) = match against {
                Against::Reference => (REFERENCE, String::new()),
                Against::Converged => ("spp", "1".to_string()),
            };
            self.rows
                .iter()
                .find(|r| r.scene == scene && r.setting.key == key && r.setting.value == value)
                .map(|r| r.cpu_seconds)
        };
        let mut labels: Vec<(&'static str, String, Against)> = Vec::new();
        for r in &self.rows {
            let l = (r.setting.key, r.setting.value.clone(), r.setting.against);
            if !labels.contains(&l) {
                labels.push(l);
            }
        }
        for (key, value, against) in labels {
            let rs: Vec<&Row> = self
                .rows
                .iter()
                .filter(|r| r.setting.key == key && r.setting.value == value)
                .collect();
            let n = rs.len() as f64;
            let log_ratio: f64 = rs
                .iter()
                .map(|r| {
                    let base = base_of(&r.scene, against).unwrap_or(r.cpu_seconds);
                    (r.cpu_seconds.max(1e-9) / base.max(1e-9)).ln()
                })
                .sum();
            let m = |f: fn(&Metrics) -> f64| rs.iter().map(|r| f(&r.metrics)).collect::<Vec<_>>();
            let mean = |v: Vec<f64>| v.iter().sum::<f64>() / n;
            let max = |v: Vec<f64>| v.into_iter().fold(0.0, f64::max);
            out.push(Summary {
                key,
                value,
                against,
                scenes: rs.len(),
                time_ratio: (log_ratio / n).exp(),
                wrong_pixels: rs.iter().map(|r| r.metrics.wrong_pixels()).sum(),
                depth_max_rel: max(m(|x| x.depth_max_rel)),
                normal_max_deg: max(m(|x| x.normal_max_deg)),
                depth_rms_rel: mean(m(|x| x.depth_rms_rel)),
                normal_mean_deg: mean(m(|x| x.normal_mean_deg)),
                rms_levels: mean(m(|x| rms_levels(x.psnr_db))),
                psnr_db: m(|x| x.psnr_db).into_iter().fold(f64::INFINITY, f64::min),
                pareto: true,
            });
        }
        let groups: Vec<(&str, Against)> = out.iter().map(|s| (s.key, s.against)).collect();
        let points: Vec<Vec<f64>> = out.iter().map(Summary::objectives).collect();
        for (s, on) in out.iter_mut().zip(pareto::front_by_group(&groups, &points)) {
            s.pareto = on;
        }
        out
    }

    /// Every row: one line per scene and setting.
    pub fn rows_table(&self) -> Table {
        let mut t = Table::new(&[
            ("scene", false),
            ("setting", false),
            ("spp", true),
            ("against", false),
            ("CPU ms", true),
            ("holes", true),
            ("speckles", true),
            ("other object", true),
            ("depth RMS rel", true),
            ("depth max rel", true),
            ("normal mean °", true),
            ("normal max °", true),
            ("PSNR dB", true),
            ("Pareto", false),
        ]);
        for r in &self.rows {
            let m = &r.metrics;
            t.push(vec![
                r.scene.clone(),
                r.setting.label(),
                r.setting.spp.to_string(),
                against_name(r.setting.against).into(),
                format!("{:.2}", 1e3 * r.cpu_seconds),
                m.holes.to_string(),
                m.speckles.to_string(),
                m.other_object.to_string(),
                fmt_e(m.depth_rms_rel),
                fmt_e(m.depth_max_rel),
                fmt_e(m.normal_mean_deg),
                fmt_e(m.normal_max_deg),
                psnr_text(m.psnr_db),
                if r.pareto { "★" } else { "" }.into(),
            ]);
        }
        t
    }

    /// [`AccuracyReport::summary`] as a table.
    pub fn summary_table(&self) -> Table {
        let mut t = Table::new(&[
            ("setting", false),
            ("against", false),
            ("scenes", true),
            ("time / base", true),
            ("wrong pixels", true),
            ("depth RMS rel (mean)", true),
            ("depth max rel", true),
            ("normal mean ° (mean)", true),
            ("normal max °", true),
            ("beauty RMS levels (mean)", true),
            ("least PSNR dB", true),
            ("Pareto in key", false),
        ]);
        for s in self.summary() {
            t.push(vec![
                s.label(),
                against_name(s.against).into(),
                s.scenes.to_string(),
                format!("{:.3}", s.time_ratio),
                s.wrong_pixels.to_string(),
                fmt_e(s.depth_rms_rel),
                fmt_e(s.depth_max_rel),
                fmt_e(s.normal_mean_deg),
                fmt_e(s.normal_max_deg),
                fmt_e(s.rms_levels),
                psnr_text(s.psnr_db),
                if s.pareto { "★" } else { "" }.into(),
            ]);
        }
        t
    }

    /// The time of `row` over its scene's reference time.
    fn ratio_to_reference(&self, row: &Row) -> Option<f64> {
        self.rows
            .iter()
            .find(|r| r.scene == row.scene && r.setting.key == REFERENCE && r.setting.spp == 1)
            .map(|r| row.cpu_seconds / r.cpu_seconds)
    }

    /// The timing noise: time over the reference's of the rows that render
    /// exactly the reference's settings again (e.g. `torus solver=sturm`),
    /// least and greatest, or `None` without such rows.
    pub fn noise(&self) -> Option<(f64, f64)> {
        let same = self.rows.iter().filter(|r| {
            !r.setting.is_reference()
                && r.setting.spp == 1
                && r.setting.overrides == reference_overrides()
        });
        let ratios: Vec<f64> = same.filter_map(|r| self.ratio_to_reference(r)).collect();
        let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo <= hi).then_some((lo, hi))
    }

    /// One table per key: a line per scene, a column per value, each cell
    /// the CPU time in ms, its ratio to the reference's and ★ on the
    /// scene's front.
    pub fn per_key_tables(&self) -> Vec<(&'static str, Table)> {
        let mut keys: Vec<&'static str> = Vec::new();
        for r in &self.rows {
            let k = r.setting.key;
            if k != REFERENCE && k != AS_WRITTEN && k != "spp" && !keys.contains(&k) {
                keys.push(k);
            }
        }
        keys.into_iter()
            .map(|key| {
                let rows: Vec<&Row> = self.rows.iter().filter(|r| r.setting.key == key).collect();
                let mut values: Vec<&str> = Vec::new();
                let mut scenes: Vec<&str> = Vec::new();
                for r in &rows {
                    if !values.contains(&r.setting.value.as_str()) {
                        values.push(&r.setting.value);
                    }
                    if !scenes.contains(&r.scene.as_str()) {
                        scenes.push(&r.scene);
                    }
                }
                let mut columns = vec![("scene", false)];
                columns.extend(values.iter().map(|v| (*v, true)));
                let mut t = Table::new(&columns);
                for scene in scenes {
                    let mut line = vec![scene.to_string()];
                    for v in &values {
                        let cell = rows
                            .iter()
                            .find(|r| r.scene == scene && r.setting.value == *v)
                            .map_or_else(String::new, |r| {
                                let ratio = self.ratio_to_reference(r).unwrap_or(f64::NAN);
                                let star = if r.pareto { " ★" } else { "" };
                                format!("{:.1} ({ratio:.2}){star}", 1e3 * r.cpu_seconds)
                            });
                        line.push(cell);
                    }
                    t.push(line);
                }
                (key, t)
            })
            .collect()
    }

    /// The markdown report: the summary, the timing noise, a table per
    /// key, then every row.
    pub fn markdown(&self) -> String {
        let mut s = format!(
            "# rootray bench accuracy ({}x{})\n\n## Per setting, over the scenes it applies to\n\n{}\n",
            self.config_width,
            self.config_height,
            self.summary_table().markdown(),
        );
        if let Some((lo, hi)) = self.noise() {
            s += &format!(
                "Timing noise: the rows that render the reference's settings again took {lo:.2}x to {hi:.2}x the reference's time.\n\n"
            );
        }
        s += "## Per key: CPU ms (time / reference), ★ on the scene's front\n\n";
        for (key, t) in self.per_key_tables() {
            s += &format!("**{key}**\n\n{}\n", t.markdown());
        }
        s + "## Every render\n\n" + &self.rows_table().markdown()
    }
}

pub fn against_name(a: Against) -> &'static str {
    match a {
        Against::Reference => "reference",
        Against::Converged => "converged",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::DVec3;
    use crate::render::gbuffer::Surfel;

    fn surfel(t: f64, n: DVec3, id: u32) -> Option<Surfel> {
        Some(Surfel {
            t,
            position: DVec3::new(0.0, 0.0, t),
            error: 0.0,
            normal: n,
            id: (0, id),
        })
    }

    /// A 4x2 image: a plane at distance 2 facing the camera, object 0.
    fn image() -> (GBuffer, Film) {
        let g = GBuffer {
            width: 4,
            height: 2,
            pixels: vec![surfel(2.0, DVec3::Z, 0); 8],
        };
        let mut f = Film::new(4, 2, true);
        f.pixels.fill(DVec3::splat(0.5));
        (g, f)
    }

    #[test]
    fn identical_images_have_no_error_and_infinite_psnr() {
        let (g, f) = image();
        let m = Metrics::compare((&g, &f), (&g.clone(), &f.clone())).unwrap();
        assert_eq!(m.wrong_pixels(), 0);
        assert_eq!(m.depth_max_rel, 0.0);
        assert_eq!(m.normal_max_deg, 0.0);
        assert_eq!(m.psnr_db, f64::INFINITY);
        assert_eq!(m.pixels, 8);
    }

    #[test]
    fn a_two_pixel_hole_a_speckle_and_another_object_are_counted_apart() {
        let (mut rg, f) = image();
        let mut tg = rg.clone();
        tg.pixels[1] = None;
        tg.pixels[2] = None;
        rg.pixels[5] = None;
        tg.pixels[7] = surfel(2.0, DVec3::Z, 9);
        let m = Metrics::compare((&rg, &f), (&tg, &f)).unwrap();
        assert_eq!((m.holes, m.speckles, m.other_object), (2, 1, 1));
        assert_eq!(m.wrong_pixels(), 4);
        // The pixels where both hit the same object are exact.
        assert_eq!(m.depth_max_rel, 0.0);
    }

    #[test]
    fn depth_and_normal_errors_are_relative_and_in_degrees() {
        let (rg, f) = image();
        let mut tg = rg.clone();
        // One pixel 1% too far, one normal turned by 90 degrees.
        tg.pixels[0] = surfel(2.02, DVec3::Z, 0);
        tg.pixels[3] = surfel(2.0, DVec3::X, 0);
        let m = Metrics::compare((&rg, &f), (&tg, &f)).unwrap();
        assert!(
            (m.depth_max_rel - 0.01).abs() < 1e-12,
            "{}",
            m.depth_max_rel
        );
        assert!((m.depth_rms_rel - 0.01 / 8f64.sqrt()).abs() < 1e-12);
        assert!((m.normal_max_deg - 90.0).abs() < 1e-12);
        assert!((m.normal_mean_deg - 90.0 / 8.0).abs() < 1e-12);
    }

    #[test]
    fn psnr_of_a_known_error() {
        // One level off in every channel: MSE 1, PSNR 20 log10(255).
        let a = [10u8, 20, 30, 40];
        let b = [11u8, 19, 31, 39];
        assert!((psnr(&a, &b) - 20.0 * 255f64.log10()).abs() < 1e-12);
        assert!((rms_levels(psnr(&a, &b)) - 1.0).abs() < 1e-12);
        assert_eq!(rms_levels(f64::INFINITY), 0.0);
    }

    #[test]
    fn images_of_different_sizes_are_refused() {
        let (g, f) = image();
        let small = GBuffer {
            width: 1,
            height: 1,
            pixels: vec![None],
        };
        assert!(Metrics::compare((&g, &f), (&small, &f)).is_err());
    }

    #[test]
    fn settings_for_absent_kinds_are_not_in_the_matrix() {
        let plain: Vec<String> = matrix(&BTreeSet::from(["sphere"]))
            .iter()
            .map(Setting::label)
            .collect();
        assert_eq!(
            plain,
            [
                "reference",
                "reference=16spp",
                "as written",
                "spp=1",
                "spp=4",
                "spp=16"
            ]
        );
        let torus = matrix(&BTreeSet::from(["torus", "sphere"]));
        assert_eq!(torus.iter().filter(|s| s.key == "torus solver").count(), 5);
        assert!(torus.iter().all(|s| !s.key.starts_with("implicit")));
    }
}
