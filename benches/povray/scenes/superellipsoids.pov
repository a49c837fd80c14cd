// Family superellipsoids: six POV `superellipsoid { <e, n> }` with different
// exponents, each turned and placed. rootray twin: superellipsoids.kdl
// (`shape e n`, the same two-exponent form).
#include "common.inc"
Cam(<0, 0, -10.5>, <0, 0, 0>, 50)
Light(<-5, 8, -6>, <0.1, 0.1, 0.15>)
superellipsoid { <0.25, 0.25> rotate x*30 rotate y*-20 translate <-3, 1.3, 0> Mat(0.9, 0.3, 0.25) }
superellipsoid { <1, 0.3> rotate x*30 rotate y*-20 translate <0, 1.3, 0> Mat(0.3, 0.6, 0.9) }
superellipsoid { <0.3, 1> rotate x*30 rotate y*-20 translate <3, 1.3, 0> Mat(0.9, 0.75, 0.3) }
superellipsoid { <2, 0.5> rotate x*30 rotate y*-20 translate <-3, -1.3, 0> Mat(0.4, 0.8, 0.4) }
superellipsoid { <0.5, 2> rotate x*30 rotate y*-20 translate <0, -1.3, 0> Mat(0.8, 0.45, 0.85) }
superellipsoid { <2.5, 2.5> rotate x*30 rotate y*-20 translate <3, -1.3, 0> Mat(0.9, 0.55, 0.2) }
