//! The placements of a world, stored in two forms:
//!
//! - [`Instance`]: a prototype under an f64 [`Transform`] (matrix and
//!   inverse, 192 B). Placements written one by one (`instance` nodes) keep
//!   this form, so a transform is exactly what its lines compose to.
//! - [`InstanceRun`]: many placements of one prototype, each an f32 3x4
//!   affine ([`Affine32`], 48 B) and nothing else. Bulk sources (instance
//!   arrays, `scatter`, transform files, glTF GPU instancing) produce runs;
//!   their f32 matrix *is* the placement, and the f64 transform a ray needs
//!   is derived from it exactly (widened, then inverted in f64), so both
//!   backends, and Embree's own instance transform, see the same placement.
//!
//! Instances are numbered explicit ones first, then the runs in order.

use glam::{DAffine3, DMat3, DVec3};

use crate::math::{Aabb, Ray, Transform};

/// A placement of a prototype, stored with its f64 transform.
#[derive(Clone, Debug)]
pub struct Instance {
    pub prototype: u32,
    pub transform: Transform,
    /// Replaces the materials of all the prototype's geometries.
    pub material: Option<u32>,
}

/// An affine map as twelve f32, column-major (the three columns of the
/// linear part, then the translation): Embree's `FLOAT3X4_COLUMN_MAJOR`, so
/// a run's records are handed to Embree without a copy.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Affine32(pub [f32; 12]);

impl Affine32 {
    /// `m` rounded to f32.
    pub fn from_affine(m: &DAffine3) -> Self {
        let [x, y, z] = [m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis];
        let t = m.translation;
        Self([x.x, x.y, x.z, y.x, y.y, y.z, z.x, z.y, z.z, t.x, t.y, t.z].map(|v| v as f32))
    }

    pub fn from_transform(t: &Transform) -> Self {
        Self::from_affine(&t.m)
    }

    /// The matrix, widened to f64 exactly.
    #[inline]
    pub fn affine(&self) -> DAffine3 {
        let a = self.0.map(f64::from);
        DAffine3 {
            matrix3: DMat3::from_cols(
                DVec3::new(a[0], a[1], a[2]),
                DVec3::new(a[3], a[4], a[5]),
                DVec3::new(a[6], a[7], a[8]),
            ),
            translation: DVec3::new(a[9], a[10], a[11]),
        }
    }

    /// The placement as an f64 transform; `None` when the matrix is
    /// singular or not finite.
    pub fn checked_transform(&self) -> Option<Transform> {
        Transform::from_affine(self.affine())
    }

    /// Whether [`Affine32::checked_transform`] gives a transform, mostly
    /// without inverting: with every entry a finite f32 (below 3.5e38) and
    /// `|det| >= 1e-100`, each entry of the inverse is a cofactor (below
    /// 2.5e77) over the determinant, and its translation a sum of three of
    /// those times an entry: all far below `f64::MAX`, so the inverse is
    /// finite and the check would pass. Other records take the check.
    #[inline]
    pub fn is_invertible(&self) -> bool {
        if self.0.iter().all(|v| v.is_finite()) {
            let det = self.affine().matrix3.determinant();
            if det.abs() >= 1e-100 {
                return true;
            }
        }
        self.checked_transform().is_some()
    }

    /// The placement as an f64 transform, for a record known to be
    /// invertible (every record of a run: [`Instances::push_run`]). The
    /// inverse is computed per call rather than stored: storing it would
    /// quadruple the record.
    #[inline]
    pub fn transform(&self) -> Transform {
        let m = self.affine();
        Transform {
            m,
            inv: m.inverse(),
        }
    }
}

/// Placements of one prototype stored as [`Affine32`] records.
#[derive(Clone, Debug)]
pub struct InstanceRun {
    pub prototype: u32,
    pub material: Option<u32>,
    pub placements: Vec<Affine32>,
}

/// One placement, as the ray and the shading see it.
#[derive(Clone, Copy, Debug)]
pub struct Placement {
    pub prototype: u32,
    pub material: Option<u32>,
    pub transform: Transform,
}

/// Where instance `i` is stored.
#[derive(Clone, Copy, Debug)]
pub enum Slot<'a> {
    Explicit(&'a Instance),
    Packed(&'a InstanceRun, &'a Affine32),
}

impl Slot<'_> {
    #[inline]
    pub fn prototype(&self) -> u32 {
        match self {
            Slot::Explicit(inst) => inst.prototype,
            Slot::Packed(run, _) => run.prototype,
        }
    }

    #[inline]
    pub fn material(&self) -> Option<u32> {
        match self {
            Slot::Explicit(inst) => inst.material,
            Slot::Packed(run, _) => run.material,
        }
    }

    #[inline]
    pub fn transform(&self) -> Transform {
        *self.transform_cow()
    }

    /// The transform, borrowed where it is stored.
    #[inline]
    pub fn transform_cow(&self) -> std::borrow::Cow<'_, Transform> {
        match self {
            Slot::Explicit(inst) => std::borrow::Cow::Borrowed(&inst.transform),
            Slot::Packed(_, a) => std::borrow::Cow::Owned(a.transform()),
        }
    }

    /// The object-to-world matrix.
    #[inline]
    pub fn matrix(&self) -> DAffine3 {
        match self {
            Slot::Explicit(inst) => inst.transform.m,
            Slot::Packed(_, a) => a.affine(),
        }
    }

    /// The world ray in the placement's object space.
    #[inline]
    pub fn object_ray(&self, ray: &Ray) -> Ray {
        match self {
            Slot::Explicit(inst) if inst.transform.is_identity() => *ray,
            Slot::Explicit(inst) => inst.transform.ray_to_object(ray),
            Slot::Packed(_, a) => a.transform().ray_to_object(ray),
        }
    }
}

