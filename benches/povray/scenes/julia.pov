// Family julia: a quaternion Julia set (POV `julia_fractal`, sqr, 8
// iterations). rootray twin: julia.kdl.
#include "common.inc"
Cam(<0, 1.1, -4>, <0, 0, 0>, 45)
Light(<-5, 8, -6>, <0.1, 0.1, 0.15>)
julia_fractal {
  <-0.083, 0.0, -0.83, -0.025>
  quaternion sqr
  max_iteration 8
  precision 15
  rotate x*-20 rotate y*-30
  Mat(0.9, 0.55, 0.2)
}
