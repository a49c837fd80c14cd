//! Fractal objects recursed on demand up to a predefined depth (the
//! lecture's last part): the sphereflake, Menger's sponge and Sierpiński's
//! tetrahedron as [`RecursiveFractal`] shapes, expanded while a ray
//! traverses them ([`recursive`]) by the self-similarity [`rule::Rule`]s.

pub mod recursive;
pub mod rule;

pub use recursive::RecursiveFractal;
pub use rule::Rule;
