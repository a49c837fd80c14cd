//! Scene-wide replacements of primitive keys: an [`Overrides`] value given
//! to [`SceneFile::with_overrides`](super::format::SceneFile::with_overrides)
//! replaces the value of a key on every primitive of a kind while the scene
//! is decoded, whatever the file says. The file is still read and checked
//! as written (a bad `solver` in it is an error with or without an
//! override), so an override never turns a broken scene into a loading one.
//!
//! This is how `rootray bench accuracy` renders one scene under many
//! settings without editing it; a field left `None` keeps the file's value.

use crate::blob::March;
use crate::implicit::solve::Method;
use crate::implicit::NormalMode;
use crate::poly::Solver;

/// How an `algebraic` computes normals, without the step: a central
/// difference keeps the primitive's `normal-step` if it gives one, else
/// takes the default step for its box.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AlgebraicNormal {
    Gradient,
    CentralDifference,
}

impl AlgebraicNormal {
    pub const ALL: [AlgebraicNormal; 2] = [
        AlgebraicNormal::Gradient,
        AlgebraicNormal::CentralDifference,
    ];

    /// The value of the scene key `normal` it stands for.
    pub fn name(self) -> &'static str {
        match self {
            AlgebraicNormal::Gradient => "gradient",
            AlgebraicNormal::CentralDifference => "central-difference",
        }
    }
}

/// Replacement values, per primitive kind and key (`docs/scene-format.md`
/// names the keys). `Overrides::default()` replaces nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Overrides {
    /// `torus` key `solver`.
    pub torus_solver: Option<Solver>,
    /// `algebraic` key `solver`.
    pub algebraic_solver: Option<Solver>,
    /// `algebraic` key `normal`.
    pub algebraic_normal: Option<AlgebraicNormal>,
    /// `implicit` key `method`.
    pub implicit_method: Option<Method>,
    /// `implicit` key `normal`.
    pub implicit_normal: Option<NormalMode>,
    /// `implicit` key `budget` (tape evaluations per ray).
    pub implicit_budget: Option<u32>,
    /// `blob` key `march`.
    pub blob_march: Option<March>,
}

