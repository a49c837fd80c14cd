// Two linked tori (major 1, minor 0.3) tilted together; the
// geometry of torus-near.pov and torus-far.pov. POV's torus lies in the xz
// plane; rootray's lies in the xy plane (`rotate x*90` below maps one onto
// the other). With z negated, rootray's `rotate-x a` is POV's `rotate x*-a`
// (the same for y) and `rotate-z a` is `rotate z*a`.
Light(<-5, 8, -6>, <0.1, 0.1, 0.15>)
torus { 1, 0.3 rotate x*90 translate <-0.5, 0, 0> rotate x*20 rotate y*-25 Mat(0.9, 0.6, 0.25) }
torus { 1, 0.3 translate <0.5, 0, 0> rotate x*20 rotate y*-25 Mat(0.35, 0.6, 0.9) }
