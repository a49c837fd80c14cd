//! Fractal objects (the lecture's last part): the sphereflake, Menger's
//! sponge and Sierpiński's tetrahedron as [`RecursiveFractal`] shapes,
//! recursed on demand while a ray traverses them ([`recursive`]) by the
//! self-similarity [`rule::Rule`]s; and the escape-time sets
//! ([`escape`]: Mandelbulb, quaternion Julia) traced by their distance
//! estimate ([`distance`]).

pub mod distance;
pub mod escape;
pub mod recursive;
pub mod rule;

pub use recursive::RecursiveFractal;
pub use rule::Rule;