impl Overrides {
    /// The scene nodes (primitive kinds) whose keys this replaces.
    pub fn kinds(&self) -> Vec<&'static str> {
        let mut k = Vec::new();
        if self.torus_solver.is_some() {
            k.push("torus");
        }
        if self.algebraic_solver.is_some() || self.algebraic_normal.is_some() {
            k.push("algebraic");
        }
        if self.implicit_method.is_some()
            || self.implicit_normal.is_some()
            || self.implicit_budget.is_some()
        {
            k.push("implicit");
        }
        if self.blob_march.is_some() {
            k.push("blob");
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::format::SceneFile;
    use std::path::Path;

    /// One primitive of every kind an override reaches, and one it does
    /// not, each with its keys written out.
    const SCENE: &str = r#"
        sphere { radius 0.5 }
        torus { major 1; minor 0.25; solver "analytic" }
        algebraic { equation "x^2+y^2+z^2-1"; bounds -2 -2 -2 2 2 2; solver "sturm"; normal "central-difference"; normal-step 0.001 }
        algebraic { equation "x^4+y^4+z^4-1"; bounds -2 -2 -2 2 2 2 }
        implicit { equation "x^2+y^2+z^2-1"; bounds -2 -2 -2 2 2 2; method "lipschitz"; budget 100 }
        blob { point { center 0 0 0; radius 1 } }
    "#;

    /// The Debug text of every geometry: whatever a shape stores shows up.
    fn geometries(o: Overrides) -> (Vec<String>, Vec<&'static str>) {
        let mut file = SceneFile::from_text(SCENE.into(), Path::new("o.kdl")).with_overrides(o);
        let scene = file.at(0.0).unwrap();
        let g = scene
            .world
            .prototypes
            .iter()
            .flat_map(|p| p.geometries.iter().map(|g| format!("{:?}", g.kind)))
            .collect();
        (g, file.primitive_kinds().iter().copied().collect())
    }

    /// Each override changes its kind's geometries, in the key it names,
    /// and leaves every other geometry as the file wrote it.
    #[test]
    fn an_override_changes_its_key_on_its_kind_and_nothing_else() {
        let (plain, kinds) = geometries(Overrides::default());
        assert_eq!(kinds, ["algebraic", "blob", "implicit", "sphere", "torus"]);
        assert!(plain[1].contains("Analytic") && plain[2].contains("Sturm"));
        let cases: [(Overrides, &[usize], &str); 7] = [
            (
                Overrides {
                    torus_solver: Some(Solver::Yuksel),
                    ..Default::default()
                },
                &[1],
                "Yuksel",
            ),
            (
                Overrides {
                    algebraic_solver: Some(Solver::Laguerre),
                    ..Default::default()
                },
                &[2, 3],
                "Laguerre",
            ),
            (
                Overrides {
                    algebraic_normal: Some(AlgebraicNormal::Gradient),
                    ..Default::default()
                },
                &[2],
                "Gradient",
            ),
            (
                Overrides {
                    algebraic_normal: Some(AlgebraicNormal::CentralDifference),
                    ..Default::default()
                },
                &[3],
                "CentralDifference",
            ),
            (
                Overrides {
                    implicit_method: Some(Method::Interval),
                    ..Default::default()
                },
                &[4],
                "Interval",
            ),
            (
                Overrides {
                    implicit_budget: Some(7),
                    ..Default::default()
                },
                &[4],
                "budget: 7",
            ),
            (
                Overrides {
                    blob_march: Some(March::Robust),
                    ..Default::default()
                },
                &[5],
                "Robust",
            ),
        ];
        for (o, changed, shows) in cases {
            let (got, _) = geometries(o);
            assert_eq!(got.len(), plain.len());
            for (i, (g, p)) in got.iter().zip(&plain).enumerate() {
                if changed.contains(&i) {
                    assert_ne!(g, p, "{o:?}: geometry {i} unchanged");
                    assert!(g.contains(shows), "{o:?}: geometry {i}: {g}");
                } else {
                    assert_eq!(g, p, "{o:?}: geometry {i} changed");
                }
            }
        }
        // A central difference the file gave keeps its own step.
        let (keep, _) = geometries(Overrides {
            algebraic_normal: Some(AlgebraicNormal::CentralDifference),
            ..Default::default()
        });
        assert!(keep[2].contains("h: 0.001"), "{}", keep[2]);
    }

    /// A scene decoded again under other overrides keeps its mesh files
    /// imported, and their materials are added to the new decode's list
    /// (ids from the first decode would point past it).
    #[test]
    fn a_second_decode_gives_mesh_materials_valid_ids() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/meshes.kdl");
        let mut file = SceneFile::read(&path).unwrap();
        let first = file.at(0.0).unwrap();
        file.set_overrides(Overrides {
            torus_solver: Some(Solver::Sturm),
            ..Default::default()
        });
        let second = file.at(0.0).unwrap();
        assert_eq!(first.material_names, second.material_names);
        assert!(first
            .material_names
            .iter()
            .any(|n| n.contains(".mtl") || n.contains(".obj:")));
        for g in second.world.prototypes.iter().flat_map(|p| &p.geometries) {
            assert!((g.material as usize) < second.materials.len());
        }
    }

    /// The file is checked as written even where an override replaces the
    /// key.
    #[test]
    fn a_bad_key_is_an_error_under_an_override_too() {
        let text = r#"torus { solver "newton" }"#;
        let o = Overrides {
            torus_solver: Some(Solver::Sturm),
            ..Default::default()
        };
        let mut file = SceneFile::from_text(text.into(), Path::new("b.kdl")).with_overrides(o);
        let e = file.at(0.0).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("solver"), "{e}");
    }

    #[test]
    fn kinds_name_the_nodes_a_field_reaches() {
        assert!(Overrides::default().kinds().is_empty());
        let o = Overrides {
            algebraic_normal: Some(AlgebraicNormal::Gradient),
            implicit_budget: Some(10),
            ..Overrides::default()
        };
        assert_eq!(o.kinds(), ["algebraic", "implicit"]);
    }
}