/// All placements of a world ([module docs](self)).
#[derive(Clone, Debug, Default)]
pub struct Instances {
    explicit: Vec<Instance>,
    runs: Vec<InstanceRun>,
    /// Index (counted from the first run) of each run's first placement.
    run_starts: Vec<usize>,
    packed: usize,
}

impl From<Vec<Instance>> for Instances {
    fn from(explicit: Vec<Instance>) -> Self {
        Self {
            explicit,
            ..Self::default()
        }
    }
}

impl Instances {
    pub fn len(&self) -> usize {
        self.explicit.len() + self.packed
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn push(&mut self, instance: Instance) {
        self.explicit.push(instance);
    }

    /// Appends a run. Its records must be invertible (singular ones are
    /// dropped here: they place nothing a ray could meet).
    pub fn push_run(&mut self, mut run: InstanceRun) {
        run.placements.retain(Affine32::is_invertible);
        if run.placements.is_empty() {
            return;
        }
        self.run_starts.push(self.packed);
        self.packed += run.placements.len();
        self.runs.push(run);
    }

    pub fn explicit(&self) -> &[Instance] {
        &self.explicit
    }

    pub fn runs(&self) -> &[InstanceRun] {
        &self.runs
    }

    /// The global index of run `r`'s first placement.
    pub fn run_start(&self, r: usize) -> usize {
        self.explicit.len() + self.run_starts[r]
    }

    #[inline]
    pub fn slot(&self, i: usize) -> Slot<'_> {
        match i.checked_sub(self.explicit.len()) {
            None => Slot::Explicit(&self.explicit[i]),
            Some(k) => {
                let r = self.run_starts.partition_point(|&s| s <= k) - 1;
                let run = &self.runs[r];
                Slot::Packed(run, &run.placements[k - self.run_starts[r]])
            }
        }
    }

    /// Asks the processor to start loading instance `i`'s record, for a
    /// caller about to visit instances in an order the hardware cannot
    /// predict (the top level's Morton order). Only a hint: no effect on
    /// any result.
    #[inline]
    pub fn prefetch(&self, i: usize) {
        #[cfg(target_arch = "x86_64")]
        if let Slot::Packed(_, record) = self.slot(i) {
            // SAFETY: prefetching has no observable effect and is defined
            // for any address; this one is a live reference's.
            unsafe {
                std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                    (record as *const Affine32).cast(),
                )
            };
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = i;
    }

    #[inline]
    pub fn prototype(&self, i: usize) -> u32 {
        self.slot(i).prototype()
    }

    #[inline]
    pub fn material(&self, i: usize) -> Option<u32> {
        self.slot(i).material()
    }

    #[inline]
    pub fn transform(&self, i: usize) -> Transform {
        self.slot(i).transform()
    }

    pub fn get(&self, i: usize) -> Placement {
        let s = self.slot(i);
        Placement {
            prototype: s.prototype(),
            material: s.material(),
            transform: s.transform(),
        }
    }

    /// The world ray in instance `i`'s object space.
    #[inline]
    pub fn object_ray(&self, i: usize, ray: &Ray) -> Ray {
        self.slot(i).object_ray(ray)
    }

    /// Every placement, in index order.
    pub fn iter(&self) -> impl Iterator<Item = Placement> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }

    /// Every placement's prototype, in index order.
    pub fn prototypes(&self) -> impl Iterator<Item = u32> + '_ {
        self.explicit.iter().map(|i| i.prototype).chain(
            self.runs
                .iter()
                .flat_map(|r| std::iter::repeat_n(r.prototype, r.placements.len())),
        )
    }

    /// Every placement's world box given each prototype's box, in index
    /// order: the forward matrix only, no inverse.
    pub fn world_boxes<'a>(&'a self, proto: &'a [Aabb]) -> impl Iterator<Item = Aabb> + 'a {
        let explicit = self
            .explicit
            .iter()
            .map(|i| proto[i.prototype as usize].transformed_by(&i.transform.m));
        let packed = self.runs.iter().flat_map(move |r| {
            let b = proto[r.prototype as usize];
            r.placements
                .iter()
                .map(move |a| b.transformed_by(&a.affine()))
        });
        explicit.chain(packed)
    }

    /// Instance `i`'s world box given each prototype's box.
    pub fn world_box(&self, i: usize, proto: &[Aabb]) -> Aabb {
        let s = self.slot(i);
        proto[s.prototype() as usize].transformed_by(&s.matrix())
    }

    /// Bytes held by the placement records (explicit instances, run
    /// records, and the vectors' spare capacity).
    pub fn memory_bytes(&self) -> usize {
        self.explicit.capacity() * std::mem::size_of::<Instance>()
            + self
                .runs
                .iter()
                .map(|r| {
                    std::mem::size_of::<InstanceRun>()
                        + r.placements.capacity() * std::mem::size_of::<Affine32>()
                })
                .sum::<usize>()
            + self.run_starts.capacity() * std::mem::size_of::<usize>()
    }
}
